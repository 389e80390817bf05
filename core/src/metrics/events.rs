//! Forgetting events: a subtask that had been learned losing it, the moments a user wants to
//! jump to and explain.
//!
//! The rule, read off the per-episode curve of recorded scores (the score the lab reports for
//! each subtask, not a training episode's exploration):
//! - A subtask is watched during a layer only if an earlier layer trained it and this layer does
//!   not (a subtask nobody has trained cannot be forgotten; the layer that trains it is learning
//!   it, not forgetting it).
//! - At the start of such a layer the subtask's reference is its score at the previous layer's
//!   end (or, where that layer halted on an exploring training episode's score of the subtask —
//!   Q-learning — its first greedy score in this layer); while watched, the reference rises with
//!   every higher score (its best since then).
//! - An event fires when the score stays more than `drop` × the subtask's highest score below the
//!   reference for `sustain` episodes in a row, or is below it at the layer's last episode (so a
//!   drop from one layer end to the next is never missed). The event is dated at the first
//!   episode of that stretch.
//! - After an event the subtask is not watched again until its score has been back at the
//!   reference for `sustain` episodes in a row (hysteresis: one event per drop); then the
//!   reference is that score. Every layer start watches afresh.

use serde::{Deserialize, Serialize};

use crate::domains::SubtaskInfo;
use crate::engine::ScoreCurve;

/// How deep and how long a drop must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRule {
    /// Fraction of the subtask's highest score the score must fall below the reference.
    pub drop: f64,
    /// Episodes in a row the score must stay down (and, after an event, back up).
    pub(crate) sustain: usize,
}

/// The rule the lab, `cll explain` and the report use.
pub const RULE: EventRule = EventRule { drop: 0.1, sustain: 5 };

/// An episode's recorded score of one subtask.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// 0-based index into the curve.
    pub episode: usize,
    pub score: f64,
}

/// One learned subtask losing its score.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForgettingEvent {
    pub subtask: usize,
    /// The layer (0-based) during which the score fell.
    pub layer: usize,
    /// The score it fell from, and when that was reached.
    pub reference: Point,
    /// The first episode of the drop, and its score.
    pub drop: Point,
    /// The lowest score of the drop (the first episode it was reached), until the subtask
    /// recovered or the run's latest episode.
    pub lowest: Point,
    /// The row whose reading fired the event: `sustain` − 1 rows after the drop began, or the
    /// layer's last row. Until then the lab cannot know of it.
    #[serde(skip)]
    pub found: usize,
}

impl ForgettingEvent {
    /// The event in one line, from its reference to its lowest score, with the drop's onset and
    /// its lowest point: `refuel 1.00 → 0.00, from ep 10006, lowest ep 10210 (L2)` (whole
    /// numbers for a subtask that counts, such as LO*TZ's; episodes are curve rows, from 0).
    pub fn describe(&self, subtask: Option<&SubtaskInfo>) -> String {
        let shown = |x: f64| if subtask.is_some_and(|t| t.integral) { format!("{x:.0}") } else { format!("{x:.2}") };
        format!(
            "{} {} → {}, from ep {}, lowest ep {} (L{})",
            subtask.map_or("?", |t| t.id),
            shown(self.reference.score),
            shown(self.lowest.score),
            self.drop.episode,
            self.lowest.episode,
            self.layer + 1
        )
    }
}

/// What the finder knows of one subtask in the current layer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Watch {
    /// The event this subtask's current drop fired (an index into `events`).
    open: Option<usize>,
    watched: bool,
    armed: bool,
    reference: Option<Point>,
    /// The stretch below the reference so far: its first point, its length and its lowest point.
    below: Option<(Point, usize, Point)>,
    /// Episodes back at the reference since the last event.
    recovered: usize,
}

