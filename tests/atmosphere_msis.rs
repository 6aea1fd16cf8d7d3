//! NRLMSISE-00 against NRL's reference codes (tests/data/nrlmsise00/, see tests/data/README.md):
//! the 17 classic test cases of the C release (gtd7, cgs) and 200 random points (C gtd7/gtd7d in
//! SI, and NRL's Fortran through pymsis in float32), daily and storm-time ap modes.

mod common;

use adcs_hil::env::atmosphere::{gtd7, gtd7d, MsisError, MsisInput, MsisOutput, Switches};
use common::check::Worst;
use common::csv::{Row, Table};
use common::msis::case1_input;

const CASES: &str = include_str!("data/nrlmsise00/nrlmsise00_17_testcases.csv");
const POINTS: &str = include_str!("data/nrlmsise00/nrlmsise00_points.csv");

/// The `ap_array` cell: seven `;`-separated values, or empty.
fn ap_array(r: &Row, name: &str) -> Option<[f64; 7]> {
    let s = r.s(name);
    if s.is_empty() {
        return None;
    }
    let v: Vec<f64> = s.split(';').map(|x| x.parse().expect("ap")).collect();
    Some(v.try_into().expect("7 ap values"))
}

/// Relative error; values that are zero (or the model's 1e-42-style underflow floor) in the
/// reference are compared absolutely against `floor`.
fn rel_err(got: f64, want: f64, floor: f64) -> f64 {
    assert!(got.is_finite(), "non-finite output {got}");
    if want.abs() <= floor {
        if (got - want).abs() <= floor {
            0.0
        } else {
            f64::INFINITY
        }
    } else {
        ((got - want) / want).abs()
    }
}

/// Largest relative errors of one comparison: density, temperatures, number densities, and
/// the label of the last new maximum of the density or a number density.
struct MaxErr {
    rho: Worst,
    t: Worst,
    n: Worst,
    worst: String,
}

impl MaxErr {
    fn new(what: &str) -> Self {
        Self {
            rho: Worst::new(format!("{what}: rho rel err")),
            t: Worst::new(format!("{what}: T rel err")),
            n: Worst::new(format!("{what}: number density rel err")),
            worst: String::new(),
        }
    }
    fn add(&mut self, kind: &str, e: f64, what: String) {
        let slot = match kind {
            "rho" => &mut self.rho,
            "t" => &mut self.t,
            _ => &mut self.n,
        };
        slot.push_labelled(e, || what.clone());
        if slot.at() + 1 == slot.count() && kind != "t" {
            self.worst = what;
        }
    }
}

/// cgs → SI factors: number densities ×1e6 (cm⁻³ → m⁻³), mass density ×1e3 (g cm⁻³ → kg m⁻³).
const SPECIES_CGS: [(&str, usize); 8] = [
    ("He_cm3", 0),
    ("O_cm3", 1),
    ("N2_cm3", 2),
    ("O2_cm3", 3),
    ("Ar_cm3", 4),
    ("H_cm3", 6),
    ("N_cm3", 7),
    ("anomO_cm3", 8),
];

