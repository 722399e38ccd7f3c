//! Natural frequencies and damping ratios of the whole coupled system
//! linearised about a state (structure, cylinders and hydraulics together).
//!
//! The linearised residual `M da + C dv + K du = 0` mixes second-order
//! unknowns `s` (rows carry mass), first-order unknowns `f` (rows carry
//! capacitance) and algebraic unknowns `g` (no rates). With the state
//! `z = [u_s, v_s, u_f]` the unknown rates `[a_s, v_f]` and the algebraic
//! values `u_g` follow from one square solve
//!
//! ```text
//! [M_:s  C_:f  K_:g] [a_s; v_f; u_g] = -[K_:s  C_:s  K_:f] z
//! ```
//!
//! which gives `dz/dt = A z`; the eigenvalues `lambda` of `A` give the
//! natural frequency `|lambda| / 2 pi` and the damping ratio
//! `-Re(lambda) / |lambda|`. Prescribed unknowns are held (zero perturbation).
//!
//! `A` mixes metres, radians, pascals and line states: its entries span
//! twenty decades (4.6e14 for cmm-lift). It is balanced first
//! ([`crate::math::balance`]); unbalanced, the eigenvalue error `eps ||A||`
//! (~5 1/s there) gave undamped and slow modes positive real parts the model
//! does not have (cmm-lift "-0.11 at 7.3 Hz", fig17-circuit "-0.24").
//! What is left is sorted by [`ModeKind`], against the round-off of the
//! balanced matrix `delta = n eps max|A'|`:
//!
//! - a real part within `delta` of zero is zero (an undamped mode has
//!   damping ratio 0, not -1e-13);
//! - an eigenvalue with `|lambda| <= sqrt(eps max|A'|)` is [`ModeKind::Neutral`]:
//!   an eigenvalue 0, computed as a tiny number of either sign (a double
//!   zero, as a mechanism without stiffness gives, splits into `+-sqrt(delta)`).
//!   It is a direction along a family of equilibria, not a vibration: the
//!   first-order states carry a conserved quantity (the oil volume trapped in
//!   a closed chamber, which pressure and piston position both describe; the
//!   LuGre bristle deflection at rest, `dz/dt = v`, an integrator), or a body
//!   has no stiffness in some direction. [`Mode::carried_by`] names the
//!   unknowns its eigenvector moves.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::linearize::linearize;
use super::state::State;
use crate::math::balance::{Balanced, balance};
use crate::model::{Model, Order};

/// What an eigenvalue is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// A complex pair with `Re(lambda) <= 0`: a vibration, damped or undamped.
    Oscillatory,
    /// A real, negative eigenvalue: a motion or pressure that dies out
    /// without oscillating (damping ratio 1).
    Decaying,
    /// `Re(lambda) > 0` beyond round-off: the equilibrium is unstable.
    Growing,
    /// An eigenvalue 0 within round-off: a family of equilibria (a conserved
    /// quantity or a direction without stiffness), neither growing nor decaying.
    Neutral,
}

/// One eigenvalue of the linearised system (one per complex-conjugate pair).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Undamped natural frequency `|lambda| / 2 pi`, Hz (0 for a neutral mode).
    pub frequency_hz: f64,
    /// Damping ratio `-Re(lambda) / |lambda|`: 1 for a decaying real
    /// eigenvalue, 0 for an undamped vibration, negative only for a growing
    /// mode; 0 for a neutral mode, where it is not defined.
    pub damping_ratio: f64,
    /// Real part of the eigenvalue, 1/s (0 when within round-off of 0).
    pub eigenvalue_re: f64,
    /// Imaginary part of the eigenvalue (>= 0), rad/s.
    pub eigenvalue_im: f64,
    /// True for a complex pair (an oscillation), false for a real eigenvalue.
    pub oscillatory: bool,
    /// What the eigenvalue is.
    pub kind: ModeKind,
    /// For a neutral mode, the unknowns its eigenvector moves most (relative
    /// to their scales), largest first; empty for the other kinds.
    pub carried_by: Vec<String>,
}

