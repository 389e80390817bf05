//! `cll atlas --figure FILE.svg`: the atlas as a picture, states (rows, most implicated first)
//! by runs (columns), each cell coloured by the share of the drop restoring that state alone
//! gave back in that run; blank where no event of the run names the state.

use plotters::prelude::*;

use super::Atlas;
use crate::error::Result;
use crate::experiment::plot::failed;

/// Most states drawn (the most implicated), and most runs.
const MAX_ROWS: usize = 40;
const MAX_COLUMNS: usize = 2000;
const CELL_HEIGHT: u32 = 16;
const LABEL_WIDTH: u32 = 260;
const LEGEND_HEIGHT: u32 = 70;
const TOP: u32 = 50;

/// The cell colour of a share: yellow at 0 through teal to dark blue at 1 (a sequential
/// scale that reads in grey too; shares beyond are clamped).
fn color(share: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 3] = [(255.0, 237.0, 160.0), (65.0, 182.0, 196.0), (8.0, 48.0, 107.0)];
    let t = if share.is_finite() { share.clamp(0.0, 1.0) } else { 0.0 } * 2.0;
    let (i, f) = if t >= 1.0 { (1, t - 1.0) } else { (0, t) };
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The SVG text of `atlas`'s figure.
pub(crate) fn figure(atlas: &Atlas) -> Result<String> {
    let rows = atlas.states.len().min(MAX_ROWS);
    let runs = atlas.runs.clamp(1, MAX_COLUMNS);
    let cell_width = (640 / runs as u32).clamp(1, 24);
    let width = LABEL_WIDTH + cell_width * runs as u32 + 40;
    let height = TOP + CELL_HEIGHT * rows.max(1) as u32 + LEGEND_HEIGHT;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width.max(900), height)).into_drawing_area();
        root.fill(&WHITE).map_err(failed)?;
        let layer = atlas.layer.map_or_else(|| "every layer".to_string(), |l| format!("layer {l}"));
        let title = format!(
            "{}: {}, {layer}, at the {} — {} runs, {} events",
            crate::text::clean(&atlas.scenario),
            crate::text::clean(&atlas.subtask),
            atlas.at,
            atlas.runs,
            atlas.events
        );
        root.draw(&Text::new(title, (10, 12), ("sans-serif", 16))).map_err(failed)?;
        let x0 = LABEL_WIDTH as i32;
        for (r, state) in atlas.states.iter().take(rows).enumerate() {
            let y = (TOP + CELL_HEIGHT * r as u32) as i32;
            let mut label = format!("{} {}", state.state, crate::text::clean(&state.state_label));
            if label.chars().count() > 36 {
                label = label.chars().take(35).collect::<String>() + "…";
            }
            root.draw(&Text::new(label, (6, y + 2), ("sans-serif", 12))).map_err(failed)?;
            for (&run, &share) in state.in_runs.iter().zip(&state.shares).filter(|(r, _)| **r < runs) {
                let x = x0 + (cell_width * run as u32) as i32;
                let cell = [(x, y), (x + cell_width as i32 - 1, y + CELL_HEIGHT as i32 - 1)];
                root.draw(&Rectangle::new(cell, color(share).filled())).map_err(failed)?;
            }
        }
        let grid_bottom = (TOP + CELL_HEIGHT * rows as u32) as i32;
        let grid = [(x0 - 1, TOP as i32 - 1), (x0 + (cell_width * runs as u32) as i32, grid_bottom)];
        root.draw(&Rectangle::new(grid, BLACK.mix(0.4))).map_err(failed)?;
        let shown = if atlas.runs > runs { format!(" (of {})", atlas.runs) } else { String::new() };
        let axis = format!("runs 0 to {}{shown} of the atlas' run list; rows: states, most implicated first", runs - 1);
        root.draw(&Text::new(axis, (x0, TOP as i32 - 18), ("sans-serif", 12))).map_err(failed)?;
        let legend_y = grid_bottom + 20;
        for k in 0..=10 {
            let x = x0 + 20 * k;
            let cell = [(x, legend_y), (x + 19, legend_y + 14)];
            root.draw(&Rectangle::new(cell, color(f64::from(k) / 10.0).filled())).map_err(failed)?;
        }
        let words = "share of the drop restoring the state alone gives back: 0 (left) to 1 (right); blank: not named";
        root.draw(&Text::new(words, (x0, legend_y + 20), ("sans-serif", 12))).map_err(failed)?;
        root.present().map_err(failed)?;
    }
    Ok(svg)
}