#[test]
fn classic_17_test_cases_match_the_c_release() {
    let rows = Table::parse("nrlmsise00/nrlmsise00_17_testcases.csv", CASES, 17);
    let mut max = MaxErr::new("17 cases vs C gtd7");
    let mut max_doc = Worst::new("17 cases vs DOCUMENTATION: rel err");
    for r in rows.rows() {
        let case = r.s("case");
        let switches = if r.get("switch9") == -1.0 {
            Switches::storm()
        } else {
            Switches::all_on()
        };
        let input = MsisInput {
            doy: r.get("doy") as u16,
            ut_s: r.get("sec"),
            alt_km: r.get("alt"),
            lat_deg: r.get("g_lat"),
            lon_deg: r.get("g_long"),
            lst_h: r.get("lst"),
            f107a_sfu: r.get("f107A"),
            f107_sfu: r.get("f107"),
            ap: ap_array(&r, "ap_array").unwrap_or([r.get("ap"); 7]),
        };
        // gtd7: the classic total without anomalous oxygen
        let out: MsisOutput = gtd7(&input, &switches).expect("in domain");
        let d = out.d_si();
        for (col, i) in SPECIES_CGS {
            let want = r.get(&format!("got_{col}")) * 1e6;
            let e = rel_err(d[i], want, 1e-30);
            max.add("n", e, format!("case {case} {col}"));
            // and the DOCUMENTATION's printed values (7 significant figures)
            let doc = r.get(&format!("exp_{col}")) * 1e6;
            max_doc.push(rel_err(d[i], doc, 1e-30));
        }
        let want_rho = r.get("got_rho_gcm3") * 1e3;
        max.add(
            "rho",
            rel_err(out.rho_kgm3, want_rho, 0.0),
            format!("case {case} rho"),
        );
        max_doc.push(rel_err(out.rho_kgm3, r.get("exp_rho_gcm3") * 1e3, 0.0));
        max.add(
            "t",
            rel_err(out.t_alt_k, r.get("got_Talt_K"), 0.0),
            String::new(),
        );
        max.add(
            "t",
            rel_err(out.t_exo_k, r.get("got_Tinf_K"), 0.0),
            String::new(),
        );
        max_doc.push(rel_err(out.t_alt_k, r.get("exp_Talt_K"), 0.0));
        max_doc.push(rel_err(out.t_exo_k, r.get("exp_Tinf_K"), 0.0));
    }
    let (rho, t, n, max_doc) = (
        max.rho.finite_max(),
        max.t.finite_max(),
        max.n.finite_max(),
        max_doc.finite_max(),
    );
    println!(
        "17 classic cases vs C gtd7: max rel err rho {:.3e}, T {:.3e}, number densities {:.3e} ({}); \
         vs DOCUMENTATION (7 digits) {:.3e}",
        rho, t, n, max.worst, max_doc
    );
    // Requirement 1e-5; a faithful double-precision port is ~1e-12.
    assert!(rho <= 1e-9, "rho {rho}");
    assert!(t <= 1e-9, "T {t}");
    assert!(n <= 1e-9, "n {n} at {}", max.worst);
    assert!(max_doc <= 6e-7, "documentation {max_doc}");
}

fn point_input(r: &Row) -> (MsisInput, Switches) {
    let storm = r.s("ap_mode").starts_with("storm");
    let ap = ap_array(r, "ap_array").expect("ap_array");
    let mut input = MsisInput {
        doy: r.get("doy") as u16,
        ut_s: r.get("ut_sec"),
        alt_km: r.get("alt_km"),
        lat_deg: r.get("lat_gd_deg"),
        lon_deg: r.get("lon_deg"),
        lst_h: r.get("lst_h"),
        f107a_sfu: r.get("f107a_81d"),
        f107_sfu: r.get("f107_prev_day"),
        ap,
    };
    if !storm {
        input.ap = [r.get("ap_daily"); 7];
    }
    (
        input,
        if storm {
            Switches::storm()
        } else {
            Switches::all_on()
        },
    )
}

#[test]
fn two_hundred_points_match_the_c_release_gtd7d() {
    let rows = Table::parse("nrlmsise00/nrlmsise00_points.csv", POINTS, 200);
    let species = [
        ("He", 0),
        ("O", 1),
        ("N2", 2),
        ("O2", 3),
        ("Ar", 4),
        ("H", 6),
        ("N", 7),
        ("anomO", 8),
    ];
    let (mut daily, mut storm) = (MaxErr::new("daily ap"), MaxErr::new("storm ap"));
    let mut max_gtd7 = Worst::new("gtd7 rho vs C: rel err");
    let mut py_rho = Worst::new("rho vs pymsis: rel err");
    let mut py_t = Worst::new("T vs pymsis: rel err");
    let mut n_storm = 0;
    for r in rows.rows() {
        let id = r.s("id");
        let (input, switches) = point_input(&r);
        let max = if switches.uses_ap_array() {
            n_storm += 1;
            &mut storm
        } else {
            &mut daily
        };
        let out = gtd7d(&input, &switches).expect("in domain");
        max.add(
            "rho",
            rel_err(out.rho_kgm3, r.get("c_gtd7d_rho_kgm3"), 0.0),
            format!("id {id} rho"),
        );
        max.add(
            "t",
            rel_err(out.t_alt_k, r.get("c_Talt_K"), 0.0),
            String::new(),
        );
        max.add(
            "t",
            rel_err(out.t_exo_k, r.get("c_Tinf_K"), 0.0),
            String::new(),
        );
        let d = out.d_si();
        for (name, i) in species {
            let e = rel_err(d[i], r.get(&format!("c_{name}_m3")), 1e-24);
            max.add("n", e, format!("id {id} {name}"));
        }
        let classic = gtd7(&input, &switches).expect("in domain");
        max_gtd7.push(rel_err(classic.rho_kgm3, r.get("c_gtd7_rho_kgm3"), 0.0));
        // second oracle: NRL's Fortran (float32) through pymsis
        py_rho.push(rel_err(out.rho_kgm3, r.get("pymsis00_rho_kgm3"), 0.0));
        py_t.push(rel_err(out.t_alt_k, r.get("pymsis00_T_K"), 0.0));
    }
    assert_eq!(n_storm, 50);
    for (mode, m) in [("daily", &daily), ("storm", &storm)] {
        let (rho, t, n) = (m.rho.finite_max(), m.t.finite_max(), m.n.finite_max());
        println!(
            "200 points, {mode} ap: max rel err vs C gtd7d rho {:.3e}, T {:.3e}, number densities {:.3e} ({})",
            rho, t, n, m.worst
        );
        assert!(rho <= 1e-9 && t <= 1e-9, "{mode}: rho {rho} T {t}");
        assert!(n <= 1e-9, "{mode}: n {n} at {}", m.worst);
    }
    let (max_gtd7, py_rho, py_t) = (
        max_gtd7.finite_max(),
        py_rho.finite_max(),
        py_t.finite_max(),
    );
    println!(
        "200 points: gtd7 (no anomalous O) rho vs C {max_gtd7:.3e}; vs pymsis (float32 Fortran) rho {py_rho:.3e}, T {py_t:.3e}"
    );
    assert!(max_gtd7 <= 1e-9);
    assert!(
        py_rho <= 3e-5 && py_t <= 1e-5,
        "pymsis rho {py_rho} T {py_t}"
    );
}

