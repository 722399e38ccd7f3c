//! Structural elements (seed 000 ch. 2.2-2.3): geometrically exact beams
//! with material rotation vectors as nodal unknowns, offset beams,
//! length-controlled rods, springs, hinges, point masses, payloads picked up
//! and set down, gravity and nodal loads. Every element implements [`crate::model::Element`] with exact
//! `K`, `C` and `M`.

mod beam;
mod error;
mod gravity;
mod hinge;
pub mod inertia;
pub mod joint_frame;
mod load;
mod mass;
mod node;
mod offset_beam;
mod payload;
pub mod reduced;
mod rod;
pub mod rotated;
pub mod section;
mod slide_follower;
mod sliding_joint;
mod spring;

pub use beam::{BeamOrientation, ReissnerBeam};
pub use error::MechError;
pub use gravity::{Gravity, GravityPoint};
pub use hinge::Hinge;
pub use load::{MomentKind, NodalLoad};
pub use mass::PointMass;
pub use node::{NodeDofs, add_node};
pub use offset_beam::OffsetBeam;
pub use payload::Payload;
pub use rod::LengthControlledRod;
pub use section::{Material, SectionGeometry, SectionPoint, SectionProperties, SectionShape, ShapedSection};
pub use slide_follower::SlideFollower;
pub use sliding_joint::SlidingJoint;
pub use spring::TranslationalSpring;
