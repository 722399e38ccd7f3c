//! The login session: the tenant's API key kept in an HTTP-only, same-site
//! cookie (RFC 6265), so pages need no key in their links.

use axum::http::HeaderMap;
use axum::http::header::COOKIE;

use super::escape::encode_path_segment;

/// Name of the cookie holding the API key.
pub const COOKIE_NAME: &str = "hydrotwin_key";

/// Thirty days, in seconds.
const MAX_AGE_S: u64 = 30 * 24 * 3600;

/// The `Set-Cookie` value that stores `api_key` (percent-encoded).
pub fn set_cookie(api_key: &str) -> String {
    format!(
        "{COOKIE_NAME}={}; Path=/; HttpOnly; SameSite=Strict; Max-Age={MAX_AGE_S}",
        encode_path_segment(api_key)
    )
}

/// The `Set-Cookie` value that removes the key.
pub fn clear_cookie() -> String {
    format!("{COOKIE_NAME}=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0")
}

/// The API key of the request's cookie, if any (and validly encoded).
pub fn key_from_headers(headers: &HeaderMap) -> Option<String> {
    headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(name, _)| *name == COOKIE_NAME)
        .and_then(|(_, value)| percent_decode(value))
        .filter(|key| !key.is_empty())
}

/// Decodes `%XX` escapes; `None` for a malformed escape or invalid UTF-8.
fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    /// A key with reserved characters survives the cookie round trip; other cookies are ignored.
    #[test]
    fn cookie_round_trip_recovers_the_key() {
        let key = "ht_a+b/c=d;e";
        let set = set_cookie(key);
        assert!(set.contains("HttpOnly") && set.contains("SameSite=Strict"));
        let pair = set.split(';').next().unwrap();
        let mut headers = HeaderMap::new();
        headers.insert(
            COOKIE,
            HeaderValue::from_str(&format!("theme=dark; {pair}; x=1")).unwrap(),
        );
        assert_eq!(key_from_headers(&headers).as_deref(), Some(key));
    }

    /// Missing, empty and malformed cookies give no key.
    #[test]
    fn malformed_cookie_gives_no_key() {
        let mut headers = HeaderMap::new();
        assert_eq!(key_from_headers(&headers), None);
        headers.insert(COOKIE, HeaderValue::from_static("hydrotwin_key=%G1"));
        assert_eq!(key_from_headers(&headers), None);
        headers.insert(COOKIE, HeaderValue::from_static("hydrotwin_key="));
        assert_eq!(key_from_headers(&headers), None);
    }
}
