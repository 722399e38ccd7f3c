//! `hydrotwin machines` and `hydrotwin machine show NAME | schema`.

use clap::{Args, Subcommand};
use hydrotwin_core::machine::{MachineDescription, builtin};

/// What `hydrotwin machine` does.
#[derive(Debug, Subcommand)]
pub enum MachineCommand {
    /// Print a built-in machine's description file verbatim, to copy and edit.
    Show(ShowArgs),
    /// Print the JSON Schema of machine description files.
    Schema,
}

/// Arguments of `hydrotwin machine show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// Built-in machine name (see `hydrotwin machines`).
    pub name: String,
}

/// Lists the built-in machines, one a line: name and summary.
pub fn list() -> String {
    builtin::BUILTINS
        .iter()
        .map(|b| format!("{:<20} {}", b.name, b.summary))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Runs `hydrotwin machine ...`.
pub fn run(command: &MachineCommand) -> anyhow::Result<String> {
    match command {
        MachineCommand::Show(args) => match builtin::find(&args.name) {
            // the text verbatim: `main` prints it with one line end, the one the file ends with
            Some(b) => Ok(b.text.strip_suffix('\n').unwrap_or(b.text).to_string()),
            None => anyhow::bail!(
                "no built-in machine {} (built-ins: {})",
                args.name,
                builtin::BUILTINS.iter().map(|b| b.name).collect::<Vec<_>>().join(", ")
            ),
        },
        MachineCommand::Schema => Ok(serde_json::to_string_pretty(&MachineDescription::json_schema())?),
    }
}
