//! The step rules in their plain form, depot by depot and feature by feature, as they read
//! before the per-cell table, the looked-up state id and the threshold tests: the property tests
//! below hold the fast step to them over random worlds.

use super::super::features::{LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, NOP, REFUEL, TAKE_OFF, TRANSMIT};
use super::super::grid::step_toward;
use super::super::scan::find_unvisited;
use super::{PreStep, UavState, UavWorld, next_stages, random_move, reward};
use crate::builtin::uav::Uav;
use crate::domains::Chooser;
use crate::ids::{ActionId, AgentId, StateId};
use crate::rng::Rng;

fn at_depot(d: &Uav, x: i32, y: i32) -> bool {
    d.spec.depots.contains(&(x, y))
}

/// The nearest depot (first on ties) and its squared distance in the plane.
fn nearest_depot(d: &Uav, x: i32, y: i32) -> Option<((i32, i32), f64)> {
    let mut best: Option<((i32, i32), f64)> = None;
    for &(dx, dy) in &d.spec.depots {
        let d2 = f64::from((dx - x).pow(2) + (dy - y).pow(2));
        if best.is_none_or(|(_, b)| d2 < b) {
            best = Some(((dx, dy), d2));
        }
    }
    best
}

fn fuel_low(d: &Uav, u: &UavState) -> bool {
    let margin = u.fuel / u.depletion - 5.0;
    let nearest = nearest_depot(d, u.x, u.y).map_or(f64::INFINITY, |(_, d2)| d2) + f64::from(u.z * u.z);
    !(margin >= 0.0 && margin * margin > nearest)
}

fn state_id(fuel_low: bool, grounded: bool, at_depot: bool, above_90: bool, buffer: usize) -> StateId {
    let mut id = u16::from(fuel_low) | u16::from(grounded) << 1 | u16::from(at_depot) << 2 | u16::from(above_90) << 3;
    for (bit, threshold) in [(4, 1), (5, 5), (6, 10), (7, 20)] {
        if buffer >= threshold {
            id |= 1 << bit;
        }
    }
    StateId(id)
}

/// One time step of every UAV: for each UAV that decided, the reward of its decision (none if
/// the decision left it inactive).
pub(super) fn step<C: Chooser>(d: &Uav, w: &mut UavWorld, chooser: &mut C, rng: &mut Rng) -> Vec<Option<Option<f64>>> {
    if w.t >= w.time_steps {
        return vec![None; w.uavs.len()];
    }
    let rewards = (0..w.uavs.len()).map(|k| step_uav(d, w, k, chooser, rng)).collect();
    w.t += 1;
    rewards
}

fn step_uav<C: Chooser>(d: &Uav, w: &mut UavWorld, k: usize, chooser: &mut C, rng: &mut Rng) -> Option<Option<f64>> {
    let u = &w.uavs[k];
    if !u.active {
        return None;
    }
    let (x, y) = (u.x, u.y);
    let pre = PreStep {
        at_depot: at_depot(d, x, y),
        low: fuel_low(d, u),
        above_90: u.fuel / u.max_fuel > 0.9,
        grounded: u.grounded,
        buffer_5: w.buffers[k].len() >= 5,
        team: w.uavs.len() > 1,
    };
    w.team_maps[k].insert(x as usize, y as usize);
    w.buffers[k].push((x as u16, y as u16));
    if w.uavs[k].destination == Some((x, y)) {
        w.uavs[k].destination = None;
    }
    let state = state_id(pre.low, pre.grounded, pre.at_depot, pre.above_90, w.buffers[k].len());
    let action = chooser.choose(AgentId(k as u8), state, rng);
    execute(d, w, k, action, rng);
    let u = &mut w.uavs[k];
    if !(u.grounded && at_depot(d, u.x, u.y)) {
        u.fuel -= u.depletion;
    }
    if u.fuel <= 0.0 {
        u.active = false;
    }
    u.last_state = Some(state);
    u.last_action = Some(action);
    u.last_buffer_5 = pre.buffer_5;
    let reward = u.active.then(|| reward(w.kind, pre, action));
    if let Some(reward) = reward {
        u.stages = next_stages(u.stages, pre, action);
        chooser.reward(AgentId(k as u8), reward);
    }
    let (nx, ny) = (u.x as usize, u.y as usize);
    if !w.visited.contains(nx, ny) {
        w.visited.insert(nx, ny);
        w.visited_count += 1;
    }
    Some(reward)
}

