//! Finite rotations in the material description (seed 000 ch. 2.1, App. A).
//!
//! A rotation is parametrised by its total rotation vector `Psi` (angle
//! `psi = |Psi|` about the axis `Psi / psi`):
//!
//! - `R(Psi) = exp(~Psi) = I + (sin psi / psi) ~Psi + ((1 - cos psi) / psi^2) ~Psi^2` (seed eq. 3);
//! - `R(Psi + dPsi) = R(Psi) exp(~(T(Psi) dPsi))` to first order, with the material tangential
//!   transformation `T = I - g ~Psi + b ~Psi^2`, `g = (1 - cos psi) / psi^2`,
//!   `b = (psi - sin psi) / psi^3` (seed eq. 8, written with `~Psi^2 = Psi Psi^T - psi^2 I`);
//! - material angular velocity `W = T dPsi/dt` (eq. 11), acceleration `dW/dt = T Psi'' + dT/dt Psi'` (eq. 13).
//!
//! The derivative operators of Appendix A are defined here by what they
//! differentiate (the printed coefficient lists of eq. A.1-A.9 are garbled in
//! the seed; these definitions are re-derived and checked by the tests):
//!
//! - `C1(V, Psi) D = D_Psi(T V)[D]`, `C2(V, Psi) D = D_Psi(T^T V)[D]`;
//! - `C3(V, P, Psi) D = D_Psi(C1(P, Psi)^T V)[D]` (symmetric);
//! - `dT/dt = D_Psi T[Psi']`, `C4(Psi', Psi) = D_Psi'(dT/dt Psi') = C1(Psi', Psi) + dT/dt`;
//! - `C5(Psi', Psi) D = D_Psi(dT/dt Psi')[D] = D^2 T[Psi', D] Psi'`.
//!
//! All scalar coefficients are functions of `x = psi^2` and are evaluated by
//! their Taylor series below [`SERIES_SWITCH`], where the closed forms lose
//! digits by cancellation.

use nalgebra::{Matrix3, Vector3};

/// Rotation angle below which the coefficient functions use their series.
pub const SERIES_SWITCH: f64 = 2.0;

/// Number of series terms: at `x = psi^2 = 4` the first neglected term is below 1e-22.
const SERIES_TERMS: usize = 16;

/// Taylor coefficients `(-1)^k / (2k + p)!`, `k = 0 .. SERIES_TERMS`.
const fn series_coefficients(p: usize) -> [f64; SERIES_TERMS] {
    let mut c = [0.0; SERIES_TERMS];
    let mut k = 0;
    while k < SERIES_TERMS {
        let mut f = 1.0;
        let mut i = 2;
        while i <= 2 * k + p {
            f *= i as f64;
            i += 1;
        }
        c[k] = if k % 2 == 0 { 1.0 / f } else { -1.0 / f };
        k += 1;
    }
    c
}

const SINC_SERIES: [f64; SERIES_TERMS] = series_coefficients(1);
const G_SERIES: [f64; SERIES_TERMS] = series_coefficients(2);
const B_SERIES: [f64; SERIES_TERMS] = series_coefficients(3);

/// Series terms needed at `x = psi^2`: `(x_max, terms)` such that below
/// `x_max` every neglected term of the three series and of their first and
/// second derivatives is below `1e-17` times the leading term (an order
/// below the rounding of the sum); above the last entry all
/// [`SERIES_TERMS`] are used. Small rotations, the usual case, need 6-9.
const SERIES_TRUNCATION: [(f64, usize); 10] = [
    (1.0e-16, 3),
    (7.0e-8, 4),
    (6.9e-5, 5),
    (2.4e-3, 6),
    (2.2e-2, 7),
    (0.1, 8),
    (0.31, 9),
    (0.74, 10),
    (1.5, 11),
    (2.68, 12),
];

/// Number of series terms used at `x = psi^2` (see [`SERIES_TRUNCATION`]).
fn series_terms(x: f64) -> usize {
    SERIES_TRUNCATION
        .iter()
        .find(|&&(x_max, _)| x <= x_max)
        .map_or(SERIES_TERMS, |&(_, terms)| terms)
}

