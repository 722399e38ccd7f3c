//! What a recording holds, independent of where it came from: node
//! positions per output time, the segments between nodes (with an optional
//! stress per output time), scalar series with their entity paths and text
//! events.

use super::error::RecordingError;
use super::layout::RecordingLayout;
use super::properties::RecordingProperties;

/// What a segment is; decides its entity path and its thickness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SegmentKind {
    /// A beam (plain or with offset ends).
    Beam,
    /// A rod (length-controlled or passive).
    Rod,
    /// A hydraulic cylinder, drawn thicker.
    Cylinder,
    /// A translational spring (a bearing).
    Spring,
    /// A hinge joint.
    Hinge,
}

impl SegmentKind {
    /// Every kind, in drawing order.
    pub const ALL: [SegmentKind; 5] = [
        SegmentKind::Beam,
        SegmentKind::Rod,
        SegmentKind::Cylinder,
        SegmentKind::Spring,
        SegmentKind::Hinge,
    ];
}

/// One element drawn as a straight line between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedSegment {
    /// Element id (the line's label).
    pub element: String,
    /// Indices into [`RecordingData::node_names`].
    pub nodes: [usize; 2],
    /// What it is.
    pub kind: SegmentKind,
    /// Stress per output time, Pa (its magnitude colours the line); `None`
    /// draws the line in [`super::NO_STRESS_COLOUR`].
    pub stress_pa: Option<Vec<f64>>,
}

/// One scalar series, one value per output time.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarSeries {
    /// Entity path, e.g. `pressures/p_A_bar` (see [`super::entity_paths`]).
    pub path: String,
    /// Values in the unit the path's last part names.
    pub values: Vec<f64>,
}

/// Severity of an event, shown as the text log level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventLevel {
    /// Something happened (a valve starts opening).
    Info,
    /// Something the user should look at.
    Warn,
    /// Something failed.
    Error,
}

/// A text event at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedEvent {
    /// Time, s from the start of the run.
    pub time_s: f64,
    /// Severity.
    pub level: EventLevel,
    /// What happened.
    pub text: String,
}

/// Everything a recording shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingData {
    /// Recording name, shown in the viewer's recording list (the machine,
    /// the asset, the run).
    pub name: String,
    /// Start time and named properties of the recording.
    pub properties: RecordingProperties,
    /// Output times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Structural node ids.
    pub node_names: Vec<String>,
    /// Node positions, m: one list in node order per output time (empty
    /// when the run has no structure).
    pub positions_m: Vec<Vec<[f64; 3]>>,
    /// Segments between nodes.
    pub segments: Vec<RecordedSegment>,
    /// Scalar series.
    pub scalars: Vec<ScalarSeries>,
    /// Text events, any order.
    pub events: Vec<RecordedEvent>,
    /// Which series the viewer shows together (the recording's blueprint).
    pub layout: RecordingLayout,
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> RecordingError {
    RecordingError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// The first value that is not finite, with its index.
fn first_non_finite(values: impl IntoIterator<Item = f64>) -> Option<(usize, f64)> {
    values.into_iter().enumerate().find(|(_, v)| !v.is_finite())
}

impl RecordingData {
    /// The largest stress magnitude over all segments and times, Pa (0 when none).
    pub fn max_abs_stress_pa(&self) -> f64 {
        self.segments
            .iter()
            .filter_map(|s| s.stress_pa.as_ref())
            .flatten()
            .fold(0.0, |m, s| m.max(s.abs()))
    }

    /// Checks that every series has one value per output time, node indices
    /// exist, times increase and every number is finite; the error names
    /// the field.
    pub fn validate(&self) -> Result<(), RecordingError> {
        let n = self.time_s.len();
        if let Some((i, t)) = first_non_finite(self.time_s.iter().copied()) {
            return Err(invalid("time_s", format!("time {i} is {t}")));
        }
        if let Some(i) = self.time_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(invalid(
                "time_s",
                format!(
                    "times must increase: time {} is {} after {}",
                    i + 1,
                    self.time_s[i + 1],
                    self.time_s[i]
                ),
            ));
        }
        if !self.positions_m.is_empty() && self.positions_m.len() != n {
            return Err(invalid(
                "positions_m",
                format!("{} frames for {n} output times", self.positions_m.len()),
            ));
        }
        for (k, frame) in self.positions_m.iter().enumerate() {
            if frame.len() != self.node_names.len() {
                return Err(invalid(
                    format!("positions_m[{k}]"),
                    format!("{} positions for {} nodes", frame.len(), self.node_names.len()),
                ));
            }
            if let Some((i, v)) = first_non_finite(frame.iter().flatten().copied()) {
                return Err(invalid(
                    format!("positions_m[{k}]"),
                    format!("node {} has a coordinate {v}", self.node_names[i / 3]),
                ));
            }
        }
        for s in &self.segments {
            let field = || format!("segment {}", s.element);
            if let Some(&bad) = s.nodes.iter().find(|&&i| i >= self.node_names.len()) {
                return Err(invalid(
                    field(),
                    format!("node index {bad}, but there are {} nodes", self.node_names.len()),
                ));
            }
            if let Some(stress) = &s.stress_pa {
                if stress.len() != n {
                    return Err(invalid(
                        field(),
                        format!("{} stress values for {n} output times", stress.len()),
                    ));
                }
                if let Some((i, v)) = first_non_finite(stress.iter().copied()) {
                    return Err(invalid(field(), format!("stress at time {i} is {v}")));
                }
            }
        }
        for s in &self.scalars {
            let field = || format!("scalar {}", s.path);
            if s.path.trim().is_empty() {
                return Err(invalid("scalars", "a series has an empty entity path"));
            }
            if s.values.len() != n {
                return Err(invalid(
                    field(),
                    format!("{} values for {n} output times", s.values.len()),
                ));
            }
            if let Some((i, v)) = first_non_finite(s.values.iter().copied()) {
                return Err(invalid(field(), format!("value at time {i} is {v}")));
            }
        }
        for e in &self.events {
            if !e.time_s.is_finite() {
                return Err(invalid("events", format!("event \"{}\" at time {}", e.text, e.time_s)));
            }
        }
        Ok(())
    }
}
