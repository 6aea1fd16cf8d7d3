//! Piecewise exponential atmosphere (Vallado, *Fundamentals of Astrodynamics and Applications*,
//! 4th ed., §8.6.2 and Table 8-4): ρ = ρ₀ exp(−(h − h₀)/H) with the base altitude h₀, nominal
//! density ρ₀ and scale height H of the band that contains h. Static, no solar or geomagnetic
//! dependence: the cheap option, and a sanity bound for NRLMSISE-00.

use super::nrlmsise00::{MSIS_MAX_ALT_KM, MSIS_MIN_ALT_KM};
use super::MsisError;

/// Vallado 4th ed. Table 8-4: (base altitude h₀ km, nominal density ρ₀ kg m⁻³, scale height H
/// km). Band i covers h₀ᵢ ≤ h < h₀ᵢ₊₁; the last row (1000 km) is used at exactly 1000 km.
#[rustfmt::skip]
const TABLE_8_4: [(f64, f64, f64); 28] = [
    (0.0,    1.225,     7.249),
    (25.0,   3.899e-2,  6.349),
    (30.0,   1.774e-2,  6.682),
    (40.0,   3.972e-3,  7.554),
    (50.0,   1.057e-3,  8.382),
    (60.0,   3.206e-4,  7.714),
    (70.0,   8.770e-5,  6.549),
    (80.0,   1.905e-5,  5.799),
    (90.0,   3.396e-6,  5.382),
    (100.0,  5.297e-7,  5.877),
    (110.0,  9.661e-8,  7.263),
    (120.0,  2.438e-8,  9.473),
    (130.0,  8.484e-9,  12.636),
    (140.0,  3.845e-9,  16.149),
    (150.0,  2.070e-9,  22.523),
    (180.0,  5.464e-10, 29.740),
    (200.0,  2.789e-10, 37.105),
    (250.0,  7.248e-11, 45.546),
    (300.0,  2.418e-11, 53.628),
    (350.0,  9.518e-12, 53.298),
    (400.0,  3.725e-12, 58.515),
    (450.0,  1.585e-12, 60.828),
    (500.0,  6.967e-13, 63.822),
    (600.0,  1.454e-13, 71.835),
    (700.0,  3.614e-14, 88.667),
    (800.0,  1.170e-14, 124.64),
    (900.0,  5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
];

/// Density of the exponential model at geodetic altitude `alt_km`, kg m⁻³. The domain is the
/// same as NRLMSISE-00's (0..=1000 km); outside it, [`MsisError::AltitudeOutOfRange`].
pub fn exponential_density_kgm3(alt_km: f64) -> Result<f64, MsisError> {
    if !(alt_km.is_finite() && (MSIS_MIN_ALT_KM..=MSIS_MAX_ALT_KM).contains(&alt_km)) {
        return Err(MsisError::AltitudeOutOfRange { alt_km });
    }
    // last band whose base altitude is <= alt (table is ascending; alt >= 0 = first base)
    let i = TABLE_8_4.partition_point(|row| row.0 <= alt_km) - 1;
    let (h0, rho0, h_scale) = TABLE_8_4[i];
    Ok(rho0 * (-(alt_km - h0) / h_scale).exp()) // Vallado 4th ed. §8.6.2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_bases_return_the_nominal_density() {
        for (h0, rho0, _) in TABLE_8_4 {
            let rho = exponential_density_kgm3(h0).unwrap();
            assert!((rho - rho0).abs() <= 1e-15 * rho0, "{h0}: {rho} vs {rho0}");
        }
    }

    #[test]
    fn inside_a_band_it_decays_with_the_scale_height() {
        // 505 km (PicSat): band 500 km, H = 63.822 km
        let rho = exponential_density_kgm3(505.0).unwrap();
        let expect = 6.967e-13 * (-5.0_f64 / 63.822).exp();
        assert!((rho - expect).abs() <= 1e-15 * expect);
    }

    #[test]
    fn bands_join_continuously_and_decrease() {
        // A transcription error in Table 8-4 would show as a jump at a band boundary: the
        // published table joins to within 0.14 % (at 25 km).
        for w in TABLE_8_4.windows(2) {
            let (h0, rho0, h_scale) = w[0];
            let left = rho0 * (-(w[1].0 - h0) / h_scale).exp();
            let right = exponential_density_kgm3(w[1].0).unwrap();
            assert!((right / left - 1.0).abs() < 2e-3, "jump at {} km", w[1].0);
            let mid = exponential_density_kgm3(0.5 * (h0 + w[1].0)).unwrap();
            assert!(mid < rho0 && mid > left);
        }
    }

    #[test]
    fn out_of_range_rejected() {
        assert!(exponential_density_kgm3(-1.0).is_err());
        assert!(exponential_density_kgm3(1000.5).is_err());
        assert!(exponential_density_kgm3(f64::NAN).is_err());
    }
}
