//! Machine-format entries of the components of issue 7: reduced flexible
//! bodies (Craig-Bampton, seed 001 ch. 2.2) and sliding joints (telescopic
//! extensions, seed 003). Lengths in m, SI throughout.

use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::fault::Faults;
use crate::mech::reduced::{Substructure, SubstructureBeam};
use crate::mech::{BeamOrientation, SectionProperties};

/// A node of a reduced body's substructure that is not an interface node
/// (it is not an unknown of the model: the body's modes carry it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubstructureNodeSpec {
    /// Id, unique within the body and distinct from the structure's node ids.
    pub id: String,
    /// Reference position (x, y, z), m.
    pub position_m: [f64; 3],
}

/// A beam of a reduced body's substructure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubstructureBeamSpec {
    /// Id, unique within the body (names its stress outputs).
    pub id: String,
    /// Its two nodes: interface nodes (structure node ids) or the body's own nodes.
    pub nodes: [String; 2],
    /// Section id (`structure.sections`).
    pub section: String,
    /// Section axis-2 hint as for a structural beam.
    #[serde(default)]
    pub axis2: Option<[f64; 3]>,
}

/// A flexible body reduced by Craig-Bampton: a beam substructure attached
/// to the structure through its interface nodes, with `modes`
/// fixed-interface modes as extra unknowns. Gravity (`structure.gravity_m_s2`)
/// acts on its mass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ReducedBodySpec {
    /// Unique id (an element name).
    pub id: String,
    /// Interface nodes (structure node ids); the first carries the body frame.
    pub interface: Vec<String>,
    /// The substructure's other nodes.
    #[serde(default)]
    pub nodes: Vec<SubstructureNodeSpec>,
    /// The substructure's beams.
    pub beams: Vec<SubstructureBeamSpec>,
    /// Number of fixed-interface modes kept.
    pub modes: usize,
    /// Modal damping ratio of every kept mode.
    #[serde(default)]
    pub damping_ratio: f64,
}

impl ReducedBodySpec {
    /// The substructure, with the interface nodes at `interface_positions`
    /// and sections from `section`; faults go to `faults` at `location`.
    pub(super) fn substructure(
        &self,
        location: &str,
        interface_positions: &[Vector3<f64>],
        mut section: impl FnMut(&str) -> Option<SectionProperties>,
        faults: &mut Faults,
    ) -> Option<Substructure> {
        let mut ids: Vec<&str> = self.interface.iter().map(String::as_str).collect();
        let mut positions = interface_positions.to_vec();
        for n in &self.nodes {
            if ids.contains(&n.id.as_str()) {
                faults.push(location, format!("node id \"{}\" is used twice in the body", n.id));
            }
            ids.push(&n.id);
            positions.push(Vector3::from(n.position_m));
        }
        let mut beams = Vec::with_capacity(self.beams.len());
        let mut ok = true;
        for (k, b) in self.beams.iter().enumerate() {
            let mut end = |name: &String, which: usize| match ids.iter().position(|i| i == name) {
                Some(i) => Some(i),
                None => {
                    faults.push(
                        location,
                        format!(
                            "beams[{k}] ({}) nodes[{which}] refers to \"{name}\", neither an interface nor a body node",
                            b.id
                        ),
                    );
                    None
                }
            };
            let (i, j) = (end(&b.nodes[0], 0), end(&b.nodes[1], 1));
            let props = section(&b.section);
            let (Some(i), Some(j), Some(props)) = (i, j, props) else {
                ok = false;
                continue;
            };
            let chord = positions[j] - positions[i];
            let hint = match b.axis2 {
                Some(a) => Vector3::from(a),
                None if chord.norm() > 0.0 && (chord.z / chord.norm()).abs() > 0.9 => Vector3::y(),
                None => Vector3::z(),
            };
            beams.push(SubstructureBeam {
                name: b.id.clone(),
                nodes: [i, j],
                orientation: BeamOrientation::Auxiliary(hint),
                section: props,
            });
        }
        ok.then(|| Substructure {
            name: self.id.clone(),
            positions,
            beams,
            interface: (0..self.interface.len()).collect(),
        })
    }
}

/// A sliding (prismatic) joint: node B slides along an axis fixed in node
/// A's triad; its slide coordinate is reported as `<id>_slide_mm` and may
/// follow an input (stroke-driven).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SlidingJointSpec {
    /// Unique id (an element name).
    pub id: String,
    /// Nodes A (carrying the axis) and B (sliding).
    pub nodes: [String; 2],
    /// Slide axis (global, reference state).
    pub axis: [f64; 3],
    /// Penalty stiffness across the axis, N/m.
    pub translation_stiffness_n_m: f64,
    /// Penalty stiffness against relative rotation, N m/rad.
    pub rotation_stiffness_n_m_rad: f64,
    /// Input id prescribing the slide coordinate (m after unit conversion); absent: free.
    #[serde(default)]
    pub slide: Option<String>,
    /// Id of another sliding joint whose slide this one follows (seed 003:
    /// extension 2 moves out of extension 1 as extension 1 moves out of the
    /// boom); absent: free or `slide`-driven.
    #[serde(default)]
    pub follows: Option<String>,
    /// Ratio of this joint's slide to the leader's (with `follows`).
    #[serde(default = "one")]
    pub follow_ratio: f64,
    /// Penalty stiffness tying the slides (with `follows`), N/m.
    #[serde(default = "default_follow_stiffness")]
    pub follow_stiffness_n_m: f64,
}

fn one() -> f64 {
    1.0
}

fn default_follow_stiffness() -> f64 {
    1e8
}

/// A limit switch on a cylinder's stroke (seed 001 ch. 4: limit switches
/// 10 cm from the cylinder ends switch the valves between the normal and the
/// regenerative cycle). Its state (0 off, 1 on; reported as `<id>_state_1`)
/// opens orifices that name it in `switch`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitSwitchSpec {
    /// Unique id (an element name).
    pub id: String,
    /// The cylinder whose stroke it reads (`cylinders[].id`).
    pub cylinder: String,
    /// On above this stroke, mm (absent: from the start of the stroke).
    #[serde(default)]
    pub on_above_mm: Option<f64>,
    /// On below this stroke, mm (absent: to the end of the stroke).
    #[serde(default)]
    pub on_below_mm: Option<f64>,
    /// Width of each smooth transition, mm.
    #[serde(default = "default_switch_width_mm")]
    pub width_mm: f64,
    /// Input id enabling the switch (0..1, e.g. a fast-loading button); absent: always enabled.
    #[serde(default)]
    pub enable: Option<String>,
}

fn default_switch_width_mm() -> f64 {
    10.0
}
