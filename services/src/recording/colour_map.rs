//! The colour map of stress magnitude: |stress| / full scale, clamped to
//! 0..1, interpolated linearly (per sRGB channel, rounded) between five
//! stops:
//!
//! ```text
//! 0.00 blue (0, 0, 255)  0.25 cyan (0, 255, 255)  0.50 green (0, 255, 0)
//! 0.75 yellow (255, 255, 0)  1.00 red (255, 0, 0)
//! ```
//!
//! Segments without a stress are drawn in [`NO_STRESS_COLOUR`].

/// Colour of a segment that carries no stress value (light grey).
pub const NO_STRESS_COLOUR: [u8; 3] = [160, 160, 160];

/// The five stops of the map, at 0, 1/4, 1/2, 3/4 and 1 of full scale.
const STOPS: [[u8; 3]; 5] = [[0, 0, 255], [0, 255, 255], [0, 255, 0], [255, 255, 0], [255, 0, 0]];

/// Maps a stress to a colour by its magnitude relative to a full scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressColourMap {
    /// Magnitude drawn red, Pa.
    pub full_scale_pa: f64,
}

impl StressColourMap {
    /// A map whose top colour is at `full_scale_pa`.
    pub fn new(full_scale_pa: f64) -> Self {
        Self { full_scale_pa }
    }

    /// Position on the map, 0..1: |stress| / full scale (0 when the full
    /// scale is not a positive number or the stress is not finite).
    pub fn fraction(&self, stress_pa: f64) -> f64 {
        if !(self.full_scale_pa.is_finite() && self.full_scale_pa > 0.0 && stress_pa.is_finite()) {
            return 0.0;
        }
        (stress_pa.abs() / self.full_scale_pa).clamp(0.0, 1.0)
    }

    /// The colour of a stress.
    pub fn colour(&self, stress_pa: f64) -> [u8; 3] {
        let x = self.fraction(stress_pa) * (STOPS.len() - 1) as f64;
        let k = (x.floor() as usize).min(STOPS.len() - 2);
        let w = x - k as f64;
        let (a, b) = (STOPS[k], STOPS[k + 1]);
        let mix = |i: usize| (f64::from(a[i]) + w * (f64::from(b[i]) - f64::from(a[i]))).round() as u8;
        [mix(0), mix(1), mix(2)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The documented stops: 0 -> blue, 1/4 -> cyan, 1/2 -> green, 3/4 ->
    /// yellow, full scale and beyond -> red; sign does not matter; halfway
    /// between blue and cyan is (0, 128, 255) (127.5 rounded).
    #[test]
    fn stress_colour_map_hits_its_documented_stops() {
        let map = StressColourMap::new(200e6);
        assert_eq!(map.colour(0.0), [0, 0, 255]);
        assert_eq!(map.colour(50e6), [0, 255, 255]);
        assert_eq!(map.colour(-100e6), [0, 255, 0]);
        assert_eq!(map.colour(150e6), [255, 255, 0]);
        assert_eq!(map.colour(200e6), [255, 0, 0]);
        assert_eq!(map.colour(-500e6), [255, 0, 0]);
        assert_eq!(map.colour(25e6), [0, 128, 255]);
    }

    /// A zero or invalid full scale, or a non-finite stress, gives the
    /// bottom colour instead of NaN arithmetic.
    #[test]
    fn stress_colour_map_degenerate_scale_is_bottom_colour() {
        assert_eq!(StressColourMap::new(0.0).colour(1e6), [0, 0, 255]);
        assert_eq!(StressColourMap::new(f64::NAN).colour(1e6), [0, 0, 255]);
        assert_eq!(StressColourMap::new(1e6).colour(f64::INFINITY), [0, 0, 255]);
    }
}
