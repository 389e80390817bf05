//! Frames of a headless session: the screen as plain text, as text with ANSI styles, and as an
//! asciicast v2 recording.

use std::fmt::Write;

use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};

/// The screen's text, one line per row, trailing spaces kept so every line has the width.
pub fn plain(buffer: &Buffer) -> String {
    let width = buffer.area.width as usize;
    let mut out = String::new();
    for (i, cell) in buffer.content().iter().enumerate() {
        out.push_str(cell.symbol());
        if (i + 1) % width.max(1) == 0 {
            out.push('\n');
        }
    }
    out
}

fn color_code(color: Color, foreground: bool) -> Option<String> {
    let base = if foreground { 30 } else { 40 };
    let code = match color {
        Color::Reset => return None,
        Color::Black => base,
        Color::Red => base + 1,
        Color::Green => base + 2,
        Color::Yellow => base + 3,
        Color::Blue => base + 4,
        Color::Magenta => base + 5,
        Color::Cyan => base + 6,
        Color::Gray => base + 7,
        Color::DarkGray => base + 60,
        Color::LightRed => base + 61,
        Color::LightGreen => base + 62,
        Color::LightYellow => base + 63,
        Color::LightBlue => base + 64,
        Color::LightMagenta => base + 65,
        Color::LightCyan => base + 66,
        Color::White => base + 67,
        Color::Indexed(i) => return Some(format!("{};5;{i}", base + 8)),
        Color::Rgb(r, g, b) => return Some(format!("{};2;{r};{g};{b}", base + 8)),
    };
    Some(code.to_string())
}

/// The SGR parameters of a cell's style.
fn sgr(fg: Color, bg: Color, modifier: Modifier) -> String {
    let mut codes = vec!["0".to_string()];
    for (m, code) in [
        (Modifier::BOLD, "1"),
        (Modifier::DIM, "2"),
        (Modifier::ITALIC, "3"),
        (Modifier::UNDERLINED, "4"),
        (Modifier::REVERSED, "7"),
        (Modifier::CROSSED_OUT, "9"),
    ] {
        if modifier.contains(m) {
            codes.push(code.into());
        }
    }
    codes.extend(color_code(fg, true));
    codes.extend(color_code(bg, false));
    codes.join(";")
}

/// The screen with its styles as ANSI escape sequences, one line per row, each line ending with
/// a reset.
pub(crate) fn ansi(buffer: &Buffer) -> String {
    let width = buffer.area.width as usize;
    let mut out = String::new();
    let mut current = String::new();
    for (i, cell) in buffer.content().iter().enumerate() {
        let style = sgr(cell.fg, cell.bg, cell.modifier);
        if style != current {
            let _ = write!(out, "\u{1b}[{style}m");
            current = style;
        }
        out.push_str(cell.symbol());
        if (i + 1) % width.max(1) == 0 {
            out.push_str("\u{1b}[0m\n");
            current.clear();
        }
    }
    out
}

/// An asciicast v2 recording written as it is made: a header line, then one output event per
/// frame on a fixed clock, so that two recordings of the same session are byte-identical.
pub(crate) struct Cast<W: std::io::Write> {
    out: W,
    /// Seconds between frames.
    step: f64,
    frames: usize,
}

impl<W: std::io::Write> Cast<W> {
    /// A recording of a `width` × `height` screen into `out`.
    pub(crate) fn new(width: u16, height: u16, step: f64, mut out: W) -> std::io::Result<Self> {
        let header = serde_json::json!({
            "version": 2,
            "width": width,
            "height": height,
            "env": { "TERM": "xterm-256color" },
        });
        writeln!(out, "{header}")?;
        Ok(Self { out, step, frames: 0 })
    }

    /// Adds a frame: the whole screen, redrawn from the top left.
    pub(crate) fn push(&mut self, buffer: &Buffer) -> std::io::Result<()> {
        let mut data = String::from("\u{1b}[H\u{1b}[2J");
        data.push_str(&ansi(buffer).replace('\n', "\r\n"));
        let time = self.frames as f64 * self.step;
        let event = serde_json::json!([(time * 1000.0).round() / 1000.0, "o", data]);
        self.frames += 1;
        writeln!(self.out, "{event}")
    }

    /// The frames recorded so far.
    pub(crate) fn frames(&self) -> usize {
        self.frames
    }

    /// The writer, flushed.
    pub(crate) fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::layout::Rect;
    use ratatui::style::Style;

    #[test]
    fn plain_and_ansi_forms_of_a_small_buffer() {
        let mut b = Buffer::empty(Rect::new(0, 0, 3, 2));
        b.set_string(0, 0, "ab", Style::new().fg(Color::Red).add_modifier(Modifier::BOLD));
        assert_eq!(plain(&b), "ab \n   \n");
        let a = ansi(&b);
        assert!(a.starts_with("\u{1b}[0;1;31mab\u{1b}[0m "), "{a:?}");
        assert_eq!(a.lines().count(), 2);
    }

    #[test]
    fn a_cast_has_a_v2_header_and_only_output_events() {
        let b = Buffer::empty(Rect::new(0, 0, 2, 1));
        let mut cast = Cast::new(2, 1, 0.5, Vec::new()).unwrap();
        cast.push(&b).unwrap();
        cast.push(&b).unwrap();
        let text = String::from_utf8(cast.finish().unwrap()).unwrap();
        let mut lines = text.lines();
        let header: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
        assert_eq!(
            (header["version"].as_u64(), header["width"].as_u64(), header["height"].as_u64()),
            (Some(2), Some(2), Some(1))
        );
        let events: Vec<serde_json::Value> = lines.map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(events.len(), 2);
        assert!(events.iter().all(|e| e[1] == "o"));
        assert_eq!(events[1][0].as_f64(), Some(0.5));
    }
}
