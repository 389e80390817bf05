#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `--set PATH=VALUE`: checked like the scenario file (exit 2 naming the path and what is
//! allowed), the same run as the file edited by hand, and recorded with the resulting hash.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn cll(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.code().unwrap_or(-1), text(out.stdout), text(out.stderr))
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cll-set-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `cll run lotz-8 --episodes 5` with these settings: exit 2 and one line naming `location`.
fn refused(setting: &str, location: &str, allowed: &str) {
    let (code, _, stderr) = cll(&["run", "lotz-8", "--episodes", "5", "--set", setting]);
    assert_eq!(code, 2, "{setting}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    let prefix = format!("error: builtin:lotz-8 with --set {setting}: {location}: ");
    assert!(lines[0].starts_with(&prefix), "expected {prefix:?}, got {:?}", lines[0]);
    assert!(lines[0].contains(allowed), "{allowed:?} not said: {}", lines[0]);
}

#[test]
fn bad_settings_name_the_path_and_what_is_allowed() {
    refused("ltm_probability=1.5", "ltm_probability", "must be a probability between 0 and 1, got 1.5");
    refused("layers.1.episodes=0", "layers[1].episodes", "must be between 1 and 1000000000");
    refused("layers.3.episodes=7", "--set layers.3.episodes", "layers holds 3 entries, indices 0 to 2");
    refused("layers.first.episodes=7", "--set layers.first.episodes", "is not an index");
    refused("layers.1.budget=7", "layers[1].budget", "is not a known field (allowed: one of `name`");
    refused("ea.rate=0.1", "ea.rate", "is not a known field");
    refused("ea.mutation_rate=fast", "ea.mutation_rate", "expected a number");
    refused("learner=sarsa", "learner", "expected `ea` or `q`");
    refused("learner.kind=q", "--set learner.kind", "learner is a single value");
    let (code, _, stderr) = cll(&["run", "lotz-8", "--set", "ltm_probability"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("expected PATH=VALUE"), "{stderr}");
}

#[test]
fn a_setting_runs_as_the_file_edited_by_hand() {
    let d = dir("edited");
    let mut file: Value = serde_json::from_str(&cll(&["scenarios", "lotz-8"]).1).unwrap();
    file["ea"]["mutation_rate"] = 0.1.into();
    file["layers"][2]["episodes"] = 9.into();
    file["learner"] = "q".into();
    let path = d.join("edited.json");
    std::fs::write(&path, serde_json::to_string_pretty(&file).unwrap()).unwrap();
    let run = |args: &[&str]| -> Value {
        let (code, stdout, stderr) = cll(args);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str(&stdout).unwrap()
    };
    let by_hand = run(&["run", path.to_str().unwrap(), "--format", "json"]);
    let set = run(&[
        "run",
        "lotz-8",
        "--set",
        "ea.mutation_rate=0.1",
        "--set",
        "layers[2].episodes=9",
        "--set",
        "learner=q",
        "--format",
        "json",
    ]);
    for field in ["scenario_hash", "layers", "pairs", "forgetting", "agent_steps", "learner"] {
        assert_eq!(by_hand[field], set[field], "{field}");
    }
    assert_eq!(set["layers"][2]["episodes"], 9);
    assert_eq!(
        set["overrides"]["set"],
        serde_json::json!(["ea.mutation_rate=0.1", "layers.2.episodes=9", "learner=q"])
    );
    // A later setting of the same path wins, and --episodes comes before every setting.
    let later = run(&["run", "lotz-8", "--episodes", "4", "--set", "layers.0.episodes=6", "--format", "json"]);
    let budgets: Vec<u64> =
        later["layers"].as_array().unwrap().iter().map(|l| l["episodes"].as_u64().unwrap()).collect();
    assert_eq!(budgets, [6, 4, 4]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_batch_records_its_settings_and_resume_holds_to_them() {
    let d = dir("batch");
    let out = d.join("b.jsonl");
    let out = out.to_str().unwrap();
    let args = |set: &'static str, extra: &[&'static str]| -> Vec<String> {
        let mut a: Vec<String> = ["batch", "lotz-8", "--runs", "3", "--episodes", "5", "--out", out, "--set", set]
            .map(String::from)
            .to_vec();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let call = |a: Vec<String>| cll(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let (code, _, stderr) = call(args("ea.mutation_rate=0.5", &["--shard", "1/2"]));
    assert_eq!(code, 0, "{stderr}");
    let (_, single, _) =
        cll(&["run", "lotz-8", "--episodes", "5", "--set", "ea.mutation_rate=0.5", "--format", "json"]);
    let single: Value = serde_json::from_str(&single).unwrap();
    let text = std::fs::read_to_string(out).unwrap();
    let record: Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    let p = &record["provenance"];
    assert_eq!(p["overrides"]["set"], serde_json::json!(["ea.mutation_rate=0.5"]));
    assert_eq!(p["scenario_hash"], single["scenario_hash"]);
    assert_eq!(record["scenario_hash"], single["scenario_hash"]);
    // Resuming with another value is another batch.
    let (code, _, stderr) = call(args("ea.mutation_rate=0.25", &["--resume"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("written by another batch"), "{stderr}");
    let (code, _, stderr) = call(args("ea.mutation_rate=0.5", &["--resume"]));
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read_to_string(out).unwrap().lines().count(), 3);
    // A run of it opens again as the batch ran it (`cll tui --from`).
    let (scenario, record) =
        cll_lab::experiment::record::reopen(std::path::Path::new(out), cll_lab::experiment::record::Pick::Run(2))
            .unwrap();
    assert_eq!(scenario.ea.mutation_rate, 0.5);
    assert_eq!(scenario.hash(), record.provenance.run.scenario_hash);
    assert!(record.rerun_command().ends_with("--episodes 5 --set ea.mutation_rate=0.5"), "{}", record.rerun_command());
    // explain takes settings too, checked the same way.
    let (code, _, stderr) = cll(&["explain", "lotz-8", "--episodes", "5", "--set", "layers.9.episodes=1"]);
    assert_eq!(code, 2, "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_lessons_run_takes_settings_as_the_command_line_does() {
    let request: cll_lab::scenario::Request =
        serde_json::from_str(r#"{"scenario": "lotz-8", "set": ["ltm_probability=0.5", "layers[0].episodes=3"]}"#)
            .unwrap();
    let scenario = request.open().unwrap();
    assert_eq!((scenario.ltm_probability, scenario.layers[0].episodes), (0.5, 3));
    assert_eq!(scenario.overrides().set.len(), 2);
    let bad: Result<cll_lab::scenario::Request, _> = serde_json::from_str(r#"{"scenario": "lotz-8", "set": ["ltm"]}"#);
    assert!(bad.unwrap_err().to_string().contains("expected PATH=VALUE"));
    let out_of_range: cll_lab::scenario::Request =
        serde_json::from_str(r#"{"scenario": "lotz-8", "set": ["ltm_probability=2"]}"#).unwrap();
    let error = out_of_range.open().unwrap_err().to_string();
    assert!(error.contains("ltm_probability: must be a probability between 0 and 1, got 2"), "{error}");
}
