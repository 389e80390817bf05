//! The cells of the report's Markdown tables: numbers, p-values, spreads over runs and
//! intervals (or why there is none).

use super::intervals::NoInterval;
use super::tables::{Interval, Summary};
use crate::text::clean;

pub(super) fn num(x: f64) -> String {
    if x.is_nan() { "–".into() } else { format!("{x:.4}") }
}

/// A number to four significant digits, so that 1.8e-5 is not printed as 0.0000.
pub(super) fn significant(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else if x == 0.0 || x.abs() >= 1e-3 {
        num(x)
    } else {
        format!("{x:.3e}")
    }
}

/// Degrees of freedom: whole ones without decimals.
pub(super) fn df_text(df: f64) -> String {
    if df == df.trunc() { format!("{df:.0}") } else { format!("{df:.1}") }
}

/// A p-value: small ones in scientific notation.
pub(super) fn p(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else if x < 1e-3 {
        format!("{x:.2e}")
    } else {
        format!("{x:.4}")
    }
}

/// `runs_mean (runs_sd)` of `s`, saying when fewer runs than `runs` gave it; one run has no SD.
pub(super) fn over_runs(s: &Summary, runs: usize, digits: usize) -> String {
    let sd = if s.n < 2 { "–".into() } else { format!("{:.digits$}", s.sd) };
    let text = if s.n == 0 { "–".into() } else { format!("{:.digits$} ({sd})", s.mean) };
    if s.n < runs { format!("{text} (n = {})", s.n) } else { text }
}

pub(super) fn interval(i: &Option<Interval>) -> String {
    i.as_ref().map_or("–".into(), |i| format!("[{}, {}]", num(i.low), num(i.high)))
}

/// An interval, or why there is none.
pub(super) fn interval_or(i: &Option<Interval>, why: &NoInterval, field: &str) -> String {
    match (i, why.get(field)) {
        (None, Some(why)) => format!("(no interval: {})", clean(why)),
        _ => interval(i),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The first note: a cell from fewer runs than its heading gives its n; one run has no SD.
    #[test]
    fn cells_from_fewer_runs_say_so_and_one_run_has_no_sd() {
        let s = |n, mean, sd| Summary { n, mean, sd };
        assert_eq!(over_runs(&s(30, 0.5, 0.1), 30, 4), "0.5000 (0.1000)");
        assert_eq!(over_runs(&s(12, 0.5, 0.1), 30, 4), "0.5000 (0.1000) (n = 12)");
        assert_eq!(over_runs(&s(1, 0.5, 0.0), 30, 4), "0.5000 (–) (n = 1)");
        assert_eq!(over_runs(&s(1, 0.5, 0.0), 1, 4), "0.5000 (–)");
        assert_eq!(over_runs(&s(0, 0.0, 0.0), 30, 4), "– (n = 0)");
        assert_eq!(over_runs(&s(30, 40876.5, 301.25), 30, 1), "40876.5 (301.2)");
    }

    #[test]
    fn small_metrics_keep_significant_digits_and_whole_df_no_decimals() {
        assert_eq!(significant(1.8e-5), "1.800e-5");
        assert_eq!((significant(0.0), significant(-0.1468)), ("0.0000".into(), "-0.1468".into()));
        assert_eq!((df_text(7.0), df_text(49.71)), ("7".into(), "49.7".into()));
    }

    #[test]
    fn p_values_small_ones_in_scientific_notation() {
        assert_eq!(p(0.0470), "0.0470");
        assert_eq!(p(3.58e-14), "3.58e-14");
        assert_eq!(p(f64::NAN), "–");
    }
}