/// A polynomial in `x` with its first and second derivatives (Horner),
/// with the coefficients `c` (at least one).
fn horner(c: &[f64], x: f64) -> (f64, f64, f64) {
    let n = c.len();
    let mut p = c[n - 1];
    let mut dp = 0.0;
    let mut ddp = 0.0;
    for k in (0..n - 1).rev() {
        ddp = ddp * x + dp;
        dp = dp * x + p;
        p = p * x + c[k];
    }
    (p, dp, 2.0 * ddp)
}

/// The skew matrix `~a` with `~a b = a x b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The scalar functions of `x = psi^2` that build `R`, `T` and their
/// derivatives, with their first and second derivatives in `x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationCoefficients {
    /// `sin psi / psi`.
    pub sinc: f64,
    /// `g = (1 - cos psi) / psi^2`.
    pub g: f64,
    /// `dg/dx`.
    pub g_x: f64,
    /// `d2g/dx2`.
    pub g_xx: f64,
    /// `b = (psi - sin psi) / psi^3`.
    pub b: f64,
    /// `db/dx`.
    pub b_x: f64,
    /// `d2b/dx2`.
    pub b_xx: f64,
}

impl RotationCoefficients {
    /// The coefficients at rotation vector `psi` (series below [`SERIES_SWITCH`]).
    pub fn new(psi: &Vector3<f64>) -> Self {
        let angle: f64 = psi.norm();
        if angle < SERIES_SWITCH {
            Self::series(angle * angle)
        } else {
            Self::closed(angle)
        }
    }

    /// Taylor series in `x = psi^2` (as many terms as [`series_terms`] says): `sinc = sum (-1)^k x^k / (2k+1)!`,
    /// `g = sum (-1)^k x^k / (2k+2)!`, `b = sum (-1)^k x^k / (2k+3)!`.
    pub fn series(x: f64) -> Self {
        let m = series_terms(x);
        let (sinc, _, _) = horner(&SINC_SERIES[..m], x);
        let (g, g_x, g_xx) = horner(&G_SERIES[..m], x);
        let (b, b_x, b_xx) = horner(&B_SERIES[..m], x);
        Self {
            sinc,
            g,
            g_x,
            g_xx,
            b,
            b_x,
            b_xx,
        }
    }

    /// Closed forms at angle `psi > 0`, from the derivatives in `psi`:
    /// `f_x = f' / (2 psi)`, `f_xx = (f'' - f' / psi) / (4 psi^2)`.
    pub fn closed(psi: f64) -> Self {
        let (s, c) = psi.sin_cos();
        let p2 = psi * psi;
        let p3 = p2 * psi;
        let p4 = p3 * psi;
        let p5 = p4 * psi;
        let g = (1.0 - c) / p2;
        let dg = s / p2 - 2.0 * (1.0 - c) / p3;
        let ddg = c / p2 - 4.0 * s / p3 + 6.0 * (1.0 - c) / p4;
        let b = (psi - s) / p3;
        let db = -2.0 / p3 - c / p3 + 3.0 * s / p4;
        let ddb = 6.0 / p4 + s / p3 + 6.0 * c / p4 - 12.0 * s / p5;
        Self {
            sinc: s / psi,
            g,
            g_x: dg / (2.0 * psi),
            g_xx: (ddg - dg / psi) / (4.0 * p2),
            b,
            b_x: db / (2.0 * psi),
            b_xx: (ddb - db / psi) / (4.0 * p2),
        }
    }
}

/// The rotation matrix `R = exp(~Psi)` (seed eq. 3).
pub fn exp(psi: &Vector3<f64>) -> Matrix3<f64> {
    let c = RotationCoefficients::new(psi);
    let s = skew(psi);
    Matrix3::identity() + s * c.sinc + s * s * c.g
}

