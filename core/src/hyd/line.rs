//! Transmission line: modal models of the dissipative (frequency-dependent
//! friction) line, seed 000 ch. 2.4 after Mäkinen, Piché & Ellman (2000).
//!
//! Line of length `L`, inner radius `r0`; wave time `T = L / c0`, friction
//! number `eps = 8 nu L / (r0^2 c0)`, impedance `Z0 = rho c0 / (pi r0^2)`,
//! normalised Laplace variable `sigma = T s`. Each mode `i` has the
//! denominator `sigma^2 + eps_i sigma + omega_i^2` (eq. 75-76) with
//!
//! `omega_i = a_i - sqrt(a_i eps) / 4 + eps / 16`,
//! `eps_i = sqrt(a_i eps) / 2 + eps / 8`,
//!
//! where `a_i` are the lossless eigenvalues of the model's boundary
//! conditions, and Riemann window factors `w_i = sin(b_i) / b_i` (eq. 77).
//! The `eps / 8` term of `eps_i` is the one Hankel's expansion of the exact
//! operator gives (`Gamma = sigma + sqrt(eps sigma / 8) + eps / 8 + ...`);
//! the test `modal_damping_constant_against_exact_poles` settles it against
//! the exact poles.
//!
//! The line ends are pressure nodes. At a *volume* end the node has a
//! capacitance of its own (a [`super::volume::FixedVolume`], a cylinder
//! chamber) and the line takes its flow from the node row. At an *orifice*
//! end the node is a zero-volume junction fed by orifices; the line adds an
//! algebraic unknown, the flow into the line at that end, whose row ties the
//! node pressure to the line's end pressure. The two end kinds select the model:
//!
//! | end a | end b | model | inputs | modes `a_i` |
//! |---|---|---|---|---|
//! | volume | volume | P-model (eq. 81-83) | pressures | `i pi`, plus the flow mode 0 |
//! | orifice | orifice | Q-model (eq. 78-80) | flows | `i pi`, plus the pressure mode 0 |
//! | volume | orifice | PQ-model (eq. 84-87) | pressure a, flow b | `(2i - 1) pi / 2` |
//!
//! Every model matches the exact line at zero frequency: the steady
//! pressure drop is Hagen-Poiseuille, `Z0 eps Q = 128 mu L Q / (pi d^4)`.
//! The Q-model does it through the constant `b_n` of eq. 77 in its odd-mode
//! numerators, the P-model through its friction-damped flow mode 0, the
//! PQ-model through `b_1` of eq. 87 in its pressure output and two static
//! feed-through terms (see [`TransmissionLine`]).

use nalgebra::DMatrix;

use crate::model::{
    Element, EnergyTerm, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, ParameterSpec,
    UnknownId, Unknowns,
};

use super::error::{HydError, positive};
use super::fluid::{Fluid, P_ATM};

/// How a line end is connected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndKind {
    /// The node has a volume (capacitance) of its own; the pressure is the input.
    Volume,
    /// The node is a zero-volume junction of orifices; the flow is the input.
    Orifice,
}

/// One end of a line: a pressure-node unknown and how it is connected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineEnd {
    /// The pressure unknown of the end node.
    pub node: UnknownId,
    /// The kind of connection.
    pub kind: EndKind,
}

/// The modal model a pair of end kinds selects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineModel {
    /// Pressures in, flows out.
    P,
    /// Flows in, pressures out.
    Q,
    /// Pressure at end a in, flow at end b in; flow at a and pressure at b out.
    PQ,
}

/// Geometry, fluid and discretisation of a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineParams {
    /// Length, m.
    pub length: f64,
    /// Inner radius, m.
    pub radius: f64,
    /// Number of modes (>= 1).
    pub modes: usize,
    /// Riemann windowing of the modal gains (eq. 77).
    pub window: bool,
    /// Gauge pressure at which the line takes the fluid's bulk modulus
    /// (its wave speed and impedance), Pa. The modal model is linear: with
    /// entrained air the modulus falls steeply toward vacuum (28 MPa at 0
    /// bar gauge with 0.5 % air), so a line is linearised at its working
    /// pressure, not at the tank's.
    pub reference_pressure: f64,
}

