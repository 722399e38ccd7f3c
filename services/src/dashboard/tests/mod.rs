//! Tests of the dashboard's charts, pages and routes.

mod charts;
mod fixture;
mod pages;
mod routes;
mod store_data;