/// The rotation vector of a rotation matrix, angle in `[0, pi]`
/// (through the quaternion, Shepperd's branch choice, so it keeps full
/// precision near 0 and near pi).
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let (w, x, y, z);
    if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
        let q = 0.5 * (1.0 + tr).max(0.0).sqrt();
        w = q;
        x = (r[(2, 1)] - r[(1, 2)]) / (4.0 * q);
        y = (r[(0, 2)] - r[(2, 0)]) / (4.0 * q);
        z = (r[(1, 0)] - r[(0, 1)]) / (4.0 * q);
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let q = 0.5 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).max(0.0).sqrt();
        x = q;
        w = (r[(2, 1)] - r[(1, 2)]) / (4.0 * q);
        y = (r[(0, 1)] + r[(1, 0)]) / (4.0 * q);
        z = (r[(0, 2)] + r[(2, 0)]) / (4.0 * q);
    } else if r[(1, 1)] >= r[(2, 2)] {
        let q = 0.5 * (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).max(0.0).sqrt();
        y = q;
        w = (r[(0, 2)] - r[(2, 0)]) / (4.0 * q);
        x = (r[(0, 1)] + r[(1, 0)]) / (4.0 * q);
        z = (r[(1, 2)] + r[(2, 1)]) / (4.0 * q);
    } else {
        let q = 0.5 * (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).max(0.0).sqrt();
        z = q;
        w = (r[(1, 0)] - r[(0, 1)]) / (4.0 * q);
        x = (r[(0, 2)] + r[(2, 0)]) / (4.0 * q);
        y = (r[(1, 2)] + r[(2, 1)]) / (4.0 * q);
    }
    let (w, v) = if w < 0.0 {
        (-w, -Vector3::new(x, y, z))
    } else {
        (w, Vector3::new(x, y, z))
    };
    let n = v.norm();
    // psi = 2 atan2(n, w); psi / n by its series 2/w (1 - t^2/3 + t^4/5 - t^6/7), t = n/w, for small n
    let factor = if n < 1e-3 {
        let t2 = (n / w) * (n / w);
        2.0 / w * (1.0 - t2 / 3.0 + t2 * t2 / 5.0 - t2 * t2 * t2 / 7.0)
    } else {
        2.0 * n.atan2(w) / n
    };
    v * factor
}

/// The material tangential transformation `T(Psi) = I - g ~Psi + b ~Psi^2` (seed eq. 8).
pub fn tangent(psi: &Vector3<f64>) -> Matrix3<f64> {
    let c = RotationCoefficients::new(psi);
    let s = skew(psi);
    Matrix3::identity() - s * c.g + s * s * c.b
}

/// `D_Psi T[alpha] V`: the derivative of `T(Psi) V` in direction `alpha`.
pub fn dt_apply(psi: &Vector3<f64>, alpha: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let c = RotationCoefficients::new(psi);
    dt_apply_with(&c, psi, alpha, v)
}

fn dt_apply_with(c: &RotationCoefficients, psi: &Vector3<f64>, alpha: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let pa = psi.dot(alpha);
    let pv = psi.cross(v);
    let ppv = psi.cross(&pv);
    pv * (-2.0 * c.g_x * pa) - alpha.cross(v) * c.g
        + ppv * (2.0 * c.b_x * pa)
        + (alpha.cross(&pv) + psi.cross(&alpha.cross(v))) * c.b
}

/// `D^2_Psi T[alpha, beta] V`: the second derivative of `T(Psi) V` (symmetric in `alpha`, `beta`).
pub fn d2t_apply(psi: &Vector3<f64>, alpha: &Vector3<f64>, beta: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let c = RotationCoefficients::new(psi);
    d2t_apply_with(&c, psi, alpha, beta, v)
}

fn d2t_apply_with(
    c: &RotationCoefficients,
    psi: &Vector3<f64>,
    alpha: &Vector3<f64>,
    beta: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let pa = psi.dot(alpha);
    let pb = psi.dot(beta);
    let ab = alpha.dot(beta);
    let pv = psi.cross(v);
    let ppv = psi.cross(&pv);
    let av = alpha.cross(v);
    let bv = beta.cross(v);
    let mixed_a = alpha.cross(&pv) + psi.cross(&av);
    let mixed_b = beta.cross(&pv) + psi.cross(&bv);
    pv * (-(4.0 * c.g_xx * pa * pb + 2.0 * c.g_x * ab)) - bv * (2.0 * c.g_x * pa) - av * (2.0 * c.g_x * pb)
        + ppv * (4.0 * c.b_xx * pa * pb + 2.0 * c.b_x * ab)
        + mixed_b * (2.0 * c.b_x * pa)
        + mixed_a * (2.0 * c.b_x * pb)
        + (alpha.cross(&bv) + beta.cross(&av)) * c.b
}

