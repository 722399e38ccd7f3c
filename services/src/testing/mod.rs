//! What the crate's own tests share: the whole service's router on a fresh
//! store with a tenant ([`TestApp`]) and in-process requests through it.
//! (The tests under `services/tests/` start the real process instead:
//! `services/tests/common`.)

mod app;
mod client;

pub(crate) use crate::server::router;
pub(crate) use app::{TestApp, message, router_on, state_on};
pub(crate) use client::{call, call_text, request};
