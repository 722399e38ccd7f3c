//! Rerun recordings of a run (`.rrd`): the deformed structure coloured by
//! weld stress, node markers, cylinders, every scalar series and the input
//! events, on one timeline `time` (seconds from the start of the run).
//!
//! ```text
//! RunOutput --From--> RecordingData --to_bytes / write_rrd / save_rrd--> .rrd
//!                     (neutral: frames, segments, scalars, events)
//! ```
//!
//! Entity paths (see [`entity_paths`] and docs/recordings.md):
//!
//! ```text
//! structure/beams, structure/rods, structure/springs, structure/hinges   LineStrips3D
//! structure/cylinders                                                     LineStrips3D (thicker)
//! structure/nodes                                                         Points3D (labelled)
//! pressures/…  flows/…  strokes/…  stress/…  forces/…  …                  Scalars
//! events                                                                  TextLog
//! __properties (name, start time), __properties/hydrotwin                 RecordingInfo, text properties
//! ```
//!
//! With the data goes a blueprint ([`blueprint`]): the viewer opens on the
//! 3D structure, each cylinder's pressures, the hot-spot stresses, and the
//! valve commands over the events, instead of its automatic layout.

mod blueprint;
mod colour_map;
mod data;
pub mod entity_paths;
mod error;
mod from_run;
mod layout;
mod options;
mod properties;
mod read;
mod write;

pub use blueprint::names as view_names;
pub use colour_map::{NO_STRESS_COLOUR, StressColourMap};
pub use data::{EventLevel, RecordedEvent, RecordedSegment, RecordingData, ScalarSeries, SegmentKind};
pub use error::RecordingError;
pub use layout::{RecordingLayout, SeriesGroup};
pub use options::{RecordingOptions, UpAxis};
pub use properties::{PROPERTIES_ENTITY, RecordingProperties};
pub use read::{EntitySummary, RecordingSummary, decode_chunks, has_rrd_magic, read_summary};
pub use write::{save_rrd, to_bytes, write_rrd};

#[cfg(test)]
mod tests;
