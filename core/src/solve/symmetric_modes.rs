//! The lowest eigenpairs of a conservative linearised structure,
//! `K phi = lambda M phi` with `lambda = omega^2`, for a symmetric stiffness
//! `K` and a symmetric positive semi-definite mass `M` (the free unknowns of
//! a model without damping and without first-order or algebraic unknowns).
//!
//! Why not the state matrix: `dz/dt = A z` holds `M^-1 K`, whose entries
//! reach the largest eigenvalue (`4e15 1/s^2` for a slender beam with
//! `EA = GA = 1e9 N` and radius of gyration `1e-3 L`, rotary inertia
//! modes); any eigensolver of `A` then carries an absolute error of about
//! `eps |M^-1 K|` on each eigenvalue, which is not small against the lowest
//! bending eigenvalues (`12 1/s^2` there). Here `K` and `M` are never
//! combined into `M^-1 K`:
//!
//! - Moderate sizes (all modes, or at most [`DENSE_LIMIT`] unknowns): the
//!   shifted Cholesky form `K - sigma M = L L^T`,
//!   `L^-1 M L^-T y = mu y`, `mu = 1 / (lambda - sigma)`,
//!   `phi = L^-T y` (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//!   sec. 8.7.2). The symmetric eigensolver's error `eps max|mu|` is relative
//!   to the lowest modes, and massless directions (`mu = 0`) drop out.
//! - Large models, lowest `k` modes: shift-invert subspace iteration
//!   (Bathe, *Finite Element Procedures*, 2nd ed., sec. 11.6.3): with the
//!   sparse Cholesky factor of `K - sigma M` (sparse LU where it is
//!   indefinite), `X_{j+1} = (K - sigma M)^-1 M X_j`, then the
//!   Rayleigh-Ritz problem `(X^T K X) q = lambda (X^T M X) q` on the
//!   `q = max(2k, k + 8)` columns, until the `k` lowest Ritz values are
//!   stationary to [`TOLERANCE`]. Mode `i` converges with the ratio
//!   `|lambda_i - sigma| / |lambda_{q+1} - sigma|` per iteration, and the
//!   Ritz step keeps degenerate pairs (equal bending stiffnesses about two
//!   axes) together as one invariant subspace, so they come out equal.
//!
//! Round-off of each eigenvalue: the quadratic form `phi^T K phi` in floating
//! point is exact to `m eps |phi|^T |K| |phi|` (`m` entries per row; Higham,
//! *Accuracy and Stability of Numerical Algorithms*, 2nd ed., eq. 3.5), so
//! `delta_i = m eps |phi_i|^T |K| |phi_i| / (phi_i^T M phi_i)` bounds the
//! error of `lambda_i`; an eigenvalue within it is 0 (a rigid-body motion or
//! a mechanism).

use faer::sparse::{SparseColMat, Triplet};
use nalgebra::DMatrix;
use thiserror::Error;

use super::linear::SparseLu;

/// Up to this many free unknowns the dense shifted Cholesky form is used
/// even when only a few modes are asked for.
pub const DENSE_LIMIT: usize = 400;

/// Relative change of the wanted Ritz values between two iterations below
/// which the subspace iteration stops.
pub const TOLERANCE: f64 = 1e-13;

/// Most subspace iterations before [`SymmetricError::NotConverged`].
const MAX_ITERATIONS: usize = 300;

/// Why the symmetric eigenproblem failed.
#[derive(Debug, Error, PartialEq)]
pub enum SymmetricError {
    /// No shift made `K - sigma M` factorisable.
    #[error(
        "the shifted stiffness K - sigma M could not be factorised for any shift tried (last: sigma = {sigma} 1/s^2)"
    )]
    Singular {
        /// The last shift tried, 1/s^2.
        sigma: f64,
    },
    /// The Rayleigh-Ritz mass `X^T M X` is not positive definite: the
    /// subspace lost its mass (massless model).
    #[error("the Rayleigh-Ritz mass matrix is not positive definite after {iteration} iterations")]
    NoMass {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// The lowest Ritz values did not settle.
    #[error(
        "subspace iteration did not converge in {iterations} iterations (mode {mode} changed by {change:e} relative)"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The first unconverged mode (0-based).
        mode: usize,
        /// Its last relative change.
        change: f64,
    },
}

