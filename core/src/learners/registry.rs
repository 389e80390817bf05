//! The learners there are, one line each (its variant, its name in files and outputs, its type),
//! and what the lines make: the scenario's [`LearnerKind`] and [`AnyLearner`], the one value the
//! engine holds, which dispatches every [`Learner`] method by one `match` per call.

use super::{Change, Episode, Learner, Settings, Training};

/// `learners! { /// doc  Variant = "name" => Type, ... }`.
macro_rules! learners {
    ($($(#[$doc:meta])* $variant:ident = $name:literal => $learner:ty),+ $(,)?) => {
        /// Which learner trains the agents (its name in scenario files, outputs and reports).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        pub enum LearnerKind {
            $($(#[$doc])* #[serde(rename = $name)] $variant),+
        }

        $crate::named!(LearnerKind, "learner", $(LearnerKind::$variant => $name),+);

        /// The learner of a run, made from its settings.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum AnyLearner {
            $($variant($learner)),+
        }

        impl LearnerKind {
            /// [`Learner::TRAINS_COPY`].
            pub(crate) fn trains_copy(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::TRAINS_COPY),+ }
            }

            /// [`Learner::EXPLORES_IN_TRAINING`].
            pub fn explores_in_training(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::EXPLORES_IN_TRAINING),+ }
            }

            /// [`Learner::REEVALUATES_AT_LAYER_END`].
            pub(crate) fn reevaluates_at_layer_end(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::REEVALUATES_AT_LAYER_END),+ }
            }

            /// [`Learner::COUNTS_TRIED_PAIRS`].
            pub fn counts_tried_pairs(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::COUNTS_TRIED_PAIRS),+ }
            }

            /// [`Learner::MUTATES`].
            pub fn mutates(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::MUTATES),+ }
            }

            /// [`Learner::TAKES_INITIAL_POLICY`].
            pub(crate) fn takes_initial_policy(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::TAKES_INITIAL_POLICY),+ }
            }

            /// [`Learner::MERGES_LONG_TERM`].
            pub(crate) fn merges_long_term(self) -> bool {
                match self { $(Self::$variant => <$learner as Learner>::MERGES_LONG_TERM),+ }
            }

            /// [`Learner::CHANGE`].
            pub fn change(self) -> Change {
                match self { $(Self::$variant => <$learner as Learner>::CHANGE),+ }
            }
        }

        impl AnyLearner {
            /// The learner `kind` names, made from `settings`.
            pub(crate) fn new(kind: LearnerKind, settings: &Settings) -> Self {
                match kind { $(LearnerKind::$variant => Self::$variant(<$learner as Learner>::new(settings))),+ }
            }

            pub(crate) fn kind(&self) -> LearnerKind {
                match self { $(Self::$variant(_) => LearnerKind::$variant),+ }
            }

            /// [`Learner::table_kind`].
            pub fn table_kind(&self) -> $crate::memory::TableKind {
                match self { $(Self::$variant(l) => l.table_kind()),+ }
            }

            /// [`Learner::accepts`].
            pub(crate) fn accepts(&self, score: f64, best: f64, first: bool) -> bool {
                match self { $(Self::$variant(l) => l.accepts(score, best, first)),+ }
            }

            /// [`Learner::evaluation_writes`].
            pub(crate) fn evaluation_writes(&self) -> bool {
                match self { $(Self::$variant(l) => l.evaluation_writes()),+ }
            }

            /// [`Learner::layer_end_reading`].
            pub(crate) fn layer_end_reading<'t>(
                &self,
                table: &'t $crate::memory::WorkingMemory,
            ) -> std::borrow::Cow<'t, $crate::memory::WorkingMemory> {
                match self { $(Self::$variant(l) => l.layer_end_reading(table)),+ }
            }

            /// [`Learner::merge_long_term`].
            pub(crate) fn merge_long_term(
                &self,
                table: &mut $crate::memory::WorkingMemory,
                ltm: &$crate::memory::LongTermMemory,
            ) {
                match self { $(Self::$variant(l) => l.merge_long_term(table, ltm)),+ }
            }

            /// [`Learner::play_training`].
            pub(crate) fn play_training<D: $crate::domains::Domain, W: $crate::domains::Watch>(
                &self,
                domain: &D,
                training: Training,
                episode: Episode<'_, D::World>,
                ltm: &[$crate::memory::LongTermMemory],
                watch: &mut W,
                to_end: bool,
            ) -> u64 {
                match self { $(Self::$variant(l) => l.play_training(domain, training, episode, ltm, watch, to_end)),+ }
            }

            /// [`Learner::play_evaluation`].
            pub(crate) fn play_evaluation<D: $crate::domains::Domain, W: $crate::domains::Watch>(
                &self,
                domain: &D,
                episode: Episode<'_, D::World>,
                watch: &mut W,
            ) -> u64 {
                match self { $(Self::$variant(l) => l.play_evaluation(domain, episode, watch)),+ }
            }
        }
    };
}

learners! {
    /// The (1+1) evolutionary algorithm.
    Ea = "ea" => super::ea::Ea,
    /// Tabular Q-learning.
    Q = "q" => super::qlearning::QLearning,
}
