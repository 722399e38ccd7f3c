//! Service benchmarks against a real `hydrotwin serve` process on loopback
//! (SQLite file, default workers = CPU count), timed from this client:
//!
//! a) whole path: the 60 s cmm-lift duty cycle at 100 Hz
//!    (tests/data/cmm-lift-duty-60s.csv) posted over HTTP -> run done -> the
//!    asset's life read back with every hot spot counted; median wall time,
//!    the share the simulation took (the run summary's `wall_time_s`), and
//!    the ratio to the baseline measured in the same run: `core::twin::run`
//!    of the same duty cycle in this process, without the service.
//! b) 50 concurrent uploads (recorded cmm-lift duty cycle 1) from 50 client
//!    threads: every one accepted (202); accept latency median and p99, and
//!    the time from the first request until all 50 runs are done.
//!
//! `HYDROTWIN_BENCH_SAMPLES` sets the samples of a) and of the baseline
//! (default 3). Run: `cargo bench -p hydrotwin-service --bench service_path`.
//!
//! The client polls the run every 10 ms (at most 10 ms of the path). The
//! server logs the wall time of each stage of a run at debug level
//! (`RUST_LOG=hydrotwin_service=debug`, event "run stages").
//!
//! Figures (2 cores shared with other builds, 5 samples, medians):
//! - before (SQLite at synchronous = FULL with a checkpoint inside the commit
//!   of each 25 MB recording, sensor series and recording in separate
//!   transactions, recording built after the simulation), 17:37 UTC, load
//!   3.6-5.9: baseline 5.781 s, path 3.953 s, simulation in the service
//!   3.581 s, so 0.372 s outside the simulation; b) accept median 226.8 ms,
//!   p99 332.6 ms, all 50 done after 8.43 s.
//! - after (synchronous = NORMAL, WAL checkpointed after each run instead of
//!   inside its commits, artifacts in one transaction and built while the
//!   stress series are stored), 17:55 UTC, load 4.9-5.4: baseline 3.640 s,
//!   path 2.842 s (0.781 x baseline), simulation in the service 2.592 s
//!   (91.2 %), so 0.250 s outside the simulation; b) accept median
//!   191.4 ms, p99 269.6 ms, all 50 done after 4.62 s.
//!
//! Stages of one run of this duty cycle from the debug log (3 runs each,
//! 18:02 UTC, load 3.8-4.2, medians), before -> after: recording and sensor
//! series built 151 -> 178 ms (now overlapped with storing the stress series,
//! which takes 1 ms, so still on the path), stored 229 -> 45 ms, stress
//! series and summary stored 3.4 -> 1.0 ms, fatigue counted and run marked
//! done 3.7 -> 2.3 ms, run loaded 3.7 -> 0.8 ms; upload parse 4 ms, validate
//! 3-6 ms, store 3.2 -> 0.8 ms; simulation about 2.97 s in both.
//!
//! At this load the baseline (measured first) varies by more than the
//! service's overhead, so the overhead is quoted as path minus the service's
//! own simulation time of the same samples. What remains outside the
//! simulation is mostly building the Rerun recording (about 25 MB for this
//! run).

#[path = "../tests/common/mod.rs"]
mod common;

use std::sync::{Arc, Barrier};
use std::time::{Duration, Instant};

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{self, RunOptions};
use hydrotwin_service::telemetry::{DutyCycleFile, read_table};
use serde_json::{Value, json};

use common::{Serve, Server, TempDir, create_key, data, shifted};

const CONCURRENT_UPLOADS: usize = 50;

fn new_agent() -> ureq::Agent {
    ureq::Agent::new_with_config(ureq::config::Config::builder().http_status_as_error(false).build())
}

fn request(agent: &ureq::Agent, method: &str, url: &str, key: &str, body: Option<(&str, &[u8])>) -> (u16, Value) {
    let auth = format!("Bearer {key}");
    let response = match body {
        None => agent.get(url).header("Authorization", &auth).call(),
        Some((content_type, bytes)) => agent
            .post(url)
            .header("Authorization", &auth)
            .header("Content-Type", content_type)
            .send(bytes),
    }
    .unwrap_or_else(|e| panic!("{method} {url}: {e}"));
    let status = response.status().as_u16();
    let text = response.into_body().read_to_string().unwrap();
    (status, serde_json::from_str(&text).unwrap_or(Value::String(text)))
}

fn create_asset(agent: &ureq::Agent, server: &Server, key: &str) -> String {
    let body = serde_json::to_vec(
        &json!({"machine": "cmm-lift", "serial": "SN-B", "commissioned": "2025-03-01", "hours_per_day": 10.0}),
    )
    .unwrap();
    let (status, asset) = request(
        agent,
        "POST",
        &format!("{}/api/v1/assets", server.base),
        key,
        Some(("application/json", &body)),
    );
    assert_eq!(status, 201, "{asset}");
    asset["id"].as_str().unwrap().to_string()
}

