//! Drivers that run whole experiments and shape their results.

pub mod run;

pub use run::{RunReport, run_report};
