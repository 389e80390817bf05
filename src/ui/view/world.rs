//! The World panel: the world's grid, scaled to fit, or its bitstring, as the domain shapes it.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, visible};
use crate::domains::shape::policy_bit;
use crate::learners::marks;
use crate::ui::theme::Theme;

#[derive(Clone, Debug, PartialEq)]
pub struct WorldPanel {
    pub frame: PanelFrame,
    pub world: WorldModel,
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldModel {
    Grid(GridModel),
    Bits(BitsModel),
    /// A world with neither shape.
    Blank,
}

#[derive(Clone, Debug, PartialEq)]
pub struct GridModel {
    pub width: usize,
    pub(crate) height: usize,
    /// Row-major: cells any agent occupied in this episode.
    pub(crate) visited: Vec<bool>,
    pub(crate) visited_count: usize,
    pub(crate) depots: Vec<(i32, i32)>,
    pub(crate) agents: Vec<GridMark>,
    pub(crate) task: String,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GridMark {
    pub(crate) letter: char,
    pub(crate) x: i32,
    pub(crate) y: i32,
    pub(crate) grounded: bool,
    pub(crate) active: bool,
    pub(crate) target: Option<(i32, i32)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct BitsModel {
    /// The policy's bit for every position, the one the Scores measure (the EA's parent,
    /// Q-learning's greedy bits): `0`, `1`, `?` when both actions are greedy, `·` not yet met.
    pub policy: Vec<char>,
    /// The EA's offspring of the running episode, when one is running.
    pub offspring: Option<Vec<char>>,
    /// The running (or last) episode's bits; above 1 for bits not reached yet.
    pub episode: Vec<u8>,
    /// Bits whose pair mutated in this episode.
    pub(crate) mutated: Vec<bool>,
    /// Per position, the letter of the scored region the domain puts it in (`' '`: none).
    pub regions: Vec<char>,
    /// The domain's words on the regions, for the title.
    pub(crate) note: String,
    /// Long-term memory: per layer of origin, the stored bit of every position.
    pub(crate) stored: Vec<(u16, Vec<Option<u8>>)>,
}

impl WorldPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        Self { frame, world: world_model(input) }
    }

    /// Lines the panel's content has (for scrolling).
    pub(crate) fn lines(&self) -> usize {
        match &self.world {
            WorldModel::Bits(strip) => bits_lines(strip, self.frame.theme).len(),
            WorldModel::Grid(_) | WorldModel::Blank => 0,
        }
    }
}

fn world_model(input: &PanelInput<'_>) -> WorldModel {
    let snap = &input.snap;
    let policy = snap.policies.get(input.agent);
    let shape = snap.world.shape(policy);
    if let Some(g) = shape.grid {
        let names = &snap.info.agent_names;
        return WorldModel::Grid(GridModel {
            width: g.width,
            height: g.height,
            visited: g.seen,
            visited_count: g.seen_count,
            depots: g.stations,
            agents: g
                .agents
                .iter()
                .enumerate()
                .map(|(k, u)| GridMark {
                    letter: names.get(k).and_then(|n| n.chars().next()).unwrap_or('?'),
                    x: u.x,
                    y: u.y,
                    grounded: u.grounded,
                    active: u.active,
                    target: u.target,
                })
                .collect(),
            task: snap.info.subtasks.get(g.subtask.index()).map_or("", |s| s.name).to_string(),
        });
    }
    let Some(strip) = shape.bits else { return WorldModel::Blank };
    let n = strip.episode.len();
    let bits =
        |memory: &crate::memory::WorkingMemory| -> Vec<char> { (0..n).map(|i| policy_bit(Some(memory), i)).collect() };
    let policy = (0..n).map(|i| policy_bit(policy, i)).collect();
    let offspring = snap.candidate.and_then(|c| c.get(input.agent)).map(bits);
    let marks = snap.marks.get(input.agent);
    let mutated = (0..n).map(|i| marks.and_then(|m| m.get(i)).is_some_and(|m| m & marks::MUTATED != 0)).collect();
    let mut stored: Vec<(u16, Vec<Option<u8>>)> = Vec::new();
    if let Some(memory) = snap.ltm.get(input.agent) {
        for s in memory.states() {
            for e in memory.entries(s) {
                let row = match stored.iter().position(|(l, _)| *l == e.layer) {
                    Some(i) => i,
                    None => {
                        stored.push((e.layer, vec![None; n]));
                        stored.len() - 1
                    }
                };
                if let Some(cell) = stored[row].1.get_mut(s.index()) {
                    *cell = Some(e.action.0);
                }
            }
        }
    }
    stored.sort_by_key(|(l, _)| *l);
    WorldModel::Bits(BitsModel {
        policy,
        offspring,
        episode: strip.episode,
        mutated,
        regions: strip.regions,
        note: strip.note,
        stored,
    })
}

impl Widget for &WorldPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        match &self.world {
            WorldModel::Grid(grid) => {
                let note = format!("{}/{} seen", grid.visited_count, grid.width * grid.height);
                let inner = self.frame.draw(&note, area, buf);
                let lines = grid_lines(grid, inner.width as usize, inner.height.saturating_sub(1) as usize, theme);
                Paragraph::new(lines).render(inner, buf);
            }
            WorldModel::Bits(strip) => {
                let inner = self.frame.draw(&strip.note, area, buf);
                let lines = visible(bits_lines(strip, theme), self.frame.scroll, inner.height, theme);
                Paragraph::new(lines).render(inner, buf);
            }
            WorldModel::Blank => {
                self.frame.draw("", area, buf);
            }
        }
    }
}