/// Polls a run until done; its view.
fn wait_done(agent: &ureq::Agent, server: &Server, key: &str, run: &str) -> Value {
    loop {
        let (status, view) = request(agent, "GET", &format!("{}/api/v1/runs/{run}", server.base), key, None);
        assert_eq!(status, 200, "{view}");
        match view["status"].as_str().unwrap() {
            "done" => return view,
            "failed" => panic!("run {run} failed: {view}"),
            _ => std::thread::sleep(Duration::from_millis(10)),
        }
    }
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The value below which `q` of the sorted values lie (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

fn main() {
    let samples: usize = std::env::var("HYDROTWIN_BENCH_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    let long = std::fs::read(data("cmm-lift-duty-60s.csv")).unwrap();
    let short = std::fs::read(data("cmm-lift-duty-1.csv")).unwrap();

    // baseline: the core alone on the same duty cycle
    let duty = DutyCycleFile::from_table(read_table(&long[..], "bench").unwrap())
        .unwrap()
        .duty;
    let mut core_s: Vec<f64> = (0..samples)
        .map(|_| {
            let mut m = builtin::find("cmm-lift").unwrap().build().unwrap();
            let t = Instant::now();
            let out = twin::run(&mut m, Some(&duty), &RunOptions::default(), &mut |_| {}).unwrap();
            assert!(!out.hot_spots.is_empty());
            t.elapsed().as_secs_f64()
        })
        .collect();
    let core_median = median(&mut core_s);

    let dir = TempDir::new("bench");
    let server = Serve::on(&dir.database()).start();
    let key = create_key(&dir.database(), "bench");
    let agent = new_agent();

    // a) the whole path, one fresh asset per sample
    let mut path_s = Vec::new();
    let mut simulate_s = Vec::new();
    for _ in 0..samples {
        let asset = create_asset(&agent, &server, &key);
        let t = Instant::now();
        let (status, accepted) = request(
            &agent,
            "POST",
            &format!("{}/api/v1/assets/{asset}/duty-cycles", server.base),
            &key,
            Some(("text/csv", &long)),
        );
        assert_eq!(status, 202, "{accepted}");
        let view = wait_done(&agent, &server, &key, accepted["run_id"].as_str().unwrap());
        let (status, life) = request(
            &agent,
            "GET",
            &format!("{}/api/v1/assets/{asset}/life", server.base),
            &key,
            None,
        );
        path_s.push(t.elapsed().as_secs_f64());
        assert_eq!(status, 200, "{life}");
        // life updated: every hot spot counted, one damage point each for this run
        let hot_spots = life["hot_spots"].as_array().unwrap();
        let history = life["history"].as_array().unwrap();
        assert!(!hot_spots.is_empty() && history.len() == hot_spots.len(), "{life}");
        simulate_s.push(view["summary"]["wall_time_s"].as_f64().unwrap());
    }
    let path_median = median(&mut path_s);
    let simulate_median = median(&mut simulate_s);
    println!("a) 60 s cmm-lift duty cycle at 100 Hz, {samples} samples (medians):");
    println!("   core twin::run alone (baseline)        {core_median:8.3} s");
    println!(
        "   HTTP upload -> run done -> life         {path_median:8.3} s  ({:.3} x baseline)",
        path_median / core_median
    );
    println!(
        "   of which simulation in the service      {simulate_median:8.3} s  ({:.1} % of the path)",
        100.0 * simulate_median / path_median
    );

    // b) 50 concurrent uploads, 10 per asset, each a minute after the one
    // before on its asset's timeline (the same time twice would be a 409)
    let assets: Vec<String> = (0..CONCURRENT_UPLOADS / 10)
        .map(|_| create_asset(&agent, &server, &key))
        .collect();
    let start = Arc::new(Barrier::new(CONCURRENT_UPLOADS + 1));
    let threads: Vec<_> = (0..CONCURRENT_UPLOADS)
        .map(|i| {
            let start = start.clone();
            let body = shifted(&short, 60.0 * (i / assets.len()) as f64);
            let url = format!("{}/api/v1/assets/{}/duty-cycles", server.base, assets[i % assets.len()]);
            let key = key.clone();
            std::thread::spawn(move || {
                let agent = new_agent();
                start.wait();
                let t = Instant::now();
                let (status, accepted) = request(&agent, "POST", &url, &key, Some(("text/csv", &body)));
                (t.elapsed().as_secs_f64(), status, accepted)
            })
        })
        .collect();
    start.wait();
    let t0 = Instant::now();
    let mut latencies = Vec::new();
    let mut runs = Vec::new();
    for th in threads {
        let (seconds, status, accepted) = th.join().unwrap();
        assert_eq!(status, 202, "{accepted}");
        latencies.push(seconds);
        runs.push(accepted["run_id"].as_str().unwrap().to_string());
    }
    for run in &runs {
        wait_done(&agent, &server, &key, run);
    }
    let all_done = t0.elapsed().as_secs_f64();
    latencies.sort_by(f64::total_cmp);
    println!("b) {CONCURRENT_UPLOADS} concurrent uploads of cmm-lift-duty-1.csv (1.5 s at 100 Hz):");
    println!("   all accepted (202), no errors");
    println!(
        "   accept latency median {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        1e3 * median(&mut latencies.clone()),
        1e3 * quantile(&latencies, 0.99),
        1e3 * latencies[latencies.len() - 1]
    );
    println!("   all {CONCURRENT_UPLOADS} runs done {all_done:.2} s after the first request");
}
