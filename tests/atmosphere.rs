//! The configured atmosphere: the TOML section, model selection, the inputs built at an epoch
//! (day of year, UT, local solar time, space weather), and out-of-range altitudes.

use std::path::Path;

use adcs_hil::env::atmosphere::{
    apparent_local_solar_time_h, exponential_density_kgm3, gtd7d, mean_local_solar_time_h, ApMode,
    Atmosphere, AtmosphereConfig, AtmosphereError, AtmosphereModelKind, AtmospherePoint,
    LocalSolarTimeMode, MsisError, MsisInput, Switches,
};
use adcs_hil::env::space_weather::{SpaceWeatherSource, SpaceWeatherTable};
use hifitime::Epoch;
use serde::Deserialize;

/// The `[atmosphere]` section of a file (other sections ignored; tests/config.rs checks the
/// whole file).
#[derive(Deserialize)]
struct Root {
    #[serde(default)]
    atmosphere: AtmosphereConfig,
}

#[test]
fn picsat_toml_section_is_the_default() {
    let text = include_str!("../hil-config/picsat.toml");
    let root: Root = toml::from_str(text).expect("parses");
    assert_eq!(root.atmosphere, AtmosphereConfig::default());
    assert!(root.atmosphere.validate().is_ok());
    // an empty section is the default too
    let root: Root = toml::from_str("[atmosphere]").unwrap();
    assert_eq!(root.atmosphere, AtmosphereConfig::default());
}

#[test]
fn unknown_keys_and_bad_values_are_refused() {
    assert!(toml::from_str::<Root>("[atmosphere]\nmodle = \"exponential\"").is_err());
    assert!(toml::from_str::<Root>("[atmosphere]\nmodel = \"jacchia\"").is_err());
    assert!(toml::from_str::<Root>("[atmosphere.space_weather]\nap = 4.0").is_err());
    let root: Root = toml::from_str(
        "[atmosphere]\nap_mode = \"storm\"\n[atmosphere.space_weather]\nap_daily = -4.0",
    )
    .unwrap();
    assert_eq!(root.atmosphere.ap_mode, ApMode::Storm);
    let errs = root.atmosphere.validate().unwrap_err();
    assert_eq!(errs.len(), 1);
    // relative to the section (the config loader prefixes `atmosphere.`)
    assert_eq!(errs[0].0, "space_weather.ap_daily");
    assert!(Atmosphere::from_config(&root.atmosphere, Path::new(".")).is_err());
}

fn point(epoch: Epoch, h_km: f64) -> AtmospherePoint {
    AtmospherePoint {
        epoch,
        lat_rad: 51.3_f64.to_radians(),
        lon_rad: (-123.0_f64).to_radians(),
        h_m: h_km * 1000.0,
        lon_sun_rad: 40.0_f64.to_radians(),
        ut1_minus_utc_s: 0.0,
    }
}

#[test]
fn density_with_constant_space_weather_and_mean_local_time() {
    let cfg = AtmosphereConfig {
        local_solar_time: LocalSolarTimeMode::Mean,
        ..AtmosphereConfig::default()
    };
    let atm = Atmosphere::from_config(&cfg, Path::new(".")).unwrap();
    // 2018-02-10T15:20:30 UTC: day 41, UT 55230 s
    let e = Epoch::from_gregorian_utc(2018, 2, 10, 15, 20, 30, 0);
    let p = point(e, 505.0);
    let input = atm.msis_input(&p).unwrap();
    let lon_deg = p.lon_rad.to_degrees();
    let want = MsisInput {
        doy: 41,
        ut_s: 55_230.0,
        alt_km: 505.0,
        lat_deg: p.lat_rad.to_degrees(),
        lon_deg,
        lst_h: 55_230.0 / 3600.0 + lon_deg / 15.0,
        f107a_sfu: 70.5,
        f107_sfu: 70.5,
        ap: [7.0; 7],
    };
    assert_eq!(input, want);
    let rho = atm.density_kgm3(&p).unwrap();
    assert_eq!(rho, gtd7d(&want, &Switches::all_on()).unwrap().rho_kgm3);
    // solar minimum, 505 km: a few 1e-13 kg/m^3
    assert!(rho > 5e-14 && rho < 1e-12, "{rho}");
}

