//! Small mathematical building blocks shared by the elements: finite
//! rotations on SO(3) in the material (right) description of seed 000
//! ch. 2.1 and Appendix A, and the balancing of a matrix before its
//! eigenvalues are computed.

pub mod balance;
pub mod so3;

pub use so3::{
    Rotation, RotationCoefficients, c1, c2, c3, c4, c5, d2t_apply, dt_apply, exp, log, rescale, rescale_motion, skew,
    tangent, tangent_rate,
};
