//! Drivers that run whole experiments and shape their results.

pub mod atlas;
pub mod averages;
pub mod batch;
pub mod bench;
pub mod check;
pub mod curve;
pub mod explain;
pub mod figures;
pub mod form;
pub mod header;
pub mod in_order;
pub mod outcome;
mod plot;
pub mod progress;
pub mod record;
pub mod report;
pub mod report_command;
pub mod sweep;
mod sweep_figure;

pub use form::{ExplainFormat, Format, ReportFormat};
pub use header::RunHeader;
pub use outcome::Outcome;
pub use record::BatchRecord;
