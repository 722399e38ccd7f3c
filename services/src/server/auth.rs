//! Bearer-key authentication: `Authorization: Bearer KEY` names the tenant.
//! The scheme name is case-insensitive (RFC 7235, section 2.1): `bearer KEY`
//! and `BEARER KEY` are the same credentials.

use axum::extract::FromRequestParts;
use axum::http::StatusCode;
use axum::http::request::Parts;

use super::error::ApiError;
use super::state::AppState;
use crate::store::Tenant;

/// The tenant of the request's key.
#[derive(Clone, Debug)]
pub struct Authed(pub Tenant);

impl FromRequestParts<AppState> for Authed {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, Self::Rejection> {
        let unauthorized = |m: &str| ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", m);
        let header = parts
            .headers
            .get(axum::http::header::AUTHORIZATION)
            .ok_or_else(|| unauthorized("missing Authorization: Bearer KEY"))?;
        let key = header
            .to_str()
            .ok()
            .and_then(bearer_key)
            .ok_or_else(|| unauthorized("the Authorization header must be `Bearer KEY`"))?;
        match state.store.tenant_for_key(key).await? {
            Some(t) => Ok(Authed(t)),
            None => Err(unauthorized("unknown API key")),
        }
    }
}

/// The key of a `Bearer KEY` credential, the scheme in any letter case;
/// `None` for another scheme or an empty key.
fn bearer_key(header: &str) -> Option<&str> {
    let (scheme, key) = header.trim_start().split_once([' ', '\t'])?;
    let key = key.trim();
    (scheme.eq_ignore_ascii_case("bearer") && !key.is_empty()).then_some(key)
}

#[cfg(test)]
mod tests {
    use super::bearer_key;

    #[test]
    fn scheme_is_case_insensitive() {
        for header in ["Bearer ht_1", "bearer ht_1", "BEARER ht_1", "bEaReR   ht_1 "] {
            assert_eq!(bearer_key(header), Some("ht_1"), "{header}");
        }
    }

    #[test]
    fn other_schemes_and_empty_keys_are_refused() {
        for header in ["Basic ht_1", "Bearer", "Bearer   ", "Bearerht_1", "ht_1", ""] {
            assert_eq!(bearer_key(header), None, "{header}");
        }
    }
}
