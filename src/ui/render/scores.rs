//! The Scores panel: every subtask's score after every episode of the run, as a fraction of its
//! highest score, with the layer ends drawn and forgetting events marked.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::{PanelFrame, block};
use crate::ui::theme::Theme;
use crate::ui::view::RunView;

/// Each subtask's marker, so that curves differ in shape as well as colour.
const MARKERS: [(Marker, &str); 3] = [(Marker::Dot, "•"), (Marker::Bar, "▄"), (Marker::Braille, "⣿")];

/// Where forgetting events are drawn: a strip above the curves.
const EVENT_ROW: f64 = 1.08;

pub fn draw(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, theme: Theme) {
    let model = &run.scores;
    let legend: Vec<Span<'static>> = model
        .subtasks
        .iter()
        .zip(&model.latest)
        .enumerate()
        .flat_map(|(j, (id, latest))| {
            let symbol = MARKERS[j % MARKERS.len()].1;
            // Long ids are cut, so all three fit an 80-column screen.
            let id = if id.chars().count() > 8 {
                format!("{}…", id.chars().take(7).collect::<String>())
            } else {
                id.clone()
            };
            [Span::styled(format!("{symbol}{id} "), theme.subtask(j)), Span::raw(format!("{latest} "))]
        })
        .collect();
    // The events count goes in the title, so a short panel keeps its rows for the curves.
    let note = match model.events.len() {
        0 => model.layer.clone(),
        n => format!("{} · ▀ {n} forgetting", model.layer),
    };
    let block = block(&pf, &note, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let events_line = u16::from(inner.height >= 8);
    let [legend_area, chart_area, events_area] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(0), Constraint::Length(events_line)]).areas(inner);
    frame.render_widget(Paragraph::new(Line::from(legend)), legend_area);

    let boundaries: Vec<[(f64, f64); 2]> = model.boundaries.iter().map(|&x| [(x, 0.0), (x, 1.0)]).collect();
    let events: Vec<(f64, f64)> = model.events.iter().map(|&(x, _, _)| (x, EVENT_ROW)).collect();
    let mut datasets: Vec<Dataset<'_>> = boundaries
        .iter()
        .map(|line| {
            Dataset::default().marker(Marker::Braille).graph_type(GraphType::Line).style(theme.dim()).data(line)
        })
        .collect();
    for (j, series) in model.series.iter().enumerate() {
        datasets.push(
            Dataset::default()
                .marker(MARKERS[j % MARKERS.len()].0)
                .graph_type(GraphType::Line)
                .style(theme.subtask(j))
                .data(series),
        );
    }
    datasets.push(
        Dataset::default()
            .marker(Marker::HalfBlock)
            .graph_type(GraphType::Scatter)
            .style(theme.warning())
            .data(&events),
    );
    let total = model.total_episodes.max(1.0);
    let wide = chart_area.width >= 40 && chart_area.height >= 6;
    let mut x_axis = Axis::default().bounds([0.0, total]).style(theme.dim());
    let mut y_axis = Axis::default().bounds([0.0, EVENT_ROW]).style(theme.dim());
    if wide {
        x_axis = x_axis.labels(["0".to_string(), format!("{:.0}", total / 2.0), format!("{total:.0} episodes")]);
        y_axis = y_axis.labels(["0", "½", "max"]);
    }
    frame.render_widget(Chart::new(datasets).x_axis(x_axis).y_axis(y_axis), chart_area);

    if events_line == 0 {
        return;
    }
    let text = match model.events.last() {
        None => Span::styled("no forgetting event yet (a score below its best by over 10 % of its range)", theme.dim()),
        Some(&(x, j, fraction)) => Span::styled(
            format!(
                "▀ {} forgetting event{}; latest ep {x} {} at {:.0} % of max (n / N to visit)",
                model.events.len(),
                if model.events.len() == 1 { "" } else { "s" },
                model.subtasks.get(j).map_or("?", String::as_str),
                fraction * 100.0
            ),
            theme.warning(),
        ),
    };
    frame.render_widget(Paragraph::new(Line::from(text)), events_area);
}
