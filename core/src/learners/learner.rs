//! What a learner is to the engine: one trait holding everything in which learners differ, and
//! the values the engine hands it. The engine runs the layer schedule (episodes, the score curve,
//! layer ends, long-term memory stores, checkpoints) and asks the learner the rest.
//!
//! Speed: the methods that play run once per episode (or per step when a driver steps), each
//! learner's chooser is a concrete type, and [`super::AnyLearner`] dispatches by `match`, so every
//! decision is a monomorphised call.

use std::borrow::Cow;

use super::state::{DecisionCounters, EaParams, QParams, QTrace, TriedPairs};
use crate::domains::{Chooser, Domain, Watch};
use crate::memory::{LongTermMemory, TableKind, WorkingMemory};
use crate::rng::Rng;

/// The settings a learner is made from: the scenario's, resolved by its profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub(crate) ea: EaParams,
    pub(crate) q: QParams,
    /// Probability that a final-layer CLL change takes its action from long-term memory.
    pub(crate) ltm_probability: f64,
    /// Evaluations learn on a throw-away copy (`compat-2014`) instead of playing frozen.
    pub(crate) evaluation_learns: bool,
    /// Q-learning's final CLL layer samples exploration from long-term memory (after averaging).
    pub(crate) q_samples_long_term: bool,
    /// Layer ends read a Q-table after one greedy-visit update of every state (`compat-2014`).
    pub(crate) q_reads_updated_rows: bool,
}

/// The settings of one training episode, as the layer schedule gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Training {
    /// Episodes finished in the layer before this one, and the layer's budget.
    pub(crate) layer_episode: u64,
    pub(crate) layer_episodes: u64,
    /// The layer's mutation rate (the EA's).
    pub(crate) mutation_rate: f64,
    /// The layer's fixed exploitation parameter, if it sets one (Q-learning's).
    pub(crate) epsilon: Option<f64>,
    /// The final layer of CLL: changes may come from long-term memory.
    pub(crate) final_cll: bool,
}

/// The state an episode plays in.
pub struct Episode<'a, W> {
    pub(crate) world: &'a mut W,
    /// The policy it plays: a training episode's trained tables, an evaluation's copy or policy.
    pub(crate) tables: &'a mut [WorkingMemory],
    pub(crate) marks: &'a mut [Vec<u8>],
    pub(crate) trace: &'a mut QTrace,
    pub(crate) rng: &'a mut Rng,
    pub(crate) counters: &'a mut DecisionCounters,
    /// Per agent, the pairs taken, for learners that count them (the run's layer count; `None`
    /// for evaluations and replays).
    pub(crate) tried: Option<&'a mut [TriedPairs]>,
}

/// What changes a known pair within an episode when the change is not a draw from long-term
/// memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Change {
    /// A mutation redrew the action.
    Mutation,
    /// Value updates moved the greedy action.
    ValueUpdate,
}

/// A learner: how an episode trains the policy, how a policy is measured, and what CLL does with
/// it. The constants are facts that do not depend on settings, readable from a learner's name
/// ([`super::LearnerKind`]); the methods read the settings the learner was made from.
pub trait Learner: Copy + std::fmt::Debug + PartialEq + Send + Sync + 'static {
    /// A training episode plays a copy of the policy (the candidate), which replaces the policy
    /// when [`Learner::accepts`] its score; otherwise it trains the policy in place.
    const TRAINS_COPY: bool;
    /// A training episode explores, so its own score, recorded for its subtask, is not a greedy
    /// measurement of the policy.
    const EXPLORES_IN_TRAINING: bool;
    /// At a non-final layer's end the policy is measured again on every subtask, and those
    /// scores replace the recorded ones.
    const REEVALUATES_AT_LAYER_END: bool;
    /// Per agent, the distinct pairs each layer's training took are counted (`pairs_tried`).
    const COUNTS_TRIED_PAIRS: bool;
    /// Pairs change by mutations ([`super::marks::MUTATED`]), which claims and the lab count.
    const MUTATES: bool;
    /// A scenario's `initial_policy` can seed its tables.
    const TAKES_INITIAL_POLICY: bool;
    /// Under CLL, the tables are rewritten from long-term memory before the final layer
    /// ([`Learner::merge_long_term`]).
    const MERGES_LONG_TERM: bool;
    /// What changes a pair in an episode.
    const CHANGE: Change;

    fn new(settings: &Settings) -> Self;

    /// What its working memories hold.
    fn table_kind(&self) -> TableKind;

    /// Whether a training episode that scored `score` is kept, `best` being the subtask's
    /// recorded score and `first` telling the run's first episode.
    fn accepts(&self, score: f64, best: f64, first: bool) -> bool;

    /// Whether an evaluation writes to the tables it plays (then it plays a throw-away copy).
    fn evaluation_writes(&self) -> bool;

    /// A table as a layer end records its pairs.
    fn layer_end_reading<'t>(&self, table: &'t WorkingMemory) -> Cow<'t, WorkingMemory>;

    /// CLL before the final layer, for learners that [`Learner::MERGES_LONG_TERM`].
    fn merge_long_term(&self, table: &mut WorkingMemory, ltm: &LongTermMemory);

    /// One time step (or the rest) of a training episode. `ltm` is long-term memory, drawn from
    /// in the final layer of CLL. Returns the agent decisions made.
    fn play_training<D: Domain, W: Watch>(
        &self,
        domain: &D,
        training: Training,
        episode: Episode<'_, D::World>,
        ltm: &[LongTermMemory],
        watch: &mut W,
        to_end: bool,
    ) -> u64;

    /// The rest of an evaluation episode, greedy, in a world already reset. Returns the agent
    /// decisions made.
    fn play_evaluation<D: Domain, W: Watch>(&self, domain: &D, episode: Episode<'_, D::World>, watch: &mut W) -> u64;
}

/// Runs one time step, or the rest of the episode, and tells the chooser when the episode ends.
pub fn drive<D: Domain, C: Chooser>(
    domain: &D,
    world: &mut D::World,
    chooser: &mut C,
    rng: &mut Rng,
    to_end: bool,
) -> u64 {
    let decisions =
        if to_end { domain.run_to_end(world, chooser, rng) } else { u64::from(domain.step(world, chooser, rng)) };
    if domain.is_finished(world) {
        chooser.finish_episode();
    }
    decisions
}
