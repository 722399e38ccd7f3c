//! Energy balance of a run: the power and energy outputs of every element
//! ([`EnergyTerm`]) collected over the accepted solver steps.
//!
//! ```text
//! E_supplied - E_losses - dE_fluid = dE_kinetic + dE_potential + dE_strain + closure
//! ```
//!
//! - powers (supplied, losses, compression, transfer) are integrated with the
//!   trapezoidal rule over the states the meter sees (every accepted step in
//!   [`super::run`]);
//! - energies (kinetic, potential, strain, fluid) count by their change from
//!   the first to the last state;
//! - `dE_fluid` is the integrated compression power of every capacitance
//!   (`p (V/B) dp/dt`) plus the change of the fluid energy held in internal
//!   states (line modes, orifice fluid plugs).
//!
//! Every element's power outputs add up to its port power (residual times
//! pressure on node rows, times velocity on mechanical rows), and those sum
//! to zero over the machine at a converged state; what the closure then
//! shows is the integrator's own energy error (numerical dissipation of the
//! second-order scheme and the difference between the rate unknowns and the
//! true time derivatives over a step) and any energy term no element reports.

use crate::model::{EnergyTerm, Model};
use crate::solve::State;

/// One energy output of one element over a run.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyEntry {
    /// Element name.
    pub element: String,
    /// Output name (`power_loss`, `friction_power_loss`, `kinetic_energy`).
    pub output: String,
    /// What it is.
    pub term: EnergyTerm,
    /// Integral of a power, or change of an energy, over the run, J.
    pub joules: f64,
}

/// The energy balance over a run, J (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyBalance {
    /// First time seen, s.
    pub t_start_s: f64,
    /// Last time seen, s.
    pub t_end_s: f64,
    /// States integrated over.
    pub samples: usize,
    /// Every energy output of every element.
    pub entries: Vec<EnergyEntry>,
    /// Energy supplied (pumps), J.
    pub supplied_j: f64,
    /// Energy dissipated (orifices, valves, lines, friction, leakage, dampers), J.
    pub losses_j: f64,
    /// Change of the energy stored in the fluid (compression in
    /// capacitances plus line modes and orifice plugs), J.
    pub fluid_j: f64,
    /// Hydraulic energy turned into mechanical work by cylinders, J (informative).
    pub transfer_j: f64,
    /// Change of kinetic energy, J.
    pub kinetic_j: f64,
    /// Change of gravity potential energy, J.
    pub potential_j: f64,
    /// Change of strain energy, J.
    pub strain_j: f64,
    /// `supplied - losses - fluid - (kinetic + potential + strain)`, J.
    pub closure_j: f64,
}

impl EnergyBalance {
    /// Change of mechanical energy (kinetic + potential + strain), J.
    pub fn mechanical_j(&self) -> f64 {
        self.kinetic_j + self.potential_j + self.strain_j
    }

    /// Closure relative to the supplied energy (`closure / supplied`; NaN-free:
    /// infinite when nothing was supplied but the balance does not close).
    pub fn relative_closure(&self) -> f64 {
        relative(self.closure_j, self.supplied_j)
    }

    /// Sum of the entries of one term, J.
    pub fn total(&self, term: EnergyTerm) -> f64 {
        self.entries.iter().filter(|e| e.term == term).map(|e| e.joules).sum()
    }

    /// Sum of the entries of one element, one term, J.
    pub fn of_element(&self, element: &str, term: EnergyTerm) -> f64 {
        self.entries
            .iter()
            .filter(|e| e.term == term && e.element == element)
            .map(|e| e.joules)
            .sum()
    }
}

/// `x / of`, or 0 (both zero) or +-infinity (`of` zero).
fn relative(x: f64, of: f64) -> f64 {
    if of != 0.0 {
        x / of
    } else if x == 0.0 {
        0.0
    } else {
        f64::INFINITY.copysign(x)
    }
}

#[derive(Clone, Debug)]
struct Metered {
    element: usize,
    index: usize,
    term: EnergyTerm,
}

