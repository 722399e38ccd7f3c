//! Optional limit on failed authentications per client address
//! (`hydrotwin serve --max-auth-failures-per-minute N`): after N failures
//! within a minute, every authentication from that address, right or wrong,
//! is answered 429 with `Retry-After` until the minute is over, so a key
//! cannot be guessed at speed.

use std::collections::HashMap;
use std::net::{IpAddr, SocketAddr};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use axum::extract::{ConnectInfo, FromRequestParts};
use axum::http::request::Parts;

/// The window over which failures are counted.
pub const WINDOW: Duration = Duration::from_secs(60);

/// Addresses tracked before the expired ones are dropped.
const PRUNE_ABOVE: usize = 10_000;

/// Failed authentications per client address, in fixed one-minute windows.
#[derive(Debug)]
pub struct AuthFailures {
    limit: u32,
    window: Duration,
    by_address: Mutex<HashMap<IpAddr, (Instant, u32)>>,
}

impl AuthFailures {
    /// At most `limit` failures a minute per address.
    pub fn per_minute(limit: u32) -> Self {
        Self::new(limit, WINDOW)
    }

    pub fn new(limit: u32, window: Duration) -> Self {
        AuthFailures {
            limit,
            window,
            by_address: Mutex::new(HashMap::new()),
        }
    }

    /// `Some(time to wait)` when `address` has used up its failures.
    pub fn blocked(&self, address: IpAddr) -> Option<Duration> {
        let map = self.by_address.lock().unwrap_or_else(|e| e.into_inner());
        let (start, count) = *map.get(&address)?;
        let elapsed = start.elapsed();
        (elapsed < self.window && count >= self.limit).then(|| self.window - elapsed)
    }

    /// Counts one failed authentication from `address`.
    pub fn failed(&self, address: IpAddr) {
        let mut map = self.by_address.lock().unwrap_or_else(|e| e.into_inner());
        if map.len() > PRUNE_ABOVE {
            let window = self.window;
            map.retain(|_, (start, _)| start.elapsed() < window);
        }
        let entry = map.entry(address).or_insert((Instant::now(), 0));
        if entry.0.elapsed() >= self.window {
            *entry = (Instant::now(), 0);
        }
        entry.1 = entry.1.saturating_add(1);
    }
}

/// The client's address, when the server was started with connect info
/// (in-process tests without it have none and are never limited).
#[derive(Clone, Copy, Debug)]
pub struct ClientAddress(pub Option<IpAddr>);

impl<S: Send + Sync> FromRequestParts<S> for ClientAddress {
    type Rejection = std::convert::Infallible;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        Ok(ClientAddress(
            parts
                .extensions
                .get::<ConnectInfo<SocketAddr>>()
                .map(|ConnectInfo(address)| address.ip()),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_address_is_blocked_after_its_failures_until_the_window_ends() {
        let limiter = AuthFailures::new(3, Duration::from_millis(200));
        let a: IpAddr = "10.0.0.1".parse().unwrap();
        let b: IpAddr = "10.0.0.2".parse().unwrap();
        for _ in 0..2 {
            limiter.failed(a);
        }
        assert_eq!(limiter.blocked(a), None, "two of three");
        limiter.failed(a);
        let wait = limiter.blocked(a).expect("blocked after three");
        assert!(wait <= Duration::from_millis(200));
        assert_eq!(limiter.blocked(b), None, "per address");
        std::thread::sleep(Duration::from_millis(220));
        assert_eq!(limiter.blocked(a), None, "a new window");
        limiter.failed(a);
        assert_eq!(limiter.blocked(a), None, "counting again from one");
    }
}
