//! A domain from outside the library: OneMax, a bitstring of `bits` whose one subtask `ones`
//! scores the count of ones. This file is the whole domain: its world, its scenario config and
//! checks, its built-in scenario, and a `main` that adds it to the lab's domains and hands over
//! to the same command line as `cll`:
//!
//! ```text
//! cargo run --release --example onemax -- run onemax --episodes 50 --format json
//! ```

use std::process::ExitCode;

use cll_lab::domains::shape::{AgentFields, AgentReward, BitStrip, WorldShape, policy_bit};
use cll_lab::domains::{Chooser, Domain, DomainInfo, SubtaskInfo};
use cll_lab::ids::{AgentId, StateId, SubtaskId};
use cll_lab::memory::WorkingMemory;
use cll_lab::rng::Rng;
use cll_lab::scenario::{Builtin, Cost, Registry, Spec, ValidScenario};
use serde::{Deserialize, Serialize};

/// Longest bitstring (state ids are 16-bit).
const MAX_BITS: u32 = 4096;
/// A bit not decided yet in the running episode.
const UNDECIDED: u8 = 2;

/// The built-in scenario: the EA learns to write every bit as a one.
const SCENARIO: &str = r#"{
  "name": "onemax",
  "description": "OneMax, a domain from outside the library: count the ones of a 16-bit string",
  "seed": 1,
  "domain": { "onemax": { "bits": 16 } },
  "learner": "ea",
  "memory": "ll",
  "ea": { "mutation_rate": 0.125, "mutation_draw": "other" },
  "layers": [
    { "name": "Ones", "subtask": "ones", "episodes": 400, "halt_at": 16 }
  ]
}
"#;

/// `"domain": {"onemax": {"bits": N}}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OnemaxConfig {
    bits: u32,
}

/// The domain as scenarios name it.
struct OnemaxSpec;

impl Spec for OnemaxSpec {
    const KIND: &'static str = "onemax";
    type Config = OnemaxConfig;
    type Domain = Onemax;

    fn builtins(&self) -> Vec<Builtin> {
        vec![Builtin { name: "onemax", text: SCENARIO }]
    }

    fn problems(&self, config: &OnemaxConfig, fail: &mut dyn FnMut(String, String)) {
        if !(1..=MAX_BITS).contains(&config.bits) {
            fail("domain.onemax.bits".into(), format!("must be between 1 and {MAX_BITS}, got {}", config.bits));
        }
    }

    fn subtask_ids(&self, _config: &OnemaxConfig) -> Vec<&'static str> {
        vec!["ones"]
    }

    fn score_max(&self, config: &OnemaxConfig, subtask: &str) -> Option<f64> {
        (subtask == "ones" && (1..=MAX_BITS).contains(&config.bits)).then_some(f64::from(config.bits))
    }

    fn cost(&self, config: &OnemaxConfig) -> Cost {
        Cost { agents: 1, steps: u64::from(config.bits), setup: None }
    }

    fn domain(&self, config: &OnemaxConfig, _scenario: &ValidScenario) -> Onemax {
        Onemax::new(config.bits as usize)
    }
}

/// OneMax over `bits` bits: one agent, a state per bit, actions 0 and 1.
#[derive(Clone, Debug)]
struct Onemax {
    info: DomainInfo,
}

impl Onemax {
    fn new(bits: usize) -> Self {
        Self {
            info: DomainInfo {
                agent_names: vec!["bitstring".to_string()],
                states: bits,
                action_names: vec!["0", "1"],
                action_labels: vec!["0", "1"],
                subtasks: vec![SubtaskInfo { id: "ones", name: "ones", integral: true, max: bits as f64 }],
            },
        }
    }
}

/// One episode's bitstring as it is being written.
#[derive(Clone, Debug, PartialEq)]
struct OnemaxWorld {
    bits: Vec<u8>,
    t: usize,
}

fn ones(bits: &[u8]) -> usize {
    bits.iter().filter(|b| **b == 1).count()
}

impl Domain for Onemax {
    type World = OnemaxWorld;

    fn info(&self) -> &DomainInfo {
        &self.info
    }

    fn new_world(&self) -> OnemaxWorld {
        OnemaxWorld { bits: vec![UNDECIDED; self.info.states], t: 0 }
    }

    fn reset(&self, world: &mut OnemaxWorld, _subtask: SubtaskId, _rng: &mut Rng) {
        world.bits.clear();
        world.bits.resize(self.info.states, UNDECIDED);
        world.t = 0;
    }

    fn step<C: Chooser>(&self, world: &mut OnemaxWorld, chooser: &mut C, rng: &mut Rng) -> u32 {
        let Some(bit) = world.bits.get_mut(world.t) else { return 0 };
        let action = chooser.choose(AgentId(0), StateId(world.t as u16), rng);
        *bit = action.0.min(1);
        world.t += 1;
        // Every one written is worth one.
        chooser.reward(AgentId(0), f64::from(action.0.min(1)));
        1
    }

    fn is_finished(&self, world: &OnemaxWorld) -> bool {
        world.t >= world.bits.len()
    }

    fn time_step(&self, world: &OnemaxWorld) -> usize {
        world.t
    }

    fn episode_length(&self, _subtask: SubtaskId) -> usize {
        self.info.states
    }

    fn score(&self, world: &OnemaxWorld) -> f64 {
        ones(&world.bits) as f64
    }

    fn state_label(&self, state: StateId) -> String {
        format!("bit {}", state.0)
    }

    fn shape(&self, world: &OnemaxWorld, policy: Option<&WorkingMemory>) -> WorldShape {
        let n = world.bits.len();
        let regions: Vec<char> = (0..n).map(|i| if policy_bit(policy, i) == '1' { 'O' } else { ' ' }).collect();
        let count = regions.iter().filter(|r| **r == 'O').count();
        let agent = AgentFields {
            state: format!("{}/{n} bits decided", world.t),
            action: world.t.checked_sub(1).and_then(|i| world.bits.get(i)).map_or("-".into(), |b| b.to_string()),
            reward: AgentReward::LastEpisode,
            last_state: (world.t > 0).then(|| StateId((world.t - 1) as u16)),
            ..AgentFields::default()
        };
        WorldShape {
            bits: Some(BitStrip { episode: world.bits.clone(), regions, note: format!("ones {count}") }),
            grid: None,
            agents: vec![agent],
        }
    }
}

fn main() -> ExitCode {
    cll_lab::cli::main(&Registry::builtin().with(OnemaxSpec), false)
}
