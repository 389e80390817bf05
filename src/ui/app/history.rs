//! A pair's history, asked for (`h`, or Enter in the inspector) and opened over the panels.

use super::{App, Budget, Overlay};
use crate::experiment::explain::pair_history;

impl App {
    /// `h` (or Enter in the inspector): the history of the selected pair.
    pub(super) fn history(&mut self) {
        let (side, agent, state) = match self.overlays.last() {
            // One history at a time: `h` on it again would only stack a copy.
            Some(Overlay::History { .. }) => return,
            Some(Overlay::Inspect { side, explained, selected, .. }) => match explained.pairs.get(*selected) {
                Some(p) => (*side, p.agent, p.state),
                None => return,
            },
            _ => match self.selected {
                Some(state) => (0, self.agent, state),
                None => {
                    self.notice = Some("select a Working memory row first (Tab to the panel, j / k)".into());
                    return;
                }
            },
        };
        // In the terminal a history can take seconds to replay: a frame says so first.
        if matches!(self.budget, Budget::Clock(_)) {
            self.pending_history = Some((side, agent, state));
            self.notice = Some(format!("replaying the run for the history of #{state}…"));
        } else {
            self.open_history(side, agent, state);
        }
    }

    pub(super) fn open_history(&mut self, side: usize, agent: usize, state: u16) {
        match self.sides.get(side).and_then(|s| pair_history(&s.lab, agent, state)) {
            Some(history) => self.overlays.push(Overlay::History { history: Box::new(history), scroll: 0 }),
            None => self.notice = Some("no such pair".into()),
        }
    }
}