/// The modes and the bounds they were sorted by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Every mode, lowest frequency first.
    pub modes: Vec<Mode>,
    /// Round-off of an eigenvalue, 1/s: `n eps max|A'|` of the balanced
    /// state matrix `A'`; real parts within it are taken as 0.
    pub round_off_rad_s: f64,
    /// Eigenvalues up to this modulus are [`ModeKind::Neutral`], 1/s:
    /// `sqrt(eps max|A'|)`, the spread of a computed double zero.
    pub neutral_below_rad_s: f64,
}

/// How many unknowns [`Mode::carried_by`] names.
const CARRIERS: usize = 4;

/// Why modes could not be computed.
#[derive(Debug, Error, PartialEq)]
pub enum ModesError {
    /// A free unknown has no mass (second order), no capacitance (first order)
    /// or no stiffness (algebraic): its rate or value is undetermined.
    #[error("the linearised system is singular: unknown {unknown} has no {what} in any row")]
    Singular {
        /// Name of the unknown.
        unknown: String,
        /// What is missing (mass, capacitance, stiffness).
        what: &'static str,
    },
    /// The combined mass/capacitance/stiffness matrix cannot be inverted.
    #[error("the linearised system is singular (mass, capacitance and constraint matrix not invertible)")]
    SingularSystem,
    /// The state cannot be linearised (wrong length, not finite).
    #[error("cannot linearise: {0}")]
    State(String),
}

/// Dense `K = dR/du`, `C = dR/dv`, `M = dR/da` of every unknown at a state
/// (prescribed rows and columns included, as the elements give them); for
/// small models and tests.
pub fn dense_jacobians(
    model: &Model,
    t: f64,
    u: &[f64],
    v: &[f64],
    a: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = model.len();
    let (mut k, mut c, mut m) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    model.for_each_contribution(t, u, v, a, |_, ids, local| {
        for (li, gi) in ids.iter().enumerate() {
            for (lj, gj) in ids.iter().enumerate() {
                k[(gi.0, gj.0)] += local.k[(li, lj)];
                c[(gi.0, gj.0)] += local.c[(li, lj)];
                m[(gi.0, gj.0)] += local.m[(li, lj)];
            }
        }
    });
    (k, c, m)
}

/// The linearised system in first-order form `dz/dt = A z`, `z = [u_s, v_s, u_f]`.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// The state matrix.
    pub a: DMatrix<f64>,
    /// Global indices of the second-order unknowns `u_s` (and so of `v_s`).
    pub second_order: Vec<usize>,
    /// Global indices of the first-order unknowns `u_f`.
    pub first_order: Vec<usize>,
}

