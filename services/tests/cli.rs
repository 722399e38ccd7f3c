//! The `hydrotwin` binary run as a user runs it.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn hydrotwin(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hydrotwin"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut input = child.stdin.take().expect("stdin");
    if let Some(text) = stdin {
        input.write_all(text.as_bytes()).expect("write stdin");
    }
    drop(input);
    child.wait_with_output().expect("the binary finishes")
}

/// A file in a per-test temporary directory.
/// A fresh scratch directory for one test.
fn test_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hydrotwin-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn file(test: &str, name: &str, contents: &str) -> PathBuf {
    let path = test_dir(test).join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn json(output: &Output) -> Value {
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("JSON on stdout")
}

/// The one stderr line of a failed run.
fn error_line(output: &Output) -> String {
    assert!(!output.status.success(), "expected failure");
    let stderr = String::from_utf8(output.stderr.clone()).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one error line, got: {stderr}");
    lines[0].to_string()
}

const ASTM: &str = "time_s,stress_mpa\n0,-2\n1,1\n2,-3\n3,5\n4,-1\n5,3\n6,-4\n7,4\n8,-2\n";

/// ASTM E1049-85 Fig. 6 through the CLI: cycles in counting order with the
/// 0-based sample indices, the same for every chunk size.
#[test]
fn rainflow_astm_example_any_chunk_size() {
    let input = file("astm", "astm.csv", ASTM);
    let path = input.to_str().unwrap();
    let expected = [
        (3.0, -0.5, 0.5, 0, 1),
        (4.0, -1.0, 0.5, 1, 2),
        (4.0, 1.0, 1.0, 4, 5),
        (8.0, 1.0, 0.5, 2, 3),
        (9.0, 0.5, 0.5, 3, 6),
        (8.0, 0.0, 0.5, 6, 7),
        (6.0, 1.0, 0.5, 7, 8),
    ];
    let whole = hydrotwin(&["rainflow", "--input", path], None);
    let out = json(&whole);
    let cycles: Vec<(f64, f64, f64, u64, u64)> = out["cycles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["range"].as_f64().unwrap(),
                c["mean"].as_f64().unwrap(),
                c["count"].as_f64().unwrap(),
                c["start"].as_u64().unwrap(),
                c["end"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(cycles, expected);
    let residue: Vec<(f64, u64)> = out["residue"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["value"].as_f64().unwrap(), r["index"].as_u64().unwrap()))
        .collect();
    assert_eq!(residue, vec![(5.0, 3), (-4.0, 6), (4.0, 7), (-2.0, 8)]);
    for chunk in ["1", "2", "5"] {
        let chunked = hydrotwin(&["rainflow", "--input", path, "--chunk-size", chunk], None);
        assert_eq!(chunked.stdout, whole.stdout, "chunk size {chunk}");
    }
}

/// A bare column on stdin in Pa: ranges come out in MPa.
#[test]
fn rainflow_bare_column_from_stdin_in_pa() {
    let out = json(&hydrotwin(
        &["rainflow", "--input", "-", "--unit", "Pa"],
        Some("0\n50e6\n-30e6\n"),
    ));
    let ranges: Vec<f64> = out["cycles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["range"].as_f64().unwrap())
        .collect();
    assert_eq!(ranges, vec![50.0, 80.0]);
}

/// Palmgren-Miner at constant amplitude through the CLI: 500 cycles of
/// 120 MPa on EN 1993-1-9 category 90, N = 2e6 (90/120)^3, D = 500 / N
/// (relative 1e-12); with gamma_Mf = 1.35, D scales by 1.35^3.
#[test]
fn damage_constant_amplitude_is_n_over_n() {
    let mut csv = String::from("stress_mpa\n");
    for i in 0..=1000 {
        csv.push_str(if i % 2 == 0 { "0\n" } else { "120\n" });
    }
    let input = file("miner", "ca.csv", &csv);
    let path = input.to_str().unwrap();
    let out = json(&hydrotwin(&["damage", "--input", path, "--curve", "en1993:90"], None));
    let n = 2e6 * (90.0f64 / 120.0).powi(3);
    let d = out["damage"].as_f64().unwrap();
    assert!((d / (500.0 / n) - 1.0).abs() < 1e-12, "{d}");
    assert_eq!(out["cycles"].as_f64().unwrap(), 500.0);
    let closed = out["damage_closed"].as_f64().unwrap();
    let residue = out["damage_residue"].as_f64().unwrap();
    assert!((closed + residue - d).abs() < 1e-15);
    assert!((out["equivalent_range"].as_f64().unwrap() - 120.0 * (500.0f64 / 2e6).powf(1.0 / 3.0)).abs() < 1e-9);
    let factored = json(&hydrotwin(
        &["damage", "--input", path, "--curve", "en1993:90", "--gamma-mf", "1.35"],
        None,
    ));
    assert!((factored["damage"].as_f64().unwrap() / d - 1.35f64.powi(3)).abs() < 1e-9);
}

/// Mean life and band through the CLI, by hand: 500 cycles of 120 MPa on
/// EN 1993-1-9 category 90 (all on the m = 3 line): with
/// --stress-uncertainty 0.05, sd(ln D) = 3 x 0.05 = 0.15 and the 95 % band
/// is D exp(+-1.959964 x 0.15); the mean curve (k = 2, s = 0.20) carries
/// D / 10^0.4; with 10 operating hours and D per 10 h the remaining hours
/// are (1 - D) / (D / 10), and (1 - D e^0.294) / (D e^0.294 / 10) at the short end.
#[test]
fn damage_band_and_mean_life() {
    let mut csv = String::from("stress_mpa\n");
    for i in 0..=1000 {
        csv.push_str(if i % 2 == 0 { "0\n" } else { "120\n" });
    }
    let input = file("band", "ca.csv", &csv);
    let path = input.to_str().unwrap();
    let args = [
        "damage",
        "--input",
        path,
        "--curve",
        "en1993:90",
        "--stress-uncertainty",
        "0.05",
        "--operating-hours",
        "10",
        "--today",
        "2026-12-13",
    ];
    let out = json(&hydrotwin(&args, None));
    let d = 500.0 / (2e6 * (90.0f64 / 120.0).powi(3));
    let band = &out["band"];
    assert!((band["damage_slope"].as_f64().unwrap() - 3.0).abs() < 1e-9, "{band}");
    assert!((band["sd_ln_damage"].as_f64().unwrap() - 0.15).abs() < 1e-9);
    let up = (1.959_964f64 * 0.15).exp();
    assert!((band["damage_high"].as_f64().unwrap() / (d * up) - 1.0).abs() < 1e-9);
    assert!((band["damage_low"].as_f64().unwrap() / (d / up) - 1.0).abs() < 1e-9);
    let short = (1.0 - d * up) / (d * up / 10.0);
    assert!((band["remaining_hours_low"].as_f64().unwrap() / short - 1.0).abs() < 1e-9);
    let mean = &out["mean"];
    assert!((mean["life_factor"].as_f64().unwrap() - 10f64.powf(0.4)).abs() < 1e-12);
    assert!((mean["damage"].as_f64().unwrap() / (d / 10f64.powf(0.4)) - 1.0).abs() < 1e-9);
    assert!(mean["source"].as_str().unwrap().starts_with("EN 1993-1-9 7.1(2)"));
    // EN 13001-3-1: 500 cycles of the largest range: k_m = 1, s_m = 500 / 2e6 = 2.5e-4, class S02
    let history = &out["stress_history"];
    assert!(
        (history["spectrum_factor"].as_f64().unwrap() - 1.0).abs() < 1e-12,
        "{history}"
    );
    assert!((history["parameter"].as_f64().unwrap() - 2.5e-4).abs() < 1e-15);
    assert_eq!(history["class"], "S02");
    let bad = hydrotwin(
        &[
            "damage",
            "--input",
            path,
            "--curve",
            "en1993:90",
            "--stress-uncertainty=-1",
        ],
        None,
    );
    assert!(error_line(&bad).contains("--stress-uncertainty must be finite and >= 0"));
}

/// A user curve from JSON equal to EN 1993-1-9 category 90 gives the same
/// damage; remaining life from the operating hours.
#[test]
fn damage_with_user_curve_and_remaining_life() {
    let input = file("user", "s.csv", "stress_mpa\n0\n200\n0\n150\n0\n");
    let curve = file(
        "user",
        "curve.json",
        r#"{"name":"lug","reference_range":90,"reference_cycles":2e6,"slopes":[3,5],"knee_cycles":[5e6],"cutoff_cycles":1e8}"#,
    );
    let path = input.to_str().unwrap();
    let en = json(&hydrotwin(&["damage", "--input", path, "--curve", "en1993:90"], None));
    let user = json(&hydrotwin(
        &[
            "damage",
            "--input",
            path,
            "--curve",
            curve.to_str().unwrap(),
            "--operating-hours",
            "2",
            "--today",
            "2026-01-01",
            "--hours-per-day",
            "24",
        ],
        None,
    ));
    let d = en["damage"].as_f64().unwrap();
    assert!((user["damage"].as_f64().unwrap() / d - 1.0).abs() < 1e-12);
    let life = &user["remaining_life"];
    let hours = (1.0 - d) / (d / 2.0);
    assert!((life["remaining_hours"].as_f64().unwrap() / hours - 1.0).abs() < 1e-12);
    let end = life["end_of_life"].as_str().unwrap();
    let days = (hours / 24.0).ceil() as i64 - 1;
    let expected = chrono_free_date(2026, 1, 1, days);
    assert_eq!(end, expected);
}

/// 2026-01-01 plus `days` as `YYYY-MM-DD`, counted by months (the test's own
/// calendar, independent of the one in the crate).
fn chrono_free_date(mut year: i64, mut month: u32, mut day: i64, days: i64) -> String {
    day += days;
    loop {
        let leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
        let length = [31, if leap { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31][month as usize - 1];
        if day <= length {
            return format!("{year:04}-{month:02}-{day:02}");
        }
        day -= length;
        month += 1;
        if month > 12 {
            month = 1;
            year += 1;
        }
    }
}

/// Bad input: non-zero exit and one line naming line and column.
#[test]
fn errors_name_line_and_column() {
    let bad = file("errors", "bad.csv", "time_s,stress_mpa\n0,1\n1,2\n2,abc\n");
    let out = hydrotwin(&["rainflow", "--input", bad.to_str().unwrap()], None);
    let line = error_line(&out);
    assert!(
        line.contains("line 4") && line.contains("\"stress_mpa\"") && line.contains("abc"),
        "{line}"
    );

    let nan = file("errors", "nan.csv", "time_s,stress_mpa\n0,1\n1,NaN\n");
    let line = error_line(&hydrotwin(
        &["damage", "--input", nan.to_str().unwrap(), "--curve", "dnv:D"],
        None,
    ));
    assert!(line.contains("line 3") && line.contains("\"stress_mpa\""), "{line}");

    let ok = file("errors", "ok.csv", ASTM);
    let line = error_line(&hydrotwin(
        &["rainflow", "--input", ok.to_str().unwrap(), "--column", "sigma_mpa"],
        None,
    ));
    assert!(
        line.contains("line 1") && line.contains("\"sigma_mpa\"") && line.contains("stress_mpa"),
        "{line}"
    );

    let empty = file("errors", "empty.csv", "");
    let line = error_line(&hydrotwin(&["rainflow", "--input", empty.to_str().unwrap()], None));
    assert!(line.contains("line 1") && line.contains("empty"), "{line}");

    let header_only = file("errors", "header.csv", "time_s,stress_mpa\n");
    let line = error_line(&hydrotwin(
        &["rainflow", "--input", header_only.to_str().unwrap()],
        None,
    ));
    assert!(line.contains("line 2") && line.contains("empty"), "{line}");

    let line = error_line(&hydrotwin(
        &["damage", "--input", ok.to_str().unwrap(), "--curve", "en1993:91"],
        None,
    ));
    assert!(
        line.contains("--curve en1993:91") && line.contains("unknown S-N curve"),
        "{line}"
    );

    let line = error_line(&hydrotwin(
        &[
            "damage",
            "--input",
            ok.to_str().unwrap(),
            "--curve",
            "iiw:FAT90",
            "--mean-stress",
            "goodman",
        ],
        None,
    ));
    assert!(line.contains("--ultimate"), "{line}");

    let state = file("errors", "state.json", r#"{"curve":"dnv:D"}"#);
    let line = error_line(&hydrotwin(
        &[
            "damage",
            "--input",
            ok.to_str().unwrap(),
            "--curve",
            "dnv:D",
            "--state",
            state.to_str().unwrap(),
        ],
        None,
    ));
    assert!(line.contains("state.json") && line.contains("line 1 column"), "{line}");

    let line = error_line(&hydrotwin(&["rainflow", "--input", "/nonexistent/x.csv"], None));
    assert!(line.contains("/nonexistent/x.csv"), "{line}");
}

/// A life counted in two duty cycles with `--state` reports exactly the
/// damage of the whole history counted at once; sample indices continue.
#[test]
fn damage_resumes_from_state_file() {
    let mut first = String::from("stress_mpa\n");
    let mut second = String::from("stress_mpa\n");
    let mut whole = String::from("stress_mpa\n");
    for i in 0..400 {
        let s = 90.0 * (f64::from(i) * 0.7).sin() + 30.0 * (f64::from(i) * 0.05).cos();
        let line = format!("{s}\n");
        whole.push_str(&line);
        if i < 170 {
            first.push_str(&line)
        } else {
            second.push_str(&line)
        }
    }
    let whole_path = file("state", "whole.csv", &whole);
    let first_path = file("state", "first.csv", &first);
    let second_path = file("state", "second.csv", &second);
    let state = std::env::temp_dir().join(format!("hydrotwin-cli-{}-state/life.json", std::process::id()));
    let _ = std::fs::remove_file(&state);
    let run = |input: &PathBuf, state: Option<&PathBuf>| {
        let mut args = vec!["damage", "--input", input.to_str().unwrap(), "--curve", "dnv:F"];
        if let Some(s) = state {
            args.extend(["--state", s.to_str().unwrap()]);
        }
        json(&hydrotwin(&args, None))
    };
    let expected = run(&whole_path, None);
    run(&first_path, Some(&state));
    let resumed = run(&second_path, Some(&state));
    for key in ["damage", "damage_closed", "damage_residue", "cycles"] {
        assert_eq!(resumed[key], expected[key], "{key}");
    }
    assert_eq!(resumed["samples_total"].as_u64(), Some(400));
}

/// `simulate` runs the built-in seed 000 Figure 17 circuit: with the valve
/// closed the system pressure is the relief setting (150 bar, Table 1); once
/// the valve opens the A chamber fills and the B chamber drains to the tank.
#[test]
fn simulate_fig17_circuit_writes_outputs_and_a_summary() {
    let out = file("simulate", "out.csv", "");
    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "fig17-circuit",
            "--t-end",
            "1.0",
            "--out",
            out.to_str().unwrap(),
            "--outputs",
            "p_V1_bar,p_chamber-a_bar,p_chamber-b_bar",
        ],
        None,
    );
    let summary = json(&o);
    assert_eq!(summary["simulated_time_s"], 1.0);
    for key in [
        "steps",
        "rejected_steps",
        "newton_iterations",
        "factorizations",
        "wall_time_s",
        "real_time_factor",
    ] {
        assert!(summary[key].is_number(), "summary lacks {key}: {summary}");
    }
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time_s,p_V1_bar,p_chamber-a_bar,p_chamber-b_bar"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 101, "10 ms rows over 1 s");
    assert!(
        (rows[0][1] - 150.0).abs() < 0.3,
        "system pressure at start {}",
        rows[0][1]
    );
    let last = rows.last().unwrap();
    assert_eq!(last[0], 1.0);
    assert!(last[2] > 100.0 && last[3] < 5.0, "A {} bar, B {} bar", last[2], last[3]);
}

/// Telemetry drives the input its channel names (`spool_main_pct`, percent
/// converted to a fraction): a valve held shut keeps both chambers at their
/// leakage balance.
#[test]
fn simulate_with_telemetry_drives_the_named_input() {
    let input = file("telemetry", "cycle.csv", "time_s,spool_main_pct\n0,0\n0.5,0\n");
    let out = file("telemetry", "out.csv", "");
    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "fig17-circuit",
            "--input",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--outputs",
            "p_chamber-a_bar,p_chamber-b_bar",
        ],
        None,
    );
    assert_eq!(json(&o)["simulated_time_s"], 0.5);
    let csv = std::fs::read_to_string(&out).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        (last[1] - last[2]).abs() < 1.0,
        "closed valve: A {} bar, B {} bar",
        last[1],
        last[2]
    );
}

