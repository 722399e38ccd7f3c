//! Hinge / bearing between two nodes (seed 000 ch. 2.3.4, 3.1.1): stiff in
//! translation and in rotation about the two axes normal to the hinge axis,
//! free (or sprung) about the axis, for any size of relative rotation.
//!
//! With `a` the hinge axis, `b` a unit vector normal to it, `c = a x b`, all
//! fixed in both node triads (= global axes in the reference state), and
//! `e = X_B - X_A` the reference offset of node B from node A:
//!
//! - translation: `k_t |x_B - x_A - R_A e|^2 / 2` (the attachment point moves with node A);
//! - tilt: `k_r |R_B a - R_A a|^2 / 2` (zero for any rotation about the common axis;
//!   `|R_B a - R_A a|` is the misalignment angle to first order);
//! - about the axis, when sprung: `k_h theta^2 / 2`,
//!   `theta = atan2((R_A c).(R_B b), (R_A b).(R_B b))` in `(-pi, pi]`.
//!
//! The energy depends on the nodes through rotating vectors `q = R z`; the
//! gradient and Hessian follow from `dq/dPsi = -R ~z T` and the geometric
//! term of [`super::rotated::rotated_hessian`] ([`super::joint_frame`]), so
//! the tangent is exact.

use nalgebra::{Matrix3, Vector3};

use super::error::{MechError, finite_vector, non_negative, positive};
use super::joint_frame::{JointRotations, JointTriad, vector_at};
use super::node::NodeDofs;
use super::rotated::{rotated_hessian, rotated_jacobian};
use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

/// A hinge between nodes A and B.
#[derive(Clone, Debug)]
pub struct Hinge {
    name: String,
    ids: Vec<UnknownId>,
    offset: Vector3<f64>,
    axis: Vector3<f64>,
    normal: Vector3<f64>,
    binormal: Vector3<f64>,
    k_translation: f64,
    k_tilt: f64,
    k_axial: Option<f64>,
}

/// Rotating vectors of the hinge energy: (node 0 = A or 1 = B, vector in the triad).
const VECTORS: usize = 6;

struct HingeState {
    d: [Vector3<f64>; 2],
    rotations: JointRotations<VECTORS>,
}

/// Generalised-coordinate blocks of the hinge energy: `d_A`, `d_B`, then
/// the rotating vectors `q_k` (block `2 + k`).
const BLOCKS: usize = 2 + VECTORS;

/// Gradient and (optionally) the non-zero Hessian blocks of the hinge
/// energy over the generalised-coordinate blocks.
struct Energy {
    g: [Vector3<f64>; BLOCKS],
    h: [[Option<Matrix3<f64>>; BLOCKS]; BLOCKS],
}

impl Energy {
    fn add_h(&mut self, i: usize, j: usize, m: Matrix3<f64>) {
        let blk = &mut self.h[i][j];
        *blk = Some(blk.map_or(m, |b| b + m));
    }
}

/// `f = J^T g` into the residual, block by block.
fn add_gradient(e: &Energy, chain: &[(usize, Matrix3<f64>); BLOCKS], out: &mut LocalContribution) {
    for (g, (at, j)) in e.g.iter().zip(chain) {
        let mut r = out.residual.fixed_rows_mut::<3>(*at);
        r += j.transpose() * g;
    }
}

impl Hinge {
    /// A hinge with axis `axis` (global, reference state) between `nodes` at
    /// `positions`; stiffnesses `k_translation` (N/m), `k_tilt` (N m/rad) and,
    /// about the axis, `k_axial` (N m/rad; `None` = free).
    pub fn new(
        name: impl Into<String>,
        nodes: [NodeDofs; 2],
        positions: [Vector3<f64>; 2],
        axis: Vector3<f64>,
        k_translation: f64,
        k_tilt: f64,
        k_axial: Option<f64>,
    ) -> Result<Self, MechError> {
        let name = name.into();
        finite_vector(&name, "node A position", &positions[0])?;
        finite_vector(&name, "node B position", &positions[1])?;
        finite_vector(&name, "axis", &axis)?;
        positive(&name, "translational stiffness", k_translation)?;
        positive(&name, "tilt stiffness", k_tilt)?;
        if let Some(k) = k_axial {
            non_negative(&name, "axial rotational stiffness", k)?;
        }
        let triad = JointTriad::new(&name, &axis, "the hinge axis is zero")?;
        let mut ids = nodes[0].ids().to_vec();
        ids.extend(nodes[1].ids());
        Ok(Self {
            name,
            ids,
            offset: positions[1] - positions[0],
            axis: triad.axis,
            normal: triad.normal,
            binormal: triad.binormal,
            k_translation,
            k_tilt,
            k_axial,
        })
    }

    /// (node, vector in the triad) of the rotating vectors:
    /// `R_A e, R_A a, R_B a, R_A b, R_B b, R_A c`.
    fn vectors(&self) -> [(usize, Vector3<f64>); VECTORS] {
        [
            (0, self.offset),
            (0, self.axis),
            (1, self.axis),
            (0, self.normal),
            (1, self.normal),
            (0, self.binormal),
        ]
    }

