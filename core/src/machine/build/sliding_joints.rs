//! Sliding joints (telescopic extensions, seed 003): a joint between two
//! nodes along an axis with its slide as an algebraic unknown,
//! optionally prescribed by an input; then the followers that tie one
//! joint's slide to another's (`s_follower = ratio s_leader`).

use std::collections::HashMap;

use nalgebra::Vector3;

use super::super::components::SlidingJointSpec;
use super::context::{BuildContext, boxed};
use crate::mech::{SlideFollower, SlidingJoint};
use crate::model::{Prescribed, UnknownId};

/// Every joint, then every follower.
pub(super) fn build_sliding_joints(ctx: &mut BuildContext) {
    let joints = &ctx.d.sliding_joints;
    let mut slides: HashMap<&str, UnknownId> = HashMap::new();
    for (i, j) in joints.iter().enumerate() {
        let location = format!("sliding_joints[{i}] ({})", j.id);
        if let Some(slide) = j.build_joint(ctx, &location) {
            slides.insert(j.id.as_str(), slide);
        }
    }
    for (i, j) in joints.iter().enumerate() {
        let location = format!("sliding_joints[{i}] ({})", j.id);
        j.build_follower(ctx, &location, &slides);
    }
}

impl SlidingJointSpec {
    /// The joint; returns its slide unknown.
    fn build_joint(&self, ctx: &mut BuildContext, location: &str) -> Option<UnknownId> {
        let j = self;
        let (a, b) = ctx.node_pair(location, &j.nodes);
        let signal = ctx.optional_input(location, "slide", j.slide.as_deref()).ok()?;
        let (Some(a), Some(b)) = (a, b) else { return None };
        let slide = SlidingJoint::add_slide_unknown(&mut ctx.model.unknowns, &j.id);
        let joint = SlidingJoint::new(
            j.id.clone(),
            [a.dofs, b.dofs],
            [a.position, b.position],
            Vector3::from(j.axis),
            slide,
            j.translation_stiffness_n_m,
            j.rotation_stiffness_n_m_rad,
        );
        ctx.add(location, boxed(joint))?;
        if let Some(s) = signal
            && let Err(e) = ctx.model.prescribe(slide, Prescribed::Signal(s))
        {
            ctx.faults.push(location, e.to_string());
        }
        Some(slide)
    }

    /// The follower of a joint that `follows` another.
    fn build_follower(&self, ctx: &mut BuildContext, location: &str, slides: &HashMap<&str, UnknownId>) {
        let j = self;
        let Some(leader) = &j.follows else { return };
        if j.slide.is_some() {
            ctx.faults
                .push(location, "a joint cannot both follow another joint and a slide input");
            return;
        }
        if leader == &j.id {
            ctx.faults.push(location, "a joint cannot follow itself");
            return;
        }
        let Some(&lead) = slides.get(leader.as_str()) else {
            ctx.faults.push(
                location,
                format!("follows refers to sliding joint \"{leader}\", which does not exist"),
            );
            return;
        };
        let Some(&own) = slides.get(j.id.as_str()) else {
            return;
        };
        let follower = SlideFollower::new(
            format!("{}.follow", j.id),
            lead,
            own,
            j.follow_stiffness_n_m,
            j.follow_ratio,
        );
        ctx.add(location, boxed(follower));
    }
}
