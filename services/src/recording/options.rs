//! How a recording is drawn.

/// The world axis that points up in the 3D view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    /// +X up.
    X,
    /// +Y up (the built-in machines: gravity along -Y).
    Y,
    /// +Z up.
    Z,
}

impl UpAxis {
    /// Up is against gravity: the axis of the gravity vector's largest
    /// component, pointing away from it. A zero vector (or one with a
    /// positive largest component) still picks that axis, as +axis.
    pub fn from_gravity(gravity: [f64; 3]) -> Self {
        let mut axis = 1;
        for k in 0..3 {
            if gravity[k].abs() > gravity[axis].abs() {
                axis = k;
            }
        }
        match axis {
            0 => UpAxis::X,
            1 => UpAxis::Y,
            _ => UpAxis::Z,
        }
    }
}

/// Drawing settings of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingOptions {
    /// Rerun application id (groups recordings in the viewer).
    pub application_id: String,
    /// Recording id; `None` lets Rerun pick a random one. The service passes its run id.
    pub recording_id: Option<String>,
    /// Up axis of the 3D view.
    pub up_axis: UpAxis,
    /// Stress magnitude drawn in the top colour of the map, Pa; `None`
    /// takes the largest magnitude in the recording.
    pub stress_full_scale_pa: Option<f64>,
    /// Radius of beam, rod, spring and hinge lines, m.
    pub line_radius_m: f32,
    /// Radius of cylinder lines, m.
    pub cylinder_radius_m: f32,
    /// Radius of node markers, m.
    pub node_radius_m: f32,
}

impl Default for RecordingOptions {
    fn default() -> Self {
        Self {
            application_id: "hydrotwin".into(),
            recording_id: None,
            up_axis: UpAxis::Y,
            stress_full_scale_pa: None,
            line_radius_m: 0.02,
            cylinder_radius_m: 0.06,
            node_radius_m: 0.03,
        }
    }
}
