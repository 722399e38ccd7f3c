//! One weld hot spot on a beam: where it is, its section and its detail.

use crate::mech::ShapedSection;

use super::shear::{torsion_shear, transverse_shear};

/// A point of a section, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionStressPoint {
    /// Coordinate along section axis 2, m.
    pub x2: f64,
    /// Coordinate along section axis 3, m.
    pub x3: f64,
}

/// A hot spot on a two-node beam element (a structural beam or a beam of a
/// reduced body's substructure).
///
/// The beam's resultants `(N, Q2, Q3, T, M2, M3)` are those of its midpoint;
/// with no load along the element, equilibrium of a beam piece
/// (`m' + x' x n = 0`) makes the moments linear along it:
///
/// ```text
/// M2(s) = M2 + (s - 1/2) L Q3,    M3(s) = M3 - (s - 1/2) L Q2,    s in [0, 1] from node 1
/// ```
///
/// The normal stress at the point is `N/A + M2 x3 / I2 - M3 x2 / I3`, the
/// hot-spot stress `sigma_hs = SCF sigma`. With shear, the nominal shear
/// `tau = |tau_T| + tau_Q` (torsion plus mean transverse shear, an upper
/// bound of their sum at the point) is combined with it into the principal
/// stress of larger magnitude, signed like `sigma_hs`:
/// `sigma_hs / 2 + sign(sigma_hs) sqrt(sigma_hs^2 / 4 + tau^2)`.
#[derive(Clone, Debug, PartialEq)]
pub struct HotSpot {
    /// Hot-spot id.
    pub id: String,
    /// Element id.
    pub element: String,
    /// Model element index.
    pub element_index: usize,
    /// Index of the first of the six resultants `(N, Q2, Q3, T, M2, M3)`
    /// among the element's outputs (0 for a beam; `6 k` for beam `k` of a
    /// reduced body's substructure).
    pub output_offset: usize,
    /// Length of the flexible part of the beam, m.
    pub length: f64,
    /// Position along the element, 0 at node 1, 1 at node 2.
    pub position: f64,
    /// The section.
    pub section: ShapedSection,
    /// The section point.
    pub point: SectionStressPoint,
    /// Stress concentration factor.
    pub scf: f64,
    /// S-N curve, `catalogue:class`.
    pub curve: String,
    /// Combine with the shear from torsion and transverse forces.
    pub shear: bool,
}

impl HotSpot {
    /// Moments `(M2, M3)` at the hot spot's position from the midpoint resultants.
    pub fn moments(&self, resultants: &[f64; 6]) -> (f64, f64) {
        let [_, q2, q3, _, m2, m3] = *resultants;
        let d = (self.position - 0.5) * self.length;
        (m2 + d * q3, m3 - d * q2)
    }

    /// Nominal normal stress at the point, Pa.
    pub fn nominal_normal_stress(&self, resultants: &[f64; 6]) -> f64 {
        let (m2, m3) = self.moments(resultants);
        let p = self.point;
        self.section.normal_stress(resultants[0], m2, m3, p.x2, p.x3)
    }

    /// Nominal shear at the point (torsion plus transverse), Pa.
    pub fn nominal_shear(&self, resultants: &[f64; 6]) -> f64 {
        let [_, q2, q3, t, _, _] = *resultants;
        torsion_shear(&self.section, t, self.point.x2, self.point.x3) + transverse_shear(&self.section, q2, q3)
    }

    /// Hot-spot stress, Pa (see the type docs).
    pub fn stress(&self, resultants: &[f64; 6]) -> f64 {
        let sigma = self.scf * self.nominal_normal_stress(resultants);
        if !self.shear {
            return sigma;
        }
        let tau = self.nominal_shear(resultants);
        let sign = if sigma < 0.0 { -1.0 } else { 1.0 };
        0.5 * sigma + sign * (0.25 * sigma * sigma + tau * tau).sqrt()
    }
}
