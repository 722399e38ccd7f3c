//! Why a machine file that extends another could not be put together.
//! Every fault names the file it is in, and the path or base it is about.

use thiserror::Error;

use super::super::fault::MachineError;

/// A fault in composing a machine file with its bases.
#[derive(Debug, Error, PartialEq)]
pub enum ComposeError {
    /// `extends` names neither a built-in machine nor a file that can be read.
    #[error(
        "{file}: extends \"{target}\", which is not a built-in machine ({builtins}) and not a readable file ({path}: {reason})"
    )]
    BaseNotFound {
        /// The extending file.
        file: String,
        /// What `extends` says.
        target: String,
        /// The file it was looked for at.
        path: String,
        /// Why it could not be read.
        reason: String,
        /// The built-in machines.
        builtins: String,
    },
    /// `extends` names a file, but the extending text was not read from a
    /// file (an uploaded description, a built-in), so there is no directory
    /// to find it in.
    #[error(
        "{file}: extends \"{target}\", which is not a built-in machine ({builtins}); a file can be extended only by a file read from disk"
    )]
    NoDirectory {
        /// The extending file.
        file: String,
        /// What `extends` says.
        target: String,
        /// The built-in machines.
        builtins: String,
    },
    /// The files extend each other in a circle.
    #[error("extends runs in a circle: {}", .chain.join(" -> "))]
    Cycle {
        /// The files from the first to the one extended a second time.
        chain: Vec<String>,
    },
    /// A chain of `extends` longer than any sensible one (a circle through
    /// links the file names do not show).
    #[error("{file}: extends more than {limit} files deep")]
    TooDeep {
        /// The file at the limit.
        file: String,
        /// The limit.
        limit: usize,
    },
    /// `remove` names something the base does not have.
    #[error("{file}: remove \"{path}\": {segment} is not a field or id here (known: {known})")]
    RemoveAbsent {
        /// The extending file.
        file: String,
        /// The whole path.
        path: String,
        /// The segment that names nothing.
        segment: String,
        /// What that level of the base holds.
        known: String,
    },
    /// `remove` without `extends`: there is nothing to remove from.
    #[error("{file}: remove needs extends (there is no base to remove from)")]
    RemoveWithoutBase {
        /// The file.
        file: String,
    },
    /// `extends` or `remove` is not of its form.
    #[error("{file}: {key} must be {expected}, found {found}")]
    Form {
        /// The file.
        file: String,
        /// `extends` or `remove`.
        key: &'static str,
        /// What it must be.
        expected: &'static str,
        /// What it is.
        found: String,
    },
    /// A base file does not parse.
    #[error("{file}: {source}")]
    Base {
        /// The base file.
        file: String,
        /// Its syntax error.
        source: Box<MachineError>,
    },
    /// The composed description does not match the format (a wrong type,
    /// an unknown field, a missing one).
    #[error("{file} with its bases: {path}: {message}")]
    Type {
        /// The extending file.
        file: String,
        /// Where in the composed description (`inputs[1].scenario`).
        path: String,
        /// The parser's message.
        message: String,
    },
}
