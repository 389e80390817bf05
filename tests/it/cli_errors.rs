#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The binary's answers to bad scenarios: exit code 2 and one `error: <file>: <field>: <message>`
//! line per problem on stderr, never a panic.

use std::process::Command;

use serde_json::{Value, json};

use crate::support::small_config;
use small_config::SMALL;

use crate::support::original_configs;

/// The built-in lotz-8 scenario as a JSON value, to change one thing in.
fn lotz8() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/lotz-8.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// lotz-8 with one edit, as file text.
fn edited(edit: impl FnOnce(&mut Value)) -> String {
    let mut scenario = lotz8();
    edit(&mut scenario);
    serde_json::to_string_pretty(&scenario).unwrap()
}

/// Runs `cll` with these arguments; returns the exit code and stderr.
fn cll(args: &[&str]) -> (i32, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    (output.status.code().expect("cll ended by a signal"), String::from_utf8(output.stderr).unwrap())
}

/// Writes `text` to a scenario file in a folder of this test's own and runs `cll run` on it;
/// returns the path as passed, the exit code and stderr.
fn run_file(test: &str, text: &str) -> (String, i32, String) {
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scenario.json");
    std::fs::write(&path, text).unwrap();
    let file = path.to_str().unwrap().to_string();
    let (code, stderr) = cll(&["run", &file]);
    std::fs::remove_dir_all(&dir).unwrap();
    (file, code, stderr)
}

