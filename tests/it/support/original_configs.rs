//! The authors' 13 experiment configs (their simulator's XML files, see `REFERENCE-SIM.md`), written
//! by our own code from the facts that tell them apart, so that no copy of the files lives in the
//! project.
//!
//! Every config is a configuration block and a list of layers; a layer is one of three subtasks,
//! each with one fixed environment (time steps and UAV starts), and a number of generations. The
//! test `generated_configs_import_like_the_authors_files` in `tests/it/import.rs` checks, when the
//! reference folder is present, that the text here imports exactly as the real files do.
#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::Path;

/// The learner a config asks for.
#[derive(Clone, Copy)]
enum Algorithm {
    Ea,
    Q,
}

impl Algorithm {
    fn xml(self) -> &'static str {
        match self {
            Self::Ea => "EA1+1",
            Self::Q => "QLearning",
        }
    }
}

/// The three subtasks the configs train, each with the one environment every config gives it.
#[derive(Clone, Copy)]
enum Task {
    Refuel,
    TakeoffSurvey,
    Survey,
}

/// One UAV's start: the same in every UAV of a task but for the cell.
struct Start {
    grounded: bool,
    z: i32,
    fuel: u32,
    cells: [(i32, i32); 4],
}

/// The world of every config: a square grid of this side, 4 UAVs.
const SIDE: i32 = 50;
/// Names of the 4 UAVs, in file order; UAV k has policy k.
const UAVS: [&str; 4] = ["A", "B", "C", "D"];

/// Four cells in the configs' order: (lo, lo), (lo, hi), (hi, lo), (hi, hi).
const fn square(lo: i32, hi: i32) -> [(i32, i32); 4] {
    [(lo, lo), (lo, hi), (hi, lo), (hi, hi)]
}

impl Task {
    fn display_name(self) -> &'static str {
        match self {
            Self::Refuel => "DetectLowFuelAndRefuel",
            Self::TakeoffSurvey => "TakeOffAndSurvey",
            Self::Survey => "Survey",
        }
    }

    fn subtask(self) -> &'static str {
        match self {
            Self::Refuel => "uavsRefuelingWithLowFuel",
            Self::TakeoffSurvey => "surveyingUAVs",
            Self::Survey => "visitedCoordinates",
        }
    }

    fn time_steps(self) -> u32 {
        match self {
            Self::Refuel => 35,
            Self::TakeoffSurvey => 100,
            Self::Survey => 2000,
        }
    }

    /// Refuel: airborne with little fuel, inside the grid; the others: on the ground at the corner
    /// depots, full (at altitude -1 for take-off and survey, 0 for survey alone).
    fn start(self) -> Start {
        let corners = square(0, SIDE - 1);
        match self {
            Self::Refuel => Start { grounded: false, z: -1, fuel: 20, cells: square(14, 35) },
            Self::TakeoffSurvey => Start { grounded: true, z: -1, fuel: 100, cells: corners },
            Self::Survey => Start { grounded: true, z: 0, fuel: 100, cells: corners },
        }
    }
}

/// What tells one config from another.
struct Spec {
    name: &'static str,
    algorithm: Algorithm,
    cll: bool,
    /// (task, generations) in file order.
    layers: &'static [(Task, i64)],
    runs: u32,
    threads: u32,
    /// The stem of the simulator's text and spreadsheet output files.
    output: &'static str,
}

/// A config with the usual batch settings (100 runs on 10 threads) and output named after it.
const fn spec(name: &'static str, algorithm: Algorithm, cll: bool, layers: &'static [(Task, i64)]) -> Spec {
    Spec { name, algorithm, cll, layers, runs: 100, threads: 10, output: name }
}

use Task::{Refuel, Survey, TakeoffSurvey};

/// The paper's order: refuel, take-off and survey, survey.
const PAPER: &[(Task, i64)] = &[(Refuel, 10_000), (TakeoffSurvey, 10_000), (Survey, 10_000)];
/// Take-off and survey first.
const SUR_REF_AGG: &[(Task, i64)] = &[(TakeoffSurvey, 10_000), (Refuel, 10_000), (Survey, 10_000)];

/// The 13 configs, sorted by name.
const SPECS: [Spec; 13] = [
    spec("EA_4UAV_CLL", Algorithm::Ea, true, PAPER),
    spec("EA_4UAV_CLL_SurRefAgg", Algorithm::Ea, true, SUR_REF_AGG),
    spec("EA_4UAV_LL-Refuel", Algorithm::Ea, false, &[(Refuel, 15_000), (TakeoffSurvey, 0), (Survey, 15_000)]),
    spec("EA_4UAV_LL-Survey", Algorithm::Ea, false, &[(Refuel, 0), (TakeoffSurvey, 15_000), (Survey, 15_000)]),
    spec("EA_4UAV_LL", Algorithm::Ea, false, PAPER),
    Spec {
        runs: 12,
        threads: 3,
        output: "EA_4UAV_LL_RefTakRef2",
        ..spec(
            "EA_4UAV_LL_RefTakRef",
            Algorithm::Ea,
            false,
            &[(Refuel, 10_000), (TakeoffSurvey, 10_000), (Refuel, 10_000)],
        )
    },
    spec("EA_4UAV_LL_SurRefAgg", Algorithm::Ea, false, SUR_REF_AGG),
    spec("EA_4UAV_Mono", Algorithm::Ea, false, &[(Survey, 30_000)]),
    spec("QL_4UAV_CLL", Algorithm::Q, true, PAPER),
    spec("QL_4UAV_CLL_SurRefAgg", Algorithm::Q, true, SUR_REF_AGG),
    spec("QL_4UAV_LL", Algorithm::Q, false, PAPER),
    spec("QL_4UAV_LL_SurRefAgg", Algorithm::Q, false, SUR_REF_AGG),
    spec("QL_4UAV_Mono", Algorithm::Q, false, &[(Survey, 30_000)]),
];