/// Collects the energy outputs of a model's elements over a sequence of
/// states (call [`EnergyMeter::record`] with every accepted step, in time order).
#[derive(Clone, Debug)]
pub struct EnergyMeter<'m> {
    model: &'m Model,
    terms: Vec<Metered>,
    /// Elements with at least one term, with the range of `terms` they own.
    elements: Vec<(usize, std::ops::Range<usize>)>,
    first: Option<(f64, Vec<f64>)>,
    last: Option<(f64, Vec<f64>)>,
    integrals: Vec<f64>,
    samples: usize,
    values: Vec<f64>,
}

impl<'m> EnergyMeter<'m> {
    /// A meter over every energy output of `model`'s elements.
    pub fn new(model: &'m Model) -> Self {
        let mut terms = Vec::new();
        let mut elements = Vec::new();
        for (e, el) in model.elements().iter().enumerate() {
            let start = terms.len();
            for (index, spec) in el.output_specs().iter().enumerate() {
                if let Some(term) = EnergyTerm::of(spec) {
                    terms.push(Metered {
                        element: e,
                        index,
                        term,
                    });
                }
            }
            if terms.len() > start {
                elements.push((e, start..terms.len()));
            }
        }
        let n = terms.len();
        Self {
            model,
            terms,
            elements,
            first: None,
            last: None,
            integrals: vec![0.0; n],
            samples: 0,
            values: vec![0.0; n],
        }
    }

    /// Adds a state: powers are integrated from the previous state by the
    /// trapezoidal rule; the first state is the reference of the energies.
    /// A state at the time of the previous one replaces it.
    pub fn record(&mut self, state: &State) {
        for (e, range) in &self.elements {
            let out = self.model.element_outputs(*e, state.t, &state.u, &state.v, &state.a);
            for k in range.clone() {
                self.values[k] = out[self.terms[k].index];
            }
        }
        match &mut self.last {
            Some((t_prev, prev)) => {
                let dt = state.t - *t_prev;
                for (k, m) in self.terms.iter().enumerate() {
                    if m.term.is_power() {
                        self.integrals[k] += 0.5 * dt * (prev[k] + self.values[k]);
                    }
                }
                *t_prev = state.t;
                prev.copy_from_slice(&self.values);
                if dt != 0.0 {
                    self.samples += 1;
                }
            }
            None => {
                self.first = Some((state.t, self.values.clone()));
                self.last = Some((state.t, self.values.clone()));
                self.samples = 1;
            }
        }
    }

    /// The balance so far (all zero before the first state).
    pub fn balance(&self) -> EnergyBalance {
        let (t0, v0) = self.first.clone().unwrap_or((0.0, vec![0.0; self.terms.len()]));
        let (t1, v1) = self.last.clone().unwrap_or((0.0, vec![0.0; self.terms.len()]));
        let elements = self.model.elements();
        let entries: Vec<EnergyEntry> = self
            .terms
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let el = &elements[m.element];
                EnergyEntry {
                    element: el.name().to_string(),
                    output: el.output_specs()[m.index].name.clone(),
                    term: m.term,
                    joules: if m.term.is_power() {
                        self.integrals[k]
                    } else {
                        v1[k] - v0[k]
                    },
                }
            })
            .collect();
        let sum = |terms: &[EnergyTerm]| -> f64 {
            entries
                .iter()
                .filter(|e| terms.contains(&e.term))
                .map(|e| e.joules)
                .sum()
        };
        let supplied_j = sum(&[EnergyTerm::SuppliedPower]);
        let losses_j = sum(&[EnergyTerm::PowerLoss]);
        let fluid_j = sum(&[EnergyTerm::CompressionPower, EnergyTerm::FluidEnergy]);
        let transfer_j = sum(&[EnergyTerm::TransferPower]);
        let kinetic_j = sum(&[EnergyTerm::KineticEnergy]);
        let potential_j = sum(&[EnergyTerm::PotentialEnergy]);
        let strain_j = sum(&[EnergyTerm::StrainEnergy]);
        EnergyBalance {
            t_start_s: t0,
            t_end_s: t1,
            samples: self.samples,
            entries,
            supplied_j,
            losses_j,
            fluid_j,
            transfer_j,
            kinetic_j,
            potential_j,
            strain_j,
            closure_j: supplied_j - losses_j - fluid_j - (kinetic_j + potential_j + strain_j),
        }
    }
}
