#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `builtin::uav::import_xml` converts the authors' XML configs into scenarios, and rejects
//! what a scenario cannot represent with an error at an XML path.

use cll_lab::builtin;
use cll_lab::builtin::uav::import_xml;
use cll_lab::builtin::uav::{TaskConfig, UavConfig, UavDomainSpec};
use cll_lab::scenario::Imported;
use cll_lab::scenario::{DomainConfig, LearnerKind, MemoryKind, Profile};

use crate::support::small_config;
use small_config::SMALL;

use crate::support::original_configs;

use original_configs::{config_names, config_xml};

/// The authors' own files, outside the project; present only where the reference material is.
const REFERENCE_CONFIGS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference/original-configs");

/// Imports the generated text of a config, under its file name.
fn import(name: &str) -> Result<Imported, cll_lab::error::InputError> {
    import_xml(&config_xml(name), &format!("{name}.xml"))
}

fn imported(name: &str) -> Imported {
    import(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn world(imported: &Imported) -> &UavConfig {
    match imported.scenario.domain.get::<UavConfig>() {
        Some(uav) => uav,
        None => panic!("an imported scenario is a UAV world"),
    }
}

/// (subtask, episodes) of every layer.
fn schedule(imported: &Imported) -> Vec<(&str, u64)> {
    imported.scenario.layers.iter().map(|l| (l.subtask.as_str(), l.episodes)).collect()
}

fn defined_tasks(imported: &Imported) -> Vec<&'static str> {
    world(imported).tasks.defined().into_iter().map(|(id, _)| id).collect()
}

fn zero_generation_notes(imported: &Imported) -> Vec<&String> {
    imported.notes.iter().filter(|n| n.contains("0 generations")).collect()
}

#[test]
fn every_original_config_imports() {
    let names = config_names();
    assert_eq!(names.len(), 13, "{names:?}");
    let failures: Vec<String> = names.iter().filter_map(|f| import(f).err().map(|e| format!("{f}: {e}"))).collect();
    assert!(failures.is_empty(), "configs that did not import:\n{}", failures.join("\n"));
}

#[test]
fn zero_generation_layers_are_left_out_with_a_note() {
    for (name, skipped, kept) in [
        ("EA_4UAV_LL-Refuel", "takeoff_survey", vec![("refuel", 15000), ("survey", 15000)]),
        ("EA_4UAV_LL-Survey", "refuel", vec![("takeoff_survey", 15000), ("survey", 15000)]),
    ] {
        let imp = imported(name);
        assert_eq!(schedule(&imp), kept, "{name}");
        let notes = zero_generation_notes(&imp);
        assert_eq!(notes.len(), 1, "{name}: {:?}", imp.notes);
        assert!(notes[0].contains(skipped) && notes[0].contains("left out"), "{}", notes[0]);
        assert_eq!(
            defined_tasks(&imp),
            ["refuel", "takeoff_survey", "survey"],
            "{name}: the skipped subtask is measured"
        );
    }
    for name in config_names() {
        if !name.starts_with("EA_4UAV_LL-") {
            assert!(zero_generation_notes(&imported(name)).is_empty(), "{name}");
        }
    }
}

#[test]
fn ea_cll_is_the_papers_protocol_in_the_simulators_semantics() {
    let imp = imported("EA_4UAV_CLL");
    let s = &imp.scenario;
    assert_eq!(s.name, "EA_4UAV_CLL");
    assert!(s.description.contains("EA_4UAV_CLL.xml"), "{}", s.description);
    assert_eq!(s.seed, 1);
    assert_eq!((s.learner, s.memory, s.profile), (LearnerKind::Ea, MemoryKind::Cll, Profile::Compat2014));
    assert_eq!((s.learner, s.memory, s.profile), (LearnerKind::Ea, MemoryKind::Cll, Profile::Compat2014));
    assert_eq!(s.ltm_probability, 0.75);
    assert_eq!((s.ea.mutation_rate, s.ea.accept_ties), (0.25, false));
    assert_eq!((s.q.alpha, s.q.gamma), (0.2, 0.1));
    assert_eq!(schedule(&imp), [("refuel", 10000), ("takeoff_survey", 10000), ("survey", 10000)]);
    assert!(s.layers.iter().all(|l| l.mutation_rate.is_none() && l.epsilon.is_none() && l.halt_at.is_none()));
    assert_eq!(s.layers[0].name, "DetectLowFuelAndRefuel");

    let uav = world(&imp);
    assert_eq!((uav.width, uav.height), (50, 50));
    let depots: Vec<(i32, i32)> = uav.depots.iter().map(|d| (d.x, d.y)).collect();
    assert_eq!(depots, [(49, 0), (0, 0), (0, 49), (49, 49)], "NE, NW, SW, SE");
    let refuel: &TaskConfig = uav.tasks.refuel.as_ref().unwrap();
    assert_eq!((refuel.time_steps, refuel.uavs.len()), (35, 4));
    let a = &refuel.uavs[0];
    assert_eq!((a.x, a.y, a.z, a.fuel, a.grounded), (14, 14, -1, 20.0, false));
    assert_eq!((a.max_fuel, a.refuel_rate, a.depletion), (100.0, 10.0, 1.0));
    let survey = uav.tasks.survey.as_ref().unwrap();
    assert_eq!(survey.time_steps, 2000);
    assert!(survey.uavs.iter().all(|u| u.z == 0 && u.grounded && u.fuel == 100.0));
    assert_eq!(uav.tasks.takeoff_survey.as_ref().unwrap().time_steps, 100);

    let batch = imp.notes.iter().find(|n| n.contains("numberOfRuns")).unwrap();
    assert!(batch.contains("numberOfRuns 100 is a batch setting: use cll batch --runs 100"), "{batch}");
    assert!(batch.contains("numberOfThreads 10"), "{batch}");
    assert_eq!(imp.notes.iter().filter(|n| n.starts_with("Ignored configuration")).count(), 1, "{:?}", imp.notes);
}

#[test]
fn ea_cll_matches_the_uav_paper_builtin_in_world_and_layers() {
    let imp = imported("EA_4UAV_CLL");
    let builtin = builtin::builtin("uav-paper").unwrap();
    let paper = builtin::parse(builtin.text, builtin.name).unwrap();
    // The import keeps the config's UAV ids (A to D), which the built-in leaves out.
    let Some(mut uav) = imp.scenario.domain.get::<UavConfig>().cloned() else {
        panic!("an imported scenario is a UAV world")
    };
    for task in [&mut uav.tasks.refuel, &mut uav.tasks.takeoff_survey, &mut uav.tasks.survey].into_iter().flatten() {
        task.uavs.iter_mut().for_each(|u| u.id = None);
    }
    assert_eq!(DomainConfig::new(UavDomainSpec, uav), paper.domain);
    let paper_schedule: Vec<(&str, u64)> = paper.layers.iter().map(|l| (l.subtask.as_str(), l.episodes)).collect();
    assert_eq!(schedule(&imp), paper_schedule);
    assert_eq!((imp.scenario.learner, imp.scenario.memory), (paper.learner, paper.memory));
}

#[test]
fn layers_keep_file_order() {
    for name in ["EA_4UAV_CLL_SurRefAgg", "EA_4UAV_LL_SurRefAgg", "QL_4UAV_CLL_SurRefAgg", "QL_4UAV_LL_SurRefAgg"] {
        let imp = imported(name);
        let order: Vec<&str> = schedule(&imp).into_iter().map(|(s, _)| s).collect();
        assert_eq!(order, ["takeoff_survey", "refuel", "survey"], "{name}");
    }
    let imp = imported("EA_4UAV_LL_RefTakRef");
    assert_eq!(schedule(&imp), [("refuel", 10000), ("takeoff_survey", 10000), ("refuel", 10000)]);
    assert_eq!(defined_tasks(&imp), ["refuel", "takeoff_survey"]);
}

#[test]
fn q_learning_and_the_monolithic_baseline() {
    let imp = imported("QL_4UAV_Mono");
    assert_eq!((imp.scenario.learner, imp.scenario.memory), (LearnerKind::Q, MemoryKind::Ll));
    assert_eq!(schedule(&imp), [("survey", 30000)]);
    assert_eq!(defined_tasks(&imp), ["survey"]);
    let ql = imported("QL_4UAV_CLL");
    assert_eq!((ql.scenario.learner, ql.scenario.memory), (LearnerKind::Q, MemoryKind::Cll));
    assert!(ql.scenario.layers.iter().all(|l| l.epsilon.is_none()), "eGreedy -1 is the k/G schedule");
}

#[test]
fn imported_scenarios_survive_a_json_round_trip() {
    for name in config_names() {
        let imp = imported(name);
        let json = serde_json::to_string(&imp.scenario).unwrap();
        let back = builtin::parse(&json, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.into_inner(), imp.scenario, "{name}");
    }
}

#[test]
fn generated_configs_import_like_the_authors_files() {
    let dir = std::path::Path::new(REFERENCE_CONFIGS);
    if !dir.is_dir() {
        println!("not run: the authors' configs are not at {REFERENCE_CONFIGS}");
        return;
    }
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|f| f.ends_with(".xml"))
        .collect();
    files.sort();
    let stems: Vec<&str> = files.iter().map(|f| f.trim_end_matches(".xml")).collect();
    assert_eq!(stems, config_names(), "the generated configs are the authors' set, in file-name order");
    for name in config_names() {
        let file = format!("{name}.xml");
        let real = import_xml(&std::fs::read_to_string(dir.join(&file)).unwrap(), &file)
            .unwrap_or_else(|e| panic!("the authors' {file}: {e}"));
        let generated = import(name).unwrap_or_else(|e| panic!("generated {file}: {e}"));
        assert_eq!(generated.scenario, real.scenario, "{file}: scenario");
        assert_eq!(generated.notes, real.notes, "{file}: notes");
    }
}

