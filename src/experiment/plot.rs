//! What every figure shares: its size, colours, legend column and tick labels.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

pub(super) const SIZE: (u32, u32) = (960, 540);
/// Width of the legend column right of the plotted area.
pub(super) const LEGEND_WIDTH: u32 = 200;
pub(super) const COLORS: [RGBColor; 5] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

pub(super) fn failed(e: impl std::fmt::Display) -> Error {
    Error::Draw(format!("drawing a figure: {e}"))
}

/// A tick label with as many decimals as the axis' span needs, and never `-0`.
pub(super) fn tick(value: f64, span: f64) -> String {
    let decimals = if span > 0.0 { (2.0 - span.log10().floor()).clamp(0.0, 8.0) as usize } else { 2 };
    let text = format!("{value:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').into()
    } else {
        text
    }
}

/// One legend entry: its words and colour; a faint entry is the reference (LL) of a comparison.
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) faint: bool,
}

/// The plotted area, and right of it the legend's column with `entries` drawn in it.
pub(super) fn with_legend<'a>(root: &Area<'a>, entries: &[Entry]) -> Result<Area<'a>> {
    let (plot, legend) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
    for (k, e) in entries.iter().enumerate() {
        let y = 60 + 24 * k as i32;
        let color = if e.faint { e.color.mix(0.45) } else { e.color.to_rgba() };
        let width = if e.faint { 1 } else { 2 };
        legend.draw(&PathElement::new(vec![(6, y), (30, y)], color.stroke_width(width))).map_err(failed)?;
        legend.draw(&Text::new(e.label.clone(), (36, y - 7), ("sans-serif", 14))).map_err(failed)?;
    }
    Ok(plot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_never_read_minus_zero_and_keep_the_digits_the_span_needs() {
        assert_eq!(tick(-0.0, 1.0), "0.00");
        assert_eq!(tick(-0.0001, 0.5), "0.000");
        assert_eq!(tick(-0.05, 0.5), "-0.050");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(-0.00002, 0.0004), "-0.000020");
        assert_eq!(tick(1200.0, 5000.0), "1200");
    }
}
