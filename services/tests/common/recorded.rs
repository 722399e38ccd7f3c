//! The recorded duty cycles of tests/data and the core's run of them, which
//! what the service stores must equal bit for bit.

use std::path::{Path, PathBuf};

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{self, DutyCycle, RunOptions, RunOutput};
use hydrotwin_service::telemetry::{DutyCycleFile, read_table};

/// The repository's root.
pub fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A file of tests/data.
pub fn data(name: &str) -> PathBuf {
    repository().join("tests/data").join(name)
}

/// The duty cycle of a recorded CSV file.
pub fn recorded_duty(file: &Path) -> DutyCycle {
    let table = read_table(std::fs::File::open(file).unwrap(), "recorded").unwrap();
    DutyCycleFile::from_table(table).unwrap().duty
}

/// The core run of the built-in `machine` over `duty`, computed in this process.
pub fn core_run(machine: &str, duty: &DutyCycle) -> RunOutput {
    let mut m = builtin::find(machine).unwrap().build().unwrap();
    twin::run(&mut m, Some(duty), &RunOptions::default(), &mut |_| {}).unwrap()
}

/// An epoch-timed (`t`) CSV with every time `offset_s` later.
pub fn shifted(csv: &[u8], offset_s: f64) -> Vec<u8> {
    let text = std::str::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let (t, rest) = line.split_once(',').unwrap();
        out.push_str(&format!("{:.2},{rest}\n", t.parse::<f64>().unwrap() + offset_s));
    }
    out.into_bytes()
}
