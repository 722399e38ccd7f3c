//! A recording of a twin run: the structure frames with the hot-spot
//! stresses on their elements, every quantity and hot-spot stress as a
//! scalar series, the input events as info events.

use hydrotwin_core::twin::{self, RunOutput};

use super::data::{EventLevel, RecordedEvent, RecordedSegment, RecordingData, ScalarSeries, SegmentKind};
use super::entity_paths;
use super::layout::RecordingLayout;
use super::properties::RecordingProperties;

impl From<twin::SegmentKind> for SegmentKind {
    fn from(kind: twin::SegmentKind) -> Self {
        match kind {
            twin::SegmentKind::Beam => SegmentKind::Beam,
            twin::SegmentKind::Rod => SegmentKind::Rod,
            twin::SegmentKind::Cylinder => SegmentKind::Cylinder,
            twin::SegmentKind::Spring => SegmentKind::Spring,
            twin::SegmentKind::Hinge => SegmentKind::Hinge,
        }
    }
}

/// The stress of an element per output time: of the hot spots on it, the
/// one of largest magnitude at each time (`None` when it has none).
fn element_stress(output: &RunOutput, element: &str) -> Option<Vec<f64>> {
    let on: Vec<&[f64]> = output
        .hot_spots
        .iter()
        .filter(|h| h.element == element)
        .map(|h| h.stress_pa.as_slice())
        .collect();
    if on.is_empty() {
        return None;
    }
    Some(
        (0..output.time_s.len())
            .map(|k| {
                on.iter()
                    .filter_map(|s| s.get(k).copied())
                    .fold(0.0, |m: f64, s| if s.abs() > m.abs() { s } else { m })
            })
            .collect(),
    )
}

impl RecordingData {
    /// The recording of a run named `name` (machine or run id), without
    /// properties (the caller knows the asset, run and duty cycle) and with
    /// the folder layout (see [`RecordingData::with_layout_of`]).
    pub fn from_run(name: &str, output: &RunOutput) -> Self {
        let structure = &output.structure;
        let segments = structure
            .segments
            .iter()
            .map(|s| RecordedSegment {
                element: s.element.clone(),
                nodes: s.nodes,
                kind: s.kind.into(),
                stress_pa: element_stress(output, &s.element),
            })
            .collect();
        let mut scalars: Vec<ScalarSeries> = output
            .quantities
            .iter()
            .map(|q| ScalarSeries {
                path: entity_paths::scalar(&q.name, &structure.node_names),
                values: q.values.clone(),
            })
            .collect();
        scalars.extend(output.hot_spots.iter().map(|h| ScalarSeries {
            path: entity_paths::hot_spot_stress(&h.name),
            values: h.stress_pa.iter().map(|s| s * 1e-6).collect(),
        }));
        let events = output
            .events
            .iter()
            .map(|(t, text)| RecordedEvent {
                time_s: *t,
                level: EventLevel::Info,
                text: text.clone(),
            })
            .collect();
        Self {
            name: name.to_string(),
            properties: RecordingProperties::default(),
            time_s: output.time_s.clone(),
            node_names: structure.node_names.clone(),
            positions_m: structure.positions_m.clone(),
            segments,
            scalars,
            events,
            layout: RecordingLayout::default(),
        }
    }
}

impl RecordingData {
    /// The recording with the layout of a run of `machine`: each
    /// cylinder's chamber pressures together, the valve commands together.
    pub fn with_layout_of(mut self, machine: &hydrotwin_core::machine::MachineDescription) -> Self {
        self.layout = RecordingLayout::of_machine(machine, &self);
        self
    }
}
