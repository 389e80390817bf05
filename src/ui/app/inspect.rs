//! Explaining forgetting in the lab: the list of events (filtered by subtask and layer), the
//! inspector of one event (the pairs behind its drop), a pair's history, and the filter, search
//! and selection of the memory panels' rows.

use super::App;
use crate::engine::Moment;
use crate::experiment::explain::{At, ExplainedEvent, PairHistory, explain_event_at_row};
use crate::metrics::ForgettingEvent;

/// A list or view drawn over the panels; they stack (the inspector over the event list, a
/// pair's history over the inspector), and `Esc` closes the topmost.
#[derive(Clone, Debug, PartialEq)]
pub enum Overlay {
    /// The forgetting events that pass the filter, one selected.
    Events { selected: usize },
    /// One event explained at one of its moments; `opened_at` is the lab's moment when the
    /// inspector opened (its "now").
    Inspect {
        side: usize,
        event: ForgettingEvent,
        explained: Box<ExplainedEvent>,
        selected: usize,
        moment: EventMoment,
        opened_at: Moment,
    },
    /// One pair's history.
    History { history: Box<PairHistory>, scroll: usize },
}

/// Which events the list, `n` and `N` show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventFilter {
    pub(crate) subtask: Option<usize>,
    /// 0-based layer.
    pub(crate) layer: Option<usize>,
}

impl EventFilter {
    pub(crate) fn keeps(&self, event: &ForgettingEvent) -> bool {
        self.subtask.is_none_or(|j| j == event.subtask) && self.layer.is_none_or(|l| l == event.layer)
    }
}

/// The moment of an event the inspector explains: `m` cycles them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EventMoment {
    /// The drop's lowest score: the forgetting at its worst.
    #[default]
    Lowest,
    /// The drop's first episode.
    Onset,
    /// The lab's moment when the inspector opened (its latest finished episode).
    Now,
}

impl EventMoment {
    fn next(self) -> Self {
        match self {
            Self::Lowest => Self::Onset,
            Self::Onset => Self::Now,
            Self::Now => Self::Lowest,
        }
    }

    /// The inspector's title names it.
    pub(crate) fn words(self) -> &'static str {
        match self {
            Self::Lowest => "at its lowest",
            Self::Onset => "at its onset",
            Self::Now => "now",
        }
    }

    /// The curve row it is, for `event` with the lab at `now`; `None` for a present before
    /// any episode ended.
    fn row(self, event: &ForgettingEvent, now: Moment) -> Option<usize> {
        match self {
            Self::Lowest => Some(event.lowest.episode),
            Self::Onset => Some(event.drop.episode),
            Self::Now => usize::try_from(now.episode).ok()?.checked_sub(1),
        }
    }
}

/// Which rows the memory panels show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RowFilter {
    #[default]
    All,
    /// Changed since the layer began.
    Changed,
    /// Back to an earlier layer end's pair.
    Reverted,
    /// Taken from long-term memory.
    FromLtm,
    /// Named by the inspected event.
    Named,
}

impl RowFilter {
    pub(crate) fn label(self) -> &'static str {
        match self {
            Self::All => "",
            Self::Changed => "only Δ",
            Self::Reverted => "only ↺",
            Self::FromLtm => "only from LTM",
            Self::Named => "only the event's",
        }
    }

    fn next(self, named: bool) -> Self {
        match self {
            Self::All => Self::Changed,
            Self::Changed => Self::Reverted,
            Self::Reverted => Self::FromLtm,
            Self::FromLtm if named => Self::Named,
            Self::FromLtm | Self::Named => Self::All,
        }
    }
}

impl App {
    /// The forgetting events of every side that pass the filter, by drop episode, with their
    /// side.
    pub fn listed_events(&self) -> Vec<(usize, ForgettingEvent)> {
        self.all_events().into_iter().filter(|(_, e)| self.event_filter.keeps(e)).collect()
    }

    /// An event in one line: `CLL refuel 1.00 → 0.00, from ep 10006, lowest ep 10210 (L2)`.
    pub fn describe_event(&self, side: usize, event: &ForgettingEvent) -> String {
        let Some(s) = self.sides.get(side) else { return String::new() };
        let snap = s.lab.snapshot();
        let tag =
            if self.sides.len() > 1 { format!("{} ", s.memory().to_string().to_uppercase()) } else { String::new() };
        format!("{tag}{}", event.describe(snap.info.subtasks.get(event.subtask)))
    }

    /// When the rule found `event`, said as a moment apart from its onset:
    /// `found at ep 10010, 4 after its onset`.
    pub(crate) fn found_words(event: &ForgettingEvent) -> String {
        let lag = event.found.saturating_sub(event.drop.episode);
        match lag {
            0 => format!("found at ep {}, its onset", event.found),
            _ => format!("found at ep {}, {lag} after its onset", event.found),
        }
    }

    pub(super) fn toggle_events(&mut self) {
        if matches!(self.overlays.last(), Some(Overlay::Events { .. })) {
            self.overlays.pop();
        } else {
            let selected = self.current_event_index().unwrap_or(0);
            self.overlays.push(Overlay::Events { selected });
        }
    }