#[test]
fn simulate_errors_name_the_column_or_output() {
    let out = file("simulate-errors", "out.csv", "");
    let out = out.to_str().unwrap();
    let stray = file("simulate-errors", "stray.csv", "time_s,p_boom_bar\n0,1\n1,2\n");
    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "fig17-circuit",
            "--input",
            stray.to_str().unwrap(),
            "--out",
            out,
        ],
        None,
    );
    let err = error_line(&o);
    assert!(err.contains("line 1, column 2") && err.contains("p_boom_bar"), "{err}");

    let backwards = file(
        "simulate-errors",
        "back.csv",
        "time_s,spool_main_pct\n0,0\n0.2,10\n0.1,10\n",
    );
    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "fig17-circuit",
            "--input",
            backwards.to_str().unwrap(),
            "--out",
            out,
        ],
        None,
    );
    let err = error_line(&o);
    assert!(err.contains("line 4") && err.contains("does not increase"), "{err}");

    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "fig17-circuit",
            "--out",
            out,
            "--outputs",
            "p_nowhere_bar",
        ],
        None,
    );
    assert!(error_line(&o).contains("no output p_nowhere_bar"));

    let o = hydrotwin(&["simulate", "--machine", "no-such-machine", "--out", out], None);
    assert!(error_line(&o).contains("not a built-in machine (fig17-circuit"));
}