    fn state(&self, u: &[f64]) -> HingeState {
        HingeState {
            d: [vector_at(u, 0), vector_at(u, 6)],
            rotations: JointRotations::at(u, &self.vectors()),
        }
    }

    /// Gradient (and with `hessian` the Hessian) of the hinge energy over
    /// the generalised-coordinate blocks `d_A, d_B, q_0 .. q_5`.
    fn energy(&self, s: &HingeState, hessian: bool) -> Energy {
        let mut e = Energy {
            g: [Vector3::zeros(); BLOCKS],
            h: [[None; BLOCKS]; BLOCKS],
        };
        let i3 = Matrix3::<f64>::identity();
        // translation: gap = d_B - d_A + e - R_A e (block 2 is q_0 = R_A e)
        let gap = s.d[1] - s.d[0] + self.offset - s.rotations.q[0];
        let kt = self.k_translation;
        let rows = [(0usize, -1.0), (1, 1.0), (2, -1.0)];
        for &(i, si) in &rows {
            e.g[i] += gap * (kt * si);
            if hessian {
                for &(j, sj) in &rows {
                    e.add_h(i, j, i3 * (kt * si * sj));
                }
            }
        }
        // tilt: R_B a - R_A a (blocks 3 and 4)
        let tilt = s.rotations.q[2] - s.rotations.q[1];
        let kr = self.k_tilt;
        let rows = [(3usize, -1.0), (4, 1.0)];
        for &(i, si) in &rows {
            e.g[i] += tilt * (kr * si);
            if hessian {
                for &(j, sj) in &rows {
                    e.add_h(i, j, i3 * (kr * si * sj));
                }
            }
        }
        // about the axis: theta = atan2(y, x), x = q3.q4, y = q5.q4 (blocks 5, 6, 7)
        if let Some(kh) = self.k_axial {
            let (theta, x, y) = Self::angle(&s.rotations.q);
            let r2 = x * x + y * y;
            if r2 > 0.0 {
                let (tx, ty) = (-y / r2, x / r2);
                let zero = Vector3::zeros();
                // dx/dq and dy/dq over (q3, q4, q5)
                let gx = [s.rotations.q[4], s.rotations.q[3], zero];
                let gy = [zero, s.rotations.q[5], s.rotations.q[4]];
                let gt: [Vector3<f64>; 3] = std::array::from_fn(|a| gx[a] * tx + gy[a] * ty);
                for (a, gta) in gt.iter().enumerate() {
                    e.g[5 + a] += gta * (kh * theta);
                }
                if hessian {
                    let (txx, tyy, txy) = (
                        2.0 * x * y / (r2 * r2),
                        -2.0 * x * y / (r2 * r2),
                        (y * y - x * x) / (r2 * r2),
                    );
                    for a in 0..3 {
                        for b in 0..3 {
                            let mut ht = gx[a] * gx[b].transpose() * txx
                                + (gx[a] * gy[b].transpose() + gy[a] * gx[b].transpose()) * txy
                                + gy[a] * gy[b].transpose() * tyy;
                            // d2x/dq3 dq4 = I, d2y/dq5 dq4 = I
                            if matches!((a, b), (0, 1) | (1, 0)) {
                                ht += i3 * tx;
                            }
                            if matches!((a, b), (2, 1) | (1, 2)) {
                                ht += i3 * ty;
                            }
                            e.add_h(5 + a, 5 + b, (gt[a] * gt[b].transpose() + ht * theta) * kh);
                        }
                    }
                }
            }
        }
        e
    }

    /// Per block: the first local unknown it maps to and its Jacobian
    /// (identity for the displacements, `dq/dPsi` for the rotating vectors).
    fn chain(&self, s: &HingeState) -> [(usize, Matrix3<f64>); BLOCKS] {
        let vs = self.vectors();
        std::array::from_fn(|b| match b {
            0 => (0, Matrix3::identity()),
            1 => (6, Matrix3::identity()),
            _ => {
                let (node, z) = &vs[b - 2];
                (
                    6 * node + 3,
                    rotated_jacobian(&s.rotations.r[*node], &s.rotations.t[*node], z),
                )
            }
        })
    }

    /// Relative rotation angle about the axis, rad.
    fn angle(q: &[Vector3<f64>; VECTORS]) -> (f64, f64, f64) {
        let x = q[3].dot(&q[4]);
        let y = q[5].dot(&q[4]);
        (y.atan2(x), x, y)
    }
}

