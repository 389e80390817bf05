//! Converting one of the authors' XML configs (the reference simulator's experiment files, see
//! `REFERENCE-SIM.md`) into a scenario.
//!
//! Only what a scenario can represent is accepted: anything else is an error at an XML path
//! (`layer[2].subtask`, `layer[0].uav[1].xUpperBound`; indices 0-based in document order), never a
//! guess. What is left out or assumed comes back as notes.

use std::path::Path;

use roxmltree::{Document, Node};

use super::config::{CellConfig, TaskConfig, TasksConfig, UavConfig};
use crate::scenario::{EaConfig, LayerConfig, LearnerKind, MemoryKind, OptionChoices, Profile, QConfig, Scenario};
use crate::error::{InputError, Problem};
use crate::learners::MutationDraw;

mod element;
mod layer;

use element::{Element, WHOLE, problem};
use layer::{XmlLayer, read_layer, shared_id_note};

/// Probability that CLL takes a final-layer change from long-term memory (hard-coded, §9.2).
const LTM_PROBABILITY: f64 = 0.75;
/// Q-learning's learning rate and discount factor (hard-coded, §7.2).
const ALPHA: f64 = 0.2;
const GAMMA: f64 = 0.1;
/// The simulator is unseeded; the scenario needs a seed.
const SEED: u64 = 1;

/// Converts the XML text of a config, not yet validated, with the notes on what was left out or
/// assumed; `file` names it in errors and gives the scenario its name.
pub(super) fn convert_xml(text: &str, file: &str) -> Result<(Scenario<UavConfig>, Vec<String>), InputError> {
    let fail = |problem: Problem| InputError { file: file.to_string(), problems: vec![problem] };
    let doc = Document::parse(text).map_err(|e| fail(syntax_problem(&e, text)))?;
    convert(doc.root_element(), file).map_err(fail)
}

/// The parser's message at its line and column.
fn syntax_problem(e: &roxmltree::Error, text: &str) -> Problem {
    if matches!(e, roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode) {
        let line = text.lines().count().max(1);
        let column = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        return problem(
            format!("line {line}, column {column}"),
            "malformed XML: the file ends before its elements are closed (cut off?)",
        );
    }
    let pos = e.pos();
    let full = e.to_string();
    let message = full.strip_suffix(&format!(" at {pos}")).unwrap_or(&full);
    problem(format!("line {}, column {}", pos.row, pos.col), format!("malformed XML: {message}"))
}

fn convert(root: Node, file: &str) -> Result<(Scenario<UavConfig>, Vec<String>), Problem> {
    let root = Element::root(root)?;
    let config = root.child("configuration")?;
    let learner = learner_kind(&config)?;
    let memory = if config.flag("isComplementaryLearningEnabled")? { MemoryKind::Cll } else { MemoryKind::Ll };
    if learner == LearnerKind::Ea {
        require_pair_mutation(&config)?;
    }
    let layers = root.children("layer").iter().map(read_layer).collect::<Result<Vec<_>, _>>()?;
    let first = layers.first().ok_or_else(|| problem("layer", "is required but missing: the config has no <layer>"))?;
    same_world(first, &layers)?;
    policy_count(&config, first.task.uavs.len())?;
    let tasks = tasks(&layers)?;
    let (schedule, mut notes) = schedule(&layers, memory, first.mutation_rate)?;
    notes.extend(layers.iter().enumerate().filter_map(|(i, l)| shared_id_note(i, &l.name, &l.task.uavs)));
    notes.extend(ignored_configuration(&config, learner));
    notes.push(format!("The simulator is unseeded; the scenario's seed is {SEED} (choose another with --seed)."));

    let stem = Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let file_name = Path::new(file).file_name().map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned());
    let scenario = Scenario {
        name: if stem.is_empty() { "imported".to_string() } else { stem },
        description: format!("Imported from {file_name}, one of the authors' reference-simulator configs"),
        seed: SEED,
        domain: UavConfig {
            width: first.width,
            height: first.height,
            depots: corner_depots(first.width, first.height),
            tasks,
        },
        learner,
        memory,
        profile: Profile::Compat2014,
        options: OptionChoices::default(),
        ltm_probability: LTM_PROBABILITY,
        ea: EaConfig { mutation_rate: first.mutation_rate, mutation_draw: MutationDraw::Any, accept_ties: false },
        q: QConfig { alpha: ALPHA, gamma: GAMMA },
        initial_policy: None,
        layers: schedule,
    };
    Ok((scenario, notes))
}

