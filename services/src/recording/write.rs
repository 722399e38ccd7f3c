//! Writes a [`RecordingData`] as a Rerun recording (`.rrd`): its
//! blueprint (the viewer layout), then everything logged column-wise on
//! the timeline `time` (one row per output time) into an in-memory sink,
//! then encoded.

use std::io::Write;
use std::path::Path;

use rerun::blueprint::BlueprintActivation;
use rerun::components::{Color, LineStrip3D, Radius, Text, TextLogLevel, Timestamp};
use rerun::datatypes::TimeInt;
use rerun::{
    AnyValues, LineStrips3D, Points3D, RecordingStream, RecordingStreamBuilder, Scalars, TextLog, ViewCoordinates,
};

use super::blueprint::blueprint;
use super::colour_map::{NO_STRESS_COLOUR, StressColourMap};
use super::data::{EventLevel, RecordedSegment, RecordingData, SegmentKind};
use super::entity_paths;
use super::error::RecordingError;
use super::options::{RecordingOptions, UpAxis};
use super::properties::PROPERTIES_ENTITY;

fn rerun_error(e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Rerun(e.to_string())
}

/// The time column of the output times.
fn time_column(times: &[f64]) -> rerun::TimeColumn {
    rerun::TimeColumn::new_duration_secs(entity_paths::TIMELINE, times.iter().copied())
}

fn view_coordinates(up: UpAxis) -> ViewCoordinates {
    match up {
        UpAxis::X => ViewCoordinates::RIGHT_HAND_X_UP(),
        UpAxis::Y => ViewCoordinates::RIGHT_HAND_Y_UP(),
        UpAxis::Z => ViewCoordinates::RIGHT_HAND_Z_UP(),
    }
}

fn text_level(level: EventLevel) -> TextLogLevel {
    TextLogLevel::from(match level {
        EventLevel::Info => TextLogLevel::INFO,
        EventLevel::Warn => TextLogLevel::WARN,
        EventLevel::Error => TextLogLevel::ERROR,
    })
}

/// The colour of a segment at output time `k`.
fn segment_colour(segment: &RecordedSegment, k: usize, map: &StressColourMap) -> Color {
    let [r, g, b] = match &segment.stress_pa {
        Some(stress) => map.colour(stress[k]),
        None => NO_STRESS_COLOUR,
    };
    Color::from_rgb(r, g, b)
}

/// The segments of one kind as line strips, one batch per output time,
/// with their element ids as static labels.
fn log_segments(
    rec: &RecordingStream,
    data: &RecordingData,
    kind: SegmentKind,
    radius_m: f32,
    map: &StressColourMap,
) -> Result<(), RecordingError> {
    let segments: Vec<&RecordedSegment> = data.segments.iter().filter(|s| s.kind == kind).collect();
    if segments.is_empty() || data.positions_m.is_empty() {
        return Ok(());
    }
    let path = entity_paths::segments(kind);
    rec.log_static(
        path,
        &LineStrips3D::update_fields()
            .with_labels(segments.iter().map(|s| s.element.as_str()))
            .with_radii([Radius::new_scene_units(radius_m)]),
    )
    .map_err(rerun_error)?;
    let mut strips = Vec::with_capacity(segments.len() * data.time_s.len());
    let mut colours = Vec::with_capacity(strips.capacity());
    for (k, frame) in data.positions_m.iter().enumerate() {
        for s in &segments {
            strips.push(LineStrip3D::from_iter([frame[s.nodes[0]], frame[s.nodes[1]]]));
            colours.push(segment_colour(s, k, map));
        }
    }
    let columns = LineStrips3D::update_fields()
        .with_strips(strips)
        .with_colors(colours)
        .columns(std::iter::repeat_n(segments.len(), data.time_s.len()))
        .map_err(rerun_error)?;
    rec.send_columns(path, [time_column(&data.time_s)], columns)
        .map_err(rerun_error)
}

/// The nodes as labelled points, one batch per output time.
fn log_nodes(rec: &RecordingStream, data: &RecordingData, radius_m: f32) -> Result<(), RecordingError> {
    if data.node_names.is_empty() || data.positions_m.is_empty() {
        return Ok(());
    }
    rec.log_static(
        entity_paths::NODES,
        &Points3D::update_fields()
            .with_labels(data.node_names.iter().map(String::as_str))
            .with_radii([Radius::new_scene_units(radius_m)]),
    )
    .map_err(rerun_error)?;
    let columns = Points3D::new(data.positions_m.iter().flatten().copied())
        .columns(std::iter::repeat_n(data.node_names.len(), data.time_s.len()))
        .map_err(rerun_error)?;
    rec.send_columns(entity_paths::NODES, [time_column(&data.time_s)], columns)
        .map_err(rerun_error)
}

