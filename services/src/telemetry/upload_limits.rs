//! How much telemetry one upload may carry: body size, samples, rate,
//! duration, gaps and the duty cycles it may be split into.

/// Upload limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UploadLimits {
    /// Largest request body, bytes.
    pub max_body_bytes: usize,
    /// Most samples (rows) per duty cycle.
    pub max_samples: usize,
    /// Highest sample rate, Hz (smallest time step 1/rate).
    pub max_rate_hz: f64,
    /// Most simulated time of one upload (the sum of its duty cycles), s.
    pub max_duration_s: f64,
    /// Longest time between two samples of one duty cycle, s: a longer gap
    /// means the machine was off, and the upload is split there.
    pub max_gap_s: f64,
    /// Most duty cycles one upload may be split into.
    pub max_segments: usize,
}

impl Default for UploadLimits {
    fn default() -> Self {
        UploadLimits {
            max_body_bytes: 32 * 1024 * 1024,
            max_samples: 1_000_000,
            max_rate_hz: 1000.0,
            max_duration_s: 3600.0,
            max_gap_s: 5.0,
            max_segments: 100,
        }
    }
}
