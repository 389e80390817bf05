#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The binary's answers to bad scenarios: exit code 2 and one `error: <file>: <field>: <message>`
//! line per problem on stderr, never a panic.

use std::process::Command;

use serde_json::{Value, json};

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

#[test]
fn a_learner_the_domain_lacks_names_the_field() {
    assert_edit_fails("q_on_lotz", "learner", |s| s["learner"] = json!("q"));
    let (code, stderr) = cll(&["run", "lotz-8", "--learner", "q"]);
    assert_one_error("builtin:lotz-8", code, &stderr, "learner");
}
