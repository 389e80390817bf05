#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Hostile input and faults, one case of each class: every test runs the command line in a
//! temporary folder and asserts the file system after it as well as the exit code and the
//! message. Nothing is lost, nothing raw reaches a terminal, nothing is read or allocated
//! without bound.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::support::original_configs;

struct Ran {
    code: i32,
    stdout: String,
    stderr: String,
}

fn cll_in(dir: &Path, args: &[&str]) -> Ran {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(dir).args(args).output().unwrap();
    Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cll-hostile-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn refused(ran: &Ran, message: &str) {
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(ran.stderr.contains(message), "expected {message:?} in:\n{}", ran.stderr);
}

const TABLE: &str = "g,refuel,takeoff,survey\n0,0,0,0\n1,0.8,0,0\n2,0.3,0.7,0.1\n";
const NOTES: &str = "notes of a colleague\nwithout a final newline";

fn scenario_json(name: &str) -> serde_json::Value {
    let text = cll_in(Path::new("."), &["scenarios", name]).stdout;
    serde_json::from_str(&text).unwrap()
}

/// Outputs are never put in place of what they should not replace: a device stays a device, an
/// existing file or an input is refused without `--force`, a planted link is not followed.
#[test]
fn outputs_replace_nothing_they_should_not() {
    let d = dir("outputs");
    std::fs::write(d.join("in.csv"), TABLE).unwrap();
    // A device is written in place, never replaced by a regular file.
    let ran = cll_in(&d, &["check", "forgetting", "in.csv", "--series", "/dev/null"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    // The input as output: refused, the input intact, even with --force.
    for force in [false, true] {
        let mut args = vec!["check", "forgetting", "in.csv", "--series", "in.csv"];
        if force {
            args.push("--force");
        }
        refused(&cll_in(&d, &args), "is also an input of this command");
        assert_eq!(std::fs::read_to_string(d.join("in.csv")).unwrap(), TABLE);
    }
    // An existing file: refused, kept; --force replaces it.
    std::fs::write(d.join("series.csv"), "mine").unwrap();
    refused(&cll_in(&d, &["check", "forgetting", "in.csv", "--series", "series.csv"]), "already exists; --force");
    assert_eq!(std::fs::read_to_string(d.join("series.csv")).unwrap(), "mine");
    assert_eq!(cll_in(&d, &["check", "forgetting", "in.csv", "--series", "series.csv", "--force"]).code, 0);
    assert!(std::fs::read_to_string(d.join("series.csv")).unwrap().starts_with("g,PD"));
    // A link planted where an output goes is not followed: its target is left alone.
    std::fs::write(d.join("precious.txt"), "keep").unwrap();
    std::os::unix::fs::symlink(d.join("precious.txt"), d.join("out.csv")).unwrap();
    std::os::unix::fs::symlink(d.join("precious.txt"), d.join("out.csv.partial")).unwrap();
    refused(&cll_in(&d, &["check", "forgetting", "in.csv", "--series", "out.csv"]), "is a symbolic link");
    assert_eq!(std::fs::read_to_string(d.join("precious.txt")).unwrap(), "keep");
    // Replay frames and casts: a second run into the same place is refused, the first kept.
    let script = d.join("s.replay");
    std::fs::write(&script, "scenario lotz-8\nsize 80x24\nsnapshot start\nfinish-episode\nsnapshot two\n").unwrap();
    let first = cll_in(&d, &["replay", "s.replay", "--out", "frames", "--cast", "c.cast"]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    let kept = std::fs::read(d.join("c.cast")).unwrap();
    let frames: Vec<_> = std::fs::read_dir(d.join("frames")).unwrap().collect();
    assert!(frames.len() >= 2);
    refused(&cll_in(&d, &["replay", "s.replay", "--out", "frames"]), "already exists; --force");
    refused(&cll_in(&d, &["replay", "s.replay", "--cast", "c.cast"]), "already exists; --force");
    assert_eq!(std::fs::read(d.join("c.cast")).unwrap(), kept);
    // Not even --force puts an output on an input: the script, the scenario it names, a lesson.
    let script_text = std::fs::read_to_string(&script).unwrap();
    refused(&cll_in(&d, &["replay", "s.replay", "--cast", "s.replay", "--force"]), "is also an input");
    assert_eq!(std::fs::read_to_string(&script).unwrap(), script_text);
    let lotz = cll_in(&d, &["scenarios", "lotz-8"]).stdout;
    std::fs::write(d.join("mine.json"), &lotz).unwrap();
    std::fs::write(d.join("m.replay"), "scenario mine.json\nsize 80x24\nsnapshot a\n").unwrap();
    refused(&cll_in(&d, &["replay", "m.replay", "--cast", "mine.json", "--force"]), "is also an input");
    assert_eq!(std::fs::read_to_string(d.join("mine.json")).unwrap(), lotz);
    std::fs::create_dir(d.join("w")).unwrap();
    let lesson = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/lessons/lotz.json")).unwrap();
    std::fs::write(d.join("w/01-now.txt"), &lesson).unwrap();
    refused(&cll_in(&d, &["walkthrough", "w/01-now.txt", "--headless", "--out", "w", "--force"]), "is also an input");
    assert_eq!(std::fs::read_to_string(d.join("w/01-now.txt")).unwrap(), lesson);
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--resume` completes only a file that is this batch's: any other text, a file holding a run
/// twice, or another batch's records are refused with exit 2 and left byte for byte.
#[test]
fn resume_touches_only_this_batchs_file() {
    let d = dir("resume");
    std::fs::write(d.join("notes.txt"), NOTES).unwrap();
    refused(
        &cll_in(&d, &["batch", "lotz-8", "--runs", "2", "--resume", "--out", "notes.txt"]),
        "notes.txt: line 1: not a cll-batch/1 record",
    );
    assert_eq!(std::fs::read_to_string(d.join("notes.txt")).unwrap(), NOTES);
    // A lone line that starts like JSON but is no record is not taken for a torn one.
    std::fs::write(d.join("brace.txt"), "{\"a\": 1, \"b\"").unwrap();
    refused(&cll_in(&d, &["batch", "lotz-8", "--runs", "2", "--resume", "--out", "brace.txt"]), "line 1");
    assert_eq!(std::fs::read_to_string(d.join("brace.txt")).unwrap(), "{\"a\": 1, \"b\"");
    assert_eq!(cll_in(&d, &["batch", "lotz-8", "--runs", "3", "--out", "b.jsonl"]).code, 0);
    let batch = std::fs::read_to_string(d.join("b.jsonl")).unwrap();
    std::fs::write(d.join("twice.jsonl"), batch.repeat(2)).unwrap();
    refused(
        &cll_in(&d, &["batch", "lotz-8", "--runs", "3", "--resume", "--out", "twice.jsonl"]),
        "line 4: run 0 is there twice",
    );
    assert_eq!(std::fs::read_to_string(d.join("twice.jsonl")).unwrap(), batch.repeat(2));
    refused(
        &cll_in(&d, &["batch", "lotz-8", "--runs", "3", "--seed", "9", "--resume", "--out", "b.jsonl"]),
        "written by another batch",
    );
    assert_eq!(std::fs::read_to_string(d.join("b.jsonl")).unwrap(), batch);
    // A folder as --out is named as such; a trailing blank line is whole and kept.
    std::fs::create_dir(d.join("folder")).unwrap();
    refused(&cll_in(&d, &["batch", "lotz-8", "--runs", "2", "--out", "folder"]), "folder: is a folder");
    std::fs::write(d.join("blank.jsonl"), format!("{batch}\n")).unwrap();
    let ran = cll_in(&d, &["batch", "lotz-8", "--runs", "3", "--resume", "--out", "blank.jsonl"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stderr.contains("0 runs written, 3 kept"), "{}", ran.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Two batches onto one file at once: the second is refused while the first writes, and the
/// file ends with exactly one batch's records.
#[test]
fn a_batch_file_is_written_by_one_batch_at_a_time() {
    let d = dir("lock");
    // Held by another process's lock (here, this test's), the file is refused and left as it is.
    let held = std::fs::OpenOptions::new().create(true).append(true).open(d.join("held.jsonl")).unwrap();
    held.try_lock().unwrap();
    for resume in [false, true] {
        let mut args = vec!["batch", "lotz-8", "--runs", "2", "--out", "held.jsonl"];
        if resume {
            args.push("--resume");
        }
        refused(&cll_in(&d, &args), "another batch is writing this file");
        assert_eq!(std::fs::metadata(d.join("held.jsonl")).unwrap().len(), 0);
    }
    drop(held);
    let args = ["batch", "lotz-20", "--runs", "40", "--jobs", "1", "--out", "same.jsonl"];
    let first =
        Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(&d).args(args).stderr(Stdio::null()).spawn().unwrap();
    let mut first = first;
    // Wait until the first batch holds the file (it creates it before any run).
    while !d.join("same.jsonl").exists() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let second = cll_in(&d, &["batch", "lotz-20", "--runs", "40", "--resume", "--out", "same.jsonl"]);
    let status = first.wait().unwrap();
    assert!(status.success());
    // The first may have finished before the second looked: then there was nothing to do.
    if second.code == 2 {
        assert!(second.stderr.contains("another batch is writing this file"), "{}", second.stderr);
    } else {
        assert!(second.stderr.contains("0 runs written, 40 kept"), "{}", second.stderr);
    }
    assert_eq!(std::fs::read_to_string(d.join("same.jsonl")).unwrap().lines().count(), 40);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Batch files read strictly: the same runs twice are refused with both lines (or dropped with
/// `--dedupe`), a last record without its newline counts, a record claiming a huge curve is
/// refused before anything is allocated.
#[test]
fn batch_records_are_read_strictly_and_without_unbounded_allocation() {
    let d = dir("records");
    assert_eq!(cll_in(&d, &["batch", "lotz-8", "--runs", "3", "--out", "f.jsonl"]).code, 0);
    refused(&cll_in(&d, &["report", "f.jsonl", "f.jsonl"]), "f.jsonl:1 and f.jsonl:1 hold the same run 0");
    let deduped = cll_in(&d, &["report", "f.jsonl", "f.jsonl", "--dedupe"]);
    assert_eq!(deduped.code, 0, "{}", deduped.stderr);
    assert!(deduped.stdout.contains("3 runs"), "{}", deduped.stdout);
    // Runs that halted at different episodes have no run-averaged curve: said, not silent.
    let curves = cll_in(&d, &["report", "f.jsonl", "--curves", "curves"]);
    assert_eq!(curves.code, 0, "{}", curves.stderr);
    assert!(
        curves.stderr.contains("no curves written: its runs ran different numbers of episodes"),
        "{}",
        curves.stderr
    );
    let text = std::fs::read_to_string(d.join("f.jsonl")).unwrap();
    std::fs::write(d.join("open.jsonl"), text.trim_end()).unwrap();
    let open = cll_in(&d, &["report", "open.jsonl"]);
    assert_eq!(open.code, 0, "{}", open.stderr);
    assert!(open.stdout.contains("3 runs"), "{}", open.stdout);
    let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    for (name, edit) in [("episodes", serde_json::json!(1e15)), ("episodes", serde_json::json!(u64::MAX))] {
        let mut record = first.clone();
        record["curve"][name] = edit;
        std::fs::write(d.join("huge.jsonl"), format!("{record}\n")).unwrap();
        refused(&cll_in(&d, &["report", "huge.jsonl"]), "huge.jsonl: line 1");
    }
    // A run-length count of 2^32 − 1 in a short line: its counts do not add up, refused.
    let mut record = first.clone();
    let rle = base64::Engine::encode(&base64::engine::general_purpose::STANDARD, [1, 0, 0xFF, 0xFF, 0xFF, 0xFF]);
    record["curve"]["series"][0]["data"] = serde_json::json!(rle);
    record["curve"]["series"][0]["rle"] = serde_json::json!(true);
    std::fs::write(d.join("rle.jsonl"), format!("{record}\n")).unwrap();
    let ran = cll_in(&d, &["report", "rle.jsonl"]);
    assert_ne!(ran.code, 101, "{}", ran.stderr);
    assert!(!ran.stderr.contains("memory allocation"), "{}", ran.stderr);
    // A record naming only its schema names the field it lacks.
    std::fs::write(d.join("bare.jsonl"), "{\"record\":\"cll-batch/1\"}\n").unwrap();
    let bare = cll_in(&d, &["report", "bare.jsonl"]);
    refused(&bare, "bare.jsonl: line 1");
    assert!(bare.stderr.contains("missing field"), "{}", bare.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Control characters in a user's strings never reach the terminal raw.
#[test]
fn escapes_in_names_are_not_printed_raw() {
    let d = dir("escapes");
    let mut s = scenario_json("lotz-8");
    s["layers"][0]["name"] = serde_json::json!("\u{1b}[2J\u{1b}]0;pwned\u{7}");
    std::fs::write(d.join("esc.json"), s.to_string()).unwrap();
    let run = cll_in(&d, &["run", "esc.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(!run.stdout.contains('\u{1b}') && !run.stdout.contains('\u{7}'), "{:?}", run.stdout);
    // A file name is a user's string too.
    let named = "e\u{1b}[2J.json";
    std::fs::write(d.join(named), s.to_string()).unwrap();
    assert_eq!(cll_in(&d, &["batch", named, "--runs", "2", "--out", "e.jsonl"]).code, 0);
    let report = cll_in(&d, &["report", "e.jsonl"]);
    assert_eq!(report.code, 0, "{}", report.stderr);
    assert!(!report.stdout.contains('\u{1b}'), "{:?}", report.stdout);
    // A CSV into a file or a pipe stays exact (it reaches a terminal cleaned).
    let csv = cll_in(&d, &["report", "e.jsonl", "--format", "csv"]);
    assert!(csv.stdout.contains("\u{1b}[2J"), "{:?}", csv.stdout);
    // A word of megabytes is clipped in the error that echoes it.
    let mut long = scenario_json("lotz-8");
    long["learner"] = serde_json::json!("x".repeat(3 << 20));
    std::fs::write(d.join("long.json"), long.to_string()).unwrap();
    let ran = cll_in(&d, &["run", "long.json"]);
    refused(&ran, "long.json: learner");
    assert!(ran.stderr.len() < 10_000, "{} bytes of error", ran.stderr.len());
    std::fs::remove_dir_all(&d).unwrap();
}

/// Files that never end, or end wrong: each refused at once with exit 2, named.
#[test]
fn endless_and_malformed_files_are_refused_with_their_place() {
    let d = dir("files");
    for (args, message) in [
        (vec!["run", "/dev/zero"], "more than the 4 MB a scenario may have"),
        (vec!["walkthrough", "/dev/zero", "--headless"], "more than the 4 MB a lesson may have"),
        (vec!["replay", "/dev/zero"], "more than the 4 MB a replay script may have"),
        (vec!["scenarios", "import", "/dev/zero"], "more than the 4 MB a config may have"),
        (vec!["report", "/dev/zero"], "line 1: is longer than the 16 MB a record may have"),
        (vec!["check", "forgetting", "/dev/zero"], "/dev/zero"),
        (vec!["report", "missing.jsonl"], "missing.jsonl: file: cannot be read"),
        (vec!["report", "/proc/self/mem"], "/proc/self/mem: line 1: cannot be read"),
        (vec!["run", "/proc/self/mem"], "/proc/self/mem: file: cannot be read"),
        (vec!["check", "reference", "--configs", "/nonexistent"], "/nonexistent: --configs: is not a folder"),
        (vec!["bach"], "did you mean `cll batch`?"),
    ] {
        refused(&cll_in(&d, &args), message);
    }
    std::fs::write(d.join("latin1.jsonl"), b"\xff\xfe{}\n").unwrap();
    refused(&cll_in(&d, &["report", "latin1.jsonl"]), "latin1.jsonl: line 1, column 1: is not UTF-8 text");
    // A byte-order mark is not an error; `"domain": null` and `!!!grounded` are, by name.
    let lotz = scenario_json("lotz-8");
    std::fs::write(d.join("bom.json"), format!("\u{feff}{lotz}")).unwrap();
    assert_eq!(cll_in(&d, &["run", "bom.json"]).code, 0);
    let mut null = lotz.clone();
    null["domain"] = serde_json::Value::Null;
    std::fs::write(d.join("null.json"), null.to_string()).unwrap();
    refused(&cll_in(&d, &["run", "null.json"]), "null.json: domain: must be an object naming one domain");
    let mut uav = scenario_json("uav-quick");
    uav["learner"] = serde_json::json!("ea");
    uav["initial_policy"] = serde_json::json!([{ "when": ["!!!grounded"], "action": "refuel" }]);
    std::fs::write(d.join("bang.json"), uav.to_string()).unwrap();
    refused(&cll_in(&d, &["run", "bang.json"]), "initial_policy[0].when[0]: unknown feature \"!!!grounded\"");
    let mut halt = lotz.clone();
    halt["layers"][0]["halt_at"] = serde_json::json!(99);
    std::fs::write(d.join("halt.json"), halt.to_string()).unwrap();
    refused(&cll_in(&d, &["run", "halt.json"]), "layers[0].halt_at: is 99, above the best score lo allows (8)");
    // A bare scenario takes the lab's options (and then needs a terminal).
    refused(&cll_in(&d, &["lotz-8", "--seed", "3"]), "the lab needs a terminal");
    std::fs::remove_dir_all(&d).unwrap();
}

/// The authors' XML read strictly: a comment inside a value, an element given twice and a cut
/// off file are errors with their place.
#[test]
fn xml_configs_are_read_strictly() {
    let d = dir("xml");
    let original = original_configs::config_xml("EA_4UAV_LL");
    let first_fuel = original.find("<fuel>20</fuel>").unwrap();
    let edit = |with: &str| format!("{}{with}{}", &original[..first_fuel], &original[first_fuel + 15..]);
    for (name, text, message) in [
        ("comment.xml", edit("<fuel>2<!-- c -->0</fuel>"), "fuel: holds a comment or an element inside its value"),
        ("twice.xml", edit("<fuel>20</fuel><fuel>30</fuel>"), "fuel: appears more than once"),
        ("cut.xml", original[..5000].to_string(), "malformed XML: the file ends before its elements are closed"),
    ] {
        std::fs::write(d.join(name), &text).unwrap();
        let ran = cll_in(&d, &["scenarios", "import", name]);
        refused(&ran, message);
        assert!(ran.stdout.is_empty());
    }
    let cut = cll_in(&d, &["scenarios", "import", "cut.xml"]);
    assert!(!cut.stderr.contains("line 1, column 1"), "{}", cut.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

/// What a run may cost is checked before it starts, with the option that raises the limit.
#[test]
fn runs_over_the_limits_are_refused_before_they_start() {
    let d = dir("limits");
    refused(
        &cll_in(&d, &["run", "lotz-8", "--episodes", "1000000000"]),
        "over the limit of 1024 MB (--max-curve-mb raises it)",
    );
    let mut big = scenario_json("uav-quick");
    big["domain"]["uav"]["width"] = serde_json::json!(1000);
    big["domain"]["uav"]["height"] = serde_json::json!(1000);
    let depots: Vec<_> = (0..20_000).map(|i| serde_json::json!({ "x": i % 1000, "y": i / 1000 })).collect();
    big["domain"]["uav"]["depots"] = serde_json::json!(depots);
    std::fs::write(d.join("big.json"), big.to_string()).unwrap();
    refused(&cll_in(&d, &["run", "big.json"]), "1000000 cells times 20000 depots");
    refused(&cll_in(&d, &["run", "big.json", "--max-setup", "10"]), "(--max-setup raises it)");
    refused(&cll_in(&d, &["run", "uav-quick", "--max-agent-steps", "1000"]), "(--max-agent-steps raises it)");
    std::fs::remove_dir_all(&d).unwrap();
}

/// A failed write ends the command with a message and exit 1, never a panic; an unwritable
/// stderr does not stop a batch.
#[test]
fn output_failures_are_errors_not_panics() {
    let d = dir("full");
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(&d)
        .args(["batch", "lotz-8", "--runs", "5", "--out", "f.jsonl"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(d.join("f.jsonl")).unwrap().lines().count(), 5);
    let onto = cll_in(&d, &["batch", "lotz-20", "--runs", "50", "--out", "/dev/full"]);
    assert_eq!(onto.code, 1, "{}", onto.stderr);
    assert!(onto.stderr.contains("/dev/full: No space left on device"), "{}", onto.stderr);
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(["run", "lotz-8"]).stdout(full).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("No space left on device"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A command ended by a signal while it writes a file leaves no temporary file behind, and no
/// output half written: the recording never appears.
#[test]
fn a_signal_during_a_write_leaves_nothing_half_written() {
    let d = dir("signal");
    let mut script = String::from("scenario uav-quick\nsize 80x24\n");
    for i in 0..20_000 {
        script += &format!("step\nsnapshot s{i}\n");
    }
    std::fs::write(d.join("long.replay"), script).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(&d)
        .args(["replay", "long.replay", "--cast", "long.cast"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partials = || {
        std::fs::read_dir(&d)
            .unwrap()
            .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".partial"))
            .count()
    };
    let started = std::time::Instant::now();
    while partials() == 0 {
        assert!(started.elapsed() < std::time::Duration::from_secs(20), "no temporary file appeared");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().unwrap().success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(143));
    assert_eq!(partials(), 0, "a temporary file was left behind");
    assert!(!d.join("long.cast").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

/// A hang-up ignored when the command began (`nohup`, `trap '' HUP`) stays ignored: the command
/// goes on and finishes its output, while a TERM still ends it and cleans up.
#[test]
fn a_signal_ignored_at_start_stays_ignored() {
    let d = dir("nohup");
    let mut script = String::from("scenario uav-quick\nsize 80x24\n");
    for i in 0..3_000 {
        script += &format!("step\nsnapshot s{i}\n");
    }
    std::fs::write(d.join("long.replay"), script).unwrap();
    let ignoring = |args: &[&str]| {
        Command::new("sh")
            .current_dir(&d)
            .arg("-c")
            .arg("trap '' HUP; exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_cll"))
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    };
    let started_writing = || {
        let started = std::time::Instant::now();
        while !std::fs::read_dir(&d).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".partial")) {
            assert!(started.elapsed() < std::time::Duration::from_secs(20), "no temporary file appeared");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    };
    let mut child = ignoring(&["replay", "long.replay", "--cast", "kept.cast"]);
    started_writing();
    assert!(Command::new("kill").args(["-HUP", &child.id().to_string()]).status().unwrap().success());
    assert_eq!(child.wait().unwrap().code(), Some(0), "a hang-up ended a command that ignores it");
    // Every one of the 3000 frames is in the cast (a header line, then a line a frame).
    let cast = std::fs::read_to_string(d.join("kept.cast")).unwrap();
    assert!(cast.lines().count() > 3000, "{} lines", cast.lines().count());
    // The other signals are still handled.
    let mut child = ignoring(&["replay", "long.replay", "--cast", "ended.cast"]);
    started_writing();
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    assert_eq!(child.wait().unwrap().code(), Some(143));
    assert!(!d.join("ended.cast").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

/// `cll` with its stdout closed (`>&-`), as a shell closes it.
fn cll_closed_stdout(dir: &Path, args: &[&str], stderr_too: bool) -> Ran {
    let close = if stderr_too { ">&- 2>&-" } else { ">&-" };
    let out = Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg(format!("exec \"$0\" \"$@\" {close}"))
        .arg(env!("CARGO_BIN_EXE_cll"))
        .args(args)
        .output()
        .unwrap();
    Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// `cll` in `dir` with its address space capped at `kb` kilobytes: a command that allocates
/// without bound aborts instead of passing.
fn cll_capped(dir: &Path, kb: u64, args: &[&str]) -> Ran {
    let mut words = vec!["-c", "ulimit -v \"$0\" && exec \"$@\""];
    let cap = kb.to_string();
    words.push(&cap);
    words.push(env!("CARGO_BIN_EXE_cll"));
    words.extend(args);
    // One malloc arena: glibc reserves 64 MB of address space for each further arena a thread
    // (the signal watcher, say) gets under contention, which would make the cap a race.
    let out = Command::new("sh").current_dir(dir).env("MALLOC_ARENA_MAX", "1").args(&words).output().unwrap();
    Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// `cll` with its stdout redirected into `file` (`> file`); returns the run and what the file
/// holds after it.
fn cll_into(dir: &Path, args: &[&str], file: &str) -> (Ran, String) {
    let into = std::fs::File::create(dir.join(file)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(dir).args(args).stdout(into).output().unwrap();
    let ran = Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::new(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    (ran, std::fs::read_to_string(dir.join(file)).unwrap())
}

/// The names in a folder, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// `cll` in `dir`, killed if it still runs after `secs` seconds (a failure: a lesson that should
/// be refused at once must not run for half an hour instead).
fn cll_within(dir: &Path, secs: u64, args: &[&str]) -> Ran {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > std::time::Duration::from_secs(secs) {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("cll {args:?} still ran after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The inputs the output tests read, in `d`: a batch file `f.jsonl`, a table `in.csv` and a
/// replay script `s.replay`.
fn with_inputs(d: &Path) {
    assert_eq!(cll_in(d, &["batch", "lotz-8", "--runs", "2", "--out", "f.jsonl"]).code, 0);
    std::fs::write(d.join("in.csv"), TABLE).unwrap();
    std::fs::write(d.join("s.replay"), "scenario lotz-8\nsize 80x24\nsnapshot start\n").unwrap();
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// A folder of outputs where a file, a device or a FIFO stands, a file output whose folder is
/// missing or is a file: a usage error (exit 2) naming the path and what it should be, before
/// anything is written.
#[test]
fn outputs_go_only_into_folders() {
    let d = dir("folders");
    with_inputs(&d);
    std::fs::write(d.join("victim.txt"), "keep").unwrap();
    mkfifo(&d.join("fifo"));
    let before = listing(&d);
    let a_folder = "not a folder; name a folder for the outputs (one that is missing is made)";
    let grid = ["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "1"];
    for (args, message) in [
        (&[&grid[..], &["--out", "victim.txt"]].concat()[..], format!("victim.txt: is a file, {a_folder}")),
        (&[&grid[..], &["--out", "/dev/null", "--slurm"]].concat()[..], format!("/dev/null: is a device, {a_folder}")),
        (&[&grid[..], &["--out", "fifo"]].concat()[..], format!("fifo: is a FIFO, {a_folder}")),
        (&["report", "f.jsonl", "--figures", "victim.txt"][..], format!("victim.txt: is a file, {a_folder}")),
        (&["report", "f.jsonl", "--figures", "/dev/null"], format!("/dev/null: is a device, {a_folder}")),
        (&["report", "f.jsonl", "--curves", "victim.txt"], format!("victim.txt: is a file, {a_folder}")),
        (
            &["report", "f.jsonl", "--figures", "victim.txt/figures"],
            "victim.txt: is a file, not a folder; the folder victim.txt/figures cannot be made in it".into(),
        ),
        (&["walkthrough", "--headless", "--out", "victim.txt"], format!("victim.txt: is a file, {a_folder}")),
        (&["replay", "s.replay", "--out", "fifo"], format!("fifo: is a FIFO, {a_folder}")),
        (&["replay", "s.replay", "--out", "/dev/null"], format!("/dev/null: is a device, {a_folder}")),
        // A file output: its folder must exist, and be a folder.
        (
            &["batch", "lotz-8", "--runs", "1", "--out", "nope/x.jsonl"],
            "nope: no such folder; make it first, or write nope/x.jsonl into a folder that exists".into(),
        ),
        (
            &["batch", "lotz-8", "--runs", "1", "--out", "victim.txt/x.jsonl"],
            "victim.txt: is a file, not a folder; victim.txt/x.jsonl cannot be written in it".into(),
        ),
        (&["check", "forgetting", "in.csv", "--series", "nope/s.csv"], "nope: no such folder".into()),
        (&["check", "forgetting", "in.csv", "--series", "fifo/s.csv"], "fifo: is a FIFO, not a folder".into()),
        (&["check", "forgetting", "in.csv", "--series", "s.csv/"], "s.csv/: ends in `/`, which names a folder".into()),
        (&["walkthrough", "--handout", "nope/h.md"], "nope: no such folder".into()),
        (&["replay", "s.replay", "--cast", "victim.txt/c.cast"], "victim.txt: is a file, not a folder".into()),
        // The recording's folder is checked before the frames' folder is made.
        (&["replay", "s.replay", "--out", "frames", "--cast", "nope/c.cast"], "nope: no such folder".into()),
        (&["batch", "lotz-8", "--runs", "1", "--out", "/"], "/: is a folder; --out names the batch file".into()),
        (&["check", "forgetting", "in.csv", "--series", "."], ".: is a directory; name a file".into()),
    ] {
        let ran = cll_in(&d, args);
        assert_eq!(ran.code, 2, "{args:?}: {}", ran.stderr);
        assert_eq!(ran.stderr.lines().count(), 1, "{args:?}: {}", ran.stderr);
        assert!(ran.stderr.starts_with(&format!("error: {message}")), "{args:?}: {}", ran.stderr);
        assert_eq!(listing(&d), before, "{args:?} left something");
    }
    assert_eq!(std::fs::read_to_string(d.join("victim.txt")).unwrap(), "keep");
    std::fs::remove_dir_all(&d).unwrap();
}

/// An empty path names nothing: every option and argument that takes a path refuses it, and
/// nothing is written into the current folder.
#[test]
fn empty_paths_are_refused_everywhere() {
    let d = dir("empty");
    with_inputs(&d);
    let before = listing(&d);
    for args in [
        &["batch", "lotz-8", "--runs", "1", "--out", ""][..],
        &["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "1", "--out", ""],
        &["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "1", "--out", "", "--slurm"],
        &["sweep", ""],
        &["report", "f.jsonl", "--figures", ""],
        &["report", "f.jsonl", "--curves", ""],
        &["report", ""],
        &["replay", "s.replay", "--out", ""],
        &["replay", "s.replay", "--cast", ""],
        &["replay", ""],
        &["walkthrough", "--headless", "--out", ""],
        &["walkthrough", "--handout", ""],
        &["walkthrough", ""],
        &["check", "forgetting", "in.csv", "--series", ""],
        &["check", "forgetting", ""],
        &["check", "reference", "--configs", ""],
        &["run", ""],
        &["explain", ""],
        &["tui", "--from", "", "--run", "0"],
        &[""],
    ] {
        let ran = cll_in(&d, args);
        assert_eq!(ran.code, 2, "{args:?}: {}", ran.stderr);
        assert!(ran.stderr.contains("an empty path names no file or folder"), "{args:?}: {}", ran.stderr);
        assert_eq!(listing(&d), before, "{args:?} wrote something");
    }
    // The library refuses one too, whoever calls it.
    let usage = |r: cll_lab::Result<()>| matches!(r, Err(cll_lab::Error::Usage(m)) if m.contains("an empty path"));
    assert!(usage(cll_lab::fsio::write_file(Path::new(""), b"x", cll_lab::fsio::Replace::Yes)));
    assert!(usage(cll_lab::fsio::make_dir(Path::new(""))));
    assert!(usage(cll_lab::fsio::open_to_append(Path::new("")).map(|_| ())));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Output that cannot reach stdout is a failed write, exit 1 with a message, whether stdout is
/// closed (`>&-`) or full; a command that prints nothing still succeeds, and its files hold no
/// stray line. A reader that stops reading stdout ends a command quietly; one that stops reading
/// a FIFO given as an output file is a failed write.
#[test]
fn output_that_cannot_reach_stdout_is_a_failure() {
    let d = dir("stdout");
    with_inputs(&d);
    let grid = ["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "1", "--out", "sw"];
    assert_eq!(cll_in(&d, &grid).code, 0);
    let printing: [&[&str]; 15] = [
        &["man"],
        &["completions", "bash"],
        &["scenarios"],
        &["scenarios", "lotz-8"],
        &["run", "lotz-8"],
        &["report", "f.jsonl"],
        &["explain", "lotz-8"],
        &["replay", "s.replay"],
        &["walkthrough", "--headless"],
        &["check", "forgetting", "in.csv"],
        &["check", "forgetting", "in.csv", "--series", "/dev/stdout"],
        &["sweep", "sw", "--table"],
        &["sweep", "sw", "--slurm"],
        &["--help"],
        &["--version"],
    ];
    for args in printing {
        let ran = cll_closed_stdout(&d, args, false);
        assert_eq!(ran.code, 1, "{args:?}: {}", ran.stderr);
        assert!(ran.stderr.contains("stdout is closed; nothing can be written to it"), "{args:?}: {}", ran.stderr);
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(&d).args(args).stdout(full).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?} onto /dev/full");
        assert!(String::from_utf8_lossy(&out.stderr).contains("No space left on device"), "{args:?}");
    }
    // A batch prints nothing: with stdout and stderr closed it completes, and no progress line
    // lands in its file (which would otherwise take a closed descriptor's number).
    let ran = cll_closed_stdout(&d, &["batch", "lotz-8", "--runs", "3", "--out", "closed.jsonl"], true);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let records = std::fs::read_to_string(d.join("closed.jsonl")).unwrap();
    assert_eq!(records.lines().count(), 3);
    for line in records.lines() {
        let record: serde_json::Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
        assert_eq!(record["record"], "cll-batch/1");
    }
    // The reader of stdout goes away: quiet, 0.
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(&d)
        .arg("man")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    // The reader of a FIFO the batch writes goes away: a failed write, 1.
    mkfifo(&d.join("fifo"));
    let fifo = d.join("fifo");
    let reader = std::thread::spawn(move || {
        use std::io::Read;
        let mut first = [0u8; 10];
        std::fs::File::open(fifo).unwrap().read_exact(&mut first).unwrap();
    });
    let ran = cll_in(&d, &["batch", "lotz-20", "--runs", "400", "--jobs", "1", "--out", "fifo"]);
    reader.join().unwrap();
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(ran.stderr.contains("error: fifo: Broken pipe"), "{}", ran.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A path naming one of the command's own descriptors is written to that descriptor in place,
/// whatever stdout is (a file here): what the command writes there and what it prints follow
/// each other, and `/dev/stdout` stays a link, even with `--force`.
#[test]
fn descriptors_of_the_command_are_written_in_place() {
    let d = dir("descriptors");
    std::fs::write(d.join("in.csv"), TABLE).unwrap();
    for name in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
        for force in [false, true] {
            let mut args = vec!["check", "forgetting", "in.csv", "--series", name];
            if force {
                args.push("--force");
            }
            let (ran, text) = cll_into(&d, &args, "out.txt");
            assert_eq!(ran.code, 0, "{args:?}: {}", ran.stderr);
            assert!(text.starts_with("g,PD,DFM_Even"), "{args:?}: {text}");
            let summary = text.find("in.csv: 3 layers").unwrap_or_else(|| panic!("{args:?}: {text}"));
            assert_eq!(text[..summary].lines().count(), 4, "{args:?}: the series, then the summary: {text}");
        }
    }
    assert!(std::fs::symlink_metadata("/dev/stdout").unwrap().file_type().is_symlink());
    assert_eq!(listing(&d), ["in.csv", "out.txt"]);
    // A batch's records and a replay's recording.
    let (ran, text) = cll_into(&d, &["batch", "lotz-8", "--runs", "2", "--out", "/dev/stdout"], "b.jsonl");
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert_eq!(text.lines().count(), 2, "{text}");
    assert!(cll_in(&d, &["report", "b.jsonl"]).stdout.contains("2 runs"));
    std::fs::write(d.join("s.replay"), "scenario lotz-8\nsize 80x24\nsnapshot start\n").unwrap();
    let (ran, text) = cll_into(&d, &["replay", "s.replay", "--cast", "/dev/stdout"], "c.txt");
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let summary = text.find("wrote a recording of 2 frames into /dev/stdout").unwrap_or_else(|| panic!("{text}"));
    assert!(
        text[..summary].contains("\"version\":2") && !text.contains("── start ──"),
        "the recording, then the summary: {text}"
    );
    // A descriptor the command does not have open is named as such.
    let ran = cll_in(&d, &["check", "forgetting", "in.csv", "--series", "/dev/fd/9"]);
    refused(&ran, "/dev/fd/9: names descriptor 9 of this command, which is not open");
    std::fs::remove_dir_all(&d).unwrap();
}

/// What a lesson may cost is checked when it is loaded, before any of its runs starts: its own
/// run, each step's, and every run its claims read over seeds (each counted once). The message
/// names the lesson file, the run or claim that goes over, the limit and the option that raises
/// it, and nothing is written.
#[test]
fn lessons_over_their_cost_are_refused_before_they_run() {
    let d = dir("lesson-cost");
    let write = |name: &str, run: &str, steps: serde_json::Value| {
        let lesson = serde_json::json!({ "name": "l", "title": "t", "run": { "scenario": run }, "steps": steps });
        std::fs::write(d.join(name), lesson.to_string()).unwrap();
    };
    let claims = |claims: &[String]| serde_json::json!([{ "when": "now", "say": "a", "expect": claims }]);
    write("paper.json", "uav-paper", claims(&["seeds:1-100.end:1:refuel >= 0".into()]));
    let paper = "paper.json: steps[0].expect[0]: the lesson's runs may simulate up to 96960000000 agent decisions \
                 with this claim's new runs (100 runs of builtin:uav-paper up to 960000000 each), over the limit of \
                 10000000000 for a lesson (--max-lesson-steps raises it)";
    for how in [&["--check"][..], &["--handout", "h.md"], &["--headless", "--out", "frames"], &["--headless"]] {
        let ran = cll_within(&d, 60, &[&["walkthrough", "paper.json"][..], how].concat());
        refused(&ran, paper);
        assert!(ran.stdout.is_empty(), "{how:?}: {}", ran.stdout);
        assert_eq!(listing(&d), ["paper.json"], "{how:?}: nothing written");
    }
    // The lesson's own run counts, and so does a step's: the first to go over is named.
    refused(
        &cll_in(&d, &["walkthrough", "paper.json", "--check", "--max-lesson-steps", "1000"]),
        "paper.json: run: the lesson's runs may simulate up to 960000000 agent decisions with its run \
         (builtin:uav-paper), over the limit of 1000 for a lesson (--max-lesson-steps raises it)",
    );
    let steps = serde_json::json!([
        { "when": "now", "say": "a" },
        { "when": "now", "open": { "scenario": "uav-quick" }, "say": "b" }
    ]);
    write("open.json", "lotz-8", steps);
    refused(
        &cll_in(&d, &["walkthrough", "open.json", "--check", "--max-lesson-steps", "1000000"]),
        "open.json: steps[1].open: the lesson's runs may simulate up to 5856000 agent decisions with this run \
         (builtin:uav-quick), over the limit of 1000000 for a lesson",
    );
    // Seeds already read cost nothing again: the second claim adds 50 runs, not 100.
    write("lotz.json", "lotz-8", claims(&["seeds:1-50.lo >= 0".into(), "seeds:1-100.end:1:lo >= 0".into()]));
    refused(
        &cll_in(&d, &["walkthrough", "lotz.json", "--check", "--max-lesson-steps", "5000000"]),
        "lotz.json: steps[0].expect[1]: the lesson's runs may simulate up to 9696000 agent decisions with this \
         claim's new runs (50 runs of builtin:lotz-8 up to 96000 each), over the limit of 5000000",
    );
    let ran = cll_in(&d, &["walkthrough", "lotz.json", "--check"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stdout.ends_with("2 claims, all hold\n"), "{}", ran.stdout);
    // More runs than a lesson may read, however cheap: refused by their number, none run.
    let many: Vec<String> = (0..1001).map(|k| format!("seeds:{}-{}.lo >= 0", k * 100 + 1, k * 100 + 100)).collect();
    write("many.json", "lotz-8", claims(&many));
    refused(
        &cll_within(&d, 60, &["walkthrough", "many.json", "--check"]),
        "many.json: steps[0].expect[1000]: the lesson's claims would read 100100 runs or more (each seed of \
         seeds:FROM-TO is one), over the 100000 a lesson may read",
    );
    assert_eq!(listing(&d), ["lotz.json", "many.json", "open.json", "paper.json"]);
    std::fs::remove_dir_all(&d).unwrap();
}

/// `cll check forgetting` holds the table's numbers and nothing in proportion besides: an 8 MB
/// column of zeros (4 million rows) is checked, and its series written, in a 120 MB address
/// space (it took some 200 MB with the series held); a table wider than a schedule is refused
/// at its header, before its names are copied.
#[test]
fn check_forgetting_holds_only_the_tables_numbers() {
    let d = dir("table-memory");
    let rows = 4 << 20;
    std::fs::write(d.join("zeros.csv"), format!("a\n{}", "0\n".repeat(rows))).unwrap();
    let ran = cll_capped(&d, 120_000, &["check", "forgetting", "zeros.csv", "--series", "series.csv"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stdout.starts_with(&format!("zeros.csv: 1 layers (a), {rows} rows\n")), "{}", ran.stdout);
    let series = std::fs::read_to_string(d.join("series.csv")).unwrap();
    assert_eq!(series.lines().count(), 1 + rows);
    assert!(series.starts_with("episode,PD,DFM_Even,MFM_Even,DFM_50,MFM_50\n1,0,0,0,0,0\n"), "{}", &series[..100]);
    let wide = format!("g{}\n0{}\n", ",l".repeat(65), ",0".repeat(65));
    std::fs::write(d.join("wide.csv"), wide).unwrap();
    refused(
        &cll_in(&d, &["check", "forgetting", "wide.csv", "--series", "wide-series.csv"]),
        "wide.csv: line 1: 65 layer columns; a table has one per layer, at most 64 (as a schedule)",
    );
    // Two million columns: refused at the header, before the names are copied.
    std::fs::write(d.join("wider.csv"), format!("g{}\n0\n", ",l".repeat(2_000_000))).unwrap();
    refused(
        &cll_capped(&d, 60_000, &["check", "forgetting", "wider.csv"]),
        "wider.csv: line 1: 2000000 layer columns; a table has one per layer, at most 64",
    );
    assert_eq!(listing(&d), ["series.csv", "wide.csv", "wider.csv", "zeros.csv"]);
    std::fs::remove_dir_all(&d).unwrap();
}
