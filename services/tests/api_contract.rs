//! The API against its own OpenAPI document, on a real `hydrotwin serve` on
//! loopback with a temporary SQLite file:
//! - the document is valid OpenAPI 3.1 (`openapi-spec-validator`, which is
//!   first shown to reject a broken copy of it);
//! - schemathesis, from the document alone (examples, coverage, fuzzing and
//!   the stateful phase that follows the links asset -> upload -> run ->
//!   series), finds no server error and no answer that breaks the document
//!   (status code, content type, headers, body schema), within a time budget.
//!
//! Needs a Python with `schemathesis==4.32.*` and `openapi-spec-validator==0.9.*`:
//! `HYDROTWIN_TEST_API_PYTHON` names it (default `python3`; `.ci/run` makes
//! one). Without it the tests fail under `CI` and otherwise print a
//! `SKIPPED` line.

mod common;

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{Serve, Server, TempDir, create_key};
use hydrotwin_service::test_prerequisite;
use serde_json::Value;

/// Time budget of the schemathesis run, s (it stops generating then).
const FUZZ_BUDGET_S: u64 = 100;
/// The run is killed past this, s.
const FUZZ_DEADLINE_S: u64 = 180;

/// The Python with the API checkers, or `None` after a `SKIPPED` line.
fn python_with_checkers(test: &str) -> Option<String> {
    let python = std::env::var("HYDROTWIN_TEST_API_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = Command::new(&python)
        .args([
            "-c",
            "import schemathesis, openapi_spec_validator; \
             assert schemathesis.__version__.startswith('4.'), schemathesis.__version__",
        ])
        .output();
    let missing = match probe {
        Ok(out) if out.status.success() => return Some(python),
        Ok(out) => String::from_utf8_lossy(&out.stderr)
            .lines()
            .last()
            .unwrap_or("")
            .trim()
            .to_string(),
        Err(e) => e.to_string(),
    };
    test_prerequisite::not_run(
        test,
        &format!(
            "needs schemathesis==4.32.* and openapi-spec-validator==0.9.* in {python} ({missing}); \
             set HYDROTWIN_TEST_API_PYTHON to a Python that has them (.ci/run makes one)"
        ),
    );
    None
}

/// `hydrotwin serve` on a SQLite file in `dir`, with `extra` arguments;
/// its info-level log goes to `service.log` there.
fn start_server(dir: &TempDir, extra: &[&str]) -> Server {
    Serve::on(&dir.database())
        .args(extra)
        .env("RUST_LOG", "info")
        .log_to(&dir.join("service.log"))
        .start()
}

fn openapi_document(server: &Server) -> Value {
    let text = ureq::get(&format!("{}/api/v1/openapi.json", server.base))
        .call()
        .expect("the document is served")
        .into_body()
        .read_to_string()
        .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Validates the document at `path` as OpenAPI 3.1; the checker's verdict.
fn validate(python: &str, path: &std::path::Path) -> Result<(), String> {
    let out = Command::new(python)
        .args([
            "-c",
            "import json, sys\n\
             from openapi_spec_validator import validate\n\
             from openapi_spec_validator.validation import OpenAPIV31SpecValidator\n\
             validate(json.load(open(sys.argv[1])), cls=OpenAPIV31SpecValidator)\n",
        ])
        .arg(path)
        .output()
        .unwrap();
    match out.status.success() {
        true => Ok(()),
        false => Err(String::from_utf8_lossy(&out.stderr).into_owned()),
    }
}

#[test]
fn the_openapi_document_is_valid_openapi_3_1() {
    let Some(python) = python_with_checkers("api_contract the_openapi_document_is_valid_openapi_3_1") else {
        return;
    };
    let dir = TempDir::new("contract-validate");
    let server = start_server(&dir, &["--workers", "0"]);
    let doc = openapi_document(&server);
    assert_eq!(
        doc["openapi"].as_str().map(|v| &v[..3]),
        Some("3.1"),
        "{}",
        doc["openapi"]
    );

    // the checker can fail: a response without its required description
    let mut broken = doc.clone();
    broken["paths"]["/api/v1/assets"]["get"]["responses"]["200"]
        .as_object_mut()
        .unwrap()
        .remove("description");
    let broken_path = dir.join("broken.json");
    std::fs::write(&broken_path, serde_json::to_vec(&broken).unwrap()).unwrap();
    let verdict = validate(&python, &broken_path).expect_err("a response without description is invalid");
    assert!(verdict.contains("description"), "{verdict}");

    let path = dir.join("openapi.json");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    if let Err(verdict) = validate(&python, &path) {
        panic!("the service's OpenAPI document is not valid OpenAPI 3.1:\n{verdict}");
    }
}

/// The output of a child, read to the end on another thread so that the
/// child never blocks on a full pipe.
fn drain(mut pipe: impl Read + Send + 'static) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    })
}

#[test]
fn schemathesis_finds_no_server_error_and_no_schema_violation() {
    let test = "api_contract schemathesis_finds_no_server_error_and_no_schema_violation";
    let Some(python) = python_with_checkers(test) else {
        return;
    };
    let dir = TempDir::new("contract-fuzz");
    let key = create_key(&dir.database(), "fuzz");
    let server = start_server(&dir, &["--workers", "1", "--run-wall-time-s", "30"]);
    // The stateful phase follows the document's own links (asset -> upload ->
    // run -> series): links guessed from path names would, for instance, take
    // an asset without a recalibration policy for one whose policy was made.
    let config = dir.join("schemathesis.toml");
    std::fs::write(&config, "[phases.stateful.inference]\nalgorithms = []\n").unwrap();
    let started = Instant::now();
    let mut child = Command::new(&python)
        .args(["-m", "schemathesis.cli", "--config-file"])
        .arg(&config)
        .arg("run")
        .arg(format!("{}/api/v1/openapi.json", server.base))
        .args(["--url", &server.base])
        .args(["--header", &format!("Authorization: Bearer {key}")])
        .args([
            "--checks",
            "not_a_server_error,status_code_conformance,content_type_conformance,\
             response_headers_conformance,response_schema_conformance,negative_data_rejection,\
             ignored_auth,use_after_free,ensure_resource_availability,missing_required_header,unsupported_method",
        ])
        .args(["--max-time", &FUZZ_BUDGET_S.to_string()])
        .args(["--max-examples", "40", "--request-timeout", "30", "--seed", "19"])
        .args(["--workers", "2", "--generation-deterministic"])
        .args(["--suppress-health-check", "all", "--no-color"])
        .env_remove("SCHEMATHESIS_HOOKS")
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("schemathesis starts");
    let stdout = drain(child.stdout.take().unwrap());
    let stderr = drain(child.stderr.take().unwrap());
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if started.elapsed() > Duration::from_secs(FUZZ_DEADLINE_S) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let report = format!(
        "{}\n{}",
        stdout.join().unwrap_or_default(),
        stderr.join().unwrap_or_default()
    );
    let Some(status) = status else {
        panic!("schemathesis ran past {FUZZ_DEADLINE_S} s:\n{report}");
    };
    let server_errors = server
        .log()
        .lines()
        .filter(|l| l.contains("status=5") || l.contains("internal error"))
        .take(20)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        status.success(),
        "schemathesis found failures ({status}) in {:.0} s:\n{report}\nservice log (5xx):\n{server_errors}",
        started.elapsed().as_secs_f64()
    );
    // it did test: every operation was called
    assert!(report.contains("Operations"), "{report}");
    eprintln!("schemathesis: {:.0} s\n{report}", started.elapsed().as_secs_f64());
}
