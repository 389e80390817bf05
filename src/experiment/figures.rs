//! `cll report --figures DIR`: SVG plots of a report: per condition, the layer-end scores of
//! every subtask (the paper's Figure 4), the run-averaged per-episode curves of every subtask
//! across all layers with the layer boundaries, and the forgetting series.

use std::path::Path;

use plotters::prelude::*;

use super::report::{ConditionReport, Report};
use crate::error::{Error, Result};
use crate::fsio::{self, Replace};
use crate::metrics::forgetting_series;

const SIZE: (u32, u32) = (960, 540);
const COLORS: [RGBColor; 4] =
    [RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(31, 119, 180), RGBColor(148, 103, 189)];
/// Most points a plotted series keeps.
const MAX_POINTS: usize = 2000;

fn failed(e: impl std::fmt::Display) -> Error {
    Error::Failed(format!("drawing a figure: {e}"))
}

/// Every `step`-th point of a series, as (episode, value), so that plots stay small.
fn thin(series: &[f64]) -> Vec<(f64, f64)> {
    let step = series.len().div_ceil(MAX_POINTS).max(1);
    series.iter().enumerate().step_by(step).map(|(g, v)| ((g + 1) as f64, *v)).collect()
}

/// Writes every figure of `report` into `dir`; returns the files written. Nothing is written if
/// any of them may not be.
pub fn write_all(report: &Report, dir: &Path, replace: Replace, inputs: &[&Path]) -> Result<Vec<String>> {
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
    let top = c.layers.iter().flat_map(|l| l.scores.values().map(|s| s.mean + s.sd)).fold(1.0f64, f64::max);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Layer-end scores: {}", c.condition.label()), ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0.5f64..(c.layers.len() as f64 + 0.5), 0f64..top * 1.05)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_labels(c.layers.len() * 2 + 1)
        .x_label_formatter(&|x| if x.fract().abs() < 1e-9 { format!("{x:.0}") } else { String::new() })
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
            .map_err(failed)?
            .label(id.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        chart
            .draw_series(points.iter().map(|&(x, m, sd)| PathElement::new(vec![(x, m - sd), (x, m + sd)], color)))
            .map_err(failed)?;
        chart.draw_series(points.iter().map(|&(x, m, _)| Circle::new((x, m), 4, color.filled()))).map_err(failed)?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(failed)?;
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

fn curves(c: &ConditionReport, svg: &mut String) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed)?;
    let episodes = c.mean_curve.first().map_or(1, |(_, s)| s.len()).max(1) as f64;
    let top = c.mean_curve.iter().flat_map(|(_, s)| s.iter().copied()).fold(1.0f64, f64::max);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Scores per episode, mean over runs: {}", c.condition.label()), ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0f64..episodes, 0f64..top * 1.05)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| format!("{x:.0}"))
        .x_desc("episode")
        .y_desc("score")
        .draw()
        .map_err(failed)?;
    for x in boundaries(c) {
        chart.draw_series(LineSeries::new([(x, 0.0), (x, top * 1.05)], BLACK.mix(0.4))).map_err(failed)?;
    }
    for (j, (id, series)) in c.mean_curve.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        chart
            .draw_series(LineSeries::new(thin(series), color))
            .map_err(failed)?
            .label(id.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(failed)?;
    root.present().map_err(failed)
}

fn forgetting(c: &ConditionReport, svg: &mut String) -> Result<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed)?;
    let f = forgetting_series(&c.layer_curves().unwrap_or_default());
    let all = [("MFM-Even", &f.mfm_even), ("DFM-Even", &f.dfm_even), ("MFM-50", &f.mfm_50), ("PD", &f.pd)];
    let (lo, hi) =
        all.iter().flat_map(|(_, s)| s.iter().copied()).fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let episodes = f.pd.len().max(1) as f64;
    let pad = ((hi - lo) * 0.05).max(1e-6);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Forgetting series (run-averaged): {}", c.condition.label()), ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..episodes, (lo - pad)..(hi + pad))
        .map_err(failed)?;
    chart.configure_mesh().x_label_formatter(&|x| format!("{x:.0}")).x_desc("episode").draw().map_err(failed)?;
    for x in boundaries(c) {
        chart.draw_series(LineSeries::new([(x, lo - pad), (x, hi + pad)], BLACK.mix(0.4))).map_err(failed)?;
    }
    for (j, (name, series)) in all.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        chart
            .draw_series(LineSeries::new(thin(series), color))
            .map_err(failed)?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(failed)?;
    root.present().map_err(failed)
}
