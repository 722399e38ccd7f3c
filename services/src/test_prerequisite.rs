//! What a test does when something it needs from the machine is missing (a
//! PostgreSQL server, Chromium): it must not pass as if it had run.
//!
//! - With the environment variable `CI` set (to anything but empty, `0` or
//!   `false`; `.ci/run` sets it and installs what the tests need), the test
//!   fails with a message naming what is missing.
//! - Otherwise the test returns without running, after one `SKIPPED` line
//!   written straight to the process's stderr. The test harness captures
//!   only `print!`/`eprint!` output, so this line shows in a plain
//!   `cargo test` run, beside the `ok` the harness still prints.

use std::io::Write;

/// The environment variable naming the PostgreSQL database of the tests
/// (`postgres://USER@HOST:PORT/DB`; the tests create fresh databases on its server).
pub const POSTGRES_URL_VAR: &str = "HYDROTWIN_TEST_POSTGRES_URL";

/// Whether the tests run under CI, where every prerequisite must be present.
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| means_ci(&v))
}

/// Whether a value of `CI` asks for CI behaviour.
fn means_ci(value: &str) -> bool {
    !matches!(value.trim().to_ascii_lowercase().as_str(), "" | "0" | "false" | "no")
}

/// The notice of a test that did not run, or the failure under CI.
///
/// `test` names what did not run, `missing` says what is missing and how to
/// get it.
///
/// # Panics
///
/// Under CI ([`under_ci`]), always.
pub fn not_run(test: &str, missing: &str) {
    if under_ci() {
        panic!("{test} cannot run: {missing} (CI is set, so a test that cannot run fails)");
    }
    let line = format!("SKIPPED {test}: {missing}\n");
    // One write of the whole line, so lines of parallel tests do not interleave.
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
}

/// The URL of the tests' PostgreSQL server, or `None` after [`not_run`]
/// has reported `test` as not run.
pub fn postgres_url(test: &str) -> Option<String> {
    match std::env::var(POSTGRES_URL_VAR) {
        Ok(url) if !url.trim().is_empty() => Some(url),
        _ => {
            not_run(
                test,
                &format!(
                    "needs PostgreSQL: set {POSTGRES_URL_VAR}=postgres://USER@HOST:PORT/DB (.ci/run starts a server)"
                ),
            );
            None
        }
    }
}

/// Whether the executable `path` exists; when it does not, [`not_run`]
/// reports `test` as not run, with `install` saying how to get it.
pub fn program_present(test: &str, path: &std::path::Path, install: &str) -> bool {
    if path.exists() {
        return true;
    }
    not_run(test, &format!("needs {} ({install})", path.display()));
    false
}

/// Whether the program `name` is on `PATH`; when it is not, [`not_run`]
/// reports `test` as not run, with `install` saying how to get it.
pub fn program_on_path(test: &str, name: &str, install: &str) -> bool {
    let found =
        std::env::var_os("PATH").is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join(name).is_file()));
    if !found {
        not_run(test, &format!("needs {name} on PATH ({install})"));
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ci_is_any_value_but_empty_zero_false_or_no() {
        for v in ["true", "1", "yes", "github-actions"] {
            assert!(means_ci(v), "{v}");
        }
        for v in ["", " ", "0", "false", "FALSE", "no"] {
            assert!(!means_ci(v), "{v:?}");
        }
    }

    #[test]
    fn a_present_program_is_present() {
        assert!(program_present("this check", std::path::Path::new("/"), "-"));
        assert!(program_on_path("this check", "sh", "-"));
    }
}
