//! Routes: key login by form or query, the session cookie, tenant isolation.

use std::sync::Arc;

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use tower::ServiceExt;

use super::fixture;
use crate::dashboard::view_model::Tenant;
use crate::dashboard::{COOKIE_NAME, MemoryDashboardData, MemoryTenant, router};

const KEY: &str = "ht_tenant_one";
const OTHER_KEY: &str = "ht_tenant_two";

fn app() -> axum::Router {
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
    router(Arc::new(MemoryDashboardData {
        tenants: vec![one, two],
    }))
}

async fn get(uri: &str, key: Option<&str>) -> axum::response::Response {
    let mut request = Request::get(uri);
    if let Some(key) = key {
        request = request.header(header::COOKIE, format!("{COOKIE_NAME}={key}"));
    }
    app().oneshot(request.body(Body::empty()).unwrap()).await.unwrap()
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
    let response = get("/", Some("wrong")).await;
    assert_eq!(location(&response), "/login");
    assert!(
        response.headers()[header::SET_COOKIE]
            .to_str()
            .unwrap()
            .contains("Max-Age=0")
    );
}

/// `?key=` stores the cookie and redirects to the same page without the key;
/// an invalid key gets the login form with 401.
#[tokio::test]
async fn query_key_sets_the_cookie_and_drops_the_key_from_the_address() {
    let response = get(&format!("/assets/a1?key={KEY}"), None).await;
    assert_eq!(response.status(), StatusCode::SEE_OTHER);
    assert_eq!(location(&response), "/assets/a1");
    let cookie = response.headers()[header::SET_COOKIE].to_str().unwrap();
    assert!(cookie.starts_with(&format!("{COOKIE_NAME}={KEY};")) && cookie.contains("HttpOnly"));

    let response = get("/?key=nope", None).await;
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
    assert!(response.headers().contains_key(header::SET_COOKIE));
    let response = app().oneshot(post("nope")).await.unwrap();
    assert_eq!(response.status(), StatusCode::UNAUTHORIZED);
}

/// With the cookie the pages render, with no-store caching and a script-free CSP.
#[tokio::test]
async fn pages_with_a_session_render() {
    let response = get("/", Some(KEY)).await;
    assert_eq!(response.status(), StatusCode::OK);
    assert_eq!(response.headers()[header::CACHE_CONTROL], "no-store");
    let csp = response.headers()[header::CONTENT_SECURITY_POLICY].to_str().unwrap();
    assert!(csp.starts_with("default-src 'none'") && !csp.contains("script-src"));
    assert_eq!(body(response).await.matches("<tr data-asset=").count(), 4);
    assert_eq!(get("/assets/a1", Some(KEY)).await.status(), StatusCode::OK);
    assert_eq!(get("/runs/r%2F1", Some(KEY)).await.status(), StatusCode::OK);
    assert_eq!(get("/assets/missing", Some(KEY)).await.status(), StatusCode::NOT_FOUND);
}

/// Another tenant's key sees an empty fleet and 404 on this tenant's asset and run.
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

/// Logging out clears the cookie.
#[tokio::test]
async fn logout_clears_the_cookie() {
    let response = app()
        .oneshot(Request::post("/logout").body(Body::empty()).unwrap())
        .await
        .unwrap();
    assert_eq!(location(&response), "/login");
    assert!(
        response.headers()[header::SET_COOKIE]
            .to_str()
            .unwrap()
            .contains("Max-Age=0")
    );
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