// ---- errors, on variants of the small config (tests/it/support/small_config.rs) ----

/// SMALL with one replacement (which must apply).
fn small_with(from: &str, to: &str) -> String {
    assert!(SMALL.contains(from), "{from}");
    SMALL.replacen(from, to, 1)
}

/// The single problem of a config that must fail.
fn only_problem(text: &str) -> (String, String) {
    let e = import_xml(text, "small.xml").map(|i| i.scenario).unwrap_err();
    assert_eq!(e.file, "small.xml");
    assert_eq!(e.problems.len(), 1, "{e}");
    (e.problems[0].location.clone(), e.problems[0].message.clone())
}

#[test]
fn the_small_config_imports() {
    let imp = import_xml(SMALL, "dir/small.xml").unwrap();
    assert_eq!(imp.scenario.name, "small");
    let uav = world(&imp);
    let depots: Vec<(i32, i32)> = uav.depots.iter().map(|d| (d.x, d.y)).collect();
    assert_eq!(depots, [(9, 0), (0, 0), (0, 7), (9, 7)]);
    assert!(imp.notes.iter().any(|n| n.contains("use cll batch --runs 3")), "{:?}", imp.notes);
}

#[test]
fn an_unsupported_subtask_is_named_with_the_supported_ones() {
    let (location, message) = only_problem(&small_with("visitedCoordinates", "activeUAVs"));
    assert_eq!(location, "layer[0].subtask");
    for part in ["\"Survey\"", "activeUAVs", "uavsRefuelingWithLowFuel", "surveyingUAVs", "visitedCoordinates"] {
        assert!(message.contains(part), "{message}");
    }
}

