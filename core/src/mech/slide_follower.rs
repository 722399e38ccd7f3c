//! Telescope follower (seed 003, "Extrusion 1 and 2": the velocity of
//! extension 1 drives extension 2, so extension 2 moves out of extension 1
//! as extension 1 moves out of the boom, as a chain or a second cylinder in
//! series does): the slide coordinate `s_f` of the follower joint is tied to
//! the slide `s_l` of the leader joint by a penalty spring on the generalised
//! coordinates,
//!
//! ```text
//! E = k (s_f - r s_l)^2 / 2,   R_l = -r k (s_f - r s_l),   R_f = k (s_f - r s_l)
//! ```
//!
//! with the ratio `r` (1 in the seed: equal strokes, equal velocities). The
//! force `k (s_f - r s_l)` is the chain tension: it pulls the follower out
//! along its axis and, times `r`, holds the leader back, so the pair does the
//! work of the constraint `s_f = r s_l` and no more.

use super::error::{MechError, positive};
use crate::model::{Element, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

/// The follower joint's slide tied to the leader's.
#[derive(Clone, Debug)]
pub struct SlideFollower {
    name: String,
    ids: [UnknownId; 2],
    stiffness: f64,
    ratio: f64,
}

impl SlideFollower {
    /// Ties the slide unknown `follower` to `ratio` times `leader` with the
    /// penalty `stiffness` (N/m).
    pub fn new(
        name: impl Into<String>,
        leader: UnknownId,
        follower: UnknownId,
        stiffness: f64,
        ratio: f64,
    ) -> Result<Self, MechError> {
        let name = name.into();
        positive(&name, "follower stiffness", stiffness)?;
        if !ratio.is_finite() {
            return Err(MechError::InvalidParameter {
                element: name,
                field: "ratio",
                value: ratio,
                reason: "the follower ratio must be finite",
            });
        }
        Ok(Self {
            name,
            ids: [leader, follower],
            stiffness,
            ratio,
        })
    }

    /// The tension `k (s_f - r s_l)` at local state `u = [s_l, s_f]`, N.
    fn tension(&self, u: &[f64]) -> f64 {
        self.stiffness * (u[1] - self.ratio * u[0])
    }
}

impl Element for SlideFollower {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        self.evaluate_residual(ctx, s, out);
        let (k, r) = (self.stiffness, self.ratio);
        out.k[(0, 0)] += r * r * k;
        out.k[(0, 1)] -= r * k;
        out.k[(1, 0)] -= r * k;
        out.k[(1, 1)] += k;
    }

    fn evaluate_residual(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let f = self.tension(s.u);
        out.residual[0] -= self.ratio * f;
        out.residual[1] += f;
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("mismatch", "m"), OutputSpec::new("tension", "N")]
    }

    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        out[0] = s.u[1] - self.ratio * s.u[0];
        out[1] = self.tension(s.u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Signals;
    use crate::model::jacobian_check::{JacobianCheck, StateBox, check_jacobians, check_residual_only};

    fn follower(ratio: f64) -> SlideFollower {
        SlideFollower::new("follow", UnknownId(0), UnknownId(1), 2e7, ratio).unwrap()
    }

    #[test]
    fn slide_follower_jacobians_match_finite_differences() {
        for ratio in [1.0, 0.5, -1.3] {
            let el = follower(ratio);
            let b = StateBox::uniform(2, (-0.5, 1.2), (-0.3, 0.3), (-1.0, 1.0));
            check_jacobians(&el, &Signals::new(), &b, &JacobianCheck::default()).unwrap();
            check_residual_only(&el, &Signals::new(), &b, &JacobianCheck::default()).unwrap();
        }
    }

    /// Virtual work of the constraint `s_f = r s_l` (d'Alembert): the
    /// generalised forces are `(-r T, T)`, so `r R_f + R_l = 0` at every state,
    /// and the tension is zero exactly when the follower keeps the ratio.
    #[test]
    fn follower_forces_do_the_work_of_the_ratio_constraint() {
        let el = follower(0.8);
        let ctx = EvalContext {
            t: 0.0,
            signals: &Signals::new(),
        };
        for u in [[0.3, 0.24], [0.3, 0.5], [-0.2, 0.1]] {
            let mut out = LocalContribution::new(2);
            el.evaluate(
                &ctx,
                &LocalState {
                    u: &u,
                    v: &[0.0; 2],
                    a: &[0.0; 2],
                },
                &mut out,
            );
            assert!((0.8 * out.residual[1] + out.residual[0]).abs() < 1e-9 * out.residual[1].abs().max(1.0));
            let expected = 2e7 * (u[1] - 0.8 * u[0]);
            assert!((out.residual[1] - expected).abs() <= 1e-9 * expected.abs().max(1.0));
        }
    }

    #[test]
    fn non_positive_stiffness_is_an_error_naming_the_element() {
        let e = SlideFollower::new("ext-2-follow", UnknownId(0), UnknownId(1), 0.0, 1.0).unwrap_err();
        assert!(e.to_string().contains("ext-2-follow"), "{e}");
        assert!(SlideFollower::new("f", UnknownId(0), UnknownId(1), 1e6, f64::NAN).is_err());
    }
}
