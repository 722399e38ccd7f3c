//! The login session: a random session token (never the API key) kept in
//! an HTTP-only, same-site cookie (RFC 6265), so pages need no key in their
//! links. The data source keeps only the token's hash, with an expiry, and
//! forgets it at logout. The cookie is `Secure` when the request came over
//! TLS (as the TLS proxy in front says: `X-Forwarded-Proto: https` or
//! `Forwarded: proto=https`) or the service's public URL is https.

use axum::http::HeaderMap;
use axum::http::header::COOKIE;

use super::escape::encode_path_segment;

/// Name of the cookie holding the session token.
pub const COOKIE_NAME: &str = "hydrotwin_session";

/// Seven days, in seconds (the store's session lifetime).
const MAX_AGE_S: i64 = crate::store::SESSION_LIFETIME_S;

fn attributes(secure: bool) -> &'static str {
    match secure {
        true => "Path=/; HttpOnly; SameSite=Strict; Secure",
        false => "Path=/; HttpOnly; SameSite=Strict",
    }
}

/// The `Set-Cookie` value that stores the session `token` (percent-encoded).
pub fn set_cookie(token: &str, secure: bool) -> String {
    format!(
        "{COOKIE_NAME}={}; {}; Max-Age={MAX_AGE_S}",
        encode_path_segment(token),
        attributes(secure)
    )
}

/// The `Set-Cookie` value that removes the session.
pub fn clear_cookie(secure: bool) -> String {
    format!("{COOKIE_NAME}=; {}; Max-Age=0", attributes(secure))
}

/// Whether the request reached the service over TLS: an `https` URI, or a
/// proxy's `X-Forwarded-Proto: https` / `Forwarded: proto=https` (RFC 7239).
pub fn came_over_tls(uri: &axum::http::Uri, headers: &HeaderMap) -> bool {
    let forwarded_proto = headers
        .get_all("x-forwarded-proto")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|p| p.trim().eq_ignore_ascii_case("https"));
    let forwarded = headers
        .get_all("forwarded")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split([',', ';']))
        .filter_map(|pair| pair.trim().split_once('='))
        .any(|(name, value)| {
            name.trim().eq_ignore_ascii_case("proto") && value.trim().trim_matches('"').eq_ignore_ascii_case("https")
        });
    uri.scheme_str() == Some("https") || forwarded_proto || forwarded
}

/// The session token of the request's cookie, if any (and validly encoded).
pub fn token_from_headers(headers: &HeaderMap) -> Option<String> {
    headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(name, _)| *name == COOKIE_NAME)
        .and_then(|(_, value)| percent_decode(value))
        .filter(|token| !token.is_empty())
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
    use axum::http::{HeaderValue, Uri};

    /// A token with reserved characters survives the cookie round trip; other cookies are ignored.
    #[test]
    fn cookie_round_trip_recovers_the_token() {
        let token = "hts_a+b/c=d;e";
        let set = set_cookie(token, false);
        assert!(set.contains("HttpOnly") && set.contains("SameSite=Strict") && !set.contains("Secure"));
        let pair = set.split(';').next().unwrap();
        let mut headers = HeaderMap::new();
        headers.insert(
            COOKIE,
            HeaderValue::from_str(&format!("theme=dark; {pair}; x=1")).unwrap(),
        );
        assert_eq!(token_from_headers(&headers).as_deref(), Some(token));
        assert!(set_cookie(token, true).contains("; Secure"));
        assert!(clear_cookie(true).contains("; Secure") && clear_cookie(true).contains("Max-Age=0"));
    }

    /// Missing, empty and malformed cookies give no token.
    #[test]
    fn malformed_cookie_gives_no_token() {
        let mut headers = HeaderMap::new();
        assert_eq!(token_from_headers(&headers), None);
        headers.insert(COOKIE, HeaderValue::from_static("hydrotwin_session=%G1"));
        assert_eq!(token_from_headers(&headers), None);
        headers.insert(COOKIE, HeaderValue::from_static("hydrotwin_session="));
        assert_eq!(token_from_headers(&headers), None);
    }

    #[test]
    fn tls_is_told_by_the_scheme_or_the_proxy() {
        let plain: Uri = "/".parse().unwrap();
        let mut headers = HeaderMap::new();
        assert!(!came_over_tls(&plain, &headers));
        assert!(came_over_tls(&"https://twin.example.com/".parse().unwrap(), &headers));
        headers.insert("x-forwarded-proto", HeaderValue::from_static("HTTPS"));
        assert!(came_over_tls(&plain, &headers));
        let mut headers = HeaderMap::new();
        headers.insert(
            "forwarded",
            HeaderValue::from_static("for=192.0.2.60;proto=https;by=203.0.113.43"),
        );
        assert!(came_over_tls(&plain, &headers));
        headers.insert("forwarded", HeaderValue::from_static("for=192.0.2.60;proto=http"));
        assert!(!came_over_tls(&plain, &headers));
        let mut headers = HeaderMap::new();
        headers.insert("x-forwarded-proto", HeaderValue::from_static("http"));
        assert!(!came_over_tls(&plain, &headers));
    }
}