/// The grid in `width` × `height` characters (each one a block of cells), then a legend line.
fn grid_lines(grid: &GridModel, width: usize, height: usize, theme: Theme) -> Vec<Line<'static>> {
    if width == 0 || height == 0 || grid.width == 0 || grid.height == 0 {
        return Vec::new();
    }
    let sx = grid.width.div_ceil(width).max(1);
    let sy = grid.height.div_ceil(height).max(1);
    let (cols, rows) = (grid.width.div_ceil(sx), grid.height.div_ceil(sy));
    let mut lines = Vec::with_capacity(rows + 1);
    for cy in 0..rows {
        let mut spans = Vec::with_capacity(cols);
        for cx in 0..cols {
            let (x0, y0) = (cx * sx, cy * sy);
            let inside = |x: i32, y: i32| x >= 0 && y >= 0 && (x as usize) / sx == cx && (y as usize) / sy == cy;
            let (symbol, style) = if let Some(u) = grid.agents.iter().find(|u| inside(u.x, u.y)) {
                let c = if !u.active {
                    '✗'
                } else if u.grounded {
                    u.letter.to_ascii_lowercase()
                } else {
                    u.letter.to_ascii_uppercase()
                };
                (c, theme.agent())
            } else if grid.depots.iter().any(|&(x, y)| inside(x, y)) {
                ('▣', theme.depot())
            } else if grid.agents.iter().any(|u| u.active && u.target.is_some_and(|(x, y)| inside(x, y))) {
                ('+', theme.changed())
            } else {
                let mut seen = 0;
                let mut all = 0;
                for y in y0..(y0 + sy).min(grid.height) {
                    for x in x0..(x0 + sx).min(grid.width) {
                        all += 1;
                        seen += usize::from(grid.visited[y * grid.width + x]);
                    }
                }
                match seen {
                    0 => ('·', theme.dim()),
                    s if s == all => ('▓', Style::new()),
                    _ => ('░', Style::new()),
                }
            };
            spans.push(Span::styled(symbol.to_string(), style));
        }
        lines.push(Line::from(spans));
    }
    let scale = if sx == 1 && sy == 1 { String::new() } else { format!(" 1:{sx}×{sy}") };
    lines.push(Line::styled(format!("A air a ground ✗ out + target ▣ depot ▓ seen{scale}"), theme.dim()));
    lines
}

/// The regions as brackets under the bits each counts, so that no letter takes a second
/// meaning: LO's single-lined (`└──┘`), TZ's double-lined (`╘══╛`), told apart however long.
fn brackets(regions: &[char]) -> String {
    let mut out = String::new();
    let mut i = 0;
    while i < regions.len() {
        let run = regions[i..].iter().take_while(|r| **r == regions[i]).count();
        let (left, line, right, one) =
            if regions[i] == 'T' { ('╘', '═', '╛', '╧') } else { ('└', '─', '┘', '┴') };
        if regions[i] == ' ' {
            out.extend(std::iter::repeat_n(' ', run));
        } else if run == 1 {
            out.push(one);
        } else {
            out.push(left);
            out.extend(std::iter::repeat_n(line, run - 2));
            out.push(right);
        }
        i += run;
    }
    out
}

fn bits_lines(strip: &BitsModel, theme: Theme) -> Vec<Line<'static>> {
    let spans: Vec<Span<'static>> = strip
        .policy
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let scored = strip.regions.get(i).is_some_and(|r| *r != ' ');
            let style = if scored { theme.agent() } else { Style::new() };
            Span::styled(b.to_string(), style)
        })
        .collect();
    let regions = brackets(&strip.regions);
    let episode: String = strip.episode.iter().map(|b| if *b > 1 { '·' } else { char::from(b'0' + *b) }).collect();
    let mutated: String = strip.mutated.iter().map(|m| if *m { '^' } else { ' ' }).collect();
    let mut lines = vec![
        Line::from([vec![Span::raw("policy  ")], spans].concat()),
        Line::styled(format!("        {regions}"), theme.dim()),
    ];
    if let Some(offspring) = &strip.offspring {
        lines.push(Line::raw(format!("offspr. {}", offspring.iter().collect::<String>())));
    }
    lines
        .extend([Line::raw(format!("episode {episode}")), Line::styled(format!("mutated {mutated}"), theme.changed())]);
    if strip.stored.is_empty() {
        lines.push(Line::styled("LTM     (none)".to_string(), theme.dim()));
    }
    for (layer, bits) in &strip.stored {
        let row: String = bits.iter().map(|b| b.map_or('·', |v| if v == 1 { '1' } else { '0' })).collect();
        lines.push(Line::styled(format!("LTM L{:<3}{row}", layer + 1), theme.long_term()));
    }
    lines
}
