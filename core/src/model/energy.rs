//! The energy terms an element can report among its outputs, so an energy
//! balance over a run can find them by name (see `twin::energy_balance`).
//!
//! Powers are rates an element exchanges with the rest of the machine
//! (supplied, dissipated, stored in fluid compressibility, passed from the
//! hydraulics to the structure); energies are state functions whose change
//! over a run is what counts (kinetic, gravity potential, strain, fluid
//! energy stored in line modes or a moving fluid plug).
//!
//! For every element the powers and energy rates add up to its port power,
//! the sum over its node pressure rows of `residual * p` plus over its
//! mechanical rows of `residual * velocity`:
//!
//! ```text
//! port power = -supplied + losses + compression + d/dt(kinetic + potential + strain + fluid)
//! ```
//!
//! (the transfer power is informative: it cancels inside a cylinder, whose
//! chamber rows take `p A v` that its force rows give to the structure).

use super::element::OutputSpec;

/// One kind of energy output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EnergyTerm {
    /// Power put into the machine (a pump's `dp Q`), W.
    SuppliedPower,
    /// Power dissipated (orifices, valves, line friction, seal friction, leakage), W.
    PowerLoss,
    /// Rate of fluid compression energy in a capacitance, `p (V/B) dp/dt`, W.
    CompressionPower,
    /// Hydraulic power turned into mechanical power, `(p_A A_A - p_B A_B) dx/dt`, W.
    TransferPower,
    /// Kinetic energy of structural masses, J.
    KineticEnergy,
    /// Gravity potential energy relative to the reference geometry, J.
    PotentialEnergy,
    /// Elastic strain energy, J.
    StrainEnergy,
    /// Energy stored in moving or compressed fluid described by internal
    /// states (line modes, the fluid plug of an inertial orifice), J.
    FluidEnergy,
}

impl EnergyTerm {
    /// Every term.
    pub const ALL: [EnergyTerm; 8] = [
        EnergyTerm::SuppliedPower,
        EnergyTerm::PowerLoss,
        EnergyTerm::CompressionPower,
        EnergyTerm::TransferPower,
        EnergyTerm::KineticEnergy,
        EnergyTerm::PotentialEnergy,
        EnergyTerm::StrainEnergy,
        EnergyTerm::FluidEnergy,
    ];

    /// The output name (or name suffix, after `_`) that marks the term.
    pub fn output_name(self) -> &'static str {
        match self {
            EnergyTerm::SuppliedPower => "supplied_power",
            EnergyTerm::PowerLoss => "power_loss",
            EnergyTerm::CompressionPower => "compression_power",
            EnergyTerm::TransferPower => "transfer_power",
            EnergyTerm::KineticEnergy => "kinetic_energy",
            EnergyTerm::PotentialEnergy => "potential_energy",
            EnergyTerm::StrainEnergy => "strain_energy",
            EnergyTerm::FluidEnergy => "fluid_energy",
        }
    }

    /// SI unit: `W` for powers, `J` for energies.
    pub fn unit(self) -> &'static str {
        if self.is_power() { "W" } else { "J" }
    }

    /// True for a power (integrated over time), false for a state energy
    /// (its change counts).
    pub fn is_power(self) -> bool {
        matches!(
            self,
            EnergyTerm::SuppliedPower
                | EnergyTerm::PowerLoss
                | EnergyTerm::CompressionPower
                | EnergyTerm::TransferPower
        )
    }

    /// The output spec named after the term alone (`power_loss`, W).
    pub fn spec(self) -> OutputSpec {
        OutputSpec::new(self.output_name(), self.unit())
    }

    /// The output spec `{what}_{term}` (`friction_power_loss`, W), for an
    /// element that reports the same term for several parts.
    pub fn spec_of(self, what: &str) -> OutputSpec {
        OutputSpec::new(format!("{what}_{}", self.output_name()), self.unit())
    }

    /// The term an output spec reports, if any: its name is the term's name
    /// or ends in `_` and the term's name, and its unit is the term's unit.
    pub fn of(spec: &OutputSpec) -> Option<EnergyTerm> {
        EnergyTerm::ALL.into_iter().find(|t| {
            let base = t.output_name();
            spec.unit == t.unit()
                && (spec.name == base
                    || spec
                        .name
                        .strip_suffix(base)
                        .is_some_and(|head| head.ends_with('_') && head.len() > 1))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names and units round-trip; a prefixed name is recognised, a wrong
    /// unit or a name that only contains the term is not.
    #[test]
    fn energy_terms_are_recognised_by_name_and_unit() {
        for t in EnergyTerm::ALL {
            assert_eq!(EnergyTerm::of(&t.spec()), Some(t));
            assert_eq!(EnergyTerm::of(&t.spec_of("friction")), Some(t));
        }
        assert_eq!(EnergyTerm::of(&OutputSpec::new("power_loss", "J")), None);
        assert_eq!(EnergyTerm::of(&OutputSpec::new("xpower_loss", "W")), None);
        assert_eq!(EnergyTerm::of(&OutputSpec::new("power_loss_a", "W")), None);
        assert_eq!(EnergyTerm::of(&OutputSpec::new("flow", "m3/s")), None);
    }
}
