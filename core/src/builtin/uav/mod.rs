//! The UAV surveying world of the reference simulator (REFERENCE-SIM §1–§6): UAVs on a grid with
//! refuelling depots, learning to refuel, to take off and survey, and to survey the whole grid.

mod cells;
mod config;
pub mod features;
pub mod grid;
mod import;
mod low;
pub mod scan;
mod spec;
pub(crate) mod world;

use crate::domains::shape::{AgentFields, AgentReward, Grid, GridAgent, WorldShape};
use crate::domains::{Chooser, Domain, DomainInfo, SubtaskInfo};
use crate::ids::{StateId, SubtaskId};
use crate::memory::WorkingMemory;
use crate::rng::Rng;

pub use scan::ScanRule;
pub use config::{
    CellConfig, MAX_SIDE, MAX_TIME_STEPS, MAX_UAV_ID, MAX_UAVS, TaskConfig, TasksConfig, UavConfig, UavStartConfig,
    compile_policy,
};
pub use spec::{UavDomainSpec, import_xml};
pub use world::{UavState, UavWorld};

/// The three subtasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum TaskKind {
    /// Low on fuel: reach a depot, land, refuel above 90 %.
    Refuel,
    /// Take off and cover distinct cells.
    TakeoffSurvey,
    /// Cover the whole grid (the aggregate task).
    Survey,
}

impl TaskKind {
    pub(crate) const ALL: [TaskKind; 3] = [TaskKind::Refuel, TaskKind::TakeoffSurvey, TaskKind::Survey];

    /// The best score an episode of `time_steps` steps allows.
    pub(crate) fn score_max(self, time_steps: usize) -> f64 {
        match self {
            TaskKind::TakeoffSurvey => time_steps as f64 / time_steps.saturating_sub(1).max(1) as f64,
            _ => 1.0,
        }
    }

    pub(crate) fn id(self) -> &'static str {
        match self {
            Self::Refuel => "refuel",
            Self::TakeoffSurvey => "takeoff_survey",
            Self::Survey => "survey",
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Refuel => "refuel",
            Self::TakeoffSurvey => "take-off and survey",
            Self::Survey => "survey",
        }
    }
}

/// Where and how one UAV starts an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct UavStart {
    pub x: i32,
    pub y: i32,
    /// Altitude; it adds z² to every UAV-to-depot squared distance.
    pub(crate) z: i32,
    pub(crate) fuel: f64,
    pub(crate) grounded: bool,
    pub(crate) max_fuel: f64,
    /// Derived from `max_fuel` ([`features::above_90_from`]), once per spec.
    pub(crate) above_90_from: f64,
    pub(crate) refuel_rate: f64,
    pub(crate) depletion: f64,
    /// What `transmit` compares to tell this UAV from the sender: UAVs with the same tag do not
    /// receive each other's cells ([`UavIdentity::FirstCharacter`]). `None`: distinct from all.
    pub(crate) tag: Option<char>,
}

/// How `transmit` tells UAVs apart.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UavIdentity {
    /// Every UAV is distinct, whatever its id.
    #[default]
    Distinct,
    /// As the reference: UAVs whose ids share their first character are the same UAV to
    /// `transmit`, so it does not reach them (REFERENCE-SIM §4).
    FirstCharacter,
}

impl UavIdentity {
    /// The tag of a UAV with this id under this rule.
    pub(crate) fn tag(self, id: Option<&str>) -> Option<char> {
        match self {
            Self::Distinct => None,
            Self::FirstCharacter => id.and_then(|id| id.chars().next()),
        }
    }
}

/// The environment of one subtask.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSpec {
    pub kind: TaskKind,
    pub(crate) time_steps: usize,
    pub uavs: Vec<UavStart>,
}

/// A validated description of the world.
#[derive(Clone, Debug, PartialEq)]
pub struct UavSpec {
    pub width: usize,
    pub(crate) height: usize,
    /// Depots in the order first-match rules use.
    pub(crate) depots: Vec<(i32, i32)>,
    /// One environment per measured subtask, in [`TaskKind`] order.
    pub tasks: Vec<TaskSpec>,
    pub(crate) scan: ScanRule,
}

/// The UAV domain: its spec and per-cell lookup tables.
#[derive(Clone, Debug)]
pub struct Uav {
    spec: UavSpec,
    info: DomainInfo,
    /// Per cell: depot, nearest depot and its squared distance.
    cells: cells::CellTable,
    /// The reward and stage rules as tables.
    rules: world::RuleTables,
    /// Per cell whether it holds a depot and its distance class; per UAV kind and distance, the
    /// least fuel that is not low there.
    low: low::LowTable,
}

