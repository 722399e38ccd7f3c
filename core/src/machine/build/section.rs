//! Cross sections of a description in SI: from a shape (mm) and a
//! material, or given directly as section constants.

use super::super::fault::Faults;
use super::super::structure::{MaterialSpec, SectionSpec, ShapeSpec};
use crate::mech::{Material, SectionProperties, SectionShape, ShapedSection};

/// The properties of section `spec`; faults are recorded at `section {id}`.
pub(super) fn section_properties(
    spec: &SectionSpec,
    materials: &[MaterialSpec],
    faults: &mut Faults,
) -> Option<SectionProperties> {
    let location = format!("section {}", spec.id);
    match (&spec.geometry, &spec.material, &spec.properties) {
        (Some(shape), Some(material), None) => {
            let Some(m) = materials.iter().find(|m| &m.id == material) else {
                faults.push(location, format!("material \"{material}\" does not exist"));
                return None;
            };
            let mat = Material {
                e: m.youngs_modulus_gpa * 1e9,
                nu: m.poisson_ratio,
                rho: m.density_kg_m3,
            };
            match ShapedSection::new(&spec.id, shape_si(shape), mat) {
                Ok(s) => Some(s.properties()),
                Err(e) => {
                    faults.push(location, e.to_string());
                    None
                }
            }
        }
        (None, None, Some(p)) => {
            let props = SectionProperties {
                ea: p.ea_n,
                ga2: p.ga2_n,
                ga3: p.ga3_n,
                gj: p.gj_n_m2,
                ei2: p.ei2_n_m2,
                ei3: p.ei3_n_m2,
                rho_a: p.rho_a_kg_m,
                rho_j2: p.rho_j2_kg_m,
                rho_j3: p.rho_j3_kg_m,
            };
            match props.validate(&spec.id) {
                Ok(()) => Some(props),
                Err(e) => {
                    faults.push(location, e.to_string());
                    None
                }
            }
        }
        _ => {
            faults.push(
                location,
                "give either geometry and material, or properties (and not both)",
            );
            None
        }
    }
}

/// A shape in SI (the description gives mm).
pub(in crate::machine) fn shape_si(s: &ShapeSpec) -> SectionShape {
    let m = |x: f64| x * 1e-3;
    match *s {
        ShapeSpec::SolidRectangle { width_mm, height_mm } => SectionShape::SolidRectangle {
            width: m(width_mm),
            height: m(height_mm),
        },
        ShapeSpec::SolidCircle { diameter_mm } => SectionShape::SolidCircle {
            diameter: m(diameter_mm),
        },
        ShapeSpec::CircularTube {
            outer_diameter_mm,
            wall_mm,
        } => SectionShape::CircularTube {
            outer_diameter: m(outer_diameter_mm),
            wall: m(wall_mm),
        },
        ShapeSpec::RectangularTube {
            width_mm,
            height_mm,
            wall_mm,
        } => SectionShape::RectangularTube {
            width: m(width_mm),
            height: m(height_mm),
            wall: m(wall_mm),
        },
        ShapeSpec::ISection {
            height_mm,
            flange_width_mm,
            web_mm,
            flange_mm,
        } => SectionShape::ISection {
            height: m(height_mm),
            flange_width: m(flange_width_mm),
            web: m(web_mm),
            flange: m(flange_mm),
        },
    }
}