/// The 13 config names (file stems), sorted as their file names sort.
pub fn config_names() -> Vec<&'static str> {
    SPECS.iter().map(|s| s.name).collect()
}

/// The XML text of the config of that name; panics on a name not in `config_names()`.
pub fn config_xml(name: &str) -> String {
    let spec = SPECS.iter().find(|s| s.name == name).unwrap_or_else(|| panic!("no original config {name:?}"));
    let mut xml = String::from("<?xml version=\"1.0\"?>\n<UAVSim>\n");
    configuration(&mut xml, spec);
    for (index, &(task, generations)) in spec.layers.iter().enumerate() {
        layer(&mut xml, index, task, generations);
    }
    xml.push_str("</UAVSim>\n");
    xml
}

/// Writes every config as `NAME.xml` into `dir` (created if missing).
pub fn write_all(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for name in config_names() {
        let path = dir.join(format!("{name}.xml"));
        std::fs::write(&path, config_xml(name)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// `<name>value</name>` on a line of its own at this depth.
fn element(xml: &mut String, depth: usize, name: &str, value: impl std::fmt::Display) {
    let _ = writeln!(xml, "{:indent$}<{name}>{value}</{name}>", "", indent = 2 * depth);
}

/// The configuration block. Its element order is the files' own: the importer's note on ignored
/// settings lists them in document order.
fn configuration(xml: &mut String, spec: &Spec) {
    xml.push_str("  <configuration>\n");
    for (flag, on) in [
        ("printRunGenerationScores", false),
        ("outputToFile", false),
        ("printLastRun", false),
        ("printSingleRunPolicyDetails", false),
        ("printPolicyChangesStats", true),
        ("generateExcelFile", true),
    ] {
        element(xml, 2, flag, on);
    }
    element(xml, 2, "outputFileName", format!("{}.txt", spec.output));
    element(xml, 2, "xlsOutputFileName", format!("{}.xls", spec.output));
    element(xml, 2, "getConcurrentSubPerformance", true);
    element(xml, 2, "learningAlgorithm", spec.algorithm.xml());
    element(xml, 2, "isComplementaryLearningEnabled", spec.cll);
    element(xml, 2, "mutatePairsInsteadOfPolicy", true);
    element(xml, 2, "numberOfThreads", spec.threads);
    element(xml, 2, "numberOfRuns", spec.runs);
    element(xml, 2, "numberOfPolicies", UAVS.len());
    xml.push_str("  </configuration>\n");
}

/// One layer: the task's environment on the shared grid, one evaluation per generation, the
/// EA's mutation rate 0.25 and eGreedy -1 (Q-learning's k/G schedule).
fn layer(xml: &mut String, index: usize, task: Task, generations: i64) {
    let _ = writeln!(xml, "  <layer id=\"{index}\">");
    element(xml, 2, "displayName", task.display_name());
    element(xml, 2, "subtask", task.subtask());
    element(xml, 2, "numberOfGenerations", generations);
    element(xml, 2, "numberOfTimesteps", task.time_steps());
    element(xml, 2, "numberOfSimulationsPerEvaluation", 1);
    element(xml, 2, "colSize", SIDE);
    element(xml, 2, "rowSize", SIDE);
    element(xml, 2, "mutationRate", 0.25);
    element(xml, 2, "eGreedy", -1);
    let start = task.start();
    for (k, (name, cell)) in UAVS.iter().zip(start.cells).enumerate() {
        uav(xml, k, name, cell, &start);
    }
    xml.push_str("  </layer>\n");
}

/// UAV `k` of a layer: its own policy, a fixed start (equal bounds), speed 1 and the configs'
/// fuel model (tank 100, refuel 10 a step, burn 1 a step).
fn uav(xml: &mut String, k: usize, name: &str, (x, y): (i32, i32), start: &Start) {
    let _ = writeln!(xml, "    <uav id=\"{name}\">");
    element(xml, 3, "displayName", name);
    element(xml, 3, "policyIndex", k);
    element(xml, 3, "grounded", start.grounded);
    for (axis, at) in [("x", x), ("y", y), ("z", start.z)] {
        element(xml, 3, &format!("{axis}LowerBound"), at);
        element(xml, 3, &format!("{axis}UpperBound"), at);
    }
    element(xml, 3, "speed", 1);
    element(xml, 3, "fuel", start.fuel);
    element(xml, 3, "maxFuelLevel", 100);
    element(xml, 3, "refuelRate", 10);
    element(xml, 3, "deplitionRate", 1);
    xml.push_str("    </uav>\n");
}