/// Finds forgetting events in a growing run, incrementally: feed it the curve and the layer
/// schedule as they grow. A run is deterministic, so when it steps back (the curve is shorter
/// than what was read) the events found beyond the present stay true; the finder keeps them and
/// reads on from where it was once the curve grows past that again.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventFinder {
    watches: Vec<Watch>,
    /// Rows of the curve read.
    seen: usize,
    /// The layer the next row belongs to.
    layer: usize,
    pub events: Vec<ForgettingEvent>,
}

/// A run's schedule as the finder needs it.
#[derive(Clone, Copy, Debug)]
pub struct Schedule<'a> {
    /// Each layer's subtask (index into the curve's columns), in training order.
    pub layer_subtasks: &'a [usize],
    /// Episodes done at each layer end so far (`LayerEnd::end_episode`).
    pub layer_ends: &'a [u64],
    /// Each subtask's highest score.
    pub maxes: &'a [f64],
    /// Per ended layer: its last row scored its subtask by an exploring training episode
    /// (Q-learning's layer that halted before its fully greedy last episode). Such a score is
    /// no reference: the next layer takes the subtask's first greedy score instead. Empty when
    /// unknown.
    pub explored_ends: &'a [bool],
}

impl EventFinder {
    /// Every event of a finished curve.
    pub fn all(curve: &ScoreCurve, schedule: Schedule<'_>, rule: EventRule) -> Vec<ForgettingEvent> {
        let mut finder = Self::default();
        finder.update(curve, schedule, rule);
        finder.events
    }

    /// Reads the rows of `curve` not yet read.
    pub fn update(&mut self, curve: &ScoreCurve, schedule: Schedule<'_>, rule: EventRule) {
        if self.watches.len() != curve.subtasks() {
            *self = Self { watches: vec![Watch::default(); curve.subtasks()], ..Self::default() };
            self.start_layer(curve, schedule, 0);
        }
        for episode in self.seen.min(curve.len())..curve.len() {
            let row = curve.episode(episode);
            for (j, watch) in self.watches.iter_mut().enumerate() {
                let threshold = rule.drop * schedule.maxes.get(j).copied().unwrap_or(1.0);
                let point = Point { episode, score: row.get(j).copied().unwrap_or(0.0) };
                if let Some(event) = watch.read(point, threshold, rule.sustain) {
                    watch.open = Some(self.events.len());
                    self.events.push(ForgettingEvent { subtask: j, layer: self.layer, found: episode, ..event });
                }
                if let Some(event) = watch.open.and_then(|i| self.events.get_mut(i)) {
                    if watch.armed {
                        watch.open = None;
                    } else if point.score < event.lowest.score {
                        event.lowest = point;
                    }
                }
            }
            // The layer's last row: a drop still pending is an event, and the next layer starts.
            let ended = schedule.layer_ends.get(self.layer).is_some_and(|&end| end == episode as u64 + 1);
            if ended {
                for (j, watch) in self.watches.iter_mut().enumerate() {
                    if let Some(event) = watch.finish_layer() {
                        self.events.push(ForgettingEvent { subtask: j, layer: self.layer, found: episode, ..event });
                    }
                    // The lowest point of a drop is looked for within its layer.
                    watch.open = None;
                }
                self.layer += 1;
                self.start_layer(curve, schedule, episode + 1);
            }
        }
        self.seen = self.seen.max(curve.len());
    }

    /// The events whose drop had begun by episode `episodes` (the present, for a run that
    /// stepped back).
    pub fn up_to(&self, episodes: usize) -> &[ForgettingEvent] {
        let n = self.events.iter().take_while(|e| e.drop.episode < episodes).count();
        &self.events[..n]
    }