/// Eigenpairs of `K phi = lambda M phi`, lowest `|lambda|` first.
#[derive(Clone, Debug)]
pub struct SymmetricModes {
    /// `lambda = omega^2`, 1/s^2 (negative for an unstable direction).
    pub lambda: Vec<f64>,
    /// Round-off bound `delta_i` of each `lambda_i`, 1/s^2 (module docs).
    pub round_off: Vec<f64>,
    /// Mass-normalised shapes `phi_i^T M phi_i = 1`, one column per mode.
    pub vectors: DMatrix<f64>,
    /// The shift `sigma` of the factorised `K - sigma M`, 1/s^2.
    pub shift: f64,
    /// Subspace iterations done (0 for the dense form).
    pub iterations: usize,
}

/// Symmetric sparse `n x n` matrix in compressed columns, its symmetric part
/// `(A + A^T) / 2` taken from the given entries.
pub fn symmetric_part(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let triplets: Vec<Triplet<usize, usize, f64>> = entries
        .iter()
        .flat_map(|&(i, j, v)| [Triplet::new(i, j, 0.5 * v), Triplet::new(j, i, 0.5 * v)])
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("indices within the matrix")
}

/// `Y = A X` for a sparse `A` and a dense `X`.
fn multiply(a: &SparseColMat<usize, f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let (sym, val) = a.parts();
    let (cp, ri) = (sym.col_ptr(), sym.row_idx());
    let mut y = DMatrix::zeros(a.nrows(), x.ncols());
    for c in 0..x.ncols() {
        for j in 0..a.ncols() {
            let xj = x[(j, c)];
            if xj == 0.0 {
                continue;
            }
            for k in cp[j]..cp[j + 1] {
                y[(ri[k], c)] += val[k] * xj;
            }
        }
    }
    y
}

/// `|phi|^T |A| |phi|` for every column of `x`.
fn absolute_forms(a: &SparseColMat<usize, f64>, x: &DMatrix<f64>) -> Vec<f64> {
    let (sym, val) = a.parts();
    let (cp, ri) = (sym.col_ptr(), sym.row_idx());
    (0..x.ncols())
        .map(|c| {
            let mut s = 0.0;
            for j in 0..a.ncols() {
                for k in cp[j]..cp[j + 1] {
                    s += (x[(ri[k], c)] * val[k] * x[(j, c)]).abs();
                }
            }
            s
        })
        .collect()
}

/// Dense copy of a sparse matrix.
fn dense(a: &SparseColMat<usize, f64>) -> DMatrix<f64> {
    let (sym, val) = a.parts();
    let (cp, ri) = (sym.col_ptr(), sym.row_idx());
    let mut d = DMatrix::zeros(a.nrows(), a.ncols());
    for j in 0..a.ncols() {
        for k in cp[j]..cp[j + 1] {
            d[(ri[k], j)] += val[k];
        }
    }
    d
}

/// Largest number of entries in a column (= row, the matrix is symmetric).
fn entries_per_row(a: &SparseColMat<usize, f64>) -> usize {
    let cp = a.symbolic().col_ptr();
    (0..a.ncols()).map(|j| cp[j + 1] - cp[j]).max().unwrap_or(0)
}

/// The largest diagonal ratio `K_ii / M_ii` over the unknowns with mass, an
/// upper estimate of the spectrum's scale, 1/s^2.
fn largest_ratio(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> f64 {
    let (dk, dm) = (dense_diagonal(k), dense_diagonal(m));
    dk.iter()
        .zip(&dm)
        .filter(|(_, m)| **m > 0.0)
        .map(|(k, m)| (k / m).abs())
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE)
}

