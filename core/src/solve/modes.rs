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
//!
//! A conservative linearisation (every free unknown of second order, no
//! damping `C`, symmetric `K` and `M`: a structure at rest) is not solved
//! through `A` at all: `M^-1 K` holds the stiffest eigenvalue of the mesh
//! (rotary inertia and axial modes of a slender beam), and its round-off
//! split the degenerate bending pairs of a circular section by 3e-6 and put
//! the lowest frequencies of a fine beam at the mercy of the solver. The
//! symmetric definite problem `K phi = omega^2 M phi` is solved instead
//! ([`super::symmetric_modes`]: dense shifted Cholesky, or shift-invert
//! subspace iteration for the lowest modes of a large model), and its
//! damping ratios are exactly 0. [`ModesOptions::method`] picks either
//! solver by hand.
//!
//! Mode shapes ([`Mode::shape`]) are given over every unknown of the model
//! (0 on prescribed ones): the real eigenvector `phi` of the symmetric
//! problem, or the displacement and first-order part of the complex
//! eigenvector of `A` (inverse iteration with the computed eigenvalue,
//! Golub & Van Loan, *Matrix Computations*, 4th ed., sec. 7.6.1). Each is
//! scaled so that its largest component relative to its unknown's scale,
//! `max |x_i| / scale_i`, equals 1 scale and is real and positive: a small
//! motion of about one unknown scale (1 mm, 1 mrad, ...), in SI units.

use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::linearize::{Linearization, linearize};
use super::state::State;
use super::symmetric_modes::{SymmetricError, lowest_modes, symmetric_part};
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
    /// Damped natural frequency `Im(lambda) / 2 pi`, Hz: the frequency of the
    /// free oscillation, `frequency_hz sqrt(1 - zeta^2)`; 0 for a real
    /// eigenvalue.
    pub damped_frequency_hz: f64,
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
    /// The mode shape, when asked for ([`ModesOptions::shapes`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ModeShape>,
}

/// A mode shape over every unknown of the model, in the unknowns' SI units
/// (see the module documentation for its scaling).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeShape {
    /// Real part, one entry per unknown (0 on prescribed unknowns).
    pub re: Vec<f64>,
    /// Imaginary part (the phase of a damped mode); all 0 for a mode of the
    /// symmetric problem.
    pub im: Vec<f64>,
}

/// Which eigensolver [`linearized_spectrum_with`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The symmetric problem when the linearisation is conservative (see
    /// [`is_conservative`]), the balanced state matrix otherwise.
    #[default]
    Auto,
    /// `K phi = omega^2 M phi` on the symmetric parts of `K` and `M`; `C`
    /// is left out (an error if any free unknown is not of second order).
    Symmetric,
    /// The balanced state matrix `A` (damping and hydraulics included).
    StateMatrix,
}

