//! The whole report as data: what `build` returns and the Markdown, CSV and JSON forms print.

use serde::Serialize;

use super::compare::{Comparison, Multiplicity};
use super::tables::{ConditionReport, Transfer};

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub conditions: Vec<ConditionReport>,
    pub comparisons: Vec<Comparison>,
    pub multiplicity: Multiplicity,
    pub transfer: Vec<Transfer>,
    pub notes: Vec<String>,
}