/// Shifts tried in turn by the subspace iteration: 0 (a supported
/// structure), then increasingly negative ones scaled by the largest
/// diagonal ratio (a structure with rigid-body motions, whose `K` is
/// singular); the smallest that works converges fastest.
fn shifts(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> Vec<f64> {
    let top = largest_ratio(k, m);
    std::iter::once(0.0)
        .chain([1e-14, 1e-11, 1e-8, 1e-5].iter().map(|f| -f * top))
        .collect()
}

fn dense_diagonal(a: &SparseColMat<usize, f64>) -> Vec<f64> {
    let (sym, val) = a.parts();
    let (cp, ri) = (sym.col_ptr(), sym.row_idx());
    (0..a.ncols())
        .map(|j| (cp[j]..cp[j + 1]).filter(|&k| ri[k] == j).map(|k| val[k]).sum())
        .collect()
}

/// `K - sigma M` over the union of both patterns.
fn shifted(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>, sigma: f64) -> SparseColMat<usize, f64> {
    let mut triplets = Vec::new();
    for (a, f) in [(k, 1.0), (m, -sigma)] {
        let (sym, val) = a.parts();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        for j in 0..a.ncols() {
            for idx in cp[j]..cp[j + 1] {
                triplets.push(Triplet::new(ri[idx], j, f * val[idx]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &triplets).expect("indices within the matrix")
}

/// Eigenpairs of the small pencil `(kr, mr)` by the shifted Cholesky form
/// (`sigma` below the wanted eigenvalues keeps `kr - sigma mr` definite);
/// sorted by `|lambda - sigma|`; massless directions and those beyond the
/// resolution of the shift (`mu <= 1e-12 max mu`) left out. `None` when `kr - sigma mr` is not positive definite.
fn dense_pencil(kr: &DMatrix<f64>, mr: &DMatrix<f64>, sigma: f64) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let s = (kr - mr * sigma + (kr - mr * sigma).transpose()) * 0.5;
    let l = s.cholesky()?.l();
    let x = l.solve_lower_triangular(mr)?;
    let b = l.solve_lower_triangular(&x.transpose())?;
    let eig = ((&b + b.transpose()) * 0.5).symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let top = order.first().map_or(0.0, |&i| eig.eigenvalues[i]);
    let lt = l.transpose();
    let mut lambda = Vec::new();
    let mut columns = Vec::new();
    for &i in &order {
        let mu = eig.eigenvalues[i];
        if mu <= 1e-12 * top || mu <= 0.0 {
            break;
        }
        let y = eig.eigenvectors.column(i).into_owned();
        columns.push(lt.solve_upper_triangular(&y)? / mu.sqrt());
        lambda.push(sigma + 1.0 / mu);
    }
    let vectors = if columns.is_empty() {
        DMatrix::zeros(kr.nrows(), 0)
    } else {
        DMatrix::from_columns(&columns)
    };
    Some((lambda, vectors))
}

/// Eigenpairs of the small pencil with a positive definite `mr` (the
/// Rayleigh-Ritz step): `mr = L L^T`, `L^-1 kr L^-T y = lambda y`; sorted by
/// `|lambda - sigma|`.
fn ritz(kr: &DMatrix<f64>, mr: &DMatrix<f64>, sigma: f64) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let l = ((mr + mr.transpose()) * 0.5).cholesky()?.l();
    let x = l.solve_lower_triangular(kr)?;
    let b = l.solve_lower_triangular(&x.transpose())?;
    let eig = ((&b + b.transpose()) * 0.5).symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| {
        (eig.eigenvalues[i] - sigma)
            .abs()
            .total_cmp(&(eig.eigenvalues[j] - sigma).abs())
    });
    let lt = l.transpose();
    let mut columns = Vec::new();
    for &i in &order {
        columns.push(lt.solve_upper_triangular(&eig.eigenvectors.column(i).into_owned())?);
    }
    Some((
        order.iter().map(|&i| eig.eigenvalues[i]).collect(),
        DMatrix::from_columns(&columns),
    ))
}

/// The lowest `count` eigenpairs (all when `None`) of `K phi = lambda M phi`
/// for symmetric `k` and `m` of the same size.
pub fn lowest_modes(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    count: Option<usize>,
) -> Result<SymmetricModes, SymmetricError> {
    let n = k.nrows();
    let wanted = count.unwrap_or(n).min(n);
    let (lambda, vectors, shift, iterations) = if count.is_none() || n <= DENSE_LIMIT {
        dense_modes(k, m)?
    } else {
        subspace_iteration(k, m, wanted)?
    };
    let keep = wanted.min(lambda.len());
    let lambda: Vec<f64> = lambda[..keep].to_vec();
    let vectors = vectors.columns(0, keep).into_owned();
    let round_off = round_off_bounds(k, &vectors);
    Ok(SymmetricModes {
        lambda,
        round_off,
        vectors,
        shift,
        iterations,
    })
}

type Pairs = (Vec<f64>, DMatrix<f64>, f64, usize);

/// Whether the eigenvalue nearest the shift is farther from it than its
/// round-off bound: otherwise `K - sigma M` was factorised only through
/// round-off (`sigma = 0` on a free structure, whose rigid-body modes are
/// eigenvalues 0), its tiny pivots put every other `mu` below the round-off
/// of the largest, and the next shift must be taken.
fn clear_of_shift(k: &SparseColMat<usize, f64>, lambda: &[f64], vectors: &DMatrix<f64>, sigma: f64) -> bool {
    let Some(&nearest) = lambda.first() else {
        return true;
    };
    (nearest - sigma).abs() > round_off_bounds(k, &vectors.columns(0, 1).into_owned())[0]
}

/// All eigenpairs by the dense shifted Cholesky form, lowest `|lambda|`
/// first (the shift is 0 or below every eigenvalue, so `|lambda - sigma|`
/// orders them as `lambda`).
///
/// The shift: 0 when `K` is positive definite (best resolution of the low
/// modes). A free structure needs `sigma < 0`, and the eigenvalue
/// `lambda = sigma + 1 / mu` is resolved to about `eps |sigma| / lambda`
/// (relative) while modes with `lambda - sigma > 1e12 |sigma|` fall below
/// the round-off of `mu` and are not returned: the shift is taken at the
/// lowest elastic eigenvalue, estimated first with a safe shift of 1e-6 of
/// the largest diagonal ratio `K_ii / M_ii`.
fn dense_modes(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> Result<Pairs, SymmetricError> {
    let (kd, md) = (dense(k), dense(m));
    if let Some((lambda, vectors)) = dense_pencil(&kd, &md, 0.0)
        && clear_of_shift(k, &lambda, &vectors, 0.0)
    {
        return Ok((lambda, vectors, 0.0, 0));
    }
    let safe = -1e-6 * largest_ratio(k, m);
    let Some((lambda, vectors)) = dense_pencil(&kd, &md, safe) else {
        return Err(SymmetricError::Singular { sigma: safe });
    };
    let bounds = round_off_bounds(k, &vectors);
    let Some(elastic) = lambda.iter().zip(&bounds).find(|(l, d)| l.abs() > **d).map(|(l, _)| *l) else {
        return Ok((lambda, vectors, safe, 0));
    };
    let sigma = -elastic.abs();
    match dense_pencil(&kd, &md, sigma) {
        Some((lambda, vectors)) => Ok((lambda, vectors, sigma, 0)),
        None => Ok((lambda, vectors, safe, 0)),
    }
}

/// The round-off bound `delta_i` of every column (module documentation).
fn round_off_bounds(k: &SparseColMat<usize, f64>, vectors: &DMatrix<f64>) -> Vec<f64> {
    let per_row = entries_per_row(k).max(1) as f64;
    absolute_forms(k, vectors)
        .into_iter()
        .map(|form| per_row * f64::EPSILON * form)
        .collect()
}

/// A factorisation of `K - sigma M`.
enum Factor {
    /// Sparse Cholesky (faer, fill-reducing ordering): backward stable with
    /// an error structured like the matrix, which keeps degenerate pairs
    /// equal to round-off.
    Cholesky(faer::sparse::linalg::solvers::Llt<usize, f64>),
    /// Sparse LU with threshold partial pivoting, for an indefinite matrix.
    Lu(Box<SparseLu>),
}

impl Factor {
    /// Factorises `s`, `None` when it is not positive definite (Cholesky) or
    /// singular (LU).
    fn new(s: &SparseColMat<usize, f64>, cholesky: bool) -> Option<Self> {
        let factor = if cholesky {
            Factor::Cholesky(s.sp_cholesky(faer::Side::Lower).ok()?)
        } else {
            let mut lu = SparseLu::new(&s.symbolic().to_owned().ok()?).ok()?;
            lu.factorize(s.as_ref()).ok()?;
            Factor::Lu(Box::new(lu))
        };
        let mut probe = DMatrix::from_fn(s.nrows(), 1, |i, _| 1.0 + (0.61 * i as f64).sin());
        let mut factor = factor;
        factor.solve(&mut probe).then_some(factor)
    }

    /// Solves in place for every column of `x`; false when a result is not finite.
    fn solve(&mut self, x: &mut DMatrix<f64>) -> bool {
        let (n, q) = x.shape();
        match self {
            Factor::Cholesky(llt) => {
                use faer::linalg::solvers::Solve;
                let view = faer::MatMut::from_column_major_slice_mut(x.as_mut_slice(), n, q);
                llt.solve_in_place(view);
                x.iter().all(|v| v.is_finite())
            }
            Factor::Lu(lu) => lu.solve_many_in_place(x.as_mut_slice(), q),
        }
    }
}

/// Shift-invert subspace iteration for the `wanted` lowest modes.
fn subspace_iteration(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    wanted: usize,
) -> Result<Pairs, SymmetricError> {
    let n = k.nrows();
    let q = (2 * wanted).max(wanted + 8).min(n);
    // Cholesky where K - sigma M is positive definite (a stable structure),
    // the pivoting LU otherwise (an unstable one). A shift at which K - sigma M
    // factorises only through round-off (sigma = 0 for a free structure)
    // turns every start vector into a rigid-body motion, the subspace
    // loses its rank (no Ritz mass): then the next shift is tried.
    let mut last = SymmetricError::Singular { sigma: 0.0 };
    for cholesky in [true, false] {
        for sigma in shifts(k, m) {
            let Some(factor) = Factor::new(&shifted(k, m, sigma), cholesky) else {
                last = SymmetricError::Singular { sigma };
                continue;
            };
            match iterate(k, m, wanted, q, factor, sigma) {
                Err(e @ (SymmetricError::NoMass { .. } | SymmetricError::Singular { .. })) => last = e,
                Ok(pairs) if !clear_of_shift(k, &pairs.0, &pairs.1, sigma) => {
                    last = SymmetricError::Singular { sigma };
                }
                done => return done,
            }
        }
    }
    Err(last)
}

/// The subspace iteration with a factorised `K - sigma M`.
fn iterate(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    wanted: usize,
    q: usize,
    mut factor: Factor,
    sigma: f64,
) -> Result<Pairs, SymmetricError> {
    let n = k.nrows();
    // start: the mass diagonal and deterministic pseudo-random columns (Bathe's
    // choice of unit vectors is replaced by dense ones, which see every mode)
    let diag_m = dense_diagonal(m);
    let mut x = DMatrix::from_fn(n, q, |i, j| {
        if j == 0 {
            diag_m[i]
        } else {
            (0.37 * (i + 1) as f64 * (j + 1) as f64 + 0.11 * j as f64).sin()
        }
    });
    let per_row = entries_per_row(k).max(1) as f64;
    let mut previous: Vec<f64> = Vec::new();
    let mut last_changes: Vec<f64> = Vec::new();
    for iteration in 1..=MAX_ITERATIONS {
        let rhs = multiply(m, &x);
        let mut y = rhs.clone();
        if !factor.solve(&mut y) {
            return Err(SymmetricError::Singular { sigma });
        }
        // (K - sigma M) Y = M X gives K Y = M X + sigma M Y: the projection
        // of K needs no product with K, whose entries (shear and axial
        // stiffness) would cancel to round-off on smooth bending shapes
        let mr = y.transpose() * multiply(m, &y);
        let kr = y.transpose() * &rhs + &mr * sigma;
        let kr = (&kr + kr.transpose()) * 0.5;
        let (lambda, basis) = ritz(&kr, &mr, sigma).ok_or(SymmetricError::NoMass { iteration })?;
        x = &y * basis;
        if previous.len() == lambda.len() {
            // stationary to TOLERANCE; or stagnant within the round-off of the
            // Ritz value itself (x is M-orthonormal, so delta_i needs no
            // division): a change that no longer shrinks is round-off noise
            let bounds = absolute_forms(k, &x.columns(0, wanted).into_owned());
            let changes: Vec<f64> = (0..wanted).map(|i| (lambda[i] - previous[i]).abs()).collect();
            let settled = (0..wanted).all(|i| {
                changes[i] <= TOLERANCE * lambda[i].abs()
                    || (changes[i] <= per_row * f64::EPSILON * bounds[i]
                        && last_changes.get(i).is_some_and(|&c| changes[i] >= 0.5 * c))
            });
            if settled {
                return Ok((lambda, x, sigma, iteration));
            }
            if iteration == MAX_ITERATIONS {
                let mode = (0..wanted)
                    .max_by(|&i, &j| (changes[i] / lambda[i].abs()).total_cmp(&(changes[j] / lambda[j].abs())))
                    .unwrap_or(0);
                return Err(SymmetricError::NotConverged {
                    iterations: iteration,
                    mode,
                    change: changes[mode] / lambda[mode].abs(),
                });
            }
            last_changes = changes;
        }
        previous = lambda;
    }
    unreachable!("the last iteration returns")
}