/// Derived constants of a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineConstants {
    /// Speed of sound, m/s.
    pub c0: f64,
    /// Wave time `L / c0`, s.
    pub t: f64,
    /// Friction number `8 nu L / (r0^2 c0)`.
    pub eps: f64,
    /// Impedance `rho c0 / (pi r0^2)`, Pa s/m^3.
    pub z0: f64,
}

impl LineConstants {
    /// Constants of a line with `fluid` (modulus at the line's reference pressure).
    pub fn new(p: &LineParams, fluid: &Fluid) -> Self {
        Self::with_loss(p, fluid, 1.0)
    }

    /// The same with the friction number scaled by `loss_factor`.
    pub fn with_loss(p: &LineParams, fluid: &Fluid, loss_factor: f64) -> Self {
        let c0 = fluid.speed_of_sound(p.reference_pressure);
        Self {
            c0,
            t: p.length / c0,
            eps: loss_factor * 8.0 * fluid.viscosity * p.length / (p.radius * p.radius * c0),
            z0: fluid.density * c0 / (std::f64::consts::PI * p.radius * p.radius),
        }
    }
}

/// Modal frequency `omega_i` and damping `eps_i` for lossless eigenvalue `a`
/// (seed 000 eq. 76).
pub fn modal_frequency_and_damping(a: f64, eps: f64) -> (f64, f64) {
    let r = (a * eps).sqrt();
    (
        a - r / 4.0 + MODAL_FREQUENCY_CONSTANT * eps,
        r / 2.0 + MODAL_DAMPING_CONSTANT * eps,
    )
}

/// The constant `c` of `eps_i = sqrt(a_i eps) / 2 + c eps` (eq. 76).
pub const MODAL_DAMPING_CONSTANT: f64 = 1.0 / 8.0;

/// The constant `f` of `omega_i = a_i - sqrt(a_i eps) / 4 + f eps` (eq. 76 prints 1/16;
/// the exact poles give 1/32, see the module docs).
pub const MODAL_FREQUENCY_CONSTANT: f64 = 1.0 / 32.0;

/// The linear state-space form of a modal line in normalised time:
/// `T dx/dt = A x + B u`, `y = Cm x + D u + E du/dt`, inputs `u` and outputs
/// `y` ordered (end a, end b). Exposed for verification and docs.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalStateSpace {
    /// Which model.
    pub model: LineModel,
    /// State matrix (normalised).
    pub a: DMatrix<f64>,
    /// Input matrix (normalised).
    pub b: DMatrix<f64>,
    /// Output matrix.
    pub c: DMatrix<f64>,
    /// Feed-through.
    pub d: DMatrix<f64>,
    /// Field of each state (pressure-like or flow-like).
    pub fields: Vec<Field>,
}

fn window(beta: f64, on: bool) -> f64 {
    if on { beta.sin() / beta } else { 1.0 }
}

