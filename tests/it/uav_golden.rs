#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The golden facts of REFERENCE-SIM §12 (facts 1–15 and 17) against the UAV world of the
//! `uav-paper` scenario with the reference scan, plus property tests of the world's invariants.
//! Facts 16 and 18–20 are covered elsewhere.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use cll_lab::builtin;
use cll_lab::builtin::uav::features::{self, LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, NOP, REFUEL, TAKE_OFF, TRANSMIT};
use cll_lab::builtin::uav::{ScanRule, Uav, UavConfig, UavIdentity, UavWorld, compile_policy};
use cll_lab::domains::{Chooser, Domain};
use cll_lab::ids::{ActionId, AgentId, StateId};
use cll_lab::learners::qlearning::update_all_actions;
use cll_lab::learners::{DecisionCounters, ExploitTest, QActor, QParams, QTrace, QUpdate};
use cll_lab::memory::{PairOrigin, TableKind, WorkingMemory};
use cll_lab::rng::Rng;
use cll_lab::scenario::PolicyRule;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Helpers

/// The UAV domain of `uav-paper` with the reference scan.
fn domain() -> &'static Uav {
    static DOMAIN: OnceLock<Uav> = OnceLock::new();
    DOMAIN.get_or_init(|| {
        let scenario = builtin::load("uav-paper").unwrap();
        let domain = scenario.into_inner().domain;
        let Some(config) = domain.get::<UavConfig>().cloned() else { panic!("uav-paper is not a UAV scenario") };
        Uav::new(config.spec(ScanRule::Reference, UavIdentity::Distinct))
    })
}

/// A fresh episode of `task` (`refuel`, `takeoff_survey` or `survey`).
fn world(task: &str) -> UavWorld {
    let d = domain();
    let mut w = d.new_world();
    d.reset(&mut w, d.info().subtask(task).unwrap(), &mut Rng::from_seed(0));
    w
}

/// Puts UAV `k` on (x, y) with `fuel`, airborne or grounded.
fn place(w: &mut UavWorld, k: usize, (x, y): (i32, i32), fuel: f64, grounded: bool) {
    let u = &mut w.uavs[k];
    (u.x, u.y, u.fuel, u.grounded) = (x, y, fuel, grounded);
}

/// A buffer entry / cell index of the 50-wide grid.
fn cell(x: i32, y: i32) -> (u16, u16) {
    (x as u16, y as u16)
}

/// A chooser that asks `pick` and logs every decision `(agent, state, action)`.
struct Scripted<F> {
    pick: F,
    log: Vec<(usize, StateId, ActionId)>,
}

impl<F: FnMut(usize, StateId) -> ActionId> Chooser for Scripted<F> {
    fn choose(&mut self, agent: AgentId, state: StateId, _rng: &mut Rng) -> ActionId {
        let action = (self.pick)(agent.index(), state);
        self.log.push((agent.index(), state, action));
        action
    }
}

fn scripted<F: FnMut(usize, StateId) -> ActionId>(pick: F) -> Scripted<F> {
    Scripted { pick, log: Vec::new() }
}

/// UAV `k` does its part of a time step with `action`; returns the state it decided in (`None`:
/// it made no decision).
fn step_one(w: &mut UavWorld, k: usize, action: ActionId, rng: &mut Rng) -> Option<StateId> {
    let mut chooser = scripted(|_, _| action);
    let decided = domain().step_uav(w, k, &mut chooser, rng);
    assert_eq!(decided, !chooser.log.is_empty());
    chooser.log.first().map(|&(_, s, _)| s)
}

/// [`step_one`] for a UAV that must decide, with a fixed seed.
fn decide(w: &mut UavWorld, k: usize, action: ActionId) -> StateId {
    step_one(w, k, action, &mut Rng::from_seed(1)).expect("the UAV is active and decides")
}