#[test]
fn unbounded_generations_cannot_be_represented() {
    let (location, message) = only_problem(&small_with("<numberOfGenerations>20", "<numberOfGenerations>-1"));
    assert_eq!(location, "layer[0].numberOfGenerations");
    assert!(message.contains("-1") && message.contains("0.99"), "{message}");
}

#[test]
fn random_start_ranges_are_not_supported() {
    let (location, message) = only_problem(&small_with("<xUpperBound>9</xUpperBound>", "<xUpperBound>8</xUpperBound>"));
    assert_eq!(location, "layer[0].uav[1].xUpperBound");
    assert!(message.contains("xLowerBound is 9") && message.contains("\"B\""), "{message}");
}

#[test]
fn only_speed_one_is_supported() {
    let (location, message) = only_problem(&small_with("<speed>1</speed>", "<speed>2</speed>"));
    assert_eq!(location, "layer[0].uav[0].speed");
    assert!(message.contains("is 2") && message.contains("supported: 1"), "{message}");
}

#[test]
fn malformed_xml_points_at_line_and_column() {
    let (location, message) = only_problem(&small_with("</layer>", "</layr>"));
    let line = SMALL[..SMALL.find("</layer>").unwrap()].matches('\n').count() + 1;
    assert!(location.starts_with(&format!("line {line}, column ")), "{location}");
    assert!(message.starts_with("malformed XML"), "{message}");
}