impl ModalStateSpace {
    /// Builds the model for `n` modes.
    pub fn new(model: LineModel, n: usize, win: bool, k: &LineConstants) -> Self {
        let (eps, z0) = (k.eps, k.z0);
        let pi = std::f64::consts::PI;
        match model {
            LineModel::Q => {
                // states: p0, then (p_i, rho_i); u = (Q_a, Q_b) inflows; y = (P_a, P_b)
                let ns = 1 + 2 * n;
                let mut a = DMatrix::zeros(ns, ns);
                let mut b = DMatrix::zeros(ns, 2);
                let mut c = DMatrix::zeros(2, ns);
                b[(0, 0)] = z0;
                b[(0, 1)] = z0;
                c[(0, 0)] = 1.0;
                c[(1, 0)] = 1.0;
                let modes: Vec<(f64, f64, f64)> = (1..=n)
                    .map(|i| {
                        let ai = i as f64 * pi;
                        let (w, e) = modal_frequency_and_damping(ai, eps);
                        (w, e, window(i as f64 * pi / (n as f64 + 1.0), win))
                    })
                    .collect();
                let odd_sum: f64 = modes.iter().step_by(2).map(|(w, _, wi)| wi / (w * w)).sum();
                let bn = 1.0 / (8.0 * odd_sum);
                for (idx, &(w, e, wi)) in modes.iter().enumerate() {
                    let i = idx + 1;
                    let s = if i % 2 == 0 { 1.0 } else { -1.0 };
                    let (p, r) = (1 + 2 * idx, 2 + 2 * idx);
                    a[(p, p)] = -e;
                    a[(p, r)] = 1.0;
                    a[(r, p)] = -w * w;
                    b[(p, 0)] = 2.0 * z0 * wi;
                    b[(p, 1)] = 2.0 * z0 * wi * s;
                    if i % 2 == 1 {
                        b[(r, 0)] = 2.0 * z0 * wi * eps * bn;
                        b[(r, 1)] = 2.0 * z0 * wi * eps * bn * s;
                    }
                    c[(0, p)] = 1.0;
                    c[(1, p)] = s;
                }
                Self {
                    model,
                    a,
                    b,
                    c,
                    d: DMatrix::zeros(2, 2),
                    fields: vec![Field::Pressure; ns],
                }
            }
            LineModel::P => {
                // states: q0, then (q_i, phi_i); u = (P_a, P_b); y = (Q_a, Q_b) inflows
                let ns = 1 + 2 * n;
                let mut a = DMatrix::zeros(ns, ns);
                let mut b = DMatrix::zeros(ns, 2);
                let mut c = DMatrix::zeros(2, ns);
                a[(0, 0)] = -eps;
                b[(0, 0)] = 1.0 / z0;
                b[(0, 1)] = -1.0 / z0;
                c[(0, 0)] = 1.0;
                c[(1, 0)] = -1.0;
                for idx in 0..n {
                    let i = idx + 1;
                    let (w, e) = modal_frequency_and_damping(i as f64 * pi, eps);
                    let wi = window(i as f64 * pi / (n as f64 + 1.0), win);
                    let s = if i % 2 == 1 { 1.0 } else { -1.0 };
                    let (q, f) = (1 + 2 * idx, 2 + 2 * idx);
                    a[(q, q)] = -e;
                    a[(q, f)] = 1.0;
                    a[(f, q)] = -w * w;
                    b[(q, 0)] = 2.0 * wi / z0;
                    b[(q, 1)] = 2.0 * wi * s / z0;
                    c[(0, q)] = 1.0;
                    c[(1, q)] = s;
                }
                Self {
                    model,
                    a,
                    b,
                    c,
                    d: DMatrix::zeros(2, 2),
                    fields: vec![Field::Flow; ns],
                }
            }
            LineModel::PQ => {
                // states (P~_i, eta_i); u = (P_a, Q_b); y = (Q_a, P_b)
                let ns = 2 * n;
                let mut a = DMatrix::zeros(ns, ns);
                let mut b = DMatrix::zeros(ns, 2);
                let mut c = DMatrix::zeros(2, ns);
                let modes: Vec<(f64, f64, f64)> = (1..=n)
                    .map(|i| {
                        let ai = (2 * i - 1) as f64 * pi / 2.0;
                        let (w, e) = modal_frequency_and_damping(ai, eps);
                        (w, e, window((2 * i - 1) as f64 * pi / (2.0 * n as f64 + 1.0), win))
                    })
                    .collect();
                let b1 = 1.0 / (2.0 * modes.iter().map(|(w, _, wi)| wi / (w * w)).sum::<f64>());
                let sech_dc: f64 = modes
                    .iter()
                    .enumerate()
                    .map(|(idx, (w, _, wi))| if idx % 2 == 0 { 2.0 * wi / w } else { -2.0 * wi / w })
                    .sum();
                for (idx, &(w, e, wi)) in modes.iter().enumerate() {
                    let s = if idx % 2 == 0 { 1.0 } else { -1.0 };
                    let (p, q) = (2 * idx, 2 * idx + 1);
                    a[(p, q)] = s * z0 * w;
                    a[(q, p)] = -s * w / z0;
                    a[(q, q)] = -e;
                    b[(p, 1)] = 2.0 * z0 * wi;
                    b[(q, 0)] = 2.0 * wi / z0;
                    c[(0, q)] = 1.0;
                    c[(1, p)] = 1.0;
                    c[(1, q)] = s * z0 * (e - b1 * eps) / w;
                }
                let dres = 1.0 - sech_dc;
                let d = DMatrix::from_row_slice(2, 2, &[0.0, -dres, dres, 0.0]);
                let mut fields = Vec::with_capacity(ns);
                for _ in 0..n {
                    fields.push(Field::Pressure);
                    fields.push(Field::Flow);
                }
                Self {
                    model,
                    a,
                    b,
                    c,
                    d,
                    fields,
                }
            }
        }
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// Weights `W_i` of the stored fluid energy `E = sum W_i x_i^2 / 2`
    /// (compression plus flow kinetic energy of the line in modal form).
    ///
    /// With `V / B = T / Z0` and the window factors `w_i` of the modal input
    /// gains, the modal equations give `dE/dt = P_a Q_a + P_b Q_b - losses`:
    /// Q-model `E = (T / 2 Z0) (p0^2 + sum (p_i^2 + rho_i^2 / omega_i^2) / (2 w_i))`,
    /// P-model `E = (T Z0 / 2) (q0^2 + sum (q_i^2 + phi_i^2 / omega_i^2) / (2 w_i))`,
    /// PQ-model `E = (T / 4 Z0) sum (P_i^2 + Z0^2 eta_i^2) / w_i`.
    /// The losses are the mode damping (`eps_i p_i^2 / (2 Z0 w_i)` and
    /// alike, and `eps q0^2 Z0` of the P-model's flow mode) and the static
    /// corrections (the `b_n` gains of the Q-model, the `b_1` output term of
    /// the PQ-model), which the line's loss output takes up.
    pub fn storage_weights(&self, k: &LineConstants) -> Vec<f64> {
        let (t, z0) = (k.t, k.z0);
        let n = self.states();
        let mut w = vec![0.0; n];
        match self.model {
            LineModel::Q | LineModel::P => {
                let unit = if self.model == LineModel::Q { t / z0 } else { t * z0 };
                w[0] = unit;
                for idx in 0..(n - 1) / 2 {
                    let (x, y) = (1 + 2 * idx, 2 + 2 * idx);
                    let omega2 = -self.a[(y, x)];
                    // input gain 2 Z0 w_i (Q) or 2 w_i / Z0 (P) from end a
                    let win = if self.model == LineModel::Q {
                        self.b[(x, 0)] / (2.0 * z0)
                    } else {
                        self.b[(x, 0)] * z0 / 2.0
                    };
                    w[x] = 0.5 * unit / win;
                    w[y] = 0.5 * unit / (win * omega2);
                }
            }
            LineModel::PQ => {
                for idx in 0..n / 2 {
                    // input gain 2 w_i / Z0 of the eta row from end a
                    let win = self.b[(2 * idx + 1, 0)] * z0 / 2.0;
                    w[2 * idx] = 0.5 * t / (z0 * win);
                    w[2 * idx + 1] = 0.5 * t * z0 / win;
                }
            }
        }
        w
    }
}

/// A transmission line between two end nodes, modal model chosen by the
/// end kinds (see the module docs).
///
/// Local unknowns: `[node_a, node_b, (flow_a), (flow_b), states...]` where
/// the end-flow unknowns exist at orifice ends. The equations are linear
/// (the line is linearised at zero gauge pressure), so `K` and `C` are
/// computed once.
///
/// Rows: state rows `dx/dt - (A x + B u) / T` (divided by `Z0` for
/// pressure-like states, so every row is in flow units); at a volume end the node
/// row gets `+Q_in` (the flow the line takes out of the node, from the
/// output `y`); at an orifice end the node row gets `+Q_end` and the
/// `Q_end` row is `(p_node - y) / Z0`.
#[derive(Clone, Debug)]
pub struct TransmissionLine {
    name: String,
    ids: Vec<UnknownId>,
    ss: ModalStateSpace,
    consts: LineConstants,
    params: LineParams,
    /// Swapped: end a of the user is end b of the PQ model.
    swapped: bool,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    /// Non-zero entries `(row, col, value)` of `k` and `c` (the evaluation loop).
    k_nz: Vec<(usize, usize, f64)>,
    c_nz: Vec<(usize, usize, f64)>,
    /// Local indices of the end flows (orifice ends).
    flow_index: [Option<usize>; 2],
    /// Weights of the stored fluid energy per modal state ([`ModalStateSpace::storage_weights`]).
    storage: Vec<f64>,
    /// The fluid, loss factor and parameter derivatives of the matrices.
    derivatives: LineDerivatives,
}

impl TransmissionLine {
    /// A line between `a` and `b`; adds its modal states (and end flows at
    /// orifice ends) to `unknowns`, named `{name}.x{i}`, `{name}.qa`, `{name}.qb`.
    pub fn new(
        name: impl Into<String>,
        unknowns: &mut Unknowns,
        params: LineParams,
        fluid: &Fluid,
        a: LineEnd,
        b: LineEnd,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let comp = format!("line {name}");
        positive(&comp, "length", params.length)?;
        positive(&comp, "radius", params.radius)?;
        if !(params.reference_pressure.is_finite() && params.reference_pressure > -P_ATM) {
            return Err(HydError::InvalidParameter {
                component: comp,
                field: "reference_pressure",
                value: params.reference_pressure,
                reason: "must be a gauge pressure above vacuum",
            });
        }
        if params.modes == 0 || params.modes > 64 {
            return Err(HydError::InvalidParameter {
                component: comp,
                field: "modes",
                value: params.modes as f64,
                reason: "must be between 1 and 64",
            });
        }
        let consts = LineConstants::new(&params, fluid);
        let (model, swapped) = match (a.kind, b.kind) {
            (EndKind::Volume, EndKind::Volume) => (LineModel::P, false),
            (EndKind::Orifice, EndKind::Orifice) => (LineModel::Q, false),
            (EndKind::Volume, EndKind::Orifice) => (LineModel::PQ, false),
            (EndKind::Orifice, EndKind::Volume) => (LineModel::PQ, true),
        };
        let ss = ModalStateSpace::new(model, params.modes, params.window, &consts);
        // ends in model order (model end 0, model end 1)
        let ends = if swapped { [b, a] } else { [a, b] };
        let mut ids = vec![ends[0].node, ends[1].node];
        let mut flow_index = [None, None];
        for (j, end) in ends.iter().enumerate() {
            if end.kind == EndKind::Orifice {
                flow_index[j] = Some(ids.len());
                let tag = if (j == 0) != swapped { "qa" } else { "qb" };
                ids.push(unknowns.add(format!("{name}.{tag}"), Order::Algebraic, Field::Flow, 1e-4));
            }
        }
        let x0 = ids.len();
        for (i, f) in ss.fields.iter().enumerate() {
            let scale = if *f == Field::Pressure { 1e6 } else { 1e-4 };
            ids.push(unknowns.add(format!("{name}.x{i}"), Order::First, *f, scale));
        }
        let n = ids.len();
        let (k, c) = line_matrices(&ss, &consts, flow_index, x0, n);
        let derivatives = LineDerivatives::new(&params, fluid, 1.0, model, flow_index, x0, n);
        let (k_nz, c_nz) = (nonzeros(&k), nonzeros(&c));
        let storage = ss.storage_weights(&consts);
        Ok(Self {
            name,
            ids,
            ss,
            consts,
            params,
            swapped,
            k,
            c,
            k_nz,
            c_nz,
            flow_index,
            storage,
            derivatives,
        })
    }

