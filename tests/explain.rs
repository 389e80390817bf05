//! Forgetting events and their explanation, where the truth is known: the event rule on the
//! paper's protocol, the pairs behind LO*TZ's lost ones, the counterfactual's exactness, the
//! UAV refuel collapse, and one truth per frame.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;

use cll_lab::engine::Moment;
use cll_lab::experiment::explain::{At, explain, explain_event};
use cll_lab::ids::SubtaskId;
use cll_lab::lab::Lab;
use cll_lab::metrics::{EventFinder, ForgettingEvent};
use cll_lab::scenario::{self, LearnerKind, MemoryKind, Overrides, Profile};

fn finished(source: &str, overrides: &Overrides, layers: Option<usize>) -> Lab {
    let mut s = scenario::open(source, overrides).unwrap().into_inner();
    if let Some(n) = layers {
        s.layers.truncate(n);
    }
    let mut lab = Lab::new(scenario::validate(s, source).unwrap());
    lab.navigate();
    lab.run_to_end();
    lab
}

fn events(lab: &Lab) -> Vec<ForgettingEvent> {
    let mut finder = EventFinder::default();
    lab.update_events(&mut finder);
    finder.events
}

/// Two layers of the paper's protocol: a handful of events per run and subtask at most, and
/// every drop of a learned subtask from one layer end to the next by over 10 % of its range is
/// among them.
#[test]
fn events_on_the_papers_two_layers_are_few_and_cover_every_layer_end_drop() {
    for learner in [LearnerKind::Q, LearnerKind::Ea] {
        for seed in 1..=3 {
            let lab = finished("uav-paper", &Overrides::default().learner(learner).seed(seed), Some(2));
            let found = events(&lab);
            let mut per_subtask: BTreeMap<usize, usize> = BTreeMap::new();
            for e in &found {
                *per_subtask.entry(e.subtask).or_default() += 1;
            }
            assert!(per_subtask.values().all(|&n| n <= 5), "{learner:?} seed {seed}: {per_subtask:?}");
            let ends = lab.layer_ends();
            let maxes: Vec<f64> = lab.snapshot().info.subtasks.iter().map(|s| s.max).collect();
            let trains: Vec<usize> = lab.setup().layers.iter().map(|l| l.subtask.index()).collect();
            for l in 1..ends.len() {
                for j in (0..maxes.len()).filter(|j| trains[..l].contains(j) && trains[l] != *j) {
                    let (before, after) = (ends[l - 1].scores[j], ends[l].scores[j]);
                    if after < before - 0.1 * maxes[j] {
                        assert!(
                            found.iter().any(|e| e.subtask == j && e.layer == l),
                            "{learner:?} seed {seed}: subtask {j} fell {before} -> {after} in layer {l}, no event: {found:?}"
                        );
                    }
                }
            }
            if learner == LearnerKind::Q {
                // Q-learning loses refuel in the take-off layer on every seed: exactly one event.
                assert_eq!(per_subtask.get(&0), Some(&1), "seed {seed}: {found:?}");
            }
        }
    }
}

/// Under LL the EA's leading ones are lost when the trailing-zeros layer mutates ones into
/// zeros: the pairs named for the first `lo` event are bits of the earlier LO prefix that went
/// from 1 to 0, and restoring all of them gives the whole earlier LO back.
#[test]
fn the_pairs_behind_a_lost_lo_are_prefix_bits_turned_to_zero() {
    for (source, bits) in [("lotz-8", 8u16), ("lotz-20", 20)] {
        for seed in 1..=20 {
            let lab = finished(source, &Overrides::default().memory(MemoryKind::Ll).seed(seed), None);
            let found = events(&lab);
            let Some((index, first)) = found.iter().enumerate().find(|(_, e)| e.subtask == 0) else {
                panic!("{source} seed {seed}: no lo event in {found:?}");
            };
            let explained = explain_event(&lab, index + 1, first, At::Drop).unwrap();
            assert!(!explained.pairs.is_empty(), "{source} seed {seed}");
            let lo = first.reference.score as u16;
            for p in &explained.pairs {
                assert!(p.state < lo.min(bits), "{source} seed {seed}: bit {} outside the LO prefix {lo}", p.state);
                assert_eq!(
                    (p.before.as_deref(), p.after.as_deref()),
                    (Some("1"), Some("0")),
                    "{source} seed {seed}: bit {}",
                    p.state
                );
            }
            assert_eq!(explained.restored_all_score, first.reference.score, "{source} seed {seed}");
            assert_eq!(explained.unrestored_score, first.drop.score, "{source} seed {seed}");
        }
    }
}

