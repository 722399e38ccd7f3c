//! Why a run stopped.

use thiserror::Error;

use crate::solve::SolveError;

/// Failures of [`super::run`]; each says where.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RunError {
    /// The machine or the run settings cannot be run as asked.
    #[error("machine {machine}: {message}")]
    Machine {
        /// Machine name.
        machine: String,
        /// What is wrong.
        message: String,
    },
    /// A duty-cycle channel does not fit the machine or is malformed.
    #[error("duty cycle channel \"{channel}\"{}: {message}", sample_text(*.sample))]
    Input {
        /// Channel name (`time_s` for the time column).
        channel: String,
        /// 0-based sample index, when one sample is at fault.
        sample: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// No consistent initial state was found.
    #[error("initial state of machine {machine}: {message}")]
    InitialState {
        /// Machine name.
        machine: String,
        /// Which stage failed and why.
        message: String,
    },
    /// The time integration failed.
    #[error("simulation failed: {0}")]
    Solve(SolveError),
    /// The wall-time limit passed before the end time.
    #[error("wall-time limit reached at simulation time t = {t_s} s")]
    WallTimeExceeded {
        /// Simulation time reached, s.
        t_s: f64,
    },
    /// The run's [`super::CancelFlag`] was raised before the end time.
    #[error("run cancelled at simulation time t = {t_s} s")]
    Cancelled {
        /// Simulation time reached, s.
        t_s: f64,
    },
}

fn sample_text(sample: Option<usize>) -> String {
    sample.map_or_else(String::new, |s| format!(", sample {s}"))
}

impl From<SolveError> for RunError {
    fn from(e: SolveError) -> Self {
        match e {
            SolveError::Deadline { time } => RunError::WallTimeExceeded { t_s: time },
            other => RunError::Solve(other),
        }
    }
}
