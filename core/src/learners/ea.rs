//! The (1+1) EA (REFERENCE-SIM §8.3): one episode is one generation. The offspring, a copy of
//! the parent with lazy first-visit mutation, plays the layer's subtask; it replaces the parent
//! if its score beats the best so far (the run's first episode is always accepted), and then
//! every other subtask is measured on a throw-away copy with mutation off, so measuring never
//! changes the policy. At a non-final layer's end the parent is measured again on every subtask.
//! In the final layer of CLL a mutation may take its action from long-term memory.

use std::borrow::Cow;

use super::learner::{Change, Episode, Learner, Settings, Training, drive};
use super::marks;
use super::state::{DecisionCounters, EaParams, MutationDraw};
use crate::domains::{Chooser, Domain, Watch, Watched};
use crate::ids::{ActionId, AgentId, StateId};
use crate::memory::{LongTermMemory, PairOrigin, TableKind, WorkingMemory};
use crate::rng::Rng;

/// The chooser of one EA episode over a set of working memories (offspring or a throw-away copy).
pub struct EaActor<'a> {
    pub(crate) tables: &'a mut [WorkingMemory],
    /// Per agent and state, this episode's [`marks`].
    pub(crate) marks: &'a mut [Vec<u8>],
    /// Mutation rate of this episode (0 for evaluations).
    pub(crate) rate: f64,
    pub(crate) draw: MutationDraw,
    /// Long-term memory and its probability, in the final layer of CLL.
    pub(crate) ltm: Option<(&'a [LongTermMemory], f64)>,
    pub(crate) counters: &'a mut DecisionCounters,
    /// Per agent (rows of `stride` states), the action of each state decided so far in this
    /// actor's part of the episode, [`UNDECIDED`] elsewhere: a repeat decision is one lookup
    /// instead of one in the agent's table and one in its marks.
    repeats: Vec<u8>,
    stride: usize,
}

/// A state the actor has not seen decided.
const UNDECIDED: u8 = u8::MAX;

impl<'a> EaActor<'a> {
    pub(crate) fn new(
        tables: &'a mut [WorkingMemory],
        marks: &'a mut [Vec<u8>],
        rate: f64,
        draw: MutationDraw,
        ltm: Option<(&'a [LongTermMemory], f64)>,
        counters: &'a mut DecisionCounters,
    ) -> Self {
        // Empty at first: a state decided before this actor was made is found by the first
        // decision's reading of the marks, and remembered then.
        let stride = marks.first().map_or(0, Vec::len);
        let repeats = vec![UNDECIDED; marks.len() * stride];
        Self { tables, marks, rate, draw, ltm, counters, repeats, stride }
    }
}

impl EaActor<'_> {
    fn redraw(&mut self, agent: usize, state: StateId, current: ActionId, rng: &mut Rng) -> (ActionId, PairOrigin) {
        if let Some((ltm, probability)) = self.ltm {
            let stored = ltm.get(agent).map_or(&[][..], |m| m.entries(state));
            if !stored.is_empty() && rng.chance(probability) {
                self.counters.ltm_draws += 1;
                let pick = stored[rng.index(stored.len())];
                return (pick.action, PairOrigin::LongTerm);
            }
        }
        let n = self.tables.get(agent).map_or(1, |t| t.num_actions()) as u32;
        let action = match self.draw {
            MutationDraw::Any => rng.below(n),
            MutationDraw::Other if n > 1 => (u32::from(current.0) + 1 + rng.below(n - 1)) % n,
            MutationDraw::Other => u32::from(current.0),
        };
        (ActionId(action as u8), PairOrigin::Mutation)
    }
}