const ALL_ACTIONS: [ActionId; 7] = [MOVE_TO_UNVISITED, TAKE_OFF, LAND, NOP, MOVE_TO_DEPOT, REFUEL, TRANSMIT];

/// `hits` of `n` trials has probability `p`, within four standard errors.
fn assert_frequency(hits: usize, n: usize, p: f64, what: &str) {
    let f = hits as f64 / n as f64;
    let se = (p * (1.0 - p) / n as f64).sqrt();
    assert!((f - p).abs() <= 4.0 * se, "{what}: frequency {f} ({hits}/{n}), expected {p} ± {}", 4.0 * se);
}

/// One Q-learning decision of agent 0 in `s` on `table`, with a fresh trace (compat update).
fn q_choose(
    table: &mut WorkingMemory,
    s: StateId,
    epsilon: f64,
    exploit: ExploitTest,
    learn: bool,
    rng: &mut Rng,
) -> ActionId {
    let mut marks = vec![vec![0u8; table.states()]];
    let mut trace = QTrace::new(1);
    let mut counters = DecisionCounters::default();
    let mut actor = QActor {
        tables: std::slice::from_mut(table),
        marks: &mut marks,
        trace: &mut trace,
        epsilon,
        learn,
        params: QParams { alpha: 0.2, gamma: 0.1, exploit, update: QUpdate::AllActions },
        ltm: None,
        counters: &mut counters,
        tried: None,
    };
    actor.choose(AgentId(0), s, rng)
}

fn has(state: StateId, bit: u16) -> bool {
    state.0 & bit != 0
}

// ---------------------------------------------------------------------------------------------
// Facts 1–4: state ids and the fuel-low test

#[test]
fn fact01_initial_state_ids_are_17_for_refuel_and_30_for_takeoff_and_survey() {
    for (task, expected) in [("refuel", 17), ("takeoff_survey", 30), ("survey", 30)] {
        let mut w = world(task);
        let mut chooser = scripted(|_, _| NOP);
        domain().step(&mut w, &mut chooser, &mut Rng::from_seed(1));
        let states: Vec<(usize, u16)> = chooser.log.iter().map(|&(k, s, _)| (k, s.0)).collect();
        assert_eq!(states, (0..4).map(|k| (k, expected)).collect::<Vec<_>>(), "{task}");
    }
}

#[test]
fn fact02_airborne_at_14_14_with_fuel_20_is_state_17_and_low_iff_fuel_at_most_24() {
    let mut w = world("refuel");
    assert_eq!((w.uavs[0].x, w.uavs[0].y, w.uavs[0].z, w.uavs[0].fuel, w.uavs[0].grounded), (14, 14, -1, 20.0, false));
    assert_eq!(decide(&mut w, 0, NOP), StateId(17));
    assert_eq!(w.buffers[0].len(), 1);
    for z in [-1, 0] {
        let mut u = world("refuel").uavs[0].clone();
        u.z = z;
        for fuel in 0..=100 {
            u.fuel = f64::from(fuel);
            assert_eq!(domain().fuel_low(&u), fuel <= 24, "z {z}, fuel {fuel}");
        }
    }
}

#[test]
fn fact03_fuel_low_depends_on_z_at_2_2_and_at_depots() {
    for (z, low) in [(-1, true), (0, false)] {
        let mut w = world("refuel");
        place(&mut w, 0, (2, 2), 8.0, false);
        w.uavs[0].z = z;
        let s = decide(&mut w, 0, NOP);
        assert_eq!(has(s, features::FUEL_LOW), low, "(2,2) fuel 8 z {z}: state {}", s.0);
    }
    for (z, threshold) in [(-1, 6), (0, 5)] {
        for depot in [(49, 0), (0, 0), (0, 49), (49, 49)] {
            let mut u = world("refuel").uavs[0].clone();
            (u.x, u.y, u.z) = (depot.0, depot.1, z);
            for fuel in 0..=100 {
                u.fuel = f64::from(fuel);
                assert_eq!(domain().fuel_low(&u), fuel <= threshold, "depot {depot:?} z {z} fuel {fuel}");
            }
        }
        // The same through the state id at (0,0).
        for fuel in [threshold, threshold + 1] {
            let mut w = world("refuel");
            place(&mut w, 0, (0, 0), f64::from(fuel), false);
            w.uavs[0].z = z;
            let s = decide(&mut w, 0, NOP);
            assert_eq!(has(s, features::FUEL_LOW), fuel == threshold, "depot z {z} fuel {fuel}");
            assert!(has(s, features::AT_DEPOT));
        }
    }
}

