//! Faults in building a reduced flexible body.

use thiserror::Error;

use crate::mech::MechError;

/// A substructure or its Craig-Bampton reduction could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ReducedError {
    /// A beam of the substructure is invalid.
    #[error("reduced body {body}: {source}")]
    Beam {
        /// Body name.
        body: String,
        /// The beam's fault.
        source: MechError,
    },
    /// The substructure description is inconsistent.
    #[error("reduced body {body}: {reason}")]
    Invalid {
        /// Body name.
        body: String,
        /// What is wrong.
        reason: String,
    },
    /// The interior stiffness is singular: some interior node is not held by the interface.
    #[error(
        "reduced body {body}: the substructure with its interface nodes clamped is not stiff \
         (an interior part is not connected to the interface nodes)"
    )]
    NotHeldByInterface {
        /// Body name.
        body: String,
    },
    /// More fixed-interface modes were asked for than the substructure has (with mass).
    #[error("reduced body {body}: {requested} fixed-interface modes requested, the substructure has {available}")]
    TooManyModes {
        /// Body name.
        body: String,
        /// Modes asked for.
        requested: usize,
        /// Modes with mass available.
        available: usize,
    },
    /// The element was given the wrong number of unknowns.
    #[error("reduced body {body}: {what} has {given} entries, {expected} expected")]
    UnknownCount {
        /// Body name.
        body: String,
        /// Which list.
        what: &'static str,
        /// Entries given.
        given: usize,
        /// Entries expected.
        expected: usize,
    },
}