    /// The same line with its friction number scaled by `loss_factor` (> 0):
    /// a calibration knob for line losses beyond the laminar law (fittings,
    /// bends, hose wall).
    pub fn with_loss_factor(self, loss_factor: f64) -> Result<Self, HydError> {
        positive(&format!("line {}", self.name), "loss_factor", loss_factor)?;
        Ok(self.rebuilt(&self.derivatives.fluid.clone(), loss_factor))
    }

    /// The loss factor (1: the laminar friction of eq. 75-76).
    pub fn loss_factor(&self) -> f64 {
        self.derivatives.loss_factor
    }

    /// The line with another fluid or loss factor (same unknowns).
    fn rebuilt(&self, fluid: &Fluid, loss_factor: f64) -> Self {
        let consts = LineConstants::with_loss(&self.params, fluid, loss_factor);
        let ss = ModalStateSpace::new(self.ss.model, self.params.modes, self.params.window, &consts);
        let n = self.ids.len();
        let x0 = n - ss.states();
        let (k, c) = line_matrices(&ss, &consts, self.flow_index, x0, n);
        Self {
            storage: ss.storage_weights(&consts),
            derivatives: LineDerivatives::new(&self.params, fluid, loss_factor, ss.model, self.flow_index, x0, n),
            k_nz: nonzeros(&k),
            c_nz: nonzeros(&c),
            k,
            c,
            ss,
            consts,
            ..self.clone()
        }
    }

