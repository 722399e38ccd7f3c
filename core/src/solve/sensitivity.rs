//! Forward sensitivities of a transient run, `s = du/dtheta` for model
//! parameters `theta` (issue "calibration"), carried along the time
//! integration.
//!
//! A step solves `R(u, v, a, t; theta) = 0` with the integrator's affine
//! relations `v = v* + c_v (u - u*)`, `a = a* + c_a (u - u*)` around a
//! predictor `(u*, v*, a*)` that is linear in the last accepted state and
//! the auxiliary rates ([`super::integrator`]). Differentiating by `theta`
//! with the step sequence held (the derivative of the discrete solution):
//!
//! ```text
//! s* = predictor applied to (s_n, s_v,n, s_a,n, s_w,n)
//! S d = -(dR/dtheta + K s* + C s_v* + M s_a*),   S = K + c_v C + c_a M
//! s = s* + d,   s_v = s_v* + c_v d,   s_a = s_a* + c_a d
//! ```
//!
//! with `K`, `C`, `M` at the converged state of the step. That iteration
//! matrix is assembled and factorised once per accepted step and then serves
//! every parameter (one solve each) and the next step's Newton iterations.
//! Prescribed unknowns do not depend on `theta` (`s = 0`). A rotation vector
//! rescaled between steps carries its sensitivities through the Jacobian of
//! the rescaling, taken as a central difference of that 12-entry map along
//! each sensitivity.

use crate::model::{Coefficients, EvalContext, LocalState, Model, ModelParameter, Order};

use super::error::SolveError;
use super::integrator::{FirstOrderParams, SecondOrderParams};
use super::newton::Newton;
use super::report::SolveReport;
use super::rotation::rescale_rotation_vector;
use super::state::State;

/// Relative size of the perturbation along a sensitivity for the
/// rescaling map's directional derivative.
const RESCALE_STEP: f64 = 1e-7;

/// Sensitivities of every unknown to each parameter, with their rates.
/// Each is stored column major: parameter `k`'s values are `[k n, (k+1) n)`.
#[derive(Clone, Debug)]
pub struct Sensitivities {
    parameters: Vec<ModelParameter>,
    n: usize,
    /// `du/dtheta_k`.
    u: Vec<f64>,
    /// `dv/dtheta_k`.
    v: Vec<f64>,
    /// `da/dtheta_k`.
    a: Vec<f64>,
    /// Sensitivity of the integrator's auxiliary rates.
    aux: Vec<f64>,
    /// The predicted sensitivities of a step, scratch.
    predicted: [Vec<f64>; 3],
    rhs: Vec<f64>,
    local: Vec<f64>,
    gathered: [Vec<f64>; 3],
}

/// Everything one step's update reads.
pub(crate) struct StepInputs<'a> {
    pub model: &'a Model,
    pub coefficients: &'a Coefficients,
    pub p2: &'a SecondOrderParams,
    pub p1: &'a FirstOrderParams,
    pub order: &'a [Order],
    pub h: f64,
    pub t_eval: f64,
    /// The converged state of the step.
    pub state: &'a State,
}

impl Sensitivities {
    /// Sensitivities of `model`'s unknowns to `parameters`, starting from
    /// `initial` (`[du, dv, da]` per parameter at the start time) or zero.
    /// Every term must name an element and one of its parameters.
    pub fn new(
        model: &Model,
        parameters: Vec<ModelParameter>,
        initial: Option<Vec<[Vec<f64>; 3]>>,
    ) -> Result<Self, SolveError> {
        let n = model.len();
        for p in &parameters {
            for term in &p.terms {
                let Some(element) = model.elements().get(term.element) else {
                    return Err(SolveError::InvalidInput(format!(
                        "parameter {} refers to element {}, but the model has {}",
                        p.name,
                        term.element,
                        model.elements().len()
                    )));
                };
                let weight_ok = term.weight.is_none_or(|w| w.signal().0 < model.signals.len());
                if term.parameter >= element.parameter_specs().len() || !term.factor.is_finite() || !weight_ok {
                    return Err(SolveError::InvalidInput(format!(
                        "parameter {} refers to parameter {} of element {}, which reports {}",
                        p.name,
                        term.parameter,
                        element.name(),
                        element.parameter_specs().len()
                    )));
                }
            }
        }
        let np = parameters.len();
        let (mut u, mut v, mut a) = (vec![0.0; n * np], vec![0.0; n * np], vec![0.0; n * np]);
        if let Some(s) = initial {
            if s.len() != np || s.iter().any(|x| x.iter().any(|y| y.len() != n)) {
                return Err(SolveError::InvalidInput(format!(
                    "initial sensitivities must give {np} parameters x {n} unknowns"
                )));
            }
            for (k, [su, sv, sa]) in s.into_iter().enumerate() {
                u[k * n..(k + 1) * n].copy_from_slice(&su);
                v[k * n..(k + 1) * n].copy_from_slice(&sv);
                a[k * n..(k + 1) * n].copy_from_slice(&sa);
            }
        }
        let specs = model.unknowns.specs();
        let aux = (0..n * np)
            .map(|g| match specs[g % n.max(1)].order {
                Order::Second => a[g],
                Order::First => v[g],
                Order::Algebraic => 0.0,
            })
            .collect();
        Ok(Self {
            parameters,
            n,
            u,
            v,
            a,
            aux,
            predicted: [vec![0.0; n * np], vec![0.0; n * np], vec![0.0; n * np]],
            rhs: vec![0.0; n * np],
            local: Vec::new(),
            gathered: [Vec::new(), Vec::new(), Vec::new()],
        })
    }

