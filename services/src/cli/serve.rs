//! `hydrotwin serve [--addr HOST:PORT] [--database URL]`: the HTTP service.

use std::time::Duration;

use clap::Args;

use crate::server::{ServeConfig, serve};
use crate::store::DEFAULT_DATABASE;
use crate::telemetry::UploadLimits;

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on (port 0: any free port; the bound address is printed).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub addr: String,
    /// Database URL (`sqlite://FILE` or `postgres://...`).
    #[arg(long, default_value = DEFAULT_DATABASE)]
    pub database: String,
    /// Runs at a time (default: the CPU count).
    #[arg(long)]
    pub workers: Option<usize>,
    /// Wall-clock limit of one run, s.
    #[arg(long, default_value_t = 600.0)]
    pub run_wall_time_s: f64,
    /// Seed a demo tenant (its new key is printed), an asset of each built-in
    /// machine and a recorded duty cycle.
    #[arg(long)]
    pub demo: bool,
    /// Serve the API only, run no jobs (another replica on the same database runs them).
    #[arg(long)]
    pub api_only: bool,
    /// Lease on a claimed run, s: renewed every third of it while the run goes
    /// on; when a process dies, its runs are queued again this long after.
    #[arg(long, default_value_t = 30.0)]
    pub lease_s: f64,
    /// Largest request body, bytes.
    #[arg(long, default_value_t = 32 * 1024 * 1024)]
    pub max_body_bytes: usize,
    /// Longest time between two samples of one duty cycle, s: an upload is
    /// split into duty cycles where its samples stop for longer (the machine
    /// was off; that time is not simulated).
    #[arg(long, default_value_t = 5.0)]
    pub max_gap_s: f64,
    /// Answer 429 to a client address for the rest of the minute once it
    /// has failed this many authentications in it (API keys, dashboard
    /// logins); without it failures are not limited.
    #[arg(long)]
    pub max_auth_failures_per_minute: Option<u32>,
    /// The URL clients reach the service at, e.g. behind a TLS proxy
    /// (`https://twin.example.com`): with https the dashboard's session
    /// cookie is always `Secure`.
    #[arg(long)]
    pub public_url: Option<String>,
}

pub fn run(args: &ServeArgs) -> anyhow::Result<String> {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info,sqlx=warn")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .try_init();
    if !(args.run_wall_time_s.is_finite() && args.run_wall_time_s > 0.0) {
        anyhow::bail!("--run-wall-time-s must be positive");
    }
    if !(args.lease_s.is_finite() && args.lease_s >= 0.01 && args.lease_s <= 86_400.0) {
        anyhow::bail!("--lease-s must be between 0.01 and 86400 s");
    }
    if !(args.max_gap_s.is_finite() && args.max_gap_s > 0.0) {
        anyhow::bail!("--max-gap-s must be positive");
    }
    if args.max_auth_failures_per_minute == Some(0) {
        anyhow::bail!("--max-auth-failures-per-minute must be at least 1");
    }
    if let Some(url) = &args.public_url
        && !["http://", "https://"]
            .iter()
            .any(|p| url.to_ascii_lowercase().starts_with(p))
    {
        anyhow::bail!("--public-url must start with http:// or https://, got {url}");
    }
    let workers = if args.api_only {
        0
    } else {
        args.workers
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .max(1)
    };
    let config = ServeConfig {
        addr: args.addr.clone(),
        database: args.database.clone(),
        workers,
        run_wall_time: Some(Duration::from_secs_f64(args.run_wall_time_s)),
        limits: UploadLimits {
            max_body_bytes: args.max_body_bytes,
            max_gap_s: args.max_gap_s,
            ..UploadLimits::default()
        },
        demo: args.demo,
        lease: Duration::from_secs_f64(args.lease_s),
        max_auth_failures_per_minute: args.max_auth_failures_per_minute,
        public_url: args.public_url.clone(),
    };
    let runtime = tokio::runtime::Runtime::new()?;
    runtime.block_on(serve(config, |addr, demo_key| {
        if let Err(error) = print_banner(&mut std::io::stdout().lock(), addr, demo_key) {
            tracing::warn!(%error, "the address could not be printed on stdout; the service goes on");
        }
    }))?;
    Ok("stopped".into())
}

/// Prints where the service listens (and the demo key, a curl call with it and
/// the dashboard link that logs in with it) in one write: a reader
/// that closes stdout after the lines it wants (a test harness, `| head -1`)
/// must not take the service down with a broken pipe.
fn print_banner(
    out: &mut impl std::io::Write,
    addr: std::net::SocketAddr,
    demo_key: Option<&str>,
) -> std::io::Result<()> {
    let mut banner = format!("listening on http://{addr}\n");
    if let Some(key) = demo_key {
        banner.push_str(&format!("demo tenant key: {key}\n"));
        banner.push_str(&format!(
            "try: curl -H 'Authorization: Bearer {key}' http://{addr}/api/v1/assets\n"
        ));
        banner.push_str(&format!("dashboard: http://{addr}/?key={key}\n"));
    }
    out.write_all(banner.as_bytes())?;
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The demo banner ends in the dashboard link carrying the key; without
    /// a demo only the address is printed.
    #[test]
    fn the_demo_banner_links_the_dashboard_with_its_key() {
        let addr: std::net::SocketAddr = "127.0.0.1:8080".parse().unwrap();
        let mut out = Vec::new();
        print_banner(&mut out, addr, Some("ht_k")).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "listening on http://127.0.0.1:8080");
        assert_eq!(lines[1], "demo tenant key: ht_k");
        assert_eq!(lines[3], "dashboard: http://127.0.0.1:8080/?key=ht_k");
        let mut out = Vec::new();
        print_banner(&mut out, addr, None).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), "listening on http://127.0.0.1:8080\n");
    }
}
