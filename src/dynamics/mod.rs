//! Plant dynamics: attitude (paper eq. 1 / A15, A9), orbit (eq. 3), disturbances, integrators.

pub mod attitude;
pub mod disturbances;
pub mod integrator;
pub mod kepler;
pub mod orbit;
pub mod plant;
pub mod spacecraft;
pub mod surface_forces;
pub mod surfaces;
