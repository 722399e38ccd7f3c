//! Padé approximants of a transport delay `exp(-s tau)` as first-order
//! state rows, for a valve command delay that is part of the model's
//! dynamics (linearisation, eigenvalues) instead of a shift of the input
//! signal (seed 003 valve dynamics: "saturation, transport delay and a
//! second order transfer function").
//!
//! - order 1: `(1 - s tau/2) / (1 + s tau/2) = -1 + 2 / (1 + s tau/2)`: state `w`,
//!   row `w' - (2/tau)(u - w)`, output `y = 2 w - u`;
//!   unit-step response `y = 1 - 2 exp(-2 t / tau)`.
//! - order 2: `(1 - s tau/2 + s^2 tau^2/12) / (1 + s tau/2 + s^2 tau^2/12) = 1 - s tau / D(s)`:
//!   states `z1 = z`, `z2 = z'` of `D(s) z = u`, rows `z1' - z2` and
//!   `z2' - (12/tau^2)(u - z1 - (tau/2) z2)`, output `y = u - tau z2`; the poles are
//!   `(-3 +- i sqrt 3) / tau`, unit-step response `y = 1 - 4 sqrt(3) exp(-3 t/tau) sin(sqrt(3) t/tau)`.

use crate::model::{LocalContribution, LocalState};

use super::error::{HydError, positive};

/// A Padé delay of order 1 or 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadeDelay {
    order: usize,
    tau: f64,
}

impl PadeDelay {
    /// Delay `tau` (s, > 0) approximated to `order` 1 or 2; `component` names the owner.
    pub fn new(component: &str, order: usize, tau: f64) -> Result<Self, HydError> {
        positive(component, "delay", tau)?;
        if !(1..=2).contains(&order) {
            return Err(HydError::InvalidParameter {
                component: component.into(),
                field: "delay.pade_order",
                value: order as f64,
                reason: "must be 1 or 2",
            });
        }
        Ok(Self { order, tau })
    }

    /// Number of state unknowns (= order).
    pub fn states(&self) -> usize {
        self.order
    }

    /// Output `y` at input `u` and the local states from index `at`, with `dy/d state`.
    pub fn output(&self, u: f64, at: usize, s: &LocalState) -> (f64, [f64; 2]) {
        match self.order {
            1 => (2.0 * s.u[at] - u, [2.0, 0.0]),
            _ => (u - self.tau * s.u[at + 1], [0.0, -self.tau]),
        }
    }

    /// Adds the state rows at local indices `at ..` for input `u`.
    pub fn add_rows(&self, u: f64, at: usize, s: &LocalState, out: &mut LocalContribution) {
        let tau = self.tau;
        if self.order == 1 {
            let w = s.u[at];
            out.residual[at] += s.v[at] - 2.0 / tau * (u - w);
            out.c[(at, at)] += 1.0;
            out.k[(at, at)] += 2.0 / tau;
        } else {
            let (z1, z2) = (s.u[at], s.u[at + 1]);
            out.residual[at] += s.v[at] - z2;
            out.c[(at, at)] += 1.0;
            out.k[(at, at + 1)] -= 1.0;
            let g = 12.0 / (tau * tau);
            out.residual[at + 1] += s.v[at + 1] - g * (u - z1 - 0.5 * tau * z2);
            out.c[(at + 1, at + 1)] += 1.0;
            out.k[(at + 1, at)] += g;
            out.k[(at + 1, at + 1)] += g * 0.5 * tau;
        }
    }
}
