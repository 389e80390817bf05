//! Forgetting events and their explanation, where the truth is known: the event rule on the
//! paper's protocol, the pairs behind LO*TZ's lost ones, the counterfactual's exactness, the
//! UAV refuel collapse, and one truth per frame.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;

use cll_lab::builtin;
use cll_lab::engine::Moment;
use cll_lab::experiment::explain::{At, explain, explain_event};
use cll_lab::ids::SubtaskId;
use cll_lab::lab::Lab;
use cll_lab::metrics::{EventFinder, ForgettingEvent};
use cll_lab::scenario::{LearnerKind, MemoryKind, Overrides, Profile};

fn finished(source: &str, overrides: &Overrides, layers: Option<usize>) -> Lab {
    let mut s = builtin::open(source, overrides).unwrap().into_inner();
    if let Some(n) = layers {
        s.layers.truncate(n);
    }
    let mut lab = Lab::new(builtin::validate(s, source).unwrap()).unwrap();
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
            let info = lab.snapshot().info;
            for p in &explained.pairs {
                assert!(p.state < lo.min(bits), "{source} seed {seed}: bit {} outside the LO prefix {lo}", p.state);
                assert_eq!(
                    (info.mask_text(p.before).as_deref(), info.mask_text(p.after).as_deref()),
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
        // The set by name too, in the same order: agents A–D and the state's words.
        let names = &lab.snapshot().info.agent_names;
        let named: Vec<(usize, u16)> = restoring.named.iter().map(|p| (p.agent, p.state)).collect();
        assert_eq!(named, restoring.pairs, "seed {seed}");
        for p in &restoring.named {
            assert_eq!(p.agent_name, names[p.agent], "seed {seed}");
            assert_eq!(p.state_label, lab.state_label(cll_lab::ids::StateId(p.state)), "seed {seed}");
            assert!(["A", "B", "C", "D"].contains(&p.agent_name.as_str()), "seed {seed}: {p:?}");
        }
        let printed = cll_lab::experiment::explain::Printed::new(&explained, lab.snapshot().info);
        let json = serde_json::to_value(&printed).unwrap();
        let first = &json["restoring"]["named"][0];
        assert_eq!(first["agent_name"], restoring.named[0].agent_name.as_str(), "seed {seed}: {json}");
        assert_eq!(first["state_label"], restoring.named[0].state_label.as_str(), "seed {seed}");
        assert_eq!(json["restoring"]["pairs"][0][0], restoring.pairs[0].0, "seed {seed}: the old field stays");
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
                cll_lab::ui::open_labs(&cll_lab::scenario::Registry::builtin(), source, &overrides, None).unwrap(),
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
                if let WorldModel::Bits(strip) = &side.world.world {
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
                        let region = |r: char| strip.regions.iter().filter(|c| **c == r).count() as f64;
                        for (j, expected) in [(0, region('L')), (1, region('T'))] {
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
            cll_lab::ui::open_labs(&cll_lab::scenario::Registry::builtin(), "lotz-8", &overrides, None).unwrap(),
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
        let WorldModel::Bits(strip) = &side.world.world else { panic!() };
        let row = snap.curve.episode(snap.curve.len() - 1);
        let episode_lo = strip.episode.iter().take_while(|b| **b == 1).count() as f64;
        assert_eq!(j, 0, "seed {seed}");
        assert_eq!(row[0], episode_lo, "seed {seed}: the Scores' lo is the episode row's");
    }
}

/// A lotz run of Q-learning under CLL as its frames say, episode by episode: each row's greedy
/// masks (agent 0's, by state) as the row measured them, the masks CLL's averaging left at the
/// final layer's start, and each episode's marks. The rows up to the averaging layer's end come
/// from the run's LL twin, the same run until then (checked), which never averages.
struct Frames {
    masks: Vec<Vec<u8>>,
    averaged: Vec<u8>,
    marks: Vec<Vec<u8>>,
    /// The row of the averaging layer's last episode.
    boundary: usize,
}

fn unfinished(source: &str, overrides: &Overrides) -> Lab {
    let mut lab =
        Lab::new(builtin::validate(builtin::open(source, overrides).unwrap().into_inner(), source).unwrap()).unwrap();
    lab.navigate();
    lab
}

/// Runs `cll` to its end and `ll` (its twin) to its final layer's start, noting the frames.
fn frames(cll: &mut Lab, ll: &mut Lab) -> Frames {
    let masks_of = |lab: &Lab| -> Vec<u8> {
        let table = &lab.snapshot().policies[0];
        (0..table.states()).map(|s| table.pair_mask(cll_lab::ids::StateId(s as u16))).collect()
    };
    let layers = cll.setup().layers.len();
    let (mut masks, mut marks, mut averaged, mut boundary) = (Vec::new(), Vec::new(), Vec::new(), usize::MAX);
    while !cll.is_finished() {
        let before_final = cll.layer_ends().len() + 1 < layers;
        cll.run_episode();
        marks.push(cll.snapshot().marks[0].clone());
        if before_final {
            ll.run_episode();
            assert_eq!(ll.curve().episode(ll.curve().len() - 1), cll.curve().episode(cll.curve().len() - 1));
            masks.push(masks_of(ll));
            if cll.layer_ends().len() + 1 == layers {
                boundary = masks.len() - 1;
                averaged = masks_of(cll);
            } else {
                assert_eq!(masks_of(ll), masks_of(cll), "the twins differ before the final layer");
            }
        } else {
            masks.push(masks_of(cll));
        }
    }
    Frames { masks, averaged, marks, boundary }
}

/// The cause a row's marks give a change of a pair that stood at `before` (0: never set).
fn cause_of(flags: u8, before: u8) -> &'static str {
    if flags & cll_lab::learners::marks::FROM_LTM != 0 {
        "ltm"
    } else if flags & cll_lab::learners::marks::NEW != 0 || before == 0 {
        "first_visit"
    } else {
        "q_update"
    }
}

/// The truth of one pair's last change on the way from row `from` to row `to`: the episode, the
/// layer whose start made it (CLL's averaging), the cause.
fn last_change(
    f: &Frames,
    state: usize,
    from: usize,
    to: usize,
    final_layer: usize,
) -> (Option<usize>, Option<usize>, Option<String>) {
    let mut out = (None, None, None);
    let mut now = f.masks[from][state];
    for e in from + 1..=to {
        if e - 1 == f.boundary && f.averaged[state] != now {
            out = (Some(e - 1), Some(final_layer), Some("averaging".to_string()));
            now = f.averaged[state];
        }
        if f.masks[e][state] != now {
            let cause = cause_of(f.marks[e][state], now);
            out = (Some(e), None, Some(cause.to_string()));
            now = f.masks[e][state];
        }
    }
    out
}

fn bits_score(masks: &[u8], subtask: usize) -> Option<f64> {
    let bits: Option<Vec<u8>> = masks
        .iter()
        .map(|m| match m {
            0b01 => Some(0),
            0b10 => Some(1),
            _ => None,
        })
        .collect();
    let bits = bits?;
    let lo = bits.iter().take_while(|b| **b == 1).count();
    let tz = bits.iter().rev().take_while(|b| **b == 0).count();
    Some(match subtask {
        0 => lo,
        1 => tz,
        _ => lo * tz,
    } as f64)
}

/// At the end of the layer before the final one, CLL averages stored Q-values back into the
/// tables after that layer's last scores were measured. Every event whose reference, drop or
/// lowest point is that layer's last row is explained against the frames: the pairs named are
/// the states whose greedy action differs between the policy that earned the reference score
/// and the policy at the moment explained, restoring them scores what the reference policy's
/// bits say, each pair's last change is the episode and cause the frames show (averaging only
/// where averaging changed the greedy action), and an event before the final layer is explained
/// exactly as in the LL twin.
#[test]
fn explanations_at_the_averaging_boundary_match_the_frames() {
    let mut counts = BTreeMap::<&str, usize>::new();
    for (source, seeds) in [("lotz-8", 1..=240u64), ("lotz-20", 1..=30)] {
        for seed in seeds {
            let overrides = Overrides::default().learner(LearnerKind::Q).seed(seed);
            let mut cll = unfinished(source, &overrides.clone().memory(MemoryKind::Cll));
            let mut ll = unfinished(source, &overrides.memory(MemoryKind::Ll));
            let f = frames(&mut cll, &mut ll);
            let final_layer = cll.setup().layers.len();
            let ll_events = events(&ll);
            for (i, e) in events(&cll).iter().enumerate() {
                let r0 = e.reference.episode;
                for (at, moment) in [(At::Drop, e.drop), (At::Lowest, e.lowest)] {
                    let r1 = moment.episode;
                    if r0 != f.boundary && r1 != f.boundary {
                        continue;
                    }
                    let what = format!("{source} seed {seed} event {} at {at:?}", i + 1);
                    let x = explain_event(&cll, i + 1, e, at).unwrap();
                    let truth: Vec<usize> =
                        (0..f.masks[r0].len()).filter(|&s| f.masks[r0][s] != f.masks[r1][s]).collect();
                    let mut named: Vec<usize> = x.pairs.iter().map(|p| usize::from(p.state)).collect();
                    named.sort_unstable();
                    assert_eq!(named, truth, "{what}: {x:?}");
                    for p in &x.pairs {
                        let s = usize::from(p.state);
                        assert_eq!((p.before, p.after), (f.masks[r0][s], f.masks[r1][s]), "{what}: bit {s}");
                        let cause = p.cause.map(|c| cll_lab::named::Named::name(c).to_string());
                        assert_eq!(
                            (p.changed_at, p.at_layer_start, cause),
                            last_change(&f, s, r0, r1, final_layer),
                            "{what}: bit {s}"
                        );
                    }
                    assert_eq!(x.unrestored_score, moment.score, "{what}");
                    if let Some(score) = bits_score(&f.masks[r0], e.subtask) {
                        assert_eq!(x.restored_all_score, score, "{what}");
                        assert_eq!(x.reference_policy_score, score, "{what}");
                        if x.reference_measured_by == cll_lab::experiment::explain::Measured::Evaluation {
                            assert_eq!(score, e.reference.score, "{what}");
                        }
                        let given_back = if score == e.reference.score {
                            "reference score given back"
                        } else {
                            "a training reference its bits do not score"
                        };
                        *counts.entry(given_back).or_default() += 1;
                    }
                    if e.layer + 1 < final_layer {
                        // Before the final layer the twins are one run: the same explanation.
                        let twin = ll_events.iter().position(|t| t == e).unwrap_or_else(|| panic!("{what}: not in LL"));
                        assert_eq!(explain_event(&ll, twin + 1, e, at).as_ref(), Some(&x), "{what}");
                        *counts.entry("before the final layer, as LL").or_default() += 1;
                    }
                    if r0 == f.boundary {
                        *counts.entry("reference at the boundary").or_default() += 1;
                    }
                    if x.pairs.iter().any(|p| p.changed_at == Some(f.boundary) && p.at_layer_start.is_none()) {
                        *counts.entry("changed on the boundary episode").or_default() += 1;
                    }
                    if x.pairs.iter().any(|p| p.at_layer_start.is_some()) {
                        *counts.entry("changed by averaging").or_default() += 1;
                    }
                }
            }
        }
    }
    eprintln!("{counts:?}");
    for (what, least) in [
        ("reference at the boundary", 8),
        ("changed on the boundary episode", 2),
        ("changed by averaging", 2),
        ("before the final layer, as LL", 2),
        ("reference score given back", 8),
    ] {
        assert!(counts.get(what).copied().unwrap_or(0) >= least, "{what}: {counts:?}");
    }
}

/// A pair's history under Q-learning with CLL is the frames' sequence of its greedy action:
/// the averaging layer's last episode changes it as that episode's scores measured it, and the
/// averaging after it is a change of its own at the final layer's start; the values it gives at
/// the layer ends are the frames' there.
#[test]
fn a_pair_history_across_the_averaging_boundary_is_the_frames_sequence() {
    let mut averaged = 0;
    for seed in 1..=40u64 {
        let overrides = Overrides::default().learner(LearnerKind::Q).seed(seed);
        let mut cll = unfinished("lotz-8", &overrides.clone().memory(MemoryKind::Cll));
        let mut ll = unfinished("lotz-8", &overrides.memory(MemoryKind::Ll));
        let f = frames(&mut cll, &mut ll);
        let final_layer = cll.setup().layers.len();
        for state in 0..8u16 {
            let s = usize::from(state);
            let mut truth = Vec::new();
            let mut now = 0u8;
            for (e, masks) in f.masks.iter().enumerate() {
                if masks[s] != now {
                    let cause = cause_of(f.marks[e][s], now);
                    truth.push((e, None, now, masks[s], cause));
                    now = masks[s];
                }
                if e == f.boundary && f.averaged[s] != now {
                    truth.push((e, Some(final_layer), now, f.averaged[s], "averaging"));
                    now = f.averaged[s];
                    averaged += 1;
                }
            }
            let history = cll_lab::experiment::explain::pair_history(&cll, 0, state).unwrap();
            let got: Vec<_> = history
                .history
                .iter()
                .map(|c| (c.episode, c.at_layer_start, c.before, c.after, cll_lab::named::Named::name(c.cause)))
                .collect();
            assert_eq!(got, truth, "seed {seed} bit {state}");
            let ends: Vec<u8> = cll.layer_ends().iter().map(|e| f.masks[e.end_episode as usize - 1][s]).collect();
            let said: Vec<u8> = history.pair.layer_ends.iter().map(|e| e.action).collect();
            assert_eq!(said, ends, "seed {seed} bit {state}");
        }
    }
    assert!(averaged >= 10, "{averaged} changes by averaging");
}

/// The averaging boundary's known cases: on lotz-8, seed 665's second event (tz 4 → 1) is
/// bit 6 alone, whose restoring gives tz 4 back; seed 552's first event (lo 4 → 0 on the last
/// episode of the layer that averages) has the same causes and episodes under CLL as under LL,
/// and the history of its bit 0 keeps that episode's change.
#[test]
fn the_known_averaging_boundary_cases_are_explained_by_their_frames() {
    use cll_lab::experiment::explain::Request;
    let run = |seed: u64, memory: MemoryKind| {
        finished("lotz-8", &Overrides::default().learner(LearnerKind::Q).memory(memory).seed(seed), None)
    };
    let lab = run(665, MemoryKind::Cll);
    let x = explain(&lab, &Request { event: Some(2), ..Default::default() }).unwrap().events.unwrap().remove(0);
    assert_eq!((x.reference.episode, x.reference.score, x.drop.score), (1214, 4.0, 1.0));
    assert_eq!(x.pairs.iter().map(|p| p.state).collect::<Vec<_>>(), vec![6], "{x:?}");
    assert_eq!((x.restored_all_score, x.reference_policy_score), (4.0, 4.0));
    assert_eq!(x.restoring.map(|r| r.pairs), Some(vec![(0, 6)]));
    let whole = explain(&lab, &Request { event: Some(2), ..Default::default() }).unwrap();
    let markdown = cll_lab::experiment::explain::Printed::new(&whole, lab.snapshot().info).to_markdown();
    assert!(!markdown.contains("change of measure") && !markdown.contains("the same at both"), "{markdown}");

    let causes = |lab: &Lab| {
        let x = explain(lab, &Request { event: Some(1), ..Default::default() }).unwrap().events.unwrap().remove(0);
        x.pairs.iter().map(|p| (p.state, p.changed_at, p.at_layer_start, p.cause)).collect::<Vec<_>>()
    };
    let (cll, ll) = (run(552, MemoryKind::Cll), run(552, MemoryKind::Ll));
    let q = Some(cll_lab::experiment::explain::Cause::QUpdate);
    assert_eq!(causes(&cll), vec![(0, Some(287), None, q), (5, Some(287), None, q)]);
    assert_eq!(causes(&cll), causes(&ll));
    let history = |lab: &Lab| {
        let pair = Request { pair: Some(("0".into(), 0)), ..Default::default() };
        explain(lab, &pair).unwrap().history.unwrap()
    };
    let (h_cll, h_ll) = (history(&cll), history(&ll));
    let upto = |h: &cll_lab::experiment::explain::PairHistory| {
        h.history.iter().filter(|c| c.episode <= 287 && c.at_layer_start.is_none()).cloned().collect::<Vec<_>>()
    };
    assert_eq!(upto(&h_cll), upto(&h_ll));
    let at_287: Vec<_> =
        h_cll.history.iter().filter(|c| c.episode == 287).map(|c| (c.at_layer_start, c.cause)).collect();
    assert_eq!(
        at_287,
        vec![
            (None, cll_lab::experiment::explain::Cause::QUpdate),
            (Some(3), cll_lab::experiment::explain::Cause::Averaging)
        ]
    );
    assert_eq!(h_cll.pair.layer_ends[1].action, 0b01, "L2 ends on the change of episode 287 (action 0)");
}

/// A pair's history replayed in slices (of 1, 7 and 1000 episodes) is the one-call history bit
/// for bit, on both learners and memories and several seeds, with progress that only grows up
/// to the run's episodes; a replay stopped halfway holds the changes up to there.
#[test]
fn a_pair_history_in_slices_is_the_one_call_history() {
    use cll_lab::experiment::explain::{HistoryReplay, pair_history};
    let mut compared = 0;
    for (learner, memory, seed) in [
        (LearnerKind::Ea, MemoryKind::Ll, 3),
        (LearnerKind::Ea, MemoryKind::Cll, 4),
        (LearnerKind::Q, MemoryKind::Cll, 665),
        (LearnerKind::Q, MemoryKind::Ll, 552),
    ] {
        let overrides = Overrides::default().learner(learner).memory(memory).seed(seed);
        let lab = finished("lotz-8", &overrides, None);
        for state in [0u16, 3, 6] {
            let whole = pair_history(&lab, 0, state).unwrap();
            for slice in [1u64, 7, 1000] {
                let mut replay = HistoryReplay::new(&lab, 0, state).unwrap();
                let mut last = 0;
                while !replay.is_done() {
                    let p = replay.advance(slice);
                    assert!(p.done > last && p.done - last <= slice, "{p:?} after {last}");
                    assert_eq!(p.total, lab.moment().episode);
                    last = p.done;
                }
                assert_eq!(last, lab.moment().episode);
                assert_eq!(replay.finish(), whole, "{learner:?} {memory:?} seed {seed} state {state} slice {slice}");
                compared += 1;
            }
            let mut half = HistoryReplay::new(&lab, 0, state).unwrap();
            let middle = lab.moment().episode / 2;
            half.advance(middle);
            let before: Vec<_> = whole.history.iter().filter(|c| (c.episode as u64) < middle).cloned().collect();
            assert_eq!(half.finish().history, before, "seed {seed} state {state}, halfway");
        }
    }
    assert_eq!(compared, 4 * 3 * 3);
    assert!(HistoryReplay::new(&finished("lotz-8", &Overrides::default().seed(1), None), 0, 8).is_none());
}

/// The two printers of a pair's action mask, for every mask of both built-in domains: the narrow
/// form is the first action's short name and how many more (`·` for none), the full form every
/// name joined by `|` (`None` for none); bits past the domain's actions are not printed; and the
/// full form reads back into the mask.
mod mask_printers {
    use proptest::prelude::*;

    use super::{Lab, finished};
    use cll_lab::scenario::{LearnerKind, Overrides};

    fn domains() -> Vec<cll_lab::domains::DomainInfo> {
        ["lotz-8", "uav-quick"]
            .iter()
            .map(|s| {
                finished(s, &Overrides::default().learner(LearnerKind::Q).episodes(1), None).snapshot().info.clone()
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn the_printers_name_every_action_of_a_mask(mask in any::<u8>()) {
            for info in domains() {
                let names: Vec<&str> =
                    (0..info.actions()).filter(|a| mask & (1 << a) != 0).map(|a| info.action_labels[a]).collect();
                let narrow = match names.len() {
                    0 => "·".to_string(),
                    1 => names[0].to_string(),
                    n => format!("{}+{}", names[0], n - 1),
                };
                prop_assert_eq!(info.mask_label(mask), narrow);
                let full = info.mask_text(mask);
                prop_assert_eq!(full.clone(), (!names.is_empty()).then(|| names.join("|")));
                let known = (0..info.actions()).fold(0u8, |m, a| m | (1 << a));
                prop_assert_eq!(info.mask_named(full.as_deref()), Ok(mask & known));
            }
        }
    }

    /// Reading a name that is none of the domain's actions is an error that names it and the
    /// allowed names; an empty name too.
    #[test]
    fn reading_an_unknown_action_name_is_an_error_naming_the_allowed_ones() {
        let lotz = &domains()[0];
        assert_eq!(lotz.mask_named(None), Ok(0));
        assert_eq!(lotz.mask_named(Some("1|0")), Ok(0b11));
        let e = lotz.mask_named(Some("0|fly")).unwrap_err();
        assert_eq!(e.to_string(), "unknown action \"fly\"; allowed: 0, 1");
        assert!(lotz.mask_named(Some("")).unwrap_err().to_string().starts_with("unknown action \"\""));
        let uav = &domains()[1];
        let e = uav.mask_named(Some("refuel|0")).unwrap_err().to_string();
        assert!(e.contains("\"0\"") && uav.action_labels.iter().all(|l| e.contains(l)), "{e}");
    }

    /// `cll explain --format json` writes each pair's value by name: read back, the names are
    /// the explanation's masks.
    #[test]
    fn explain_json_names_read_back_into_the_masks() {
        let overrides = Overrides::default().learner(LearnerKind::Q).seed(3).episodes(80);
        let lab: Lab = finished("uav-quick", &overrides, None);
        let info = lab.snapshot().info;
        let x = cll_lab::experiment::explain::explain(&lab, &Default::default()).unwrap();
        let json = serde_json::to_value(cll_lab::experiment::explain::Printed::new(&x, info)).unwrap();
        let events = x.events.as_ref().unwrap();
        let mut pairs = 0;
        for (e, je) in events.iter().zip(json["events"].as_array().unwrap()) {
            for (p, jp) in e.pairs.iter().zip(je["pairs"].as_array().unwrap()) {
                for (mask, field) in [(p.before, &jp["before"]), (p.after, &jp["after"])] {
                    assert_eq!(info.mask_named(field.as_str()), Ok(mask), "{field}");
                }
                pairs += 1;
            }
        }
        assert!(pairs >= 2, "{pairs} pairs");
    }
}