/// What to compute.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ModesOptions {
    /// The lowest `count` modes only (all when `None`): a large conservative
    /// model is then solved by shift-invert subspace iteration.
    pub count: Option<usize>,
    /// Which solver.
    pub method: Method,
    /// Whether to compute [`Mode::shape`].
    pub shapes: bool,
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
    /// `sqrt(eps max|A'|)`, the spread of a computed double zero. For the
    /// symmetric problem: `sqrt(delta)` of its lowest mode, where `delta` is
    /// the round-off bound of `omega^2` ([`super::symmetric_modes`]; each
    /// mode is judged against its own bound).
    pub neutral_below_rad_s: f64,
    /// The solver that was used ([`Method::Symmetric`] or [`Method::StateMatrix`]).
    pub method: Method,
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
    /// The symmetric problem was asked for on a model with first-order or
    /// algebraic unknowns.
    #[error("the symmetric eigenproblem needs second-order unknowns only; {unknown} is not")]
    NotStructural {
        /// Name of the first unknown that is not of second order.
        unknown: String,
    },
    /// The symmetric eigensolver failed.
    #[error("symmetric eigenproblem K phi = omega^2 M phi: {0}")]
    Symmetric(#[from] SymmetricError),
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

/// The linearisation of the model at a state.
fn linearization(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<Linearization, ModesError> {
    let state = State {
        t,
        u: u.to_vec(),
        v: v.to_vec(),
        a: a.to_vec(),
    };
    linearize(model, &state).map_err(|e| ModesError::State(e.to_string()))
}

/// The state matrix of the model linearised at a state.
pub fn state_matrix(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<StateSpace, ModesError> {
    state_space(model, &linearization(model, t, u, v, a)?)
}

/// The entries `(row, column, value)` of a sparse matrix over the free
/// unknowns (positions in [`Linearization::free`]), zeros left out.
fn free_entries(lin: &Linearization, mat: &faer::sparse::SparseColMat<usize, f64>) -> Vec<(usize, usize, f64)> {
    let mut pos = vec![usize::MAX; mat.nrows()];
    for (p, &i) in lin.free.iter().enumerate() {
        pos[i] = p;
    }
    let (sym, val) = mat.parts();
    let (cp, ri) = (sym.col_ptr(), sym.row_idx());
    let mut entries = Vec::new();
    for j in 0..mat.ncols() {
        for idx in cp[j]..cp[j + 1] {
            let (pi, pj) = (pos[ri[idx]], pos[j]);
            if pi != usize::MAX && pj != usize::MAX && val[idx] != 0.0 {
                entries.push((pi, pj, val[idx]));
            }
        }
    }
    entries
}

/// The first free second-order unknown without mass in any row, named.
fn check_mass(model: &Model, lin: &Linearization) -> Result<(), ModesError> {
    let specs = model.unknowns.specs();
    let mut has_mass = vec![false; lin.free.len()];
    for (_, j, _) in free_entries(lin, &lin.m) {
        has_mass[j] = true;
    }
    for (p, &i) in lin.free.iter().enumerate() {
        if specs[i].order == Order::Second && !has_mass[p] {
            return Err(ModesError::Singular {
                unknown: specs[i].name.clone(),
                what: "mass",
            });
        }
    }
    Ok(())
}

/// The state matrix of a linearisation.
fn state_space(model: &Model, lin: &Linearization) -> Result<StateSpace, ModesError> {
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

/// Relative asymmetry below which `K` and `M` count as symmetric:
/// `max |A_ij - A_ji| <= SYMMETRY max |A|` (round-off of the assembly).
const SYMMETRY: f64 = 1e-12;

/// Whether a linearisation is conservative: every free unknown is of
/// second order, `C` vanishes on the free unknowns, and `K` and `M` are
/// symmetric there within [`SYMMETRY`].
pub fn is_conservative(model: &Model, lin: &Linearization) -> bool {
    let specs = model.unknowns.specs();
    if lin.free.iter().any(|&i| specs[i].order != Order::Second) {
        return false;
    }
    let symmetric = |entries: Vec<(usize, usize, f64)>| {
        let size = entries.iter().fold(0.0_f64, |s, e| s.max(e.2.abs()));
        let mut sum: std::collections::HashMap<(usize, usize), f64> = std::collections::HashMap::new();
        for (i, j, v) in entries {
            *sum.entry((i, j)).or_insert(0.0) += v;
        }
        sum.iter()
            .all(|(&(i, j), v)| (v - sum.get(&(j, i)).copied().unwrap_or(0.0)).abs() <= SYMMETRY * size)
    };
    free_entries(lin, &lin.c).is_empty() && symmetric(free_entries(lin, &lin.k)) && symmetric(free_entries(lin, &lin.m))
}

/// All modes of the model linearised at a state, lowest frequency first.
pub fn linearized_modes(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<Vec<Mode>, ModesError> {
    Ok(linearized_spectrum(model, t, u, v, a)?.modes)
}

/// All modes of the model linearised at a state, with the bounds that sorted
/// them into kinds (see the module documentation); [`Method::Auto`], no shapes.
pub fn linearized_spectrum(model: &Model, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<Spectrum, ModesError> {
    linearized_spectrum_with(model, t, u, v, a, &ModesOptions::default())
}

/// The modes of the model linearised at a state, as `options` say: the
/// symmetric problem for a conservative linearisation, the balanced state
/// matrix otherwise (module documentation).
pub fn linearized_spectrum_with(
    model: &Model,
    t: f64,
    u: &[f64],
    v: &[f64],
    a: &[f64],
    options: &ModesOptions,
) -> Result<Spectrum, ModesError> {
    let lin = linearization(model, t, u, v, a)?;
    let method = match options.method {
        Method::Auto if is_conservative(model, &lin) => Method::Symmetric,
        Method::Auto => Method::StateMatrix,
        chosen => chosen,
    };
    match method {
        Method::Symmetric => symmetric_spectrum(model, &lin, options),
        _ => state_matrix_spectrum(model, &lin, options),
    }
}

/// Sparse `K` and `M` over the free unknowns (symmetric parts).
fn free_sparse(
    lin: &Linearization,
) -> (
    faer::sparse::SparseColMat<usize, f64>,
    faer::sparse::SparseColMat<usize, f64>,
) {
    let n = lin.free.len();
    (
        symmetric_part(n, &free_entries(lin, &lin.k)),
        symmetric_part(n, &free_entries(lin, &lin.m)),
    )
}

/// The modes of `K phi = omega^2 M phi` (conservative structure).
fn symmetric_spectrum(model: &Model, lin: &Linearization, options: &ModesOptions) -> Result<Spectrum, ModesError> {
    let specs = model.unknowns.specs();
    if let Some(&i) = lin.free.iter().find(|&&i| specs[i].order != Order::Second) {
        return Err(ModesError::NotStructural {
            unknown: specs[i].name.clone(),
        });
    }
    check_mass(model, lin)?;
    if lin.free.is_empty() {
        return Ok(Spectrum {
            modes: Vec::new(),
            round_off_rad_s: 0.0,
            neutral_below_rad_s: 0.0,
            method: Method::Symmetric,
        });
    }
    let (k, m) = free_sparse(lin);
    let pairs = lowest_modes(&k, &m, options.count)?;
    let tau = 2.0 * std::f64::consts::PI;
    let mut modes = Vec::with_capacity(pairs.lambda.len());
    for (i, (&lambda, &delta)) in pairs.lambda.iter().zip(&pairs.round_off).enumerate() {
        let phi = pairs.vectors.column(i);
        let mut full = vec![0.0; model.len()];
        for (p, &g) in lin.free.iter().enumerate() {
            full[g] = phi[p];
        }
        let shape = options
            .shapes
            .then(|| scaled_shape(model, &full, &vec![0.0; full.len()]));
        let mode = if lambda.abs() <= delta {
            Mode {
                frequency_hz: 0.0,
                damped_frequency_hz: 0.0,
                damping_ratio: 0.0,
                eigenvalue_re: 0.0,
                eigenvalue_im: 0.0,
                oscillatory: false,
                kind: ModeKind::Neutral,
                carried_by: named_carriers(model, lin.free.iter().map(|&g| (g, full[g].abs()))),
                shape,
            }
        } else if lambda > 0.0 {
            let w = lambda.sqrt();
            Mode {
                frequency_hz: w / tau,
                damped_frequency_hz: w / tau,
                damping_ratio: 0.0,
                eigenvalue_re: 0.0,
                eigenvalue_im: w,
                oscillatory: true,
                kind: ModeKind::Oscillatory,
                carried_by: Vec::new(),
                shape,
            }
        } else {
            // K indefinite: lambda = +-sqrt(-omega^2), one real root grows
            let r = (-lambda).sqrt();
            Mode {
                frequency_hz: r / tau,
                damped_frequency_hz: 0.0,
                damping_ratio: -1.0,
                eigenvalue_re: r,
                eigenvalue_im: 0.0,
                oscillatory: false,
                kind: ModeKind::Growing,
                carried_by: Vec::new(),
                shape,
            }
        };
        modes.push(mode);
    }
    // lowest |omega^2| first is lowest frequency first, neutral modes at 0
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let round_off = pairs
        .lambda
        .iter()
        .zip(&pairs.round_off)
        .map(|(l, d)| (l.abs() + d).sqrt() - l.abs().sqrt())
        .fold(0.0_f64, f64::max);
    Ok(Spectrum {
        modes,
        round_off_rad_s: round_off,
        neutral_below_rad_s: pairs.round_off.first().map_or(0.0, |d| d.sqrt()),
        method: Method::Symmetric,
    })
}

/// The unknowns with the largest `(index, |x|)` relative to their scales.
fn named_carriers(model: &Model, moved: impl Iterator<Item = (usize, f64)>) -> Vec<String> {
    let specs = model.unknowns.specs();
    let mut weight: Vec<(f64, usize)> = moved.map(|(i, x)| (x / specs[i].scale, i)).collect();
    weight.sort_by(|a, b| b.0.total_cmp(&a.0));
    let largest = weight.first().map_or(0.0, |w| w.0);
    weight
        .iter()
        .take(CARRIERS)
        .filter(|w| w.0 >= 0.1 * largest)
        .map(|w| specs[w.1].name.clone())
        .collect()
}

/// A shape over all unknowns scaled so that `max |x_i| / scale_i` is 1
/// scale, that component real and positive (module documentation).
fn scaled_shape(model: &Model, re: &[f64], im: &[f64]) -> ModeShape {
    let specs = model.unknowns.specs();
    let (mut best, mut at) = (0.0, 0);
    for i in 0..re.len() {
        let r = re[i].hypot(im[i]) / specs[i].scale;
        if r > best {
            (best, at) = (r, i);
        }
    }
    if best == 0.0 {
        return ModeShape {
            re: re.to_vec(),
            im: im.to_vec(),
        };
    }
    // multiply by conj(x_at) / (|x_at| best): x_at becomes scale_at, real
    let (pr, pi) = (re[at], im[at]);
    let factor = 1.0 / (pr.hypot(pi) * best);
    let (cr, ci) = (pr * factor, -pi * factor);
    let mut out = ModeShape {
        re: vec![0.0; re.len()],
        im: vec![0.0; re.len()],
    };
    for i in 0..re.len() {
        out.re[i] = re[i] * cr - im[i] * ci;
        out.im[i] = re[i] * ci + im[i] * cr;
    }
    out.im[at] = 0.0;
    out
}

/// The modes of the balanced state matrix.
fn state_matrix_spectrum(model: &Model, lin: &Linearization, options: &ModesOptions) -> Result<Spectrum, ModesError> {
    let space = state_space(model, lin)?;
    let n = space.a.nrows();
    if n == 0 {
        return Ok(Spectrum {
            modes: Vec::new(),
            round_off_rad_s: 0.0,
            neutral_below_rad_s: 0.0,
            method: Method::StateMatrix,
        });
    }
    let balanced = balance(&space.a);
    let size = balanced.matrix.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let round_off = n as f64 * f64::EPSILON * size;
    let neutral_below = (f64::EPSILON * size).sqrt().max(round_off);
    let eig = balanced.matrix.complex_eigenvalues();
    // one of each conjugate pair (the real Schur form gives real eigenvalues an exact zero imaginary part)
    let mut modes: Vec<(Mode, Complex<f64>)> = eig
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| {
            if l.norm() <= neutral_below {
                let mode = Mode {
                    frequency_hz: 0.0,
                    damped_frequency_hz: 0.0,
                    damping_ratio: 0.0,
                    eigenvalue_re: 0.0,
                    eigenvalue_im: 0.0,
                    oscillatory: false,
                    kind: ModeKind::Neutral,
                    carried_by: Vec::new(),
                    shape: None,
                };
                return (mode, *l);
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
            let im = if oscillatory { l.im } else { 0.0 };
            let mode = Mode {
                frequency_hz: modulus / (2.0 * std::f64::consts::PI),
                damped_frequency_hz: im / (2.0 * std::f64::consts::PI),
                // + 0.0 turns the -0.0 of an undamped mode into 0
                damping_ratio: -re / modulus + 0.0,
                eigenvalue_re: re,
                eigenvalue_im: im,
                oscillatory,
                kind,
                carried_by: Vec::new(),
                shape: None,
            };
            (mode, *l)
        })
        .collect();
    modes.sort_by(|a, b| a.0.frequency_hz.total_cmp(&b.0.frequency_hz));
    let neutral = modes.iter().filter(|m| m.0.kind == ModeKind::Neutral).count();
    let mut basis = neutral_basis(&balanced, neutral, neutral_below).into_iter();
    for (mode, _) in modes.iter_mut().filter(|m| m.0.kind == ModeKind::Neutral) {
        if let Some(x) = basis.next() {
            mode.carried_by = carriers(model, &space, &balanced, &x);
            if options.shapes {
                let xc: DVector<Complex<f64>> = x.map(|v| Complex::new(v, 0.0));
                mode.shape = Some(state_shape(model, &space, &balanced, &xc));
            }
        }
    }
    let keep = options.count.unwrap_or(modes.len()).min(modes.len());
    modes.truncate(keep);
    if options.shapes {
        for (mode, lambda) in modes.iter_mut().filter(|m| m.0.kind != ModeKind::Neutral) {
            mode.shape = eigenvector(&balanced, *lambda, round_off).map(|x| state_shape(model, &space, &balanced, &x));
        }
    }
    Ok(Spectrum {
        modes: modes.into_iter().map(|m| m.0).collect(),
        round_off_rad_s: round_off,
        neutral_below_rad_s: neutral_below,
        method: Method::StateMatrix,
    })
}

/// The eigenvector of the balanced matrix for the computed eigenvalue
/// `lambda`: two steps of inverse iteration with `A' - mu I`, `mu` moved off
/// `lambda` by the round-off so the factorisation stays regular.
fn eigenvector(balanced: &Balanced, lambda: Complex<f64>, round_off: f64) -> Option<DVector<Complex<f64>>> {
    let n = balanced.matrix.nrows();
    let mu = lambda + Complex::new(round_off.max(1e-12 * lambda.norm()), 0.0);
    let mut shifted: DMatrix<Complex<f64>> = balanced.matrix.map(|v| Complex::new(v, 0.0));
    for i in 0..n {
        shifted[(i, i)] -= mu;
    }
    let lu = shifted.lu();
    let mut x = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.5 * (0.37 * i as f64).sin(), 0.0));
    for _ in 0..2 {
        x = lu.solve(&x)?;
        let norm = x.norm();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        x /= Complex::new(norm, 0.0);
    }
    Some(x)
}

/// The displacement and first-order part of a state-space eigenvector `x`
/// of the balanced matrix, mapped back through the balancing and scaled.
fn state_shape(model: &Model, space: &StateSpace, balanced: &Balanced, x: &DVector<Complex<f64>>) -> ModeShape {
    let n = model.len();
    let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
    let ns = space.second_order.len();
    for (k, &i) in space.second_order.iter().enumerate() {
        let z = x[k] * balanced.scale[k];
        (re[i], im[i]) = (z.re, z.im);
    }
    for (k, &i) in space.first_order.iter().enumerate() {
        let z = x[2 * ns + k] * balanced.scale[2 * ns + k];
        (re[i], im[i]) = (z.re, z.im);
    }
    scaled_shape(model, &re, &im)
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
    let ns = space.second_order.len();
    let second = space.second_order.iter().enumerate().map(|(k, &i)| {
        let moved = (x[k] * balanced.scale[k])
            .abs()
            .max((x[ns + k] * balanced.scale[ns + k]).abs());
        (i, moved)
    });
    let first =
        (space.first_order.iter().enumerate()).map(|(k, &i)| (i, (x[2 * ns + k] * balanced.scale[2 * ns + k]).abs()));
    named_carriers(model, second.chain(first))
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

    /// The damped oscillator through the state matrix: damped frequency
    /// `w sqrt(1 - zeta^2)` (Inman eq. 1.36), and its shape is the mass's
    /// displacement alone, real, at the unknown's scale (the scaling of
    /// [`ModeShape`]); `count` keeps the lowest modes only.
    #[test]
    fn damped_oscillator_has_damped_frequency_and_a_scaled_shape() {
        let mut model = Model::new();
        let x = model.unknowns.add("mass.x", Order::Second, Field::Displacement, 1e-3);
        let ground = model.unknowns.add("ground.x", Order::Second, Field::Displacement, 1e-3);
        let (m, c, k) = (12.0, 30.0, 4.0e4);
        model
            .add_element(Box::new(SpringDamperMass {
                ids: vec![x, ground],
                m,
                c,
                k,
            }))
            .unwrap();
        model.prescribe(ground, Prescribed::Constant(0.0)).unwrap();
        let z = vec![0.0; 2];
        let options = ModesOptions {
            count: Some(1),
            method: Method::Auto,
            shapes: true,
        };
        let s = linearized_spectrum_with(&model, 0.0, &z, &z, &z, &options).unwrap();
        assert_eq!(s.method, Method::StateMatrix);
        let w = (k / m).sqrt();
        let zeta = c / (2.0 * (k * m).sqrt());
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let mode = &s.modes[0];
        assert!((mode.damped_frequency_hz * 2.0 * std::f64::consts::PI / wd - 1.0).abs() < 1e-10);
        let shape = mode.shape.as_ref().unwrap();
        assert!((shape.re[0] - 1e-3).abs() < 1e-15 && shape.im[0] == 0.0, "{shape:?}");
        assert_eq!((shape.re[1], shape.im[1]), (0.0, 0.0));
    }

    /// Without damping the same oscillator is conservative: the symmetric
    /// problem, damping ratio exactly 0, `w = sqrt(k/m)`.
    #[test]
    fn undamped_oscillator_goes_through_the_symmetric_problem() {
        let mut model = Model::new();
        let x = model.unknowns.add("mass.x", Order::Second, Field::Displacement, 1e-3);
        let ground = model.unknowns.add("ground.x", Order::Second, Field::Displacement, 1e-3);
        let (m, k) = (12.0, 4.0e4);
        model
            .add_element(Box::new(SpringDamperMass {
                ids: vec![x, ground],
                m,
                c: 0.0,
                k,
            }))
            .unwrap();
        model.prescribe(ground, Prescribed::Constant(0.0)).unwrap();
        let z = vec![0.0; 2];
        let s = linearized_spectrum(&model, 0.0, &z, &z, &z).unwrap();
        assert_eq!(s.method, Method::Symmetric);
        let w = (k / m).sqrt();
        assert!((s.modes[0].frequency_hz * 2.0 * std::f64::consts::PI / w - 1.0).abs() < 1e-14);
        assert_eq!(s.modes[0].damping_ratio, 0.0);
        assert_eq!(s.modes[0].kind, ModeKind::Oscillatory);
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
