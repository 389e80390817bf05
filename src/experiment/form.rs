//! The forms a command's output takes, by the names `--format` gives them.

/// A run's scores, a check's verdict: text to read, or JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
}

crate::named!(Format, "format", Format::Text => "text", Format::Json => "json");

/// An explanation, an atlas or a sweep's table: a Markdown document, or JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExplainFormat {
    Md,
    Json,
}

crate::named!(ExplainFormat, "format", ExplainFormat::Md => "md", ExplainFormat::Json => "json");

/// A report: a Markdown document, its tables as CSV, or JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportFormat {
    Md,
    Csv,
    Json,
}

crate::named!(ReportFormat, "format", ReportFormat::Md => "md", ReportFormat::Csv => "csv", ReportFormat::Json => "json");
