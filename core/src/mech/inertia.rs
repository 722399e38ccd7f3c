//! Rotary inertia of a rigid triad with a material inertia tensor `J`
//! (seed 000 eq. 35-37): with `W = T Psi'` and `W' = T Psi'' + dT/dt Psi'`,
//! the generalised inertial moment is `f = T^T (J W' + W x J W)` and
//!
//! - `M = T^T J T`,
//! - `C = T^T (J C4(Psi', Psi) + (~W J - ~(J W)) T)` (gyroscopic, eq. 36),
//! - `K = C2(h, Psi) + T^T (J (C1(Psi'', Psi) + C5(Psi', Psi)) + (~W J - ~(J W)) C1(Psi', Psi))`
//!   with `h = J W' + W x J W` (centrifugal, eq. 37).

use nalgebra::{Matrix3, Vector3};

use crate::math::so3::{Rotation, skew};

/// Inertial moment and its three Jacobians for one rotating triad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotaryInertia {
    /// Generalised inertial moment on the rotation-vector rows.
    pub force: Vector3<f64>,
    /// d force / d Psi.
    pub k: Matrix3<f64>,
    /// d force / d Psi'.
    pub c: Matrix3<f64>,
    /// d force / d Psi''.
    pub m: Matrix3<f64>,
}

/// Evaluates the rotary inertia `j` (material frame of the triad) at rotation
/// vector `psi` with rates `psi_dot`, `psi_ddot`.
pub fn rotary_inertia(
    j: &Matrix3<f64>,
    psi: &Vector3<f64>,
    psi_dot: &Vector3<f64>,
    psi_ddot: &Vector3<f64>,
) -> RotaryInertia {
    let rot = Rotation::new(psi);
    let t = rot.t;
    let c1v = rot.c1(psi_dot);
    let t_dot = rot.tangent_rate(psi_dot);
    let w = t * psi_dot;
    let w_dot = t * psi_ddot + t_dot * psi_dot;
    let jw = j * w;
    let h = j * w_dot + w.cross(&jw);
    let gyro = skew(&w) * j - skew(&jw);
    let tt = t.transpose();
    RotaryInertia {
        force: tt * h,
        m: tt * j * t,
        c: tt * (j * (c1v + t_dot) + gyro * t),
        k: rot.c2(&h) + tt * (j * (rot.c1(psi_ddot) + rot.c5(psi_dot)) + gyro * c1v),
    }
}

/// The inertial moment `f = T^T (J W' + W x J W)` of [`rotary_inertia`]
/// alone, by the same operations (for residual-only evaluations).
pub fn rotary_inertia_force(
    j: &Matrix3<f64>,
    psi: &Vector3<f64>,
    psi_dot: &Vector3<f64>,
    psi_ddot: &Vector3<f64>,
) -> Vector3<f64> {
    let rot = Rotation::new(psi);
    let t = rot.t;
    let t_dot = rot.tangent_rate(psi_dot);
    let w = t * psi_dot;
    let w_dot = t * psi_ddot + t_dot * psi_dot;
    let jw = j * w;
    let h = j * w_dot + w.cross(&jw);
    t.transpose() * h
}
