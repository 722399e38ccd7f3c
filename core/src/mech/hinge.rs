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
//! term of [`super::rotated::rotated_hessian`], so the tangent is exact.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::error::{MechError, finite_vector, non_negative, positive};
use super::node::NodeDofs;
use super::rotated::{rotated_hessian, rotated_jacobian};
use crate::math::so3::{exp, tangent};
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
    psi: [Vector3<f64>; 2],
    r: [Matrix3<f64>; 2],
    t: [Matrix3<f64>; 2],
    q: [Vector3<f64>; VECTORS],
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
        let n = axis.norm();
        if n.is_nan() || n <= 0.0 {
            return Err(MechError::BadOrientation {
                element: name,
                reason: "the hinge axis is zero",
            });
        }
        let a = axis / n;
        let helper = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let b = a.cross(&helper).normalize();
        let mut ids = nodes[0].ids().to_vec();
        ids.extend(nodes[1].ids());
        Ok(Self {
            name,
            ids,
            offset: positions[1] - positions[0],
            axis: a,
            normal: b,
            binormal: a.cross(&b),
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
        let v3 = |at: usize| Vector3::new(u[at], u[at + 1], u[at + 2]);
        let psi = [v3(3), v3(9)];
        let r = [exp(&psi[0]), exp(&psi[1])];
        let t = [tangent(&psi[0]), tangent(&psi[1])];
        let vs = self.vectors();
        let q = std::array::from_fn(|k| r[vs[k].0] * vs[k].1);
        HingeState {
            d: [v3(0), v3(6)],
            psi,
            r,
            t,
            q,
        }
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
        // generalised coordinates: d_A (0..3), d_B (3..6), q_k (6 + 3k ..)
        const N: usize = 6 + 3 * VECTORS;
        let mut g = DVector::<f64>::zeros(N);
        let mut h = DMatrix::<f64>::zeros(N, N);
        let i3 = Matrix3::<f64>::identity();
        let add_block = |h: &mut DMatrix<f64>, i: usize, j: usize, m: &Matrix3<f64>| {
            let mut v = h.fixed_view_mut::<3, 3>(i, j);
            v += m;
        };
        // translation: gap = d_B - d_A + e - R_A e
        let gap = s.d[1] - s.d[0] + self.offset - s.q[0];
        let kt = self.k_translation;
        let rows = [(0usize, -1.0), (3, 1.0), (6, -1.0)];
        for &(i, si) in &rows {
            let mut gi = g.fixed_rows_mut::<3>(i);
            gi += gap * (kt * si);
            for &(j, sj) in &rows {
                add_block(&mut h, i, j, &(i3 * (kt * si * sj)));
            }
        }
        // tilt: R_B a - R_A a
        let tilt = s.q[2] - s.q[1];
        let kr = self.k_tilt;
        for &(i, si) in &[(9usize, -1.0), (12, 1.0)] {
            let mut gi = g.fixed_rows_mut::<3>(i);
            gi += tilt * (kr * si);
            for &(j, sj) in &[(9usize, -1.0), (12, 1.0)] {
                add_block(&mut h, i, j, &(i3 * (kr * si * sj)));
            }
        }
        // about the axis: theta = atan2(y, x), x = q3.q4, y = q5.q4
        if let Some(kh) = self.k_axial {
            let (theta, x, y) = Self::angle(&s.q);
            let r2 = x * x + y * y;
            if r2 > 0.0 {
                let (tx, ty) = (-y / r2, x / r2);
                let (txx, tyy, txy) = (
                    2.0 * x * y / (r2 * r2),
                    -2.0 * x * y / (r2 * r2),
                    (y * y - x * x) / (r2 * r2),
                );
                let mut gx = DVector::<f64>::zeros(N);
                let mut gy = DVector::<f64>::zeros(N);
                gx.fixed_rows_mut::<3>(15).copy_from(&s.q[4]);
                gx.fixed_rows_mut::<3>(18).copy_from(&s.q[3]);
                gy.fixed_rows_mut::<3>(21).copy_from(&s.q[4]);
                gy.fixed_rows_mut::<3>(18).copy_from(&s.q[5]);
                let gt = &gx * tx + &gy * ty;
                let mut ht = &gx * gx.transpose() * txx
                    + (&gx * gy.transpose() + &gy * gx.transpose()) * txy
                    + &gy * gy.transpose() * tyy;
                add_block(&mut ht, 15, 18, &(i3 * tx));
                add_block(&mut ht, 18, 15, &(i3 * tx));
                add_block(&mut ht, 21, 18, &(i3 * ty));
                add_block(&mut ht, 18, 21, &(i3 * ty));
                g += &gt * (kh * theta);
                h += (&gt * gt.transpose() + ht * theta) * kh;
            }
        }
        // chain rule to the 12 node unknowns
        let mut j = DMatrix::<f64>::zeros(N, 12);
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&i3);
        j.fixed_view_mut::<3, 3>(3, 6).copy_from(&i3);
        let vs = self.vectors();
        for (k, (node, z)) in vs.iter().enumerate() {
            let jac = rotated_jacobian(&s.r[*node], &s.t[*node], z);
            j.fixed_view_mut::<3, 3>(6 + 3 * k, 6 * node + 3).copy_from(&jac);
        }
        let f = j.transpose() * &g;
        let mut k = j.transpose() * &h * &j;
        for (kk, (node, z)) in vs.iter().enumerate() {
            let lam = Vector3::new(g[6 + 3 * kk], g[7 + 3 * kk], g[8 + 3 * kk]);
            if lam.norm() > 0.0 {
                let geo = rotated_hessian(&s.psi[*node], &s.r[*node], &s.t[*node], z, &lam);
                let at = 6 * node + 3;
                let mut v = k.fixed_view_mut::<3, 3>(at, at);
                v += geo;
            }
        }
        out.residual += f;
        out.k += k;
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
        let theta = Self::angle(&s.q).0;
        let gap = (s.d[1] - s.d[0] + self.offset - s.q[0]).norm();
        let tilt = (s.q[2] - s.q[1]).norm();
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
    use crate::math::so3::log;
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