    /// Watches afresh at the start of layer `self.layer`, whose first row is `start`.
    fn start_layer(&mut self, curve: &ScoreCurve, schedule: Schedule<'_>, start: usize) {
        let layer = self.layer;
        let trained = &schedule.layer_subtasks[..layer.min(schedule.layer_subtasks.len())];
        let training = schedule.layer_subtasks.get(layer).copied();
        for (j, watch) in self.watches.iter_mut().enumerate() {
            let watched = trained.contains(&j) && training != Some(j) && start > 0;
            let explored = layer > 0
                && schedule.explored_ends.get(layer - 1) == Some(&true)
                && schedule.layer_subtasks.get(layer - 1) == Some(&j);
            let reference = (watched && !explored).then(|| {
                let episode = start - 1;
                Point { episode, score: curve.episode(episode).get(j).copied().unwrap_or(0.0) }
            });
            *watch = Watch { open: None, watched, armed: watched, reference, below: None, recovered: 0 };
        }
    }
}

impl Watch {
    /// Reads one row; returns an event (without subtask and layer) when one fires.
    fn read(&mut self, point: Point, threshold: f64, sustain: usize) -> Option<ForgettingEvent> {
        if !self.watched {
            return None;
        }
        // A layer start without a reference takes the first score it reads.
        let Some(reference) = self.reference else {
            self.reference = Some(point);
            return None;
        };
        if !self.armed {
            self.recovered = if point.score >= reference.score { self.recovered + 1 } else { 0 };
            if self.recovered >= sustain {
                *self = Self { armed: true, reference: Some(point), below: None, recovered: 0, ..*self };
            }
            return None;
        }
        if point.score > reference.score {
            self.reference = Some(point);
            self.below = None;
            return None;
        }
        if point.score >= reference.score - threshold {
            self.below = None;
            return None;
        }
        let (first, length, lowest) = self.below.map_or((point, 1, point), |(first, n, low)| {
            (first, n + 1, if point.score < low.score { point } else { low })
        });
        self.below = Some((first, length, lowest));
        if length >= sustain { self.fire() } else { None }
    }

    /// The end of the layer: a stretch below the reference that has begun counts.
    fn finish_layer(&mut self) -> Option<ForgettingEvent> {
        if self.armed && self.below.is_some() { self.fire() } else { None }
    }

