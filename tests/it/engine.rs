//! Engine behaviour on LO*TZ: stepping grains agree, checkpoints replay exactly, the EA keeps its
//! invariants and CLL's long-term memory holds one entry per known state per non-final layer.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use cll_lab::Lab;
use cll_lab::builtin::{self, lotz};
use cll_lab::engine::Moment;
use cll_lab::experiment::Outcome;
use cll_lab::ids::StateId;
use cll_lab::scenario::{self, MemoryKind, Overrides, Scenario};
use proptest::prelude::*;

fn builtin(name: &str) -> Scenario {
    builtin::load(name).unwrap().into_inner()
}

/// A LO*TZ scenario with the given layers `(subtask, episodes)` and no halting.
fn lotz(bits: u32, layers: &[(&str, u64)], memory: MemoryKind, seed: u64) -> Scenario {
    let mut s = builtin("lotz-8");
    s.domain = scenario::DomainConfig::new(lotz::LotzDomainSpec, lotz::LotzConfig { bits });
    s.memory = memory;
    s.seed = seed;
    s.ea.mutation_rate = 1.0 / f64::from(bits);
    s.layers = layers
        .iter()
        .map(|(subtask, episodes)| scenario::LayerConfig {
            name: subtask.to_string(),
            subtask: subtask.to_string(),
            episodes: *episodes,
            halt_at: None,
            mutation_rate: None,
            epsilon: None,
        })
        .collect();
    s
}

fn lab(s: Scenario) -> Lab {
    Lab::new(builtin::validate(s, "test").unwrap()).unwrap()
}

#[test]
fn time_steps_episodes_and_layers_reach_the_same_run() {
    let s = builtin("lotz-8").with_overrides(&Overrides {
        seed: Some(5),
        memory: Some(MemoryKind::Cll),
        ..Overrides::default()
    });
    let mut whole = lab(s.clone());
    whole.run_to_end();
    let mut by_step = lab(s.clone());
    while !by_step.is_finished() {
        by_step.step();
    }
    let mut by_layer = lab(s);
    while !by_layer.is_finished() {
        by_layer.finish_layer();
    }
    assert_eq!(Outcome::of(&whole), Outcome::of(&by_step));
    assert_eq!(Outcome::of(&whole), Outcome::of(&by_layer));
    assert_eq!(whole.snapshot(), by_step.snapshot());
}

/// Q-learning's per-layer count of the pairs its training took: the states it met are exactly
/// those the training episodes' marks show, every met state had at least one action tried, and
/// a step-by-step run and a seek back count the same; the EA records no count.
#[test]
fn q_learning_counts_the_pairs_each_layer_tried() {
    let mut s = lotz(8, &[("lo", 30), ("tz", 30), ("lo", 30)], MemoryKind::Cll, 3);
    s.learner = scenario::LearnerKind::Q;
    let mut run = lab(s.clone());
    let actions = run.snapshot().info.actions();
    let agents = run.snapshot().info.agents();
    let mut met: Vec<Vec<std::collections::BTreeSet<usize>>> = vec![vec![Default::default(); agents]; 3];
    while !run.is_finished() {
        let layer = run.snapshot().position.layer;
        run.run_episode();
        for (agent, marks) in run.snapshot().marks.iter().enumerate() {
            met[layer][agent].extend(marks.iter().enumerate().filter(|(_, m)| **m != 0).map(|(s, _)| s));
        }
    }
    let outcome = Outcome::of(&run);
    for (layer, out) in outcome.layers.iter().enumerate() {
        let tried = out.pairs_tried.clone().unwrap();
        let of_met = out.pairs_of_visited_states.clone().unwrap();
        let truth: Vec<u64> = met[layer].iter().map(|m| (m.len() * actions) as u64).collect();
        assert_eq!(of_met, truth, "layer {}", layer + 1);
        for (t, (m, states)) in tried.iter().zip(of_met.iter().zip(&met[layer])) {
            assert!(*t >= states.len() as u64 && t <= m && *t > 0, "layer {}: {t} of {m}", layer + 1);
        }
    }
    let mut stepped = lab(s.clone());
    stepped.seek(Moment { episode: 45, time_step: 0 });
    stepped.seek(Moment { episode: 10, time_step: 0 });
    stepped.run_to_end();
    assert_eq!(Outcome::of(&stepped), outcome);
    s.learner = scenario::LearnerKind::Ea;
    let mut ea = lab(s);
    ea.run_to_end();
    assert!(Outcome::of(&ea).layers.iter().all(|l| l.pairs_tried.is_none() && l.pairs_of_visited_states.is_none()));
}

#[test]
fn stepping_back_and_forward_returns_to_an_identical_snapshot() {
    let s = builtin("lotz-20").with_overrides(&Overrides { memory: Some(MemoryKind::Cll), ..Overrides::default() });
    let mut a = lab(s.clone());
    // Into layer 2, mid-episode.
    a.finish_layer();
    for _ in 0..30 {
        a.run_episode();
    }
    for _ in 0..7 {
        a.step();
    }
    let here = a.moment();
    assert_eq!(here.time_step, 7);
    let reference = a.clone();

    // One time step back, then forward again.
    a.seek(Moment { time_step: here.time_step - 1, ..here });
    assert_eq!(a.moment().time_step, 6);
    a.step();
    assert_eq!(a.snapshot(), reference.snapshot());

    // One episode back (across the restore of a layer-start checkpoint), then forward.
    a.seek(Moment { episode: here.episode - 1, time_step: 0 });
    assert_eq!(a.moment(), Moment { episode: here.episode - 1, time_step: 0 });
    a.seek(here);
    assert_eq!(a.snapshot(), reference.snapshot());

    // Back to the very start and to the end: the same run as one straight through.
    a.seek(Moment::default());
    assert_eq!(a.curve().len(), 0);
    a.run_to_end();
    let mut straight = lab(s);
    straight.run_to_end();
    assert_eq!(Outcome::of(&a), Outcome::of(&straight));
}

