//! The atmosphere runs in the step thread (at the orbit rate): after construction, a density
//! evaluation — NRLMSISE-00, the exponential model, the space-weather lookup in a file table and
//! the cache — must not allocate. Measured with a counting global allocator (per thread).

mod common;

use std::path::Path;

use adcs_hil::env::atmosphere::{
    exponential_density_kgm3, gtd7, gtd7d, Atmosphere, AtmosphereConfig, AtmospherePoint,
    DensityCache, MsisInput, Switches,
};
use adcs_hil::env::space_weather::SpaceWeatherSource;
use common::alloc::allocations;
use common::msis::case1_input;
use hifitime::Epoch;

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

#[test]
fn density_evaluation_does_not_allocate() {
    // construction (may allocate: reads the file)
    let mut cfg = AtmosphereConfig::default();
    cfg.space_weather.source = SpaceWeatherSource::CelestrakCsv;
    cfg.space_weather.file = Some("tests/data/space_weather/SW-All_2017-2019.csv".into());
    let atm = Atmosphere::from_config(&cfg, Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let input = case1_input();
    let mut cache = DensityCache::new();
    let t0 = Epoch::from_gregorian_utc(2018, 1, 22, 0, 0, 0, 0);

    let mut sum = 0.0;
    let n = allocations(|| {
        for k in 0..200_i32 {
            let alt = 5.0 * f64::from(k);
            let i = MsisInput {
                alt_km: alt,
                ..input
            };
            sum += gtd7d(&i, &Switches::all_on()).unwrap().rho_kgm3;
            sum += gtd7(&i, &Switches::storm()).unwrap().t_alt_k;
            sum += exponential_density_kgm3(alt).unwrap();
            let p = AtmospherePoint {
                epoch: t0 + hifitime::Unit::Minute * i64::from(k),
                lat_rad: 0.3,
                lon_rad: 1.0,
                h_m: 505e3,
                lon_sun_rad: 2.0,
                ut1_minus_utc_s: 0.0,
            };
            let rho = atm.density_kgm3(&p).unwrap();
            cache.push(i64::from(k) * 10_000_000_000, rho).unwrap();
            sum += cache
                .density_at(i64::from(k) * 10_000_000_000 - 5_000_000_000)
                .unwrap();
        }
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "{n} allocations in 200 evaluations");
}
