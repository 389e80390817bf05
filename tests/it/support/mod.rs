//! Helpers the test modules share.

pub mod original_configs;
pub mod small_config;
