//! Physical constants, each written once with its source. SI units; the unit is the suffix.
//!
//! Two values of the Earth's GM exist: EGM2008's (= JGM-3's, 3.986004415e14, used with the
//! EGM2008 field and by the Orekit reference runs) and WGS-84's (3.986004418e14). The simulator
//! uses only the first; the gravity-field file carries its own GM, read with the coefficients.

/// WGS-84 semi-major axis (equatorial radius), m (NIMA TR8350.2, 3rd ed., Table 3.1).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 inverse flattening 1/f (NIMA TR8350.2, Table 3.1).
pub const WGS84_INV_F: f64 = 298.257_223_563;
/// WGS-84 flattening f.
pub const WGS84_F: f64 = 1.0 / WGS84_INV_F;
/// WGS-84 semi-minor (polar) axis b = a (1 − f), m.
pub const WGS84_B_M: f64 = WGS84_A_M * (1.0 - WGS84_F);

/// Earth's gravitational parameter GM of EGM2008 (and JGM-3), m³ s⁻² (Pavlis et al. 2012,
/// EGM2008 model file header); also the value of the Orekit reference runs.
pub const GM_EARTH_EGM2008_M3S2: f64 = 3.986_004_415e14;
/// GM of the Sun, m³ s⁻² (JPL DE440, Park et al. 2021; the Orekit reference's value).
pub const GM_SUN_M3S2: f64 = 1.327_124_400_412_794_6e20;
/// GM of the Moon, m³ s⁻² (JPL DE440, Park et al. 2021; the Orekit reference's value).
pub const GM_MOON_M3S2: f64 = 4.902_800_118_457_551e12;

/// Nominal Earth rotation rate, rad s⁻¹: 2π · 1.00273781191135448 / 86400 (IERS Conventions
/// 2010, TN36 §5.4.4, the derivative of the Earth rotation angle eq. 5.15).
pub const OMEGA_EARTH_NOMINAL_RADPS: f64 = 7.292_115_146_706_979e-5;

/// Speed of light in vacuum, m s⁻¹ (exact by the SI definition of the metre, 17th CGPM 1983).
pub const SPEED_OF_LIGHT_MPS: f64 = 299_792_458.0;

/// Astronomical unit, m (IAU 2012 Resolution B2).
pub const AU_M: f64 = 149_597_870_700.0;
/// Nominal solar radius, m (IAU 2015 Resolution B3).
pub const SUN_RADIUS_M: f64 = 6.957e8;
/// Mean lunar radius, m (IAU WG on Cartographic Coordinates, Archinal et al. 2018).
pub const MOON_RADIUS_M: f64 = 1_737_400.0;

/// Solar radiation pressure at [`SRP_D_REF_M`], N m⁻²: ≈ 1367 W m⁻² / c (Montenbruck & Gill,
/// *Satellite Orbits*, 2000, §3.4; Orekit `SolarRadiationPressure`'s default).
pub const SRP_P_REF_NPM2: f64 = 4.56e-6;
/// Reference distance of [`SRP_P_REF_NPM2`], m (≈ 1 au; Orekit `SolarRadiationPressure`).
pub const SRP_D_REF_M: f64 = 1.495_978_7e11;

/// Arcseconds to radians.
pub const ARCSEC_TO_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);
