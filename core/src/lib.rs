//! Hydrotwin core: the physics and fatigue of hydraulically driven flexible
//! machines. No I/O: callers hand in machine descriptions and signals and get
//! back solutions, stresses and damage.
//!
//! Every unknown of a machine (node displacement, rotation vector component,
//! pressure, line-mode flow, spool position, seal bristle deflection,
//! multiplier) is one entry of one global vector; every element adds its part
//! of one global residual `R(u, v, a, t) = 0` and of its three Jacobians
//! (`K = dR/du`, `C = dR/dv`, `M = dR/da`). See [`model`].
//!
//! Stress histories become damage and remaining life in [`fatigue`].

pub mod coupled;
pub mod fatigue;
pub mod hyd;
pub mod machine;
pub mod math;
pub mod mech;
pub mod model;
pub mod solve;
pub mod stress;
pub mod twin;
pub mod units;
