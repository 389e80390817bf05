//! Drivers that run whole experiments and shape their results.

pub mod bench;
pub mod check;
pub mod run;

pub use run::{RunReport, run_report};
