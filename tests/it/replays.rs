#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Replay scripts in `tests/replays/` as snapshot tests (one snapshot per `snapshot` line), the
//! lessons' headless frames, and `cll replay` / `cll walkthrough` on the command line.

use std::path::{Path, PathBuf};
use std::process::Command;

use cll_lab::replay;

const REPLAYS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/replays");

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_omit_expression(true);
    s.set_prepend_module_to_snapshot(false);
    s
}

fn scripts() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(REPLAYS)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "replay"))
        .collect();
    paths.sort();
    paths
}

fn session(path: &Path) -> replay::Kept {
    let script = replay::load(path).unwrap();
    replay::session_of(&script, path, script.size).unwrap()
}

fn frames(path: &Path) -> Vec<replay::NamedFrame> {
    session(path).frames
}

#[test]
fn every_replay_script_matches_its_snapshots_and_replays_identically() {
    let paths = scripts();
    assert!(paths.len() >= 6, "{paths:?}");
    for path in paths {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let first = session(&path);
        assert!(!first.frames.is_empty(), "{stem}: no snapshot line");
        assert_eq!(first, session(&path), "{stem}: a second replay differs");
        settings().bind(|| {
            for frame in &first.frames {
                insta::assert_snapshot!(format!("replay_{stem}_{}", frame.name), frame.plain);
            }
            for (name, json) in &first.states {
                insta::assert_snapshot!(format!("replay_{stem}_{name}_json"), json);
            }
        });
    }
}

fn frame(script: &str, name: &str) -> String {
    frames(&Path::new(REPLAYS).join(script)).into_iter().find(|f| f.name == name).unwrap().plain
}

#[test]
fn the_replays_show_what_they_are_named_after() {
    // Stepping back and forth lands on the very same frame.
    assert_eq!(frame("stepping-back.replay", "forward"), frame("stepping-back.replay", "forward-again"));
    assert_eq!(frame("stepping-back.replay", "forward"), frame("stepping-back.replay", "jumped-to-the-same-moment"));
    // A pair taken from long-term memory in the final layer: origin L, mutated this episode.
    assert!(frame("cll-reintroduction.replay", "pair-from-long-term-memory").contains("* L bit 2"));
    // LO*TZ: all ones, then all zeros, then four of each.
    assert!(frame("lotz-example.replay", "after-leading-ones").contains("policy  11111111"));
    assert!(frame("lotz-example.replay", "after-trailing-zeros").contains("policy  00000000"));
    assert!(frame("lotz-example.replay", "after-lotz").contains("policy  11110000"));
    // Q-learning's refuel score: learned in layer 1, 0 after the take-off layer.
    assert!(frame("uav-refuel-collapse-q.replay", "after-refuel-layer").contains("•refuel 1.000"));
    assert!(frame("uav-refuel-collapse-q.replay", "after-take-off-layer").contains("•refuel 0.000"));
    assert!(frame("side-by-side.replay", "both-in-the-final-layer").contains('≠'));
    // Back to episode 5000 of the paper's 30,000 after the first layer, and forward again.
    assert!(frame("jump-anywhere.replay", "back-at-5000").contains("after ep 4999 of 30000"));
    assert_eq!(frame("jump-anywhere.replay", "after-layer-1"), frame("jump-anywhere.replay", "forward-at-10000"));
}

#[test]
fn the_walkthroughs_write_a_frame_per_narration_step() {
    for name in ["lotz", "lotz-ll-cll", "uav-refuel"] {
        let lesson = cll_lab::lesson::load(name).unwrap();
        let names = replay::lesson::frame_names(&lesson);
        let frames = replay::lesson::lesson_frames(lesson, (100, 32)).unwrap();
        let made: Vec<&str> = frames.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(made, names, "{name}");
        settings().bind(|| {
            for frame in &frames {
                assert!(frame.plain.contains("Narration"), "{name} {}", frame.name);
                insta::assert_snapshot!(format!("walkthrough_{name}_{}", frame.name), frame.plain);
            }
        });
    }
}

fn cll(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    (out.status.code().unwrap(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-replays-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap())
        })
        .collect();
    out.sort();
    out
}

