//! The dashboard's routes: `/` (fleet), `/assets/{asset_id}`,
//! `/runs/{run_id}`, `/runs/{run_id}/recording.rrd` (download), `/login`
//! and `/logout`. A page opens with a session (its token in the session
//! cookie), or once with `?key=API_KEY`, which opens a session, stores its
//! cookie and redirects to the same page without the key in the address.
//! Logout closes the session. With [`DashboardOptions::failures`] a client
//! address that failed too many logins gets 429 for the rest of the minute.

use std::sync::Arc;

use axum::Router;
use axum::extract::{Form, Path, Query, State};
use axum::http::header::{
    CACHE_CONTROL, CONTENT_DISPOSITION, CONTENT_SECURITY_POLICY, CONTENT_TYPE, LOCATION, REFERRER_POLICY, SET_COOKIE,
    X_CONTENT_TYPE_OPTIONS,
};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;

use super::asset_page::asset_page;
use super::data_source::{DashboardData, DataSourceError};
use super::escape::encode_path_segment;
use super::fleet_page::fleet_page;
use super::login_page::{login_page, message_page};
use super::report_page::report_page;
use super::run_page::run_page;
use super::session::{came_over_tls, clear_cookie, set_cookie, token_from_headers};
use super::view_model::Tenant;
use crate::http::auth_failures::{AuthFailures, ClientAddress};

/// No scripts, no external resources: styles inline, forms post to this origin.
const CSP: &str = "default-src 'none'; style-src 'unsafe-inline'; img-src 'self' data:; form-action 'self'; frame-ancestors 'none'; base-uri 'none'";

/// How the dashboard treats sessions and logins.
#[derive(Clone, Debug, Default)]
pub struct DashboardOptions {
    /// The service's public URL is https: session cookies are always `Secure`
    /// (otherwise only for requests that came over TLS).
    pub public_https: bool,
    /// Limit on failed logins per client address (shared with the API's).
    pub failures: Option<Arc<AuthFailures>>,
}

/// The dashboard router over a data source, to be merged into the service at
/// `/`, with default options.
pub fn router<S, D>(data: Arc<D>) -> Router<S>
where
    D: DashboardData,
    S: Clone + Send + Sync + 'static,
{
    router_with(data, DashboardOptions::default())
}

/// The dashboard router over a data source with `options`.
pub fn router_with<S, D>(data: Arc<D>, options: DashboardOptions) -> Router<S>
where
    D: DashboardData,
    S: Clone + Send + Sync + 'static,
{
    Router::new()
        .route("/", get(fleet::<D>))
        .route("/assets/{asset_id}", get(asset::<D>))
        .route("/assets/{asset_id}/report", get(report::<D>))
        .route("/runs/{run_id}", get(run::<D>))
        .route("/runs/{run_id}/recording.rrd", get(recording::<D>))
        .route("/login", get(login_form).post(login::<D>))
        .route("/logout", post(logout::<D>))
        .with_state(data)
        .layer(axum::Extension(Arc::new(options)))
}

/// What a handler needs to know of the request beyond its path: whether
/// its cookie must be `Secure`, and who is logging in (for the limit).
struct Context {
    secure: bool,
    client: Option<std::net::IpAddr>,
    failures: Option<Arc<AuthFailures>>,
}

impl<S: Send + Sync> axum::extract::FromRequestParts<S> for Context {
    type Rejection = std::convert::Infallible;

    async fn from_request_parts(parts: &mut axum::http::request::Parts, state: &S) -> Result<Self, Self::Rejection> {
        let options = parts
            .extensions
            .get::<Arc<DashboardOptions>>()
            .cloned()
            .unwrap_or_default();
        let Ok(ClientAddress(client)) = ClientAddress::from_request_parts(parts, state).await;
        Ok(Context {
            secure: options.public_https || came_over_tls(&parts.uri, &parts.headers),
            client,
            failures: options.failures.clone(),
        })
    }
}

impl Context {
    /// The page to answer when the client has used up its failed logins.
    fn blocked(&self) -> Option<Response> {
        let wait = self.failures.as_ref()?.blocked(self.client?)?;
        let mut response = html(
            StatusCode::TOO_MANY_REQUESTS,
            message_page(
                "Too many failed logins",
                &format!(
                    "Too many failed logins from this address; try again in {} s.",
                    wait.as_secs().max(1)
                ),
                None,
            ),
        );
        response.headers_mut().insert(
            axum::http::header::RETRY_AFTER,
            axum::http::HeaderValue::from(wait.as_secs().max(1)),
        );
        Some(response)
    }

