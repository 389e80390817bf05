//! The stability–plasticity curve of a sweep: for every numeric setting the conditions vary,
//! the final task's score (above) and MFM-Even per run (below) against that setting, one line
//! per learner (and per value of any other setting that varies), each point the mean over runs
//! with its 95 % bootstrap interval as a band. LL conditions are drawn as faint reference lines:
//! along the axis when they set it too (LL ignores T, so the line is flat), across the whole
//! axis when they do not.

use plotters::prelude::*;

use super::plot::{Area, COLORS, Entry, failed, tick, with_legend};
use super::report::{Interval, Report, SweepRow, SweepSection, number, path_of};
use crate::error::Result;
use crate::named::Named;
use crate::scenario::MemoryKind;

/// Width and height of the figure: two panels above each other.
pub(crate) const SIZE: (u32, u32) = (960, 760);

/// One line of the figure: its rows in axis order, or one row drawn across the axis.
struct Line<'a> {
    label: String,
    color: RGBColor,
    reference: bool,
    /// (x, row); x is `None` for a row that does not set the axis.
    points: Vec<(Option<f64>, &'a SweepRow)>,
}

fn value(row: &SweepRow, path: &str) -> Option<f64> {
    row.condition
        .settings
        .iter()
        .find(|s| path_of(s) == path)
        .and_then(|s| s.split_once('='))
        .and_then(|(_, v)| number(v))
}

/// The settings of `row` other than `path` (and memory, which the line's style shows).
fn others(row: &SweepRow, path: &str) -> Vec<String> {
    row.settings
        .iter()
        .filter(|s| path_of(s) != path && path_of(s) != "memory" && path_of(s) != "learner")
        .cloned()
        .collect()
}

fn lines<'a>(sweep: &'a SweepSection, path: &str) -> Vec<Line<'a>> {
    let mut colors: Vec<String> = Vec::new();
    let mut out: Vec<Line<'a>> = Vec::new();
    for row in &sweep.rows {
        let c = &row.condition;
        let family =
            format!("{} {} {} {}", c.scenario, c.learner.name(), c.profile.name(), others(row, path).join(" "));
        let k = colors.iter().position(|f| *f == family).unwrap_or_else(|| {
            colors.push(family.clone());
            colors.len() - 1
        });
        let reference = c.memory == MemoryKind::Ll || c.monolithic;
        let x = value(row, path);
        let mut label = format!("{} {}", c.learner.name(), c.memory_name());
        for s in others(row, path) {
            label += &format!(" {s}");
        }
        if reference {
            label += " (reference)";
        }
        match out.iter_mut().find(|l| l.label == label && l.points.iter().all(|(px, _)| px.is_some() == x.is_some())) {
            Some(line) if x.is_some() => line.points.push((x, row)),
            _ => out.push(Line { label, color: COLORS[k % COLORS.len()], reference, points: vec![(x, row)] }),
        }
    }
    for line in &mut out {
        line.points.sort_by(|a, b| a.0.unwrap_or(0.0).total_cmp(&b.0.unwrap_or(0.0)));
    }
    out
}

/// A measure of a row: its mean and the 95 % interval of the mean.
type Measure = fn(&SweepRow) -> (f64, Option<&Interval>);

fn final_task(r: &SweepRow) -> (f64, Option<&Interval>) {
    (r.final_scores.mean, r.final_mean_95.as_ref())
}

fn mfm_even(r: &SweepRow) -> (f64, Option<&Interval>) {
    (r.mfm_even_per_run.mean, r.mfm_even_mean_95.as_ref())
}

