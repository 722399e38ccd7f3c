//! Why a recording could not be written or read.

/// A recording fault.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The recording data is inconsistent; `field` names the part.
    #[error("recording data, {field}: {message}")]
    Invalid {
        /// The part of the data (`time_s`, `segment lift-arm-1`, `scalar pressures/p_A_bar`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The Rerun SDK refused to log or encode.
    #[error("rerun: {0}")]
    Rerun(String),
    /// The bytes are not a Rerun recording.
    #[error("not a Rerun recording: {0}")]
    NotRrd(String),
    /// Writing or reading the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}