#[test]
fn an_unknown_learning_algorithm_is_an_error() {
    let (location, message) = only_problem(&small_with("EA1+1", "SARSA"));
    assert_eq!(location, "configuration.learningAlgorithm");
    assert!(message.contains("SARSA") && message.contains("EA1+1") && message.contains("QLearning"), "{message}");
}

#[test]
fn other_unrepresentable_configs_are_errors() {
    let cases = [
        ("<policyIndex>1</policyIndex>", "<policyIndex>0</policyIndex>", "layer[0].uav[1].policyIndex"),
        (
            "<numberOfSimulationsPerEvaluation>1",
            "<numberOfSimulationsPerEvaluation>10",
            "layer[0].numberOfSimulationsPerEvaluation",
        ),
        (
            "<mutatePairsInsteadOfPolicy>true",
            "<mutatePairsInsteadOfPolicy>false",
            "configuration.mutatePairsInsteadOfPolicy",
        ),
        ("<fuel>100</fuel>", "", "layer[0].uav[0].fuel"),
        ("<UAVSim>", "<UAVSim><layer/>", "layer[0].displayName"),
        ("<rowSize>8", "<rowSize>0", "layer[0].rowSize"),
    ];
    for (from, to, want) in cases {
        let (location, message) = only_problem(&small_with(from, to));
        assert_eq!(location, want, "{message}");
    }
    let (_, message) = only_problem(&small_with("<fuel>100</fuel>", ""));
    assert_eq!(message, "is required but missing");
}

/// SMALL with a second layer: `layer` is the first layer's XML with replacements applied.
fn two_layers(replacements: &[(&str, &str)]) -> String {
    let start = SMALL.find("  <layer").unwrap();
    let end = SMALL.find("</layer>").unwrap() + "</layer>\n".len();
    let second = replacements.iter().fold(SMALL[start..end].to_string(), |l, (from, to)| l.replacen(from, to, 1));
    format!("{}{second}{}", &SMALL[..end], &SMALL[end..])
}

