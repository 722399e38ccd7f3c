//! Hydraulic cylinders in a machine description: the element of seed 000
//! ch. 2.6 between two structural nodes, whose two chambers are hydraulic
//! nodes of the circuit (the cylinder supplies their volume).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Seal friction of a cylinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum FrictionSpec {
    /// No seal friction.
    None,
    /// Olsson/LuGre dynamic friction with a bristle state (seed 000 eq. 116-124).
    #[serde(rename = "lugre")]
    LuGre {
        /// Static friction F_S, N.
        static_n: f64,
        /// Coulomb friction F_C, N.
        coulomb_n: f64,
        /// Viscous coefficient F_v, N s/m.
        viscous_n_s_m: f64,
        /// Stribeck velocity v_S, m/s.
        stribeck_m_s: f64,
        /// Bristle stiffness k0, N/m.
        bristle_stiffness_n_m: f64,
        /// Bristle damping k1, N s/m.
        bristle_damping_n_s_m: f64,
        /// Pressure dependence k_pr of `1 + k_pr (p_A + p_B)`, 1/bar.
        #[serde(default)]
        pressure_coefficient_per_bar: f64,
    },
    /// Static tanh/Stribeck friction (seed 001 eq. 2.15, seed 003).
    Tanh {
        /// Static friction F_S, N.
        static_n: f64,
        /// Coulomb friction F_C, N.
        coulomb_n: f64,
        /// Viscous coefficient F_v, N s/m.
        viscous_n_s_m: f64,
        /// Stribeck velocity v_S, m/s.
        stribeck_m_s: f64,
        /// Regularisation velocity of the tanh, m/s.
        tanh_m_s: f64,
        /// Pressure dependence k_pr, 1/bar.
        #[serde(default)]
        pressure_coefficient_per_bar: f64,
    },
}

/// A hydraulic cylinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// Unique id (shared name space with elements and components).
    pub id: String,
    /// Structural node at the cap (barrel) end.
    pub cap_node: String,
    /// Structural node at the rod end.
    pub rod_node: String,
    /// Hydraulic node of the piston-side chamber A (give it no `volume_l`:
    /// the cylinder supplies the chamber volume).
    pub chamber_a: String,
    /// Hydraulic node of the rod-side chamber B.
    pub chamber_b: String,
    /// Piston diameter, mm.
    pub piston_diameter_mm: f64,
    /// Rod diameter, mm.
    pub rod_diameter_mm: f64,
    /// Stroke, mm.
    pub stroke_mm: f64,
    /// Piston-side volume left at zero stroke (hoses to the port included), l.
    pub dead_volume_a_l: f64,
    /// Rod-side volume left at full stroke, l.
    pub dead_volume_b_l: f64,
    /// Stroke in the reference geometry (node positions), mm; default half the stroke.
    #[serde(default)]
    pub reference_stroke_mm: Option<f64>,
    /// Seal friction (default none).
    #[serde(default = "no_friction")]
    pub friction: FrictionSpec,
    /// End-stop cushion beyond both stroke ends (seed 003 end collision
    /// model); absent: none.
    #[serde(default)]
    pub end_stop: Option<EndStopSpec>,
}

/// End-stop cushion of a cylinder (seed 003 end collision model
/// `F = K_end d + b_end d_dot` for a penetration `d` past a stroke end).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EndStopSpec {
    /// Contact stiffness K_end, N/m.
    pub stiffness_n_m: f64,
    /// Contact damping b_end, N s/m.
    pub damping_n_s_m: f64,
    /// Penetration over which stiffness and damping blend in, mm.
    #[serde(default = "default_transition_mm")]
    pub transition_mm: f64,
}

fn default_transition_mm() -> f64 {
    1.0
}

fn no_friction() -> FrictionSpec {
    FrictionSpec::None
}