fn learner_kind(config: &Element) -> Result<LearnerKind, Problem> {
    match config.text("learningAlgorithm")? {
        "EA1+1" => Ok(LearnerKind::Ea),
        "QLearning" => Ok(LearnerKind::Q),
        other => Err(problem(
            config.at("learningAlgorithm"),
            format!("unknown learning algorithm {other:?}; supported: EA1+1 (ea), QLearning (q)"),
        )),
    }
}

/// The EA of the lab mutates the pairs met in an evaluation (§8.2), as every config asks.
fn require_pair_mutation(config: &Element) -> Result<(), Problem> {
    if config.flag("mutatePairsInsteadOfPolicy")? {
        return Ok(());
    }
    Err(problem(
        config.at("mutatePairsInsteadOfPolicy"),
        "false (mutate every known state before the evaluation) is not supported; supported: true (mutate the \
         pairs met during the evaluation)",
    ))
}

/// `numberOfPolicies`, when given, must be one policy per UAV.
fn policy_count(config: &Element, uavs: usize) -> Result<(), Problem> {
    let Some(element) = config.find("numberOfPolicies")? else { return Ok(()) };
    let count: usize = config.number("numberOfPolicies", WHOLE)?;
    if count == uavs {
        return Ok(());
    }
    Err(problem(
        element.path,
        format!("is {count} but every layer has {uavs} UAVs; supported: one policy per UAV ({uavs})"),
    ))
}

/// The configuration elements with no counterpart in a scenario, as one note.
fn ignored_configuration(config: &Element, learner: LearnerKind) -> Option<String> {
    let mut read = vec!["learningAlgorithm", "isComplementaryLearningEnabled", "numberOfPolicies"];
    if learner == LearnerKind::Ea {
        read.push("mutatePairsInsteadOfPolicy");
    }
    let mut parts = Vec::new();
    let mut others = Vec::new();
    for node in config.node.children().filter(Node::is_element) {
        let name = node.tag_name().name();
        let value = node.text().unwrap_or_default().trim();
        match name {
            _ if read.contains(&name) => {}
            "numberOfRuns" => {
                parts.push(format!("numberOfRuns {value} is a batch setting: use cll batch --runs {value}"))
            }
            "numberOfThreads" => {
                parts.push(format!("numberOfThreads {value} is a batch setting: use cll batch --jobs {value}"))
            }
            "mutatePairsInsteadOfPolicy" => parts.push("mutatePairsInsteadOfPolicy applies only to the EA".into()),
            "getConcurrentSubPerformance" => parts.push(
                "getConcurrentSubPerformance is ignored by the simulator too (every subtask is always measured)".into(),
            ),
            _ => others.push(name),
        }
    }
    if !others.is_empty() {
        parts.push(format!("{} control only the simulator's printing and output files", others.join(", ")));
    }
    (!parts.is_empty()).then(|| format!("Ignored configuration: {}.", parts.join("; ")))
}

/// Every layer has the grid and the UAV count of the first.
fn same_world(first: &XmlLayer, layers: &[XmlLayer]) -> Result<(), Problem> {
    for (i, layer) in layers.iter().enumerate().skip(1) {
        for (field, got, want) in [("colSize", layer.width, first.width), ("rowSize", layer.height, first.height)] {
            if got != want {
                return Err(problem(
                    format!("layer[{i}].{field}"),
                    format!("is {got} but layer[0] has {want}: the grid must be the same in every layer"),
                ));
            }
        }
        let (got, want) = (layer.task.uavs.len(), first.task.uavs.len());
        if got != want {
            return Err(problem(
                format!("layer[{i}]"),
                format!("has {got} UAVs but layer[0] has {want}: every layer must fly the same UAVs"),
            ));
        }
    }
    Ok(())
}