    /// The modal model in use.
    pub fn model(&self) -> LineModel {
        self.ss.model
    }

    /// The state-space form.
    pub fn state_space(&self) -> &ModalStateSpace {
        &self.ss
    }

    /// Derived constants.
    pub fn constants(&self) -> &LineConstants {
        &self.consts
    }

    /// Parameters.
    pub fn params(&self) -> &LineParams {
        &self.params
    }

    /// Inner volume `pi r0^2 L`, m^3.
    pub fn volume(&self) -> f64 {
        std::f64::consts::PI * self.params.radius.powi(2) * self.params.length
    }

    /// Flows into the line at the user's ends a and b, m^3/s.
    fn end_flows(&self, s: &LocalState) -> [f64; 2] {
        let mut q = [0.0; 2];
        let x0 = self.ids.len() - self.ss.states();
        for j in 0..2 {
            q[j] = match self.flow_index[j] {
                Some(fj) => s.u[fj],
                None => {
                    let mut y = 0.0;
                    for r in x0..self.ids.len() {
                        y += self.k[(j, r)] * s.u[r];
                    }
                    for col in 0..x0 {
                        y += self.k[(j, col)] * s.u[col] + self.c[(j, col)] * s.v[col];
                    }
                    y
                }
            };
        }
        if self.swapped { [q[1], q[0]] } else { q }
    }

