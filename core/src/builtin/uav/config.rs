//! The UAV world's part of a scenario, `"domain": {"uav": {...}}`: its types and checks, and
//! the policy its `initial_policy` rules make.

use serde::{Deserialize, Serialize};

use super::features::{FEATURE_IDS, action_by_name};
use super::{ScanRule, TaskKind, TaskSpec, UavIdentity, UavSpec, UavStart};
use crate::ids::ActionId;
use crate::scenario::PolicyRule;

/// The world: grid, depots, and one environment per subtask.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavConfig {
    /// Columns of the grid (x runs west to east).
    pub width: u32,
    /// Rows of the grid (y runs north to south).
    pub height: u32,
    /// Refuelling depots, in the order that breaks ties.
    pub depots: Vec<CellConfig>,
    /// The environment of every subtask that is trained or measured.
    pub tasks: TasksConfig,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellConfig {
    pub x: i32,
    pub y: i32,
}

/// Environments by subtask id; a subtask left out is neither trained nor measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TasksConfig {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refuel: Option<TaskConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub takeoff_survey: Option<TaskConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub survey: Option<TaskConfig>,
}

impl TasksConfig {
    /// The defined tasks with their ids, in canonical order.
    pub fn defined(&self) -> Vec<(&'static str, &TaskConfig)> {
        [("refuel", &self.refuel), ("takeoff_survey", &self.takeoff_survey), ("survey", &self.survey)]
            .into_iter()
            .filter_map(|(id, t)| t.as_ref().map(|t| (id, t)))
            .collect()
    }
}

/// One subtask's episodes: their length and how every UAV starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    pub time_steps: u32,
    pub uavs: Vec<UavStartConfig>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavStartConfig {
    pub x: i32,
    pub y: i32,
    /// Altitude; it adds z² to squared distances to depots (the reference uses -1 and 0).
    #[serde(default)]
    pub z: i32,
    pub fuel: f64,
    pub grounded: bool,
    #[serde(default = "default_max_fuel")]
    pub max_fuel: f64,
    #[serde(default = "default_refuel_rate")]
    pub refuel_rate: f64,
    /// Fuel burned per time step.
    #[serde(default = "default_depletion")]
    pub depletion: f64,
    /// The UAV's name in the reference config it came from; only the `uav_identity` option reads it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
}

fn default_max_fuel() -> f64 {
    100.0
}

fn default_refuel_rate() -> f64 {
    10.0
}

fn default_depletion() -> f64 {
    1.0
}

impl UavConfig {
    /// The domain's description; the config must have been validated.
    pub fn spec(&self, scan: ScanRule, identity: UavIdentity) -> UavSpec {
        let kinds = [TaskKind::Refuel, TaskKind::TakeoffSurvey, TaskKind::Survey];
        let configs = [&self.tasks.refuel, &self.tasks.takeoff_survey, &self.tasks.survey];
        let tasks = kinds
            .into_iter()
            .zip(configs)
            .filter_map(|(kind, config)| {
                let config = config.as_ref()?;
                let uavs = config
                    .uavs
                    .iter()
                    .map(|u| UavStart {
                        x: u.x,
                        y: u.y,
                        z: u.z,
                        fuel: u.fuel,
                        grounded: u.grounded,
                        max_fuel: u.max_fuel,
                        above_90_from: super::features::above_90_from(u.max_fuel),
                        refuel_rate: u.refuel_rate,
                        depletion: u.depletion,
                        tag: identity.tag(u.id.as_deref()),
                    })
                    .collect();
                Some(TaskSpec { kind, time_steps: config.time_steps as usize, uavs })
            })
            .collect();
        UavSpec {
            width: self.width as usize,
            height: self.height as usize,
            depots: self.depots.iter().map(|d| (d.x, d.y)).collect(),
            tasks,
            scan,
        }
    }
}

/// The action of every state id under a list of rules (first match wins; `None`: no rule
/// matches). Rule names must have been validated.
pub fn compile_policy(rules: &[PolicyRule]) -> Vec<Option<ActionId>> {
    // Per rule: the feature bits it tests with their wanted values, and its action.
    type Rule = (Vec<(u16, bool)>, Option<ActionId>);
    let conditions: Vec<Rule> = rules
        .iter()
        .map(|rule| {
            let when = rule
                .when
                .iter()
                .filter_map(|name| {
                    let (want, bare) = name.strip_prefix('!').map_or((true, name.as_str()), |b| (false, b));
                    FEATURE_IDS.iter().position(|f| *f == bare).map(|bit| (1u16 << bit, want))
                })
                .collect();
            (when, action_by_name(&rule.action))
        })
        .collect();
    (0..256u16)
        .map(|state| {
            conditions
                .iter()
                .find(|(when, _)| when.iter().all(|(bit, want)| (state & bit != 0) == *want))
                .and_then(|(_, action)| *action)
        })
        .collect()
}

