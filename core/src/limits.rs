//! What one run may cost, checked before it starts (docs/limits.md): the scores it records, the
//! agent decisions it simulates, and the work of setting up its world; and what a lesson's runs
//! may cost together. A scenario or lesson over a limit is refused with the limit named and the
//! option that raises it.

/// What a run, and a lesson's runs, may cost. A command takes them from its options and hands
/// them on with the scenario ([`crate::scenario::Overrides`]) or the records it reads; where no
/// command gave any, they are [`DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Bytes of recorded scores (8 per subtask and episode), `--max-curve-mb`.
    pub curve_bytes: u64,
    /// Agent decisions, evaluations included (an upper estimate), `--max-agent-steps`.
    pub agent_steps: u64,
    /// Grid cells times depots of a UAV world's set-up, `--max-setup`.
    pub setup: u64,
    /// Agent decisions of every run a lesson opens, its claims' runs included (the same upper
    /// estimate), `--max-lesson-steps`.
    pub lesson_steps: u64,
}

/// The defaults: 1 GB of scores, 10^12 agent decisions (hours of training), 10^9 cell-depot
/// pairs (a second or two of set-up), 10^10 agent decisions for a whole lesson (a few minutes:
/// about ten runs of `uav-paper`).
pub const DEFAULT: Limits =
    Limits { curve_bytes: 1 << 30, agent_steps: 1_000_000_000_000, setup: 1_000_000_000, lesson_steps: 10_000_000_000 };

impl Default for Limits {
    fn default() -> Self {
        DEFAULT
    }
}
