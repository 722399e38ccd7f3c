//! The fluid of a description in SI: density, bulk modulus (of the oil,
//! with entrained air at `kappa = 1.4`, seed 002) and kinematic viscosity.
//!
//! A file's fluid is always built with the entrained-air law, air fraction
//! zero included (the law is then the oil's constant modulus, to the bit):
//! its elements then report the air fraction among their parameters, so a
//! calibration can estimate air in the oil of a file that has none.

use super::super::hydraulics::FluidSpec;
use crate::hyd::{BulkModulus, Fluid, HydError};

/// Polytropic exponent of entrained air (adiabatic).
const AIR_KAPPA: f64 = 1.4;

/// Bulk modulus of the oil itself (no entrained air), Pa.
pub(super) fn oil_bulk_modulus(f: &FluidSpec) -> f64 {
    f.bulk_modulus_mpa * 1e6
}

/// The fluid of `f`, checked.
pub(super) fn fluid(f: &FluidSpec) -> Result<Fluid, HydError> {
    let oil = oil_bulk_modulus(f);
    let bulk = BulkModulus::EntrainedAir {
        oil,
        air_fraction: f.air_fraction,
        kappa: AIR_KAPPA,
    };
    Fluid::new(f.density_kg_m3, bulk, f.viscosity_cst * 1e-6)
}
