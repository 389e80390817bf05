//! Learners: how agents pick actions and change their working memory. Everything in which one
//! learner differs from another is its [`Learner`] implementation, one file each; the engine
//! calls the trait through [`AnyLearner`] and names no learner.
//!
//! Adding a learner: a file here with a type implementing [`Learner`], and one line in the
//! registry (`registry.rs`: its variant, its name in scenario files and outputs, its type).

pub mod ea;
mod learner;
pub mod qlearning;
mod registry;
mod state;

pub use ea::{Ea, EaActor};
pub use learner::{Change, Episode, Learner, Settings, Training, drive};
pub use qlearning::{QActor, QLearning};
pub use registry::{AnyLearner, LearnerKind};
pub use state::{
    DecisionCounters, EaParams, ExploitTest, MutationDraw, QParams, QTrace, QUpdate, TriedCount, TriedPairs,
};

/// Per-state marks of the running episode, one byte per state and agent.
pub mod marks {
    /// The state was met (and, for the EA, its mutation decided) in this episode.
    pub const DECIDED: u8 = 1;
    /// A mutation fired on the state's pair.
    pub const MUTATED: u8 = 2;
    /// The pair's action now differs from the one the episode started with.
    pub const CHANGED: u8 = 4;
    /// The new action was drawn from long-term memory.
    pub const FROM_LTM: u8 = 8;
    /// The state was unknown and got a random action.
    pub const NEW: u8 = 16;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::memory::TableKind;
    use crate::named::Named;

    fn settings(update: QUpdate, accept_ties: bool) -> Settings {
        Settings {
            ea: EaParams { draw: MutationDraw::Any, accept_ties, ltm_probability: 0.5 },
            q: QParams { alpha: 0.1, gamma: 0.9, exploit: ExploitTest::Fair, update },
            ltm_probability: 0.5,
            evaluation_learns: false,
            q_samples_long_term: true,
            q_reads_updated_rows: false,
        }
    }

    #[test]
    fn every_registered_learner_is_made_and_written_under_its_own_name() {
        assert_eq!(LearnerKind::names(), ["ea", "q"]);
        for &kind in LearnerKind::ALL {
            assert_eq!(AnyLearner::new(kind, &settings(QUpdate::OneStep, false)).kind(), kind);
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{}\"", kind.name()));
            assert_eq!(serde_json::from_str::<LearnerKind>(&json).unwrap(), kind);
        }
        assert!(serde_json::from_str::<LearnerKind>("\"Ea\"").is_err());
    }

    #[test]
    fn the_ea_keeps_improvements_and_ties_only_when_asked_and_q_learning_keeps_every_episode() {
        let ea = AnyLearner::new(LearnerKind::Ea, &settings(QUpdate::OneStep, false));
        assert!(ea.accepts(0.0, 1.0, true), "the run's first episode is always kept");
        assert!(ea.accepts(2.0, 1.0, false));
        assert!(!ea.accepts(1.0, 1.0, false));
        assert!(!ea.accepts(0.5, 1.0, false));
        let ties = AnyLearner::new(LearnerKind::Ea, &settings(QUpdate::OneStep, true));
        assert!(ties.accepts(1.0, 1.0, false));
        assert!(!ties.accepts(0.5, 1.0, false));
        let q = AnyLearner::new(LearnerKind::Q, &settings(QUpdate::OneStep, false));
        assert!(q.accepts(0.0, 1.0, false));
    }

    #[test]
    fn the_table_kind_is_the_learners_and_follows_q_learnings_update() {
        let kind = |learner, update| AnyLearner::new(learner, &settings(update, false)).table_kind();
        assert_eq!(kind(LearnerKind::Ea, QUpdate::AllActions), TableKind::Actions);
        assert_eq!(kind(LearnerKind::Q, QUpdate::OneStep), TableKind::Values);
        assert_eq!(kind(LearnerKind::Q, QUpdate::AllActions), TableKind::LinkedValues);
    }

    #[test]
    fn an_evaluation_plays_a_copy_exactly_when_it_writes() {
        let mut s = settings(QUpdate::OneStep, false);
        assert!(AnyLearner::new(LearnerKind::Ea, &s).evaluation_writes());
        assert!(!AnyLearner::new(LearnerKind::Q, &s).evaluation_writes());
        s.evaluation_learns = true;
        assert!(AnyLearner::new(LearnerKind::Q, &s).evaluation_writes());
    }
}