impl Chooser for EaActor<'_> {
    /// The EA scores whole episodes, not steps.
    const READS_REWARDS: bool = false;

    /// A state decided before in the episode keeps its action and draws nothing: most decisions
    /// are that lookup, inlined into the step; the first decision in a state takes the rest.
    #[inline]
    fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        match self.repeat(agent, state) {
            Some(action) => action,
            None => self.first_decision(agent, state, rng),
        }
    }

    /// A state decided in this actor's part of the episode keeps its action to the end.
    #[inline(always)]
    fn repeat(&self, agent: AgentId, state: StateId) -> Option<ActionId> {
        let s = state.index();
        // A state past the stride would read another agent's row.
        let known = if s < self.stride { self.repeats.get(agent.index() * self.stride + s) } else { None };
        known.filter(|&&a| a != UNDECIDED).map(|&a| ActionId(a))
    }
}

impl EaActor<'_> {
    /// [`Self::decide`], remembering the action once the state is decided with it, exactly when
    /// the tables and marks give a repeat decision that action without a draw: nothing else
    /// changes a decided state's action during the episode.
    #[inline(never)]
    fn first_decision(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        let action = self.decide(agent, state, rng);
        let (a, s) = (agent.index(), state.index());
        let decided = self.marks.get(a).and_then(|m| m.get(s)).is_some_and(|f| f & marks::DECIDED != 0);
        let kept = self.tables.get(a).and_then(|t| t.action(state)) == Some(action);
        if decided
            && kept
            && s < self.stride
            && action.0 != UNDECIDED
            && let Some(slot) = self.repeats.get_mut(a * self.stride + s)
        {
            *slot = action.0;
        }
        action
    }

    /// A decision in a state not yet decided in this episode: a random action if the state is
    /// unknown, then the mutation test.
    fn decide(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        let a = agent.index();
        let Some(table) = self.tables.get_mut(a) else {
            return ActionId(0);
        };
        let mut mark = 0;
        let current = match table.action(state) {
            Some(action) => action,
            None => {
                let action = ActionId(rng.below(table.num_actions() as u32) as u8);
                table.set(state, action, PairOrigin::Random);
                self.counters.random_actions += 1;
                mark |= marks::NEW;
                action
            }
        };
        let flags = self.marks.get_mut(a).and_then(|m| m.get_mut(state.index()));
        let Some(flags) = flags else {
            return current;
        };
        if *flags & marks::DECIDED != 0 {
            return current;
        }
        *flags |= marks::DECIDED | mark;
        if self.rate <= 0.0 || !rng.chance(self.rate) {
            return current;
        }
        self.counters.mutations += 1;
        let (action, origin) = self.redraw(a, state, current, rng);
        let mut flags_now = marks::MUTATED;
        if origin == PairOrigin::LongTerm {
            flags_now |= marks::FROM_LTM;
        }
        if action != current {
            flags_now |= marks::CHANGED;
            if let Some(table) = self.tables.get_mut(a) {
                table.set(state, action, origin);
            }
        }
        if let Some(flags) = self.marks.get_mut(a).and_then(|m| m.get_mut(state.index())) {
            *flags |= flags_now;
        }
        action
    }
}

/// The (1+1) EA as a [`Learner`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ea {
    params: EaParams,
}

impl Learner for Ea {
    const TRAINS_COPY: bool = true;
    const EXPLORES_IN_TRAINING: bool = false;
    const REEVALUATES_AT_LAYER_END: bool = true;
    const COUNTS_TRIED_PAIRS: bool = false;
    const MUTATES: bool = true;
    const TAKES_INITIAL_POLICY: bool = true;
    const MERGES_LONG_TERM: bool = false;
    const CHANGE: Change = Change::Mutation;

    fn new(settings: &Settings) -> Self {
        Self { params: settings.ea }
    }

    fn table_kind(&self) -> TableKind {
        TableKind::Actions
    }

    fn accepts(&self, score: f64, best: f64, first: bool) -> bool {
        first || score > best || (self.params.accept_ties && score >= best)
    }

    /// An evaluation gives unknown states a random action.
    fn evaluation_writes(&self) -> bool {
        true
    }

