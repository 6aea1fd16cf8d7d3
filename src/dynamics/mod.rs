//! Plant dynamics: attitude (paper eq. 1 / A15, A9), orbit (eq. 3), the environment at the
//! spacecraft and its disturbances (eq. 2 / 13, A16-A26), integrators.

pub mod attitude;
pub mod disturbances;
pub mod environment;
pub mod forces;
pub mod integrator;
pub mod kepler;
pub mod orbit;
pub mod plant;
pub mod spacecraft;
pub mod surfaces;
pub mod torque_budget;
