//! `--machine NAME|FILE`: a built-in machine by name, or a description file
//! (`.json` or `.toml`; other names are sniffed). A file's `extends` may
//! name a built-in machine or a file relative to it.

use std::path::Path;

use anyhow::{Context, anyhow};
use hydrotwin_core::machine::{FileOrigin, Format, Machine, builtin};

/// Builds the machine a `--machine` argument names.
pub fn load_machine(arg: &str) -> anyhow::Result<Machine> {
    if let Some(b) = builtin::find(arg) {
        return b.build().with_context(|| format!("built-in machine {arg}"));
    }
    let text = std::fs::read_to_string(arg).map_err(|e| {
        let names: Vec<&str> = builtin::BUILTINS.iter().map(|b| b.name).collect();
        anyhow!(
            "{arg}: not a built-in machine ({}) and not a readable file: {e}",
            names.join(", ")
        )
    })?;
    let format = Format::from_path(arg).unwrap_or_else(|| Format::sniff(&text));
    let read = |path: &Path| std::fs::read_to_string(path);
    let origin = FileOrigin {
        path: Path::new(arg),
        read: &read,
    };
    Machine::from_file_text(&text, format, origin).with_context(|| arg.to_string())
}
