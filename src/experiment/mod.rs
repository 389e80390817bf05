//! Drivers that run whole experiments and shape their results.

pub mod atlas;
pub mod averages;
pub mod batch;
pub(crate) mod bench;
pub mod check;
pub mod curve;
pub mod explain;
pub mod figures;
pub(crate) mod form;
pub(crate) mod header;
pub(crate) mod in_order;
pub(crate) mod outcome;
mod plot;
pub(crate) mod progress;
pub mod record;
pub mod report;
pub mod report_command;
pub mod sweep;
mod sweep_figure;

pub(crate) use form::{ExplainFormat, Format, ReportFormat};
pub(crate) use header::RunHeader;
pub use outcome::Outcome;
pub use record::BatchRecord;
