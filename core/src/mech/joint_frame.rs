//! Kinematics shared by the two-node penalty joints ([`super::Hinge`],
//! [`super::SlidingJoint`]; seed 000 ch. 2.3.4, 3.1.1): the body-fixed triad
//! built from the joint axis, the node rotations from their rotation vectors,
//! the rotating vectors `q = R z` and the chain rule from the energy's
//! derivatives in `(d, q)` to the node unknowns.
//!
//! Both joints have node A's unknowns at local positions 0..6 and node B's at
//! 6..12 (translation, then rotation vector). A joint energy `E(y)` is written
//! in generalised coordinates `y` that hold the node translations and the
//! rotating vectors `q_k = R_node z_k`; with `g = dE/dy`, `H = d2E/dy2` and
//! `J = dy/du` (`dq/dPsi = -R ~z T`, [`super::rotated::rotated_jacobian`]),
//! the residual is `J^T g` and the tangent `J^T H J` plus, for every rotating
//! vector, the geometric term [`super::rotated::rotated_hessian`] of its force `g_q`.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::error::MechError;
use super::rotated::{rotated_hessian, rotated_jacobian};
use crate::math::so3::{exp, tangent};

/// Local position of node A's rotation vector; node B's is 6 further on.
const ROTATION_A: usize = 3;

/// The unit joint axis `a`, a unit normal `b` and the binormal `c = a x b`,
/// fixed in both node triads (= global axes in the reference state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTriad {
    pub axis: Vector3<f64>,
    pub normal: Vector3<f64>,
    pub binormal: Vector3<f64>,
}

impl JointTriad {
    /// The triad of the (finite) direction `axis` of element `element`;
    /// `zero_axis` is the error reason when the axis is zero.
    pub fn new(element: &str, axis: &Vector3<f64>, zero_axis: &'static str) -> Result<Self, MechError> {
        let n = axis.norm();
        if n.is_nan() || n <= 0.0 {
            return Err(MechError::BadOrientation {
                element: element.to_string(),
                reason: zero_axis,
            });
        }
        let a = axis / n;
        let helper = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let b = a.cross(&helper).normalize();
        Ok(Self {
            axis: a,
            normal: b,
            binormal: a.cross(&b),
        })
    }
}

/// The three entries of `u` from `at` as a vector.
pub fn vector_at(u: &[f64], at: usize) -> Vector3<f64> {
    Vector3::new(u[at], u[at + 1], u[at + 2])
}

/// Rotations of both joint nodes at one local state and the `V` rotating
/// vectors `q_k = R_{node_k} z_k` of a joint's energy.
pub struct JointRotations<const V: usize> {
    /// Rotation vectors of node A and node B.
    pub psi: [Vector3<f64>; 2],
    /// Rotation matrices `R = exp(~Psi)`.
    pub r: [Matrix3<f64>; 2],
    /// Tangent operators `T(Psi)`.
    pub t: [Matrix3<f64>; 2],
    /// The rotating vectors.
    pub q: [Vector3<f64>; V],
}

impl<const V: usize> JointRotations<V> {
    /// At local state `u`; `vectors[k] = (node 0 = A or 1 = B, z_k in that node's triad)`.
    pub fn at(u: &[f64], vectors: &[(usize, Vector3<f64>); V]) -> Self {
        let psi = [vector_at(u, ROTATION_A), vector_at(u, ROTATION_A + 6)];
        let r = [exp(&psi[0]), exp(&psi[1])];
        let t = [tangent(&psi[0]), tangent(&psi[1])];
        let q = std::array::from_fn(|k| r[vectors[k].0] * vectors[k].1);
        Self { psi, r, t, q }
    }

    /// Residual `J^T g` and tangent `J^T H J + sum_k A_k(g_{q_k})` in the
    /// local unknowns. `j` arrives with the rows of the coordinates that are
    /// not rotating vectors filled in; rotating vector `k` occupies rows
    /// `first_q_row + 3k` of `y`, and its rotation rows are written here.
    pub fn to_node_unknowns(
        &self,
        vectors: &[(usize, Vector3<f64>); V],
        g: &DVector<f64>,
        h: &DMatrix<f64>,
        mut j: DMatrix<f64>,
        first_q_row: usize,
    ) -> (DVector<f64>, DMatrix<f64>) {
        for (k, (node, z)) in vectors.iter().enumerate() {
            let jac = rotated_jacobian(&self.r[*node], &self.t[*node], z);
            j.fixed_view_mut::<3, 3>(first_q_row + 3 * k, 6 * node + ROTATION_A)
                .copy_from(&jac);
        }
        let f = j.transpose() * g;
        let mut k = j.transpose() * h * &j;
        for (kk, (node, z)) in vectors.iter().enumerate() {
            let row = first_q_row + 3 * kk;
            let lam = Vector3::new(g[row], g[row + 1], g[row + 2]);
            if lam.norm() > 0.0 {
                let geo = rotated_hessian(&self.psi[*node], &self.r[*node], &self.t[*node], z, &lam);
                let at = 6 * node + ROTATION_A;
                let mut v = k.fixed_view_mut::<3, 3>(at, at);
                v += geo;
            }
        }
        (f, k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The triad is right-handed and orthonormal for axes along and off the
    /// helper directions, and a zero axis is refused with the given reason.
    #[test]
    fn triad_is_orthonormal_and_right_handed() {
        for axis in [Vector3::x(), Vector3::new(0.0, 0.6, 0.8), Vector3::new(-2.0, 0.1, 0.3)] {
            let t = JointTriad::new("j", &axis, "zero").unwrap();
            let m = Matrix3::from_columns(&[t.axis, t.normal, t.binormal]);
            assert!((m.transpose() * m - Matrix3::identity()).amax() < 1e-15);
            assert!((m.determinant() - 1.0).abs() < 1e-15);
            assert!((t.axis - axis.normalize()).amax() < 1e-15);
        }
        assert_eq!(
            JointTriad::new("j", &Vector3::zeros(), "the axis is zero"),
            Err(MechError::BadOrientation {
                element: "j".into(),
                reason: "the axis is zero"
            })
        );
    }
}
