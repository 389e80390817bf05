//! The scenario types of the UAV world.

use serde::{Deserialize, Serialize};

use crate::domains::uav::features::{FEATURE_IDS, action_by_name};
use crate::domains::uav::{ScanRule, TaskKind, TaskSpec, UavIdentity, UavSpec, UavStart};
use crate::ids::ActionId;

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

/// A hand-written rule: in every state where all `when` features hold (`!name` for one that must
/// not), take `action`. The first matching rule wins.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyRule {
    #[serde(default)]
    pub when: Vec<String>,
    pub action: String,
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
