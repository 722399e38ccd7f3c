//! Faults found while reading or checking a machine description. A check
//! collects every fault it finds, each naming where it is.

use thiserror::Error;

/// One fault in a machine description, e.g.
/// `elements[12] (beam-12): node "n40" does not exist`.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{location}: {message}")]
pub struct Fault {
    /// Where: the list and entry (`hydraulics.components[3] (orifice-7)`), or a field path.
    pub location: String,
    /// What is wrong.
    pub message: String,
}

/// Why a machine description could not be used.
#[derive(Debug, Error, PartialEq)]
pub enum MachineError {
    /// The text is not valid JSON/TOML or does not match the format.
    #[error("{format} error at line {line}, column {column}: {message}")]
    Syntax {
        /// `JSON` or `TOML`.
        format: &'static str,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The description parsed but is inconsistent; every fault is listed.
    #[error("the machine description has {} fault(s):\n{}", .0.len(), join(.0))]
    Invalid(Vec<Fault>),
    /// A file that extends another could not be put together with its bases.
    #[error(transparent)]
    Compose(#[from] super::compose::ComposeError),
}

fn join(faults: &[Fault]) -> String {
    faults.iter().map(|f| format!("  {f}")).collect::<Vec<_>>().join("\n")
}

/// Collects faults while a description is checked.
#[derive(Debug, Default)]
pub struct Faults {
    faults: Vec<Fault>,
}

impl Faults {
    /// No faults yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records a fault.
    pub fn push(&mut self, location: impl Into<String>, message: impl Into<String>) {
        self.faults.push(Fault {
            location: location.into(),
            message: message.into(),
        });
    }

    /// Records a fault unless `value` is finite and strictly positive.
    pub fn positive(&mut self, location: &str, field: &str, value: f64) {
        if !(value.is_finite() && value > 0.0) {
            self.push(location, format!("{field} must be a positive number, got {value}"));
        }
    }

    /// Records a fault unless `value` is finite and not negative.
    pub fn non_negative(&mut self, location: &str, field: &str, value: f64) {
        if !(value.is_finite() && value >= 0.0) {
            self.push(location, format!("{field} must be zero or positive, got {value}"));
        }
    }

    /// Records a fault unless `value` is finite.
    pub fn finite(&mut self, location: &str, field: &str, value: f64) {
        if !value.is_finite() {
            self.push(location, format!("{field} must be a finite number, got {value}"));
        }
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.faults.is_empty()
    }

    /// The faults recorded so far.
    pub fn as_slice(&self) -> &[Fault] {
        &self.faults
    }

    /// `Ok(())` when empty, else all faults.
    pub fn into_result(self) -> Result<(), MachineError> {
        if self.faults.is_empty() {
            Ok(())
        } else {
            Err(MachineError::Invalid(self.faults))
        }
    }
}

/// Converts a byte offset into a 1-based line and column.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_to_lines_and_columns() {
        let text = "ab\ncde\nf";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (2, 2));
        assert_eq!(line_column(text, 7), (3, 1));
    }

    #[test]
    fn all_faults_are_listed() {
        let mut f = Faults::new();
        f.positive("hydraulics.nodes[0] (p1)", "volume_l", -1.0);
        f.positive("hydraulics.nodes[1] (p2)", "volume_l", 2.0);
        f.finite("fluid", "density_kg_m3", f64::NAN);
        let err = f.into_result().unwrap_err();
        let text = err.to_string();
        assert!(text.contains("2 fault(s)"), "{text}");
        assert!(text.contains("hydraulics.nodes[0] (p1): volume_l must be a positive number, got -1"));
        assert!(text.contains("fluid: density_kg_m3 must be a finite number"));
    }
}
