//! Forgetting events: the episodes at which a subtask's score falls below the best it has
//! reached by more than a threshold, the moments a user wants to jump to.

use crate::engine::ScoreCurve;

/// Fraction of a subtask's highest score a drop must exceed to count as forgetting.
pub const DEFAULT_DROP: f64 = 0.1;

/// One subtask falling below its best.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForgettingEvent {
    /// The episode (0-based index into the curve) whose score dropped.
    pub episode: usize,
    pub subtask: usize,
    /// The best score before the drop.
    pub best: f64,
    pub score: f64,
}

/// Finds forgetting events in a score curve, incrementally: feed the curve as it grows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventFinder {
    /// Per subtask: the best score so far and whether it is currently below it by the drop.
    best: Vec<f64>,
    below: Vec<bool>,
    seen: usize,
    pub events: Vec<ForgettingEvent>,
}

impl EventFinder {
    /// Reads the episodes of `curve` not yet read; `maxes` are the subtasks' highest scores.
    /// A curve shorter than what was read (the run stepped back) restarts the search.
    pub fn update(&mut self, curve: &ScoreCurve, maxes: &[f64], drop: f64) {
        if curve.len() < self.seen || self.best.len() != curve.subtasks() {
            *self = Self {
                best: vec![f64::NEG_INFINITY; curve.subtasks()],
                below: vec![false; curve.subtasks()],
                ..Self::default()
            };
        }
        for episode in self.seen..curve.len() {
            for (j, &score) in curve.episode(episode).iter().enumerate() {
                let threshold = drop * maxes.get(j).copied().unwrap_or(1.0);
                let best = self.best[j];
                if score > best {
                    self.best[j] = score;
                }
                let below = score < best - threshold;
                if below && !self.below[j] {
                    self.events.push(ForgettingEvent { episode, subtask: j, best, score });
                }
                self.below[j] = below;
            }
        }
        self.seen = curve.len();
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

    #[test]
    fn a_drop_beyond_the_threshold_is_one_event_until_the_score_recovers() {
        let c = curve(&[[0.5, 0.0], [1.0, 0.2], [0.95, 0.3], [0.2, 0.3], [0.1, 0.3], [1.0, 0.0], [0.5, 0.0]]);
        let mut f = EventFinder::default();
        f.update(&c, &[1.0, 1.0], 0.1);
        let found: Vec<(usize, usize)> = f.events.iter().map(|e| (e.episode, e.subtask)).collect();
        assert_eq!(found, vec![(3, 0), (5, 1), (6, 0)]);
        assert_eq!(f.events[0].best, 1.0);
    }

    #[test]
    fn reading_in_pieces_or_after_stepping_back_finds_the_same_events() {
        let rows = [[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.5], [0.0, 1.0]];
        let mut whole = EventFinder::default();
        whole.update(&curve(&rows), &[1.0, 1.0], 0.1);
        let mut pieces = EventFinder::default();
        for n in 1..=rows.len() {
            pieces.update(&curve(&rows[..n]), &[1.0, 1.0], 0.1);
        }
        pieces.update(&curve(&rows[..2]), &[1.0, 1.0], 0.1);
        pieces.update(&curve(&rows), &[1.0, 1.0], 0.1);
        assert_eq!(whole, pieces);
    }
}