#[test]
fn apparent_local_time_and_storm_mode_with_a_file() {
    let mut cfg = AtmosphereConfig {
        ap_mode: ApMode::Storm,
        ..AtmosphereConfig::default()
    };
    cfg.space_weather.source = SpaceWeatherSource::CelestrakCsv;
    cfg.space_weather.file = Some("tests/data/space_weather/SW-All_2017-2019.csv".into());
    let atm = Atmosphere::from_config(&cfg, Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let e = Epoch::from_gregorian_utc(2018, 1, 22, 1, 30, 0, 0);
    let p = point(e, 400.0);
    let input = atm.msis_input(&p).unwrap();
    let sw = SpaceWeatherTable::from_celestrak_csv(include_str!(
        "data/space_weather/SW-All_2017-2019.csv"
    ))
    .unwrap()
    .indices_at(e)
    .unwrap();
    assert_eq!(input.ap, sw.ap);
    assert_eq!((input.f107_sfu, input.f107a_sfu), (68.3, 71.4));
    assert_eq!(input.doy, 22);
    assert_eq!(input.ut_s, 5400.0);
    // apparent: 12 h + (−123° − 40°)/15 = 1.1333 h
    assert!((input.lst_h - (12.0 + (-163.0) / 15.0)).abs() < 1e-12);
    assert_eq!(
        input.lst_h,
        apparent_local_solar_time_h(p.lon_rad, p.lon_sun_rad)
    );
    let rho = atm.density_kgm3(&p).unwrap();
    assert_eq!(rho, gtd7d(&input, &Switches::storm()).unwrap().rho_kgm3);
    // outside the file: a typed error, not a NaN
    let late = point(Epoch::from_gregorian_utc(2021, 1, 1, 0, 0, 0, 0), 400.0);
    assert!(matches!(
        atm.density_kgm3(&late),
        Err(AtmosphereError::SpaceWeather(_))
    ));
}

#[test]
fn exponential_model_is_selectable() {
    let cfg = AtmosphereConfig {
        model: AtmosphereModelKind::Exponential,
        ..AtmosphereConfig::default()
    };
    let atm = Atmosphere::from_config(&cfg, Path::new(".")).unwrap();
    let p = point(Epoch::from_gregorian_utc(2018, 2, 10, 0, 0, 0, 0), 505.0);
    assert_eq!(
        atm.density_kgm3(&p).unwrap(),
        exponential_density_kgm3(505.0).unwrap()
    );
    // Vallado's static table (moderate activity) sits far above NRLMSISE-00 at solar minimum
    // at night (local time 1.1 h here): about 11x at 505 km, within the solar-cycle range
    let msis = Atmosphere::from_config(&AtmosphereConfig::default(), Path::new("."))
        .unwrap()
        .density_kgm3(&p)
        .unwrap();
    let ratio = atm.density_kgm3(&p).unwrap() / msis;
    assert!(ratio > 1.0 && ratio < 30.0, "{ratio}");
}

#[test]
fn altitude_out_of_range_through_the_atmosphere_is_an_error() {
    for model in [
        AtmosphereModelKind::Nrlmsise00,
        AtmosphereModelKind::Exponential,
    ] {
        let cfg = AtmosphereConfig {
            model,
            ..AtmosphereConfig::default()
        };
        let atm = Atmosphere::from_config(&cfg, Path::new(".")).unwrap();
        let e = Epoch::from_gregorian_utc(2018, 2, 10, 0, 0, 0, 0);
        for h_km in [-0.5, 1000.5, 36_000.0, f64::NAN] {
            match atm.density_kgm3(&point(e, h_km)) {
                Err(AtmosphereError::Model(MsisError::AltitudeOutOfRange { .. })) => {}
                other => panic!("{model:?} {h_km} km: {other:?}"),
            }
        }
        assert!(atm.density_kgm3(&point(e, 0.0)).unwrap() > 1.0);
        assert!(atm.density_kgm3(&point(e, 1000.0)).unwrap() > 0.0);
    }
}

#[test]
fn mean_local_time_formula() {
    assert_eq!(mean_local_solar_time_h(43_200.0, 90.0), 18.0);
    assert_eq!(mean_local_solar_time_h(0.0, -180.0), -12.0);
}
