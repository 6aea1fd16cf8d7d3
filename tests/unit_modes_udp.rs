//! The unit's own modes driven over UDP in lockstep by a test OBC that sends only mode
//! commands and polls telemetry (an OBC that flies a real iADCS-100 by its modes):
//! - `ModeDetumbling` from the paper's 1.78 deg/s tip-off (§6), in both B-dot configurations
//!   of the ICD (proportional gain, maximum gain): the standard telemetry reports the mode and
//!   the running B-dot loop; the tip-off rate is removed. The test prints when the rate first
//!   falls below the star tracker's 0.2 deg/s limit and the rate statistics of each hour (from
//!   `truth.csv`). Measured: both laws level off near 0.2-0.4 deg/s (the residual dipole's
//!   compass libration about the field and the field's own rotation), so "below 0.2 deg/s and
//!   staying there" is not what PicSat's default config reaches: the checks below are the
//!   floors measured, not the tracker's limit;
//! - HIL: `HilSetMagField` of two fields in consecutive B-dot cycles gives exactly the dipole
//!   of eq. 14 for them, m = −k (B₂ − B₁)/Δt, in `GetDipoleAllMtqs`.

mod common;

use common::check::Worst;
use common::daemon::{config, scratch, Daemon, Obc};
use iadcs_protocol::unit::{Command as C, Response as R, *};

/// Every truth row at 1 s; a 3 h run.
const DETUMBLE: &str = "
[scenario]
duration_s = 10800.0
[output]
truth_step_s = 1.0
devices_step_s = 60.0
";

fn standard(obc: &mut Obc) -> StandardTm {
    match obc.unit(C::GetStandardTm) {
        R::GetStandardTm(s) => s,
        r => panic!("{r:?}"),
    }
}

/// Flies `ModeDetumbling` for the scenario's 3 h; returns (first time below 0.2 deg/s, the
/// per-hour (max, mean) of |ω|, deg/s) from the recorded truth.
fn detumble(name: &str, law: &str) -> (Option<f64>, Vec<(f64, f64)>) {
    detumble_with(name, law, DETUMBLE, "", 3)
}

/// As [`detumble`] with `extra` config, `detumble` keys of `[unit.detumble]` and `hours` of
/// flight.
fn detumble_with(
    name: &str,
    law: &str,
    extra: &str,
    detumble: &str,
    hours: usize,
) -> (Option<f64>, Vec<(f64, f64)>) {
    let dir = scratch(name);
    let cfg = config(
        &dir,
        &format!("{extra}\n[unit.detumble]\nbdot_law = \"{law}\"\n{detumble}\n"),
    );
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(1);
    assert_eq!(
        standard(&mut obc).status & status::MODE_MASK,
        1,
        "Idle at power-up"
    );
    let w = ModeWindow {
        start: StartStop::Start,
        start_ms: 0,
        stop_ms: 0,
    };
    assert_eq!(
        obc.unit(C::ModeDetumbling(w)),
        R::Ack(Op::ModeDetumbling.id())
    );
    // In 60 s chunks, polling the registers and the sensors between them.
    for k in 0..60 * hours {
        obc.step(600);
        let st = standard(&mut obc);
        assert_eq!(
            st.status & status::MODE_MASK,
            OperationMode::Detumbling as u32
        );
        assert_ne!(st.status & status::CONTROL_ACTIVE, 0, "chunk {k}");
        assert_ne!(st.control_status & control_status::DETUMBLE, 0);
        let R::GetSensorTm(_) = obc.unit(C::GetSensorTm) else {
            panic!("sensor telemetry")
        };
    }
    obc.stop();
    let (_, status) = d.wait();
    assert!(status.success());
    let rows = common::csv::Table::read_path(&dir.join("run/truth.csv"), 3600 * hours + 2);
    let t = rows.column("t_s");
    let (wx, wy, wz) = (
        rows.column("wx_radps"),
        rows.column("wy_radps"),
        rows.column("wz_radps"),
    );
    let mut first = None;
    let n_hours = hours;
    let mut hours: Vec<(Worst, f64)> = (0..n_hours)
        .map(|h| (Worst::new(format!("|ω| in hour {}, deg/s", h + 1)), 0.0))
        .collect();
    for i in 0..t.len() {
        let w = (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i])
            .sqrt()
            .to_degrees();
        let h = ((t[i] / 3600.0) as usize).min(n_hours - 1);
        hours[h].0.push(w);
        hours[h].1 += w;
        if first.is_none() && w < 0.2 {
            first = Some(t[i]);
        }
    }
    let hours: Vec<(f64, f64)> = hours
        .iter()
        .map(|(w, sum)| (w.finite_max(), sum / w.count() as f64))
        .collect();
    println!("{law}: first below 0.2 deg/s at {first:?} s");
    for (i, (max, mean)) in hours.iter().enumerate() {
        println!(
            "{law}: hour {}: |ω| max {max:.3}, mean {mean:.3} deg/s",
            i + 1
        );
    }
    (first, hours)
}

