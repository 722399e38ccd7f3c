//! Weld hot-spot stress from beam stress resultants (DESIGN.md, "src/stress"):
//! the normal stress at a section point from `N`, `M2`, `M3` (the section's
//! `normal_stress`), times the stress concentration factor, optionally
//! combined with the shear from torsion and transverse forces, as the
//! stress history `core::fatigue` counts.

mod hot_spot;
mod shear;

pub use hot_spot::{HotSpot, SectionStressPoint};
pub use shear::{torsion_shear, transverse_shear};

#[cfg(test)]
mod tests;