impl Uav {
    pub fn new(spec: UavSpec) -> Self {
        let agents = spec.tasks.first().map_or(0, |t| t.uavs.len());
        let subtasks = spec
            .tasks
            .iter()
            .map(|t| SubtaskInfo {
                id: t.kind.id(),
                name: t.kind.name(),
                integral: false,
                max: t.kind.score_max(t.time_steps),
            })
            .collect();
        let info = DomainInfo {
            agent_names: (0..agents).map(agent_name).collect(),
            states: 256,
            action_names: features::ACTION_NAMES.to_vec(),
            action_labels: features::ACTION_LABELS.to_vec(),
            subtasks,
        };
        let cells = cells::CellTable::new(spec.width, spec.height, &spec.depots);
        let low = low::LowTable::new(&spec.tasks, cells.len(), |i| cells.at(i).map_or((f64::INFINITY, false), |c| (c.depot_d2, c.is_depot)));
        Self { spec, info, cells, rules: world::RuleTables::new(), low }
    }

    pub fn spec(&self) -> &UavSpec {
        &self.spec
    }

    fn task(&self, subtask: SubtaskId) -> Option<&TaskSpec> {
        self.spec.tasks.get(subtask.index())
    }
}

/// UAVs are named A, B, C, ... (then A1, B1, ... beyond 26).
fn agent_name(i: usize) -> String {
    let letter = char::from(b'A' + (i % 26) as u8);
    if i < 26 { letter.to_string() } else { format!("{letter}{}", i / 26) }
}

impl Domain for Uav {
    type World = UavWorld;

    fn info(&self) -> &DomainInfo {
        &self.info
    }

    fn new_world(&self) -> UavWorld {
        UavWorld::new(self.spec.width, self.spec.height, self.info.agents())
    }

    fn reset(&self, world: &mut UavWorld, subtask: SubtaskId, _rng: &mut Rng) {
        if let Some(task) = self.task(subtask) {
            world.reset(task.kind, subtask, task.time_steps, &task.uavs);
            for (k, u) in world.uavs.iter_mut().enumerate() {
                u.low_base = self.low.base(subtask.index(), k);
            }
        }
    }

    fn step<C: Chooser>(&self, world: &mut UavWorld, chooser: &mut C, rng: &mut Rng) -> u32 {
        self.run_steps(world, 1, false, chooser, rng) as u32
    }

    fn run_to_end<C: Chooser>(&self, world: &mut UavWorld, chooser: &mut C, rng: &mut Rng) -> u64 {
        self.run_steps(world, usize::MAX, true, chooser, rng)
    }

    fn is_finished(&self, world: &UavWorld) -> bool {
        world.t >= world.time_steps
    }

    fn time_step(&self, world: &UavWorld) -> usize {
        world.t
    }

    fn episode_length(&self, subtask: SubtaskId) -> usize {
        self.task(subtask).map_or(0, |t| t.time_steps)
    }

    fn score(&self, world: &UavWorld) -> f64 {
        world.score()
    }

    fn state_label(&self, state: StateId) -> String {
        features::describe(state)
    }

    fn shape(&self, world: &UavWorld, _policy: Option<&WorkingMemory>) -> WorldShape {
        let (width, height) = (world.width, world.height);
        let mut seen = vec![false; width * height];
        for y in 0..height {
            for x in 0..width {
                seen[y * width + x] = world.visited.contains(x, y);
            }
        }
        let grid = Grid {
            width,
            height,
            seen,
            seen_count: world.visited_count,
            stations: self.spec.depots.clone(),
            agents: world
                .uavs
                .iter()
                .map(|u| GridAgent { x: u.x, y: u.y, grounded: u.grounded, active: u.active, target: u.destination })
                .collect(),
            subtask: world.subtask,
        };
        let labels = &self.info.action_labels;
        let agents = if world.uavs.is_empty() {
            let waiting = AgentFields {
                condition: String::new(),
                fuel: None,
                state: "waiting for the first episode".into(),
                action: "-".into(),
                reward: AgentReward::Step(None),
                last_state: None,
            };
            vec![waiting; self.info.agents()]
        } else {
            world
                .uavs
                .iter()
                .enumerate()
                .map(|(k, u)| AgentFields {
                    condition: if !u.active {
                        "out".into()
                    } else if u.grounded {
                        "gnd".into()
                    } else {
                        "air".into()
                    },
                    fuel: Some(u.fuel),
                    state: u.last_state.map_or_else(|| "-".into(), |s| self.state_label(s)),
                    action: u.last_action.map_or("-", |a| labels.get(a.index()).copied().unwrap_or("?")).to_string(),
                    reward: AgentReward::Step(self.last_reward(world, k)),
                    last_state: u.last_state,
                })
                .collect()
        };
        WorldShape { bits: None, grid: Some(grid), agents }
    }
}
