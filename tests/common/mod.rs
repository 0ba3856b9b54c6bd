//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod energy;
#[cfg(feature = "app")]
pub mod synthetic;
