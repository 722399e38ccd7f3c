//! How a description is built: the cylinders as coupled hydraulic elements
//! (the machine itself), as equivalent rods of their hydraulic stiffness
//! with the circuit left out (the first stage of the consistent initial
//! state, seed 000 ch. 3.1.1 and 3.2), or as stiff rods at given strokes.

/// How the cylinders of a description become elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CylinderModel {
    /// Each cylinder is a coupled [`Cylinder`](crate::coupled::Cylinder)
    /// on the hydraulic circuit (the machine as described).
    #[default]
    Hydraulic,
    /// Each cylinder is a rod of axial stiffness `EA = k_h L`, with the
    /// hydraulic stiffness `k_h = B (A_A^2 / V_A + A_B^2 / V_B)` at the
    /// reference stroke and `L` the reference pin-to-pin length; the
    /// circuit, the limit switches, the sensors and the hot spots are left
    /// out (see `equivalent_rod.rs`).
    EquivalentRods,
    /// As [`CylinderModel::EquivalentRods`], but each rod is
    /// [`STROKE_ROD_STIFFENING`] times stiffer and its unstressed length
    /// follows the signal `<cylinder>.stroke` (the stroke's change from the
    /// reference stroke, m; zero until set), so the structure sits at given
    /// strokes and each rod's compression is the force its cylinder carries
    /// (payload estimation, `twin::payload`).
    StrokeDrivenRods,
}

/// How much stiffer than the cylinder's hydraulic stiffness a
/// stroke-driven rod is: the solved stroke then differs from the given one
/// by the force over `100 k_h` (micrometres for the built-in machines).
pub const STROKE_ROD_STIFFENING: f64 = 100.0;

/// Options of [`Machine::build_with`](super::Machine::build_with).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BuildOptions {
    /// How the cylinders become elements.
    pub cylinders: CylinderModel,
}