#[test]
fn halting_ends_a_layer_at_its_score() {
    let mut l = lab(builtin("lotz-8"));
    l.finish_layer();
    let end = &l.layer_ends()[0];
    assert!(end.episodes < 1000, "halted after {} episodes", end.episodes);
    assert_eq!(end.scores[0], 8.0);
    assert_eq!(l.position().layer, 1);
    assert_eq!(l.position().layer_episode, 0);
}

#[test]
fn a_single_layer_trains_monolithically_and_cll_has_nothing_to_recall() {
    let mut l = lab(lotz(10, &[("lotz", 3000)], MemoryKind::Cll, 4));
    l.run_to_end();
    assert_eq!(l.layer_ends().len(), 1);
    assert_eq!(l.layer_ends()[0].scores[2], 25.0);
    assert_eq!(l.counters().decisions.ltm_draws, 0);
    assert!(l.snapshot().ltm.iter().all(|m| m.is_empty()));
}

#[test]
fn accepting_ties_accepts_more_offspring() {
    let count_accepted = |ties: bool| {
        let mut s = lotz(12, &[("lo", 400)], MemoryKind::Ll, 9);
        s.ea.accept_ties = ties;
        let mut l = lab(s);
        let mut accepted = 0;
        while !l.is_finished() {
            l.run_episode();
            accepted += u32::from(l.snapshot().last.unwrap().accepted);
        }
        accepted
    };
    assert!(count_accepted(true) > 2 * count_accepted(false));
}

#[test]
fn final_layer_cll_reintroduces_pairs_from_long_term_memory() {
    let mut l =
        lab(builtin("lotz-20").with_overrides(&Overrides { memory: Some(MemoryKind::Cll), ..Overrides::default() }));
    l.run_to_end();
    assert!(l.counters().decisions.ltm_draws > 0);
    let mut ll = lab(builtin("lotz-20"));
    ll.run_to_end();
    assert_eq!(ll.counters().decisions.ltm_draws, 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Within a layer the EA's recorded score of the layer's subtask never decreases, and the
    /// other subtasks' recorded scores change only when it improves (or at the first episode).
    #[test]
    fn ea_recorded_scores_keep_their_invariants(seed in any::<u64>(), bits in 2u32..24, order in 0usize..3) {
        let subtasks = [["lo", "tz", "lotz"], ["tz", "lo", "lotz"], ["lotz", "lo", "tz"]][order];
        let layers: Vec<(&str, u64)> = subtasks.iter().map(|s| (*s, 60)).collect();
        let mut l = lab(lotz(bits, &layers, MemoryKind::Cll, seed));
        l.run_to_end();
        let curve = l.curve();
        let mut start = 0usize;
        for (plan, end) in l.setup().layers.iter().zip(l.layer_ends()) {
            let stop = end.end_episode as usize;
            let cur = plan.subtask.index();
            for g in start + 1..stop {
                let (before, now) = (curve.episode(g - 1), curve.episode(g));
                prop_assert!(now[cur] >= before[cur]);
                if now[cur] == before[cur] {
                    prop_assert_eq!(before, now);
                }
            }
            start = stop;
        }
    }

    /// CLL's long-term memory holds exactly one entry per known state per non-final layer, tagged
    /// with that layer and holding that layer's action.
    #[test]
    fn long_term_memory_holds_one_entry_per_known_state_per_non_final_layer(
        seed in any::<u64>(), bits in 1u32..30, layers in 1usize..5, episodes in 1u64..40,
    ) {
        let names = ["lo", "tz", "lotz", "lo"];
        let plan: Vec<(&str, u64)> = names[..layers].iter().map(|s| (*s, episodes)).collect();
        let mut l = lab(lotz(bits, &plan, MemoryKind::Cll, seed));
        l.run_to_end();
        let snap = l.snapshot();
        let ends = snap.layer_ends;
        for (agent, ltm) in snap.ltm.iter().enumerate() {
            for state in 0..bits as u16 {
                let entries = ltm.entries(StateId(state));
                let expected: Vec<(u16, u8)> = ends[..ends.len() - 1]
                    .iter()
                    .filter_map(|e| {
                        let mask = e.policies[agent].masks[usize::from(state)];
                        (mask != 0).then(|| (e.layer as u16, mask.trailing_zeros() as u8))
                    })
                    .collect();
                let got: Vec<(u16, u8)> = entries.iter().map(|e| (e.layer, e.action.0)).collect();
                prop_assert_eq!(got, expected);
            }
        }
    }

    /// Long-term memory stays empty under standard layered learning.
    #[test]
    fn layered_learning_keeps_no_long_term_memory(seed in any::<u64>()) {
        let mut l = lab(lotz(8, &[("lo", 20), ("tz", 20), ("lotz", 20)], MemoryKind::Ll, seed));
        l.run_to_end();
        prop_assert!(l.snapshot().ltm.iter().all(|m| m.is_empty()));
    }
}