    fn failed(&self) {
        if let (Some(failures), Some(client)) = (&self.failures, self.client) {
            failures.failed(client);
        }
    }

    /// Opens a session with `key`: the redirect to `to` that stores its
    /// cookie, or the login form with 401 (a counted failure).
    async fn log_in<D: DashboardData>(&self, data: &D, key: &str, to: &str) -> Response {
        if let Some(response) = self.blocked() {
            return response;
        }
        match data.open_session(key).await {
            Ok(Some((_, token))) => redirect(to, Some(set_cookie(&token, self.secure))),
            Ok(None) => {
                self.failed();
                html(StatusCode::UNAUTHORIZED, login_page(Some("That API key is not valid.")))
            }
            Err(error) => unavailable(&error),
        }
    }
}

/// `?key=...` on any page.
#[derive(Debug, Deserialize)]
struct KeyQuery {
    key: Option<String>,
}

/// The login form's field.
#[derive(Debug, Deserialize)]
struct LoginForm {
    key: String,
}

async fn fleet<D: DashboardData>(
    State(data): State<Arc<D>>,
    context: Context,
    headers: HeaderMap,
    Query(query): Query<KeyQuery>,
) -> Response {
    let tenant = match authorize(data.as_ref(), &context, &headers, query, "/".to_string()).await {
        Ok(tenant) => tenant,
        Err(response) => return response,
    };
    match data.fleet(&tenant).await {
        Ok(view) => html(StatusCode::OK, fleet_page(&view)),
        Err(error) => server_error(&error, &tenant),
    }
}

async fn asset<D: DashboardData>(
    State(data): State<Arc<D>>,
    Path(asset_id): Path<String>,
    context: Context,
    headers: HeaderMap,
    Query(query): Query<KeyQuery>,
) -> Response {
    let here = format!("/assets/{}", encode_path_segment(&asset_id));
    let tenant = match authorize(data.as_ref(), &context, &headers, query, here).await {
        Ok(tenant) => tenant,
        Err(response) => return response,
    };
    match data.asset(&tenant, &asset_id).await {
        Ok(Some(view)) => html(StatusCode::OK, asset_page(&view)),
        Ok(None) => not_found("No such asset", &tenant),
        Err(error) => server_error(&error, &tenant),
    }
}

async fn report<D: DashboardData>(
    State(data): State<Arc<D>>,
    Path(asset_id): Path<String>,
    context: Context,
    headers: HeaderMap,
    Query(query): Query<KeyQuery>,
) -> Response {
    let here = format!("/assets/{}/report", encode_path_segment(&asset_id));
    let tenant = match authorize(data.as_ref(), &context, &headers, query, here).await {
        Ok(tenant) => tenant,
        Err(response) => return response,
    };
    match data.asset(&tenant, &asset_id).await {
        Ok(Some(view)) => html(StatusCode::OK, report_page(&view)),
        Ok(None) => not_found("No such asset", &tenant),
        Err(error) => server_error(&error, &tenant),
    }
}

async fn run<D: DashboardData>(
    State(data): State<Arc<D>>,
    Path(run_id): Path<String>,
    context: Context,
    headers: HeaderMap,
    Query(query): Query<KeyQuery>,
) -> Response {
    let here = format!("/runs/{}", encode_path_segment(&run_id));
    let tenant = match authorize(data.as_ref(), &context, &headers, query, here).await {
        Ok(tenant) => tenant,
        Err(response) => return response,
    };
    match data.run(&tenant, &run_id).await {
        Ok(Some(view)) => html(StatusCode::OK, run_page(&view)),
        Ok(None) => not_found("No such run", &tenant),
        Err(error) => server_error(&error, &tenant),
    }
}

