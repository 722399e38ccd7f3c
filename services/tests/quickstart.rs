//! The README's walk-through, run as a newcomer runs it: `docs/quickstart.sh`
//! from the repository root against a real `hydrotwin serve` on a loopback
//! port with a temporary SQLite file. It must end in a remaining life for
//! every hot spot, the figures `GET /api/v1/assets/{id}/life` reports, and
//! the README must show the script's steps exactly.
//!
//! Needs bash, curl and jq on PATH; without them the test fails under `CI`
//! and otherwise prints a `SKIPPED` line.

mod common;

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{BIN, Serve, TempDir, repository};
use hydrotwin_service::test_prerequisite;
use serde_json::Value;

/// The first and last line of the README steps in docs/quickstart.sh.
const STEPS_BEGIN: &str = "# README steps begin";
const STEPS_END: &str = "# README steps end";
/// The comment in README.md above the fenced block that shows them.
const README_MARK: &str = "<!-- the steps of docs/quickstart.sh -->";

/// The lines between `begin` and `end` (both excluded), trailing blanks trimmed.
fn between<'a>(text: &'a str, begin: &str, end: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| l.trim() != begin);
    assert!(lines.next().is_some(), "no line {begin:?}");
    lines.take_while(|l| l.trim() != end).map(str::trim_end).collect()
}

/// The README's fenced block under [`README_MARK`] is the script's steps, line for line.
#[test]
fn the_readme_shows_the_quickstart_steps_exactly() {
    let script = std::fs::read_to_string(repository().join("docs/quickstart.sh")).unwrap();
    let readme = std::fs::read_to_string(repository().join("README.md")).unwrap();
    let steps = between(&script, STEPS_BEGIN, STEPS_END);
    assert!(steps.len() > 10, "{steps:?}");
    let after_mark = readme
        .split_once(README_MARK)
        .unwrap_or_else(|| panic!("README.md has no {README_MARK:?}"))
        .1;
    let shown = between(after_mark, "```sh", "```");
    assert_eq!(
        shown, steps,
        "README.md's quickstart block differs from docs/quickstart.sh"
    );
}

/// The script against a real server: exit 0, the run done, and each printed
/// hot-spot line carries the API's damage and remaining hours.
#[test]
fn quickstart_script_reaches_a_remaining_life_on_a_real_server() {
    let test = "quickstart quickstart_script_reaches_a_remaining_life_on_a_real_server";
    for (tool, install) in [
        ("bash", "apt-get install -y bash"),
        ("curl", "apt-get install -y curl"),
        ("jq", "apt-get install -y jq"),
    ] {
        if !test_prerequisite::program_on_path(test, tool, install) {
            return;
        }
    }
    let dir = TempDir::new("quickstart");
    let database = dir.database();
    let server = Serve::on(&database).args(&["--workers", "1"]).start();
    let url = server.base.clone();

    let mut script = Command::new("bash")
        .arg("docs/quickstart.sh")
        .current_dir(repository())
        .env("HYDROTWIN", BIN)
        .env("HYDROTWIN_URL", &url)
        .env("HYDROTWIN_DATABASE", &database)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bash runs the script");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = script.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > Duration::from_secs(300) {
            let _ = script.kill();
            panic!("docs/quickstart.sh did not finish in 300 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let (mut stdout, mut stderr) = (String::new(), String::new());
    script.stdout.take().unwrap().read_to_string(&mut stdout).unwrap();
    script.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    assert!(
        status.success(),
        "docs/quickstart.sh failed\nstdout:\n{stdout}\nstderr:\n{stderr}"
    );

    let line = |prefix: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(prefix))
            .unwrap_or_else(|| panic!("no line {prefix:?} in\n{stdout}"))
            .to_string()
    };
    let run_line = line("asset ");
    assert!(run_line.ends_with(": done"), "{run_line}");
    let asset = run_line.split(',').next().unwrap();
    let dashboard = line("dashboard: ");
    let key = dashboard
        .strip_prefix(&format!("{url}/?key="))
        .unwrap_or_else(|| panic!("dashboard link {dashboard:?}"));

    let agent = ureq::Agent::new_with_config(ureq::config::Config::builder().max_idle_connections(0).build());
    let life: Value = serde_json::from_str(
        &agent
            .get(&format!("{url}/api/v1/assets/{asset}/life"))
            .header("Authorization", &format!("Bearer {key}"))
            .call()
            .unwrap()
            .into_body()
            .read_to_string()
            .unwrap(),
    )
    .unwrap();
    let hot_spots = life["hot_spots"].as_array().unwrap();
    assert!(
        hot_spots.iter().any(|h| h["remaining_hours"].is_f64()),
        "no hot spot with a remaining life: {life}"
    );
    for h in hot_spots {
        let printed = line(&format!("{}: ", h["hot_spot"].as_str().unwrap()));
        let (damage, rest) = printed
            .strip_prefix("damage ")
            .and_then(|r| r.split_once(", "))
            .unwrap_or_else(|| panic!("{printed}"));
        let printed_damage: f64 = damage.parse().unwrap_or_else(|_| panic!("{printed}"));
        let api_damage = h["damage"].as_f64().unwrap();
        assert!(
            (printed_damage - api_damage).abs() <= 1e-12 * api_damage.abs(),
            "{printed} vs {h}"
        );
        match h["remaining_hours"].as_f64() {
            None => assert_eq!(rest, "no damage accrues", "{h}"),
            Some(hours) => {
                assert!(hours.is_finite() && hours > 0.0, "{h}");
                let (printed_hours, end_of_life) = rest
                    .strip_prefix("remaining ")
                    .and_then(|r| r.split_once(" h, end of life "))
                    .unwrap_or_else(|| panic!("{printed}"));
                let printed_hours: f64 = printed_hours.parse().unwrap_or_else(|_| panic!("{printed}"));
                assert!(
                    (printed_hours - hours.floor()).abs() <= 1e-12 * hours,
                    "{printed} vs {h}"
                );
                assert_eq!(
                    end_of_life,
                    h["end_of_life"].as_str().unwrap_or("more than 10000 years away"),
                    "{h}"
                );
            }
        }
    }
}
