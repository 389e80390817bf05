//! One `<layer>` of a config: its subtask, budget, grid and UAVs.

use super::element::{Element, INTEGER, WHOLE, problem};
use crate::error::Problem;
use crate::builtin::uav::config::{MAX_SIDE, TaskConfig, TasksConfig, UavStartConfig};

/// The subtasks the lab has, by their simulator names (`ScoreCriteriaEnum`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Subtask {
    Refuel,
    TakeoffSurvey,
    Survey,
}

impl Subtask {
    pub(super) const ALL: [Self; 3] = [Self::Refuel, Self::TakeoffSurvey, Self::Survey];

    pub(super) fn xml(self) -> &'static str {
        match self {
            Self::Refuel => "uavsRefuelingWithLowFuel",
            Self::TakeoffSurvey => "surveyingUAVs",
            Self::Survey => "visitedCoordinates",
        }
    }

    pub(super) fn id(self) -> &'static str {
        match self {
            Self::Refuel => "refuel",
            Self::TakeoffSurvey => "takeoff_survey",
            Self::Survey => "survey",
        }
    }

    pub(super) fn slot(self, tasks: &mut TasksConfig) -> &mut Option<TaskConfig> {
        match self {
            Self::Refuel => &mut tasks.refuel,
            Self::TakeoffSurvey => &mut tasks.takeoff_survey,
            Self::Survey => &mut tasks.survey,
        }
    }
}

/// The subtask a layer trains.
fn subtask(layer: &Element, name: &str) -> Result<Subtask, Problem> {
    let value = layer.text("subtask")?;
    Subtask::ALL.into_iter().find(|s| s.xml() == value).ok_or_else(|| {
        let supported: Vec<String> = Subtask::ALL.iter().map(|s| format!("{} ({})", s.xml(), s.id())).collect();
        problem(
            layer.at("subtask"),
            format!(
                "layer {name:?} trains subtask {value:?}, which the lab does not have; supported: {}",
                supported.join(", ")
            ),
        )
    })
}

/// One `<layer>`, as far as a scenario needs it.
pub(super) struct XmlLayer {
    pub(super) name: String,
    pub(super) subtask: Subtask,
    pub(super) generations: u64,
    pub(super) mutation_rate: f64,
    pub(super) epsilon: Option<f64>,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) task: TaskConfig,
}

pub(super) fn read_layer(layer: &Element) -> Result<XmlLayer, Problem> {
    let name = layer.text("displayName")?.to_string();
    let subtask = subtask(layer, &name)?;
    let simulations: u64 = layer.number("numberOfSimulationsPerEvaluation", WHOLE)?;
    if simulations != 1 {
        return Err(problem(
            layer.at("numberOfSimulationsPerEvaluation"),
            format!("is {simulations}; supported: 1 (one episode per evaluation)"),
        ));
    }
    let greedy = layer.real("eGreedy")?;
    let elements = layer.children("uav");
    let uavs = elements.iter().enumerate().map(|(k, uav)| read_uav(uav, k, &name)).collect::<Result<Vec<_>, _>>()?;
    require_ids(&elements, &name)?;
    if uavs.is_empty() {
        return Err(problem(layer.at("uav"), "is required but missing: a layer needs at least one <uav>"));
    }
    Ok(XmlLayer {
        generations: generations(layer)?,
        mutation_rate: layer.real("mutationRate")?,
        epsilon: (greedy >= 0.0).then_some(greedy),
        width: grid_side(layer, "colSize")?,
        height: grid_side(layer, "rowSize")?,
        task: TaskConfig { time_steps: layer.number("numberOfTimesteps", WHOLE)?, uavs },
        name,
        subtask,
    })
}

/// `colSize` or `rowSize`, checked here so that a bad side is reported once, at its element.
fn grid_side(layer: &Element, name: &str) -> Result<u32, Problem> {
    let side: u32 = layer.number(name, WHOLE)?;
    if (1..=MAX_SIDE).contains(&side) {
        return Ok(side);
    }
    Err(problem(layer.at(name), format!("is {side}; supported: 1 to {MAX_SIDE} cells")))
}

/// `numberOfGenerations`: a fixed budget (-1, "until the best score reaches 0.99", is unbounded).
fn generations(layer: &Element) -> Result<u64, Problem> {
    let value: i64 = layer.number("numberOfGenerations", INTEGER)?;
    let message = match value {
        -1 => "is -1 (train until the best score reaches 0.99, with no bound), which a scenario cannot represent; \
               supported: a fixed number of generations (a layer's halt_at can stop it early)"
            .to_string(),
        v if v < 0 => format!("is {v}; supported: a number of generations of 0 or more"),
        _ => return Ok(value.unsigned_abs()),
    };
    Err(problem(layer.at("numberOfGenerations"), message))
}