/// Largest grid side.
pub const MAX_SIDE: u32 = 1000;
/// Most UAVs.
pub const MAX_UAVS: usize = 64;
/// Longest episode.
pub const MAX_TIME_STEPS: u32 = 1_000_000;

pub(super) fn uav_problems(fail: &mut impl FnMut(String, String), uav: &UavConfig) {
    let (w, h) = (uav.width, uav.height);
    let mut grid_valid = true;
    for (field, side) in [("width", w), ("height", h)] {
        if !(1..=MAX_SIDE).contains(&side) {
            fail(format!("domain.uav.{field}"), format!("must be between 1 and {MAX_SIDE}, got {side}"));
            grid_valid = false;
        }
    }
    // Positions are only judged against a valid grid; otherwise the side's own line says it all.
    let on_grid = |x: i32, y: i32| !grid_valid || (x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h);
    let grid = format!("x 0..={}, y 0..={}", w.saturating_sub(1), h.saturating_sub(1));
    if uav.depots.is_empty() {
        fail("domain.uav.depots".into(), "must list at least one depot".into());
    }
    for (i, d) in uav.depots.iter().enumerate() {
        if !on_grid(d.x, d.y) {
            fail(format!("domain.uav.depots[{i}]"), format!("({}, {}) is outside the grid ({grid})", d.x, d.y));
        }
    }
    let tasks = uav.tasks.defined();
    if tasks.is_empty() {
        fail("domain.uav.tasks".into(), "must define at least one of refuel, takeoff_survey, survey".into());
    }
    let uav_count = tasks.first().map_or(0, |(_, t)| t.uavs.len());
    for (id, task) in tasks {
        let at = |field: &str| format!("domain.uav.tasks.{id}.{field}");
        if !(1..=MAX_TIME_STEPS).contains(&task.time_steps) {
            fail(at("time_steps"), format!("must be between 1 and {MAX_TIME_STEPS}, got {}", task.time_steps));
        }
        if task.uavs.is_empty() || task.uavs.len() > MAX_UAVS {
            fail(at("uavs"), format!("must list 1 to {MAX_UAVS} UAVs, got {}", task.uavs.len()));
        } else if task.uavs.len() != uav_count {
            fail(
                at("uavs"),
                format!("must list as many UAVs as every other task ({uav_count}), got {}", task.uavs.len()),
            );
        }
        for (k, u) in task.uavs.iter().enumerate() {
            let at = |field: &str| format!("domain.uav.tasks.{id}.uavs[{k}]{field}");
            if !on_grid(u.x, u.y) {
                fail(at(""), format!("starts at ({}, {}), outside the grid ({grid})", u.x, u.y));
            }
            if !(u.max_fuel.is_finite() && u.max_fuel > 0.0) {
                fail(at(".max_fuel"), format!("must be above 0, got {}", u.max_fuel));
            }
            if !(u.fuel.is_finite() && u.fuel >= 0.0 && u.fuel <= u.max_fuel) {
                fail(at(".fuel"), format!("must be between 0 and max_fuel ({}), got {}", u.max_fuel, u.fuel));
            }
            if !(u.depletion.is_finite() && u.depletion > 0.0) {
                fail(at(".depletion"), format!("must be above 0, got {}", u.depletion));
            }
            if !(u.refuel_rate.is_finite() && u.refuel_rate >= 0.0) {
                fail(at(".refuel_rate"), format!("must be 0 or more, got {}", u.refuel_rate));
            }
            if !(-1000..=1000).contains(&u.z) {
                fail(at(".z"), format!("must be between -1000 and 1000, got {}", u.z));
            }
            if let Some(id) = &u.id
                && let Some(message) = uav_id_problem(id)
            {
                fail(at(".id"), message);
            }
        }
    }
}

/// Longest UAV id, in characters.
pub const MAX_UAV_ID: usize = 64;

/// What is wrong with a UAV's id, if anything.
fn uav_id_problem(id: &str) -> Option<String> {
    let allowed = format!("allowed: 1 to {MAX_UAV_ID} characters, none of them a control character");
    let length = id.chars().count();
    if id.trim().is_empty() {
        Some(format!("must not be empty or blank; {allowed}"))
    } else if length > MAX_UAV_ID {
        Some(format!("is {length} characters long; {allowed}"))
    } else {
        id.chars().find(|c| c.is_control()).map(|c| format!("contains the control character {c:?}; {allowed}"))
    }
}
