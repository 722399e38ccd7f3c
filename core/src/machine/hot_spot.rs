//! Weld hot spots in a machine description: a point of a beam's section
//! where the stress history is recorded for fatigue (DESIGN.md, "Machines").

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::description::MachineDescription;
use super::fault::Faults;
use super::structure::StructuralElementSpec;
use crate::fatigue::catalogue;
use crate::mech::ShapedSection;
use crate::model::Model;
use crate::stress::{HotSpot, SectionStressPoint};

/// A hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HotSpotSpec {
    /// Unique id, e.g. `lug-weld`; the stress series is `stress_hs_<id>_mpa`.
    pub id: String,
    /// The beam or offset beam it sits on (its section must be given by geometry).
    pub element: String,
    /// Position along the element, 0 at its first node, 1 at its second
    /// (default 0.5; leave out when `at_node` is given).
    #[serde(default)]
    pub position: Option<f64>,
    /// The element end the hot spot sits at (one of its two nodes).
    #[serde(default)]
    pub at_node: Option<String>,
    /// A named section point (`top-left`, `bottom-right`, `p45`, ...).
    #[serde(default)]
    pub point: Option<String>,
    /// Section point coordinate along axis 2, mm (with `x3_mm`, instead of `point`).
    #[serde(default)]
    pub x2_mm: Option<f64>,
    /// Section point coordinate along axis 3, mm.
    #[serde(default)]
    pub x3_mm: Option<f64>,
    /// Stress concentration factor (default 1).
    #[serde(default = "one")]
    pub scf: f64,
    /// S-N curve: `en1993:71`, `iiw:FAT90`, `dnv:D`, ...
    pub curve: String,
    /// Combine with the shear from torsion and transverse forces.
    #[serde(default)]
    pub shear: bool,
}

fn one() -> f64 {
    1.0
}

/// Resolves every hot spot against the built model; faults name the hot spot.
pub(super) fn hot_spots(d: &MachineDescription, model: &Model, faults: &mut Faults) -> Vec<HotSpot> {
    let mut out = Vec::new();
    for (i, h) in d.hot_spots.iter().enumerate() {
        let location = format!("hot_spots[{i}] ({})", h.id);
        let before = faults.as_slice().len();
        if catalogue::curve(&h.curve).is_err() {
            faults.push(
                &location,
                format!(
                    "curve \"{}\" is not a known S-N curve (e.g. en1993:71, iiw:FAT90, dnv:D)",
                    h.curve
                ),
            );
        }
        faults.positive(&location, "scf", h.scf);
        let Some(spec) = d.structure.elements.iter().find(|e| e.id() == h.element) else {
            faults.push(
                &location,
                format!("element refers to \"{}\", which is not a structural element", h.element),
            );
            continue;
        };
        let node_position = |id: &str| {
            d.structure
                .nodes
                .iter()
                .find(|n| n.id == id)
                .map(|n| nalgebra::Vector3::from(n.position_m))
        };
        let (nodes, section, length) = match spec {
            StructuralElementSpec::Beam { nodes, section, .. } => {
                let l = match (node_position(&nodes[0]), node_position(&nodes[1])) {
                    (Some(a), Some(b)) => (b - a).norm(),
                    _ => f64::NAN,
                };
                (nodes, section, l)
            }
            StructuralElementSpec::OffsetBeam {
                nodes, section, ends_m, ..
            } => (
                nodes,
                section,
                (nalgebra::Vector3::from(ends_m[1]) - nalgebra::Vector3::from(ends_m[0])).norm(),
            ),
            _ => {
                faults.push(
                    &location,
                    format!("element \"{}\" is not a beam or offset beam", h.element),
                );
                continue;
            }
        };
        let position = match (&h.position, &h.at_node) {
            (Some(_), Some(_)) => {
                faults.push(&location, "give position or at_node, not both");
                0.5
            }
            (Some(p), None) => {
                if !(p.is_finite() && (0.0..=1.0).contains(p)) {
                    faults.push(&location, format!("position must lie in [0, 1], got {p}"));
                }
                *p
            }
            (None, Some(n)) if n == &nodes[0] => 0.0,
            (None, Some(n)) if n == &nodes[1] => 1.0,
            (None, Some(n)) => {
                faults.push(
                    &location,
                    format!("at_node \"{n}\" is not a node of element \"{}\"", h.element),
                );
                0.5
            }
            (None, None) => 0.5,
        };
        let shaped = shaped_section(d, section);
        let Some(shaped) = shaped else {
            faults.push(
                &location,
                format!(
                    "section \"{section}\" of element \"{}\" needs geometry and material",
                    h.element
                ),
            );
            continue;
        };
        let point = match (&h.point, h.x2_mm, h.x3_mm) {
            (Some(name), None, None) => match shaped.points().into_iter().find(|p| &p.name == name) {
                Some(p) => Some(SectionStressPoint { x2: p.x2, x3: p.x3 }),
                None => {
                    let names: Vec<String> = shaped.points().into_iter().map(|p| p.name).collect();
                    faults.push(
                        &location,
                        format!(
                            "section \"{section}\" has no point \"{name}\" (points: {})",
                            names.join(", ")
                        ),
                    );
                    None
                }
            },
            (None, Some(x2), Some(x3)) if x2.is_finite() && x3.is_finite() => Some(SectionStressPoint {
                x2: x2 * 1e-3,
                x3: x3 * 1e-3,
            }),
            _ => {
                faults.push(
                    &location,
                    "give the section point as point = NAME or as both x2_mm and x3_mm (finite)",
                );
                None
            }
        };
        let index = model.element_index(&h.element);
        if faults.as_slice().len() > before {
            continue;
        }
        let (Some(point), Some(element_index)) = (point, index) else {
            continue;
        };
        out.push(HotSpot {
            id: h.id.clone(),
            element: h.element.clone(),
            element_index,
            length,
            position,
            section: shaped,
            point,
            scf: h.scf,
            curve: h.curve.clone(),
            shear: h.shear,
        });
    }
    out
}

/// The shaped section of that id (None when it is given by constants or invalid).
fn shaped_section(d: &MachineDescription, id: &str) -> Option<ShapedSection> {
    let spec = d.structure.sections.iter().find(|s| s.id == id)?;
    let (shape, material) = (spec.geometry.as_ref()?, spec.material.as_ref()?);
    let m = d.structure.materials.iter().find(|m| &m.id == material)?;
    let mat = crate::mech::Material {
        e: m.youngs_modulus_gpa * 1e9,
        nu: m.poisson_ratio,
        rho: m.density_kg_m3,
    };
    ShapedSection::new(id, super::build::shape_si(shape), mat).ok()
}
