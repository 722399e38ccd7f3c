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
    /// The beam or offset beam it sits on (its section must be given by
    /// geometry); with `body`, a beam of that reduced body's substructure.
    pub element: String,
    /// A reduced body (`reduced_bodies[].id`) whose substructure beam
    /// `element` names; absent: `element` is a structural element.
    #[serde(default)]
    pub body: Option<String>,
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
        let Some(on) = element_on(d, h, &location, faults) else {
            continue;
        };
        let (nodes, section, length) = (&on.nodes, on.section.as_str(), on.length);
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
        let index = model.element_index(h.body.as_deref().unwrap_or(&h.element));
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
            output_offset: on.output_offset,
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

/// The beam a hot spot sits on, as the description gives it.
struct BeamOn {
    nodes: [String; 2],
    section: String,
    /// Length of its flexible part, m.
    length: f64,
    /// Index of its first stress resultant among the model element's outputs.
    output_offset: usize,
}

/// Finds the beam, offset beam or reduced-body beam of hot spot `h`.
fn element_on(d: &MachineDescription, h: &HotSpotSpec, location: &str, faults: &mut Faults) -> Option<BeamOn> {
    let structure_node = |id: &str| {
        d.structure
            .nodes
            .iter()
            .find(|n| n.id == id)
            .map(|n| nalgebra::Vector3::from(n.position_m))
    };
    let distance = |a: Option<nalgebra::Vector3<f64>>, b: Option<nalgebra::Vector3<f64>>| match (a, b) {
        (Some(a), Some(b)) => (b - a).norm(),
        _ => f64::NAN,
    };
    if let Some(body) = &h.body {
        let Some(r) = d.reduced_bodies.iter().find(|r| &r.id == body) else {
            faults.push(
                location,
                format!("body refers to \"{body}\", which is not a reduced body"),
            );
            return None;
        };
        let Some(k) = r.beams.iter().position(|b| b.id == h.element) else {
            faults.push(
                location,
                format!("element \"{}\" is not a beam of reduced body \"{body}\"", h.element),
            );
            return None;
        };
        let beam = &r.beams[k];
        let node = |id: &str| {
            structure_node(id).or_else(|| {
                r.nodes
                    .iter()
                    .find(|n| n.id == id)
                    .map(|n| nalgebra::Vector3::from(n.position_m))
            })
        };
        return Some(BeamOn {
            nodes: beam.nodes.clone(),
            section: beam.section.clone(),
            length: distance(node(&beam.nodes[0]), node(&beam.nodes[1])),
            output_offset: 6 * k,
        });
    }
    let Some(spec) = d.structure.elements.iter().find(|e| e.id() == h.element) else {
        faults.push(
            location,
            format!("element refers to \"{}\", which is not a structural element", h.element),
        );
        return None;
    };
    match spec {
        StructuralElementSpec::Beam { nodes, section, .. } => Some(BeamOn {
            nodes: nodes.clone(),
            section: section.clone(),
            length: distance(structure_node(&nodes[0]), structure_node(&nodes[1])),
            output_offset: 0,
        }),
        StructuralElementSpec::OffsetBeam {
            nodes, section, ends_m, ..
        } => Some(BeamOn {
            nodes: nodes.clone(),
            section: section.clone(),
            length: (nalgebra::Vector3::from(ends_m[1]) - nalgebra::Vector3::from(ends_m[0])).norm(),
            output_offset: 0,
        }),
        _ => {
            faults.push(
                location,
                format!("element \"{}\" is not a beam or offset beam", h.element),
            );
            None
        }
    }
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
