//! The whole report as data: what `build` returns and the Markdown, CSV and JSON forms print.

use serde::Serialize;

use super::compare::Comparison;
use super::family::Multiplicity;
use super::sweep::SweepSection;
use super::tables::{ConditionReport, Transfer};

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub conditions: Vec<ConditionReport>,
    pub(crate) comparisons: Vec<Comparison>,
    pub(crate) multiplicity: Multiplicity,
    pub(crate) transfer: Vec<Transfer>,
    /// When the conditions differ in their settings (a sweep): one row per condition.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) sweep: Option<SweepSection>,
    pub(crate) notes: Vec<String>,
}