#[test]
fn layers_must_share_one_world() {
    let same = import_xml(&two_layers(&[("<displayName>Survey", "<displayName>Again")]), "two.xml").unwrap();
    assert_eq!(schedule(&same), [("survey", 20), ("survey", 20)]);

    let (location, message) = only_problem(&two_layers(&[("<numberOfTimesteps>50", "<numberOfTimesteps>60")]));
    assert_eq!(location, "layer[1].numberOfTimesteps");
    assert!(message.contains("one environment per subtask"), "{message}");
    let (location, _) = only_problem(&two_layers(&[("<fuel>100</fuel>", "<fuel>50</fuel>")]));
    assert_eq!(location, "layer[1].uav[0]");
    let (location, _) = only_problem(&two_layers(&[("<colSize>10", "<colSize>12")]));
    assert_eq!(location, "layer[1].colSize");
    let second_uav = SMALL.find("    <uav id=\"B\">").unwrap();
    let uav_b = &SMALL[second_uav..SMALL[second_uav..].find("</uav>").unwrap() + second_uav + "</uav>\n".len()];
    let (location, message) = only_problem(&two_layers(&[(uav_b, "")]));
    assert_eq!(location, "layer[1]");
    assert!(message.contains("has 1 UAVs but layer[0] has 2"), "{message}");
}

#[test]
fn per_layer_settings_and_zero_generation_layers() {
    let text = two_layers(&[
        ("<subtask>visitedCoordinates", "<subtask>uavsRefuelingWithLowFuel"),
        ("<mutationRate>.25", "<mutationRate>.5"),
        ("<eGreedy>-1", "<eGreedy>0.3"),
    ]);
    let imp = import_xml(&text, "two.xml").unwrap();
    let second = &imp.scenario.layers[1];
    assert_eq!((second.mutation_rate, second.epsilon), (Some(0.5), Some(0.3)));
    assert_eq!(imp.scenario.layers[0].mutation_rate, None);

    let idle = two_layers(&[("<numberOfGenerations>20", "<numberOfGenerations>0")]);
    let imp = import_xml(&idle, "two.xml").unwrap();
    assert_eq!(schedule(&imp), [("survey", 20)]);
    assert_eq!(zero_generation_notes(&imp).len(), 1);
    let cll = idle.replacen("<isComplementaryLearningEnabled>false", "<isComplementaryLearningEnabled>true", 1);
    let (location, _) = only_problem(&cll);
    assert_eq!(location, "layer[1].numberOfGenerations");
    let (location, _) = only_problem(&small_with("<numberOfGenerations>20", "<numberOfGenerations>0"));
    assert_eq!(location, "layer");
}

/// `name`'s generated config with its UAVs `A` to `D` renamed `ids`.
fn renamed(name: &str, ids: [&str; 4]) -> String {
    ["A", "B", "C", "D"].iter().zip(ids).fold(config_xml(name), |xml, (from, to)| {
        xml.replace(&format!("<uav id=\"{from}\">"), &format!("<uav id=\"{to}\">"))
    })
}

fn id_notes(imported: &Imported) -> Vec<&String> {
    imported.notes.iter().filter(|n| n.contains("share a first character")).collect()
}

#[test]
fn uav_ids_that_share_a_first_character_import_with_a_note() {
    let imp = import_xml(&renamed("EA_4UAV_CLL", ["U1", "U2", "U3", "U4"]), "numbered.xml").unwrap();
    for (task, config) in world(&imp).tasks.defined() {
        let ids: Vec<Option<&str>> = config.uavs.iter().map(|u| u.id.as_deref()).collect();
        assert_eq!(ids, [Some("U1"), Some("U2"), Some("U3"), Some("U4")], "{task}");
    }
    let notes = id_notes(&imp);
    assert_eq!(notes.len(), 3, "one per layer: {:?}", imp.notes);
    let note = notes[0];
    assert!(note.starts_with("layer[0] \"DetectLowFuelAndRefuel\": UAV ids U1, U2, U3, U4 share"), "{note}");
    assert!(note.contains("per sender: 0, 0, 0, 0 under compat-2014, 3 each under paper"), "{note}");
    assert!(note.chars().count() <= cll_lab::text::CLIP, "{note}");
    // Two pairs: each UAV still reaches the two of the other letter.
    let pairs = import_xml(&renamed("EA_4UAV_CLL", ["A1", "A2", "B1", "B2"]), "pairs.xml").unwrap();
    assert!(id_notes(&pairs)[0].contains("per sender: 2, 2, 2, 2 under compat-2014"), "{:?}", pairs.notes);
    // Ids that differ in the first character, whatever follows it, need no note.
    let distinct = import_xml(&renamed("EA_4UAV_CLL", ["Alpha", "B7", "Charlie", "D"]), "ok.xml").unwrap();
    assert!(id_notes(&distinct).is_empty(), "{:?}", distinct.notes);
    // A lone UAV has no one to be confused with.
    let second_uav = SMALL.find("    <uav id=\"B\">").unwrap();
    let end = SMALL[second_uav..].find("</uav>").unwrap() + second_uav + "</uav>\n".len();
    let alone = format!("{}{}", &SMALL[..second_uav], &SMALL[end..]).replacen("<uav id=\"A\">", "<uav id=\"U1\">", 1);
    assert!(id_notes(&import_xml(&alone, "alone.xml").unwrap()).is_empty());
}

