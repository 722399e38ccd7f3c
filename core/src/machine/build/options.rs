//! How a description is built: the cylinders as coupled hydraulic elements
//! (the machine itself), or as equivalent rods of their hydraulic stiffness
//! with the circuit left out (the first stage of the consistent initial
//! state, seed 000 ch. 3.1.1 and 3.2).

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
}

/// Options of [`Machine::build_with`](super::Machine::build_with).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BuildOptions {
    /// How the cylinders become elements.
    pub cylinders: CylinderModel,
}
