//! A service run's recording read back by Rerun's own Python SDK (the
//! dataframe query of docs/recordings.md, `docs/examples/query_recording.py`):
//! its recording id is the run id, its name and properties name the
//! machine, asset, run and duty-cycle start, and its hot-spot stress columns
//! hold the run's stresses.
//!
//! Needs a Python with `rerun-sdk[datafusion]==0.36.*`: `HYDROTWIN_TEST_PYTHON`
//! names it (default `python3`; `.ci/run` makes one). Without it the test
//! fails under `CI` and otherwise prints a `SKIPPED` line.

use std::path::{Path, PathBuf};
use std::process::Command;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{self, RunOptions, RunOutput};
use hydrotwin_service::jobs::{RunIdentity, recording_bytes};
use hydrotwin_service::telemetry::{DutyCycleFile, read_table};
use hydrotwin_service::test_prerequisite;
use serde_json::Value;

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The Python with the Rerun SDK, or `None` after a `SKIPPED` line.
fn python_with_rerun(test: &str) -> Option<String> {
    let python = std::env::var("HYDROTWIN_TEST_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = Command::new(&python)
        .args([
            "-c",
            "import rerun, datafusion; assert rerun.__version__.startswith('0.36.'), rerun.__version__",
        ])
        .output();
    match probe {
        Ok(out) if out.status.success() => Some(python),
        Ok(out) => {
            test_prerequisite::not_run(
                test,
                &format!(
                    "needs rerun-sdk[datafusion]==0.36.* in {python} ({}); set HYDROTWIN_TEST_PYTHON to a Python that has it",
                    String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("").trim()
                ),
            );
            None
        }
        Err(e) => {
            test_prerequisite::not_run(
                test,
                &format!("needs {python} with rerun-sdk[datafusion]==0.36.* ({e})"),
            );
            None
        }
    }
}

/// A service run of cmm-lift over the recorded duty cycle
/// `cmm-lift-duty-1.csv`, its recording written to a scratch file and read
/// by `docs/examples/<script>`: the run and what the script printed.
fn run_example_on_a_service_recording(python: &str, script: &str, test: &str) -> (RunOutput, String) {
    let file = repository().join("tests/data/cmm-lift-duty-1.csv");
    let table = read_table(std::fs::File::open(&file).unwrap(), "recorded").unwrap();
    let duty = DutyCycleFile::from_table(table).unwrap().duty;
    let mut machine = builtin::find("cmm-lift").unwrap().build().unwrap();
    let output = twin::run(&mut machine, Some(&duty), &RunOptions::default(), &mut |_| {}).unwrap();
    let run = RunIdentity {
        run_id: "run-python-1".into(),
        asset_id: "asset-7".into(),
        serial: "SN-1".into(),
        machine: "cmm-lift".into(),
        duty_cycle_start_epoch_s: 1_767_592_800.0,
    };
    let dir = std::env::temp_dir().join(format!("hydrotwin-recording-python-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rrd = dir.join("run.rrd");
    std::fs::write(&rrd, recording_bytes(&run, &machine, &output).unwrap()).unwrap();

    let out = Command::new(python)
        .arg(repository().join("docs/examples").join(script))
        .arg(&rrd)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (output, String::from_utf8(out.stdout).unwrap())
}

#[test]
fn python_reads_the_run_recordings_name_properties_and_stresses() {
    let Some(python) =
        python_with_rerun("recording_python python_reads_the_run_recordings_name_properties_and_stresses")
    else {
        return;
    };
    let (output, stdout) = run_example_on_a_service_recording(&python, "query_recording.py", "query");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let read: Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(read["recording_id"], "run-python-1");
    assert_eq!(
        read["name"],
        "cmm-lift SN-1, duty cycle 2026-01-05T06:00:00Z, run run-python-1"
    );
    assert_eq!(
        read["properties"],
        serde_json::json!({
            "machine": "cmm-lift",
            "asset_id": "asset-7",
            "serial": "SN-1",
            "run_id": "run-python-1",
            "duty_cycle_start": "2026-01-05T06:00:00Z",
        })
    );
    assert!(!output.hot_spots.is_empty());
    for h in &output.hot_spots {
        let column = hydrotwin_service::recording::entity_paths::hot_spot_stress(&h.name);
        let name = column.trim_start_matches("stress/");
        let read = &read["hot_spots"][name];
        assert_eq!(
            read["samples"].as_u64(),
            Some(output.time_s.len() as u64),
            "{name}: {read}"
        );
        let max = h.stress_pa.iter().fold(f64::MIN, |m, s| m.max(*s)) * 1e-6;
        let min = h.stress_pa.iter().fold(f64::MAX, |m, s| m.min(*s)) * 1e-6;
        assert!(
            (read["max_mpa"].as_f64().unwrap() - max).abs() <= 1e-9 * max.abs().max(1.0),
            "{name}: {read} vs {max}"
        );
        assert!(
            (read["min_mpa"].as_f64().unwrap() - min).abs() <= 1e-9 * min.abs().max(1.0),
            "{name}: {read} vs {min}"
        );
    }
}

/// The blueprint a service run's recording carries, read back by Rerun's
/// Python SDK (`docs/examples/read_blueprint.py`): one blueprint with the
/// viewer's automatic views and layout off; the 3D structure on the left
/// at 3/5 of the width; on the right the lift cylinder's two chamber
/// pressures in one plot, every hot-spot stress in one plot, the valve's
/// command over the events log, and a tab per folder of the other series;
/// every series a plot names is in the recording.
#[test]
fn python_reads_the_run_recordings_blueprint() {
    let Some(python) = python_with_rerun("recording_python python_reads_the_run_recordings_blueprint") else {
        return;
    };
    let (output, stdout) = run_example_on_a_service_recording(&python, "read_blueprint.py", "blueprint");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let read: Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(read["blueprints"], 1, "{read}");
    assert_eq!(read["auto_views"], false, "{read}");
    assert_eq!(read["auto_layout"], false, "{read}");
    let root = &read["layout"];
    assert_eq!(root["container"], "horizontal", "{root}");
    assert_eq!(root["column_shares"], serde_json::json!([3.0, 2.0]), "{root}");
    let structure = &root["contents"][0];
    assert_eq!(structure["view"], "3D", "{structure}");
    assert_eq!(structure["name"], "Structure");
    assert_eq!(structure["origin"], "/structure");

    let column = &root["contents"][1];
    assert_eq!(column["container"], "vertical", "{column}");
    let parts = column["contents"].as_array().unwrap();
    let names: Vec<&str> = parts.iter().map(|p| p["name"].as_str().unwrap_or("")).collect();
    assert_eq!(
        names,
        [
            "lift-cylinder chamber pressures",
            "Hot-spot stress",
            "Valves and events",
            "Other series"
        ],
        "{column}"
    );
    assert_eq!(parts[0]["view"], "TimeSeries");
    assert_eq!(
        parts[0]["contents"],
        serde_json::json!(["/pressures/p_chamber-a_bar", "/pressures/p_chamber-b_bar"])
    );
    assert_eq!(parts[1]["view"], "TimeSeries");
    assert_eq!(parts[1]["contents"], serde_json::json!(["/stress/**"]));
    let valves = &parts[2];
    assert_eq!(valves["container"], "vertical", "{valves}");
    assert_eq!(valves["contents"][0]["view"], "TimeSeries", "{valves}");
    assert_eq!(valves["contents"][0]["name"], "Valve commands");
    assert_eq!(
        valves["contents"][0]["contents"],
        serde_json::json!(["/signals/valve_spool_frac"])
    );
    assert_eq!(valves["contents"][1]["view"], "TextLog", "{valves}");
    assert_eq!(valves["contents"][1]["origin"], "/events");
    let tabs = &parts[3];
    assert_eq!(tabs["container"], "tabs", "{tabs}");
    let tab_names: Vec<&str> = tabs["contents"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    for folder in ["pressures", "flows", "strokes", "stress", "signals"] {
        assert!(tab_names.contains(&folder), "{folder} in {tab_names:?}");
    }

    let entities: Vec<&str> = read["recording_entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap())
        .collect();
    let named = [&parts[0]["contents"], &valves["contents"][0]["contents"]];
    for path in named.iter().flat_map(|c| c.as_array().unwrap()) {
        let path = path.as_str().unwrap().trim_start_matches('/');
        assert!(entities.contains(&path), "{path} not in the recording: {entities:?}");
    }
    for h in &output.hot_spots {
        let path = hydrotwin_service::recording::entity_paths::hot_spot_stress(&h.name);
        assert!(entities.contains(&path.as_str()), "{path}");
    }
}
