//! Hydro-mechanical elements: the hydraulic cylinder (seed 000 ch. 2.6)
//! with its seal friction (LuGre or tanh/Stribeck), end-stop cushion and
//! leakage. It couples node translations, chamber pressures and the seal
//! bristle state in one element with exact Jacobians.

mod axis;
mod cylinder;
mod end_stop;
mod error;
mod friction;
mod geometry;
mod leakage;
mod limit_switch;
mod lugre;
mod tanh_friction;

#[cfg(test)]
mod regenerative_cycle_tests;
#[cfg(test)]
mod telescope_tests;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod transient_tests;

pub use cylinder::{Cylinder, CylinderConnection, CylinderPower, CylinderState, CylinderUnknowns};
pub use end_stop::{EndStop, EndStopForce};
pub use error::CylinderError;
pub use friction::{BristleRate, Friction, SealFriction};
pub use geometry::CylinderGeometry;
pub use leakage::Leakage;
pub use limit_switch::{LimitSwitch, SwitchWindow};
pub use lugre::LuGreFriction;
pub use tanh_friction::TanhFriction;