impl Element for Hinge {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, _ctx: &EvalContext, state: &LocalState, out: &mut LocalContribution) {
        let s = self.state(state.u);
        let e = self.energy(&s, true);
        let chain = self.chain(&s);
        add_gradient(&e, &chain, out);
        // K = J^T H J block by block, plus the geometric terms of the rotating vectors
        for (a, row) in e.h.iter().enumerate() {
            for (b, blk) in row.iter().enumerate() {
                if let Some(h) = blk {
                    let (ra, ja) = &chain[a];
                    let (cb, jb) = &chain[b];
                    let mut v = out.k.fixed_view_mut::<3, 3>(*ra, *cb);
                    v += ja.transpose() * h * jb;
                }
            }
        }
        for (k, (node, z)) in self.vectors().iter().enumerate() {
            let lam = e.g[2 + k];
            if lam.norm() > 0.0 {
                let geo = rotated_hessian(
                    &s.rotations.psi[*node],
                    &s.rotations.r[*node],
                    &s.rotations.t[*node],
                    z,
                    &lam,
                );
                let at = 6 * node + 3;
                let mut v = out.k.fixed_view_mut::<3, 3>(at, at);
                v += geo;
            }
        }
    }

    fn evaluate_residual(&self, _ctx: &EvalContext, state: &LocalState, out: &mut LocalContribution) {
        let s = self.state(state.u);
        let e = self.energy(&s, false);
        add_gradient(&e, &self.chain(&s), out);
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("angle", "rad"),
            OutputSpec::new("tilt", "rad"),
            OutputSpec::new("force", "N"),
            EnergyTerm::StrainEnergy.spec(),
        ]
    }

    /// Angle about the axis, tilt, bearing force, and the spring energy
    /// `k_t |gap|^2 / 2 + k_r |R_B a - R_A a|^2 / 2 (+ k_h theta^2 / 2)`, J.
    fn outputs(&self, _ctx: &EvalContext, state: &LocalState, out: &mut [f64]) {
        let s = self.state(state.u);
        let theta = Self::angle(&s.rotations.q).0;
        let gap = (s.d[1] - s.d[0] + self.offset - s.rotations.q[0]).norm();
        let tilt = (s.rotations.q[2] - s.rotations.q[1]).norm();
        out[0] = theta;
        out[1] = tilt;
        out[2] = self.k_translation * gap;
        out[3] = 0.5 * (self.k_translation * gap * gap + self.k_tilt * tilt * tilt)
            + self.k_axial.map_or(0.0, |kh| 0.5 * kh * theta * theta);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::so3::{exp, log, tangent};
    use crate::mech::node::add_node;
    use crate::model::{Model, Signals};

    fn eval(h: &Hinge, u: &[f64]) -> LocalContribution {
        let signals = Signals::new();
        let z = vec![0.0; 12];
        let mut out = LocalContribution::new(12);
        h.evaluate(
            &EvalContext {
                t: 0.0,
                signals: &signals,
            },
            &LocalState { u, v: &z, a: &z },
            &mut out,
        );
        out
    }

    /// A free hinge carries no load for any relative rotation about its axis (here
    /// 2.8 rad with both nodes also rotated by a common 1.3 rad), a sprung one gives
    /// the moment k_h theta about the axis, and a tilt of the axis is resisted with
    /// the moment k_r phi to first order.
    #[test]
    fn hinge_is_free_about_its_axis_and_stiff_about_the_others() {
        let mut m = Model::new();
        let nodes = [add_node(&mut m, "a", 1.0, 1.0), add_node(&mut m, "b", 1.0, 1.0)];
        let axis = Vector3::new(0.0, 0.6, 0.8);
        let pos = [Vector3::zeros(), Vector3::zeros()];
        let free = Hinge::new("h", nodes, pos, axis, 1e6, 1e4, None).unwrap();
        let common = exp(&Vector3::new(0.4, -1.1, 0.5));
        let theta = 2.8;
        let pa = log(&common);
        let pb = log(&(common * exp(&(axis * theta))));
        let mut u = vec![0.0; 12];
        u[3..6].copy_from_slice(pa.as_slice());
        u[9..12].copy_from_slice(pb.as_slice());
        assert!(eval(&free, &u).residual.amax() < 1e-9, "{}", eval(&free, &u).residual);
        let kh = 50.0;
        let sprung = Hinge::new("h", nodes, pos, axis, 1e6, 1e4, Some(kh)).unwrap();
        let r = eval(&sprung, &u).residual;
        // generalised moment on node B's rotation vector: T_B^T (R_B^T m_spatial)
        let m_spatial = common * axis * (kh * theta);
        let tb = tangent(&pb);
        let expected = tb.transpose() * exp(&pb).transpose() * m_spatial;
        let got = Vector3::new(r[9], r[10], r[11]);
        assert!((got - expected).norm() < 1e-9 * expected.norm(), "{got} vs {expected}");
        // a small tilt phi about an axis normal to the hinge axis
        let phi = 1e-4;
        let normal = Vector3::x();
        let mut u = vec![0.0; 12];
        u[9..12].copy_from_slice((normal * phi).as_slice());
        let r = eval(&free, &u).residual;
        assert!((r[9] - 1e4 * phi).abs() < 1e-6 * 1e4 * phi, "tilt moment {}", r[9]);
    }
}