/// The state matrix of the model linearised at a state.
pub fn state_matrix(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<StateSpace, ModesError> {
    let state = State {
        t,
        u: u.to_vec(),
        v: v.to_vec(),
        a: a.to_vec(),
    };
    let lin = linearize(model, &state).map_err(|e| ModesError::State(e.to_string()))?;
    // K, C, M over the free unknowns; position p in `free` is row/column p
    let (k, c, m) = lin.free_dense();
    let specs = model.unknowns.specs();
    let free = &lin.free;
    let of = |order: Order| -> Vec<usize> { (0..free.len()).filter(|&p| specs[free[p]].order == order).collect() };
    let (s, f, g) = (of(Order::Second), of(Order::First), of(Order::Algebraic));
    let (ns, nf) = (s.len(), f.len());
    let nfree = free.len();
    // G = [M_:s  C_:f  K_:g] over the free rows
    let mut gm = DMatrix::zeros(nfree, nfree);
    let columns: Vec<(usize, &DMatrix<f64>, &'static str)> = s
        .iter()
        .map(|&j| (j, &m, "mass"))
        .chain(f.iter().map(|&j| (j, &c, "capacitance")))
        .chain(g.iter().map(|&j| (j, &k, "stiffness")))
        .collect();
    for (col, &(j, mat, what)) in columns.iter().enumerate() {
        let mut any = false;
        for row in 0..nfree {
            gm[(row, col)] = mat[(row, j)];
            any |= mat[(row, j)] != 0.0;
        }
        if !any {
            return Err(ModesError::Singular {
                unknown: specs[free[j]].name.clone(),
                what,
            });
        }
    }
    // H = -[K_:s  C_:s  K_:f]
    let nz = 2 * ns + nf;
    let mut h = DMatrix::zeros(nfree, nz);
    for row in 0..nfree {
        for (col, &j) in s.iter().enumerate() {
            h[(row, col)] = -k[(row, j)];
            h[(row, ns + col)] = -c[(row, j)];
        }
        for (col, &j) in f.iter().enumerate() {
            h[(row, 2 * ns + col)] = -k[(row, j)];
        }
    }
    let lu = gm.lu();
    let x = lu.solve(&h).ok_or(ModesError::SingularSystem)?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(ModesError::SingularSystem);
    }
    let mut am = DMatrix::zeros(nz, nz);
    for r in 0..ns {
        am[(r, ns + r)] = 1.0;
    }
    for r in 0..ns {
        for col in 0..nz {
            am[(ns + r, col)] = x[(r, col)];
        }
    }
    for r in 0..nf {
        for col in 0..nz {
            am[(2 * ns + r, col)] = x[(ns + r, col)];
        }
    }
    Ok(StateSpace {
        a: am,
        second_order: s.iter().map(|&p| free[p]).collect(),
        first_order: f.iter().map(|&p| free[p]).collect(),
    })
}

/// All modes of the model linearised at a state, lowest frequency first.
pub fn linearized_modes(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<Vec<Mode>, ModesError> {
    Ok(linearized_spectrum(model, t, u, v, a)?.modes)
}

/// All modes of the model linearised at a state, with the bounds that sorted
/// them into kinds (see the module documentation).
pub fn linearized_spectrum(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<Spectrum, ModesError> {
    let space = state_matrix(model, t, u, v, a)?;
    let n = space.a.nrows();
    if n == 0 {
        return Ok(Spectrum {
            modes: Vec::new(),
            round_off_rad_s: 0.0,
            neutral_below_rad_s: 0.0,
        });
    }
    let balanced = balance(&space.a);
    let size = balanced.matrix.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let round_off = n as f64 * f64::EPSILON * size;
    let neutral_below = (f64::EPSILON * size).sqrt().max(round_off);
    let eig = balanced.matrix.complex_eigenvalues();
    // one of each conjugate pair (the real Schur form gives real eigenvalues an exact zero imaginary part)
    let mut modes: Vec<Mode> = eig
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| {
            if l.norm() <= neutral_below {
                return Mode {
                    frequency_hz: 0.0,
                    damping_ratio: 0.0,
                    eigenvalue_re: 0.0,
                    eigenvalue_im: 0.0,
                    oscillatory: false,
                    kind: ModeKind::Neutral,
                    carried_by: Vec::new(),
                };
            }
            let re = if l.re.abs() <= round_off { 0.0 } else { l.re };
            let modulus = re.hypot(l.im);
            let oscillatory = l.im > round_off.max(1e-9 * modulus);
            let kind = if re > 0.0 {
                ModeKind::Growing
            } else if oscillatory {
                ModeKind::Oscillatory
            } else {
                ModeKind::Decaying
            };
            Mode {
                frequency_hz: modulus / (2.0 * std::f64::consts::PI),
                // + 0.0 turns the -0.0 of an undamped mode into 0
                damping_ratio: -re / modulus + 0.0,
                eigenvalue_re: re,
                eigenvalue_im: if oscillatory { l.im } else { 0.0 },
                oscillatory,
                kind,
                carried_by: Vec::new(),
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let neutral = modes.iter().filter(|m| m.kind == ModeKind::Neutral).count();
    let mut basis = neutral_basis(&balanced, neutral, neutral_below).into_iter();
    for mode in modes.iter_mut().filter(|m| m.kind == ModeKind::Neutral) {
        if let Some(x) = basis.next() {
            mode.carried_by = carriers(model, &space, &balanced, &x);
        }
    }
    Ok(Spectrum {
        modes,
        round_off_rad_s: round_off,
        neutral_below_rad_s: neutral_below,
    })
}

/// An orthonormal basis of the `count` neutral directions of the balanced
/// state matrix: block inverse iteration, shifted by the neutral bound so
/// the factorisation is regular (empty when it is not).
fn neutral_basis(balanced: &Balanced, count: usize, shift: f64) -> Vec<DVector<f64>> {
    let n = balanced.matrix.nrows();
    if count == 0 {
        return Vec::new();
    }
    let mut shifted = balanced.matrix.clone();
    for i in 0..n {
        shifted[(i, i)] += shift;
    }
    let lu = shifted.lu();
    let mut x = DMatrix::from_fn(n, count, |i, j| {
        1.0 + 0.5 * (0.37 * (i + 7 * j) as f64).sin() + (i == j) as u8 as f64
    });
    for _ in 0..3 {
        let Some(next) = lu.solve(&x) else {
            return Vec::new();
        };
        if next.iter().any(|v| !v.is_finite()) {
            return Vec::new();
        }
        x = next.qr().q();
    }
    x.column_iter().map(|c| c.into_owned()).collect()
}

/// The unknowns a neutral direction `x` (of the balanced matrix) moves
/// most, mapped back through the balancing and measured against each
/// unknown's scale; a displacement and its rate count as one unknown.
fn carriers(model: &Model, space: &StateSpace, balanced: &Balanced, x: &DVector<f64>) -> Vec<String> {
    let specs = model.unknowns.specs();
    let ns = space.second_order.len();
    let mut weight: Vec<(f64, usize)> = Vec::with_capacity(ns + space.first_order.len());
    for (k, &i) in space.second_order.iter().enumerate() {
        let moved = (x[k] * balanced.scale[k])
            .abs()
            .max((x[ns + k] * balanced.scale[ns + k]).abs());
        weight.push((moved / specs[i].scale, i));
    }
    for (k, &i) in space.first_order.iter().enumerate() {
        weight.push(((x[2 * ns + k] * balanced.scale[2 * ns + k]).abs() / specs[i].scale, i));
    }
    weight.sort_by(|a, b| b.0.total_cmp(&a.0));
    let largest = weight.first().map_or(0.0, |w| w.0);
    weight
        .iter()
        .take(CARRIERS)
        .filter(|w| w.0 >= 0.1 * largest)
        .map(|w| specs[w.1].name.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{
        Element, EvalContext, Field, LocalContribution, LocalState, Prescribed, UnknownId, jacobian_check,
    };

    /// Linear spring-damper-mass between two second-order unknowns:
    /// R = [m a0 + c (v0 - v1) + k (u0 - u1); -c (v0 - v1) - k (u0 - u1)].
    #[derive(Debug)]
    struct SpringDamperMass {
        ids: Vec<UnknownId>,
        m: f64,
        c: f64,
        k: f64,
    }

    impl Element for SpringDamperMass {
        fn name(&self) -> &str {
            "sdm"
        }
        fn unknowns(&self) -> &[UnknownId] {
            &self.ids
        }
        fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
            let f = self.c * (s.v[0] - s.v[1]) + self.k * (s.u[0] - s.u[1]);
            out.residual[0] += self.m * s.a[0] + f;
            out.residual[1] -= f;
            out.m[(0, 0)] += self.m;
            for (i, sign) in [(0, 1.0), (1, -1.0)] {
                out.k[(i, 0)] += sign * self.k;
                out.k[(i, 1)] -= sign * self.k;
                out.c[(i, 0)] += sign * self.c;
                out.c[(i, 1)] -= sign * self.c;
            }
        }
    }

    /// A first-order pressure node behind a laminar resistance to a tank held
    /// by an algebraic unknown: R_p = C dp/dt + (p - q_tank)/Rh, R_q = q_tank - p0.
    #[derive(Debug)]
    struct RcNode {
        ids: Vec<UnknownId>,
        cap: f64,
        res: f64,
    }

    impl Element for RcNode {
        fn name(&self) -> &str {
            "rc"
        }
        fn unknowns(&self) -> &[UnknownId] {
            &self.ids
        }
        fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
            out.residual[0] += self.cap * s.v[0] + (s.u[0] - s.u[1]) / self.res;
            out.c[(0, 0)] += self.cap;
            out.k[(0, 0)] += 1.0 / self.res;
            out.k[(0, 1)] -= 1.0 / self.res;
            out.residual[1] += s.u[1] - 1e5;
            out.k[(1, 1)] += 1.0;
        }
    }

    /// A damped single-DOF oscillator: lambda = -zeta w +- i w sqrt(1 - zeta^2),
    /// so |lambda| = w = sqrt(k/m) and the damping ratio is c / (2 sqrt(k m))
    /// (any vibrations textbook, e.g. Inman, Engineering Vibration, eq. 1.30).
    #[test]
    fn single_dof_oscillator_frequency_and_damping_ratio_match_closed_form() {
        let mut model = Model::new();
        let x = model.unknowns.add("mass.x", Order::Second, Field::Displacement, 1e-3);
        let ground = model.unknowns.add("ground.x", Order::Second, Field::Displacement, 1e-3);
        let (m, c, k) = (12.0, 30.0, 4.0e4);
        let el = SpringDamperMass {
            ids: vec![x, ground],
            m,
            c,
            k,
        };
        let check = jacobian_check::check_jacobians(
            &el,
            &model.signals,
            &jacobian_check::StateBox::uniform(2, (-1.0, 1.0), (-1.0, 1.0), (-1.0, 1.0)),
            &Default::default(),
        );
        assert!(check.is_ok(), "{check:?}");
        model.add_element(Box::new(el)).unwrap();
        model.prescribe(ground, Prescribed::Constant(0.0)).unwrap();
        let z = vec![0.0; 2];
        let modes = linearized_modes(&model, 0.0, &z, &z, &z).unwrap();
        assert_eq!(modes.len(), 1);
        let w = (k / m).sqrt();
        let zeta = c / (2.0 * (k * m).sqrt());
        assert!((modes[0].frequency_hz - w / (2.0 * std::f64::consts::PI)).abs() < 1e-9 * w);
        assert!((modes[0].damping_ratio - zeta).abs() < 1e-10);
        assert!(modes[0].oscillatory);
    }

    /// An RC pressure node: one real eigenvalue -1/(Rh C), the algebraic tank
    /// unknown eliminated.
    #[test]
    fn first_order_node_with_algebraic_tank_has_time_constant_rc() {
        let mut model = Model::new();
        let p = model.unknowns.add("p", Order::First, Field::Pressure, 1e5);
        let q = model.unknowns.add("p_tank", Order::Algebraic, Field::Pressure, 1e5);
        let (cap, res) = (2e-12, 5e9);
        model
            .add_element(Box::new(RcNode {
                ids: vec![p, q],
                cap,
                res,
            }))
            .unwrap();
        let u = vec![2e5, 1e5];
        let z = vec![0.0; 2];
        let modes = linearized_modes(&model, 0.0, &u, &z, &z).unwrap();
        assert_eq!(modes.len(), 1);
        assert!(!modes[0].oscillatory);
        let rate = 1.0 / (res * cap);
        assert!((modes[0].eigenvalue_re + rate).abs() < 1e-9 * rate);
        assert!((modes[0].damping_ratio - 1.0).abs() < 1e-12);
    }

    /// A free unknown with nothing to determine its rate is reported by name.
    #[test]
    fn massless_unknown_is_named() {
        let mut model = Model::new();
        let x = model.unknowns.add("mass.x", Order::Second, Field::Displacement, 1e-3);
        let y = model.unknowns.add("free.y", Order::Second, Field::Displacement, 1e-3);
        model
            .add_element(Box::new(SpringDamperMass {
                ids: vec![x, y],
                m: 1.0,
                c: 0.0,
                k: 1.0,
            }))
            .unwrap();
        let z = vec![0.0; 2];
        let err = linearized_modes(&model, 0.0, &z, &z, &z).unwrap_err();
        assert_eq!(
            err,
            ModesError::Singular {
                unknown: "free.y".into(),
                what: "mass"
            }
        );
    }
}
