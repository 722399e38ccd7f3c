//! Shear stress at a section point from the torque and the transverse forces.

use crate::mech::{SectionShape, ShapedSection};

/// Shear stress (Pa, magnitude) from the torque `t` (N m) at section point
/// `(x2, x3)`:
/// - round sections (Saint-Venant, exact): `T r / J`, `r = |(x2, x3)|`;
/// - rectangular tube (Bredt, thin wall): `T / (2 A_m t_w)`, `A_m` the area
///   enclosed by the wall midline;
/// - solid rectangle and I-section (thin-walled membrane analogy):
///   `T t / J` with `t` the thickness of the wall through the point (the
///   smaller side for the solid rectangle, the flange for the I-section);
///   exact in the thin limit, conservative otherwise.
pub fn torsion_shear(section: &ShapedSection, t: f64, x2: f64, x3: f64) -> f64 {
    let j = section.geometry.torsion;
    let tau = match section.shape {
        SectionShape::SolidCircle { .. } | SectionShape::CircularTube { .. } => t * x2.hypot(x3) / j,
        SectionShape::RectangularTube { width, height, wall } => t / (2.0 * (width - wall) * (height - wall) * wall),
        SectionShape::SolidRectangle { width, height } => t * width.min(height) / j,
        SectionShape::ISection { flange, web, .. } => t * flange.max(web) / j,
    };
    tau.abs()
}

/// Mean shear stress (Pa, magnitude) of the transverse forces `q2`, `q3` over
/// the shear areas: `sqrt((Q2 / As2)^2 + (Q3 / As3)^2)`.
pub fn transverse_shear(section: &ShapedSection, q2: f64, q3: f64) -> f64 {
    let g = &section.geometry;
    (q2 / g.shear_area2).hypot(q3 / g.shear_area3)
}
