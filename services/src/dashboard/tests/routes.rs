//! Routes: key login by form or query, the session cookie (a session token,
//! never the key), logout, `Secure`, the limit on failed logins, tenant
//! isolation.

use std::net::SocketAddr;
use std::sync::{Arc, LazyLock};

use axum::body::Body;
use axum::extract::ConnectInfo;
use axum::http::{Request, StatusCode, header};
use tower::ServiceExt;

use super::fixture;
use crate::dashboard::view_model::Tenant;
use crate::dashboard::{COOKIE_NAME, DashboardOptions, MemoryDashboardData, MemoryTenant, router, router_with};
use crate::http::auth_failures::AuthFailures;

const KEY: &str = "ht_tenant_one";
const OTHER_KEY: &str = "ht_tenant_two";

/// One data source for all the tests, so sessions outlive a request.
static DATA: LazyLock<Arc<MemoryDashboardData>> = LazyLock::new(|| {
    let one = MemoryTenant {
        api_key: KEY.into(),
        tenant: fixture::tenant(),
        fleet: fixture::fleet().assets,
        assets: vec![fixture::asset()],
        runs: vec![fixture::run()],
    };
    let two = MemoryTenant {
        api_key: OTHER_KEY.into(),
        tenant: Tenant {
            id: "t2".into(),
            name: "Other".into(),
        },
        fleet: Vec::new(),
        assets: Vec::new(),
        runs: Vec::new(),
    };
    Arc::new(MemoryDashboardData::new(vec![one, two]))
});

fn app() -> axum::Router {
    router(DATA.clone())
}

async fn get_with_cookie(uri: &str, token: Option<&str>) -> axum::response::Response {
    let mut request = Request::get(uri);
    if let Some(token) = token {
        request = request.header(header::COOKIE, format!("{COOKIE_NAME}={token}"));
    }
    app().oneshot(request.body(Body::empty()).unwrap()).await.unwrap()
}

/// The session token of a new session opened with `key` through `?key=`.
async fn session(key: &str) -> String {
    let response = get_with_cookie(&format!("/?key={key}"), None).await;
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
    cookie_value(&response).expect("a session cookie")
}

fn set_cookie(response: &axum::response::Response) -> &str {
    response.headers()[header::SET_COOKIE].to_str().unwrap()
}

fn cookie_value(response: &axum::response::Response) -> Option<String> {
    let pair = set_cookie(response).split(';').next()?;
    let (name, value) = pair.split_once('=')?;
    (name == COOKIE_NAME && !value.is_empty()).then(|| value.to_string())
}

async fn get(uri: &str, key: Option<&str>) -> axum::response::Response {
    let token = match key {
        Some(key) => Some(session(key).await),
        None => None,
    };
    get_with_cookie(uri, token.as_deref()).await
}

