//! Where a machine name comes from: a built-in, or a file the tenant uploaded.

use hydrotwin_core::machine::{Format, Machine, builtin};

use crate::store::{Store, StoreError};

/// A machine's description text and its format.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MachineText {
    pub name: String,
    pub text: String,
    pub format: Format,
    pub builtin: bool,
}

impl MachineText {
    /// Builds the machine; the error names the fault.
    pub fn build(&self) -> Result<Machine, String> {
        Machine::from_text(&self.text, self.format).map_err(|e| format!("machine {}: {e}", self.name))
    }
}

/// The format stored with an uploaded machine.
pub fn format_name(format: Format) -> &'static str {
    match format {
        Format::Json => "json",
        Format::Toml => "toml",
    }
}

/// The machine `name` as the tenant sees it: a built-in first, then its own uploads.
pub async fn resolve_machine(store: &Store, tenant: &str, name: &str) -> Result<Option<MachineText>, StoreError> {
    if let Some(b) = builtin::find(name) {
        return Ok(Some(MachineText {
            name: b.name.to_string(),
            text: b.text.to_string(),
            format: Format::Toml,
            builtin: true,
        }));
    }
    Ok(store.machine(tenant, name).await?.map(|m| MachineText {
        format: if m.format == "json" { Format::Json } else { Format::Toml },
        name: m.name,
        text: m.text,
        builtin: false,
    }))
}