/// Every scalar series, one value per output time.
fn log_scalars(rec: &RecordingStream, data: &RecordingData) -> Result<(), RecordingError> {
    for series in &data.scalars {
        let columns = Scalars::new(series.values.iter().copied())
            .columns_of_unit_batches()
            .map_err(rerun_error)?;
        rec.send_columns(series.path.as_str(), [time_column(&data.time_s)], columns)
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// The events as a text log, in time order.
fn log_events(rec: &RecordingStream, data: &RecordingData) -> Result<(), RecordingError> {
    if data.events.is_empty() {
        return Ok(());
    }
    let mut events: Vec<_> = data.events.iter().collect();
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let times: Vec<f64> = events.iter().map(|e| e.time_s).collect();
    let columns = TextLog::update_fields()
        .with_many_text(events.iter().map(|e| e.text.as_str()))
        .with_many_level(events.iter().map(|e| text_level(e.level)))
        .columns_of_unit_batches()
        .map_err(rerun_error)?;
    rec.send_columns(entity_paths::EVENTS, [time_column(&times)], columns)
        .map_err(rerun_error)
}

/// The recording's name, its start time (the duty cycle's start) and its
/// named properties (one text component each under `__properties/hydrotwin`).
fn log_properties(rec: &RecordingStream, data: &RecordingData) -> Result<(), RecordingError> {
    if !data.name.is_empty() {
        rec.send_recording_name(data.name.as_str()).map_err(rerun_error)?;
    }
    if let Some(start) = data.properties.start_epoch_s {
        let nanos = (start * 1e9).round() as i64;
        rec.send_recording_start_time(Timestamp(TimeInt(nanos)))
            .map_err(rerun_error)?;
    }
    if data.properties.values.is_empty() {
        return Ok(());
    }
    let mut values = AnyValues::default();
    for (name, value) in &data.properties.values {
        let field = rerun::ComponentIdentifier::try_new(name).map_err(|e| RecordingError::Invalid {
            field: "properties".into(),
            message: format!("property name {name:?}: {e}"),
        })?;
        values = values.with_component::<Text>(field, [value.as_str()]);
    }
    rec.send_property(PROPERTIES_ENTITY, &values).map_err(rerun_error)
}

/// Logs the whole recording into `rec`.
fn log_recording(
    rec: &RecordingStream,
    data: &RecordingData,
    options: &RecordingOptions,
) -> Result<(), RecordingError> {
    let full_scale = options.stress_full_scale_pa.unwrap_or_else(|| data.max_abs_stress_pa());
    let map = StressColourMap::new(full_scale);
    rec.log_static(entity_paths::STRUCTURE, &view_coordinates(options.up_axis))
        .map_err(rerun_error)?;
    for kind in SegmentKind::ALL {
        let radius = if kind == SegmentKind::Cylinder {
            options.cylinder_radius_m
        } else {
            options.line_radius_m
        };
        log_segments(rec, data, kind, radius, &map)?;
    }
    log_nodes(rec, data, options.node_radius_m)?;
    log_scalars(rec, data)?;
    log_events(rec, data)
}

/// The recording as the bytes of an `.rrd` file.
pub fn to_bytes(data: &RecordingData, options: &RecordingOptions) -> Result<Vec<u8>, RecordingError> {
    data.validate()?;
    // the builder sends no properties once a recording id is set, so the
    // name and start time are always logged explicitly (log_properties)
    let mut builder =
        RecordingStreamBuilder::new(rerun::ApplicationId::new_or_unknown(options.application_id.as_str()))
            .enabled(true)
            .send_properties(false);
    if let Some(id) = &options.recording_id {
        builder = builder.recording_id(id.clone());
    }
    let (rec, storage) = builder.memory().map_err(rerun_error)?;
    rec.set_log_tick_enabled(false);
    rec.set_log_time_enabled(false);
    log_properties(&rec, data)?;
    blueprint(data, &data.layout)
        .send(
            &rec,
            BlueprintActivation {
                make_active: true,
                make_default: true,
            },
        )
        .map_err(rerun_error)?;
    log_recording(&rec, data, options)?;
    storage.drain_as_bytes().map_err(rerun_error)
}

/// Writes the recording to `writer` (`name` labels I/O errors).
pub fn write_rrd(
    mut writer: impl Write,
    name: &str,
    data: &RecordingData,
    options: &RecordingOptions,
) -> Result<(), RecordingError> {
    let bytes = to_bytes(data, options)?;
    let io = |source| RecordingError::Io {
        path: name.to_string(),
        source,
    };
    writer.write_all(&bytes).map_err(io)?;
    writer.flush().map_err(io)
}

/// Saves the recording as an `.rrd` file at `path`.
pub fn save_rrd(path: &Path, data: &RecordingData, options: &RecordingOptions) -> Result<(), RecordingError> {
    let bytes = to_bytes(data, options)?;
    std::fs::write(path, bytes).map_err(|source| RecordingError::Io {
        path: path.display().to_string(),
        source,
    })
}
