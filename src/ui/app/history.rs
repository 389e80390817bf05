//! A pair's history, asked for (`h`, or Enter in the inspector) and opened over the panels.
//! In the terminal the run is replayed in slices between frames, with its progress in the
//! status bar; the rest of the lab answers keys meanwhile and `Esc` cancels it.

use std::time::Instant;

use super::{App, Budget, Overlay};
use crate::experiment::explain::HistoryReplay;

/// A pair's history being replayed, a slice per tick.
#[derive(Clone, Debug)]
pub struct PendingHistory {
    replay: Box<HistoryReplay>,
}

impl PendingHistory {
    /// The status bar's line: `pair history: episode 12000 of 30000…`.
    pub(super) fn progress_words(&self) -> String {
        let p = self.replay.progress();
        format!("pair history of #{}: episode {} of {}… (Esc cancels)", self.replay.pair().state, p.done, p.total)
    }
}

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
        let Some(replay) = self.sides.get(side).and_then(|s| HistoryReplay::new(&s.lab, agent, state)) else {
            self.notice = Some("no such pair".into());
            return;
        };
        let mut pending = PendingHistory { replay: Box::new(replay) };
        match self.budget {
            // In the terminal a history can take seconds: it is replayed a slice per tick, and
            // the first frame already shows its progress. A new request replaces an older one.
            Budget::Clock(_) => {
                self.notice = Some(pending.progress_words());
                self.pending_history = Some(pending);
            }
            Budget::Unlimited { .. } => {
                while !pending.replay.is_done() {
                    if crate::interrupt::is_ending() {
                        return;
                    }
                    pending.replay.advance(1);
                }
                self.show_history(pending);
            }
        }
    }

    /// One slice of the pending history's replay; the history opens once it is done.
    /// Returns whether a history was pending.
    pub(super) fn work_on_history(&mut self) -> bool {
        let Some(mut pending) = self.pending_history.take() else { return false };
        let deadline = match self.budget {
            Budget::Clock(d) => Some(Instant::now() + d),
            Budget::Unlimited { .. } => None,
        };
        while !pending.replay.is_done() {
            if crate::interrupt::is_ending() {
                return true;
            }
            pending.replay.advance(1);
            if deadline.is_some_and(|d| Instant::now() >= d) {
                break;
            }
        }
        if pending.replay.is_done() {
            self.show_history(pending);
        } else {
            self.notice = Some(pending.progress_words());
            self.pending_history = Some(pending);
        }
        true
    }

    /// `Esc` while a history is replayed: it stops, and nothing else closes.
    pub(super) fn cancel_history(&mut self) -> bool {
        let cancelled = self.pending_history.take().is_some();
        if cancelled {
            self.notice = Some("pair history cancelled".into());
        }
        cancelled
    }

    /// The pair's history replayed while a history overlay is already open replaces nothing:
    /// one history at a time.
    fn show_history(&mut self, pending: PendingHistory) {
        if matches!(self.overlays.last(), Some(Overlay::History { .. })) {
            return;
        }
        let history = pending.replay.finish();
        self.notice = None;
        self.overlays.push(Overlay::History { history: Box::new(history), scroll: 0 });
    }

    /// The pending history's progress, while one is replayed.
    pub fn history_progress(&self) -> Option<String> {
        self.pending_history.as_ref().map(PendingHistory::progress_words)
    }
}
