//! The HTML shell of every dashboard page: viewport meta for phones, one
//! inline style sheet (no external resources, no scripts), the header with
//! the tenant and a logout button. Tables marked `cards` become one card per
//! row on narrow screens.

use super::escape::escape_html;

/// The style sheet of the dashboard.
const STYLE: &str = r#"
:root{--fg:#1b1f24;--muted:#5b6470;--line:#d5d9de;--bg:#f6f7f9;--card:#fff;--accent:#0072B2;--bad:#b3261e;--ok:#1e7d32}
*{box-sizing:border-box}
body{margin:0;font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:var(--fg);background:var(--bg)}
header{display:flex;flex-wrap:wrap;align-items:center;gap:.5rem 1rem;padding:.6rem 1rem;background:#12324a;color:#fff}
header a{color:#fff;text-decoration:none;font-weight:600}
header .tenant{margin-left:auto;opacity:.85}
header form{margin:0}
header button{background:transparent;color:#fff;border:1px solid #fff8;border-radius:4px;padding:.2rem .6rem;font:inherit}
main{max-width:1100px;margin:0 auto;padding:1rem}
h1{font-size:1.35rem;margin:.2rem 0 .8rem}
h2{font-size:1.1rem;margin:1.6rem 0 .6rem}
a{color:var(--accent)}
.facts{display:flex;flex-wrap:wrap;gap:.4rem 1.5rem;margin:0 0 1rem;padding:0;list-style:none;color:var(--muted)}
.facts strong{color:var(--fg)}
table{width:100%;border-collapse:collapse;background:var(--card);border:1px solid var(--line)}
th,td{padding:.45rem .6rem;border-bottom:1px solid var(--line);text-align:left;vertical-align:top}
th{font-size:.85rem;color:var(--muted);font-weight:600;background:#eef1f4}
td.num,th.num{text-align:right;font-variant-numeric:tabular-nums}
.status{display:inline-block;padding:0 .45rem;border-radius:999px;font-size:.85rem;background:#e4e8ec}
.status.done{background:#dff1e3;color:var(--ok)}
.status.failed{background:#fbe3e1;color:var(--bad)}
.status.running{background:#dcebf7;color:var(--accent)}
.meter{display:block;height:.35rem;margin-top:.2rem;background:#e4e8ec;border-radius:2px;overflow:hidden}
.meter span{display:block;height:100%;background:var(--accent)}
.meter.high span{background:var(--bad)}
tr.urgency-act td:first-child{box-shadow:inset 6px 0 0 #D55E00}
tr.urgency-plan td:first-child{box-shadow:inset 6px 0 0 #E69F00}
tr.urgency-fine td:first-child{box-shadow:inset 6px 0 0 #009E73}
tr.urgency-unknown td:first-child{box-shadow:inset 6px 0 0 #c9ced4}
small.urgency-act,span.urgency-act{color:#a33d00;font-weight:600}
small.urgency-plan,span.urgency-plan{color:#8a5a00;font-weight:600}
small.urgency-fine,span.urgency-fine{color:#00694d;font-weight:600}
small.urgency-unknown,.no-telemetry{color:var(--muted)}
.legend{color:var(--muted);font-size:.9rem}
table.fleet td.num{white-space:nowrap}
td code{overflow-wrap:anywhere;font-size:.85em}
.charts{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,440px),1fr));gap:1rem;margin-top:1rem}
figure.chart{margin:0;padding:.6rem;background:var(--card);border:1px solid var(--line);border-radius:6px}
figure.chart figcaption{font-weight:600;margin-bottom:.3rem}
svg.plot{display:block;width:100%;height:auto;font-size:13px}
svg.plot .grid{stroke:#e6e9ec}
svg.plot .axis{stroke:#333}
svg.plot .tick-mark{stroke:#333}
svg.plot .tick{fill:#444}
svg.plot .axis-title{fill:#222;font-weight:600}
svg.plot .series{fill:none;stroke-width:1.8;stroke-linejoin:round}
svg.plot .band{opacity:.22;stroke:none}
svg.plot .reference{stroke:#444;stroke-dasharray:3 3}
svg.plot .frame{fill:#fafbfc;stroke:var(--line)}
svg.plot .no-data{fill:var(--muted);font-size:18px}
ul.legend{display:flex;flex-wrap:wrap;gap:.2rem 1rem;margin:.4rem 0 0;padding:0;list-style:none;font-size:.9rem}
.swatch{display:inline-block;width:1.4rem;margin-right:.35rem;border-top:3px solid;vertical-align:middle}
.swatch.dashed{border-top-style:dashed}
.notice{padding:.8rem 1rem;background:var(--card);border:1px solid var(--line);border-radius:6px}
.error{color:var(--bad)}
progress{width:100%;max-width:20rem}
form.login{max-width:24rem;display:grid;gap:.6rem}
form.login input{font:inherit;padding:.5rem;border:1px solid var(--line);border-radius:4px}
form.login button{font:inherit;padding:.5rem;border:0;border-radius:4px;background:var(--accent);color:#fff}
@media (max-width:640px){
 main{padding:.6rem}
 table.cards,table.cards tbody,table.cards tr,table.cards td{display:block;width:100%}
 table.cards{border:0;background:none}
 table.cards thead{display:none}
 table.cards tr{margin:0 0 .7rem;background:var(--card);border:1px solid var(--line);border-radius:6px}
 table.cards td{display:flex;justify-content:space-between;gap:1rem;text-align:right;border-bottom:1px solid #eef0f2}
 table.cards td:last-child{border-bottom:0}
 table.cards td::before{content:attr(data-label);color:var(--muted);font-weight:600;text-align:left}
 table.cards td .meter{width:5rem}
}
"#;

/// A complete page. `tenant` shows the header's tenant name and logout button.
pub fn page(title: &str, tenant: Option<&str>, body: &str) -> String {
    let session = match tenant {
        Some(name) => format!(
            r#"<span class="tenant">{}</span><form method="post" action="/logout"><button type="submit">Log out</button></form>"#,
            escape_html(name)
        ),
        None => String::new(),
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} · Hydrotwin</title>
<style>{STYLE}</style>
</head>
<body>
<header><a href="/">Hydrotwin</a>{session}</header>
<main>
{body}
</main>
</body>
</html>
"#,
        title = escape_html(title),
    )
}

/// A table cell with its column name for the card layout of narrow screens.
pub fn cell(label: &str, class: &str, content: &str) -> String {
    let class = if class.is_empty() {
        String::new()
    } else {
        format!(r#" class="{class}""#)
    };
    format!(r#"<td data-label="{}"{class}>{content}</td>"#, escape_html(label))
}

/// A status badge of a run.
pub fn status_badge(status: super::view_model::RunStatus) -> String {
    format!(r#"<span class="status {s}">{s}</span>"#, s = status.as_str())
}

/// A thin bar showing `fraction` of `limit` used (red above 80 %).
pub fn meter(fraction: Option<f64>, limit: f64) -> String {
    match fraction {
        Some(f) if f.is_finite() && limit.is_finite() && limit > 0.0 => {
            let used = (f / limit).clamp(0.0, 1.0);
            let class = if used > 0.8 { "meter high" } else { "meter" };
            format!(
                r#"<span class="{class}"><span style="width:{:.1}%"></span></span>"#,
                used * 100.0
            )
        }
        _ => String::new(),
    }
}
