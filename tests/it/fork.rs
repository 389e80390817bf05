//! A prefix forked at the final layer's start is exactly the run it forks into: the whole engine
//! state at the fork point and at the end, and the batch line, for every learner, profile,
//! memory and long-term-memory probability.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use cll_lab::Lab;
use cll_lab::builtin;
use cll_lab::engine::same_prefix;
use cll_lab::experiment::batch::{forked_lines, record_line};
use cll_lab::scenario::{Overrides, Setting, ValidScenario};

fn point(source: &str, settings: &[(&str, &str)]) -> ValidScenario {
    let set = settings.iter().map(|(p, v)| Setting { path: p.to_string(), value: v.to_string() }).collect();
    builtin::open(source, &Overrides::default().set(set)).unwrap()
}

/// The points of one prefix: LL and CLL at several T, for one learner and profile, every layer
/// `episodes` long.
fn points(source: &str, learner: &str, profile: &str, episodes: &str) -> Vec<ValidScenario> {
    let layers = builtin::open(source, &Overrides::default()).unwrap().layers.len();
    let budgets: Vec<String> = (0..layers).map(|k| format!("layers.{k}.episodes")).collect();
    [("ll", "0.75"), ("cll", "0"), ("cll", "0.75"), ("cll", "1")]
        .iter()
        .map(|(memory, t)| {
            let mut settings =
                vec![("learner", learner), ("profile", profile), ("memory", *memory), ("ltm_probability", *t)];
            settings.extend(budgets.iter().map(|b| (b.as_str(), episodes)));
            point(source, &settings)
        })
        .collect()
}

fn cases() -> Vec<Vec<ValidScenario>> {
    let mut out = Vec::new();
    for learner in ["ea", "q"] {
        out.push(points("lotz-8", learner, "paper", "40"));
        for profile in ["paper", "compat-2014"] {
            out.push(points("uav-quick", learner, profile, "12"));
        }
    }
    out
}

#[test]
fn a_fork_is_the_run_it_forks_into_at_the_fork_and_at_the_end() {
    for group in cases() {
        let mut prefix = Lab::prefix(group[1].clone()).unwrap();
        prefix.run_to_final_layer();
        for scenario in &group {
            let mut direct = Lab::new(scenario.clone()).unwrap();
            direct.run_to_final_layer();
            let mut fork = prefix.fork(scenario.clone()).unwrap();
            assert_eq!(format!("{fork:?}"), format!("{direct:?}"), "{} at the fork", scenario.hash());
            direct.run_to_end();
            fork.run_to_end();
            assert_eq!(format!("{fork:?}"), format!("{direct:?}"), "{} at the end", scenario.hash());
        }
    }
}

#[test]
fn forked_lines_are_the_lines_each_point_gives_alone() {
    for group in cases() {
        let refs: Vec<&ValidScenario> = group.iter().collect();
        for run in [0, 3] {
            let (lines, simulated) = forked_lines(&refs, 5, run).unwrap();
            let alone: Vec<(String, u64)> = group.iter().map(|s| record_line(s, 5, run).unwrap()).collect();
            assert_eq!(lines, alone.iter().map(|(l, _)| l.clone()).collect::<Vec<_>>());
            // The shared layers are simulated once.
            let each: u64 = alone.iter().map(|(_, steps)| steps).sum();
            assert!(simulated < each, "{simulated} vs {each}");
        }
    }
}

#[test]
fn only_runs_equal_before_the_final_layer_fork() {
    let group = points("lotz-8", "ea", "paper", "40");
    assert!(group.iter().all(|s| same_prefix(&group[0], s)));
    let other_rate = point("lotz-8", &[("ea.mutation_rate", "0.5")]);
    let other_learner = point("lotz-8", &[("learner", "q")]);
    assert!(!same_prefix(&group[0], &other_rate) && !same_prefix(&group[0], &other_learner));
    let mut prefix = Lab::prefix(group[0].clone()).unwrap();
    let early = prefix.fork(group[1].clone()).unwrap_err().to_string();
    assert!(early.contains("final layer's start"), "{early}");
    prefix.run_to_final_layer();
    let refused = prefix.fork(other_rate).unwrap_err().to_string();
    assert!(refused.contains("differ before the final layer"), "{refused}");
    let not_prefix = Lab::new(group[0].clone()).unwrap().fork(group[1].clone()).unwrap_err().to_string();
    assert!(not_prefix.contains("only a prefix"), "{not_prefix}");
}

/// CLL with T = 0 never draws from long-term memory, and drawing its chance of 0 takes no random
/// number, so the EA under CLL at T = 0 is LL draw for draw: every score of every episode is
/// equal (a stronger statement than "statistically indistinguishable"). Q-learning's CLL is not:
/// it averages the stored values into the table before the final layer, whatever T.
#[test]
fn cll_at_t_zero_is_ll_for_the_ea_but_not_for_q_learning() {
    for (learner, same) in [("ea", true), ("q", false)] {
        let mut differing = 0;
        for seed in ["1", "2", "3"] {
            let run = |memory: &str| {
                let settings = [("learner", learner), ("memory", memory), ("ltm_probability", "0"), ("seed", seed)];
                let mut lab = Lab::new(point("uav-quick", &settings)).unwrap();
                lab.run_to_end();
                let curve = lab.curve();
                (0..curve.len()).map(|e| curve.episode(e).to_vec()).collect::<Vec<_>>()
            };
            let (ll, cll) = (run("ll"), run("cll"));
            assert_eq!(ll.len(), cll.len());
            if ll != cll {
                differing += 1;
            }
        }
        assert_eq!(differing == 0, same, "{learner}: {differing} of 3 seeds differ");
    }
}
