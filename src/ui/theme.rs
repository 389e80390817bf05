//! Styles. Without colour (`NO_COLOR`) only bold and reverse remain; every mark also has a
//! symbol, so nothing is told by colour alone.

use ratatui::style::{Color, Modifier, Style};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub color: bool,
}

impl Default for Theme {
    fn default() -> Self {
        Self { color: true }
    }
}

impl Theme {
    fn fg(self, color: Color) -> Style {
        if self.color { Style::new().fg(color) } else { Style::new() }
    }

    pub(crate) fn border(self, focused: bool) -> Style {
        if focused { self.fg(Color::Yellow).add_modifier(Modifier::BOLD) } else { self.fg(Color::DarkGray) }
    }

    pub(crate) fn title(self, focused: bool) -> Style {
        if focused {
            self.fg(Color::Yellow).add_modifier(Modifier::BOLD)
        } else {
            Style::new().add_modifier(Modifier::BOLD)
        }
    }

    pub(crate) fn dim(self) -> Style {
        self.fg(Color::DarkGray)
    }

    pub(crate) fn changed(self) -> Style {
        self.fg(Color::Yellow)
    }

    pub(crate) fn reverted(self) -> Style {
        self.fg(Color::Magenta).add_modifier(Modifier::BOLD)
    }

    pub(crate) fn long_term(self) -> Style {
        self.fg(Color::Cyan)
    }

    pub(crate) fn selected(self) -> Style {
        Style::new().add_modifier(Modifier::REVERSED)
    }

    pub(crate) fn agent(self) -> Style {
        self.fg(Color::LightGreen).add_modifier(Modifier::BOLD)
    }

    pub(crate) fn depot(self) -> Style {
        self.fg(Color::LightBlue)
    }

    pub(crate) fn warning(self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }

    /// The colour of subtask `j`'s curve.
    pub(crate) fn subtask(self, j: usize) -> Style {
        const COLORS: [Color; 4] = [Color::LightRed, Color::LightGreen, Color::LightCyan, Color::LightMagenta];
        self.fg(COLORS[j % COLORS.len()])
    }
}