/// Replaying a measurement reproduces it bit for bit: with no pair restored, the drop's score;
/// the reference's own episode, the reference's score.
#[test]
fn the_counterfactual_replays_the_recorded_scores_exactly() {
    let cases = [
        ("lotz-20", Overrides::default().memory(MemoryKind::Cll).seed(4)),
        ("uav-quick", Overrides::default().learner(LearnerKind::Ea).seed(2).episodes(60)),
        ("uav-quick", Overrides::default().learner(LearnerKind::Q).seed(3).episodes(80)),
        ("uav-quick", Overrides::default().learner(LearnerKind::Q).profile(Profile::Compat2014).seed(1).episodes(80)),
    ];
    let mut checked = 0;
    for (source, overrides) in cases {
        let lab = finished(source, &overrides, None);
        for (i, e) in events(&lab).iter().enumerate() {
            let subtask = SubtaskId(e.subtask as u8);
            for point in [e.reference, e.drop, e.lowest] {
                let probe = lab.probe(point.episode, subtask).unwrap();
                assert_eq!(probe.recorded.to_bits(), point.score.to_bits());
                let replayed = lab.replay_probe(&probe, &probe.played, &mut ());
                assert_eq!(
                    replayed.to_bits(),
                    point.score.to_bits(),
                    "{source} {overrides:?} event {} at {point:?}",
                    i + 1
                );
            }
            let explained = explain_event(&lab, i + 1, e, At::Drop).unwrap();
            assert_eq!(explained.unrestored_score.to_bits(), e.drop.score.to_bits());
            checked += 1;
        }
    }
    assert!(checked >= 4, "{checked} events checked");
}

/// The refuel collapse of Q-learning's take-off layer: restoring every named row at the
/// collapse's lowest point gives back most of refuel's score.
#[test]
fn restoring_the_named_rows_gives_back_most_of_the_refuel_collapse() {
    for seed in 1..=3 {
        let lab = finished("uav-paper", &Overrides::default().learner(LearnerKind::Q).seed(seed), Some(2));
        let found = events(&lab);
        let (index, refuel) = found.iter().enumerate().find(|(_, e)| e.subtask == 0).unwrap();
        assert!(refuel.lowest.score < 0.2, "seed {seed}: {refuel:?}");
        let explained = explain_event(&lab, index + 1, refuel, At::Lowest).unwrap();
        let back = (explained.restored_all_score - explained.unrestored_score)
            / (refuel.reference.score - explained.unrestored_score);
        assert!(back >= 0.75, "seed {seed}: restoring gives back {back:.2} of the collapse: {explained:?}");
        let restoring = explained.restoring.as_ref().unwrap_or_else(|| panic!("seed {seed}: no restoring set"));
        assert!(restoring.score >= refuel.reference.score - 0.1, "seed {seed}");
        assert!(restoring.pairs.len() < explained.pairs.len(), "seed {seed}");
    }
}