#[test]
fn cll_replay_writes_byte_identical_files_and_a_valid_cast() {
    let dir = temp_dir("identical");
    let script = format!("{REPLAYS}/stepping-back.replay");
    let mut runs = Vec::new();
    for run in ["a", "b"] {
        let out = dir.join(run);
        let cast = dir.join(format!("{run}.cast"));
        let (code, _, stderr) =
            cll(&["replay", &script, "--out", out.to_str().unwrap(), "--ansi", "--cast", cast.to_str().unwrap()]);
        assert_eq!(code, 0, "{stderr}");
        runs.push((files(&out), std::fs::read_to_string(&cast).unwrap()));
    }
    assert_eq!(runs[0], runs[1]);
    let (written, cast) = &runs[0];
    let names: Vec<&str> = written.iter().map(|(n, _)| n.as_str()).collect();
    assert!(names.contains(&"forward.txt") && names.contains(&"forward.ansi"), "{names:?}");
    let mut lines = cast.lines();
    let header: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    assert_eq!(header["version"], 2);
    assert_eq!((header["width"].as_u64(), header["height"].as_u64()), (Some(80), Some(24)));
    let mut last = -1.0;
    for line in lines {
        let event: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(event[1], "o", "{line}");
        let t = event[0].as_f64().unwrap();
        assert!(t > last, "times must increase");
        last = t;
    }
    // --size overrides the script's size.
    let (code, stdout, _) = cll(&["replay", &script, "--size", "100x30"]);
    assert_eq!(code, 0);
    assert!(stdout.lines().nth(1).unwrap().chars().count() == 100, "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn assert_one_error(code: i32, stderr: &str, starts: &str) {
    assert_eq!(code, 2, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with(starts), "{stderr}");
}

#[test]
fn a_malformed_script_is_one_clear_error() {
    let dir = temp_dir("bad-script");
    let path = dir.join("bad.replay");
    std::fs::write(&path, "scenario lotz-8\nstep 2\n  fly 3\n").unwrap();
    let (code, _, stderr) = cll(&["replay", path.to_str().unwrap()]);
    assert_one_error(code, &stderr, &format!("error: {}: line 3, column 3: unknown action \"fly\"", path.display()));
    // A jump the run cannot make stops the script at its line.
    std::fs::write(&path, "scenario lotz-8\nstep\njump 5000\nsnapshot never\n").unwrap();
    let (code, _, stderr) = cll(&["replay", path.to_str().unwrap()]);
    assert_one_error(
        code,
        &stderr,
        &format!(
            "error: {}: line 3, column 1: jump 5000: episode 5000 is past the run's budget (3000 episodes)",
            path.display()
        ),
    );
    std::fs::write(&path, "scenario nosuch\nstep\n").unwrap();
    let (code, _, stderr) = cll(&["replay", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("nosuch") && !stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_malformed_lesson_is_one_clear_error() {
    let dir = temp_dir("bad-lesson");
    let path = dir.join("lesson.json");
    std::fs::write(
        &path,
        r#"{"name": "x", "title": "t", "run": {"scenario": "lotz-8"}, "steps": [{"when": {"layer_end": 9}, "say": "a"}]}"#,
    )
    .unwrap();
    let (code, _, stderr) = cll(&["walkthrough", path.to_str().unwrap(), "--headless", "--out", dir.to_str().unwrap()]);
    assert_one_error(code, &stderr, &format!("error: {}: steps[0].when: layer 9 does not exist", path.display()));
    std::fs::write(&path, r#"{"name": "x", "title": "t", "run": {"scenario": "lotz-8"}, "steps": [], "colour": 1}"#)
        .unwrap();
    let (code, _, stderr) = cll(&["walkthrough", path.to_str().unwrap(), "--headless", "--out", dir.to_str().unwrap()]);
    assert_one_error(code, &stderr, &format!("error: {}: ", path.display()));
    assert!(stderr.contains("colour"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cll_walkthrough_headless_writes_every_step() {
    let dir = temp_dir("walkthrough");
    let (code, _, stderr) = cll(&["walkthrough", "lotz", "--headless", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let names: Vec<String> = files(&dir).into_iter().map(|(n, _)| n).collect();
    let frames = replay::lesson::frame_names(&cll_lab::lesson::load("lotz").unwrap());
    assert_eq!(names.len(), frames.len(), "{names:?}");
    assert_eq!(names[0], "01-now.txt");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Writes `body` as a script in `dir` and runs `cll replay` on it.
fn replay_text(dir: &Path, body: &str) -> (PathBuf, i32, String, String) {
    let path = dir.join("s.replay");
    std::fs::write(&path, body).unwrap();
    let (code, stdout, stderr) = cll(&["replay", path.to_str().unwrap()]);
    (path, code, stdout, stderr)
}

#[test]
fn every_strict_rule_is_an_error_at_its_line() {
    let dir = temp_dir("strict");
    let cases = [
        (
            "scenario lotz-8\nsnapshot a\nstep\nsnapshot a\n",
            "line 4, column 10: snapshot name \"a\" is taken already at line 2",
        ),
        (
            "scenario lotz-8\nsnapshot a\nsnapshot-json a\n",
            "line 3, column 15: snapshot name \"a\" is taken already at line 2",
        ),
        ("scenario lotz-8\nstep\nquit\nstep\n", "line 4, column 1: nothing runs after `quit` (line 3)"),
        (
            "scenario lotz-8\nscenario lotz-20\n",
            "line 2, column 1: a second `scenario` line; the script's scenario is named at line 1",
        ),
        ("scenario lotz-8\nsize 10x5\n", "line 2, column 6: size must be WxH from 60x18 to 1000x1000, got \"10x5\""),
        ("scenario lotz-8\nsize 59x18\n", "line 2, column 6: size must be WxH from 60x18"),
        (
            "scenario lotz-8\nsnapshot first\nstep\njump 3001\nsnapshot never\n",
            "line 4, column 1: jump 3001: episode 3001 is past the run's budget (3000 episodes)",
        ),
        ("# header\nscenario nope\nstep\n", "line 2, column 10: unknown scenario \"nope\": no built-in of that name"),
        (
            "scenario lotz-8\nexpect refuel == 1\n",
            "line 2, column 8: unknown subtask \"refuel\"; allowed: lo, tz, lotz",
        ),
        (
            "scenario lotz-8\nmemory cll\nexpect ll.lo == 1\n",
            "line 3, column 8: no ll run on screen; the script shows cll",
        ),
        (
            "scenario lotz-8\nmemory cll\nexpect lo == ll.lo\n",
            "line 3, column 8: no ll run on screen; the script shows cll",
        ),
        (
            "scenario lotz-8\nexpect seeds:1-3.lo == q.lo\n",
            "line 2, column 8: `ea.`, `q.` and `seeds:` name runs a replay does not show",
        ),
        ("scenario lotz-8\nexpect lo = 1\n", "line 2, column 11: unknown comparison \"=\""),
        ("scenario lotz-8\nexpect lo ==\n", "line 2, column 1: `expect` takes three words"),
        (
            "scenario lotz-8\nexpect action:0:9 == 1\n",
            "line 2, column 8: state 9 does not exist; the run has states 0 to 7",
        ),
    ];
    for (body, message) in cases {
        let (path, code, stdout, stderr) = replay_text(&dir, body);
        assert_one_error(code, &stderr, &format!("error: {}: {message}", path.display()));
        // Refused before anything runs: no frame was written.
        assert!(stdout.is_empty(), "{body}: {stdout}");
    }
    // The command line's --size holds to the same minimum.
    let (code, _, stderr) = cll(&["replay", &format!("{REPLAYS}/lotz-example.replay"), "--size", "20x5"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("expected WxH from 60x18 to 1000x1000, got \"20x5\""), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_expect_stops_the_replay_with_its_line_and_the_measured_value() {
    let dir = temp_dir("expect");
    let body = "scenario lotz-8\nseed 1\nmemory ll\nfinish-layer\nsnapshot-json before\nexpect lo == 8\nexpect tz > 0\nsnapshot never\n";
    let (path, code, stdout, stderr) = replay_text(&dir, body);
    assert_eq!(code, 1, "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        format!("error: {}: line 7, column 8: expected tz > 0, got 0 (after episode 54, time step 0)", path.display())
    );
    assert!(stdout.starts_with("── before.json ──\n{"), "{stdout}");
    assert!(!stdout.contains("never"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn snapshot_json_follows_its_schema_and_goes_to_a_file_with_out() {
    let dir = temp_dir("state");
    let out = dir.join("frames");
    let (code, _, stderr) = cll(&["replay", &format!("{REPLAYS}/claims.replay"), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let names: Vec<String> = files(&out).into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["after-leading-ones.json", "after-lotz-state.json", "after-lotz.txt"]);
    let text = std::fs::read_to_string(out.join("after-leading-ones.json")).unwrap();
    let state: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(state["schema"], "cll-lab/replay-state/1");
    assert_eq!(state["name"], "after-leading-ones");
    assert_eq!((state["scenario"].as_str(), state["seed"].as_u64()), (Some("lotz-8"), Some(1)));
    assert_eq!(state["moment"]["layer"], 2);
    let runs = state["runs"].as_array().unwrap();
    assert_eq!(runs.iter().map(|r| r["memory"].as_str().unwrap()).collect::<Vec<_>>(), ["ll", "cll"]);
    for run in runs {
        assert_eq!(run["scores"]["lo"], 8.0);
        let pairs = run["working_memory"][0]["pairs"].as_array().unwrap();
        assert_eq!(pairs.len(), 8);
        assert!(pairs.iter().all(|p| p["action"] == 1 && p["action_name"] == "1"), "{pairs:?}");
        assert_eq!(run["layer_ends"][0]["scores"]["lo"], 8.0);
    }
    // The same claims the script makes, read from the data.
    assert_eq!(runs[0]["long_term_memory"][0]["entries"].as_array().unwrap().len(), 0);
    assert_eq!(runs[1]["long_term_memory"][0]["entries"].as_array().unwrap().len(), 8);
    // Nothing is replaced unless asked.
    let (code, _, stderr) = cll(&["replay", &format!("{REPLAYS}/claims.replay"), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn replay_and_walkthrough_headless_both_write_to_the_output_stream_without_out() {
    let (code, stdout, stderr) = cll(&["replay", &format!("{REPLAYS}/lotz-example.replay")]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("── after-leading-ones ──\n"), "{stdout}");
    let (code, stdout, stderr) = cll(&["walkthrough", "lotz", "--headless"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("── 01-now ──\n"), "{stdout}");
    let frames = replay::lesson::frame_names(&cll_lab::lesson::load("lotz").unwrap()).len();
    assert_eq!(stdout.lines().filter(|l| l.starts_with("── ")).count(), frames);
    let (code, _, stderr) = cll(&["walkthrough", "lotz", "--headless", "--size", "59x18"]);
    assert_eq!(code, 2, "{stderr}");
}

/// Whether every field of `part` is in `whole`, every list's items matching items of `whole`'s.
fn contained(part: &serde_json::Value, whole: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (part, whole) {
        (Value::Object(p), Value::Object(w)) => p.iter().all(|(k, v)| w.get(k).is_some_and(|x| contained(v, x))),
        (Value::Array(p), Value::Array(w)) => p.iter().all(|v| w.iter().any(|x| contained(v, x))),
        _ => part == whole,
    }
}

#[test]
fn the_documented_state_is_an_excerpt_of_the_real_one() {
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/lessons.md")).unwrap();
    let section = docs.split("### `snapshot-json`").nth(1).unwrap();
    let example = section.split("```json\n").nth(1).unwrap().split("```").next().unwrap();
    let example: serde_json::Value = serde_json::from_str(example).unwrap();
    let kept = session(&Path::new(REPLAYS).join("claims.replay"));
    let (_, json) = kept.states.iter().find(|(n, _)| n == "after-lotz-state").unwrap();
    let real: serde_json::Value = serde_json::from_str(json).unwrap();
    assert!(contained(&example, &real), "docs/lessons.md's example is not in the state:\n{json}");
    // Every field of the schema is shown.
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&example), keys(&real));
    assert_eq!(keys(&example["runs"][0]), keys(&real["runs"][1]));
}

#[test]
fn an_expect_compares_the_runs_on_screen() {
    let dir = temp_dir("compare");
    let script = dir.join("c.replay");
    std::fs::write(
        &script,
        "scenario lotz-8\nseed 1\nmemory both\nsize 100x32\nfinish-layer 3\nexpect cll.end:3:lotz == ll.end:3:lotz\nexpect ll.episode > cll.episode\nexpect cll.episode > ll.episode\n",
    )
    .unwrap();
    let (code, _, stderr) = cll(&["replay", script.to_str().unwrap()]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.trim_end().ends_with(
            "line 8, column 8: expected cll.episode > ll.episode, got 222 vs 260 (after episode 260, time step 0)"
        ),
        "{stderr}"
    );
}