#[test]
fn fact04_above_90_is_strict() {
    for (fuel, above) in [(90.0, false), (91.0, true)] {
        let mut w = world("survey");
        place(&mut w, 0, (10, 10), fuel, false);
        let s = decide(&mut w, 0, NOP);
        assert_eq!(has(s, features::ABOVE_90), above, "fuel {fuel}: state {}", s.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Facts 5–9: actions, fuel burn, deactivation

#[test]
fn fact05_refuel_grounded_on_a_depot_caps_at_100() {
    let mut w = world("takeoff_survey");
    place(&mut w, 0, (0, 0), 95.0, true);
    decide(&mut w, 0, REFUEL);
    let u = &w.uavs[0];
    assert_eq!((u.fuel, u.grounded, u.x, u.y), (100.0, true, 0, 0));
    assert_eq!(w.buffers[0].len(), 1);
}

#[test]
fn fact06_take_off_from_a_depot_burns_and_land_or_nop_on_a_depot_do_not() {
    let mut w = world("takeoff_survey");
    place(&mut w, 0, (0, 0), 95.0, true);
    decide(&mut w, 0, TAKE_OFF);
    let u = &w.uavs[0];
    assert_eq!((u.grounded, u.fuel, u.x, u.y), (false, 94.0, 0, 0));
    for action in [LAND, NOP] {
        let mut w = world("takeoff_survey");
        place(&mut w, 0, (0, 0), 95.0, true);
        decide(&mut w, 0, action);
        let u = &w.uavs[0];
        assert_eq!((u.grounded, u.fuel, u.x, u.y), (true, 95.0, 0, 0), "{action:?}");
    }
}

#[test]
fn fact07_off_depot_landing_and_grounded_steps_burn_fuel_without_moving() {
    let mut w = world("survey");
    place(&mut w, 0, (10, 10), 50.0, false);
    decide(&mut w, 0, LAND);
    assert_eq!((w.uavs[0].grounded, w.uavs[0].fuel), (true, 49.0));
    for action in ALL_ACTIONS {
        let mut w = world("survey");
        place(&mut w, 0, (10, 10), 50.0, true);
        decide(&mut w, 0, action);
        let u = &w.uavs[0];
        assert_eq!((u.x, u.y, u.fuel, u.grounded), (10, 10, 49.0, action != TAKE_OFF), "{action:?}");
    }
}

#[test]
fn fact08_fuel_1_on_a_depot_survives_only_a_landing() {
    for depot in [(49, 0), (0, 0), (0, 49), (49, 49)] {
        for action in ALL_ACTIONS {
            let mut w = world("refuel");
            place(&mut w, 0, depot, 1.0, false);
            decide(&mut w, 0, action);
            let u = &w.uavs[0];
            if action == LAND {
                assert_eq!((u.fuel, u.active), (1.0, true), "{depot:?} {action:?}");
            } else {
                assert_eq!((u.fuel, u.active), (0.0, false), "{depot:?} {action:?}");
                // An inactive UAV makes no more decisions and stays put.
                let (x, y) = (u.x, u.y);
                assert_eq!(step_one(&mut w, 0, MOVE_TO_DEPOT, &mut Rng::from_seed(2)), None);
                assert_eq!((w.uavs[0].x, w.uavs[0].y, w.uavs[0].fuel), (x, y, 0.0));
            }
        }
    }
}

#[test]
fn fact09_move_to_depot_steps_diagonally_toward_the_nearest_depot() {
    let mut w = world("survey");
    place(&mut w, 0, (10, 10), 50.0, false);
    decide(&mut w, 0, MOVE_TO_DEPOT);
    assert_eq!((w.uavs[0].x, w.uavs[0].y, w.uavs[0].fuel), (9, 9, 49.0));
    // Nearest depot (0,0), (49,0), (0,49), (49,49): one step toward it.
    for (from, to) in [((24, 24), (23, 23)), ((25, 24), (26, 23)), ((24, 25), (23, 26)), ((25, 25), (26, 26))] {
        for task in ["refuel", "survey"] {
            let mut w = world(task);
            place(&mut w, 0, from, 50.0, false);
            decide(&mut w, 0, MOVE_TO_DEPOT);
            assert_eq!((w.uavs[0].x, w.uavs[0].y), to, "{task} from {from:?}");
            assert_eq!(w.uavs[0].destination, None);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Facts 10–12: the unvisited-cell scan and transmit

/// How often each cell came out.
type Counts = BTreeMap<(i32, i32), usize>;

/// `trials` airborne UAVs at `from` with only their own cell marked each take one
/// `move_to_unvisited`: counts of the destinations and of the cells they moved to.
fn unvisited_choices(from: (i32, i32), trials: usize) -> (Counts, Counts) {
    let mut rng = Rng::from_seed(10);
    let (mut destinations, mut cells) = (BTreeMap::new(), BTreeMap::new());
    for _ in 0..trials {
        let mut w = world("refuel");
        place(&mut w, 0, from, 50.0, false);
        step_one(&mut w, 0, MOVE_TO_UNVISITED, &mut rng).unwrap();
        let u = &w.uavs[0];
        *destinations.entry(u.destination.unwrap()).or_insert(0) += 1;
        *cells.entry((u.x, u.y)).or_insert(0) += 1;
    }
    (destinations, cells)
}

#[test]
fn fact10_unvisited_scan_candidate_sets_and_frequencies() {
    let row1: Vec<(i32, i32)> = (23..=27).map(|c| (c, 1)).collect();
    // (start cell, its candidate cells)
    type Case = ((i32, i32), Vec<(i32, i32)>);
    let cases: [Case; 5] = [
        ((0, 0), vec![(0, 1), (1, 1), (2, 1)]),
        ((25, 0), row1),
        ((25, 1), vec![(24, 0), (24, 1), (25, 0), (26, 0), (26, 1)]),
        ((0, 25), vec![(0, 24), (1, 24), (1, 25)]),
        ((49, 49), vec![(48, 48), (48, 49), (49, 48)]),
    ];
    let trials = 3000;
    for (from, expected) in cases {
        let (destinations, _) = unvisited_choices(from, trials);
        assert_eq!(destinations.keys().copied().collect::<Vec<_>>(), expected, "from {from:?}");
        for (dest, n) in &destinations {
            assert_frequency(*n, trials, 1.0 / expected.len() as f64, &format!("from {from:?} to {dest:?}"));
        }
    }
    // From (0,0) the UAV moves to (0,1) w.p. 1/3 and to (1,1) w.p. 2/3.
    let (_, cells) = unvisited_choices((0, 0), trials);
    assert_eq!(cells.keys().copied().collect::<Vec<_>>(), vec![(0, 1), (1, 1)]);
    assert_frequency(cells[&(0, 1)], trials, 1.0 / 3.0, "(0,0) -> (0,1)");
    assert_frequency(cells[&(1, 1)], trials, 2.0 / 3.0, "(0,0) -> (1,1)");
}

#[test]
fn fact11_grounded_move_to_unvisited_keeps_the_cell_but_sets_a_destination() {
    let mut w = world("takeoff_survey");
    assert!(w.uavs[0].grounded);
    decide(&mut w, 0, MOVE_TO_UNVISITED);
    let u = &w.uavs[0];
    assert_eq!((u.x, u.y, u.grounded), (0, 0, true));
    let dest = u.destination.expect("a destination is chosen");
    assert!([(0, 1), (1, 1), (2, 1)].contains(&dest), "{dest:?}");
}

#[test]
fn fact12_transmit_marks_every_buffered_cell_in_the_others_maps() {
    let mut w = world("takeoff_survey");
    assert_eq!((w.uavs[0].x, w.uavs[0].y, w.uavs[1].x, w.uavs[1].y), (0, 0, 0, 49));
    // (0,0) is appended by the step itself.
    w.buffers[0] = [cell(5, 5), cell(5, 5), cell(6, 6)].into_iter().collect();
    let sent = [(0, 0), (5, 5), (6, 6)];
    for k in 1..4 {
        assert!(sent.iter().all(|&(x, y)| !w.team_maps[k].contains(x, y)));
    }
    decide(&mut w, 0, TRANSMIT);
    for k in 1..4 {
        for (x, y) in sent {
            assert!(w.team_maps[k].contains(x, y), "UAV {k} lacks ({x},{y})");
        }
    }
    assert!(w.buffers[0].is_empty());
    assert!(!w.team_maps[0].contains(5, 5));
    assert!(w.team_maps[0].contains(0, 0));
}

// ---------------------------------------------------------------------------------------------
// Facts 13–15: Q-learning's random draws, integer coin and update

#[test]
fn fact13_random_actions_are_uniform_and_the_integer_coin_exploits_half_the_time() {
    // Random actions: the exploring branch of Q-learning (ε = 0 never exploits) draws below(7).
    let s = StateId(17);
    let mut table = WorkingMemory::new(256, 7, TableKind::LinkedValues);
    table.set(s, MOVE_TO_UNVISITED, PairOrigin::Random);
    let mut rng = Rng::from_seed(13);
    let mut counts = [0usize; 7];
    let n = 70_000;
    for _ in 0..n {
        counts[q_choose(&mut table, s, 0.0, ExploitTest::IntegerCoin, false, &mut rng).index()] += 1;
    }
    for (a, c) in counts.iter().enumerate() {
        assert_frequency(*c, n, 1.0 / 7.0, &format!("random action {a}"));
    }
    // The integer coin with ε = 0.75: an exploiting decision runs the all-actions update, which
    // moves Q(s, move) off 0 because its stored reward is 1.
    table.set_stored_reward(s, MOVE_TO_UNVISITED, 1.0);
    let n = 20_000;
    let mut exploits = 0;
    for _ in 0..n {
        table.set_value(s, MOVE_TO_UNVISITED, 0.0);
        q_choose(&mut table, s, 0.75, ExploitTest::IntegerCoin, true, &mut rng);
        exploits += usize::from(table.value(s, MOVE_TO_UNVISITED) != 0.0);
    }
    assert_frequency(exploits, n, 0.5, "integer coin exploit with ε 0.75");
}

#[test]
fn fact14_worked_all_actions_q_update() {
    let (s, s2) = (StateId(17), StateId(49));
    let setup = || {
        let mut t = WorkingMemory::new(256, 7, TableKind::LinkedValues);
        t.set(s, MOVE_TO_UNVISITED, PairOrigin::Random);
        t.set(s2, MOVE_TO_UNVISITED, PairOrigin::Random);
        t.set_value(s2, NOP, 0.5);
        t.set_stored_reward(s, MOVE_TO_UNVISITED, 1.0);
        t.link_successor(s, MOVE_TO_UNVISITED, s2);
        t.set_stored_reward(s, REFUEL, 1.0);
        t.link_successor(s, REFUEL, s);
        t.set_stored_reward(s, TRANSMIT, 0.0);
        t.link_successor(s, TRANSMIT, s);
        t
    };
    let first = [0.21, 0.0, 0.0, 0.0, 0.0, 0.2042, 0.0042];
    let second = [0.378, 0.0, 0.0, 0.0, 0.0, 0.37092, 0.01092];
    let close = |got: &[f64], want: &[f64; 7], what: &str| {
        assert_eq!(got.len(), 7);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-12, "{what}: {got:?}, expected {want:?}");
        }
    };
    let mut table = setup();
    assert_eq!(table.max_over_successors(s, MOVE_TO_UNVISITED), 0.5);
    update_all_actions(&mut table, s, 0.2, 0.1);
    close(table.values(s), &first, "after one update");
    update_all_actions(&mut table, s, 0.2, 0.1);
    close(table.values(s), &second, "after two updates");
    // The same through two greedy visits of the learner, which choose `move` both times.
    let mut table = setup();
    let mut rng = Rng::from_seed(14);
    assert_eq!(q_choose(&mut table, s, 1.0, ExploitTest::IntegerCoin, true, &mut rng), MOVE_TO_UNVISITED);
    close(table.values(s), &first, "after one greedy visit");
    assert_eq!(q_choose(&mut table, s, 1.0, ExploitTest::IntegerCoin, true, &mut rng), MOVE_TO_UNVISITED);
    close(table.values(s), &second, "after two greedy visits");
}

#[test]
fn fact15_epsilon_quirk_dominant_action_frequency() {
    let s = StateId(30);
    let mut table = WorkingMemory::new(256, 7, TableKind::LinkedValues);
    table.set(s, TAKE_OFF, PairOrigin::Random);
    table.set_value(s, TAKE_OFF, 1.0);
    let mut rng = Rng::from_seed(15);
    let n = 20_000;
    for (exploit, p) in [(ExploitTest::IntegerCoin, 0.5 + 0.5 / 7.0), (ExploitTest::Fair, 0.3 + 0.7 / 7.0)] {
        let hits = (0..n).filter(|_| q_choose(&mut table, s, 0.3, exploit, false, &mut rng) == TAKE_OFF).count();
        assert_frequency(hits, n, p, &format!("{exploit:?} dominant action"));
    }
    assert_eq!(table.values(s)[TAKE_OFF.index()], 1.0, "learn = false leaves the table alone");
}

// ---------------------------------------------------------------------------------------------
// Fact 17: the P2 refuel trace of UAV A

fn rule(when: &[&str], action: &str) -> PolicyRule {
    PolicyRule { when: when.iter().map(|w| w.to_string()).collect(), action: action.to_string() }
}

/// Hand policy P2 of §12 fact 16 as an action per state id.
fn p2() -> Vec<ActionId> {
    compile_policy(&[
        rule(&["grounded", "at_depot", "!fuel_above_90"], "refuel"),
        rule(&["grounded"], "take_off"),
        rule(&["fuel_low", "at_depot"], "land"),
        rule(&["fuel_low"], "move_to_depot"),
        rule(&["buffer_20"], "transmit"),
        rule(&[], "move_to_unvisited"),
    ])
    .into_iter()
    .map(|a| a.expect("P2 covers every state"))
    .collect()
}

/// One step of UAV A in a trace: its state and action, then its cell and fuel after the step.
#[derive(Clone, Copy, Debug, PartialEq)]
struct TraceStep {
    state: u16,
    action: ActionId,
    cell: (i32, i32),
    fuel: f64,
}

/// The refuel episode with P2 for all 4 UAVs: UAV A's trace and the episode score.
fn p2_refuel_episode(seed: u64) -> (Vec<TraceStep>, f64) {
    let d = domain();
    let policy = p2();
    let mut rng = Rng::from_seed(seed);
    let mut w = d.new_world();
    d.reset(&mut w, d.info().subtask("refuel").unwrap(), &mut rng);
    let mut chooser = scripted(|_, s: StateId| policy[s.index()]);
    let mut trace = Vec::new();
    while !d.is_finished(&w) {
        let before = chooser.log.len();
        d.step(&mut w, &mut chooser, &mut rng);
        let &(k, state, action) = &chooser.log[before];
        assert_eq!(k, 0, "UAV A decides first at every step");
        trace.push(TraceStep { state: state.0, action, cell: (w.uavs[0].x, w.uavs[0].y), fuel: w.uavs[0].fuel });
    }
    (trace, d.score(&w))
}

/// Fact 17 up to t13 (the deterministic part): t0–12 toward the depot, t13 state 112 with
/// `move_to_unvisited` and fuel 6.
fn expected_prefix() -> Vec<TraceStep> {
    let mut out = Vec::new();
    for t in 0..13 {
        let state = match t {
            0..=3 => 17,
            4..=8 => 49,
            _ => 113,
        };
        let c = 13 - t;
        out.push(TraceStep { state, action: MOVE_TO_DEPOT, cell: (c, c), fuel: f64::from(19 - t) });
    }
    out
}

/// Fact 17 after a t13 detour to (2,0) or (2,1): t14–15 back to (0,0) with fuel 4, t16 land, t17–25
/// refuel to 94, t26 take off, t27 transmit.
fn expected_after_detour() -> Vec<TraceStep> {
    let step = |state, action, cell, fuel| TraceStep { state, action, cell, fuel };
    let mut out = vec![
        step(113, MOVE_TO_DEPOT, (1, 0), 5.0),
        step(113, MOVE_TO_DEPOT, (0, 0), 4.0),
        step(117, LAND, (0, 0), 4.0),
        step(119, REFUEL, (0, 0), 14.0),
        step(118, REFUEL, (0, 0), 24.0),
    ];
    out.extend((1..=7).map(|i| step(246, REFUEL, (0, 0), 24.0 + 10.0 * f64::from(i))));
    out.push(step(254, TAKE_OFF, (0, 0), 93.0));
    out.push(step(252, TRANSMIT, (0, 0), 92.0));
    out
}

#[test]
fn fact17_p2_refuel_trace_of_uav_a() {
    // The t13 cell is uniform over five and only (2,0) is the reference's; the first seed that
    // draws it is used (seed 1 with the current stream). With (0,0), (1,0) or (0,1) the UAV
    // reaches the depot earlier and the later timing shifts, see the next test.
    let (trace, score) = (0..100)
        .map(p2_refuel_episode)
        .find(|(trace, _)| trace[13].cell == (2, 0))
        .expect("some seed below 100 draws (2,0) at t13");
    assert_eq!(trace.len(), 35);
    assert_eq!(&trace[..13], &expected_prefix()[..]);
    assert_eq!(trace[13], TraceStep { state: 112, action: MOVE_TO_UNVISITED, cell: (2, 0), fuel: 6.0 });
    assert_eq!(&trace[14..28], &expected_after_detour()[..]);
    assert_eq!((trace[28].state, trace[28].action), (28, MOVE_TO_UNVISITED));
    assert_eq!(score, 1.0);
}

#[test]
fn fact17_p2_refuel_deterministic_part_and_score_for_every_seed() {
    let prefix = expected_prefix();
    let after = expected_after_detour();
    let candidates = [(0, 0), (1, 0), (2, 0), (0, 1), (2, 1)];
    let mut seen = BTreeSet::new();
    for seed in 0..60 {
        let (trace, score) = p2_refuel_episode(seed);
        assert_eq!(&trace[..13], &prefix[..], "seed {seed}");
        let t13 = trace[13];
        assert_eq!((t13.state, t13.action, t13.fuel), (112, MOVE_TO_UNVISITED, 6.0), "seed {seed}");
        assert!(candidates.contains(&t13.cell), "seed {seed}: {t13:?}");
        seen.insert(t13.cell);
        if [(2, 0), (2, 1)].contains(&t13.cell) {
            assert_eq!(&trace[14..28], &after[..], "seed {seed}");
            assert_eq!((trace[28].state, trace[28].action), (28, MOVE_TO_UNVISITED), "seed {seed}");
        } else {
            // On (0,0) a step or two earlier: land at t14 with fuel 6 (detour to (0,0) itself) or
            // at t15 with fuel 5 (detour to (1,0) or (0,1)).
            let (t, fuel) = if t13.cell == (0, 0) { (14, 6.0) } else { (15, 5.0) };
            assert_eq!(trace[t], TraceStep { state: 117, action: LAND, cell: (0, 0), fuel }, "seed {seed}");
        }
        assert_eq!(score, 1.0, "seed {seed}");
    }
    assert_eq!(seen.len(), candidates.len(), "every t13 cell occurs: {seen:?}");
}

// ---------------------------------------------------------------------------------------------
// Invariants of the world

/// The state ids that can occur at a decision: bit 4 set, buffer bits nested, never low and
/// above 90 % together.
fn admissible_states() -> BTreeSet<u16> {
    let mut out = BTreeSet::new();
    for (low, above) in [(false, false), (true, false), (false, true)] {
        for grounded in [false, true] {
            for depot in [false, true] {
                for buffer in [1, 5, 10, 20] {
                    out.insert(features::state_id(low, grounded, depot, above, buffer).0);
                }
            }
        }
    }
    out
}

#[test]
fn at_most_48_state_ids_are_admissible() {
    let states = admissible_states();
    assert_eq!(states.len(), 48);
    assert!(states.iter().all(|s| s & 16 != 0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn world_invariants_hold_under_fixed_action_sequences(
        seed in any::<u64>(),
        task in 0usize..3,
        actions in prop::collection::vec(0u8..7, 1..24),
        steps in 1usize..300,
    ) {
        let d = domain();
        let task = ["refuel", "takeoff_survey", "survey"][task];
        let mut rng = Rng::from_seed(seed);
        let mut w = d.new_world();
        d.reset(&mut w, d.info().subtask(task).unwrap(), &mut rng);
        // UAV k plays the sequence from offset k, one action per decision.
        let mut next = [0usize, 1, 2, 3];
        let mut chooser = scripted(|k: usize, _| {
            let a = actions[next[k] % actions.len()];
            next[k] += 1;
            ActionId(a)
        });
        let admissible = admissible_states();
        let mut was_inactive = [false; 4];
        let mut visited_before = 0;
        let mut distinct = BTreeSet::new();
        let mut t = 0;
        while !d.is_finished(&w) && t < steps {
            let decisions = chooser.log.len();
            d.step(&mut w, &mut chooser, &mut rng);
            t += 1;
            for &(k, s, _) in &chooser.log[decisions..] {
                prop_assert!(s.0 & 16 != 0, "UAV {} decided in state {} without bit 4", k, s.0);
                prop_assert!(admissible.contains(&s.0), "state {} is not admissible", s.0);
                prop_assert!(!was_inactive[k], "inactive UAV {} decided", k);
                distinct.insert(s.0);
            }
            for (k, u) in w.uavs.iter().enumerate() {
                prop_assert!(u.fuel <= u.max_fuel, "UAV {} fuel {} > {}", k, u.fuel, u.max_fuel);
                prop_assert!((0..50).contains(&u.x) && (0..50).contains(&u.y), "UAV {} at ({}, {})", k, u.x, u.y);
                prop_assert!(!(was_inactive[k] && u.active), "UAV {} became active again", k);
                was_inactive[k] |= !u.active;
            }
            let set = (0..50).flat_map(|x| (0..50).map(move |y| (x, y))).filter(|&(x, y)| w.visited.contains(x, y)).count();
            prop_assert_eq!(w.visited_count, set);
            prop_assert!(w.visited_count >= visited_before);
            visited_before = w.visited_count;
        }
        prop_assert!(distinct.len() <= 48);
    }
}