/// `statics` and `modes` on the Figure 17 circuit: the equilibrium pressure is
/// the relief setting; the modes come lowest first and include the valve
/// spool's own response (48 Hz, damping 0.8 as its file gives them).
#[test]
fn statics_and_modes_print_json() {
    let s = json(&hydrotwin(&["statics", "--machine", "fig17-circuit"], None));
    let p = s["pressures_bar"]["V1"].as_f64().unwrap();
    assert!((p - 150.0).abs() < 0.3, "{p}");
    let m = json(&hydrotwin(
        &["modes", "--machine", "fig17-circuit", "--count", "20"],
        None,
    ));
    let modes = m["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 20);
    let f: Vec<f64> = modes.iter().map(|x| x["frequency_hz"].as_f64().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!(
        modes
            .iter()
            .any(|x| (x["frequency_hz"].as_f64().unwrap() - 47.75).abs() < 1.0
                && (x["damping_ratio"].as_f64().unwrap() - 0.8).abs() < 0.02),
        "{modes:?}"
    );
}

/// `modes` of cmm-lift: its eigenvalue 0 is printed as kind `neutral` with
/// no damping ratio and the unknowns it moves, nothing is `growing`, no
/// damping ratio is negative, and the output says what the kinds mean.
#[test]
fn modes_name_the_neutral_mode_and_print_no_negative_damping() {
    for machine in ["cmm-lift", "fig17-circuit"] {
        let m = json(&hydrotwin(&["modes", "--machine", machine, "--count", "12"], None));
        let modes = m["modes"].as_array().unwrap();
        for mode in modes {
            assert_ne!(mode["kind"], "growing", "{machine}: {mode}");
            if mode["kind"] == "neutral" {
                assert!(mode["damping_ratio"].is_null(), "{mode}");
                assert!(!mode["carried_by"].as_array().unwrap().is_empty(), "{mode}");
            } else {
                let zeta = mode["damping_ratio"].as_f64().unwrap();
                assert!((0.0..=1.0).contains(&zeta), "{machine}: {mode}");
            }
        }
        assert!(m["note"].as_str().unwrap().contains("neutral"), "{m}");
    }
    let m = json(&hydrotwin(&["modes", "--machine", "cmm-lift", "--count", "3"], None));
    assert_eq!(m["modes"][0]["kind"], "neutral", "{m}");
}

#[test]
fn machines_lists_and_shows_builtins() {
    let o = hydrotwin(&["machines"], None);
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("fig17-circuit"));
    let o = hydrotwin(&["machine", "show", "fig17-circuit"], None);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("name = \"fig17-circuit\""));
    let o = hydrotwin(&["machine", "schema"], None);
    let schema: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(schema["properties"]["hydraulics"].is_object(), "{schema}");
}

