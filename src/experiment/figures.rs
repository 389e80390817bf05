//! `cll report --figures DIR`: SVG plots of a report: per condition, the layer-end scores of
//! every subtask (the paper's Figure 4), the run-averaged per-episode curves of every subtask
//! across all layers with the layer boundaries and 95 % bands, and the forgetting series; per CLL
//! condition and its LL condition, both conditions' curves on the same axes with their bands;
//! for a sweep, the stability–plasticity curve (`sweep_figure.rs`).
//! Legends stand in a column beside the plotted area, never on the data.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{COLORS, Entry, SIZE, failed, tick, with_legend};
use super::report::{ConditionReport, Report};
use crate::error::Result;
use crate::fsio::{self, Replace};
use crate::metrics::forgetting_series;

/// Most points a plotted series keeps.
const MAX_POINTS: usize = 2000;

/// Every `step`-th point of a series, as (episode, value), so that plots stay small.
fn thin(series: &[f64]) -> Vec<(f64, f64)> {
    let step = series.len().div_ceil(MAX_POINTS).max(1);
    series.iter().enumerate().step_by(step).map(|(g, v)| ((g + 1) as f64, *v)).collect()
}

/// Writes every figure of `report` into `dir`; returns the files written. Nothing is written if
/// any of them may not be.
pub(crate) fn write_all(report: &Report, dir: &Path, replace: Replace, inputs: &[&Path]) -> Result<Vec<String>> {
    fsio::make_dir(dir)?;
    let mut figures = Vec::new();
    for c in &report.conditions {
        let name = c.condition.slug();
        for (kind, draw) in [
            ("layer-ends", layer_ends as fn(&ConditionReport, &mut String) -> Result<()>),
            ("curves", curves),
            ("forgetting", forgetting),
        ] {
            let mut svg = String::new();
            draw(c, &mut svg)?;
            figures.push((dir.join(format!("{kind}_{name}.svg")), svg));
        }
    }
    for t in &report.transfer {
        let find = |x: &crate::experiment::report::Condition| report.conditions.iter().find(|c| c.condition == *x);
        let (Some(cll), Some(ll)) = (find(&t.cll), find(&t.ll)) else { continue };
        let mut svg = String::new();
        compared_curves(cll, ll, &mut svg)?;
        figures.push((dir.join(format!("curves_{}_vs_{}.svg", cll.condition.slug(), ll.condition.slug())), svg));
    }
    for (name, svg) in super::sweep_figure::stability_plasticity(report)? {
        figures.push((dir.join(name), svg));
    }
    let paths: Vec<_> = figures.iter().map(|(p, _)| p.clone()).collect();
    fsio::can_write_all(&paths, replace)?;
    fsio::not_an_input(&paths.iter().map(|p| p.as_path()).collect::<Vec<_>>(), inputs)?;
    for (path, svg) in &figures {
        fsio::write_file(path, svg.as_bytes(), replace)?;
    }
    Ok(paths.iter().map(|p| p.display().to_string()).collect())
}

fn layer_ends(c: &ConditionReport, svg: &mut String) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed)?;
    // The curves' order, so that a subtask has the same colour in every figure.
    let ids: Vec<String> = c.mean_curve.iter().map(|(id, _)| id.clone()).collect();
    let entries: Vec<Entry> = ids
        .iter()
        .enumerate()
        .map(|(j, id)| Entry { label: id.clone(), color: COLORS[j % COLORS.len()], faint: false })
        .collect();
    let plot = with_legend(&root, &entries)?;
    let top = c.layers.iter().flat_map(|l| l.scores.values().map(|s| s.mean + s.sd)).fold(1.0f64, f64::max);
    let mut chart = ChartBuilder::on(&plot)
        .caption(format!("Layer-end scores: {}", c.condition.label()), ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.5f64..(c.layers.len() as f64 + 0.5), 0f64..top * 1.05)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_labels(c.layers.len() * 2 + 1)
        .x_label_formatter(&|x| if x.fract().abs() < 1e-9 { format!("{x:.0}") } else { String::new() })
        .y_label_formatter(&|y| tick(*y, top))
        .x_desc("layer end")
        .y_desc("score (mean ± SD over runs)")
        .draw()
        .map_err(failed)?;
    for (j, id) in ids.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        let points: Vec<(f64, f64, f64)> = c
            .layers
            .iter()
            .filter_map(|l| l.scores.get(id).map(|s| (l.layer as f64 + (j as f64 - 1.0) * 0.08, s.mean, s.sd)))
            .collect();
        chart
            .draw_series(LineSeries::new(points.iter().map(|&(x, m, _)| (x, m)), color.stroke_width(2)))
            .map_err(failed)?;
        chart
            .draw_series(points.iter().map(|&(x, m, sd)| PathElement::new(vec![(x, m - sd), (x, m + sd)], color)))
            .map_err(failed)?;
        chart.draw_series(points.iter().map(|&(x, m, _)| Circle::new((x, m), 4, color.filled()))).map_err(failed)?;
    }
    root.present().map_err(failed)
}

