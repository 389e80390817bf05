//! Drivers that run whole experiments and shape their results.

pub mod averages;
pub mod batch;
pub mod bench;
pub mod check;
pub mod curve;
pub mod figures;
pub mod progress;
pub mod report;
pub mod run;

pub use run::{RunReport, run_report};
