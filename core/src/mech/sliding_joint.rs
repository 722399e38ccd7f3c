//! Sliding (prismatic) joint for telescopic extensions (seed 003): node B
//! slides along an axis fixed in node A's triad and keeps A's orientation;
//! the slide coordinate `s` is an unknown of the joint (algebraic, in m), so
//! a stroke signal can prescribe it or a cylinder between the bodies can
//! drive it, and it is reported directly as the extension.
//!
//! Penalty form, like [`super::Hinge`], with `e = X_B - X_A` the reference
//! offset, `a` the unit slide axis and `b`, `c = a x b` normal to it, all
//! fixed in both triads (= global axes in the reference state):
//!
//! - translation: `k_t |x_B - x_A - R_A (e + s a)|^2 / 2`: B stays on the moving axis;
//! - rotation: `k_r (|R_B a - R_A a|^2 + |R_B b - R_A b|^2 + |R_B c - R_A c|^2) / 4`:
//!   to first order `k_r phi^2 / 2` for a relative rotation `phi` about any axis.
//!
//! The joint carries no force along the axis (`dE/ds = 0` is the row of `s`):
//! whatever pushes B along the axis (a cylinder, gravity, an end stop) sets `s`.
//! Gradients and Hessians follow from `dq/dPsi = -R ~z T` and
//! [`super::rotated::rotated_hessian`] through the kinematics shared with the
//! hinge ([`super::joint_frame`]), plus the bilinear term `-s R_A a` of the gap.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::error::{MechError, finite_vector, positive};
use super::joint_frame::{JointRotations, JointTriad, vector_at};
use super::node::NodeDofs;
use crate::model::{
    Element, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, UnknownId, Unknowns,
};

/// Number of rotating vectors `q_k = R z_k`: `R_A e, R_A a, R_B a, R_A b, R_B b, R_A c, R_B c`.
const VECTORS: usize = 7;
/// Generalised coordinates: `d_A` (0..3), `d_B` (3..6), `s` (6), `q_k` (7 + 3k ..).
const N: usize = 7 + 3 * VECTORS;

/// A prismatic joint: node B on an axis of node A.
#[derive(Clone, Debug)]
pub struct SlidingJoint {
    name: String,
    ids: Vec<UnknownId>,
    offset: Vector3<f64>,
    axis: Vector3<f64>,
    normal: Vector3<f64>,
    binormal: Vector3<f64>,
    k_translation: f64,
    k_rotation: f64,
}

impl SlidingJoint {
    /// Adds the slide `{name}.s` (algebraic, field Displacement, scale 1 mm).
    pub fn add_slide_unknown(unknowns: &mut Unknowns, name: &str) -> UnknownId {
        unknowns.add(format!("{name}.s"), Order::Algebraic, Field::Displacement, 1e-3)
    }

    /// The slide unknown.
    pub fn slide_unknown(&self) -> UnknownId {
        self.ids[12]
    }

    /// Node B of `nodes` slides along `axis` (global direction in the
    /// reference state, fixed in node A's triad) with slide coordinate
    /// unknown `slide` (zero at the reference positions `positions`);
    /// penalty stiffnesses `k_translation` (N/m) and `k_rotation` (N m/rad).
    pub fn new(
        name: impl Into<String>,
        nodes: [NodeDofs; 2],
        positions: [Vector3<f64>; 2],
        axis: Vector3<f64>,
        slide: UnknownId,
        k_translation: f64,
        k_rotation: f64,
    ) -> Result<Self, MechError> {
        let name = name.into();
        finite_vector(&name, "node A position", &positions[0])?;
        finite_vector(&name, "node B position", &positions[1])?;
        finite_vector(&name, "axis", &axis)?;
        positive(&name, "translational stiffness", k_translation)?;
        positive(&name, "rotational stiffness", k_rotation)?;
        let triad = JointTriad::new(&name, &axis, "the slide axis is zero")?;
        let mut ids = nodes[0].ids().to_vec();
        ids.extend(nodes[1].ids());
        ids.push(slide);
        Ok(Self {
            name,
            ids,
            offset: positions[1] - positions[0],
            axis: triad.axis,
            normal: triad.normal,
            binormal: triad.binormal,
            k_translation,
            k_rotation,
        })
    }

