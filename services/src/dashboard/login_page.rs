//! The login page: the dashboard is per tenant, and a tenant's API key opens
//! it (the same key the API takes as `Authorization: Bearer KEY`).

use super::escape::escape_html;
use super::page_layout::page;

/// The login form, with an error line after a rejected key.
pub fn login_page(error: Option<&str>) -> String {
    let error = error
        .map(|e| format!(r#"<p class="error" role="alert">{}</p>"#, escape_html(e)))
        .unwrap_or_default();
    let body = format!(
        r#"<h1>Log in</h1><p>Enter your tenant's API key (<code>hydrotwin keys create --tenant NAME</code> prints one).</p>{error}<form class="login" method="post" action="/login"><label for="key">API key</label><input id="key" name="key" type="password" autocomplete="current-password" required><button type="submit">Open dashboard</button></form>"#
    );
    page("Log in", None, &body)
}

/// A page with a single message (not found, server error).
pub fn message_page(title: &str, message: &str, tenant: Option<&str>) -> String {
    let body = format!(
        r#"<h1>{}</h1><p class="notice">{}</p><p><a href="/">Back to the fleet</a></p>"#,
        escape_html(title),
        escape_html(message)
    );
    page(title, tenant, &body)
}