#[test]
fn mode_detumbling_proportional_removes_the_tipoff() {
    let (_, hours) = detumble("detumble-p", "proportional");
    // The tip-off's 1.78 deg/s is gone by the third hour (measured: max 0.34, mean 0.27).
    assert!(hours[2].0 < 0.5, "third hour max {} deg/s", hours[2].0);
    assert!(hours[2].1 < 0.35, "third hour mean {} deg/s", hours[2].1);
    assert!(hours[2].1 < hours[0].1 / 2.0);
}

/// Without the residual dipole's compass torque (or with it cancelled), the unit's proportional
/// B-dot at a lower gain (2.5e4 A·m²·s/T: a 3500 s damping time, which smooths the field's
/// fast turns near the poles instead of following them) brings PicSat below 0.2 deg/s and
/// keeps it there: what the B-dot law can do, and what PicSat's own dipole prevents.
#[test]
fn mode_detumbling_without_the_residual_dipole_stays_below_the_star_trackers_limit() {
    let extra = "
[scenario]
duration_s = 21600.0
[output]
truth_step_s = 1.0
devices_step_s = 60.0
[disturbances]
residual_dipole = false
";
    let gain = "bdot_gain_am2s_per_t = [2.5e4, 2.5e4, 2.5e4]";
    let (first, hours) = detumble_with("detumble-nores", "proportional", extra, gain, 6);
    let first = first.expect("never below 0.2 deg/s");
    // Measured: below at 3923 s, hours 3-6 max 0.178 deg/s.
    assert!(first < 2.0 * 3600.0, "first below 0.2 deg/s at {first} s");
    for (h, (max, _)) in hours.iter().enumerate().skip(2) {
        assert!(*max < 0.2, "hour {}: max {max} deg/s", h + 1);
    }
}

#[test]
fn mode_detumbling_maximum_gain_removes_the_tipoff() {
    let (first, hours) = detumble("detumble-max", "maximum_gain");
    // Bang-bang at full dipole limit-cycles above the proportional law's floor (measured:
    // third hour max 0.72, mean 0.44 deg/s).
    assert!(first.is_some(), "never below 0.2 deg/s in 3 h");
    assert!(hours[2].0 < 1.0, "third hour max {} deg/s", hours[2].0);
    assert!(hours[2].1 < hours[0].1);
}

#[test]
fn hil_magnetic_field_drives_the_bdot_exactly_as_eq_14_predicts() {
    let dir = scratch("hil-bdot");
    let cfg = config(&dir, "");
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(1);
    let k = 1.0e5_f32; // A·m²·s/T
    obc.unit(C::SetBdotGain(BdotGain { gain: k }));
    let b1 = [20.0e-6_f32, -10.0e-6, 30.0e-6];
    let db = [1.0e-7_f32, -2.0e-7, 5.0e-7];
    let b2 = [b1[0] + db[0], b1[1] + db[1], b1[2] + db[2]];
    obc.unit(C::HilSetMagField(MagField { tesla: b1 }));
    let R::GetHilStatus(h) = obc.unit(C::GetHilStatus) else {
        panic!()
    };
    assert_eq!(h.mask, hil::MAG);
    obc.unit(C::ModeDetumbling(ModeWindow {
        start: StartStop::Start,
        start_ms: 0,
        stop_ms: 0,
    }));
    // Cycle 1 samples B₁ after its 0.1 s relax time; B₂ is in place for cycle 2 (1 s later).
    obc.step(5);
    obc.unit(C::HilSetMagField(MagField { tesla: b2 }));
    obc.step(10);
    let R::GetDipoleAllMtqs(m) = obc.unit(C::GetDipoleAllMtqs) else {
        panic!()
    };
    // eq. 14 with the reported field: m = −k ΔB/Δt, Δt = the 1 s B-dot cycle; mA·m².
    let want: Vec<i16> = (0..3)
        .map(|i| {
            let b2 = f64::from(b2[i]);
            let b1 = f64::from(b1[i]);
            (-f64::from(k) * (b2 - b1) / 1.0 * 1e3).round() as i16
        })
        .collect();
    println!("HIL B-dot: dipoles {:?} mA m², eq. 14 {want:?}", m.ma_m2);
    assert_eq!(m.ma_m2.to_vec(), want);
    let st = standard(&mut obc);
    assert_ne!(st.status & status::HIL_ACTIVE, 0);
    // HIL cleared: the simulated magnetometer again.
    obc.unit(C::SetHilStatus(HilStatus { mask: 0 }));
    obc.step(1);
    let R::GetMagField(f) = obc.unit(C::GetMagField) else {
        panic!()
    };
    assert_ne!(f.tesla, b2);
    obc.stop();
    assert!(d.wait().1.success());
}