    fn fire(&mut self) -> Option<ForgettingEvent> {
        let (reference, (drop, _, lowest)) = (self.reference?, self.below?);
        self.armed = false;
        self.below = None;
        self.recovered = 0;
        Some(ForgettingEvent { subtask: 0, layer: 0, reference, drop, lowest, found: 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(rows: &[[f64; 2]]) -> ScoreCurve {
        let mut c = ScoreCurve::new(2);
        rows.iter().for_each(|r| c.push(r));
        c
    }

    const QUICK: EventRule = EventRule { drop: 0.1, sustain: 2 };

    fn found(rows: &[[f64; 2]], layers: &[usize], ends: &[u64]) -> Vec<(usize, usize, usize, usize)> {
        let schedule = Schedule { layer_subtasks: layers, layer_ends: ends, maxes: &[1.0, 1.0], explored_ends: &[] };
        EventFinder::all(&curve(rows), schedule, QUICK)
            .iter()
            .map(|e| (e.subtask, e.layer, e.reference.episode, e.drop.episode))
            .collect()
    }

    #[test]
    fn a_subtask_nobody_trained_or_being_trained_never_fires() {
        // Layer 0 trains subtask 0 (3 episodes), layer 1 trains subtask 1.
        let rows = [[0.5, 0.9], [1.0, 0.1], [0.2, 0.0], [0.2, 0.5], [0.1, 0.0], [0.1, 0.9]];
        // Subtask 1 falls in layer 0 (not trained yet) and in layer 1 (being trained): no event.
        // Subtask 0 was 0.2 at its layer's end and stays there: no event either.
        assert_eq!(found(&rows, &[0, 1], &[3, 6]), vec![]);
    }

    #[test]
    fn a_sustained_drop_is_one_event_until_the_score_recovers() {
        let rows = [
            [1.0, 0.0],
            [0.9, 0.0], // layer 1 watches subtask 0 from 0.9
            [0.7, 0.0],
            [0.7, 0.0], // two rows below 0.8: an event dated at row 2
            [0.6, 0.0],
            [0.9, 0.0],
            [0.9, 0.0], // back at 0.9 twice: armed again
            [0.5, 0.0],
            [0.5, 0.0], // a second event
        ];
        assert_eq!(found(&rows, &[0, 1], &[2, 9]), vec![(0, 1, 1, 2), (0, 1, 6, 7)]);
    }

    #[test]
    fn an_event_is_told_by_its_onset_and_its_lowest_point_and_found_after_its_lag() {
        let rows = [[1.0, 0.0], [0.5, 0.0], [0.2, 0.0], [0.0, 0.0], [0.4, 0.0], [0.3, 0.0]];
        let schedule =
            Schedule { layer_subtasks: &[0, 1], layer_ends: &[1, 6], maxes: &[1.0, 1.0], explored_ends: &[] };
        let events = EventFinder::all(&curve(&rows), schedule, QUICK);
        let e = events.first().copied();
        assert_eq!(e.map(|e| (e.drop.episode, e.lowest.episode, e.found)), Some((1, 3, 2)));
        let info = SubtaskInfo { id: "refuel", name: "Refuel", max: 1.0, integral: false };
        assert_eq!(
            e.map(|e| e.describe(Some(&info))).as_deref(),
            Some("refuel 1.00 → 0.00, from ep 1, lowest ep 3 (L2)")
        );
    }

    #[test]
    fn a_blip_is_not_an_event_but_a_drop_at_the_layer_end_is() {
        let rows = [[1.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 0.0], [0.5, 0.0]];
        assert_eq!(found(&rows, &[0, 1], &[1, 5]), vec![(0, 1, 0, 4)]);
    }

    #[test]
    fn an_exploring_layer_end_score_is_no_reference() {
        // Layer 1 trains subtask 0 and halts on an exploring episode's 1.0; greedily the
        // policy scores 0.0 from the next layer on: no forgetting, only another measure.
        let rows = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]];
        let at = |explored: &[bool]| {
            let schedule =
                Schedule { layer_subtasks: &[0, 1], layer_ends: &[2, 5], maxes: &[1.0, 1.0], explored_ends: explored };
            EventFinder::all(&curve(&rows), schedule, QUICK).len()
        };
        assert_eq!(at(&[false, false]), 1);
        assert_eq!(at(&[true, false]), 0);
        // Taken from the first greedy score, the reference still catches a later drop.
        let rows = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.0], [0.0, 0.0], [0.0, 0.0]];
        let schedule =
            Schedule { layer_subtasks: &[0, 1], layer_ends: &[2, 5], maxes: &[1.0, 1.0], explored_ends: &[true] };
        let events = EventFinder::all(&curve(&rows), schedule, QUICK);
        assert_eq!(events.iter().map(|e| (e.reference.episode, e.drop.episode)).collect::<Vec<_>>(), vec![(2, 3)]);
    }

    #[test]
    fn reading_in_pieces_or_after_stepping_back_finds_the_same_events() {
        let rows = [[1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.5], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0]];
        let layers = [0, 1, 1];
        let ends = [1, 4, 7];
        let schedule = |n: usize| Schedule {
            layer_subtasks: &layers,
            layer_ends: &ends[..ends.iter().filter(|&&e| e as usize <= n).count()],
            maxes: &[1.0, 1.0],
            explored_ends: &[],
        };
        let whole = EventFinder::all(&curve(&rows), schedule(rows.len()), QUICK);
        let mut pieces = EventFinder::default();
        for n in 1..=rows.len() {
            pieces.update(&curve(&rows[..n]), schedule(n), QUICK);
        }
        pieces.update(&curve(&rows[..2]), schedule(2), QUICK);
        pieces.update(&curve(&rows), schedule(rows.len()), QUICK);
        assert_eq!(whole, pieces.events);
        assert!(!whole.is_empty());
    }
}