    /// The parameters, in order.
    pub fn parameters(&self) -> &[ModelParameter] {
        &self.parameters
    }

    fn column(x: &[f64], n: usize, k: usize) -> &[f64] {
        &x[k * n..(k + 1) * n]
    }

    /// `du/dtheta_k` of every unknown at the last accepted state.
    pub fn du(&self, k: usize) -> &[f64] {
        Self::column(&self.u, self.n, k)
    }

    /// `dv/dtheta_k` of every unknown at the last accepted state.
    pub fn dv(&self, k: usize) -> &[f64] {
        Self::column(&self.v, self.n, k)
    }

    /// `da/dtheta_k` of every unknown at the last accepted state.
    pub fn da(&self, k: usize) -> &[f64] {
        Self::column(&self.a, self.n, k)
    }

    /// Advances every sensitivity over an accepted step (module docs): one
    /// pass over the elements and one multi-column solve for the parameters
    /// that are not dormant (see [`Self::dormant`]).
    pub(crate) fn advance(
        &mut self,
        step: &StepInputs,
        newton: &mut Newton,
        report: &mut SolveReport,
    ) -> Result<(), SolveError> {
        let StepInputs {
            model,
            coefficients,
            p2,
            p1,
            order,
            h,
            t_eval,
            state,
        } = *step;
        newton
            .factorize_at(model, t_eval, [&state.u, &state.v, &state.a], coefficients, report)
            .map_err(|f| f.into_error(model, state.t))?;
        let n = self.n;
        let np = self.parameters.len();
        // a sensitivity that is zero and not driven this step stays zero
        // (a lift's mass before it is picked up): only the others are carried
        let active: Vec<usize> = (0..np).filter(|&k| !self.dormant(k, model, t_eval)).collect();
        let na = active.len();
        if na == 0 {
            return Ok(());
        }
        let ctx = EvalContext {
            t: t_eval,
            signals: &model.signals,
        };
        // scratch columns are compact: column j holds parameter active[j]
        let [pu, pv, pa] = &mut self.predicted;
        for (j, &k) in active.iter().enumerate() {
            for i in 0..n {
                let (g, c) = (k * n + i, j * n + i);
                let (su, sv, sa, w) = (self.u[g], self.v[g], self.a[g], self.aux[g]);
                (pu[c], pv[c], pa[c]) = match order[i] {
                    Order::Second => (
                        su + h * sv + h * h * (0.5 - p2.beta) * w,
                        sv + h * (1.0 - p2.gamma) * w,
                        (p2.alpha_m * w - p2.alpha_f * sa) / (1.0 - p2.alpha_f),
                    ),
                    Order::First => (su + h * w, (w - p1.alpha_f * sv) / (1.0 - p1.alpha_f), 0.0),
                    Order::Algebraic => (su, 0.0, 0.0),
                };
            }
        }
        let m = na * n;
        let rhs = &mut self.rhs[..m];
        rhs.fill(0.0);
        newton
            .asm
            .add_products_many(model, [&pu[..m], &pv[..m], &pa[..m]], na, rhs);
        for (j, &k) in active.iter().enumerate() {
            for term in &self.parameters[k].terms {
                let weight = term.weight.map_or(1.0, |w| w.at(&model.signals, t_eval));
                if weight == 0.0 {
                    continue;
                }
                let element = &model.elements()[term.element];
                let ids = element.unknowns();
                for (g, x) in self.gathered.iter_mut().zip([&state.u, &state.v, &state.a]) {
                    g.clear();
                    g.extend(ids.iter().map(|id| x[id.0]));
                }
                self.local.clear();
                self.local.resize(ids.len(), 0.0);
                let [gu, gv, ga] = &self.gathered;
                let local_state = LocalState { u: gu, v: gv, a: ga };
                element.parameter_residual(&ctx, &local_state, term.parameter, &mut self.local);
                for (id, d) in ids.iter().zip(&self.local) {
                    if !newton.asm.is_replaced(id.0) {
                        rhs[j * n + id.0] += weight * term.factor * d;
                    }
                }
            }
        }
        let specs = model.unknowns.specs();
        for j in 0..na {
            for i in 0..n {
                let c = j * n + i;
                rhs[c] = if newton.asm.is_replaced(i) {
                    // prescribed: the row is (u_i - g) / scale_i, so d = -s*
                    -pu[c] / specs[i].scale
                } else {
                    -rhs[c]
                };
            }
        }
        if !newton.solve_many_unscaled(rhs, na) || rhs.iter().any(|x| !x.is_finite()) {
            let j = (0..na)
                .find(|&j| rhs[j * n..(j + 1) * n].iter().any(|x| !x.is_finite()))
                .unwrap_or(0);
            return Err(SolveError::NotFinite {
                time: state.t,
                unknown: format!("(sensitivity to {})", self.parameters[active[j]].name),
            });
        }
        let d = &*rhs;
        for (j, &k) in active.iter().enumerate() {
            for i in 0..n {
                let (g, c) = (k * n + i, j * n + i);
                let (su_old, w_old) = (self.u[g], self.aux[g]);
                self.u[g] = pu[c] + d[c];
                self.v[g] = pv[c] + coefficients.v[i] * d[c];
                self.a[g] = pa[c] + coefficients.a[i] * d[c];
                self.aux[g] = match order[i] {
                    Order::Second => d[c] / (p2.beta * h * h),
                    Order::First => (self.u[g] - su_old - h * (1.0 - p1.gamma) * w_old) / (p1.gamma * h),
                    Order::Algebraic => 0.0,
                };
            }
        }
        Ok(())
    }

