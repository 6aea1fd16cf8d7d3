//! Environment models: gravity, geomagnetic field, atmosphere, ephemerides, eclipse, space weather;
//! the apparent direction of a star (aberration).

pub mod aberration;
pub mod atmosphere;
pub mod domain;
pub mod eclipse;
pub mod ephemeris;
pub mod gravity;
pub mod magnetic;
pub mod space_weather;