/// The run's Rerun recording as a download (the session's tenant only).
async fn recording<D: DashboardData>(
    State(data): State<Arc<D>>,
    Path(run_id): Path<String>,
    context: Context,
    headers: HeaderMap,
    Query(query): Query<KeyQuery>,
) -> Response {
    let here = format!("/runs/{}/recording.rrd", encode_path_segment(&run_id));
    let tenant = match authorize(data.as_ref(), &context, &headers, query, here).await {
        Ok(tenant) => tenant,
        Err(response) => return response,
    };
    match data.recording(&tenant, &run_id).await {
        Ok(Some(bytes)) => (
            StatusCode::OK,
            [
                (CONTENT_TYPE, "application/octet-stream".to_string()),
                (
                    CONTENT_DISPOSITION,
                    format!(
                        "attachment; filename=\"run-{}.rrd\"",
                        run_id.replace(|c: char| !c.is_ascii_alphanumeric() && c != '-', "_")
                    ),
                ),
                (CACHE_CONTROL, "no-store".to_string()),
                (X_CONTENT_TYPE_OPTIONS, "nosniff".to_string()),
            ],
            bytes,
        )
            .into_response(),
        Ok(None) => not_found("No recording", &tenant),
        Err(error) => server_error(&error, &tenant),
    }
}

async fn login_form() -> Response {
    html(StatusCode::OK, login_page(None))
}

async fn login<D: DashboardData>(
    State(data): State<Arc<D>>,
    context: Context,
    Form(form): Form<LoginForm>,
) -> Response {
    context.log_in(data.as_ref(), form.key.trim(), "/").await
}

async fn logout<D: DashboardData>(State(data): State<Arc<D>>, context: Context, headers: HeaderMap) -> Response {
    if let Some(token) = token_from_headers(&headers)
        && let Err(error) = data.close_session(&token).await
    {
        return unavailable(&error);
    }
    redirect("/login", Some(clear_cookie(context.secure)))
}

/// The tenant of the request, or the response to send instead: a redirect
/// that opens a session for a valid `?key=`, the login form for an invalid
/// one, or a redirect to `/login` without an open session.
async fn authorize<D: DashboardData>(
    data: &D,
    context: &Context,
    headers: &HeaderMap,
    query: KeyQuery,
    here: String,
) -> Result<Tenant, Response> {
    if let Some(key) = query.key.map(|k| k.trim().to_string()).filter(|k| !k.is_empty()) {
        return Err(context.log_in(data, &key, &here).await);
    }
    let Some(token) = token_from_headers(headers) else {
        return Err(redirect("/login", None));
    };
    match data.session(&token).await {
        Ok(Some(tenant)) => Ok(tenant),
        Ok(None) => Err(redirect("/login", Some(clear_cookie(context.secure)))),
        Err(error) => Err(unavailable(&error)),
    }
}

/// An HTML response with the dashboard's security and caching headers.
fn html(status: StatusCode, body: String) -> Response {
    (
        status,
        [
            (CONTENT_TYPE, "text/html; charset=utf-8"),
            (CACHE_CONTROL, "no-store"),
            (CONTENT_SECURITY_POLICY, CSP),
            (X_CONTENT_TYPE_OPTIONS, "nosniff"),
            (REFERRER_POLICY, "no-referrer"),
        ],
        body,
    )
        .into_response()
}

/// 303 See Other to `location`, optionally setting a cookie.
fn redirect(location: &str, cookie: Option<String>) -> Response {
    let mut response = (StatusCode::SEE_OTHER, [(LOCATION, location.to_string())]).into_response();
    if let Some(cookie) = cookie.and_then(|c| c.parse().ok()) {
        response.headers_mut().insert(SET_COOKIE, cookie);
    }
    response
        .headers_mut()
        .insert(CACHE_CONTROL, "no-store".parse().expect("static header"));
    response
}

fn not_found(title: &str, tenant: &Tenant) -> Response {
    html(
        StatusCode::NOT_FOUND,
        message_page(
            title,
            "It does not exist or belongs to another tenant.",
            Some(&tenant.name),
        ),
    )
}

fn server_error(error: &DataSourceError, tenant: &Tenant) -> Response {
    tracing::error!(%error, tenant = %tenant.id, "dashboard page");
    html(
        StatusCode::INTERNAL_SERVER_ERROR,
        message_page(
            "Server error",
            "The dashboard could not load its data.",
            Some(&tenant.name),
        ),
    )
}

fn unavailable(error: &DataSourceError) -> Response {
    tracing::error!(%error, "dashboard authentication");
    html(
        StatusCode::SERVICE_UNAVAILABLE,
        message_page("Service unavailable", "The dashboard could not check the key.", None),
    )
}
