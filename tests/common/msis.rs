//! NRLMSISE-00 inputs shared by the atmosphere tests.

use adcs_hil::env::atmosphere::MsisInput;

/// Test case 1 of the NRLMSISE-00 C release (Brodowski, DOCUMENTATION): day 172, 29000 s UT,
/// 400 km, 60° N 70° W, 16 h local solar time, F10.7 = F10.7a = 150 sfu, Ap 4.
pub fn case1_input() -> MsisInput {
    MsisInput {
        doy: 172,
        ut_s: 29000.0,
        alt_km: 400.0,
        lat_deg: 60.0,
        lon_deg: -70.0,
        lst_h: 16.0,
        f107a_sfu: 150.0,
        f107_sfu: 150.0,
        ap: [4.0; 7],
    }
}
