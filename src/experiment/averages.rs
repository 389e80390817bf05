//! Tables of per-episode averages over runs, in the layout of the reference simulator's `Avg`
//! workbook sheet: an index column, then one score column per layer (that layer's subtask).
//!
//! `cll report --curves DIR` writes one per condition; `cll check forgetting FILE` reads one
//! (ours, or the reference's `Avg` sheet saved as CSV) and computes the forgetting metrics of
//! REFERENCE-SIM §10.2 from it.

use std::path::Path;

use crate::error::{Error, Result};
use crate::fsio::{self, Kind, Replace};

/// Names accepted for the index column (first column only).
const INDEX_NAMES: [&str; 3] = ["episode", "generation", "g"];

/// Most layer columns a table may have: one per layer, and a schedule has at most this many.
/// What a table holds is then 8 bytes a value, at most this many values a row.
pub(crate) const MAX_COLUMNS: usize = crate::scenario::MAX_LAYERS;

/// Per-layer score columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Averages {
    /// The index column's name and first value (`episode` from 1 when the table has none).
    pub(crate) index: (String, usize),
    /// Column names, one per layer.
    pub(crate) layers: Vec<String>,
    /// `columns[l][g]`: the average score of layer `l`'s subtask at row `g`.
    pub(crate) columns: Vec<Vec<f64>>,
}

impl Averages {
    pub(crate) fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

fn invalid(path: &str, what: impl std::fmt::Display) -> Error {
    Error::Usage(format!("{}: {}", crate::text::clean(path), crate::text::clip(&what.to_string())))
}

/// Reads an averages table. The first row names the columns; a first column named `episode`,
/// `generation` or `g` is an index that must count up by one from 0 or 1; every other column is
/// a layer. Values are finite numbers.
pub(crate) fn read(path: &str) -> Result<Averages> {
    let text = fsio::read_text(Path::new(path), Kind::Table)?;
    parse(&text, path)
}

/// [`read`] of text already in memory; `path` names it in messages.
pub(crate) fn parse(text: &str, path: &str) -> Result<Averages> {
    // Too many columns is refused before the CSV reader copies the header (several times over).
    let first = text.split([',', '\n']).next().unwrap_or_default().trim().trim_matches('"');
    let layers = header_fields(text) - usize::from(INDEX_NAMES.contains(&first.to_lowercase().as_str()));
    if layers > MAX_COLUMNS {
        return Err(invalid(path, too_wide(layers)));
    }
    let mut reader = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(text.as_bytes());
    let (indexed, header) = {
        let names = reader.headers().map_err(|e| invalid(path, format!("line 1: {e}")))?;
        if names.iter().all(|h| h.is_empty()) {
            return Err(invalid(path, "is empty; expected a header row (an index column, then one name per layer)"));
        }
        if names.iter().all(|h| h.parse::<f64>().is_ok()) {
            return Err(invalid(
                path,
                "line 1: holds numbers; the first row names the columns (e.g. episode,refuel,takeoff_survey,survey)",
            ));
        }
        let indexed = INDEX_NAMES.contains(&names.get(0).unwrap_or_default().to_lowercase().as_str());
        let count = names.len() - usize::from(indexed);
        if count == 0 {
            return Err(invalid(path, "line 1: needs at least one layer column after the index"));
        }
        if count > MAX_COLUMNS {
            return Err(invalid(path, too_wide(count)));
        }
        (indexed, names.iter().map(str::to_string).collect::<Vec<String>>())
    };
    let layers: Vec<String> = header.iter().skip(usize::from(indexed)).cloned().collect();
    let mut columns = vec![Vec::new(); layers.len()];
    let mut first_index = None;
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| match e.kind() {
            csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
                invalid(path, format!("line {line}: {len} values, expected {expected_len} as in the header"))
            }
            _ => invalid(path, format!("line {line}: {e}")),
        })?;
        let mut cells = record.iter();
        if indexed {
            let cell = cells.next().unwrap_or_default();
            let value = number(cell).ok_or_else(|| {
                invalid(path, format!("line {line}, column {}: {cell:?} is not a whole number", header[0]))
            })?;
            let start = *first_index.get_or_insert(value);
            if !(start == 0.0 || start == 1.0) || value != start + row as f64 {
                let expected = if row == 0 { "0 or 1".to_string() } else { (start + row as f64).to_string() };
                return Err(invalid(
                    path,
                    format!(
                        "line {line}, column {}: must count up by one (expected {expected}, got {cell})",
                        header[0]
                    ),
                ));
            }
        }
        for ((name, column), cell) in layers.iter().zip(&mut columns).zip(cells) {
            let value = number(cell).ok_or_else(|| {
                invalid(path, format!("line {line}, column {name}: {cell:?} is not a number between -1e12 and 1e12"))
            })?;
            column.push(value);
        }
    }
    if columns[0].is_empty() {
        return Err(invalid(path, "has a header but no rows"));
    }
    // An index under another name would silently become a layer.
    let counts = |c: &[f64]| c.len() > 2 && c.iter().enumerate().all(|(g, v)| *v == c[0] + g as f64);
    if !indexed && counts(&columns[0]) {
        return Err(invalid(
            path,
            format!("column {} counts up by one like an index; name it episode, generation or g", layers[0]),
        ));
    }
    let index = match (indexed, first_index) {
        (true, Some(first)) => (header[0].clone(), first as usize),
        _ => ("episode".to_string(), 1),
    };
    Ok(Averages { index, layers, columns })
}

