//! Bearer-key authentication: `Authorization: Bearer KEY` names the tenant.
//! The scheme name is case-insensitive (RFC 7235, section 2.1): `bearer KEY`
//! and `BEARER KEY` are the same credentials.

use axum::extract::FromRequestParts;
use axum::http::StatusCode;
use axum::http::request::Parts;

use super::auth_failures::ClientAddress;
use super::error::ApiError;
use super::state::AppState;
use crate::store::{KeyAuth, Tenant};

/// The tenant of the request's key.
#[derive(Clone, Debug)]
pub struct Authed(pub Tenant);

/// The request's key, which must be a tenant admin key (else 403).
#[derive(Clone, Debug)]
pub struct AdminAuthed(pub KeyAuth);

impl FromRequestParts<AppState> for Authed {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, Self::Rejection> {
        Ok(Authed(authenticate(parts, state).await?.tenant))
    }
}

impl FromRequestParts<AppState> for AdminAuthed {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, Self::Rejection> {
        let auth = authenticate(parts, state).await?;
        if !auth.admin {
            return Err(ApiError::new(
                StatusCode::FORBIDDEN,
                "forbidden",
                "this call needs a tenant admin key (hydrotwin keys create --admin)",
            ));
        }
        Ok(AdminAuthed(auth))
    }
}

/// The key of the request, checked; failures count against the client's
/// address when failed authentications are limited.
async fn authenticate(parts: &mut Parts, state: &AppState) -> Result<KeyAuth, ApiError> {
    let Ok(ClientAddress(address)) = ClientAddress::from_request_parts(parts, state).await;
    let limiter = state.auth.failures.as_deref().zip(address);
    if let Some((limiter, address)) = limiter
        && let Some(wait) = limiter.blocked(address)
    {
        return Err(too_many_failures(wait));
    }
    let unauthorized = |m: &str| {
        if let Some((limiter, address)) = limiter {
            limiter.failed(address);
        }
        ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", m)
    };
    let Some(header) = parts.headers.get(axum::http::header::AUTHORIZATION) else {
        return Err(unauthorized("missing Authorization: Bearer KEY"));
    };
    let Some(key) = header.to_str().ok().and_then(bearer_key) else {
        return Err(unauthorized("the Authorization header must be `Bearer KEY`"));
    };
    match state.store.key_auth(key).await? {
        Some(auth) => Ok(auth),
        None => Err(unauthorized("unknown or revoked API key")),
    }
}

/// 429 after too many failed authentications, with the seconds to wait.
pub fn too_many_failures(wait: std::time::Duration) -> ApiError {
    ApiError::new(
        StatusCode::TOO_MANY_REQUESTS,
        "too_many_failed_authentications",
        format!(
            "too many failed authentications from this address; try again in {} s",
            wait.as_secs().max(1)
        ),
    )
    .with_retry_after(wait)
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