/// Asserts exit code 2 and a single stderr line `error: <file>: <location>: ...` (or
/// `<location> (line L, column C): ...` for data errors serde places); returns the line.
fn assert_one_error(file: &str, code: i32, stderr: &str, location: &str) -> String {
    assert_eq!(code, 2, "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "expected one line: {stderr}");
    let line = lines[0];
    let rest = line.strip_prefix(&format!("error: {file}: ")).unwrap_or_else(|| panic!("no file prefix: {line}"));
    assert!(
        rest.starts_with(&format!("{location}: ")) || rest.starts_with(&format!("{location} (line ")),
        "location {location:?} not named: {line}"
    );
    line.to_string()
}

/// Runs lotz-8 with one edit and asserts the one error line naming `location`.
fn assert_edit_fails(test: &str, location: &str, edit: impl FnOnce(&mut Value)) -> String {
    let (file, code, stderr) = run_file(test, &edited(edit));
    assert_one_error(&file, code, &stderr, location)
}

#[test]
fn lotz8_as_written_runs() {
    let (file, code, stderr) = run_file("as_written", &edited(|_| {}));
    assert_eq!(code, 0, "{file}: {stderr}");
}

#[test]
fn empty_file() {
    let (file, code, stderr) = run_file("empty", "");
    let line = assert_one_error(&file, code, &stderr, "file");
    assert!(line.contains("empty"), "{line}");
}

#[test]
fn syntax_error_gives_line_and_column() {
    // Drop the comma after the first field: the parser stops at the second field's quote.
    let text = edited(|_| {});
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[1] = lines[1].strip_suffix(',').unwrap().to_string();
    let (file, code, stderr) = run_file("syntax", &lines.join("\n"));
    let line = assert_one_error(&file, code, &stderr, "line 3, column 3");
    assert!(line.contains("expected `,` or `}`"), "{line}");
}

#[test]
fn wrong_type() {
    let line = assert_edit_fails("wrong_type", "layers[0].episodes", |s| s["layers"][0]["episodes"] = json!("1000"));
    assert!(line.contains("whole number"), "{line}");
}

#[test]
fn probability_above_one() {
    let line = assert_edit_fails("probability", "ltm_probability", |s| s["ltm_probability"] = json!(1.5));
    assert!(line.contains("1.5"), "{line}");
}

#[test]
fn zero_bits() {
    assert_edit_fails("zero_bits", "domain.lotz.bits", |s| s["domain"]["lotz"]["bits"] = json!(0));
}

#[test]
fn zero_episodes() {
    assert_edit_fails("zero_episodes", "layers[0].episodes", |s| s["layers"][0]["episodes"] = json!(0));
}

#[test]
fn negative_halt_at() {
    assert_edit_fails("halt_at", "layers[1].halt_at", |s| s["layers"][1]["halt_at"] = json!(-1));
}

#[test]
fn layer_mutation_rate_above_one() {
    assert_edit_fails("layer_rate", "layers[2].mutation_rate", |s| s["layers"][2]["mutation_rate"] = json!(1.01));
}

#[test]
fn unknown_mutation_draw() {
    let line = assert_edit_fails("draw", "ea.mutation_draw", |s| s["ea"]["mutation_draw"] = json!("flip"));
    assert!(line.contains("`any` or `other`"), "{line}");
}

#[test]
fn unknown_field_in_a_layer() {
    let line =
        assert_edit_fails("unknown_layer_field", "layers[0].colour", |s| s["layers"][0]["colour"] = json!("red"));
    assert!(line.contains("not a known field"), "{line}");
}

#[test]
fn unknown_top_level_field() {
    let line = assert_edit_fails("unknown_top_field", "colour", |s| s["colour"] = json!("red"));
    assert!(line.contains("not a known field"), "{line}");
}

#[test]
fn missing_layer_field() {
    let line = assert_edit_fails("missing_subtask", "layers[0].subtask", |s| {
        s["layers"][0].as_object_mut().unwrap().remove("subtask");
    });
    assert!(line.contains("missing"), "{line}");
}

#[test]
fn missing_top_level_field() {
    let line = assert_edit_fails("missing_layers", "layers", |s| {
        s.as_object_mut().unwrap().remove("layers");
    });
    assert!(line.contains("missing"), "{line}");
}

#[test]
fn unknown_subtask() {
    let line =
        assert_edit_fails("unknown_subtask", "layers[0].subtask", |s| s["layers"][0]["subtask"] = json!("nosuch"));
    assert!(line.contains("nosuch"), "{line}");
}

#[test]
fn unknown_learner() {
    let line = assert_edit_fails("unknown_learner", "learner", |s| s["learner"] = json!("nosuch"));
    assert!(line.contains("nosuch"), "{line}");
}

#[test]
fn two_problems_give_two_lines() {
    let text = edited(|s| {
        s["ltm_probability"] = json!(1.5);
        s["ea"]["mutation_rate"] = json!(2);
    });
    let (file, code, stderr) = run_file("two_problems", &text);
    assert_eq!(code, 2, "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 2, "expected two lines: {stderr}");
    assert!(lines.iter().all(|l| l.starts_with("error: ")), "{stderr}");
    assert!(lines[0].starts_with(&format!("error: {file}: ltm_probability: ")), "{stderr}");
    assert!(lines[1].starts_with(&format!("error: {file}: ea.mutation_rate: ")), "{stderr}");
}

#[test]
fn nonexistent_scenario_name() {
    let (code, stderr) = cll(&["run", "nosuch-scenario"]);
    let line = assert_one_error("nosuch-scenario", code, &stderr, "file");
    assert!(line.contains("lotz-8"), "built-ins not listed: {line}");
}

#[test]
fn zero_episodes_on_the_command_line() {
    let (code, stderr) = cll(&["run", "lotz-8", "--episodes", "0"]);
    assert_eq!(code, 2, "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert!(stderr.contains("--episodes"), "{stderr}");
}

#[test]
fn unknown_builtin_to_print() {
    let (code, stderr) = cll(&["scenarios", "nosuch"]);
    assert_eq!(code, 2, "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "expected one line: {stderr}");
    assert!(stderr.starts_with("error: ") && stderr.contains("nosuch"), "{stderr}");
}

#[test]
fn a_scenario_written_as_a_list_is_rejected() {
    let (file, code, stderr) = run_file("top_list", r#"["lotz-8", "", 1]"#);
    assert_one_error(&file, code, &stderr, "file");
}

#[test]
fn a_record_written_as_a_list_is_rejected() {
    assert_edit_fails("ea_list", "ea", |s| s["ea"] = json!([0.1, "any", true]));
    assert_edit_fails("layer_list", "layers[0]", |s| s["layers"][0] = json!(["LO", "lo", 10]));
}

#[test]
fn two_domains_are_rejected() {
    assert_edit_fails("two_domains", "domain", |s| s["domain"]["other"] = json!({}));
}

// ---- the UAV world ----

/// The built-in uav-quick scenario as a JSON value, to change one thing in.
fn uav_quick() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/uav-quick.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// uav-quick with one edit, as file text.
fn uav_edited(edit: impl FnOnce(&mut Value)) -> String {
    let mut scenario = uav_quick();
    edit(&mut scenario);
    serde_json::to_string_pretty(&scenario).unwrap()
}

/// Runs uav-quick with one edit and asserts the one error line naming `location`.
fn assert_uav_edit_fails(test: &str, location: &str, edit: impl FnOnce(&mut Value)) -> String {
    let (file, code, stderr) = run_file(test, &uav_edited(edit));
    assert_one_error(&file, code, &stderr, location)
}

/// The "refuel first" hand policy of `docs/scenarios.md`.
fn refuel_first() -> Value {
    json!([
        { "when": ["grounded", "at_depot", "!fuel_above_90"], "action": "refuel" },
        { "when": ["grounded"], "action": "take_off" },
        { "when": ["fuel_low", "at_depot"], "action": "land" },
        { "when": ["fuel_low"], "action": "move_to_depot" },
        { "action": "move_to_unvisited" }
    ])
}

#[test]
fn uav_zero_width() {
    // Depots and starts are not also reported as off a grid that does not exist.
    let line = assert_uav_edit_fails("uav_zero_width", "domain.uav.width", |s| s["domain"]["uav"]["width"] = json!(0));
    assert!(line.contains("got 0") && line.contains("between 1 and 1000"), "{line}");
}

#[test]
fn uav_depot_outside_the_grid() {
    let line = assert_uav_edit_fails("uav_depot", "domain.uav.depots[1]", |s| {
        s["domain"]["uav"]["depots"][1] = json!({ "x": 50, "y": 0 });
    });
    assert!(line.contains("(50, 0)") && line.contains("outside the grid"), "{line}");
}

#[test]
fn uav_negative_fuel() {
    let line = assert_uav_edit_fails("uav_fuel", "domain.uav.tasks.refuel.uavs[0].fuel", |s| {
        s["domain"]["uav"]["tasks"]["refuel"]["uavs"][0]["fuel"] = json!(-1);
    });
    assert!(line.contains("-1"), "{line}");
}

#[test]
fn uav_unknown_action_in_initial_policy() {
    let line = assert_uav_edit_fails("uav_action", "initial_policy[0].action", |s| {
        s["initial_policy"] = json!([{ "action": "fly" }]);
    });
    assert!(line.contains("\"fly\"") && line.contains("move_to_unvisited"), "{line}");
}

#[test]
fn uav_unknown_feature_in_initial_policy() {
    let line = assert_uav_edit_fails("uav_feature", "initial_policy[0].when[0]", |s| {
        s["initial_policy"] = json!([{ "when": ["nosuch"], "action": "nop" }]);
    });
    assert!(line.contains("unknown feature \"nosuch\"") && line.contains("fuel_low"), "{line}");
}

#[test]
fn uav_documented_initial_policy_runs() {
    let text = uav_edited(|s| {
        s["initial_policy"] = refuel_first();
        for layer in s["layers"].as_array_mut().unwrap() {
            layer["episodes"] = json!(1);
        }
    });
    let (file, code, stderr) = run_file("uav_initial_policy", &text);
    assert_eq!(code, 0, "{file}: {stderr}");
}

#[test]
fn uav_initial_policy_with_q_learning() {
    let (file, code, stderr) = run_file(
        "uav_policy_q",
        &uav_edited(|s| {
            s["initial_policy"] = json!([{ "action": "nop" }]);
            s["learner"] = json!("q");
        }),
    );
    assert_one_error(&file, code, &stderr, "initial_policy");
}

#[test]
fn uav_zero_time_steps() {
    let line = assert_uav_edit_fails("uav_time_steps", "domain.uav.tasks.survey.time_steps", |s| {
        s["domain"]["uav"]["tasks"]["survey"]["time_steps"] = json!(0);
    });
    assert!(line.contains("got 0"), "{line}");
}

#[test]
fn uav_layer_of_an_undefined_subtask() {
    let line = assert_uav_edit_fails("uav_undefined_subtask", "layers[0].subtask", |s| {
        s["domain"]["uav"]["tasks"].as_object_mut().unwrap().remove("refuel");
    });
    assert!(line.contains("\"refuel\"") && line.contains("takeoff_survey, survey"), "{line}");
}

#[test]
fn uav_tasks_with_different_uav_counts() {
    let line = assert_uav_edit_fails("uav_counts", "domain.uav.tasks.survey.uavs", |s| {
        s["domain"]["uav"]["tasks"]["survey"]["uavs"].as_array_mut().unwrap().pop();
    });
    assert!(line.contains("(4), got 3"), "{line}");
}

#[test]
fn uav_unknown_option_value() {
    let line = assert_uav_edit_fails("uav_scan", "options.scan", |s| s["options"] = json!({ "scan": "spiral" }));
    assert!(line.contains("spiral") && line.contains("`reference` or `ring`"), "{line}");
    // Where it stands in the file, as for a learner's option.
    assert!(line.contains("options.scan (line ") && line.contains(", column "), "{line}");
    let line = assert_uav_edit_fails("uav_identity", "options.uav_identity", |s| {
        s["options"] = json!({ "exploit_test": "fair", "uav_identity": 3 })
    });
    assert!(line.contains("(line ") && line.contains("integer `3`") && line.contains("`first_character`"), "{line}");
}

#[test]
fn uav_unknown_profile() {
    let line = assert_uav_edit_fails("uav_profile", "profile", |s| s["profile"] = json!("nosuch"));
    assert!(line.contains("nosuch") && line.contains("compat-2014"), "{line}");
}

#[test]
fn unknown_profile_on_the_command_line() {
    let (code, stderr) = cll(&["run", "uav-quick", "--profile", "nosuch"]);
    assert_eq!(code, 2, "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert!(stderr.starts_with("error: ") && stderr.contains("--profile") && stderr.contains("nosuch"), "{stderr}");
    assert!(stderr.contains("paper") && stderr.contains("compat-2014"), "allowed values not listed: {stderr}");
}

// ---- cll scenarios import ----

/// The small config with its one layer training `activeUAVs`, a subtask the lab does not have.
fn active_uavs_xml() -> String {
    SMALL.replacen("<displayName>Survey</displayName>", "<displayName>Stay up</displayName>", 1).replacen(
        "<subtask>visitedCoordinates</subtask>",
        "<subtask>activeUAVs</subtask>",
        1,
    )
}

/// Runs `cll` with these arguments; returns the exit code, stdout and stderr.
fn cll_output(args: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    let code = output.status.code().expect("cll ended by a signal");
    (code, String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

#[test]
fn import_of_an_unsupported_subtask() {
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("active.xml");
    std::fs::write(&path, active_uavs_xml()).unwrap();
    let file = path.to_str().unwrap().to_string();
    let (code, stdout, stderr) = cll_output(&["scenarios", "import", &file]);
    std::fs::remove_dir_all(&dir).unwrap();
    let line = assert_one_error(&file, code, &stderr, "layer[0].subtask");
    assert!(line.contains("\"Stay up\"") && line.contains("activeUAVs"), "layer not named: {line}");
    assert!(line.contains("visitedCoordinates (survey)"), "supported subtasks not listed: {line}");
    assert!(stdout.is_empty(), "{stdout}");
}

#[test]
fn import_of_uav_ids_the_simulator_cannot_tell_apart_keeps_them_with_a_note() {
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-ids-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("numbered.xml");
    std::fs::write(
        &path,
        SMALL.replacen("<uav id=\"A\">", "<uav id=\"U1\">", 1).replacen("<uav id=\"B\">", "<uav id=\"U2\">", 1),
    )
    .unwrap();
    let file = path.to_str().unwrap().to_string();
    let (code, stdout, stderr) = cll_output(&["scenarios", "import", &file]);
    assert_eq!(code, 0, "{stderr}");
    // The imported scenario runs (under its profile, compat-2014).
    let json = dir.join("numbered.json");
    std::fs::write(&json, &stdout).unwrap();
    let (ran, run_out, run_err) = cll_output(&["run", json.to_str().unwrap(), "--episodes", "2", "--format", "json"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(ran, 0, "{run_err}");
    let outcome: serde_json::Value = serde_json::from_str(&run_out).unwrap();
    assert_eq!(outcome["profile"], "compat-2014", "{run_out}");
    assert_eq!(outcome["options"]["uav_identity"], "first_character", "{run_out}");
    let scenario: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let uavs = &scenario["domain"]["uav"]["tasks"]["survey"]["uavs"];
    assert_eq!((uavs[0]["id"].as_str(), uavs[1]["id"].as_str()), (Some("U1"), Some("U2")), "{stdout}");
    let note = stderr.lines().find(|l| l.contains("share a first character")).unwrap_or_else(|| panic!("{stderr}"));
    assert!(note.starts_with("note: layer[0] \"Survey\": UAV ids U1, U2"), "{note}");
    assert!(note.contains("per sender: 0, 0 under compat-2014, 1 each under paper"), "{note}");
    assert!(note.ends_with("(UAVs distinct whatever their ids)."), "{note}");
    assert!(!stderr.contains("error"), "{stderr}");
}

#[test]
fn import_of_an_original_config_parses_back() {
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-original-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("EA_4UAV_CLL.xml");
    std::fs::write(&path, original_configs::config_xml("EA_4UAV_CLL")).unwrap();
    let (code, stdout, stderr) = cll_output(&["scenarios", "import", path.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert!(stderr.lines().all(|l| l.starts_with("note: ")), "{stderr}");
    let scenario = cll_lab::builtin::parse(&stdout, "imported").unwrap_or_else(|e| panic!("{e}\n{stdout}"));
    assert_eq!(scenario.name, "EA_4UAV_CLL");
    assert_eq!(scenario.profile, cll_lab::scenario::Profile::Compat2014);
    let subtasks: Vec<&str> = scenario.layers.iter().map(|l| l.subtask.as_str()).collect();
    assert_eq!(subtasks, ["refuel", "takeoff_survey", "survey"]);
}

/// Options of `tui` that belong together are refused apart, before any terminal is needed.
#[test]
fn tui_refuses_batch_options_without_from_and_run_options_with_it() {
    for (args, message) in [
        (&["tui", "lotz-8", "--run", "2"][..], "--run, --line and --event open a run of a batch file"),
        (&["tui", "--event", "1"][..], "--run, --line and --event open a run of a batch file"),
        (&["tui", "--from", "b.jsonl"][..], "b.jsonl: file: cannot be read"),
        (
            &["tui", "--from", "b.jsonl", "--event", "1"][..],
            "--from needs the run to open at --event: --run I or --line L",
        ),
        (
            &["tui", "lotz-8", "--subtask", "lo"][..],
            "--subtask, --layer, --at and --dedupe choose what the forgetting atlas",
        ),
        (&["tui", "--dedupe"][..], "give them with --from FILE…"),
        (&["tui", "--layer", "2"][..], "give them with --from FILE…"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--seed", "5"][..], "cannot be used with"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--memory", "cll"][..], "cannot be used with"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--episodes", "3"][..], "cannot be used with"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--line", "1"][..], "cannot be used with"),
        (&["tui", "--from", "b.jsonl", "--line", "0"][..], "--line"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--at", "lowest"][..], "--event"),
        (&["tui", "--from", "b.jsonl", "--run", "0", "--event", "1", "--at", "now"][..], "drop, lowest"),
    ] {
        let (code, stderr) = cll(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

/// `tui --from FILE…` without `--run` opens the atlas: its files, records, subtask and layer are
/// checked as `cll atlas` checks them, before any terminal is needed, and its options are
/// refused with a run.
#[test]
fn tui_atlas_checks_everything_before_the_terminal_and_refuses_its_options_with_a_run() {
    let dir = std::env::temp_dir().join(format!("cll-tui-atlas-errors-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(&dir).args(args).output().unwrap();
        (out.status.code().unwrap(), String::from_utf8(out.stderr).unwrap())
    };
    assert_eq!(run(&["batch", "lotz-8", "--runs", "2", "--out", "ll.jsonl"]).0, 0);
    assert_eq!(run(&["batch", "lotz-8", "--runs", "2", "--memory", "cll", "--out", "cll.jsonl"]).0, 0);
    std::fs::write(dir.join("empty.jsonl"), "").unwrap();
    for (args, same_as_atlas) in [
        (&["--subtask", "zz"][..], true),
        (&["--layer", "9"][..], true),
        (&["--layer", "0"][..], true),
        (&[][..], false),
    ] {
        for files in
            [&["ll.jsonl", "cll.jsonl"][..], &["empty.jsonl"][..], &["ll.jsonl", "ll.jsonl"][..], &["ll.jsonl"][..]]
        {
            let tui: Vec<&str> = ["tui", "--from"].iter().chain(files).chain(args).copied().collect();
            let atlas: Vec<&str> = ["atlas"].iter().chain(files).chain(args).copied().collect();
            let ((code, stderr), (atlas_code, atlas_stderr)) = (run(&tui), run(&atlas));
            assert_eq!(code, 2, "{tui:?}: {stderr}");
            if files == ["ll.jsonl"] && !same_as_atlas {
                // Every check passed: only the terminal is missing.
                assert!(stderr.contains("the lab needs a terminal"), "{tui:?}: {stderr}");
            } else {
                assert_eq!((code, stderr.as_str()), (atlas_code, atlas_stderr.as_str()), "{tui:?} against {atlas:?}");
            }
        }
    }
    // The same run twice is refused as `cll atlas` refuses it, and kept once with --dedupe.
    let (code, stderr) = run(&["tui", "--from", "ll.jsonl", "ll.jsonl", "--dedupe"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("the first is kept") && stderr.contains("the lab needs a terminal"), "{stderr}");
    for (args, message) in [
        (
            &["--run", "0", "--subtask", "lo"][..],
            "--subtask, --layer and --dedupe choose what the atlas of --from FILE… shows",
        ),
        (&["--run", "0", "--dedupe"][..], "--subtask, --layer and --dedupe choose what the atlas"),
        (&["--line", "1", "--layer", "2"][..], "--subtask, --layer and --dedupe choose what the atlas"),
        (&["cll.jsonl", "--run", "0"][..], "--run and --line open a run of one batch file, and --from names 2"),
        (&["--run", "0", "--at", "drop"][..], "--at explains the event --event K opens"),
        (&["--at", "now"][..], "drop, lowest"),
    ] {
        let tui: Vec<&str> = ["tui", "--from", "ll.jsonl"].iter().chain(args).copied().collect();
        let (code, stderr) = run(&tui);
        assert_eq!(code, 2, "{tui:?}: {stderr}");
        assert!(stderr.contains(message), "{tui:?}: {stderr}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---- one line per problem, whatever a name holds ----

/// Runs `cll` in `dir`; returns the exit code, stdout and stderr.
fn cll_in(dir: &std::path::Path, args: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(dir).args(args).output().unwrap();
    let code = output.status.code().expect("cll ended by a signal");
    (code, String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

/// A newline in a path or a value is a control character like the others: the error, the
/// progress lines and the summary that name it stay one line each, and none passes for an
/// `error:` line of its own.
#[test]
fn a_newline_in_a_name_never_starts_a_line() {
    let (code, stderr) = cll(&["run", "bad\nerror: forged.json"]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("error: bad?error: forged.json: file: no such file"), "{stderr}");
    // Two problems of one file are still two lines, each naming the file cleaned.
    let text = edited(|s| {
        s["ltm_probability"] = json!(1.5);
        s["ea"]["mutation_rate"] = json!(2);
    });
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-newline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("two\nerror: x.json"), &text).unwrap();
    let (code, _, stderr) = cll_in(&dir, &["run", "two\nerror: x.json"]);
    assert_eq!(code, 2, "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(lines.iter().all(|l| l.starts_with("error: two?error: x.json: ")), "{stderr}");
    // A batch's progress and summary, of a scenario and an --out with newlines in their names;
    // a layer's name in the printed table.
    let named = edited(|s| s["layers"][0]["name"] = json!("Leading\nerror: ones"));
    std::fs::write(dir.join("p\nerror: q.json"), &named).unwrap();
    let (code, _, stderr) = cll_in(&dir, &["batch", "p\nerror: q.json", "--runs", "2", "--out", "o\nerror: b.jsonl"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.lines().all(|l| !l.starts_with("error")), "{stderr}");
    assert!(stderr.contains("p?error: q.json: 2/2 runs"), "{stderr}");
    assert!(stderr.contains("o?error: b.jsonl: 2 runs written"), "{stderr}");
    let (code, stdout, stderr) = cll_in(&dir, &["run", "p\nerror: q.json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("p?error: q.json  seed 1"), "{stdout}");
    assert!(stdout.lines().any(|l| l.starts_with("1 Leading?error: ones ")), "{stdout}");
    assert!(stdout.lines().all(|l| !l.starts_with("error")), "{stdout}");
    // A folder of outputs named with a newline, where a file stands.
    std::fs::write(dir.join("f\nerror: y"), "keep").unwrap();
    let (code, _, stderr) = cll_in(&dir, &["report", "o\nerror: b.jsonl", "--figures", "f\nerror: y"]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("error: f?error: y: is a file, not a folder"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The command line's own errors quote what was given: a newline or an escape in it is
/// replaced there too, and help and version are outputs like any other.
#[test]
fn the_command_lines_errors_quote_arguments_cleaned() {
    for (args, quoted) in [
        (&["run", "lotz-8", "--seed", "1\nerror: forged"][..], "'1?error: forged' for '--seed <SEED>'"),
        (&["run", "lotz-8", "--seed=1\nerror: forged"], "'1?error: forged' for '--seed <SEED>'"),
        (&["run", "lotz-8", "--format", "\u{1b}[2J"], "'?[2J' for '--format <FORMAT>'"),
        (&["run", "lotz-8", "--se\ned"], "unexpected argument '--se?ed' found"),
        (&["batch", "lotz-8", "--runs", "\u{1b}]0;pwned\u{7}", "--out", "b.jsonl"], "'?]0;pwned?' for '--runs <RUNS>'"),
    ] {
        let (code, stdout, stderr) = cll_output(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert!(stderr.contains(quoted), "{args:?}: {stderr}");
        assert!(stderr.lines().filter(|l| l.starts_with("error")).count() == 1, "{args:?}: {stderr}");
        assert!(!stderr.contains('\u{1b}') && !stderr.contains('\u{7}'), "{args:?}: {stderr:?}");
    }
    // Arguments clap reads fine keep its usual messages.
    let (code, _, stderr) = cll_output(&["run", "lotz-8", "--seed", "x"]);
    assert_eq!(code, 2);
    assert!(stderr.starts_with("error: invalid value 'x' for '--seed <SEED>'"), "{stderr}");
    let (code, stdout, _) = cll_output(&["--version"]);
    assert_eq!((code, stdout.trim()), (0, concat!("cll ", env!("CARGO_PKG_VERSION"))));
}

/// Options of `explain` that belong together are refused apart (exit 2), naming what is needed.
#[test]
fn explain_refuses_batch_options_without_from_and_run_options_with_it() {
    for (args, message) in [
        (&["explain", "lotz-8", "--run", "2"][..], "--run and --line explain a run of a batch file"),
        (&["explain", "--from", "b.jsonl"][..], "--from needs the run to explain: --run I or --line L"),
        (&["explain", "--from", "b.jsonl", "--run", "0", "--seed", "5"][..], "cannot be used with"),
        (&["explain", "--from", "b.jsonl", "--run", "0", "--memory", "cll"][..], "cannot be used with"),
        (&["explain", "--from", "b.jsonl", "--run", "0", "lotz-8"][..], "cannot be used with"),
        (&["explain", "--from", "b.jsonl", "--run", "0", "--line", "1"][..], "cannot be used with"),
        (&["explain"][..], "<SCENARIO>"),
        (&["explain", "lotz-8", "--pair", "bitstring:bit 30"][..], "no state \"bit 30\"; a state is its id (0 to 7)"),
        (&["explain", "lotz-8", "--pair", "bitstring:"][..], "expected AGENT:STATE"),
    ] {
        let (code, stderr) = cll(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// `cll atlas` refuses, with exit 2 and nothing written, what it cannot count: runs of two
/// conditions, a subtask or layer the domain lacks, a figure that exists or is an input.
#[test]
fn atlas_refuses_mixed_conditions_unknown_choices_and_figures_it_may_not_write() {
    let dir = std::env::temp_dir().join(format!("cll-cli-errors-atlas-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, memory) in [("ll.jsonl", "ll"), ("cll.jsonl", "cll")] {
        let (code, _, stderr) = cll_in(&dir, &["batch", "lotz-8", "--memory", memory, "--runs", "2", "--out", name]);
        assert_eq!(code, 0, "{stderr}");
    }
    std::fs::write(dir.join("old.svg"), "kept").unwrap();
    for (args, message) in [
        (
            &["atlas", "ll.jsonl", "cll.jsonl"][..],
            "cll.jsonl:1: run 0 is of another condition (lotz-8 --learner ea --memory cll --profile paper) than ll.jsonl:1 (lotz-8 --learner ea --memory ll --profile paper); an atlas is of one condition",
        ),
        (
            &["atlas", "ll.jsonl", "--subtask", "refuel"][..],
            "--subtask: unknown subtask \"refuel\"; allowed: lo, tz, lotz",
        ),
        (&["atlas", "ll.jsonl", "--layer", "4"][..], "--layer: no layer 4; the runs have layers 1 to 3"),
        (&["atlas", "ll.jsonl", "--at", "now"][..], "drop, lowest"),
        (
            &["atlas", "ll.jsonl", "ll.jsonl"][..],
            "ll.jsonl:1 and ll.jsonl:1 hold the same run 0 of one batch; --dedupe keeps the first",
        ),
        (&["atlas", "missing.jsonl"][..], "missing.jsonl: file: cannot be read"),
        (&["atlas", "ll.jsonl", "--figure", "old.svg"][..], "old.svg: already exists; --force replaces it"),
        (&["atlas", "ll.jsonl", "--figure", "ll.jsonl", "--force"][..], "ll.jsonl: is also an input of this command"),
        (&["atlas"][..], "FILES"),
    ] {
        let (code, stdout, stderr) = cll_in(&dir, args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked") && stdout.is_empty(), "{args:?}: {stderr}");
    }
    assert_eq!(std::fs::read_to_string(dir.join("old.svg")).unwrap(), "kept");
    let (code, _, stderr) = cll_in(&dir, &["atlas", "ll.jsonl", "--figure", "old.svg", "--force"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(std::fs::read_to_string(dir.join("old.svg")).unwrap().starts_with("<svg"));
    std::fs::remove_dir_all(&dir).ok();
}