    /// Stored fluid energy `sum W_i x_i^2 / 2` and its rate, J and W.
    fn stored_energy(&self, s: &LocalState) -> (f64, f64) {
        let x0 = self.ids.len() - self.ss.states();
        let mut e = 0.0;
        let mut rate = 0.0;
        for (i, w) in self.storage.iter().enumerate() {
            let (x, dx) = (s.u[x0 + i], s.v[x0 + i]);
            e += 0.5 * w * x * x;
            rate += w * x * dx;
        }
        (e, rate)
    }

    /// Port power `p_a Q_a + p_b Q_b` with the end node pressures and the
    /// flows into the line, W.
    fn port_power(&self, s: &LocalState) -> f64 {
        let q = self.end_flows(s);
        let (pa, pb) = if self.swapped {
            (s.u[1], s.u[0])
        } else {
            (s.u[0], s.u[1])
        };
        pa * q[0] + pb * q[1]
    }
}

/// The constant `K` and `C` of a line's rows (see [`TransmissionLine`]):
/// `n` local unknowns, modal states from `x0`, end flows at `flow_index`.
fn line_matrices(
    ss: &ModalStateSpace,
    consts: &LineConstants,
    flow_index: [Option<usize>; 2],
    x0: usize,
    n: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let ns = ss.states();
    let mut k = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    // input j is the node pressure (volume end) or the end flow (orifice end)
    let input_col = |j: usize| flow_index[j].unwrap_or(j);
    for r in 0..ns {
        // pressure-like state rows are divided by Z0 so that every row of
        // the line is in flow units (the LU then sees balanced rows)
        let w = if ss.fields[r] == Field::Pressure {
            1.0 / consts.z0
        } else {
            1.0
        };
        c[(x0 + r, x0 + r)] += w;
        for s in 0..ns {
            k[(x0 + r, x0 + s)] -= w * ss.a[(r, s)] / consts.t;
        }
        for j in 0..2 {
            k[(x0 + r, input_col(j))] -= w * ss.b[(r, j)] / consts.t;
        }
    }
    for j in 0..2 {
        match flow_index[j] {
            None => {
                // node row += y_j
                for s in 0..ns {
                    k[(j, x0 + s)] += ss.c[(j, s)];
                }
                for i in 0..2 {
                    k[(j, input_col(i))] += ss.d[(j, i)];
                }
            }
            Some(fj) => {
                k[(j, fj)] += 1.0;
                // (p_node - y_j) / Z0
                k[(fj, j)] += 1.0 / consts.z0;
                for s in 0..ns {
                    k[(fj, x0 + s)] -= ss.c[(j, s)] / consts.z0;
                }
                for i in 0..2 {
                    k[(fj, input_col(i))] -= ss.d[(j, i)] / consts.z0;
                }
            }
        }
    }
    (k, c)
}

/// Non-zero entries `(row, col, value)` of a matrix.
fn nonzeros(m: &DMatrix<f64>) -> Vec<(usize, usize, f64)> {
    let mut v = Vec::new();
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if m[(i, j)] != 0.0 {
                v.push((i, j, m[(i, j)]));
            }
        }
    }
    v
}