    /// The listed event the user last went to, if it is still listed.
    fn current_event_index(&self) -> Option<usize> {
        let current = self.current_event?;
        self.listed_events().iter().position(|e| *e == current)
    }

    pub(super) fn cycle_event_subtask(&mut self) {
        let subtasks = self.lead().snapshot().info.subtasks.len();
        self.event_filter.subtask = match self.event_filter.subtask {
            None if subtasks > 0 => Some(0),
            Some(j) if j + 1 < subtasks => Some(j + 1),
            _ => None,
        };
        self.notice = Some(self.filter_notice());
        self.reselect_event();
    }

    /// `l`: every layer in which the filter's subtask (or any) can have an event, then all.
    pub(super) fn cycle_event_layer(&mut self) {
        let possible: Vec<usize> = (0..self.lead().setup().layers.len()).filter(|&l| self.can_forget_in(l)).collect();
        self.event_filter.layer = match self.event_filter.layer {
            None => possible.first().copied(),
            Some(l) => possible.iter().copied().find(|&p| p > l),
        };
        self.notice = Some(self.filter_notice());
        self.reselect_event();
    }

    /// Whether layer `layer` (0-based) can hold an event of the filter's subtask (or of any):
    /// only a subtask trained in an earlier layer can be forgotten.
    fn can_forget_in(&self, layer: usize) -> bool {
        let setup = self.lead().setup();
        setup.layers[..layer.min(setup.layers.len())]
            .iter()
            .any(|earlier| self.event_filter.subtask.is_none_or(|j| earlier.subtask.index() == j))
    }

    /// The filter in words, for messages: empty when every event is listed.
    pub(crate) fn filter_words(&self) -> String {
        let info = self.lead().snapshot().info;
        let mut parts = Vec::new();
        if let Some(s) = self.event_filter.subtask.and_then(|j| info.subtasks.get(j)) {
            parts.push(s.id.to_string());
        }
        if let Some(l) = self.event_filter.layer {
            parts.push(format!("layer {}", l + 1));
        }
        parts.join(", ")
    }

    fn filter_notice(&self) -> String {
        let info = self.lead().snapshot().info;
        let subtask = self.event_filter.subtask.and_then(|j| info.subtasks.get(j)).map_or("every subtask", |s| s.id);
        let layer = self.event_filter.layer.map_or("every layer".to_string(), |l| format!("layer {}", l + 1));
        format!("events of {subtask}, {layer}: {}", self.listed_events().len())
    }

    fn reselect_event(&mut self) {
        let n = self.listed_events().len();
        if let Some(Overlay::Events { selected }) = self.overlays.last_mut() {
            *selected = (*selected).min(n.saturating_sub(1));
        }
    }

    /// Moves the selection of the topmost list by `delta` rows.
    pub(super) fn move_in_overlay(&mut self, delta: isize) {
        let listed = self.listed_events().len();
        match self.overlays.last_mut() {
            Some(Overlay::Events { selected }) => {
                *selected = selected.saturating_add_signed(delta).min(listed.saturating_sub(1));
            }
            Some(Overlay::Inspect { explained, selected, .. }) => {
                *selected = selected.saturating_add_signed(delta).min(explained.pairs.len().saturating_sub(1));
            }
            Some(Overlay::History { history, scroll }) => {
                *scroll = scroll.saturating_add_signed(delta).min(history.history.len().saturating_sub(1));
            }
            None => {}
        }
        self.follow_inspected_pair();
    }

    /// Enter on the topmost list: an event opens its inspector, a pair its history.
    pub(super) fn select(&mut self) {
        match self.overlays.last() {
            Some(Overlay::Events { selected }) => {
                if let Some(&(side, event)) = self.listed_events().get(*selected) {
                    self.inspect(side, event);
                }
            }
            Some(Overlay::Inspect { .. }) => self.history(),
            _ => {}
        }
    }

    /// `i`: the selected event of the list, else the latest listed event up to now.
    pub(super) fn inspect_key(&mut self) {
        if let Some(Overlay::Events { .. }) = self.overlays.last() {
            return self.select();
        }
        let now = self.lead().moment().episode as usize;
        let latest =
            self.current_event.or_else(|| self.listed_events().into_iter().rfind(|(_, e)| e.drop.episode < now));
        match latest {
            Some((side, event)) => self.inspect(side, event),
            None => self.notice = Some("no forgetting event up to now to explain (n runs to the next)".into()),
        }
    }

    /// Opens the inspector of the latest event of subtask `id` on the first run, explained at
    /// its lowest point (a lesson's step asks for it); a notice when there is none.
    pub(super) fn inspect_latest_of(&mut self, id: &str) {
        let subtask = self.lead().snapshot().info.subtask(id).map(|j| j.index());
        let latest = self.sides.first().and_then(|s| s.events.events.iter().rfind(|e| Some(e.subtask) == subtask));
        match latest.copied() {
            Some(event) => self.inspect(0, event),
            None => self.notice = Some(format!("no forgetting event of {} to explain yet", crate::text::clean(id))),
        }
    }