#[test]
fn altitude_outside_0_to_1000_km_is_an_error() {
    let base = case1_input();
    for alt in [
        -1e-9,
        -10.0,
        1000.0 + 1e-9,
        2000.0,
        f64::NAN,
        f64::NEG_INFINITY,
    ] {
        let input = MsisInput {
            alt_km: alt,
            ..base
        };
        for sw in [Switches::all_on(), Switches::storm()] {
            match gtd7d(&input, &sw) {
                Err(MsisError::AltitudeOutOfRange { .. }) => {}
                other => panic!("alt {alt}: {other:?}"),
            }
            assert!(gtd7(&input, &sw).is_err());
        }
    }
    // the edges themselves are in the domain and finite
    for alt in [0.0, 1000.0] {
        let o = gtd7d(
            &MsisInput {
                alt_km: alt,
                ..base
            },
            &Switches::all_on(),
        )
        .unwrap();
        assert!(o.rho_kgm3.is_finite() && o.rho_kgm3 > 0.0);
    }
    // a sweep across the whole domain, both ap modes, never NaN
    let mut h = 0.0;
    while h <= 1000.0 {
        for sw in [Switches::all_on(), Switches::storm()] {
            let o = gtd7d(&MsisInput { alt_km: h, ..base }, &sw).unwrap();
            assert!(o.rho_kgm3 > 0.0 && o.t_alt_k > 0.0, "{h} km");
        }
        h += 2.5;
    }
}

/// Random inputs over the physical domain (F10.7A ≤ 300, F10.7 ≤ 400, ap ≤ 300, every day,
/// time, place and altitude): the model always returns a positive, finite density and
/// temperature; 32.5 km (the C release's node gap) is continuous.
#[test]
fn physical_domain_is_always_finite() {
    let mut s: u64 = 0x5eed;
    let mut u = || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1_u64 << 53) as f64
    };
    for _ in 0..20_000 {
        let mut ap = [0.0; 7];
        for a in &mut ap {
            *a = 300.0 * u();
        }
        let input = MsisInput {
            doy: 1 + (366.0 * u()) as u16,
            ut_s: 86_400.0 * u(),
            alt_km: 1000.0 * u(),
            lat_deg: 180.0 * u() - 90.0,
            lon_deg: 720.0 * u() - 360.0,
            lst_h: 96.0 * u() - 48.0,
            f107a_sfu: 300.0 * u(),
            f107_sfu: 400.0 * u(),
            ap,
        };
        for sw in [Switches::all_on(), Switches::storm()] {
            let o = gtd7d(&input, &sw).unwrap_or_else(|e| panic!("{input:?}: {e}"));
            assert!(
                o.rho_kgm3 > 0.0 && o.t_alt_k > 0.0 && o.t_exo_k > 0.0,
                "{input:?}"
            );
        }
    }
    let at = |alt_km: f64| {
        let input = MsisInput {
            alt_km,
            ..case1_input()
        };
        gtd7d(&input, &Switches::all_on()).unwrap()
    };
    let (lo, mid, hi) = (at(32.5 - 1e-6), at(32.5), at(32.5 + 1e-6));
    assert!((mid.rho_kgm3 / lo.rho_kgm3 - 1.0).abs() < 1e-6);
    assert!((mid.rho_kgm3 / hi.rho_kgm3 - 1.0).abs() < 1e-6);
    assert!((mid.t_alt_k / lo.t_alt_k - 1.0).abs() < 1e-6);
}