/// `statics` and `modes` on the example cantilever file
/// (docs/examples/cantilever.toml): tip deflection P L^3 / (3 E I) = 6.47 mm
/// and first bending frequencies 17.35 / 26.17 Hz (Euler-Bernoulli,
/// beta L = 1.8751), each within 1 % (8 Reissner beams, shear flexible).
#[test]
fn statics_and_modes_of_the_example_cantilever() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/examples/cantilever.toml");
    let s = json(&hydrotwin(&["statics", "--machine", path], None));
    let tip = s["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["id"] == "tip")
        .unwrap();
    let uy = tip["displacement_m"][1].as_f64().unwrap();
    assert!((uy / -6.4705e-3 - 1.0).abs() < 0.01, "tip {uy} m");
    let beam = s["elements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "beam-1")
        .unwrap();
    // axis 2 along global z, so bending in the x-y plane is about axis 2
    let m2 = beam["outputs"]["M2"]["value"].as_f64().unwrap().abs();
    // bending moment at the middle of the first element: P (L - L/16)
    assert!((m2 / (1000.0 * (2.0 - 0.125)) - 1.0).abs() < 0.01, "M2 {m2}");
    let m = json(&hydrotwin(&["modes", "--machine", path, "--count", "2"], None));
    let f: Vec<f64> = m["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(
        (f[0] / 17.3507 - 1.0).abs() < 0.01 && (f[1] / 26.1724 - 1.0).abs() < 0.01,
        "{f:?}"
    );
}

/// The built-in names, from `hydrotwin machines`.
fn builtin_names() -> Vec<String> {
    let o = hydrotwin(&["machines"], None);
    assert!(o.status.success());
    String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

/// `machine show NAME` prints every built-in's file byte for byte; the
/// printed cmm-lift, saved as a file, loads and gives the same static
/// equilibrium as the built-in (identical JSON); an unknown name lists the
/// built-ins.
#[test]
fn machine_show_is_verbatim_and_round_trips_through_the_loader() {
    let names = builtin_names();
    assert!(names.len() >= 4 && names.iter().any(|n| n == "cmm-lift"), "{names:?}");
    for name in &names {
        let o = hydrotwin(&["machine", "show", name], None);
        assert!(o.status.success(), "{name}");
        let text = hydrotwin_core::machine::builtin::find(name).unwrap().text;
        assert_eq!(String::from_utf8(o.stdout).unwrap(), text, "{name}");
    }
    let shown = hydrotwin(&["machine", "show", "cmm-lift"], None);
    let path = file("show", "my-lift.toml", std::str::from_utf8(&shown.stdout).unwrap());
    let from_file = json(&hydrotwin(&["statics", "--machine", path.to_str().unwrap()], None));
    let built_in = json(&hydrotwin(&["statics", "--machine", "cmm-lift"], None));
    assert_eq!(from_file, built_in);

    let e = error_line(&hydrotwin(&["machine", "show", "no-such"], None));
    assert!(e.contains("no built-in machine no-such"), "{e}");
    for name in &names {
        assert!(e.contains(name.as_str()), "{e}");
    }
}

/// A file that extends a file beside it, which extends the built-in
/// cmm-lift, loads as cmm-lift itself (the same static equilibrium, as
/// JSON); files that extend each other are refused naming each file.
#[test]
fn machine_files_extend_files_relative_to_them() {
    let dir = test_dir("extends");
    std::fs::create_dir_all(dir.join("fleet")).unwrap();
    std::fs::create_dir_all(dir.join("site")).unwrap();
    std::fs::write(dir.join("fleet/lift.toml"), "extends = \"cmm-lift\"\n").unwrap();
    let asset = dir.join("site/asset.toml");
    std::fs::write(&asset, "extends = \"../fleet/lift.toml\"\n").unwrap();
    let from_files = json(&hydrotwin(&["statics", "--machine", asset.to_str().unwrap()], None));
    let built_in = json(&hydrotwin(&["statics", "--machine", "cmm-lift"], None));
    assert_eq!(from_files, built_in);

    std::fs::write(dir.join("fleet/lift.toml"), "extends = \"../site/asset.toml\"\n").unwrap();
    let e = error_line(&hydrotwin(&["statics", "--machine", asset.to_str().unwrap()], None));
    assert!(e.contains("extends runs in a circle"), "{e}");
    assert!(
        e.contains("site/asset.toml -> ") && e.contains("fleet/lift.toml -> "),
        "{e}"
    );
}

/// `simulate --rrd` writes a Rerun recording next to the CSV: a valid RRD
/// stream (read back with Rerun's decoder) with the beams, the cylinder,
/// the nodes, the chamber pressures, the hot-spot stresses and the valve
/// events, and one frame per CSV row; stderr (not a terminal) stays empty,
/// so no progress is drawn.
#[test]
fn simulate_rrd_writes_a_rerun_recording_of_the_run() {
    let dir = test_dir("rrd");
    let out = dir.join("run.csv");
    let rrd = dir.join("run.rrd");
    let o = hydrotwin(
        &[
            "simulate",
            "--machine",
            "cmm-lift",
            "--t-end",
            "0.2",
            "--out",
            out.to_str().unwrap(),
            "--rrd",
            rrd.to_str().unwrap(),
        ],
        None,
    );
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = json(&o);
    assert_eq!(summary["rrd"].as_str(), rrd.to_str());
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert_eq!(summary["rows"].as_u64(), Some(rows as u64));
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(hydrotwin_service::recording::has_rrd_magic(&bytes));
    let recording = hydrotwin_service::recording::read_summary(&bytes).unwrap();
    let paths: Vec<&str> = recording.entities.keys().map(String::as_str).collect();
    for path in [
        "structure/beams",
        "structure/cylinders",
        "structure/nodes",
        "stress/lift-lug-weld_mpa",
        "events",
    ] {
        assert!(paths.contains(&path), "{path} missing from {paths:?}");
    }
    assert!(
        paths.iter().any(|p| p.starts_with("pressures/") && p.ends_with("_bar")),
        "{paths:?}"
    );
    assert!(paths.iter().any(|p| p.starts_with("flows/")), "{paths:?}");
    assert!(paths.iter().any(|p| p.starts_with("strokes/")), "{paths:?}");
    for path in ["structure/beams", "structure/cylinders", "stress/lift-lug-weld_mpa"] {
        assert_eq!(recording.entities[path].times_s.len(), rows, "{path}");
    }
}

/// The worn cmm-lift's check cycle (tests/data/README.md): the file it
/// calibrates against here.
fn worn_check_csv() -> String {
    format!("{}/../tests/data/cmm-lift-worn-check.csv", env!("CARGO_MANIFEST_DIR"))
}

/// `calibrate` of every parameter the cmm-lift lists, on telemetry of a
/// worn cmm-lift (truth: bulk modulus 733 MPa, p_A sensor +3 bar, recipe
/// tests/field/cmm-lift-worn-check.toml) finds both within 1 % and 0.3 bar
/// (the calibration validation, core/tests/field_calibration_validation.rs,
/// finds them within 0.1 % and 0.03 bar on its training cycle) and writes a
/// machine file that loads and carries the estimates.
#[test]
fn calibrate_writes_a_machine_file_that_loads() {
    let out = test_dir("calibrate").join("calibrated.toml");
    let run = hydrotwin(
        &[
            "calibrate",
            "--machine",
            "cmm-lift",
            "--input",
            &worn_check_csv(),
            "--out",
            out.to_str().unwrap(),
            "--format",
            "json",
        ],
        None,
    );
    let report = json(&run);
    let estimate = |path: &str| {
        report["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["path"] == path)
            .unwrap_or_else(|| panic!("{path} in {report}"))["estimate"]
            .as_f64()
            .unwrap()
    };
    let b = estimate("fluid.bulk_modulus_mpa");
    assert!((b / 733.0 - 1.0).abs() < 0.01, "bulk modulus {b}");
    let offset = estimate("sensors.p-lift-a.offset");
    assert!((offset - 3.0).abs() < 0.3, "offset {offset}");
    let rms_after = report["channels"][0]["rms_after"].as_f64().unwrap();
    let rms_before = report["channels"][0]["rms_before"].as_f64().unwrap();
    assert!(rms_after < rms_before, "{rms_after} vs {rms_before}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("bulk_modulus_mpa = 733") || text.contains("bulk_modulus_mpa = 7"),
        "{text}"
    );
    let loaded = hydrotwin(&["statics", "--machine", out.to_str().unwrap()], None);
    json(&loaded);
}

/// Bad calibration input: an unknown path, bounds that exclude the prior or
/// the start, a parameter no recorded channel observes, an iteration cap that stops the
/// fit: an error naming the parameter (a file's faults one per line), and
/// no file written.
#[test]
fn calibrate_errors_name_the_parameter_and_write_nothing() {
    let shown = hydrotwin(&["machine", "show", "cmm-lift"], None);
    assert!(shown.status.success());
    let base = String::from_utf8(shown.stdout).unwrap();
    let with = |extra: &str| format!("{base}\n{extra}\n");
    let cases = [
        (
            with(
                "[[calibration.parameters]]\npath = \"cylinders.lift-cylinder.friction.magic_n\"\nmin = 0.0\nmax = 1.0",
            ),
            vec![],
            "magic_n",
        ),
        (
            with(
                "[[calibration.parameters]]\npath = \"hydraulics.components.line-1.loss_factor\"\nmin = 0.5\nmax = 2.0\nprior = { mean = 3.0, sd = 0.5 }",
            ),
            vec![],
            "exclude the prior mean 3",
        ),
        (
            with(
                "[[calibration.parameters]]\npath = \"hydraulics.components.line-1.loss_factor\"\nmin = 0.5\nmax = 2.0\nstart = 5.0",
            ),
            vec![],
            "the start 5 lies outside the bounds [0.5, 2]",
        ),
        (
            with("[[calibration.parameters]]\npath = \"sensors.x-lift.offset\"\nmin = -5.0\nmax = 5.0"),
            vec!["--parameters", "sensors.x-lift.offset"],
            "no recorded channel observes parameter sensors.x-lift.offset",
        ),
        (
            base.clone(),
            vec!["--parameters", "sensors.x-lift.gain"],
            "sensors.x-lift.gain is not listed",
        ),
        (base.clone(), vec!["--max-iterations", "1"], "did not converge"),
    ];
    // the stroke channel left out, so no channel observes the stroke sensor's offset
    let csv = std::fs::read_to_string(worn_check_csv()).unwrap();
    let short: String = csv
        .lines()
        .take(1201)
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let input = file("calibrate-errors", "short.csv", &short);
    for (k, (machine, extra, expected)) in cases.iter().enumerate() {
        let m = file("calibrate-errors", &format!("machine-{k}.toml"), machine);
        let out = test_dir("calibrate-errors").join(format!("out-{k}.toml"));
        let mut args = vec![
            "calibrate",
            "--machine",
            m.to_str().unwrap(),
            "--input",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra.iter().copied());
        let run = hydrotwin(&args, None);
        assert!(!run.status.success(), "case {k} succeeded");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(expected), "case {k}: {stderr}");
        assert!(!out.exists(), "case {k} wrote {}", out.display());
    }
}

/// A slender steel cantilever (solid 20 mm circle, along x from the
/// clamped node n0, no load) written as a machine file.
fn slender_cantilever_file(elements: usize, length_m: f64) -> String {
    let mut text = String::from(
        "name = \"slender-rod\"\n\
         [[structure.materials]]\nid = \"steel\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850.0\n\
         [[structure.sections]]\nid = \"rod\"\nmaterial = \"steel\"\ngeometry = { shape = \"solid_circle\", diameter_mm = 20.0 }\n\
         [[structure.supports]]\nnode = \"n0\"\n",
    );
    for i in 0..=elements {
        let x = length_m * i as f64 / elements as f64;
        text += &format!("[[structure.nodes]]\nid = \"n{i}\"\nposition_m = [{x}, 0.0, 0.0]\n");
    }
    for i in 0..elements {
        text += &format!(
            "[[structure.elements]]\ntype = \"beam\"\nid = \"beam-{i}\"\nnodes = [\"n{i}\", \"n{}\"]\nsection = \"rod\"\naxis2 = [0.0, 1.0, 0.0]\n",
            i + 1
        );
    }
    text
}

/// `modes` of an unloaded slender cantilever with a circular section: the
/// symmetric solver is used, the damping ratios are exactly 0, the damped
/// frequencies equal the undamped ones, the bending pairs are equal to
/// 1e-9 relative, f2/f1 is Euler-Bernoulli's 6.2669 within 40 elements'
/// discretisation error (0.5 %), every printed mode has a shape per node
/// and unknown (six unknowns at the tip, the clamped root left out, largest
/// translation component at its 1 mm scale for a bending mode), and `--rrd`
/// writes a Rerun recording with one cycle per mode.
#[test]
fn modes_of_a_slender_cantilever_print_shapes_and_write_a_recording() {
    let path = file("modes-shapes", "rod.toml", &slender_cantilever_file(40, 2.0));
    let rrd = test_dir("modes-shapes").join("modes.rrd");
    let m = json(&hydrotwin(
        &[
            "modes",
            "--machine",
            path.to_str().unwrap(),
            "--count",
            "4",
            "--rrd",
            rrd.to_str().unwrap(),
        ],
        None,
    ));
    assert_eq!(m["method"], "symmetric", "{m}");
    let modes = m["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    let f: Vec<f64> = modes.iter().map(|x| x["frequency_hz"].as_f64().unwrap()).collect();
    for mode in modes {
        assert_eq!(mode["damping_ratio"].as_f64(), Some(0.0), "{mode}");
        assert_eq!(mode["damped_frequency_hz"], mode["frequency_hz"]);
        let shape = mode["shape"].as_object().unwrap();
        assert!(!shape.contains_key("n0"), "clamped root printed");
        assert_eq!(shape["n40"].as_object().unwrap().len(), 6, "{}", shape["n40"]);
        assert!(mode.get("shape_imag").is_none());
    }
    assert!((f[1] / f[0] - 1.0).abs() < 1e-9, "{f:?}");
    assert!((f[3] / f[2] - 1.0).abs() < 1e-9, "{f:?}");
    assert!((f[2] / f[0] / 6.266893 - 1.0).abs() < 5e-3, "{f:?}");
    let largest = modes[0]["shape"]
        .as_object()
        .unwrap()
        .values()
        .flat_map(|n| ["ux", "uy", "uz"].map(|k| n[k].as_f64().unwrap().abs()))
        .fold(0.0, f64::max);
    assert!((largest - 1e-3).abs() < 1e-12, "{largest}");
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(hydrotwin_service::recording::has_rrd_magic(&bytes));
    let summary = hydrotwin_service::recording::read_summary(&bytes).unwrap();
    assert!(format!("{summary:?}").contains("structure"), "{summary:?}");
}

/// `statics` of a cantilever rolled by a tip moment to 1.5 pi
/// (M = 1.5 pi EI / L, stepped by an input in 10 load steps): the nodes'
/// rotation vectors are printed reduced to |psi| <= pi (docs/structure.md),
/// so the tip's 1.5 pi about +z is printed as -pi/2 about z (the same
/// rotation); a pure moment bends the Reissner beam into an exact circular
/// arc, so node i turns by 1.5 pi i / 16.
#[test]
fn statics_prints_rotation_vectors_reduced_to_at_most_pi() {
    let (elements, d) = (16, 0.02_f64);
    let ei = 210e9 * std::f64::consts::PI * d.powi(4) / 64.0;
    let moment = 1.5 * std::f64::consts::PI * ei;
    let mut text = slender_cantilever_file(elements, 1.0);
    let times: Vec<String> = (0..=10).map(|k| format!("{}", k as f64 / 10.0)).collect();
    text += &format!(
        "[[structure.elements]]\ntype = \"load\"\nid = \"tip-moment\"\nnode = \"n{elements}\"\nmoment_n_m = [0.0, 0.0, {moment}]\nscale = \"ramp\"\n\
         [[inputs]]\nid = \"ramp\"\nunit = \"frac\"\nscenario = {{ kind = \"table\", time_s = [{t}], values = [{t}] }}\n",
        t = times.join(", ")
    );
    let path = file("statics-rotation", "rolled.toml", &text);
    let s = json(&hydrotwin(
        &["statics", "--machine", path.to_str().unwrap(), "--time", "1.0"],
        None,
    ));
    for node in s["nodes"].as_array().unwrap() {
        let r: Vec<f64> = node["rotation_vector_rad"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(norm <= std::f64::consts::PI + 1e-12, "{node}");
        let i: f64 = node["id"].as_str().unwrap()[1..].parse().unwrap();
        let mut angle = 1.5 * std::f64::consts::PI * i / elements as f64;
        if angle > std::f64::consts::PI {
            angle -= 2.0 * std::f64::consts::PI;
        }
        assert!(
            (r[2] - angle).abs() < 1e-6 && r[0].abs() < 1e-9 && r[1].abs() < 1e-9,
            "{node}"
        );
    }
}
