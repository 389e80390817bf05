//! A handout's figure: the score curves of one of a lesson's runs up to a moment, as SVG
//! (plotters, as the report's figures), the layer ends marked. Text frames draw the curves in
//! braille dots, too coarse for print; the figure is the same curves at print resolution.

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::lab::Lab;

const SIZE: (u32, u32) = (900, 420);
const COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];
/// Most points a curve keeps.
const MAX_POINTS: usize = 2000;

fn failed(e: impl std::fmt::Display) -> Error {
    Error::Draw(format!("drawing a handout's figure: {e}"))
}

/// The curves of every subtask of `lab` so far, titled `title`.
pub(crate) fn scores_svg(lab: &Lab, title: &str) -> Result<String> {
    let snap = lab.snapshot();
    let curve = snap.curve;
    let episodes = curve.len();
    let subtasks = &snap.info.subtasks;
    let top = (0..subtasks.len())
        .flat_map(|j| curve.series(j))
        .chain(subtasks.iter().map(|s| s.max))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(failed)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..(episodes.max(1) as f64), 0f64..top * 1.05)
            .map_err(failed)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|x| format!("{x:.0}"))
            .x_desc("episode (from 0)")
            .y_desc("score")
            .draw()
            .map_err(failed)?;
        for end in snap.layer_ends.iter().filter(|e| (e.end_episode as usize) < episodes) {
            let x = end.end_episode as f64;
            chart.draw_series(LineSeries::new([(x, 0.0), (x, top * 1.05)], BLACK.mix(0.35))).map_err(failed)?;
        }
        let step = episodes.div_ceil(MAX_POINTS).max(1);
        for (j, subtask) in subtasks.iter().enumerate() {
            let color = COLORS[j % COLORS.len()];
            let points: Vec<(f64, f64)> =
                curve.series(j).enumerate().step_by(step).map(|(e, v)| (e as f64, v)).collect();
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(failed)?
                .label(subtask.id)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(failed)?;
        root.present().map_err(failed)?;
    }
    Ok(svg)
}