/// Relative step of the central differences of a line's constant matrices
/// by its parameters.
const PARAMETER_STEP: f64 = 1e-5;

/// `dK/dtheta` and `dC/dtheta` of a line for each of its parameters (the
/// fluid's, then the loss factor). The matrices are closed forms of `c0`,
/// `eps` and `Z0` through the modal constants of eq. 76-87; they are
/// differenced once at construction (central, relative step 1e-5, so the
/// truncation and rounding errors are about 1e-10 of the entries). The rows
/// are linear in the state, so `dR/dtheta = dK/dtheta u + dC/dtheta v`
/// holds exactly given those matrices.
#[derive(Clone, Debug)]
struct LineDerivatives {
    fluid: Fluid,
    loss_factor: f64,
    k: Vec<Vec<(usize, usize, f64)>>,
    c: Vec<Vec<(usize, usize, f64)>>,
}

impl LineDerivatives {
    fn new(
        params: &LineParams,
        fluid: &Fluid,
        loss_factor: f64,
        model: LineModel,
        flow_index: [Option<usize>; 2],
        x0: usize,
        n: usize,
    ) -> Self {
        let matrices = |fluid: &Fluid, loss: f64| {
            let consts = LineConstants::with_loss(params, fluid, loss);
            let ss = ModalStateSpace::new(model, params.modes, params.window, &consts);
            line_matrices(&ss, &consts, flow_index, x0, n)
        };
        let nf = fluid.parameter_specs().len();
        let (mut dk, mut dc) = (Vec::new(), Vec::new());
        for p in 0..=nf {
            let theta = if p < nf { fluid.parameter_value(p) } else { loss_factor };
            let h = PARAMETER_STEP * theta.abs().max(1e-3);
            let moved = |value: f64| {
                if p < nf {
                    fluid.with_parameter(p, value).map(|f| matrices(&f, loss_factor))
                } else {
                    Some(matrices(fluid, value))
                }
            };
            let (k, c) = match (moved(theta + h), moved(theta - h)) {
                (Some((kp, cp)), Some((km, cm))) => ((kp - km) / (2.0 * h), (cp - cm) / (2.0 * h)),
                _ => (DMatrix::zeros(n, n), DMatrix::zeros(n, n)),
            };
            dk.push(nonzeros(&k));
            dc.push(nonzeros(&c));
        }
        Self {
            fluid: *fluid,
            loss_factor,
            k: dk,
            c: dc,
        }
    }
}

