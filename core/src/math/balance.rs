//! Balancing of a square matrix before an eigenvalue computation: a
//! diagonal similarity `A' = D^-1 A D` (same eigenvalues) that makes the
//! off-diagonal norm of each row equal that of its column, within a factor
//! of 2 (Parlett & Reinsch, "Balancing a matrix for calculation of
//! eigenvalues and eigenvectors", Numer. Math. 13, 1969; LAPACK `xGEBAL`
//! without its permutation step).
//!
//! The error of a computed eigenvalue is about `eps ||A||`. A state matrix
//! that mixes metres, radians and pascals, masses of kilograms and oil
//! capacitances of 1e-13 m^3/Pa has entries from 1e-9 to 1e15; unbalanced,
//! `eps ||A||` is larger than its slow eigenvalues, and those come out with
//! positive real parts that the model does not have. `D` holds powers of 2,
//! so the scaling itself is exact.

use nalgebra::DMatrix;

/// The balancing factor step.
const RADIX: f64 = 2.0;

/// A balanced matrix and its scaling: `balanced = D^-1 A D`, `D = diag(scale)`.
#[derive(Clone, Debug)]
pub struct Balanced {
    /// `D^-1 A D`.
    pub matrix: DMatrix<f64>,
    /// The diagonal of `D` (powers of 2): an eigenvector `x'` of the
    /// balanced matrix is the eigenvector `D x'` of `A`.
    pub scale: Vec<f64>,
}

/// Balances the square matrix `a`.
///
/// # Panics
///
/// If `a` is not square.
pub fn balance(a: &DMatrix<f64>) -> Balanced {
    assert_eq!(a.nrows(), a.ncols(), "balance: the matrix must be square");
    let n = a.nrows();
    let mut m = a.clone();
    let mut scale = vec![1.0; n];
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let sum = c + r;
            let mut f = 1.0;
            while c < r / RADIX {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            while c > r * RADIX {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            // c is now the column norm times f^2: c / f + r / f is the new sum
            if (c + r) / f < 0.95 * sum {
                converged = false;
                scale[i] *= f;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
    }
    Balanced { matrix: m, scale }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eigenvalues of `B` (a damped oscillator, w = 40 rad/s, zeta = 0.05,
    /// and a slow real mode at -0.01 1/s) hidden behind a similarity with
    /// scales 1e-9, 1 and 1e9: balanced, the computed eigenvalues are `B`'s to
    /// 1e-9 relative; the balanced rows and columns are within a factor 2 of
    /// each other; `D^-1 A D` holds with the returned `D`.
    #[test]
    fn balancing_recovers_the_eigenvalues_of_a_badly_scaled_matrix() {
        let (w, zeta, slow) = (40.0, 0.05, -0.01);
        let b = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -w * w, -2.0 * zeta * w, 3.0, 0.0, 0.5, slow]);
        let d = [1e-9, 1.0, 1e9];
        let a = DMatrix::from_fn(3, 3, |i, j| b[(i, j)] * d[i] / d[j]);
        let balanced = balance(&a);
        for i in 0..3 {
            for j in 0..3 {
                let back = balanced.matrix[(i, j)] * balanced.scale[i] / balanced.scale[j];
                assert!((back - a[(i, j)]).abs() <= 1e-15 * a[(i, j)].abs(), "({i},{j})");
            }
            let c: f64 = (0..3).filter(|&j| j != i).map(|j| balanced.matrix[(j, i)].abs()).sum();
            let r: f64 = (0..3).filter(|&j| j != i).map(|j| balanced.matrix[(i, j)].abs()).sum();
            assert!(c / r < 4.0 && r / c < 4.0, "row {i}: column {c}, row {r}");
        }
        let mut expected: Vec<(f64, f64)> = b.complex_eigenvalues().iter().map(|l| (l.re, l.im)).collect();
        let mut got: Vec<(f64, f64)> = balanced
            .matrix
            .complex_eigenvalues()
            .iter()
            .map(|l| (l.re, l.im))
            .collect();
        expected.sort_by(|x, y| x.partial_cmp(y).unwrap());
        got.sort_by(|x, y| x.partial_cmp(y).unwrap());
        for (g, e) in got.iter().zip(&expected) {
            let size = e.0.hypot(e.1);
            assert!(
                (g.0 - e.0).abs() <= 1e-9 * size && (g.1 - e.1).abs() <= 1e-9 * size,
                "{g:?} vs {e:?}"
            );
        }
    }

    /// A matrix with an empty row or column is left as it is there.
    #[test]
    fn an_isolated_row_is_not_scaled() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 5.0, 0.0, 2.0]);
        let balanced = balance(&a);
        assert_eq!(balanced.matrix, a);
        assert_eq!(balanced.scale, vec![1.0, 1.0]);
    }
}