/// Every UAV needs an id: the simulator tells UAVs apart by its first character (a missing or
/// empty one it cannot compare). Ids that share a first character are kept: `compat-2014`
/// models what the simulator does with them.
fn require_ids(uavs: &[Element], layer_name: &str) -> Result<(), Problem> {
    for (k, uav) in uavs.iter().enumerate() {
        if uav.node.attribute("id").unwrap_or_default().is_empty() {
            return Err(problem(
                uav.at("id"),
                format!(
                    "is missing or empty for UAV {k} of layer {layer_name:?}; the simulator tells UAVs apart by the \
                     first character of their id; supported: a non-empty id attribute (such as A, B, C, D)"
                ),
            ));
        }
    }
    Ok(())
}

/// A sentence on ids that share a first character, when any do: then `transmit` reaches fewer
/// UAVs under `compat-2014` than under `paper`.
pub(super) fn shared_id_note(index: usize, name: &str, uavs: &[UavStartConfig]) -> Option<String> {
    let tags: Vec<Option<char>> = uavs.iter().map(|u| u.id.as_deref().and_then(|id| id.chars().next())).collect();
    let reached = |k: usize| tags.iter().enumerate().filter(|&(j, t)| j != k && *t != tags[k]).count();
    let shared = (0..tags.len()).any(|k| reached(k) < tags.len() - 1);
    if !shared {
        return None;
    }
    let ids: Vec<&str> = uavs.iter().map(|u| u.id.as_deref().unwrap_or_default()).collect();
    let counts: Vec<String> = (0..tags.len()).map(|k| reached(k).to_string()).collect();
    Some(format!(
        "layer[{index}] {name:?}: UAV ids {} share a first character, all the simulator compares; other UAVs a \
         transmit reaches, per sender: {} under compat-2014, {} each under paper (UAVs distinct whatever their ids).",
        ids.join(", "),
        counts.join(", "),
        tags.len() - 1
    ))
}

/// How a UAV is named in messages: its display name, else its id, else its position.
fn uav_label(uav: &Element, k: usize) -> String {
    uav.find("displayName")
        .ok()
        .flatten()
        .and_then(|d| d.own_text().ok().map(str::to_string))
        .filter(|s| !s.is_empty())
        .or_else(|| uav.node.attribute("id").map(str::to_string))
        .unwrap_or_else(|| format!("#{k}"))
}

fn read_uav(uav: &Element, k: usize, layer_name: &str) -> Result<UavStartConfig, Problem> {
    let who = format!("UAV {:?} of layer {layer_name:?}", uav_label(uav, k));
    let policy: usize = uav.number("policyIndex", WHOLE)?;
    if policy != k {
        return Err(problem(
            uav.at("policyIndex"),
            format!(
                "is {policy} but {who} is UAV {k} of its layer; supported: every UAV has its own policy, numbered \
                 in file order (shared or permuted policies are not)"
            ),
        ));
    }
    let speed = uav.real("speed")?;
    if speed != 1.0 {
        return Err(problem(uav.at("speed"), format!("is {speed} for {who}; supported: 1 (one cell per step)")));
    }
    Ok(UavStartConfig {
        x: fixed_start(uav, "x", &who)?,
        y: fixed_start(uav, "y", &who)?,
        z: fixed_start(uav, "z", &who)?,
        fuel: uav.real("fuel")?,
        grounded: uav.flag("grounded")?,
        max_fuel: uav.real("maxFuelLevel")?,
        refuel_rate: uav.real("refuelRate")?,
        depletion: uav.real("deplitionRate")?,
        id: uav.node.attribute("id").map(str::to_string),
    })
}

/// A start coordinate: its lower and upper bounds must be equal.
fn fixed_start(uav: &Element, axis: &str, who: &str) -> Result<i32, Problem> {
    let lower_name = format!("{axis}LowerBound");
    let upper_name = format!("{axis}UpperBound");
    let lower: i32 = uav.number(&lower_name, INTEGER)?;
    let upper: i32 = uav.number(&upper_name, INTEGER)?;
    if lower == upper {
        return Ok(lower);
    }
    Err(problem(
        uav.at(&upper_name),
        format!(
            "is {upper} but {lower_name} is {lower} for {who}: random start ranges are not supported; supported: \
             equal bounds (a fixed start)"
        ),
    ))
}
