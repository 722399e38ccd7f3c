//! Machine files that extend another: `extends = "cmm-lift"` (a built-in
//! machine, or a file path relative to the extending file), `remove = [...]`
//! (paths into the base, as calibration paths name them: table keys and
//! array entries by `id`), and the file's own tables merged over the base
//! (see [`merge`] for the rules). A file is resolved to one whole
//! description before it is checked, so a composed machine is checked and
//! built like a written-out one. See `docs/machine-format.md`, "Extending
//! a machine".
//!
//! Core reads no files itself: a caller that read a description from disk
//! hands a [`FileOrigin`] with a function that reads the files it extends.

mod error;
mod merge;
mod schema;

use std::path::{Component, Path, PathBuf};

use serde_json::Value;

pub use error::ComposeError;
pub(crate) use schema::add_composition_keys;

use super::builtin;
use super::description::MachineDescription;
use super::fault::MachineError;
use super::load::{Format, parse};
use super::value_path;

/// The longest chain of `extends` followed.
const MAX_DEPTH: usize = 16;

/// The top-level keys of composition.
const EXTENDS: &str = "extends";
const REMOVE: &str = "remove";

/// Where a description was read from, so that its `extends` can name a
/// file beside it.
#[derive(Clone, Copy)]
pub struct FileOrigin<'a> {
    /// The file's path.
    pub path: &'a Path,
    /// Reads a file the description extends.
    pub read: &'a dyn Fn(&Path) -> std::io::Result<String>,
}

/// What a file in a chain of `extends` is.
#[derive(Clone)]
enum Source<'a> {
    /// Text handed over without a file (an upload, a string).
    Text,
    /// A built-in machine.
    Builtin(&'static str),
    /// A file on the caller's disk.
    File(PathBuf, FileOrigin<'a>),
}

impl Source<'_> {
    fn name(&self) -> String {
        match self {
            Source::Text => String::from("the description"),
            Source::Builtin(name) => format!("built-in {name}"),
            Source::File(path, _) => path.display().to_string(),
        }
    }
}

/// Parses a description, resolving its `extends` first when it has one.
pub(crate) fn parse_description(
    text: &str,
    format: Format,
    origin: Option<FileOrigin<'_>>,
) -> Result<MachineDescription, MachineError> {
    let value: Value = parse(text, format)?;
    let composed = value
        .as_object()
        .is_some_and(|m| m.contains_key(EXTENDS) || m.contains_key(REMOVE));
    if !composed {
        // the typed parse of the text itself: type errors name line and column
        return parse(text, format);
    }
    let source = match origin {
        Some(o) => Source::File(normalised(o.path), o),
        None => Source::Text,
    };
    let file = source.name();
    let mut chain = vec![file.clone()];
    let resolved = resolve(value, &source, &mut chain)?;
    serde_path_to_error::deserialize(resolved).map_err(|e| {
        MachineError::from(ComposeError::Type {
            file,
            path: e.path().to_string(),
            message: e.into_inner().to_string(),
        })
    })
}

/// The whole value tree of a file: its base resolved, the removals taken
/// out of it and the file's own values merged over it.
fn resolve(mut value: Value, source: &Source<'_>, chain: &mut Vec<String>) -> Result<Value, ComposeError> {
    let file = source.name();
    let Some(map) = value.as_object_mut() else {
        return Ok(value);
    };
    let extends = map.remove(EXTENDS);
    let remove = map.remove(REMOVE);
    let removals = match remove {
        None => Vec::new(),
        Some(Value::Array(paths)) if paths.iter().all(Value::is_string) => {
            paths.into_iter().filter_map(|p| p.as_str().map(String::from)).collect()
        }
        Some(other) => {
            return Err(ComposeError::Form {
                file,
                key: REMOVE,
                expected: "a list of paths (strings)",
                found: other.to_string(),
            });
        }
    };
    let target = match extends {
        None if removals.is_empty() => return Ok(value),
        None => return Err(ComposeError::RemoveWithoutBase { file }),
        Some(Value::String(target)) => target,
        Some(other) => {
            return Err(ComposeError::Form {
                file,
                key: EXTENDS,
                expected: "the name of a built-in machine or a file path",
                found: other.to_string(),
            });
        }
    };
    if chain.len() > MAX_DEPTH {
        return Err(ComposeError::TooDeep { file, limit: MAX_DEPTH });
    }
    let (base_source, base_text) = base(source, &file, &target)?;
    let base_name = base_source.name();
    if chain.contains(&base_name) {
        chain.push(base_name);
        return Err(ComposeError::Cycle { chain: chain.clone() });
    }
    let base_format = match &base_source {
        Source::File(path, _) => path
            .to_str()
            .and_then(Format::from_path)
            .unwrap_or_else(|| Format::sniff(&base_text)),
        _ => Format::Toml,
    };
    let base_value: Value = parse(&base_text, base_format).map_err(|e| ComposeError::Base {
        file: base_name.clone(),
        source: Box::new(e),
    })?;
    chain.push(base_name);
    let mut resolved = resolve(base_value, &base_source, chain)?;
    chain.pop();
    for path in removals {
        value_path::remove(&mut resolved, &path).map_err(|e| ComposeError::RemoveAbsent {
            file: file.clone(),
            path: path.clone(),
            segment: e.segment,
            known: e.known,
        })?;
    }
    merge::merge(&mut resolved, value);
    Ok(resolved)
}

/// The base `target` names from `source`, and its text: a built-in machine
/// by name, else a file beside the extending file.
fn base<'a>(source: &Source<'a>, file: &str, target: &str) -> Result<(Source<'a>, String), ComposeError> {
    if let Some(b) = builtin::find(target) {
        return Ok((Source::Builtin(b.name), b.text.to_string()));
    }
    let builtins = || builtin::BUILTINS.iter().map(|b| b.name).collect::<Vec<_>>().join(", ");
    let Source::File(path, origin) = source else {
        return Err(ComposeError::NoDirectory {
            file: file.to_string(),
            target: target.to_string(),
            builtins: builtins(),
        });
    };
    let at = normalised(&path.parent().unwrap_or(Path::new("")).join(target));
    match (origin.read)(&at) {
        Ok(text) => Ok((Source::File(at, *origin), text)),
        Err(e) => Err(ComposeError::BaseNotFound {
            file: file.to_string(),
            target: target.to_string(),
            path: at.display().to_string(),
            reason: e.to_string(),
            builtins: builtins(),
        }),
    }
}

/// `path` without `.` and with each `..` taking out the component before
/// it, so that one file reached two ways has one name.
fn normalised(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.components().next_back(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}