impl Element for TransmissionLine {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        for &(i, j, x) in &self.k_nz {
            out.residual[i] += x * s.u[j];
            out.k[(i, j)] += x;
        }
        for &(i, j, x) in &self.c_nz {
            out.residual[i] += x * s.v[j];
            out.c[(i, j)] += x;
        }
    }
    fn evaluate_residual(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        for &(i, j, x) in &self.k_nz {
            out.residual[i] += x * s.u[j];
        }
        for &(i, j, x) in &self.c_nz {
            out.residual[i] += x * s.v[j];
        }
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("flow_a", "m3/s"),
            OutputSpec::new("flow_b", "m3/s"),
            EnergyTerm::FluidEnergy.spec(),
            EnergyTerm::PowerLoss.spec(),
        ]
    }
    /// End flows into the line; the stored fluid energy of the modes; the
    /// power lost in the line, port power minus the rate of stored energy.
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let q = self.end_flows(s);
        out[0] = q[0];
        out[1] = q[1];
        let (e, rate) = self.stored_energy(s);
        out[2] = e;
        out[3] = self.port_power(s) - rate;
    }
    /// The fluid's parameters ([`Fluid::parameter_specs`]), then `loss_factor`.
    fn parameter_specs(&self) -> Vec<ParameterSpec> {
        let mut specs = self.derivatives.fluid.parameter_specs();
        specs.push(ParameterSpec::new("loss_factor", "1"));
        specs
    }
    fn parameter_value(&self, k: usize) -> f64 {
        let d = &self.derivatives;
        let nf = d.fluid.parameter_specs().len();
        if k < nf {
            d.fluid.parameter_value(k)
        } else {
            d.loss_factor
        }
    }
    fn with_parameter(&self, k: usize, value: f64) -> Option<Box<dyn Element>> {
        let d = &self.derivatives;
        let nf = d.fluid.parameter_specs().len();
        if k < nf {
            let fluid = d.fluid.with_parameter(k, value)?;
            Some(Box::new(self.rebuilt(&fluid, d.loss_factor)))
        } else {
            (value.is_finite() && value > 0.0).then(|| Box::new(self.rebuilt(&d.fluid, value)) as Box<dyn Element>)
        }
    }
    fn parameter_residual(&self, _ctx: &EvalContext, s: &LocalState, k: usize, out: &mut [f64]) {
        for &(i, j, x) in &self.derivatives.k[k] {
            out[i] += x * s.u[j];
        }
        for &(i, j, x) in &self.derivatives.c[k] {
            out[i] += x * s.v[j];
        }
    }
}
