//! The dashboard at `/`: server-rendered HTML pages with SVG charts drawn
//! here (no scripts, no external resources), readable on a phone.
//!
//! Pages are pure functions of view models ([`view_model`]); a
//! [`DashboardData`] source (the service's store, [`StoreDashboardData`], or
//! [`MemoryDashboardData`])
//! fills them per tenant, and [`router`] serves them.

mod asset_page;
mod chart_frame;
mod damage_chart;
mod data_source;
mod escape;
mod fleet_page;
mod histogram_chart;
mod line_chart;
mod login_page;
mod memory_data;
mod number_format;
mod page_layout;
mod report_page;
mod router;
mod run_page;
mod scale;
mod session;
mod store_data;
mod twin_section;
pub mod view_model;

#[cfg(test)]
mod tests;

pub use asset_page::asset_page;
pub use data_source::{DashboardData, DataSourceError};
pub use escape::escape_html;
pub use fleet_page::fleet_page;
pub use login_page::login_page;
pub use memory_data::{MemoryDashboardData, MemoryTenant};
pub use report_page::{REPORT_SECTIONS, report_page};
pub use router::{DashboardOptions, router, router_with};
pub use run_page::run_page;
pub use session::COOKIE_NAME;
pub use store_data::{CHART_POINTS, RAINFLOW_BINS, StoreDashboardData, decimated, worst_hot_spot};
