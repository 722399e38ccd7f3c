//! The fluid of a description in SI: density, bulk modulus (constant, or
//! with entrained air at `kappa = 1.4`, seed 002) and kinematic viscosity.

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
    let bulk = if f.air_fraction > 0.0 {
        BulkModulus::EntrainedAir {
            oil,
            air_fraction: f.air_fraction,
            kappa: AIR_KAPPA,
        }
    } else {
        BulkModulus::Constant(oil)
    };
    Fluid::new(f.density_kg_m3, bulk, f.viscosity_cst * 1e-6)
}