fn boundaries(c: &ConditionReport) -> Vec<f64> {
    let mut end = 0;
    let mut out = Vec::new();
    for l in c.layer_lengths.iter().take(c.layer_lengths.len().saturating_sub(1)) {
        end += l;
        out.push(end as f64);
    }
    out
}

/// A curve and its 95 % band, as thinned points.
struct Banded<'a> {
    mean: &'a [f64],
    half_width: &'a [f64],
}

impl Banded<'_> {
    fn band(&self) -> Vec<(f64, f64)> {
        let at = |sign: f64| -> Vec<f64> {
            self.mean
                .iter()
                .enumerate()
                .map(|(g, m)| m + sign * self.half_width.get(g).copied().unwrap_or(0.0))
                .collect()
        };
        let mut points = thin(&at(1.0));
        points.extend(thin(&at(-1.0)).into_iter().rev());
        points
    }
}

/// The curves of the conditions `shown` (each with whether it is the faint reference) on one
/// chart titled `title`.
fn draw_curves(shown: &[(&ConditionReport, bool)], title: String, svg: &mut String) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed)?;
    let Some(&(first, _)) = shown.first() else { return root.present().map_err(failed) };
    let mut entries = Vec::new();
    for &(c, faint) in shown {
        for (j, (id, _)) in c.mean_curve.iter().enumerate() {
            let label = if shown.len() > 1 { format!("{id} {}", c.condition.memory_name()) } else { id.clone() };
            entries.push(Entry { label, color: COLORS[j % COLORS.len()], faint });
        }
    }
    entries.push(Entry { label: "band: 95 % over runs".into(), color: RGBColor(160, 160, 160), faint: true });
    let plot = with_legend(&root, &entries)?;
    let episodes = first.mean_curve.first().map_or(1, |(_, s)| s.len()).max(1) as f64;
    let top = shown
        .iter()
        .flat_map(|(c, _)| c.mean_curve.iter().zip(&c.curve_band))
        .flat_map(|((_, s), h)| s.iter().zip(h).map(|(m, h)| m + h))
        .fold(1.0f64, f64::max);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..episodes, 0f64..top * 1.05)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| tick(*y, top))
        .x_desc("episode")
        .y_desc("score, mean over runs")
        .draw()
        .map_err(failed)?;
    for x in boundaries(first) {
        chart.draw_series(LineSeries::new([(x, 0.0), (x, top * 1.05)], BLACK.mix(0.4))).map_err(failed)?;
    }
    for &(c, faint) in shown {
        for (j, ((_, mean), half_width)) in c.mean_curve.iter().zip(&c.curve_band).enumerate() {
            let color = COLORS[j % COLORS.len()];
            let banded = Banded { mean, half_width };
            chart.draw_series([Polygon::new(banded.band(), color.mix(0.15).filled())]).map_err(failed)?;
            let line = if faint { color.mix(0.45).stroke_width(1) } else { color.stroke_width(1) };
            chart.draw_series(LineSeries::new(thin(mean), line)).map_err(failed)?;
        }
    }
    root.present().map_err(failed)
}

fn curves(c: &ConditionReport, svg: &mut String) -> Result<()> {
    draw_curves(&[(c, false)], format!("Scores per episode, mean over runs: {}", c.condition.label()), svg)
}

/// CLL and LL on the same axes: CLL's lines full, LL's faint.
fn compared_curves(cll: &ConditionReport, ll: &ConditionReport, svg: &mut String) -> Result<()> {
    let title = format!("{} against {}", cll.condition.label(), ll.condition.memory_name());
    draw_curves(&[(cll, false), (ll, true)], title, svg)
}

fn forgetting(c: &ConditionReport, svg: &mut String) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed)?;
    let f = forgetting_series(&c.layer_curves().unwrap_or_default());
    let all = [
        ("MFM-Even", &f.mfm_even),
        ("DFM-Even", &f.dfm_even),
        ("MFM-50", &f.mfm_50),
        ("DFM-50", &f.dfm_50),
        ("PD", &f.pd),
    ];
    let entries: Vec<Entry> = all
        .iter()
        .enumerate()
        .map(|(j, (name, _))| Entry { label: name.to_string(), color: COLORS[j % COLORS.len()], faint: false })
        .collect();
    let plot = with_legend(&root, &entries)?;
    let (lo, hi) =
        all.iter().flat_map(|(_, s)| s.iter().copied()).fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let episodes = f.pd.len().max(1) as f64;
    let pad = ((hi - lo) * 0.05).max(1e-6);
    let span = hi - lo + 2.0 * pad;
    let mut chart = ChartBuilder::on(&plot)
        .caption(format!("Forgetting series (run-averaged): {}", c.condition.label()), ("sans-serif", 20))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..episodes, (lo - pad)..(hi + pad))
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| tick(*y, span))
        .x_desc("episode")
        .draw()
        .map_err(failed)?;
    for x in boundaries(c) {
        chart.draw_series(LineSeries::new([(x, lo - pad), (x, hi + pad)], BLACK.mix(0.4))).map_err(failed)?;
    }
    for (j, (_, series)) in all.iter().enumerate() {
        chart.draw_series(LineSeries::new(thin(series), COLORS[j % COLORS.len()])).map_err(failed)?;
    }
    root.present().map_err(failed)
}
