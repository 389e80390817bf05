//! `cll check forgetting`: the forgetting metrics of a table of per-episode averages, printed
//! like the reference's "AVG X" / "STD X" lines.

use std::path::Path;

use crate::error::Result;
use crate::experiment::averages::{self, Averages};
use crate::metrics::{ForgettingSeries, ForgettingSummary, forgetting_series};

/// The forgetting metrics of a table of per-episode averages.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ForgettingCheck {
    pub layers: Vec<String>,
    pub rows: usize,
    /// Mean and population SD over the rows of every series.
    pub summary: ForgettingSummary,
    #[serde(skip)]
    pub series: ForgettingSeries,
}

pub fn forgetting_of(averages: &Averages) -> ForgettingCheck {
    let series = forgetting_series(&averages.columns);
    ForgettingCheck {
        layers: averages.layers.clone(),
        rows: averages.rows(),
        summary: ForgettingSummary::of(&series),
        series,
    }
}

impl ForgettingCheck {
    /// Writes the per-row series of every metric as CSV, indexed like the table they came from.
    pub fn write_series(&self, table: &Averages, path: &Path, replace: crate::fsio::Replace) -> Result<()> {
        let (names, columns): (Vec<String>, Vec<&[f64]>) =
            self.series.named().into_iter().map(|(name, s)| (name.replace(' ', "_"), s)).unzip();
        averages::write(path, (table.index.0.as_str(), table.index.1), &names, &columns, replace)
    }

    /// One line per metric, in full precision (the reference prints full doubles).
    pub fn to_text(&self, file: &str) -> String {
        let mut out = format!(
            "{}: {} layers ({}), {} rows\n{:<9} {:>24} {:>24}\n",
            crate::text::clean(file),
            self.layers.len(),
            crate::text::clean(&self.layers.join(", ")),
            self.rows,
            "metric",
            "AVG (mean over rows)",
            "STD (population SD)"
        );
        for (name, m) in self.summary.named() {
            out += &format!("{name:<9} {:>24} {:>24}\n", m.mean, m.sd);
        }
        out
    }
}
