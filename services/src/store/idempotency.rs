//! Idempotency keys of uploads. A key is bound to the tenant, the asset and
//! the SHA-256 of the request body of the upload that first used it: the
//! same key, asset and body again is a retry (the first run is returned);
//! the same key with another asset or another body is refused.

use std::fmt;

use crate::excerpt::excerpt;

/// The Idempotency-Key of an upload and the hash of its body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Idempotency<'a> {
    /// The client's key.
    pub key: &'a str,
    /// SHA-256 of the request body, hex.
    pub body_sha256: &'a str,
}

/// How a reused key differs from its first use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyReuse {
    /// The key was first used for another asset.
    OtherAsset,
    /// The key was first used with another request body.
    OtherBody,
}

impl fmt::Display for KeyReuse {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            KeyReuse::OtherAsset => "for another asset",
            KeyReuse::OtherBody => "with another request body",
        })
    }
}

/// The first use of a key: its run, asset and body hash (`None` for uploads
/// stored before body hashes were kept).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct FirstUse {
    pub run_id: String,
    pub asset_id: String,
    pub body_sha256: Option<String>,
}

impl FirstUse {
    /// The first run when `asset` and `idem` repeat the first use, else how they differ.
    pub fn replay(self, asset: &str, idem: &Idempotency<'_>) -> Result<String, KeyReuse> {
        if self.asset_id != asset {
            return Err(KeyReuse::OtherAsset);
        }
        match self.body_sha256 {
            Some(hash) if hash != idem.body_sha256 => Err(KeyReuse::OtherBody),
            _ => Ok(self.run_id),
        }
    }
}

/// The message of a refused reuse, quoting the key as an excerpt.
pub(super) fn reuse_message(key: &str, reuse: KeyReuse) -> String {
    format!(
        "Idempotency-Key \"{}\" was first used {reuse}; use a new key for a new upload",
        excerpt(key)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first(body: Option<&str>) -> FirstUse {
        FirstUse {
            run_id: "r1".into(),
            asset_id: "a1".into(),
            body_sha256: body.map(str::to_string),
        }
    }

    #[test]
    fn same_asset_and_body_replays_the_first_run() {
        let idem = Idempotency {
            key: "k",
            body_sha256: "h1",
        };
        assert_eq!(first(Some("h1")).replay("a1", &idem), Ok("r1".to_string()));
        assert_eq!(first(None).replay("a1", &idem), Ok("r1".to_string()));
    }

    #[test]
    fn another_asset_or_body_is_refused() {
        let idem = Idempotency {
            key: "k",
            body_sha256: "h2",
        };
        assert_eq!(first(Some("h2")).replay("a2", &idem), Err(KeyReuse::OtherAsset));
        assert_eq!(first(Some("h1")).replay("a1", &idem), Err(KeyReuse::OtherBody));
    }
}