#[test]
fn a_missing_or_empty_uav_id_is_refused() {
    let (location, message) = only_problem(&small_with("<uav id=\"B\">", "<uav>"));
    assert_eq!(location, "layer[0].uav[1].id");
    assert!(message.starts_with("is missing or empty for UAV 1 of layer \"Survey\""), "{message}");
    assert!(message.contains("first character of their id"), "{message}");
    let (location, _) = only_problem(&small_with("<uav id=\"B\">", "<uav id=\"\">"));
    assert_eq!(location, "layer[0].uav[1].id");
    // Past the importer, the scenario's own check applies (here: a control character).
    let (location, message) = only_problem(&small_with("<uav id=\"B\">", "<uav id=\"B&#9;\">"));
    assert_eq!(location, "domain.uav.tasks.survey.uavs[1].id");
    assert!(message.contains("control character '\\t'"), "{message}");
}

#[test]
fn every_original_config_keeps_its_uav_ids() {
    for name in config_names() {
        let imp = imported(name);
        for (task, config) in world(&imp).tasks.defined() {
            let ids: Vec<Option<&str>> = config.uavs.iter().map(|u| u.id.as_deref()).collect();
            assert_eq!(ids, [Some("A"), Some("B"), Some("C"), Some("D")], "{name}: {task}");
        }
        assert!(id_notes(&imp).is_empty(), "{name}: {:?}", imp.notes);
    }
}

/// The scenario check's problems for `uav-quick` with its first refuel UAV's id set to `id`.
fn id_problems(id: serde_json::Value) -> Vec<(String, String)> {
    let mut json: serde_json::Value = serde_json::from_str(builtin::builtin("uav-quick").unwrap().text).unwrap();
    json["domain"]["uav"]["tasks"]["refuel"]["uavs"][0]["id"] = id;
    let e = builtin::parse(&json.to_string(), "ids.json").map(|_| ()).unwrap_err();
    assert_eq!(e.file, "ids.json");
    e.problems.iter().map(|p| (p.location.clone(), p.message.clone())).collect()
}

