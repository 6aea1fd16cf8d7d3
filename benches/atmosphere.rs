//! Cost of one atmosphere evaluation: NRLMSISE-00 (GTD7D at 505 km, daily and storm ap; GTD7 at
//! 50 km through the lower-atmosphere branch), the exponential model, a space-weather lookup in
//! a file table, and one density-cache interpolation. `cargo bench --bench atmosphere`.

use std::hint::black_box;

use adcs_hil::env::atmosphere::{
    exponential_density_kgm3, gtd7, gtd7d, DensityCache, MsisInput, Switches,
};
use adcs_hil::env::space_weather::SpaceWeatherTable;
use criterion::{criterion_group, criterion_main, Criterion};
use hifitime::Epoch;

fn bench(c: &mut Criterion) {
    let input = MsisInput {
        doy: 22,
        ut_s: 3600.0,
        alt_km: 505.0,
        lat_deg: 40.0,
        lon_deg: 100.0,
        lst_h: 10.67,
        f107a_sfu: 70.0,
        f107_sfu: 70.0,
        ap: [4.0, 5.0, 6.0, 3.0, 4.0, 5.0, 4.0],
    };
    let daily = Switches::all_on();
    let storm = Switches::storm();
    c.bench_function("nrlmsise00 gtd7d 505 km daily ap", |b| {
        b.iter(|| gtd7d(black_box(&input), black_box(&daily)))
    });
    c.bench_function("nrlmsise00 gtd7d 505 km storm ap", |b| {
        b.iter(|| gtd7d(black_box(&input), black_box(&storm)))
    });
    let low = MsisInput {
        alt_km: 50.0,
        ..input
    };
    c.bench_function("nrlmsise00 gtd7 50 km", |b| {
        b.iter(|| gtd7(black_box(&low), black_box(&daily)))
    });
    c.bench_function("exponential 505 km", |b| {
        b.iter(|| exponential_density_kgm3(black_box(505.0)))
    });
    let table = SpaceWeatherTable::from_celestrak_csv(include_str!(
        "../tests/data/space_weather/SW-All_2017-2019.csv"
    ))
    .expect("vendored file");
    let epoch = Epoch::from_gregorian_utc(2018, 1, 22, 13, 45, 0, 0);
    c.bench_function("space weather lookup (SW-All table)", |b| {
        b.iter(|| table.indices_at(black_box(epoch)))
    });
    let mut cache = DensityCache::new();
    cache.push(0, 4.0e-13).expect("knot");
    cache.push(10_000_000_000, 3.6e-13).expect("knot");
    c.bench_function("density cache interpolation", |b| {
        b.iter(|| cache.density_at(black_box(4_321_000_000)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
