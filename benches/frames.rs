//! Cost of the Earth-orientation and Sun/Moon calls the integrators make in every stage.
//! `cargo bench --bench frames`

use std::hint::black_box;

use adcs_hil::env::ephemeris::{self, Ephemeris};
use adcs_hil::frames::{EarthOrientation, EarthRotationModel};
use adcs_hil::time::{Duration, Eop, Epoch, TimeScale};
use criterion::{criterion_group, criterion_main, Criterion};

/// 600 instants 0.1 s apart inside one knot interval (the steady state of an integrator),
/// as TAI-scale epochs (what the plant should pass: no leap-second lookup per call).
fn epochs() -> Vec<Epoch> {
    let e0 = Epoch::from_gregorian_utc(2018, 1, 22, 0, 10, 0, 0).to_time_scale(TimeScale::TAI);
    (0..600)
        .map(|i| e0 + Duration::from_seconds(i as f64 * 0.1))
        .collect()
}

/// The same instants as UTC-scale epochs (hifitime looks up leap seconds on each conversion).
fn epochs_utc() -> Vec<Epoch> {
    epochs()
        .iter()
        .map(|e| e.to_time_scale(TimeScale::UTC))
        .collect()
}

fn bench_frames(c: &mut Criterion) {
    let es = epochs();
    let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
    let mut i = 0;
    c.bench_function("r_itrf_gcrf (interpolated, IAU 2006 CIO)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(eo.r_itrf_gcrf(black_box(es[i])))
        })
    });
    let es_utc = epochs_utc();
    c.bench_function("r_itrf_gcrf (interpolated, UTC-scale epoch)", |b| {
        b.iter(|| {
            i = (i + 1) % es_utc.len();
            black_box(eo.r_itrf_gcrf(black_box(es_utc[i])))
        })
    });
    c.bench_function("frame (rotation + omega, interpolated)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(eo.frame(black_box(es[i])))
        })
    });
    c.bench_function("r_itrf_gcrf_direct (full IAU 2006/2000A series)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(eo.r_itrf_gcrf_direct(black_box(es[i])))
        })
    });
    let mut era = EarthOrientation::new(Eop::vendored(), EarthRotationModel::EraOnly);
    c.bench_function("r_itrf_gcrf (ERA only)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(era.r_itrf_gcrf(black_box(es[i])))
        })
    });
    let eop = Eop::vendored();
    c.bench_function("Eop::at (vendored table)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(eop.at(black_box(es[i])))
        })
    });
}

fn bench_ephemeris(c: &mut Criterion) {
    let es = epochs();
    let mut eph = Ephemeris::new();
    let mut i = 0;
    c.bench_function("Sun+Moon (cached)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            black_box(eph.sun_moon_gcrf_m(black_box(es[i])))
        })
    });
    c.bench_function("Sun+Moon (direct epv00 + moon98)", |b| {
        b.iter(|| {
            i = (i + 1) % es.len();
            let e = black_box(es[i]);
            black_box((ephemeris::sun_gcrf_m(e), ephemeris::moon_gcrf_m(e)))
        })
    });
}

criterion_group!(benches, bench_frames, bench_ephemeris);
criterion_main!(benches);