/// `cll explain`'s request: filters pick events, and an event or a pair the run does not have
/// is an error naming what it has.
#[test]
fn an_explanation_is_filtered_and_refuses_what_the_run_does_not_have() {
    let lab = finished("lotz-8", &Overrides::default().memory(MemoryKind::Ll).seed(1), None);
    let all = explain(&lab, &Default::default()).unwrap().events.unwrap();
    assert!(all.len() >= 2, "{all:?}");
    let lo = cll_lab::experiment::explain::Request { subtask: Some("lo".into()), ..Default::default() };
    assert!(explain(&lab, &lo).unwrap().events.unwrap().iter().all(|e| e.subtask == "lo"));
    let second = cll_lab::experiment::explain::Request { event: Some(2), ..Default::default() };
    assert_eq!(explain(&lab, &second).unwrap().events.unwrap().iter().map(|e| e.index).collect::<Vec<_>>(), vec![2]);
    for (request, message) in [
        (cll_lab::experiment::explain::Request { event: Some(99), ..Default::default() }, "(1 to"),
        (
            cll_lab::experiment::explain::Request { subtask: Some("nope".into()), ..Default::default() },
            "allowed: lo, tz, lotz",
        ),
        (cll_lab::experiment::explain::Request { layer: Some(9), ..Default::default() }, "layers 1 to 3"),
        (cll_lab::experiment::explain::Request { pair: Some(("Z".into(), 1)), ..Default::default() }, "no agent"),
        (
            cll_lab::experiment::explain::Request { pair: Some(("0".into(), 99)), ..Default::default() },
            "states are 0 to 7",
        ),
    ] {
        let e = explain(&lab, &request).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains(message), "{e}");
    }
    let history =
        explain(&lab, &cll_lab::experiment::explain::Request { pair: Some(("0".into(), 3)), ..Default::default() })
            .unwrap()
            .history
            .unwrap();
    assert!(!history.history.is_empty());
    assert_eq!(history.pair.layer_ends.len(), 3);
    assert!(history.history.windows(2).all(|w| w[0].episode < w[1].episode && w[0].after == w[1].before));
}

/// Every panel of a frame shows the same moment: World's policy is the policy the Scores
/// measured (the EA's parent, Q-learning's greedy bits), labelled apart from the offspring.
#[test]
fn the_world_shows_the_policy_the_scores_measured() {
    use cll_lab::ui::view::world::WorldModel;
    use cll_lab::ui::{Action, App, Budget, ViewModel};
    for learner in [LearnerKind::Ea, LearnerKind::Q] {
        for source in ["lotz-8", "uav-quick"] {
            let overrides = Overrides::default().learner(learner).seed(1).episodes(40);
            let mut app = App::new(
                cll_lab::ui::open_labs(source, &overrides, None).unwrap(),
                Budget::Unlimited { episodes_per_tick: 1 },
            );
            for (i, actions) in [
                vec![Action::FinishEpisode],
                vec![Action::Step, Action::Step],
                vec![Action::FinishLayer],
                vec![Action::FinishLayer, Action::Step],
            ]
            .iter()
            .enumerate()
            {
                actions.iter().for_each(|a| app.update(*a));
                let vm = ViewModel::build(&app);
                let snap = app.lead().snapshot();
                let side = &vm.sides[0];
                assert_eq!(side.working.offspring, snap.candidate.is_some(), "{learner:?} {source} moment {i}");
                if let WorldModel::Lotz(strip) = &side.world.world {
                    let parent = &snap.policies[0];
                    let bits: String = (0..strip.policy.len())
                        .map(|s| match parent.pair_mask(cll_lab::ids::StateId(s as u16)) {
                            0b01 => '0',
                            0b10 => '1',
                            0 => '·',
                            _ => '?',
                        })
                        .collect();
                    assert_eq!(strip.policy.iter().collect::<String>(), bits, "{learner:?} moment {i}");
                    assert_eq!(strip.offspring.is_some(), snap.candidate.is_some());
                    // Between episodes, a policy without ties scores as its bits say on every
                    // subtask the run measured by evaluation (and, for the EA, on its own); the
                    // one Q-learning's training episode scored is said to be.
                    let row = snap.curve.episode(snap.curve.len() - 1);
                    if !snap.position.in_episode && !bits.contains('?') && !bits.contains('·') {
                        for (j, expected) in [(0, strip.lo as f64), (1, strip.tz as f64)] {
                            if snap.scored_in_training != Some(j) {
                                assert_eq!(row[j], expected, "{learner:?} moment {i} subtask {j}: {bits}");
                            }
                        }
                    }
                }
            }
            let _ = Moment::default();
        }
    }
}