/// `C1(V, Psi) = D_Psi(T V)` (seed App. A, eq. A.1).
pub fn c1(v: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let c = RotationCoefficients::new(psi);
    c1_with(&c, v, psi)
}

fn c1_with(c: &RotationCoefficients, v: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let pv = psi.cross(v);
    let ppv = psi.cross(&pv);
    let sv = skew(v);
    (pv * (-2.0 * c.g_x) + ppv * (2.0 * c.b_x)) * psi.transpose() + sv * c.g - (skew(&pv) + skew(psi) * sv) * c.b
}

/// `C2(V, Psi) = D_Psi(T^T V)` (seed App. A, eq. A.3).
pub fn c2(v: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    c2_with(&RotationCoefficients::new(psi), v, psi)
}

fn c2_with(c: &RotationCoefficients, v: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let pv = psi.cross(v);
    let ppv = psi.cross(&pv);
    let sv = skew(v);
    (pv * (2.0 * c.g_x) + ppv * (2.0 * c.b_x)) * psi.transpose() - sv * c.g - (skew(&pv) + skew(psi) * sv) * c.b
}

/// `C3(V, P, Psi) = D_Psi(C1(P, Psi)^T V)`, entries `V . D^2 T[e_i, e_j] P` (seed App. A, eq. A.5).
pub fn c3(v: &Vector3<f64>, p: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    c3_with(&RotationCoefficients::new(psi), v, p, psi)
}

fn c3_with(c: &RotationCoefficients, v: &Vector3<f64>, p: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        for j in i..3 {
            let val = v.dot(&d2t_apply_with(c, psi, &e[i], &e[j], p));
            m[(i, j)] = val;
            m[(j, i)] = val;
        }
    }
    m
}

/// `dT/dt = D_Psi T[Psi']` for the rate `psi_dot` (seed App. A, eq. A.4).
pub fn tangent_rate(psi: &Vector3<f64>, psi_dot: &Vector3<f64>) -> Matrix3<f64> {
    let c = RotationCoefficients::new(psi);
    tangent_rate_with(&c, psi, psi_dot)
}

fn tangent_rate_with(c: &RotationCoefficients, psi: &Vector3<f64>, psi_dot: &Vector3<f64>) -> Matrix3<f64> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut m = Matrix3::zeros();
    for j in 0..3 {
        m.set_column(j, &dt_apply_with(c, psi, psi_dot, &e[j]));
    }
    m
}

/// `C4(Psi', Psi) = D_Psi'(dT/dt Psi') = C1(Psi', Psi) + dT/dt` (seed App. A, eq. A.9).
pub fn c4(psi_dot: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let c = RotationCoefficients::new(psi);
    c1_with(&c, psi_dot, psi) + tangent_rate_with(&c, psi, psi_dot)
}

/// `C5(Psi', Psi) = D_Psi(dT/dt Psi')`, columns `D^2 T[Psi', e_j] Psi'` (seed App. A, eq. A.9).
pub fn c5(psi_dot: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    c5_with(&RotationCoefficients::new(psi), psi_dot, psi)
}

fn c5_with(c: &RotationCoefficients, psi_dot: &Vector3<f64>, psi: &Vector3<f64>) -> Matrix3<f64> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut m = Matrix3::zeros();
    for j in 0..3 {
        m.set_column(j, &d2t_apply_with(c, psi, psi_dot, &e[j], psi_dot));
    }
    m
}

/// A rotation vector with its coefficients, `R` and `T` evaluated once, for
/// elements that need several operators at the same point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation {
    /// The rotation vector.
    pub psi: Vector3<f64>,
    /// Its scalar coefficients.
    pub coefficients: RotationCoefficients,
    /// `R(Psi)`.
    pub r: Matrix3<f64>,
    /// `T(Psi)`.
    pub t: Matrix3<f64>,
}

impl Rotation {
    /// Evaluates the coefficients, `R` and `T` at `psi`.
    pub fn new(psi: &Vector3<f64>) -> Self {
        let c = RotationCoefficients::new(psi);
        let s = skew(psi);
        let s2 = s * s;
        Self {
            psi: *psi,
            coefficients: c,
            r: Matrix3::identity() + s * c.sinc + s2 * c.g,
            t: Matrix3::identity() - s * c.g + s2 * c.b,
        }
    }

