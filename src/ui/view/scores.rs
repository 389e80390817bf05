//! The Scores panel: every subtask's score after every episode of the run, as a fraction of its
//! highest score, with the layer ends drawn and forgetting events marked.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit};
use crate::text::clean;

/// Most points a score series keeps (the chart is never wider).
const MAX_POINTS: usize = 400;
/// Each subtask's marker, so that curves differ in shape as well as colour.
const MARKERS: [(Marker, &str); 3] = [(Marker::Dot, "•"), (Marker::Bar, "▄"), (Marker::Braille, "⣿")];
/// Where forgetting events are drawn: a strip above the curves.
const EVENT_ROW: f64 = 1.08;

#[derive(Clone, Debug, PartialEq)]
pub struct ScoresPanel {
    pub frame: PanelFrame,
    /// Subtask ids, in curve order.
    pub(crate) subtasks: Vec<String>,
    /// Per subtask, (episode, score as a fraction of the subtask's highest).
    pub(crate) series: Vec<Vec<(f64, f64)>>,
    /// Episodes at which a layer ends (planned, from the schedule and the layers run so far).
    pub(crate) boundaries: Vec<f64>,
    /// (episode, subtask, fraction) of every forgetting event.
    pub(crate) events: Vec<(f64, usize, f64)>,
    /// The latest event in words.
    pub(crate) latest_event: Option<String>,
    pub(crate) total_episodes: f64,
    /// The running layer, as `L2 Take-off and survey`.
    pub(crate) layer: String,
    /// The latest recorded score of every subtask, as shown (raw counts for LO*TZ).
    pub latest: Vec<String>,
    /// The subtask whose latest score is a Q-learning training episode's, marked `~`.
    pub scored_in_training: Option<usize>,
}

impl ScoresPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        let snap = &input.snap;
        let curve = snap.curve;
        let subtasks = &snap.info.subtasks;
        let len = curve.len();
        let bucket = len.div_ceil(MAX_POINTS).max(1);
        let series = subtasks
            .iter()
            .enumerate()
            .map(|(j, st)| {
                let scale = if st.max > 0.0 { st.max } else { 1.0 };
                curve
                    .series(j)
                    .enumerate()
                    .filter(|(i, _)| (i + 1) % bucket == 0 || i + 1 == len)
                    .map(|(i, v)| ((i + 1) as f64, v / scale))
                    .collect()
            })
            .collect();
        // Layer ends so far, then the planned ends of the layers still to run, up to the first
        // layer that may halt early (its end is not known in advance).
        let mut boundaries: Vec<f64> = snap.layer_ends.iter().map(|e| e.end_episode as f64).collect();
        let mut end = snap.layer_ends.last().map_or(0, |e| e.end_episode);
        let mut open_ended = false;
        for plan in snap.setup.layers.iter().skip(snap.layer_ends.len()) {
            if plan.halt_at.is_some() {
                open_ended = true;
                break;
            }
            end += plan.episodes;
            boundaries.push(end as f64);
        }
        if !open_ended {
            boundaries.pop();
        }
        let total = if open_ended { (end as f64).max((len as f64 * 1.25).ceil()).max(10.0) } else { end as f64 };
        let latest = match len.checked_sub(1) {
            Some(last) => curve
                .episode(last)
                .iter()
                .zip(subtasks)
                .map(|(v, st)| if st.integral { format!("{v:.0}") } else { format!("{v:.3}") })
                .collect(),
            None => vec!["-".to_string(); subtasks.len()],
        };
        Self {
            frame,
            subtasks: subtasks.iter().map(|s| s.id.to_string()).collect(),
            series,
            boundaries,
            events: input
                .events
                .iter()
                .map(|e| {
                    let max = subtasks.get(e.subtask).map_or(1.0, |s| if s.max > 0.0 { s.max } else { 1.0 });
                    ((e.drop.episode + 1) as f64, e.subtask, e.drop.score / max)
                })
                .collect(),
            latest_event: input.events.last().map(|e| e.describe(subtasks.get(e.subtask))),
            total_episodes: total,
            layer: snap
                .setup
                .layers
                .get(snap.position.layer)
                .map_or(String::new(), |l| format!("L{} {}", snap.position.layer + 1, clean(&l.name))),
            latest,
            scored_in_training: snap.scored_in_training,
        }
    }
}

impl Widget for &ScoresPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        let legend: Vec<Span<'static>> = self
            .subtasks
            .iter()
            .zip(&self.latest)
            .enumerate()
            .flat_map(|(j, (id, latest))| {
                let symbol = MARKERS[j % MARKERS.len()].1;
                // Long ids are cut, so all three fit an 80-column screen.
                let id = if id.chars().count() > 8 {
                    format!("{}…", id.chars().take(7).collect::<String>())
                } else {
                    id.clone()
                };
                let source = if self.scored_in_training == Some(j) { "~" } else { "" };
                [Span::styled(format!("{symbol}{id} "), theme.subtask(j)), Span::raw(format!("{latest}{source} "))]
            })
            .collect();
        // The events count goes in the title, so a short panel keeps its rows for the curves.
        let note = match self.events.len() {
            0 => self.layer.clone(),
            n => format!("{} · ▀ {n} forgetting", self.layer),
        };
        let inner = self.frame.draw(&note, area, buf);
        let events_line = u16::from(inner.height >= 8);
        let [legend_area, chart_area, events_area] =
            Layout::vertical([Constraint::Length(1), Constraint::Min(0), Constraint::Length(events_line)]).areas(inner);
        Paragraph::new(Line::from(legend)).render(legend_area, buf);

        let boundaries: Vec<[(f64, f64); 2]> = self.boundaries.iter().map(|&x| [(x, 0.0), (x, 1.0)]).collect();
        let events: Vec<(f64, f64)> = self.events.iter().map(|&(x, _, _)| (x, EVENT_ROW)).collect();
        let mut datasets: Vec<Dataset<'_>> = boundaries
            .iter()
            .map(|line| {
                Dataset::default().marker(Marker::Braille).graph_type(GraphType::Line).style(theme.dim()).data(line)
            })
            .collect();
        for (j, series) in self.series.iter().enumerate() {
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
        let total = self.total_episodes.max(1.0);
        let wide = chart_area.width >= 40 && chart_area.height >= 6;
        let mut x_axis = Axis::default().bounds([0.0, total]).style(theme.dim());
        let mut y_axis = Axis::default().bounds([0.0, EVENT_ROW]).style(theme.dim());
        if wide {
            x_axis = x_axis.labels(["0".to_string(), format!("{:.0}", total / 2.0), format!("{total:.0} episodes")]);
            y_axis = y_axis.labels(["0", "½", "max"]);
        }
        Chart::new(datasets).x_axis(x_axis).y_axis(y_axis).render(chart_area, buf);

        if events_line == 0 {
            return;
        }
        // A line wider than the panel is cut with a mark, never mid-word without one.
        let width = usize::from(events_area.width);
        let cut = |text: &str| if text.chars().count() <= width { text.to_string() } else { fit(text, width) };
        let text = match &self.latest_event {
            None => Span::styled(
                cut("no forgetting event yet (a learned subtask 10 % of its range below its best, 5 episodes)"),
                theme.dim(),
            ),
            Some(latest) => Span::styled(
                cut(&format!(
                    "▀ {} forgetting event{}; latest {latest}{}",
                    self.events.len(),
                    if self.events.len() == 1 { "" } else { "s" },
                    if self.frame.hints { " (n / N, v lists)" } else { "" },
                )),
                theme.warning(),
            ),
        };
        Paragraph::new(Line::from(text)).render(events_area, buf);
    }
}