/// What the explanation prints about restoring holds when replayed here: the named set ends
/// the drop, leaving out any one of its pairs does not, and a drop said not to end by
/// restoring every changed pair does not.
#[test]
fn the_restoring_claims_hold_when_replayed() {
    let cases = [
        ("lotz-8", Overrides::default().memory(MemoryKind::Ll).seed(1), None),
        ("lotz-8", Overrides::default().memory(MemoryKind::Ll).learner(LearnerKind::Q).seed(1), None),
        ("lotz-20", Overrides::default().memory(MemoryKind::Cll).seed(4), None),
        ("uav-paper", Overrides::default().learner(LearnerKind::Q).seed(1), Some(2)),
    ];
    let mut checked = 0;
    for (source, overrides, layers) in cases {
        let lab = finished(source, &overrides, layers);
        for (i, e) in events(&lab).iter().enumerate() {
            let explained = explain_event(&lab, i + 1, e, At::Drop).unwrap();
            let subtask = SubtaskId(e.subtask as u8);
            let drop = lab.probe(e.drop.episode, subtask).unwrap();
            let reference = lab.probe(e.reference.episode, subtask).unwrap();
            let with = |set: &[(usize, u16)]| {
                let mut policy = drop.played.clone();
                for &(agent, state) in set {
                    policy[agent].restore_state_from(&reference.policy[agent], cll_lab::ids::StateId(state));
                }
                lab.replay_probe(&drop, &policy, &mut ())
            };
            let all: Vec<(usize, u16)> = explained.pairs.iter().map(|p| (p.agent, p.state)).collect();
            assert_eq!(with(&all).to_bits(), explained.restored_all_score.to_bits(), "{source} event {}", i + 1);
            match &explained.restoring {
                Some(r) => {
                    assert!(with(&r.pairs) >= explained.ended_from, "{source} event {}", i + 1);
                    for left_out in 0..r.pairs.len() {
                        let mut fewer = r.pairs.clone();
                        fewer.remove(left_out);
                        assert!(with(&fewer) < explained.ended_from, "{source} event {}: {left_out}", i + 1);
                    }
                }
                None => assert!(with(&all) < explained.ended_from, "{source} event {}", i + 1),
            }
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} events checked");
}

/// Where a Q-learning layer halts on its training episode's score, World shows the greedy policy
/// and Scores that episode's score: the Scores say so (`~`), and World's episode row scores
/// exactly what they show.
#[test]
fn a_score_from_q_learnings_training_episode_is_said_to_be_and_matches_the_episode_row() {
    use cll_lab::ui::view::world::WorldModel;
    use cll_lab::ui::{Action, App, Budget, ViewModel};
    for seed in 1..=3 {
        let overrides = Overrides::default().learner(LearnerKind::Q).seed(seed);
        let mut app = App::new(
            cll_lab::ui::open_labs("lotz-8", &overrides, None).unwrap(),
            Budget::Unlimited { episodes_per_tick: 1 },
        );
        app.update(Action::FinishLayer);
        let snap = app.lead().snapshot();
        let Some(j) = snap.scored_in_training else {
            panic!("seed {seed}: the halting score is the training episode's")
        };
        let vm = ViewModel::build(&app);
        let side = &vm.sides[0];
        assert!(side.scores.latest.get(j).is_some() && side.scores.scored_in_training == Some(j));
        let WorldModel::Lotz(strip) = &side.world.world else { panic!() };
        let row = snap.curve.episode(snap.curve.len() - 1);
        let episode_lo = strip.episode.iter().take_while(|b| **b == 1).count() as f64;
        assert_eq!(j, 0, "seed {seed}");
        assert_eq!(row[0], episode_lo, "seed {seed}: the Scores' lo is the episode row's");
    }
}
