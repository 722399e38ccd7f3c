//! Ids, API keys, hashes and clock.

use rand::RngExt;
use sha2::{Digest, Sha256};

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A random id: 16 hex digits.
pub fn new_id() -> String {
    let bytes: [u8; 8] = rand::rng().random();
    hex(&bytes)
}

/// A new API key: `ht_` and 64 hex digits (256 random bits).
pub fn new_key() -> String {
    let bytes: [u8; 32] = rand::rng().random();
    format!("ht_{}", hex(&bytes))
}

/// SHA-256 of a text, hex.
pub fn sha256_hex(text: &str) -> String {
    sha256_hex_of(text.as_bytes())
}

/// SHA-256 of bytes, hex.
pub fn sha256_hex_of(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// Milliseconds since the Unix epoch.
pub fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as i64)
}