/// The fields of the first row, counted as the CSV reader splits them (a comma inside quotes is
/// part of its field), without copying any.
fn header_fields(text: &str) -> usize {
    let (mut fields, mut quoted) = (1, false);
    for byte in text.bytes() {
        match byte {
            b'"' => quoted = !quoted,
            b',' if !quoted => fields += 1,
            b'\n' if !quoted => break,
            _ => {}
        }
    }
    fields
}

fn too_wide(layers: usize) -> String {
    format!("line 1: {layers} layer columns; a table has one per layer, at most {MAX_COLUMNS} (as a schedule)")
}

/// Largest magnitude a value may have: sums and differences of averages stay exact far beyond
/// any score, and never overflow.
const MAX_VALUE: f64 = 1e12;

fn number(cell: &str) -> Option<f64> {
    cell.parse::<f64>().ok().filter(|v| v.is_finite() && v.abs() <= MAX_VALUE)
}

/// Writes `columns` (one per name) after an index column named `index.0` counting from
/// `index.1`, whole or not at all. Values are written in full precision, so that reading the file
/// back gives the same numbers.
pub(crate) fn write(
    path: &Path,
    index: (&str, usize),
    names: &[String],
    columns: &[&[f64]],
    replace: Replace,
) -> Result<()> {
    let io = |source: std::io::Error| Error::Io { context: path.display().to_string(), source };
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(std::iter::once(index.0).chain(names.iter().map(String::as_str))).map_err(|e| io(e.into()))?;
    let rows = columns.iter().map(|c| c.len()).min().unwrap_or(0);
    for g in 0..rows {
        let row = std::iter::once((index.1 + g).to_string()).chain(columns.iter().map(|c| c[g].to_string()));
        writer.write_record(row).map_err(|e| io(e.into()))?;
    }
    let bytes = writer.into_inner().map_err(|e| io(e.into_error()))?;
    fsio::write_file(path, &bytes, replace)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(text: &str) -> String {
        parse(text, "avg.csv").err().map(|e| e.to_string()).unwrap_or_default()
    }

    #[test]
    fn an_indexed_table_reads_as_layer_columns() {
        let a = parse("generation,refuel,survey\n0,0.5,0.1\n1,0.75,0.2\n", "avg.csv").ok();
        let expected = Averages {
            index: ("generation".into(), 0),
            layers: vec!["refuel".into(), "survey".into()],
            columns: vec![vec![0.5, 0.75], vec![0.1, 0.2]],
        };
        assert_eq!(a, Some(expected));
    }

    #[test]
    fn without_an_index_every_column_is_a_layer() {
        let a = parse("L1,L2\n1,2\n", "avg.csv").ok();
        assert_eq!(a.as_ref().map(|a| &a.columns), Some(&vec![vec![1.0], vec![2.0]]));
        assert_eq!(a.map(|a| a.index), Some(("episode".into(), 1)));
    }

    #[test]
    fn bad_tables_are_named_by_file_line_and_column() {
        assert_eq!(message(""), "avg.csv: is empty; expected a header row (an index column, then one name per layer)");
        assert!(message("0,1\n").starts_with("avg.csv: line 1: holds numbers"));
        assert_eq!(message("g\n0\n"), "avg.csv: line 1: needs at least one layer column after the index");
        let wide = format!("g{}\n", ",a".repeat(MAX_COLUMNS + 1));
        assert_eq!(
            message(&wide),
            "avg.csv: line 1: 65 layer columns; a table has one per layer, at most 64 (as a schedule)"
        );
        // Without an index every column is a layer; a quoted comma is part of its name.
        for extra in [0, 1] {
            let wide = format!("a{}\n", ",a".repeat(MAX_COLUMNS + extra));
            assert!(message(&wide).starts_with(&format!("avg.csv: line 1: {} layer columns", 65 + extra)));
        }
        let quoted = format!("g,\"{}\"\n0,1\n", ",".repeat(100));
        assert_eq!(parse(&quoted, "avg.csv").map(|a| a.layers.len()).ok(), Some(1));
        assert_eq!(message("g,a\n"), "avg.csv: has a header but no rows");
        assert_eq!(message("g,a\n0,x\n"), "avg.csv: line 2, column a: \"x\" is not a number between -1e12 and 1e12");
        assert_eq!(
            message("g,a\n0,NaN\n"),
            "avg.csv: line 2, column a: \"NaN\" is not a number between -1e12 and 1e12"
        );
        assert_eq!(
            message("g,a\n0,1e300\n"),
            "avg.csv: line 2, column a: \"1e300\" is not a number between -1e12 and 1e12"
        );
        assert_eq!(message("g,a\n0,1\n2,1\n"), "avg.csv: line 3, column g: must count up by one (expected 1, got 2)");
        assert_eq!(message("g,a\n5,1\n"), "avg.csv: line 2, column g: must count up by one (expected 0 or 1, got 5)");
        assert_eq!(message("g,a\n0,1,2\n"), "avg.csv: line 2: 3 values, expected 2 as in the header");
        assert_eq!(
            message("Gen,a\n0,0.1\n1,0.2\n2,0.3\n"),
            "avg.csv: column Gen counts up by one like an index; name it episode, generation or g"
        );
    }
}