    /// `C1(V, Psi)`.
    pub fn c1(&self, v: &Vector3<f64>) -> Matrix3<f64> {
        c1_with(&self.coefficients, v, &self.psi)
    }

    /// `C2(V, Psi)`.
    pub fn c2(&self, v: &Vector3<f64>) -> Matrix3<f64> {
        c2_with(&self.coefficients, v, &self.psi)
    }

    /// `C3(V, P, Psi)`.
    pub fn c3(&self, v: &Vector3<f64>, p: &Vector3<f64>) -> Matrix3<f64> {
        c3_with(&self.coefficients, v, p, &self.psi)
    }

    /// `dT/dt` for the rate `psi_dot`.
    pub fn tangent_rate(&self, psi_dot: &Vector3<f64>) -> Matrix3<f64> {
        tangent_rate_with(&self.coefficients, &self.psi, psi_dot)
    }

    /// `C4(Psi', Psi)`.
    pub fn c4(&self, psi_dot: &Vector3<f64>) -> Matrix3<f64> {
        self.c1(psi_dot) + self.tangent_rate(psi_dot)
    }

    /// `C5(Psi', Psi)`.
    pub fn c5(&self, psi_dot: &Vector3<f64>) -> Matrix3<f64> {
        c5_with(&self.coefficients, psi_dot, &self.psi)
    }
}

/// The rotation vector of the same rotation with angle at most pi, when
/// `|Psi| > pi` (`Psi (psi - 2 pi k) / psi`, `k = round(psi / 2 pi)`);
/// `None` when no rescaling is needed. Solvers call this between steps to
/// keep away from the singularity of `T` at `psi = 2 pi`.
pub fn rescale(psi: &Vector3<f64>) -> Option<Vector3<f64>> {
    let angle = psi.norm();
    if angle <= std::f64::consts::PI {
        return None;
    }
    let k = (angle / std::f64::consts::TAU).round();
    Some(psi * ((angle - k * std::f64::consts::TAU) / angle))
}