    /// Opens the inspector of one event, explained at its lowest point.
    fn inspect(&mut self, side: usize, event: ForgettingEvent) {
        // The run has read on since the event was listed: its lowest point may be later now.
        let event = self
            .sides
            .get(side)
            .and_then(|s| {
                s.events
                    .events
                    .iter()
                    .find(|e| (e.subtask, e.layer, e.drop) == (event.subtask, event.layer, event.drop))
            })
            .copied()
            .unwrap_or(event);
        let opened_at = self.lead().moment();
        if let Some(explained) = self.explain_at(side, &event, EventMoment::Lowest, opened_at) {
            self.current_event = Some((side, event));
            self.named = explained.pairs.iter().map(|p| (side, p.agent, p.state)).collect();
            self.overlays.push(Overlay::Inspect {
                side,
                event,
                explained: Box::new(explained),
                selected: 0,
                moment: EventMoment::Lowest,
                opened_at,
            });
            self.follow_inspected_pair();
        }
    }

    /// `m` in the inspector: the same event at its next moment (lowest, onset, now).
    pub(super) fn cycle_event_moment(&mut self) {
        let Some(Overlay::Inspect { side, event, moment, opened_at, .. }) = self.overlays.last() else {
            self.notice =
                Some("m switches the inspector between an event's lowest point, onset and now (i opens it)".into());
            return;
        };
        let (side, event, opened_at) = (*side, *event, *opened_at);
        let mut next = moment.next();
        // A present at or before the reference has nothing to compare: on to the lowest point.
        if next == EventMoment::Now && next.row(&event, opened_at).is_none_or(|r| r <= event.reference.episode) {
            self.notice = Some(format!(
                "now is not after the event's reference (ep {}): back to its lowest point",
                event.reference.episode
            ));
            next = next.next();
        }
        if let Some(explained) = self.explain_at(side, &event, next, opened_at) {
            self.named = explained.pairs.iter().map(|p| (side, p.agent, p.state)).collect();
            if let Some(Overlay::Inspect { explained: shown, selected, moment, .. }) = self.overlays.last_mut() {
                **shown = explained;
                *selected = 0;
                *moment = next;
            }
            self.follow_inspected_pair();
        }
    }

    /// Moves the lab to `moment` of `event` (the start of the episode after its row; for now,
    /// back to `opened_at`) and explains the event there; a notice when it cannot.
    fn explain_at(
        &mut self,
        side: usize,
        event: &ForgettingEvent,
        moment: EventMoment,
        opened_at: Moment,
    ) -> Option<ExplainedEvent> {
        let Some(row) = moment.row(event, opened_at) else {
            self.notice = Some("no episode has ended yet".into());
            return None;
        };
        let target = match moment {
            EventMoment::Now => opened_at,
            _ => Moment { episode: row as u64 + 1, time_step: 0 },
        };
        if self.lead().moment() != target {
            // At once, not in slices: the explanation needs the run at that moment.
            self.stop();
            self.each_side(|side| side.lab.seek(target));
            self.refresh();
        }
        let index =
            self.sides.get(side).map_or(0, |s| s.events.events.iter().position(|e| e == event).unwrap_or(0) + 1);
        let at = if moment == EventMoment::Onset { At::Drop } else { At::Lowest };
        let explained = self.sides.get(side).and_then(|s| explain_event_at_row(&s.lab, index, event, at, row));
        if explained.is_none() {
            self.notice = Some("this event cannot be explained from here".into());
        }
        explained
    }

    /// The lab's selection follows the inspector's selected pair: its agent, its row.
    fn follow_inspected_pair(&mut self) {
        if let Some(Overlay::Inspect { explained, selected, .. }) = self.overlays.last()
            && let Some(pair) = explained.pairs.get(*selected)
        {
            self.agent = pair.agent;
            self.selected = Some(pair.state);
            // Another agent's rows: followed once they are measured.
            self.unsettled.follow = true;
        }
    }

    pub(super) fn cycle_row_filter(&mut self) {
        self.row_filter = self.row_filter.next(!self.named.is_empty());
        self.scroll[crate::ui::layout::Panel::WorkingMemory.index()] = 0;
        self.scroll[crate::ui::layout::Panel::LayerEnds.index()] = 0;
        let label = self.row_filter.label();
        self.notice = Some(if label.is_empty() { "memory rows: all".into() } else { format!("memory rows: {label}") });
    }

    /// `Esc`: closes the topmost overlay or prompt; nothing else.
    pub(super) fn close(&mut self) {
        if self.prompt.is_some() {
            self.prompt = None;
        } else if self.cancel_history() {
            // A history being replayed stops first; the inspector under it stays.
        } else if self.overlays.pop().is_some() {
            // The inspected event's rows stay marked (`!`) in the panels until another is.
        } else if self.help {
            self.help = false;
        }
    }
}