/// One panel: `measure` of every line against the axis' values in `x_range`.
fn panel(
    area: &Area,
    lines: &[Line],
    measure: Measure,
    (path, y_desc): (&str, &str),
    x_range: (f64, f64),
) -> Result<()> {
    let values = lines.iter().flat_map(|l| l.points.iter()).flat_map(|(_, r)| {
        let (m, i) = measure(r);
        [m, i.map_or(m, |i| i.low), i.map_or(m, |i| i.high)]
    });
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * 0.08).max(1e-6);
    let span = hi - lo + 2.0 * pad;
    let x_pad = ((x_range.1 - x_range.0) * 0.05).max(1e-6);
    let (x0, x1) = (x_range.0 - x_pad, x_range.1 + x_pad);
    let mut chart = ChartBuilder::on(area)
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| tick(*x, x1 - x0))
        .y_label_formatter(&|y| tick(*y, span))
        .x_desc(path)
        .y_desc(y_desc)
        .draw()
        .map_err(failed)?;
    for line in lines {
        let (alpha, fill) = if line.reference { (0.45, 0.08) } else { (1.0, 0.15) };
        let color = line.color.mix(alpha);
        // A row without the axis' setting stands for every value of it, and so does a lone LL
        // row on the long-term-memory probability, which LL never reads.
        let across = match line.points.as_slice() {
            [(None, r)] => Some(*r),
            [(Some(_), r)] if line.reference && path == "ltm_probability" => Some(*r),
            _ => None,
        };
        let stretched: Vec<(f64, &SweepRow)> = match across {
            Some(r) => vec![(x_range.0, r), (x_range.1, r)],
            None => line.points.iter().filter_map(|(x, r)| x.map(|x| (x, *r))).collect(),
        };
        let mut band: Vec<(f64, f64)> =
            stretched.iter().map(|(x, r)| (*x, measure(r).1.map_or(measure(r).0, |i| i.high))).collect();
        band.extend(stretched.iter().rev().map(|(x, r)| (*x, measure(r).1.map_or(measure(r).0, |i| i.low))));
        chart.draw_series([Polygon::new(band, line.color.mix(fill).filled())]).map_err(failed)?;
        let means: Vec<(f64, f64)> = stretched.iter().map(|(x, r)| (*x, measure(r).0)).collect();
        chart.draw_series(LineSeries::new(means.clone(), color.stroke_width(2))).map_err(failed)?;
        if across.is_none() {
            chart.draw_series(means.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(failed)?;
        }
    }
    Ok(())
}

/// The figures of a report's sweep: `(file name, SVG)` per numeric axis.
pub(crate) fn stability_plasticity(report: &Report) -> Result<Vec<(String, String)>> {
    let Some(sweep) = &report.sweep else { return Ok(Vec::new()) };
    let mut out = Vec::new();
    for axis in sweep.axes.iter().filter(|a| a.numeric) {
        let lines = lines(sweep, &axis.path);
        let xs: Vec<f64> = axis.values.iter().filter_map(|v| number(v)).collect();
        let x_range =
            (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let final_subtask = sweep.rows.first().map_or("final task", |r| r.final_subtask.as_str());
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(failed)?;
            let mut entries: Vec<Entry> =
                lines.iter().map(|l| Entry { label: l.label.clone(), color: l.color, faint: l.reference }).collect();
            entries.push(Entry { label: "band: 95 % of the mean".into(), color: RGBColor(160, 160, 160), faint: true });
            let plot = with_legend(&root, &entries)?;
            let scenario = sweep.rows.first().map_or(String::new(), |r| r.condition.scenario.clone());
            let plot = plot
                .titled(&format!("Stability and plasticity against {}: {scenario}", axis.path), ("sans-serif", 20))
                .map_err(failed)?;
            let (top, bottom) = plot.split_vertically((SIZE.1 - 40) / 2);
            panel(&top, &lines, final_task, (&axis.path, &format!("{final_subtask} at the end")), x_range)?;
            panel(&bottom, &lines, mfm_even, (&axis.path, "MFM-Even per run"), x_range)?;
            root.present().map_err(failed)?;
        }
        let name: String =
            axis.path.chars().map(|ch| if ch.is_ascii_alphanumeric() || ch == '-' { ch } else { '_' }).collect();
        out.push((format!("stability-plasticity_{name}.svg"), svg));
    }
    Ok(out)
}