/// Rescales a rotation vector with its first and second time derivatives so
/// that the rotation, the material angular velocity `W = T Psi'` and the
/// angular acceleration `T Psi'' + dT/dt Psi'` are unchanged. `None` when no
/// rescaling is needed (or `T` of the new vector is singular, which cannot
/// happen for angles at most pi).
pub fn rescale_motion(
    psi: &Vector3<f64>,
    psi_dot: &Vector3<f64>,
    psi_ddot: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let new = rescale(psi)?;
    let t_old = tangent(psi);
    let t_new = tangent(&new);
    let inv = t_new.try_inverse()?;
    let w = t_old * psi_dot;
    let new_dot = inv * w;
    let w_dot = t_old * psi_ddot + tangent_rate(psi, psi_dot) * psi_dot;
    let new_ddot = inv * (w_dot - tangent_rate(&new, &new_dot) * new_dot);
    Some((new, new_dot, new_ddot))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The truncated series (Taylor series of sin, cos: `sinc`, `g`, `b`
    /// and their x-derivatives) agree with all 16 terms to rounding (4 ulp)
    /// on `[0, 4)`, at and just above every truncation limit.
    #[test]
    fn truncated_series_match_the_full_series_to_rounding() {
        let mut xs: Vec<f64> = (0..4000).map(|k| k as f64 * 1e-3).collect();
        for &(x_max, _) in &SERIES_TRUNCATION {
            xs.extend([x_max, x_max.next_up(), 1.01 * x_max]);
        }
        for x in xs.into_iter().filter(|&x| x < 4.0) {
            let m = series_terms(x);
            for series in [&SINC_SERIES, &G_SERIES, &B_SERIES] {
                let full = horner(series, x);
                let cut = horner(&series[..m], x);
                for (a, b) in [(cut.0, full.0), (cut.1, full.1), (cut.2, full.2)] {
                    assert!(
                        (a - b).abs() <= 4.0 * f64::EPSILON * b.abs(),
                        "x {x}, {m} terms: {a} vs {b}"
                    );
                }
            }
        }
    }

    fn samples() -> Vec<Vector3<f64>> {
        vec![
            Vector3::new(0.3, -0.7, 1.1),
            Vector3::new(1e-4, 2e-4, -3e-5),
            Vector3::new(-2.0, 0.5, 1.9),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.2, 0.9, -0.4),
            Vector3::new(3.0, -1.0, 0.2),
        ]
    }

    fn max_abs(m: &Matrix3<f64>) -> f64 {
        m.iter().fold(0.0_f64, |a, b| a.max(b.abs()))
    }

    /// Both branches of the coefficient functions agree at the switch
    /// `psi = 2` to near machine precision, and the series reproduces the
    /// Taylor coefficients at 0: g = 1/2, g_x = -1/24, g_xx = 2/720,
    /// b = 1/6, b_x = -1/120, b_xx = 2/5040.
    #[test]
    fn coefficient_series_and_closed_forms_agree_at_the_switch() {
        let s = RotationCoefficients::series(SERIES_SWITCH * SERIES_SWITCH);
        let c = RotationCoefficients::closed(SERIES_SWITCH);
        let pairs = [
            (s.sinc, c.sinc),
            (s.g, c.g),
            (s.g_x, c.g_x),
            (s.g_xx, c.g_xx),
            (s.b, c.b),
            (s.b_x, c.b_x),
            (s.b_xx, c.b_xx),
        ];
        for (k, (a, b)) in pairs.iter().enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * a.abs(),
                "coefficient {k}: series {a} closed {b}"
            );
        }
        let z = RotationCoefficients::series(0.0);
        assert_eq!(z.g, 0.5);
        assert!((z.g_x + 1.0 / 24.0).abs() < 1e-17);
        assert!((z.g_xx - 2.0 / 720.0).abs() < 1e-18);
        assert!((z.b - 1.0 / 6.0).abs() < 1e-17);
        assert!((z.b_x + 1.0 / 120.0).abs() < 1e-18);
        assert!((z.b_xx - 2.0 / 5040.0).abs() < 1e-19);
    }

    /// exp gives proper orthogonal matrices, log inverts it for angles in
    /// [0, pi) down to 1e-9 and close to pi.
    #[test]
    fn exp_is_a_rotation_and_log_inverts_it() {
        let mut cases = samples();
        cases.push(Vector3::new(1e-9, -2e-9, 0.0));
        let axis = Vector3::new(1.0, 2.0, -2.0).normalize();
        cases.push(axis * (std::f64::consts::PI - 1e-6));
        for psi in cases {
            let r = exp(&psi);
            assert!(max_abs(&(r.transpose() * r - Matrix3::identity())) < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            let back = log(&r);
            if psi.norm() > std::f64::consts::PI {
                // the other representative of the same rotation
                assert!(back.norm() <= std::f64::consts::PI && max_abs(&(exp(&back) - r)) < 1e-14);
                continue;
            }
            assert!(
                (back - psi).norm() <= 1e-12 * psi.norm().max(1e-300) + 1e-15,
                "{psi} -> {back}"
            );
        }
        // exp against the axis-angle formula of seed eq. 1 (Rodrigues)
        let psi: Vector3<f64> = Vector3::new(0.4, -0.2, 0.9);
        let n = psi.normalize();
        let p0 = Vector3::new(0.3, 1.0, -0.5);
        let angle: f64 = psi.norm();
        let p1 = p0 + n.cross(&n.cross(&p0)) * (1.0 - angle.cos()) + n.cross(&p0) * angle.sin();
        assert!((exp(&psi) * p0 - p1).norm() < 1e-15);
    }

    /// T(Psi) e_i against the central difference of log(R(Psi)^T R(Psi + h e_i)) / h (seed eq. 7-8).
    #[test]
    fn tangent_matches_central_difference_of_log() {
        let h = 1e-6;
        for psi in samples() {
            let r = exp(&psi);
            let t = tangent(&psi);
            for i in 0..3 {
                let mut e = Vector3::zeros();
                e[i] = h;
                let fd =
                    (log(&(r.transpose() * exp(&(psi + e)))) - log(&(r.transpose() * exp(&(psi - e))))) / (2.0 * h);
                assert!(
                    (fd - t.column(i)).norm() < 1e-9,
                    "psi {psi} column {i}: {fd} vs {}",
                    t.column(i)
                );
            }
        }
    }

    fn fd_matrix(f: impl Fn(&Vector3<f64>) -> Vector3<f64>, at: &Vector3<f64>, h: f64) -> Matrix3<f64> {
        let mut m = Matrix3::zeros();
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            m.set_column(j, &((f(&(at + e)) - f(&(at - e))) / (2.0 * h)));
        }
        m
    }

    fn assert_close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64, what: &str) {
        let err = max_abs(&(a - b));
        assert!(err <= tol * (1.0 + max_abs(b)), "{what}: analytic {a} difference {b}");
    }

    /// C1..C5 and dT/dt against central differences of what they differentiate (seed App. A).
    #[test]
    fn derivative_operators_match_central_differences() {
        let h = 1e-5;
        let v = Vector3::new(0.7, -1.3, 0.4);
        let p = Vector3::new(-0.2, 0.5, 0.8);
        let rate = Vector3::new(0.9, 0.3, -0.6);
        let acc = Vector3::new(-0.4, 1.1, 0.2);
        for psi in samples() {
            assert_close(&c1(&v, &psi), &fd_matrix(|q| tangent(q) * v, &psi, h), 1e-9, "C1");
            assert_close(
                &c2(&v, &psi),
                &fd_matrix(|q| tangent(q).transpose() * v, &psi, h),
                1e-9,
                "C2",
            );
            let c3a = c3(&v, &p, &psi);
            assert_close(&c3a, &fd_matrix(|q| c1(&p, q).transpose() * v, &psi, h), 1e-8, "C3");
            assert_close(&c3a, &c3a.transpose(), 1e-15, "C3 symmetry");
            // dT/dt along the path Psi + t Psi'
            let tdot_fd = (tangent(&(psi + rate * h)) - tangent(&(psi - rate * h))) / (2.0 * h);
            assert_close(&tangent_rate(&psi, &rate), &tdot_fd, 1e-9, "dT/dt");
            assert_close(
                &c4(&rate, &psi),
                &fd_matrix(|w| tangent_rate(&psi, w) * w, &rate, h),
                1e-9,
                "C4",
            );
            assert_close(
                &c5(&rate, &psi),
                &fd_matrix(|q| tangent_rate(q, &rate) * rate, &psi, h),
                1e-8,
                "C5",
            );
            // variation of the angular acceleration (seed eq. A.8) through C1, C4, C5
            let wdot = |q: &Vector3<f64>| tangent(q) * acc + tangent_rate(q, &rate) * rate;
            assert_close(
                &(c1(&acc, &psi) + c5(&rate, &psi)),
                &fd_matrix(wdot, &psi, h),
                1e-8,
                "A.8",
            );
        }
    }

    /// Rescaling keeps the rotation, the angular velocity and acceleration, and brings the angle below pi.
    #[test]
    fn rescaling_keeps_rotation_and_motion() {
        let psi = Vector3::new(3.0, 4.0, -2.0); // |psi| = 5.39 > pi
        let rate = Vector3::new(0.3, -0.2, 0.5);
        let acc = Vector3::new(-1.0, 0.4, 0.1);
        let (n, nd, ndd) = rescale_motion(&psi, &rate, &acc).expect("rescaled");
        assert!(n.norm() <= std::f64::consts::PI);
        assert!(max_abs(&(exp(&n) - exp(&psi))) < 1e-14);
        let w_old = tangent(&psi) * rate;
        let w_new = tangent(&n) * nd;
        assert!((w_old - w_new).norm() < 1e-13);
        let a_old = tangent(&psi) * acc + tangent_rate(&psi, &rate) * rate;
        let a_new = tangent(&n) * ndd + tangent_rate(&n, &nd) * nd;
        assert!((a_old - a_new).norm() < 1e-12);
        assert!(rescale(&Vector3::new(1.0, 1.0, 1.0)).is_none());
        let far = Vector3::new(0.0, 0.0, 7.0 * std::f64::consts::PI + 0.1);
        let r = rescale(&far).unwrap();
        assert!((r.z - (-std::f64::consts::PI + 0.1)).abs() < 1e-12);
    }
}