#[test]
fn a_bad_uav_id_is_an_error_at_its_field() {
    let at = "domain.uav.tasks.refuel.uavs[0].id";
    let allowed = "allowed: 1 to 64 characters, none of them a control character";
    for (id, start) in [
        (serde_json::json!(""), "must not be empty or blank"),
        (serde_json::json!("  "), "must not be empty or blank"),
        (serde_json::json!("x".repeat(65)), "is 65 characters long"),
        (serde_json::json!("A\nB"), "contains the control character '\\n'"),
        (serde_json::json!("A\u{7f}"), "contains the control character '\\u{7f}'"),
    ] {
        let problems = id_problems(id.clone());
        assert_eq!(problems.len(), 1, "{id}: {problems:?}");
        assert_eq!(problems[0].0, at, "{id}");
        assert!(problems[0].1.starts_with(start), "{id}: {}", problems[0].1);
        assert!(problems[0].1.ends_with(allowed), "{id}: {}", problems[0].1);
    }
    let problems = id_problems(serde_json::json!(7));
    assert!(problems[0].0.contains("uavs[0]"), "{problems:?}");
    assert!(problems[0].1.contains("string"), "{problems:?}");
    // 64 characters, any script, are fine.
    let mut json: serde_json::Value = serde_json::from_str(builtin::builtin("uav-quick").unwrap().text).unwrap();
    json["domain"]["uav"]["tasks"]["refuel"]["uavs"][0]["id"] = serde_json::json!("é".repeat(64));
    builtin::parse(&json.to_string(), "ids.json").unwrap();
}

#[test]
fn scenarios_choosing_options_hash_as_before_domains_brought_their_own() {
    // The UAV world's options are its spec's now; a scenario naming them, in any order and
    // beside the learners', is the scenario it was (`--resume` finds its batch). A null is an
    // option left out, as it always was.
    let one_episode = |name: &str, options: serde_json::Value| {
        let mut json: serde_json::Value = serde_json::from_str(builtin::builtin(name).unwrap().text).unwrap();
        json["options"] = options;
        for layer in json["layers"].as_array_mut().unwrap() {
            layer["episodes"] = serde_json::json!(1);
        }
        builtin::parse(&json.to_string(), "options.json").unwrap().hash()
    };
    use serde_json::json;
    for (name, options, hash) in [
        (
            "uav-quick",
            json!({ "uav_identity": "first_character", "scan": "ring", "q_update": "all_actions", "exploit_test": "fair" }),
            "80e4b9bdde5e004803ec6aecc126d4f7bd2434870e1f15ba235ba0ffc0ee75f8",
        ),
        (
            "uav-quick",
            json!({ "pair_stats": "updated_row", "uav_identity": "distinct" }),
            "5d575b9992ffd490213e0845eb0e68b4693798b787ca53616e781e991d8efa2a",
        ),
        (
            "uav-quick",
            json!({ "scan": null, "q_cll": "average_only" }),
            "979e73c5b5b754a6a6411076919addd6e302f20482bad365220ed3bab8bd92fe",
        ),
        (
            "uav-quick",
            json!({ "q_cll": "average_only" }),
            "979e73c5b5b754a6a6411076919addd6e302f20482bad365220ed3bab8bd92fe",
        ),
        (
            "lotz-8",
            json!({ "exploit_test": "integer_coin", "evaluation": "learning" }),
            "de0151b1cf483252ba2f47ae687b675470d41498d422cc6cf5afac14c6654324",
        ),
    ] {
        assert_eq!(one_episode(name, options.clone()), hash, "{name} {options}");
    }
}

#[test]
fn built_in_scenario_hashes_did_not_move() {
    // A UAV without an id writes no `id`, so the built-in scenarios hash as before ids existed.
    for (name, hash) in [
        ("lotz-8", "b49154f7bb1db97f672f14d3cdf2e1ab1183b2071fa597c75d0f73d89c0a9b8e"),
        ("lotz-20", "47559c27b5383c43ed4626e604db112a595b8e39e076ed330706dddb41ac6953"),
        ("uav-paper", "2b95918e2b0c25bf8d3066e44a3adf8c0a815ab608162d8dcc1e64285af9387e"),
        ("uav-quick", "37859546ff7a12a11ee49c6ca0028a7e2448288f3030aebf5d4adc29f9c2006d"),
        ("uav-mono", "1af1fb276442950db4eaef68f8d2f0a69e6cd7395b1a0f14a9bf0875b45b9dda"),
    ] {
        assert_eq!(builtin::load(name).unwrap().hash(), hash, "{name}");
    }
}
