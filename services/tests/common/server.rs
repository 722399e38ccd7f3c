//! The `hydrotwin serve` process under test: started on a free loopback
//! port (its first printed line names the address), killed on drop; and
//! what a test does with it before and after: a tenant's key, an asset,
//! waiting until a run is done.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use super::client::{get, post_json};

/// The `hydrotwin` binary of this build.
pub const BIN: &str = env!("CARGO_BIN_EXE_hydrotwin");

/// How to start `hydrotwin serve`: on `127.0.0.1:0` with a database, more
/// arguments, environment variables and where its log (stderr) goes.
pub struct Serve {
    args: Vec<String>,
    env: Vec<(String, String)>,
    log: Option<PathBuf>,
}

impl Serve {
    /// `hydrotwin serve --addr 127.0.0.1:0 --database DATABASE`, its log discarded.
    pub fn on(database: &str) -> Self {
        Serve {
            args: ["serve", "--addr", "127.0.0.1:0", "--database", database]
                .map(String::from)
                .to_vec(),
            env: Vec::new(),
            log: None,
        }
    }

    pub fn args(mut self, args: &[&str]) -> Self {
        self.args.extend(args.iter().map(|a| a.to_string()));
        self
    }

    pub fn env(mut self, name: &str, value: &str) -> Self {
        self.env.push((name.to_string(), value.to_string()));
        self
    }

    /// Writes the log to the file `path` (`Server::log` reads it).
    pub fn log_to(mut self, path: &Path) -> Self {
        self.log = Some(path.to_path_buf());
        self
    }

    pub fn start(self) -> Server {
        self.start_printing(1).0
    }

    /// Starts it and returns the first `lines` lines it prints.
    pub fn start_printing(self, lines: usize) -> (Server, Vec<String>) {
        let stderr = match &self.log {
            Some(path) => Stdio::from(std::fs::File::create(path).unwrap()),
            None => Stdio::null(),
        };
        let mut child = Command::new(BIN)
            .args(&self.args)
            .envs(self.env.iter().map(|(k, v)| (k, v)))
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .expect("hydrotwin serve starts");
        let mut reader = BufReader::new(child.stdout.take().unwrap());
        let printed: Vec<String> = (0..lines)
            .map(|_| {
                let mut line = String::new();
                reader.read_line(&mut line).unwrap();
                line.trim().to_string()
            })
            .collect();
        let base = printed[0]
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("unexpected first line {:?}", printed[0]))
            .to_string();
        (
            Server {
                child,
                base,
                log: self.log,
            },
            printed,
        )
    }
}

/// A running `hydrotwin serve`, killed on drop.
pub struct Server {
    pub child: Child,
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    log: Option<PathBuf>,
}

impl Server {
    /// `hydrotwin serve` with two job workers on `database`, with `extra` arguments.
    pub fn start(database: &str, extra: &[&str]) -> Server {
        Serve::on(database).args(&["--workers", "2"]).args(extra).start()
    }

    /// [`Server::start`], returning the first `lines` lines it prints.
    pub fn start_printing(database: &str, extra: &[&str], lines: usize) -> (Server, Vec<String>) {
        Serve::on(database)
            .args(&["--workers", "2"])
            .args(extra)
            .start_printing(lines)
    }

    /// A process started otherwise (its address known), killed on drop.
    pub fn of(child: Child, base: String) -> Server {
        Server { child, base, log: None }
    }

    /// Its log so far (empty unless started with [`Serve::log_to`]).
    pub fn log(&self) -> String {
        self.log
            .as_ref()
            .and_then(|path| std::fs::read_to_string(path).ok())
            .unwrap_or_default()
    }

    pub fn kill9(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// SIGTERM (graceful shutdown), then waits for the process to exit.
    pub fn terminate(mut self) -> ExitStatus {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill").args(["-TERM", &pid]).status().unwrap();
        assert!(sent.success(), "kill -TERM {pid}");
        self.child.wait().unwrap()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A new key of `tenant` (made if new) in `database`, by `hydrotwin keys create`.
pub fn create_key(database: &str, tenant: &str) -> String {
    let out = Command::new(BIN)
        .args(["keys", "create", "--tenant", tenant, "--database", database])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap().trim().to_string()
}

/// A new asset of `machine` (serial SN-001); its id.
pub fn create_asset(server: &Server, key: &str, machine: &str) -> String {
    let (status, asset) = post_json(
        server,
        "/api/v1/assets",
        key,
        json!({"machine": machine, "serial": "SN-001", "commissioned": "2025-03-01", "hours_per_day": 10.0}),
    );
    assert_eq!(status, 201, "{asset}");
    asset["id"].as_str().unwrap().to_string()
}

/// Polls a run until it is done (or fails the test when it fails or times out).
pub fn wait_done(server: &Server, key: &str, run: &str) -> Value {
    let start = Instant::now();
    loop {
        let (status, view) = get(server, &format!("/api/v1/runs/{run}"), key);
        assert_eq!(status, 200, "{view}");
        match view["status"].as_str().unwrap() {
            "done" => return view,
            "failed" => panic!("run {run} failed: {view}"),
            _ => {}
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "run {run} did not finish: {view}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}