async fn body(response: axum::response::Response) -> String {
    let bytes = axum::body::to_bytes(response.into_body(), 1 << 22).await.unwrap();
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn location(response: &axum::response::Response) -> &str {
    response.headers()[header::LOCATION].to_str().unwrap()
}

/// Without a session every page redirects to the login form.
#[tokio::test]
async fn pages_without_a_session_redirect_to_login() {
    for uri in ["/", "/assets/a1", "/runs/r%2F1"] {
        let response = get(uri, None).await;
        assert_eq!(response.status(), StatusCode::SEE_OTHER, "{uri}");
        assert_eq!(location(&response), "/login");
    }
    let response = get_with_cookie("/", Some("wrong")).await;
    assert_eq!(location(&response), "/login");
    assert!(set_cookie(&response).contains("Max-Age=0"));
}

/// `?key=` opens a session, stores its token (not the key) in the cookie
/// and redirects to the same page without the key; an invalid key gets the
/// login form with 401.
#[tokio::test]
async fn query_key_opens_a_session_and_drops_the_key_from_the_address() {
    let response = get_with_cookie(&format!("/assets/a1?key={KEY}"), None).await;
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
    assert_eq!(location(&response), "/assets/a1");
    let cookie = set_cookie(&response);
    assert!(cookie.contains("HttpOnly") && cookie.contains("SameSite=Strict") && !cookie.contains("Secure"));
    let token = cookie_value(&response).unwrap();
    assert!(token.starts_with("hts_") && !cookie.contains(KEY), "{cookie}");
    assert_eq!(
        get_with_cookie("/assets/a1", Some(&token)).await.status(),
        StatusCode::OK
    );
    // the key itself is no session
    assert_eq!(location(&get_with_cookie("/", Some(KEY)).await), "/login");

    let response = get_with_cookie("/?key=nope", None).await;
    assert_eq!(response.status(), StatusCode::UNAUTHORIZED);
    assert!(body(response).await.contains("That API key is not valid."));
}

/// The login form accepts the tenant's key and rejects others.
#[tokio::test]
async fn login_form_accepts_the_key() {
    let post = |key: &str| {
        Request::post("/login")
            .header(header::CONTENT_TYPE, "application/x-www-form-urlencoded")
            .body(Body::from(format!("key={key}")))
            .unwrap()
    };
    let response = app().oneshot(post(KEY)).await.unwrap();
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
    assert_eq!(location(&response), "/");
    let token = cookie_value(&response).unwrap();
    assert_eq!(get_with_cookie("/", Some(&token)).await.status(), StatusCode::OK);
    let response = app().oneshot(post("nope")).await.unwrap();
    assert_eq!(response.status(), StatusCode::UNAUTHORIZED);
}

/// With the cookie the pages render, with no-store caching and a script-free CSP.
#[tokio::test]
async fn pages_with_a_session_render() {
    let token = session(KEY).await;
    let response = get_with_cookie("/", Some(&token)).await;
    assert_eq!(response.status(), StatusCode::OK);
    assert_eq!(response.headers()[header::CACHE_CONTROL], "no-store");
    let csp = response.headers()[header::CONTENT_SECURITY_POLICY].to_str().unwrap();
    assert!(csp.starts_with("default-src 'none'") && !csp.contains("script-src"));
    assert_eq!(body(response).await.matches("<tr data-asset=").count(), 4);
    assert_eq!(
        get_with_cookie("/assets/a1", Some(&token)).await.status(),
        StatusCode::OK
    );
    assert_eq!(
        get_with_cookie("/runs/r%2F1", Some(&token)).await.status(),
        StatusCode::OK
    );
    assert_eq!(
        get_with_cookie("/assets/missing", Some(&token)).await.status(),
        StatusCode::NOT_FOUND
    );
}

/// Another tenant's session sees an empty fleet and 404 on this tenant's asset and run.
#[tokio::test]
async fn another_tenant_gets_not_found() {
    let fleet = body(get("/", Some(OTHER_KEY)).await).await;
    assert!(fleet.contains("No assets yet") && !fleet.contains("SN-1"));
    assert_eq!(get("/assets/a1", Some(OTHER_KEY)).await.status(), StatusCode::NOT_FOUND);
    assert_eq!(
        get("/runs/r%2F1", Some(OTHER_KEY)).await.status(),
        StatusCode::NOT_FOUND
    );
}

/// Logging out clears the cookie and closes the session: its token stops working.
#[tokio::test]
async fn logout_closes_the_session() {
    let token = session(KEY).await;
    let other = session(KEY).await;
    let response = app()
        .oneshot(
            Request::post("/logout")
                .header(header::COOKIE, format!("{COOKIE_NAME}={token}"))
                .body(Body::empty())
                .unwrap(),
        )
        .await
        .unwrap();
    assert_eq!(location(&response), "/login");
    assert!(set_cookie(&response).contains("Max-Age=0"));
    assert_eq!(location(&get_with_cookie("/", Some(&token)).await), "/login");
    assert_eq!(
        get_with_cookie("/", Some(&other)).await.status(),
        StatusCode::OK,
        "another session goes on"
    );
}

/// The cookie is `Secure` when the request came over TLS (the proxy says so)
/// or the service's public URL is https.
#[tokio::test]
async fn the_cookie_is_secure_over_tls() {
    let login = |forwarded: Option<&str>| {
        let mut request = Request::get(format!("/?key={KEY}"));
        if let Some(proto) = forwarded {
            request = request.header("x-forwarded-proto", proto);
        }
        request.body(Body::empty()).unwrap()
    };
    let response = app().oneshot(login(Some("https"))).await.unwrap();
    assert!(set_cookie(&response).contains("; Secure"), "{}", set_cookie(&response));
    let response = app().oneshot(login(Some("http"))).await.unwrap();
    assert!(!set_cookie(&response).contains("Secure"));
    let public_https = router_with(
        DATA.clone(),
        DashboardOptions {
            public_https: true,
            failures: None,
        },
    );
    let response = public_https.oneshot(login(None)).await.unwrap();
    assert!(set_cookie(&response).contains("; Secure"));
}

/// After too many failed logins an address gets 429 with `Retry-After`, even
/// with the right key; another address still logs in.
#[tokio::test]
async fn failed_logins_are_limited_per_address() {
    let app = router_with(
        DATA.clone(),
        DashboardOptions {
            public_https: false,
            failures: Some(Arc::new(AuthFailures::per_minute(2))),
        },
    );
    let from = |key: &str, address: &str| {
        let mut request = Request::get(format!("/?key={key}")).body(Body::empty()).unwrap();
        request
            .extensions_mut()
            .insert(ConnectInfo(address.parse::<SocketAddr>().unwrap()));
        request
    };
    for _ in 0..2 {
        let response = app.clone().oneshot(from("nope", "192.0.2.1:5000")).await.unwrap();
        assert_eq!(response.status(), StatusCode::UNAUTHORIZED);
    }
    let response = app.clone().oneshot(from(KEY, "192.0.2.1:5001")).await.unwrap();
    assert_eq!(response.status(), StatusCode::TOO_MANY_REQUESTS);
    assert!(response.headers().contains_key(header::RETRY_AFTER));
    let response = app.clone().oneshot(from(KEY, "192.0.2.2:5000")).await.unwrap();
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
}

/// The recording download needs a session like every page; a data source
/// without recordings answers it with the dashboard's 404 page.
#[tokio::test]
async fn recording_download_needs_a_session_and_a_recording() {
    let response = get("/runs/r1/recording.rrd", None).await;
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
    assert_eq!(location(&response), "/login");
    let response = get("/runs/r1/recording.rrd", Some(KEY)).await;
    assert_eq!(response.status(), StatusCode::NOT_FOUND);
    assert!(body(response).await.contains("No recording"));
}
