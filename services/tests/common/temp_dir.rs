//! A temporary directory for one test, with the SQLite database a server
//! under test keeps in it.

use std::path::{Path, PathBuf};

/// A directory under the system's temp dir, empty when made, removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// `hydrotwin-LABEL-PID` (the label names the test binary and the test).
    pub fn new(label: &str) -> Self {
        let p = std::env::temp_dir().join(format!("hydrotwin-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }

    /// A file in it.
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The URL of a SQLite database in it.
    pub fn database(&self) -> String {
        format!("sqlite://{}", self.0.join("service.db").display())
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
