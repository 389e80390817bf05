#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Replay scripts in `tests/replays/` as snapshot tests (one snapshot per `snapshot` line), the
//! walkthrough's headless frames, and `cll replay` / `cll walkthrough` on the command line.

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

fn frames(path: &Path) -> Vec<replay::NamedFrame> {
    let script = replay::load(path).unwrap();
    replay::frames_of(&script, path, script.size).unwrap()
}

#[test]
fn every_replay_script_matches_its_snapshots_and_replays_identically() {
    let paths = scripts();
    assert!(paths.len() >= 6, "{paths:?}");
    for path in paths {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let first = frames(&path);
        assert!(!first.is_empty(), "{stem}: no snapshot line");
        assert_eq!(first, frames(&path), "{stem}: a second replay differs");
        settings().bind(|| {
            for frame in &first {
                insta::assert_snapshot!(format!("replay_{stem}_{}", frame.name), frame.plain);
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
    assert!(frame("jump-anywhere.replay", "back-at-5000").contains("ep 5000/30000"));
    assert_eq!(frame("jump-anywhere.replay", "after-layer-1"), frame("jump-anywhere.replay", "forward-at-10000"));
}

#[test]
fn the_walkthroughs_write_a_frame_per_narration_step() {
    for name in ["lotz", "uav-refuel"] {
        let lesson = cll_lab::lesson::load(name).unwrap();
        let steps = lesson.steps.len();
        let frames = replay::walkthrough_frames(lesson, (100, 32)).unwrap();
        assert_eq!(frames.len(), steps, "{name}");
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
    assert_eq!(names.len(), cll_lab::lesson::load("lotz").unwrap().steps.len(), "{names:?}");
    assert_eq!(names[0], "01-now.txt");
    std::fs::remove_dir_all(&dir).unwrap();
}