    /// (node 0 = A or 1 = B, vector in the triad) of the rotating vectors.
    fn vectors(&self) -> [(usize, Vector3<f64>); VECTORS] {
        [
            (0, self.offset),
            (0, self.axis),
            (1, self.axis),
            (0, self.normal),
            (1, self.normal),
            (0, self.binormal),
            (1, self.binormal),
        ]
    }

    /// Rotations, tangents and rotating vectors at local state `u`.
    fn kinematics(&self, u: &[f64]) -> JointRotations<VECTORS> {
        JointRotations::at(u, &self.vectors())
    }

    /// The translational gap `x_B - x_A - R_A (e + s a)`.
    fn gap(&self, u: &[f64], q: &[Vector3<f64>; VECTORS]) -> Vector3<f64> {
        vector_at(u, 6) - vector_at(u, 0) + self.offset - q[0] - q[1] * u[12]
    }
}

impl Element for SlidingJoint {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, _ctx: &EvalContext, state: &LocalState, out: &mut LocalContribution) {
        let u = state.u;
        let s = u[12];
        let rotations = self.kinematics(u);
        let q = &rotations.q;
        let gap = self.gap(u, q);
        let i3 = Matrix3::<f64>::identity();
        // d gap / d y
        let mut dg = DMatrix::<f64>::zeros(3, N);
        dg.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-i3));
        dg.fixed_view_mut::<3, 3>(0, 3).copy_from(&i3);
        dg.fixed_view_mut::<3, 1>(0, 6).copy_from(&(-q[1]));
        dg.fixed_view_mut::<3, 3>(0, 7).copy_from(&(-i3));
        dg.fixed_view_mut::<3, 3>(0, 10).copy_from(&(-i3 * s));
        let kt = self.k_translation;
        let mut g: DVector<f64> = dg.transpose() * gap * kt;
        let mut h: DMatrix<f64> = dg.transpose() * &dg * kt;
        // bilinear term -s q1 of the gap
        for k in 0..3 {
            h[(6, 10 + k)] -= kt * gap[k];
            h[(10 + k, 6)] -= kt * gap[k];
        }
        // rotation lock: pairs (R_A z, R_B z)
        let kr = self.k_rotation / 2.0;
        for (ia, ib) in [(1usize, 2usize), (3, 4), (5, 6)] {
            let d = q[ib] - q[ia];
            let (ra, rb) = (7 + 3 * ia, 7 + 3 * ib);
            for k in 0..3 {
                g[rb + k] += kr * d[k];
                g[ra + k] -= kr * d[k];
                h[(ra + k, ra + k)] += kr;
                h[(rb + k, rb + k)] += kr;
                h[(ra + k, rb + k)] -= kr;
                h[(rb + k, ra + k)] -= kr;
            }
        }
        // chain rule to the 13 local unknowns
        let mut j = DMatrix::<f64>::zeros(N, 13);
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&i3);
        j.fixed_view_mut::<3, 3>(3, 6).copy_from(&i3);
        j[(6, 12)] = 1.0;
        let (f, kk) = rotations.to_node_unknowns(&self.vectors(), &g, &h, j, 7);
        out.residual += f;
        out.k += kk;
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("slide", "m"), OutputSpec::new("force", "N")]
    }

    fn outputs(&self, _ctx: &EvalContext, state: &LocalState, out: &mut [f64]) {
        let q = self.kinematics(state.u).q;
        out[0] = state.u[12];
        out[1] = self.k_translation * self.gap(state.u, &q).norm();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::so3::exp;
    use crate::mech::{MomentKind, NodalLoad, TranslationalSpring, add_node};
    use crate::model::jacobian_check::{JacobianCheck, StateBox, check_jacobians};
    use crate::model::{Field, Model, Order, Prescribed, Signals};
    use crate::solve::{State, StaticOptions, solve_static};

    fn joint(axis: Vector3<f64>) -> SlidingJoint {
        let node = |k: usize| NodeDofs {
            translation: [UnknownId(6 * k), UnknownId(6 * k + 1), UnknownId(6 * k + 2)],
            rotation: [UnknownId(6 * k + 3), UnknownId(6 * k + 4), UnknownId(6 * k + 5)],
        };
        let nodes = [node(0), node(1)];
        SlidingJoint::new(
            "slide",
            nodes,
            [Vector3::zeros(), Vector3::new(1.2, 0.3, -0.1)],
            axis,
            UnknownId(12),
            1e9,
            1e8,
        )
        .unwrap()
    }

    #[test]
    fn sliding_joint_jacobians_match_finite_differences() {
        let el = joint(Vector3::new(1.0, 0.4, 0.2));
        let mut b = StateBox::uniform(13, (-0.02, 0.02), (0.0, 0.0), (0.0, 0.0));
        for k in [3, 4, 5, 9, 10, 11] {
            b.u[k] = (-1.0, 1.0);
        }
        b.u[12] = (-0.5, 0.8);
        check_jacobians(&el, &Signals::new(), &b, &JacobianCheck::default()).unwrap();
    }

    /// Telescope closed form: node A held at a rotation `Psi_A = 0.8 rad` about z,
    /// node B tied to a fixed ground point (its reference position) by an isotropic
    /// spring k and loaded by F. Along the moving axis `a' = R_A a` only the
    /// spring resists: `s = (F - k (X_A + R_A e - X_B)) . a' / k`; B sits at
    /// `X_A + R_A (e + s a)` (to the penalty compliance |F| / k_t = 1e-6 of the
    /// 0.3 m answer) and keeps A's rotation (to |M| / k_r ~ 1e-9 rad).
    #[test]
    fn telescope_on_a_rotated_axis_slides_to_the_spring_balance() {
        let mut m = Model::new();
        let a = add_node(&mut m, "a", 1e-3, 1e-3);
        let b = add_node(&mut m, "b", 1e-3, 1e-3);
        let ground = add_node(&mut m, "g", 1e-3, 1e-3);
        let s = m.unknowns.add("slide.s", Order::Algebraic, Field::Displacement, 1e-3);
        let (xa, xb) = (Vector3::new(0.5, 0.0, 0.0), Vector3::new(2.0, 0.5, 0.0));
        let axis = Vector3::new(1.0, 0.2, 0.0).normalize();
        let (kt, kr, k) = (1e9, 1e8, 1e4);
        m.add_element(Box::new(
            SlidingJoint::new("slide", [a, b], [xa, xb], axis, s, kt, kr).unwrap(),
        ))
        .unwrap();
        m.add_element(Box::new(
            TranslationalSpring::new(
                "spring",
                [b.translation, ground.translation],
                Vector3::repeat(k),
                Vector3::zeros(),
            )
            .unwrap(),
        ))
        .unwrap();
        let f = Vector3::new(3000.0, -500.0, 200.0);
        m.add_element(Box::new(
            NodalLoad::new("load", b, f, Vector3::zeros(), MomentKind::Spatial, None).unwrap(),
        ))
        .unwrap();
        let psi_a = Vector3::new(0.0, 0.0, 0.8);
        for (i, id) in a.ids().iter().enumerate() {
            let v = if i >= 3 { psi_a[i - 3] } else { 0.0 };
            m.prescribe(*id, Prescribed::Constant(v)).unwrap();
        }
        for id in ground.ids() {
            m.prescribe(id, Prescribed::Constant(0.0)).unwrap();
        }
        // the spring's ground end is node g's reference position = B's (X_g := X_B)
        let mut u0 = vec![0.0; m.len()];
        u0[a.rotation[2].0] = 0.8;
        let sol = solve_static(&m, &State::at_rest(0.0, u0), &[], &StaticOptions::default(), |_| {}).unwrap();
        let u = &sol.state.u;
        let ra = exp(&psi_a);
        let a_rot = ra * axis;
        let e = xb - xa;
        let s_exact = (f - (xa + ra * e - xb) * k).dot(&a_rot) / k;
        assert!((u[s.0] / s_exact - 1.0).abs() < 1e-5, "s = {} vs {s_exact}", u[s.0]);
        let xb_now = xb + Vector3::new(u[b.translation[0].0], u[b.translation[1].0], u[b.translation[2].0]);
        let expected = xa + ra * (e + axis * s_exact);
        // the joint carries the transverse part of load + spring force, with compliance 1 / k_t
        let reaction = (f - (xb_now - xb) * k).norm();
        assert!(
            (xb_now - expected).norm() < 1.01 * reaction / kt,
            "{xb_now} vs {expected}"
        );
        let psi_b = Vector3::new(u[b.rotation[0].0], u[b.rotation[1].0], u[b.rotation[2].0]);
        assert!((psi_b - psi_a).norm() < 1e-8, "{psi_b}");
    }
}
