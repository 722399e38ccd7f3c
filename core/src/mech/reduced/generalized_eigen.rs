//! The lowest eigenpairs of `K phi = omega^2 M phi` for a symmetric positive
//! definite `K` and a symmetric positive semi-definite `M` (massless unknowns
//! allowed, as with beams without rotary inertia).
//!
//! With `K = L L^T` (Cholesky) the problem becomes the standard symmetric one
//! `L^-1 M L^-T y = mu y`, `mu = 1 / omega^2`, `phi = L^-T y`; the largest `mu`
//! are the lowest frequencies and `mu = 0` belongs to massless directions
//! (infinite frequency), which are never returned.

use nalgebra::{DMatrix, DVector};

/// Mass-normalised eigenpairs, lowest frequency first.
#[derive(Clone, Debug)]
pub(crate) struct Eigenpairs {
    /// `omega^2`, ascending.
    pub(crate) omega_sq: Vec<f64>,
    /// Columns `phi_k` with `phi_k^T M phi_k = 1`.
    pub(crate) vectors: DMatrix<f64>,
}

/// Relative size below which `mu` counts as a massless direction.
const MASSLESS: f64 = 1e-12;

/// Up to `count` lowest eigenpairs; `None` when `K` is not positive definite.
pub(crate) fn lowest_eigenpairs(k: &DMatrix<f64>, m: &DMatrix<f64>, count: usize) -> Option<Eigenpairs> {
    let n = k.nrows();
    if n == 0 {
        return Some(Eigenpairs {
            omega_sq: Vec::new(),
            vectors: DMatrix::zeros(0, 0),
        });
    }
    let sym_k = (k + k.transpose()) * 0.5;
    let chol = sym_k.cholesky()?;
    let l = chol.l();
    // A = L^-1 M L^-T, formed by two triangular solves
    let x = l.solve_lower_triangular(m)?;
    let a = l.solve_lower_triangular(&x.transpose())?;
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let mu_max = eig.eigenvalues.iter().fold(0.0_f64, |acc, &x| acc.max(x));
    let lt = l.transpose();
    let mut omega_sq = Vec::new();
    let mut vectors = Vec::new();
    for &i in order.iter().take(count) {
        let mu = eig.eigenvalues[i];
        if mu <= MASSLESS * mu_max || mu <= 0.0 {
            break;
        }
        let y: DVector<f64> = eig.eigenvectors.column(i).into_owned();
        let phi = lt.solve_upper_triangular(&y)? / mu.sqrt();
        omega_sq.push(1.0 / mu);
        vectors.push(phi);
    }
    let vectors = if vectors.is_empty() {
        DMatrix::zeros(n, 0)
    } else {
        DMatrix::from_columns(&vectors)
    };
    Some(Eigenpairs { omega_sq, vectors })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two masses m on springs k (wall-k-m-k-m): omega^2 = (3 -+ sqrt 5) k / (2 m)
    /// (Den Hartog, Mechanical Vibrations, two-degree-of-freedom chain).
    #[test]
    fn two_mass_chain_matches_den_hartog() {
        let (kk, mm) = (1000.0, 2.0);
        let k = DMatrix::from_row_slice(2, 2, &[2.0 * kk, -kk, -kk, kk]);
        let m = DMatrix::from_diagonal(&DVector::from_vec(vec![mm, mm]));
        let e = lowest_eigenpairs(&k, &m, 2).unwrap();
        let exact = [
            (3.0 - 5f64.sqrt()) * kk / (2.0 * mm),
            (3.0 + 5f64.sqrt()) * kk / (2.0 * mm),
        ];
        for i in 0..2 {
            assert!((e.omega_sq[i] - exact[i]).abs() < 1e-10 * exact[i]);
            let phi = e.vectors.column(i);
            assert!(((phi.transpose() * &m * phi)[0] - 1.0).abs() < 1e-12);
        }
    }

    /// A massless unknown gives no mode: only one of the two is returned.
    #[test]
    fn massless_direction_is_not_a_mode() {
        let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]);
        let m = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 0.0]));
        let e = lowest_eigenpairs(&k, &m, 2).unwrap();
        assert_eq!(e.omega_sq.len(), 1);
        // static condensation of the massless unknown: k_eff = 2 - 1 = 1
        assert!((e.omega_sq[0] - 1.0).abs() < 1e-12);
    }
}