    /// True when sensitivity `k` is zero with its rates and no term of its
    /// parameter acts at `t` (every term weighted by a signal that is zero
    /// there): the step leaves it zero.
    fn dormant(&self, k: usize, model: &Model, t: f64) -> bool {
        let n = self.n;
        let range = k * n..(k + 1) * n;
        let zero = |x: &[f64]| x[range.clone()].iter().all(|&v| v == 0.0);
        self.parameters[k]
            .terms
            .iter()
            .all(|term| term.weight.is_some_and(|w| w.at(&model.signals, t) == 0.0))
            && zero(&self.u)
            && zero(&self.v)
            && zero(&self.a)
            && zero(&self.aux)
    }

    /// Carries the sensitivities of rotation vector `idx` through its
    /// rescaling at the pre-rescaling values `(psi, v, a, aux)`.
    pub(crate) fn rescale(&mut self, idx: [usize; 3], before: [[f64; 3]; 4]) {
        let n = self.n;
        for k in 0..self.parameters.len() {
            let at = |x: &[f64]| idx.map(|i| x[k * n + i]);
            let s = [at(&self.u), at(&self.v), at(&self.a), at(&self.aux)];
            let size = s.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            if size == 0.0 {
                continue;
            }
            let theta = before[0].iter().map(|x| x * x).sum::<f64>().sqrt();
            let eps = RESCALE_STEP * theta.max(1.0) / size;
            let mapped = |sign: f64| {
                let mut x = before;
                for (xr, sr) in x.iter_mut().zip(&s) {
                    for c in 0..3 {
                        xr[c] += sign * eps * sr[c];
                    }
                }
                let [mut psi, mut v, mut a, aux] = x;
                let mut extra = [aux];
                rescale_rotation_vector(&mut psi, &mut v, &mut a, &mut extra);
                [psi, v, a, extra[0]]
            };
            let (plus, minus) = (mapped(1.0), mapped(-1.0));
            for c in 0..3 {
                let g = k * n + idx[c];
                self.u[g] = (plus[0][c] - minus[0][c]) / (2.0 * eps);
                self.v[g] = (plus[1][c] - minus[1][c]) / (2.0 * eps);
                self.a[g] = (plus[2][c] - minus[2][c]) / (2.0 * eps);
                self.aux[g] = (plus[3][c] - minus[3][c]) / (2.0 * eps);
            }
        }
    }
}
