//! Plant dynamics: attitude (paper eq. 1 / A15, A9), orbit (eq. 3) and its forces, the ambient
//! at the spacecraft and its disturbance torques (eq. 2 / 13, A16-A26), integrators.

pub mod ambient;
pub mod attitude;
pub mod disturbances;
pub mod forces;
pub mod integrator;
pub mod kepler;
pub mod orbit;
pub mod plant;
pub mod spacecraft;
pub mod surfaces;
pub mod torque_budget;
