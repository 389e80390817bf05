//! `cll check forgetting`: the forgetting metrics of a table of per-episode averages, printed
//! like the reference's "AVG X" / "STD X" lines.
//!
//! Only the table's numbers are held (8 bytes a value, [`averages::MAX_COLUMNS`] layers at
//! most): the per-row series are computed as they are summed or written, never kept.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::experiment::averages::Averages;
use crate::metrics::{ForgettingSummary, METRIC_NAMES, forgetting_rows};

/// The forgetting metrics of a table of per-episode averages.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub(crate) struct ForgettingCheck {
    pub(crate) layers: Vec<String>,
    pub(crate) rows: usize,
    /// Mean and population SD over the rows of every series.
    pub(crate) summary: ForgettingSummary,
}

pub(crate) fn forgetting_of(averages: &Averages) -> ForgettingCheck {
    ForgettingCheck {
        layers: averages.layers.clone(),
        rows: averages.rows(),
        summary: ForgettingSummary::of_rows(|| forgetting_rows(&averages.columns)),
    }
}

impl ForgettingCheck {
    /// Writes the per-row series of every metric as CSV, indexed like the table they came from,
    /// a row at a time; the file appears whole or not at all.
    pub(crate) fn write_series(&self, table: &Averages, path: &Path, replace: crate::fsio::Replace) -> Result<()> {
        let file = path.display().to_string();
        let io = |e: std::io::Error| Error::io(&file)(e);
        let mut out = csv::Writer::from_writer(std::io::BufWriter::new(crate::fsio::create(path, replace)?));
        let names = METRIC_NAMES.map(|name| name.replace(' ', "_"));
        let header = std::iter::once(table.index.0.as_str()).chain(names.iter().map(String::as_str));
        out.write_record(header).map_err(|e| io(e.into()))?;
        for (g, row) in forgetting_rows(&table.columns).enumerate() {
            let cells = std::iter::once((table.index.1 + g).to_string()).chain(row.iter().map(f64::to_string));
            out.write_record(cells).map_err(|e| io(e.into()))?;
        }
        let mut buffered = out.into_inner().map_err(|e| io(e.into_error()))?;
        buffered.flush().map_err(io)?;
        buffered.into_inner().map_err(|e| io(e.into_error()))?.commit()
    }

    /// One line per metric, in full precision (the reference prints full doubles).
    pub(crate) fn to_text(&self, file: &str) -> String {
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