    fn layer_end_reading<'t>(&self, table: &'t WorkingMemory) -> Cow<'t, WorkingMemory> {
        Cow::Borrowed(table)
    }

    fn merge_long_term(&self, _table: &mut WorkingMemory, _ltm: &LongTermMemory) {}

    fn play_training<D: Domain, W: Watch>(
        &self,
        domain: &D,
        training: Training,
        episode: Episode<'_, D::World>,
        ltm: &[LongTermMemory],
        watch: &mut W,
        to_end: bool,
    ) -> u64 {
        let Episode { world, tables, marks, rng, counters, .. } = episode;
        let chooser = EaActor::new(
            tables,
            marks,
            training.mutation_rate,
            self.params.draw,
            training.final_cll.then_some((ltm, self.params.ltm_probability)),
            counters,
        );
        drive(domain, world, &mut Watched { chooser, watch }, rng, to_end)
    }

    fn play_evaluation<D: Domain, W: Watch>(&self, domain: &D, episode: Episode<'_, D::World>, watch: &mut W) -> u64 {
        let Episode { world, tables, marks, rng, counters, .. } = episode;
        play_unmutated(domain, world, tables, marks, self.params.draw, counters, rng, watch)
    }
}

/// Plays the rest of an episode in `world` on `tables` with mutation off, as the EA measures a
/// policy: only states met for the first time get an action (a random one). `watch` sees every
/// decision. Returns the agent decisions made.
#[allow(clippy::too_many_arguments)]
pub fn play_unmutated<D: Domain, W: Watch>(
    domain: &D,
    world: &mut D::World,
    tables: &mut [WorkingMemory],
    marks: &mut [Vec<u8>],
    draw: MutationDraw,
    counters: &mut DecisionCounters,
    rng: &mut Rng,
    watch: &mut W,
) -> u64 {
    let chooser = EaActor::new(tables, marks, 0.0, draw, None, counters);
    domain.run_to_end(world, &mut Watched { chooser, watch }, rng)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::memory::TableKind;
    use proptest::prelude::{prop_assert_eq, proptest};

    /// The decision as the tables and marks give it, without the actor's remembered actions.
    fn plain_choose(actor: &mut EaActor, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        let a = agent.index();
        let known = actor.tables.get(a).and_then(|t| t.action(state));
        let decided = actor.marks.get(a).and_then(|m| m.get(state.index())).is_some_and(|f| f & marks::DECIDED != 0);
        match known {
            Some(action) if decided => action,
            _ => actor.decide(agent, state, rng),
        }
    }

    /// Tables of `agents` agents over `states` states, some states known and some decided
    /// before the actor is made, drawn from `seed`.
    fn setup(agents: usize, states: usize, seed: u64) -> (Vec<WorkingMemory>, Vec<Vec<u8>>, Vec<LongTermMemory>) {
        let mut r = Rng::from_seed(seed);
        let mut tables: Vec<_> = (0..agents).map(|_| WorkingMemory::new(states, 7, TableKind::Actions)).collect();
        let mut marks = vec![vec![0u8; states]; agents];
        for (t, m) in tables.iter_mut().zip(&mut marks) {
            for (s, mark) in m.iter_mut().enumerate() {
                if r.below(2) == 0 {
                    t.set(StateId(s as u16), ActionId(r.below(7) as u8), PairOrigin::Random);
                    if r.below(3) == 0 {
                        *mark = marks::DECIDED;
                    }
                }
            }
        }
        let ltm = tables
            .iter()
            .map(|t| {
                let mut l = LongTermMemory::new(states);
                l.store_layer(t, 0);
                l
            })
            .collect();
        (tables, marks, ltm)
    }

    proptest! {
        #[test]
        fn remembered_decisions_are_the_tables_decisions(
            seed: u64, agents in 1usize..4, states in 1usize..40, rate in 0usize..4, other: bool, use_ltm: bool,
            decisions in proptest::collection::vec((0usize..5, 0u16..48), 0..400),
        ) {
            let rate = [0.0, 0.05, 0.5, 1.0][rate];
            let draw = if other { MutationDraw::Other } else { MutationDraw::Any };
            let (mut t1, mut m1, ltm) = setup(agents, states, seed);
            let (mut t2, mut m2, _) = setup(agents, states, seed);
            let ltm = use_ltm.then_some((&ltm[..], 0.5));
            let (mut c1, mut c2) = (DecisionCounters::default(), DecisionCounters::default());
            let (mut r1, mut r2) = (Rng::from_seed(seed ^ 7), Rng::from_seed(seed ^ 7));
            let mut fast = EaActor::new(&mut t1, &mut m1, rate, draw, ltm, &mut c1);
            let mut plain = EaActor::new(&mut t2, &mut m2, rate, draw, ltm, &mut c2);
            // Agents and states past the tables too.
            for &(agent, state) in &decisions {
                let (agent, state) = (AgentId(agent as u8), StateId(state));
                prop_assert_eq!(fast.choose(agent, state, &mut r1), plain_choose(&mut plain, agent, state, &mut r2));
            }
            drop((fast, plain));
            prop_assert_eq!(&r1, &r2);
            prop_assert_eq!(c1, c2);
            prop_assert_eq!(&m1, &m2);
            for (a, b) in t1.iter().zip(&t2) {
                for s in (0..states as u16).map(StateId) {
                    prop_assert_eq!((a.action(s), a.origin(s)), (b.action(s), b.origin(s)));
                }
            }
        }
    }

    fn actor_run(
        rate: f64,
        draw: MutationDraw,
        ltm: Option<(&[LongTermMemory], f64)>,
        seed: u64,
    ) -> (Vec<WorkingMemory>, Vec<Vec<u8>>, DecisionCounters) {
        let mut tables = vec![WorkingMemory::new(4, 2, TableKind::Actions)];
        tables[0].set(StateId(0), ActionId(1), PairOrigin::Random);
        let mut marks = vec![vec![0u8; 4]];
        let mut counters = DecisionCounters::default();
        let mut rng = Rng::from_seed(seed);
        let mut actor = EaActor::new(&mut tables, &mut marks, rate, draw, ltm, &mut counters);
        for _ in 0..3 {
            actor.choose(AgentId(0), StateId(0), &mut rng);
        }
        (tables, marks, counters)
    }

    #[test]
    fn a_state_mutates_at_most_once_per_episode() {
        let (tables, marks, counters) = actor_run(1.0, MutationDraw::Other, None, 3);
        assert_eq!(counters.mutations, 1);
        assert_eq!(tables[0].action(StateId(0)), Some(ActionId(0)), "other-draw always flips");
        assert_eq!(marks[0][0] & (marks::DECIDED | marks::MUTATED | marks::CHANGED), 7);
    }

    #[test]
    fn rate_zero_never_mutates_and_unknown_states_get_random_actions() {
        let mut tables = vec![WorkingMemory::new(4, 2, TableKind::Actions)];
        let mut marks = vec![vec![0u8; 4]];
        let mut counters = DecisionCounters::default();
        let mut rng = Rng::from_seed(9);
        let mut actor = EaActor::new(&mut tables, &mut marks, 0.0, MutationDraw::Any, None, &mut counters);
        let first = actor.choose(AgentId(0), StateId(3), &mut rng);
        assert_eq!(actor.choose(AgentId(0), StateId(3), &mut rng), first);
        assert_eq!(counters.random_actions, 1);
        assert_eq!(counters.mutations, 0);
        assert_eq!(tables[0].origin(StateId(3)), Some(PairOrigin::Random));
    }

    #[test]
    fn final_layer_mutations_draw_from_long_term_memory() {
        let mut stored = WorkingMemory::new(4, 2, TableKind::Actions);
        stored.set(StateId(0), ActionId(0), PairOrigin::Random);
        let mut ltm = vec![LongTermMemory::new(4)];
        ltm[0].store_layer(&stored, 0);
        let (tables, marks, counters) = actor_run(1.0, MutationDraw::Any, Some((&ltm, 1.0)), 5);
        assert_eq!(counters.ltm_draws, 1);
        assert_eq!(tables[0].action(StateId(0)), Some(ActionId(0)));
        assert_eq!(tables[0].origin(StateId(0)), Some(PairOrigin::LongTerm));
        assert_ne!(marks[0][0] & marks::FROM_LTM, 0);
    }
}
