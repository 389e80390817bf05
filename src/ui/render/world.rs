//! The World panel: the UAV grid, scaled to fit, or the LO*TZ bitstring.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{PanelFrame, block, visible};
use crate::ui::theme::Theme;
use crate::ui::view::{LotzStrip, RunView, UavGrid, WorldModel};

/// The width the World panel asks for within `area`.
pub fn preferred_width(world: &WorldModel, area: Rect) -> u16 {
    let want = match world {
        // The grid at one character a cell, or as much of it as a third of the screen allows.
        WorldModel::Uav(g) => (g.width as u16 + 2).min(area.width * 2 / 5).max(24),
        WorldModel::Lotz(s) => (s.policy.len() as u16 + 12).min(area.width / 2).max(30),
    };
    want.min(area.width)
}

pub fn draw(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, scroll: usize, theme: Theme) {
    match &run.world {
        WorldModel::Uav(grid) => {
            let note = format!("{}/{} seen", grid.visited_count, grid.width * grid.height);
            let block = block(&pf, &note, theme);
            let inner = block.inner(area);
            frame.render_widget(block, area);
            let lines = uav_lines(grid, inner.width as usize, inner.height.saturating_sub(1) as usize, theme);
            frame.render_widget(Paragraph::new(lines), inner);
        }
        WorldModel::Lotz(strip) => {
            let note = format!("LO {}  TZ {}", strip.lo, strip.tz);
            let block = block(&pf, &note, theme);
            let inner = block.inner(area);
            frame.render_widget(block, area);
            let lines = visible(lotz_lines(strip, theme), scroll, inner.height, theme);
            frame.render_widget(Paragraph::new(lines), inner);
        }
    }
}

/// The grid in `width` × `height` characters (each one a block of cells), then a legend line.
fn uav_lines(grid: &UavGrid, width: usize, height: usize, theme: Theme) -> Vec<Line<'static>> {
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
            let (symbol, style) = if let Some(u) = grid.uavs.iter().find(|u| inside(u.x, u.y)) {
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
            } else if grid.uavs.iter().any(|u| u.active && u.target.is_some_and(|(x, y)| inside(x, y))) {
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

fn bit(b: Option<u8>) -> char {
    match b {
        Some(1) => '1',
        Some(0) => '0',
        _ => '·',
    }
}

fn lotz_lines(strip: &LotzStrip, theme: Theme) -> Vec<Line<'static>> {
    let n = strip.policy.len();
    let spans: Vec<Span<'static>> = strip
        .policy
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let style = if i < strip.lo || i >= n - strip.tz { theme.agent() } else { Style::new() };
            Span::styled(bit(*b).to_string(), style)
        })
        .collect();
    let regions: String = (0..n)
        .map(|i| {
            if i < strip.lo {
                'L'
            } else if i >= n - strip.tz {
                'T'
            } else {
                ' '
            }
        })
        .collect();
    let episode: String = strip.episode.iter().map(|b| if *b > 1 { '·' } else { char::from(b'0' + *b) }).collect();
    let mutated: String = strip.mutated.iter().map(|m| if *m { '^' } else { ' ' }).collect();
    let mut lines = vec![
        Line::from([vec![Span::raw("policy  ")], spans].concat()),
        Line::styled(format!("        {regions}"), theme.dim()),
        Line::raw(format!("episode {episode}")),
        Line::styled(format!("mutated {mutated}"), theme.changed()),
    ];
    if strip.stored.is_empty() {
        lines.push(Line::styled("LTM     (none)".to_string(), theme.dim()));
    }
    for (layer, bits) in &strip.stored {
        let row: String = bits.iter().map(|b| bit(*b)).collect();
        lines.push(Line::styled(format!("LTM L{:<3}{row}", layer + 1), theme.long_term()));
    }
    lines
}