fn execute(d: &Uav, w: &mut UavWorld, k: usize, action: ActionId, rng: &mut Rng) {
    let (width, height) = (d.spec.width as i32, d.spec.height as i32);
    match action {
        MOVE_TO_UNVISITED => {
            let u = &w.uavs[k];
            let target =
                u.destination.or_else(|| find_unvisited(&w.team_maps[k], d.spec.scan, (u.x, u.y), (width, height), rng));
            let u = &mut w.uavs[k];
            match target {
                Some(t) => {
                    u.destination = Some(t);
                    if !u.grounded {
                        (u.x, u.y) = step_toward(u.x, u.y, t.0, t.1);
                    }
                }
                None if !u.grounded => (u.x, u.y) = random_move(u.x, u.y, width, height, rng),
                None => {}
            }
        }
        TAKE_OFF => w.uavs[k].grounded = false,
        LAND => w.uavs[k].grounded = true,
        NOP => w.uavs[k].destination = None,
        MOVE_TO_DEPOT => {
            let u = &mut w.uavs[k];
            if !u.grounded
                && let Some(((dx, dy), _)) = nearest_depot(d, u.x, u.y)
            {
                (u.x, u.y) = step_toward(u.x, u.y, dx, dy);
            }
        }
        REFUEL => {
            let on_depot = at_depot(d, w.uavs[k].x, w.uavs[k].y);
            let u = &mut w.uavs[k];
            if u.grounded && on_depot {
                u.fuel = (u.fuel + u.refuel_rate).min(u.max_fuel);
            }
        }
        TRANSMIT => {
            let buffer = std::mem::take(&mut w.buffers[k]);
            let tag = w.uavs[k].tag;
            for j in 0..w.uavs.len() {
                let distinct = tag.is_none() || w.uavs[j].tag != tag;
                if j != k && distinct && w.uavs[j].active {
                    for (cx, cy) in buffer.to_vec() {
                        w.team_maps[j].insert(usize::from(cx), usize::from(cy));
                    }
                }
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::features::above_90_from;
    use super::*;
    use crate::builtin::uav::{ScanRule, TaskKind, TaskSpec, UavSpec, UavStart};
    use crate::domains::Domain;
    use crate::ids::SubtaskId;
    use proptest::prelude::{prop_assert, prop_assert_eq, proptest};

    /// Chooses from its own stream (so both steps see the same actions) and logs what it is told.
    struct Logging {
        rng: Rng,
        log: Vec<(u8, u16, u8)>,
        rewards: Vec<(u8, u64)>,
    }

    impl Chooser for Logging {
        fn choose(&mut self, agent: AgentId, state: StateId, _rng: &mut Rng) -> ActionId {
            let action = ActionId(self.rng.below(7) as u8);
            self.log.push((agent.0, state.0, action.0));
            action
        }

        fn reward(&mut self, agent: AgentId, reward: f64) {
            self.rewards.push((agent.0, reward.to_bits()));
        }
    }

    /// [`Logging`] that says it ignores rewards, as the EA does: the step computes none for it.
    struct Deaf(Logging);

    impl Chooser for Deaf {
        const READS_REWARDS: bool = false;

        fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
            self.0.choose(agent, state, rng)
        }

        fn reward(&mut self, agent: AgentId, reward: f64) {
            self.0.reward(agent, reward);
        }
    }

    /// A random world: its size, depots and UAVs drawn from `seed`, fuels near the 90 % and low
    /// thresholds as often as anywhere.
    fn world_of(seed: u64, kind: TaskKind, time_steps: usize) -> Uav {
        let mut r = Rng::from_seed(seed);
        let (width, height) = (1 + r.below(20) as usize, 1 + r.below(20) as usize);
        let cell = |r: &mut Rng| (r.below(width as u32) as i32, r.below(height as u32) as i32);
        let depots = (0..r.below(5)).map(|_| cell(&mut r)).collect();
        let uavs = (0..1 + r.below(4))
            .map(|_| {
                let (x, y) = cell(&mut r);
                let max_fuel = [100.0, 1.0, 37.3, 0.1, 7.0, 1e-3][r.index(6)];
                let share = [0.9, 1.0, 0.2, 0.05, 0.91, 0.89, r.unit()][r.index(7)];
                UavStart {
                    x,
                    y,
                    z: r.below(5) as i32 - 2,
                    fuel: max_fuel * share,
                    grounded: r.below(2) == 0,
                    max_fuel,
                    above_90_from: above_90_from(max_fuel),
                    refuel_rate: [10.0, 0.1, 3.3, max_fuel * 0.01][r.index(4)],
                    depletion: [1.0, 0.5, 2.0, max_fuel * 0.013][r.index(4)],
                    tag: [None, Some('A'), Some('B')][r.index(3)],
                }
            })
            .collect();
        let scan = if r.below(2) == 0 { ScanRule::Reference } else { ScanRule::Ring };
        Uav::new(UavSpec { width, height, depots, tasks: vec![TaskSpec { kind, time_steps, uavs }], scan })
    }

    proptest! {
        #[test]
        fn the_fast_step_is_the_plain_rules_step(
            seed: u64, kind in 0usize..3, steps in 1usize..150, new_z in proptest::option::of(-3i32..4),
        ) {
            let kind = TaskKind::ALL[kind];
            let d = world_of(seed, kind, steps);
            let (mut fast, mut plain) = (d.new_world(), d.new_world());
            let mut rngs = (Rng::from_seed(seed ^ 1), Rng::from_seed(seed ^ 1));
            d.reset(&mut fast, SubtaskId(0), &mut rngs.0);
            d.reset(&mut plain, SubtaskId(0), &mut rngs.1);
            let chooser = || Logging { rng: Rng::from_seed(seed ^ 2), log: Vec::new(), rewards: Vec::new() };
            let (mut a, mut b) = (chooser(), chooser());
            // A third world stepped for a chooser that ignores rewards.
            let (mut deaf_world, mut deaf) = (d.new_world(), Deaf(chooser()));
            let mut deaf_rng = Rng::from_seed(seed ^ 1);
            d.reset(&mut deaf_world, SubtaskId(0), &mut deaf_rng);
            let mut last_rewards = vec![None; fast.uavs.len()];
            // A fourth run in one call, when no altitude changes on the way.
            let mut whole = (d.new_world(), chooser(), Rng::from_seed(seed ^ 1));
            d.reset(&mut whole.0, SubtaskId(0), &mut whole.2);
            let whole_decisions = d.run_to_end(&mut whole.0, &mut whole.1, &mut whole.2);
            let mut decisions = 0;
            for t in 0..steps {
                // An altitude changed during the episode (as a test may place a UAV).
                if let Some(z) = new_z.filter(|_| t == steps / 2) {
                    fast.uavs[0].z = z;
                    plain.uavs[0].z = z;
                    deaf_world.uavs[0].z = z;
                }
                decisions += u64::from(d.step(&mut fast, &mut a, &mut rngs.0));
                d.step(&mut deaf_world, &mut deaf, &mut deaf_rng);
                for (k, decided) in step(&d, &mut plain, &mut b, &mut rngs.1).into_iter().enumerate() {
                    if let Some(reward) = decided {
                        last_rewards[k] = reward.map(f64::to_bits);
                    }
                }
                // The fast step keeps the stage flags only in the task that scores them.
                let mut scored = plain.clone();
                if kind != TaskKind::Refuel {
                    scored.uavs.iter_mut().for_each(|u| u.stages = 0);
                }
                prop_assert_eq!(&fast, &scored);
                prop_assert_eq!(&deaf_world, &scored);
                // The reward the lab shows for each UAV is the one its latest decision earned.
                let shown: Vec<_> = (0..fast.uavs.len()).map(|k| d.last_reward(&fast, k).map(f64::to_bits)).collect();
                prop_assert_eq!(&shown, &last_rewards);
            }
            prop_assert_eq!(&a.log, &b.log);
            prop_assert_eq!(&a.log, &deaf.0.log);
            prop_assert_eq!(&a.rewards, &b.rewards);
            prop_assert!(deaf.0.rewards.is_empty());
            prop_assert_eq!(&rngs.0, &rngs.1);
            prop_assert_eq!(&rngs.0, &deaf_rng);
            if new_z.is_none() {
                prop_assert_eq!((&whole.0, whole_decisions, &whole.1.log, &whole.2), (&fast, decisions, &a.log, &rngs.0));
            }
        }
    }

    /// Like the EA: a state's first decision draws its action from the episode's generator, and
    /// every later one repeats it without a draw, as it reports ([`Chooser::repeat`]).
    struct Repeating {
        actions: Vec<Option<u8>>,
    }

    impl Repeating {
        fn slot(agent: AgentId, state: StateId) -> usize {
            agent.index() * 256 + state.index()
        }
    }

    impl Chooser for Repeating {
        const READS_REWARDS: bool = false;

        fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
            ActionId(*self.actions[Self::slot(agent, state)].get_or_insert_with(|| rng.below(7) as u8))
        }

        fn repeat(&self, agent: AgentId, state: StateId) -> Option<ActionId> {
            self.actions[Self::slot(agent, state)].map(ActionId)
        }
    }

    #[test]
    fn a_run_that_leaves_settled_uavs_out_is_the_plain_rules_run() {
        let (mut settling_runs, mut waking_runs) = (0, 0);
        for seed in 0..600u64 {
            let kind = TaskKind::ALL[(seed % 3) as usize];
            let steps = 1 + (seed as usize * 7) % 90;
            // Most UAVs start grounded on a depot, where they settle.
            let mut spec = world_of(seed, kind, steps).spec().clone();
            let mut r = Rng::from_seed(seed ^ 3);
            for u in &mut spec.tasks[0].uavs {
                if !spec.depots.is_empty() && r.below(4) != 0 {
                    (u.x, u.y) = spec.depots[r.index(spec.depots.len())];
                    u.grounded = r.below(4) != 0;
                }
            }
            let d = Uav::new(spec);
            let (mut fast, mut plain) = (d.new_world(), d.new_world());
            let (mut fast_rng, mut plain_rng) = (Rng::from_seed(seed ^ 1), Rng::from_seed(seed ^ 1));
            d.reset(&mut fast, SubtaskId(0), &mut fast_rng);
            d.reset(&mut plain, SubtaskId(0), &mut plain_rng);
            // Half the states decided before the episode, as an EA's earlier layers leave them.
            let mut known = Rng::from_seed(seed ^ 4);
            let actions: Vec<Option<u8>> =
                (0..256 * fast.uavs.len()).map(|_| (known.below(2) == 0).then(|| known.below(7) as u8)).collect();
            let chooser = || Repeating { actions: actions.clone() };
            let (mut a, mut b) = (chooser(), chooser());
            // Some steps one by one first (as the lab makes them), then the rest in one run.
            let (mut fast_decisions, mut plain_decisions) = (0, 0);
            for _ in 0..(seed as usize * 5) % (steps + 1) {
                fast_decisions += u64::from(d.step(&mut fast, &mut a, &mut fast_rng));
            }
            let (settled_before, woken_before) = (super::super::settled::SETTLED.get(), super::super::settled::WOKEN.get());
            fast_decisions += d.run_to_end(&mut fast, &mut a, &mut fast_rng);
            settling_runs += usize::from(super::super::settled::SETTLED.get() > settled_before);
            waking_runs += usize::from(super::super::settled::WOKEN.get() > woken_before);
            for _ in 0..steps {
                plain_decisions += step(&d, &mut plain, &mut b, &mut plain_rng).iter().flatten().count() as u64;
            }
            if kind != TaskKind::Refuel {
                plain.uavs.iter_mut().for_each(|u| u.stages = 0);
            }
            assert_eq!(fast, plain, "seed {seed}");
            assert_eq!((fast_decisions, &fast_rng, &a.actions), (plain_decisions, &plain_rng, &b.actions), "seed {seed}");
        }
        // The runs do leave steps out, and UAVs settled until a buffer threshold do wake.
        assert!(settling_runs > 100, "{settling_runs} runs with a settled UAV");
        assert!(waking_runs > 50, "{waking_runs} runs with a settled UAV that decided again");
    }
}
