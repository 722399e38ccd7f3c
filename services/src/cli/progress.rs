//! Progress of a long run on a terminal: one line on stderr, redrawn in
//! place with `\r`, with the percentage, the simulated time and an
//! estimate of the time left. Drawn only when stderr is a terminal (so
//! pipes, logs and tests see nothing) and only once a run has taken more
//! than [`SHOW_AFTER`].

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use hydrotwin_core::twin::RunProgress;

/// A run shorter than this draws no progress.
pub const SHOW_AFTER: Duration = Duration::from_millis(500);
/// Least time between two redraws.
const REDRAW_EVERY: Duration = Duration::from_millis(100);

/// The progress line: `cmm-lift: 42.0 % (t = 1.050 / 2.500 s), 3.2 s elapsed, about 4.4 s left`.
pub fn progress_line(label: &str, progress: &RunProgress, elapsed: Duration) -> String {
    let f = progress.fraction();
    let elapsed_s = elapsed.as_secs_f64();
    let left = if f > 0.0 {
        format!("about {:.1} s left", elapsed_s * (1.0 - f) / f)
    } else {
        "time left unknown".to_string()
    };
    format!(
        "{label}: {:.1} % (t = {:.3} / {:.3} s), {elapsed_s:.1} s elapsed, {left}",
        100.0 * f,
        progress.t_s,
        progress.t_end_s
    )
}

/// Draws the progress of one run on stderr when stderr is a terminal.
pub struct TerminalProgress {
    label: String,
    enabled: bool,
    started: Instant,
    last_draw: Option<Instant>,
}

impl TerminalProgress {
    /// Progress of a run of `label`, drawn only if stderr is a terminal.
    pub fn new(label: &str) -> Self {
        Self {
            label: label.to_string(),
            enabled: std::io::stderr().is_terminal(),
            started: Instant::now(),
            last_draw: None,
        }
    }

    /// Redraws the line (at most every 100 ms, once the run is older than [`SHOW_AFTER`]).
    pub fn update(&mut self, progress: &RunProgress) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        let elapsed = now - self.started;
        if elapsed < SHOW_AFTER || self.last_draw.is_some_and(|t| now - t < REDRAW_EVERY) {
            return;
        }
        self.last_draw = Some(now);
        let mut err = std::io::stderr().lock();
        // carriage return, the line, erase to the end of the line
        let _ = write!(err, "\r{}\x1b[K", progress_line(&self.label, progress, elapsed));
        let _ = err.flush();
    }
}

impl Drop for TerminalProgress {
    /// Clears the line so the summary and errors start on a clean line.
    fn drop(&mut self) {
        if self.last_draw.is_some() {
            let _ = write!(std::io::stderr(), "\r\x1b[K");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 40 % of 2.5 s simulated after 2 s: 3 s left (2 s * 0.6 / 0.4).
    #[test]
    fn progress_line_estimates_the_time_left_from_the_fraction_done() {
        let p = RunProgress {
            t_s: 1.0,
            t_end_s: 2.5,
            steps: 100,
        };
        assert_eq!(
            progress_line("cmm-lift", &p, Duration::from_secs(2)),
            "cmm-lift: 40.0 % (t = 1.000 / 2.500 s), 2.0 s elapsed, about 3.0 s left"
        );
        let start = RunProgress { t_s: 0.0, ..p };
        assert!(progress_line("m", &start, Duration::from_secs(1)).ends_with("time left unknown"));
    }
}