/// One environment per subtask, from the layers that train it (0-generation layers included).
fn tasks(layers: &[XmlLayer]) -> Result<TasksConfig, Problem> {
    let mut tasks = TasksConfig::default();
    for (i, layer) in layers.iter().enumerate() {
        let slot = layer.subtask.slot(&mut tasks);
        match slot {
            None => *slot = Some(layer.task.clone()),
            Some(defined) if *defined == layer.task => {}
            Some(defined) => {
                let j = layers.iter().position(|l| l.subtask == layer.subtask).unwrap_or_default();
                return Err(environment_mismatch(i, layer, j, defined));
            }
        }
    }
    Ok(tasks)
}

/// The first difference between layer `i`'s environment and the one layer `j` gave its subtask.
fn environment_mismatch(i: usize, layer: &XmlLayer, j: usize, defined: &TaskConfig) -> Problem {
    let (location, what) = if layer.task.time_steps == defined.time_steps {
        let k = layer.task.uavs.iter().zip(&defined.uavs).position(|(a, b)| a != b).unwrap_or_default();
        (format!("layer[{i}].uav[{k}]"), format!("a different start for UAV {k}"))
    } else {
        (
            format!("layer[{i}].numberOfTimesteps"),
            format!("{} time steps instead of {}", layer.task.time_steps, defined.time_steps),
        )
    };
    problem(
        location,
        format!(
            "layer {:?} trains {} like layer[{j}] but with {what}; supported: one environment per subtask",
            layer.name,
            layer.subtask.id()
        ),
    )
}

/// The layers to train, with a note for each 0-generation layer left out.
fn schedule(
    layers: &[XmlLayer],
    memory: MemoryKind,
    base_rate: f64,
) -> Result<(Vec<LayerConfig>, Vec<String>), Problem> {
    let mut schedule = Vec::new();
    let mut notes = Vec::new();
    for (i, layer) in layers.iter().enumerate() {
        if layer.generations > 0 {
            schedule.push(LayerConfig {
                name: layer.name.clone(),
                subtask: layer.subtask.id().to_string(),
                episodes: layer.generations,
                halt_at: None,
                mutation_rate: (layer.mutation_rate != base_rate).then_some(layer.mutation_rate),
                epsilon: layer.epsilon,
            });
        } else if memory == MemoryKind::Cll && !schedule.is_empty() {
            // After a trained layer the simulator still takes a long-term snapshot at this layer's end
            // (or, as the final layer, runs its CLL step with nothing to train): not representable.
            return Err(problem(
                format!("layer[{i}].numberOfGenerations"),
                format!(
                    "is 0 for layer {:?} with complementary learning enabled; the simulator would still store \
                     long-term memory at this layer, which a scenario cannot represent; supported under CLL: \
                     0-generation layers only before the first trained layer",
                    layer.name
                ),
            ));
        } else {
            notes.push(format!(
                "layer[{i}] {:?} ({}) has 0 generations: it is left out of the schedule; its subtask {} is still \
                 measured, since every defined task is measured.",
                layer.name,
                layer.subtask.xml(),
                layer.subtask.id()
            ));
        }
    }
    if schedule.is_empty() {
        return Err(problem("layer", "every layer has 0 generations: there is nothing to train"));
    }
    Ok((schedule, notes))
}

/// The simulator's 4 depots at the corners, in its tie-breaking order: NE, NW, SW, SE.
fn corner_depots(width: u32, height: u32) -> Vec<CellConfig> {
    let east = i32::try_from(width.saturating_sub(1)).unwrap_or(i32::MAX);
    let south = i32::try_from(height.saturating_sub(1)).unwrap_or(i32::MAX);
    [(east, 0), (0, 0), (0, south), (east, south)].into_iter().map(|(x, y)| CellConfig { x, y }).collect()
}
