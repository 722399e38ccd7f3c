//! Reads a recording back with Rerun's own decoder: the chunks it holds
//! and a summary per entity (rows, times on the `time` timeline,
//! components). Lets tests and the service check what a file contains.

use std::collections::{BTreeMap, BTreeSet};

use rerun::external::re_log_encoding::{DecoderApp, RRD_FOURCC};
use rerun::log::{Chunk, LogMsg};

use super::entity_paths;
use super::error::RecordingError;

/// Whether the bytes start like an `.rrd` stream (Rerun's four-byte magic).
pub fn has_rrd_magic(bytes: &[u8]) -> bool {
    bytes.starts_with(&RRD_FOURCC)
}

/// Every data chunk of the recording, in stream order (the chunks of the
/// blueprint sent with it left out).
pub fn decode_chunks(bytes: &[u8]) -> Result<Vec<Chunk>, RecordingError> {
    if !has_rrd_magic(bytes) {
        return Err(RecordingError::NotRrd(format!(
            "{} bytes without the RRD magic {:?}",
            bytes.len(),
            String::from_utf8_lossy(&RRD_FOURCC)
        )));
    }
    let mut chunks = Vec::new();
    for message in DecoderApp::decode_lazy(bytes) {
        let message = message.map_err(|e| RecordingError::NotRrd(e.to_string()))?;
        // the recording's own chunks, not those of its blueprint (the viewer layout)
        if let LogMsg::ArrowMsg(store, arrow) = message
            && store.is_recording()
        {
            chunks.push(Chunk::from_arrow_msg(&arrow).map_err(|e| RecordingError::NotRrd(e.to_string()))?);
        }
    }
    Ok(chunks)
}

/// What one entity holds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EntitySummary {
    /// Static rows (no time).
    pub static_rows: usize,
    /// Times of its temporal rows on the `time` timeline, s, in stream order.
    pub times_s: Vec<f64>,
    /// Component names (`LineStrips3D:colors`, `Scalars:scalars`, ...).
    pub components: BTreeSet<String>,
}

/// What a recording holds, per entity path (without the leading `/`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingSummary {
    /// Entity path -> its contents.
    pub entities: BTreeMap<String, EntitySummary>,
}

/// Decodes the recording and summarises it per entity (Rerun's own
/// property entities, `__…`, left out).
pub fn read_summary(bytes: &[u8]) -> Result<RecordingSummary, RecordingError> {
    let mut summary = RecordingSummary::default();
    for chunk in decode_chunks(bytes)? {
        let path = chunk.entity_path().to_string();
        let path = path.trim_start_matches('/');
        if path.starts_with("__") {
            continue;
        }
        let entity = summary.entities.entry(path.to_string()).or_default();
        entity
            .components
            .extend(chunk.component_descriptors().map(|d| d.component.to_string()));
        if chunk.is_static() {
            entity.static_rows += chunk.num_rows();
        } else if let Some((_, column)) = chunk
            .timelines()
            .iter()
            .find(|(name, _)| name.as_str() == entity_paths::TIMELINE)
        {
            entity
                .times_s
                .extend(column.times_raw().iter().map(|&ns| ns as f64 / 1e9));
        }
    }
    Ok(summary)
}
