#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `cll sweep`: a point's file is the batch of that point, shards and threads change nothing,
//! `--resume` completes a sweep, and the Slurm script runs the manifest's sweep.

use std::path::{Path, PathBuf};
use std::process::Command;

fn cll(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.code().unwrap_or(-1), text(out.stdout), text(out.stderr))
}

fn ok(args: &[&str]) -> String {
    let (code, stdout, stderr) = cll(args);
    assert_eq!(code, 0, "cll {}: {stderr}", args.join(" "));
    stdout
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cll-sweep-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The small test sweep (2 × 2 points of lotz-8, 3 runs, 6 episodes a layer) into `out`.
fn sweep_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "sweep",
        "lotz-8",
        "--grid",
        "ltm_probability=0,0.5",
        "--grid",
        "memory=ll,cll",
        "--runs",
        "3",
        "--episodes",
        "6",
        "--set",
        "ea.mutation_rate=0.3",
        "--out",
        out,
    ];
    args.extend(extra);
    args
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).map(|t| t.lines().map(String::from).collect()).unwrap_or_default()
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn every_point_is_its_own_batch_whatever_the_shards_and_threads() {
    let d = dir("points");
    let whole = d.join("whole");
    let (code, _, stderr) = cll(&sweep_args(whole.to_str().unwrap(), &["--jobs", "2"]));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("points 1–4 forked at the final layer's start"), "{stderr}");
    let m = manifest(&whole);
    assert_eq!(m["schema"], "cll-sweep/1");
    let points = m["points"].as_array().unwrap();
    let sets: Vec<String> = points.iter().map(|p| p["set"].to_string()).collect();
    assert_eq!(
        sets,
        [
            r#"["ltm_probability=0","memory=ll"]"#,
            r#"["ltm_probability=0","memory=cll"]"#,
            r#"["ltm_probability=0.5","memory=ll"]"#,
            r#"["ltm_probability=0.5","memory=cll"]"#
        ]
    );
    // Every point's file is byte for byte the batch of that point, though the four points,
    // equal but for memory and T, were forked from one run of the first two layers.
    for (k, set) in points.iter().enumerate() {
        let alone = d.join(format!("alone-{k}.jsonl"));
        let mut args = vec!["batch", "lotz-8", "--runs", "3", "--episodes", "6", "--set", "ea.mutation_rate=0.3"];
        let settings: Vec<String> =
            set["set"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
        for setting in &settings {
            args.extend(["--set", setting.as_str()]);
        }
        args.extend(["--out", alone.to_str().unwrap()]);
        ok(&args);
        let point = whole.join(format!("point-{}.jsonl", k + 1));
        assert_eq!(lines(&point), lines(&alone), "point {}", k + 1);
    }
    // Three shards as separate processes at once, into one folder, on one thread each.
    let shards = d.join("shards");
    let shards_s = shards.to_str().unwrap();
    std::thread::scope(|s| {
        let runs: Vec<_> = ["1/3", "2/3", "3/3"]
            .map(|shard| s.spawn(move || cll(&sweep_args(shards_s, &["--shard", shard, "--jobs", "1"]))))
            .into_iter()
            .collect();
        for r in runs {
            let (code, _, stderr) = r.join().unwrap();
            assert_eq!(code, 0, "{stderr}");
        }
    });
    assert_eq!(manifest(&shards), m);
    for k in 1..=4 {
        let reference = lines(&whole.join(format!("point-{k}.jsonl")));
        assert_eq!(reference.len(), 3);
        // Lines are written in run order already.
        let runs: Vec<u64> = reference
            .iter()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["run"].as_u64().unwrap())
            .collect();
        assert_eq!(runs, [0, 1, 2]);
        let mut union: Vec<String> =
            (1..=3).flat_map(|i| lines(&shards.join(format!("point-{k}.shard-{i}-of-3.jsonl")))).collect();
        union.sort();
        let mut sorted = reference.clone();
        sorted.sort();
        assert_eq!(union, sorted, "point {k}");
    }
    // The table reads a point's shard files as its file.
    let table = |d: &Path| ok(&["sweep", d.to_str().unwrap(), "--table", "--format", "json"]);
    assert_eq!(table(&whole), table(&shards));
    let t: serde_json::Value = serde_json::from_str(&table(&whole)).unwrap();
    let rows = t["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r["runs"] == 3 && r["final_subtask"] == "lotz"));
    // CLL that never draws from long-term memory (T = 0) is LL, run by run.
    assert_eq!(rows[1]["ltm_draws_mean"], 0.0);
    assert_eq!(rows[0]["final_mean"], rows[1]["final_mean"]);
    let (lo, hi) = (rows[3]["final_ci_95"][0].as_f64().unwrap(), rows[3]["final_ci_95"][1].as_f64().unwrap());
    let mean = rows[3]["final_mean"].as_f64().unwrap();
    assert!(lo <= mean && mean <= hi, "{lo} {mean} {hi}");
    let md = ok(&["sweep", whole.to_str().unwrap(), "--table"]);
    assert!(md.contains("| lo at end | tz at end | lotz at end | ACC | BWT | FWT | forgetting |"), "columns: {md}");
    assert!(md.contains("| point-4 | ltm_probability=0.5 memory=cll | 3/3 |"), "{md}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn resume_completes_a_sweep_and_another_sweep_is_refused() {
    let d = dir("resume");
    let (whole, cut) = (d.join("whole"), d.join("cut"));
    ok(&sweep_args(whole.to_str().unwrap(), &[]));
    ok(&sweep_args(cut.to_str().unwrap(), &[]));
    // A sweep stopped part-way: one point with a run and a torn line, another with none.
    let first = lines(&cut.join("point-2.jsonl"));
    std::fs::write(cut.join("point-2.jsonl"), format!("{}\n{}", first[0], &first[1][..100])).unwrap();
    std::fs::remove_file(cut.join("point-3.jsonl")).unwrap();
    let (code, _, stderr) = cll(&sweep_args(cut.to_str().unwrap(), &[]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    // The folder alone names the sweep.
    let (_, _, stderr) = cll(&["sweep", cut.to_str().unwrap(), "--resume"]);
    assert!(stderr.contains("4 points; 5 runs written, 7 kept"), "{stderr}");
    for k in 1..=4 {
        let name = format!("point-{k}.jsonl");
        assert_eq!(std::fs::read(whole.join(&name)).unwrap(), std::fs::read(cut.join(&name)).unwrap(), "{name}");
    }
    // Another grid, runs or option into the same folder is another sweep.
    let (code, _, stderr) = cll(&sweep_args(cut.to_str().unwrap(), &["--seed", "9", "--resume"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("manifest.json: belongs to another sweep"), "{stderr}");
    let (code, _, stderr) = cll(&["sweep", cut.to_str().unwrap(), "--grid", "ltm_probability=1"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is a sweep folder"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_grids_are_refused_naming_the_field() {
    let d = dir("bad");
    let out = d.join("s");
    let out = out.to_str().unwrap();
    let (code, _, stderr) = cll(&["sweep", "lotz-8", "--grid", "ltm_probability=0,2", "--runs", "2", "--out", out]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("with --set ltm_probability=2: ltm_probability: must be a probability between 0 and 1, got 2"),
        "{stderr}"
    );
    let (code, _, stderr) = cll(&["sweep", "lotz-8", "--grid", "ltm_probability=0,1", "--out", out]);
    assert_eq!(code, 2);
    assert!(stderr.contains("needs --runs"), "{stderr}");
    let (code, _, stderr) = cll(&["sweep", "lotz-8", "--grid", "ltm_probability=0,,1", "--runs", "2", "--out", out]);
    assert_eq!(code, 2);
    assert!(stderr.contains("value 2 is empty"), "{stderr}");
    let (code, _, stderr) = cll(&[
        "sweep",
        "lotz-8",
        "--grid",
        "ltm_probability=0.5,1",
        "--point",
        "ltm_probability=0.50",
        "--runs",
        "2",
        "--out",
        out,
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("point 3 (ltm_probability=0.50) is the same scenario as point 1 (ltm_probability=0.5)"),
        "{stderr}"
    );
    let (code, _, stderr) = cll(&["sweep", "lotz-8", "--point", "memory=ll,memory=cll", "--runs", "2", "--out", out]);
    assert_eq!(code, 2);
    assert!(stderr.contains("memory: is given twice"), "{stderr}");
    assert!(!Path::new(out).exists(), "nothing is written for a refused sweep");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn points_beside_the_grid_are_crossed_with_the_axes_they_do_not_set_and_fork_with_the_rest() {
    let d = dir("beside");
    let out = d.join("s");
    let args = [
        "sweep",
        "lotz-8",
        "--memory",
        "cll",
        "--grid",
        "learner=ea,q",
        "--grid",
        "ltm_probability=0,1",
        "--point",
        "memory=ll,ltm_probability=0.75",
        "--runs",
        "2",
        "--episodes",
        "8",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, _, stderr) = cll(&args);
    assert_eq!(code, 0, "{stderr}");
    let m = manifest(&out);
    let sets: Vec<String> = m["points"].as_array().unwrap().iter().map(|p| p["set"].to_string()).collect();
    assert_eq!(
        sets[4..],
        [r#"["learner=ea","memory=ll","ltm_probability=0.75"]"#, r#"["learner=q","memory=ll","ltm_probability=0.75"]"#]
    );
    assert_eq!(m["beside"].to_string(), r#"[["memory=ll","ltm_probability=0.75"]]"#);
    // Each learner's two CLL points and its LL reference are one run until the final layer.
    assert!(stderr.contains("points 1, 2, 5 and 3, 4, 6 forked at the final layer's start"), "{stderr}");
    // The reference's file is its own batch's (the same overrides, in the same order).
    let alone = d.join("ll-q.jsonl");
    let batch = [
        "batch",
        "lotz-8",
        "--memory",
        "cll",
        "--set",
        "learner=q",
        "--set",
        "memory=ll",
        "--set",
        "ltm_probability=0.75",
        "--runs",
        "2",
        "--episodes",
        "8",
        "--out",
        alone.to_str().unwrap(),
    ];
    ok(&batch);
    assert_eq!(lines(&alone).len(), 2);
    assert_eq!(lines(&out.join("point-6.jsonl")), lines(&alone));
    // The folder is the sweep: it runs as its manifest says and takes no grid of its own.
    let (code, _, stderr) = cll(&["sweep", out.to_str().unwrap(), "--point", "memory=ll"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("is a sweep folder"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_slurm_script_runs_the_manifests_sweep_by_shards() {
    let d = dir("slurm");
    let out = d.join("s");
    let out = out.to_str().unwrap();
    let script = ok(&sweep_args(out, &["--slurm"]));
    assert!(script.starts_with("#!/bin/bash\n"), "{script}");
    assert!(script.contains("#SBATCH --array=1-4\n"), "{script}");
    assert!(script.contains(&format!("\ndir={out}\n")), "{script}");
    assert!(script.contains("cll sweep \"$dir\" --shard \"$SLURM_ARRAY_TASK_ID/4\" --resume"), "{script}");
    assert!(script.contains(&format!("--wrap 'cll sweep {out} --table > {out}/table.md'")), "{script}");
    assert!(Path::new(out).join("manifest.json").is_file());
    assert!(!Path::new(out).join("point-1.jsonl").exists(), "--slurm runs nothing here");
    let again = ok(&["sweep", out, "--slurm", "--array-size", "12"]);
    assert!(again.contains("#SBATCH --array=1-12\n") && again.contains("/12\" --resume"), "{again}");
    let (code, _, stderr) = cll(&["sweep", out, "--slurm", "--array-size", "13"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("between 1 and 12"), "{stderr}");
    // What one array task runs.
    ok(&["sweep", out, "--shard", "5/12", "--resume"]);
    let written: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.contains(".shard-"))
        .collect();
    assert_eq!(written, ["point-2.shard-5-of-12.jsonl"]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_one_layer_scenario_is_not_forked() {
    let d = dir("mono");
    let out = d.join("s");
    let args = [
        "sweep",
        "uav-mono",
        "--grid",
        "memory=ll,cll",
        "--runs",
        "1",
        "--episodes",
        "3",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, _, stderr) = cll(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("2 points; 2 runs written") && !stderr.contains("forked"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Runs `cll` in `dir`.
fn cll_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(dir).args(args).output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.code().unwrap_or(-1), text(out.stdout), text(out.stderr))
}

/// Every path under `dir`, relative to it, sorted.
fn tree(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, here: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(here).unwrap() {
            let path = entry.unwrap().path();
            out.push(path.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            if path.is_dir() && !path.is_symlink() {
                walk(root, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// The words sbatch reads from a `#SBATCH` line, as its `_get_argument` reads them: whitespace
/// ends a word unless quoted (even after a backslash), a backslash takes the next character as
/// it is, an unescaped `#` ends the line. Today's sbatch quotes with `'` or `"` (a `#` inside
/// them is kept); old ones with `"` only, and end the line at a `#` even inside them.
fn sbatch_words(line: &str, old: bool) -> Vec<String> {
    let chars: Vec<char> = line.chars().collect();
    let mut words = Vec::new();
    let mut at = 0;
    loop {
        while chars.get(at).is_some_and(|c| c.is_ascii_whitespace()) {
            at += 1;
        }
        let (mut word, mut quote, mut escaped, mut ended) = (String::new(), None, false, false);
        while let Some(&c) = chars.get(at) {
            if quote.is_none() && c.is_ascii_whitespace() {
                break;
            }
            at += 1;
            if escaped {
                escaped = false;
                word.push(c);
            } else if c == '\\' {
                escaped = true;
            } else if let Some(q) = quote.filter(|_| !old) {
                if c == q {
                    quote = None;
                } else {
                    word.push(c);
                }
            } else if c == '"' || (c == '\'' && !old) {
                quote = if quote.is_some() { None } else { Some(c) };
            } else if c == '#' {
                ended = true;
                break;
            } else {
                word.push(c);
            }
        }
        assert!(quote.is_none(), "sbatch refuses an unmatched quote in {line:?}");
        if !word.is_empty() {
            words.push(word);
        }
        if ended || at >= chars.len() {
            return words;
        }
    }
}

/// A stand-in for `name` on the path: it records its arguments, each ended by a NUL, in a file
/// of its own under `$STUB_LOG` (numbered in call order), then runs `then`.
fn stub(bin: &Path, name: &str, then: &str) {
    let script = format!(
        "#!/bin/sh\nn=$(ls \"$STUB_LOG\" | wc -l)\nf=\"$STUB_LOG/$(printf %03d \"$n\")-{name}\"\nfor a in \"$@\"; do printf '%s\\0' \"$a\"; done > \"$f\"\n{then}\n"
    );
    let path = bin.join(name);
    std::fs::write(&path, script).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// The calls the stubs recorded since the last look, in order: (program, its arguments).
fn calls(log: &Path) -> Vec<(String, Vec<String>)> {
    let mut names: Vec<_> = std::fs::read_dir(log).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    let out = names
        .iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_str().unwrap().split_once('-').unwrap().1.to_string();
            let bytes = std::fs::read(p).unwrap();
            let args = bytes.split(|&b| b == 0).map(|a| String::from_utf8(a.to_vec()).unwrap()).collect::<Vec<_>>();
            (name, args[..args.len() - 1].to_vec())
        })
        .collect();
    for p in names {
        std::fs::remove_file(p).unwrap();
    }
    out
}

/// Runs `bash script` (or `sh -c command`) in `dir` with the stubs first on the path.
fn shell_in(dir: &Path, program: &str, args: &[&str], task: Option<&str>) -> (i32, String, String) {
    let path = format!("{}:{}", dir.join("bin").display(), std::env::var("PATH").unwrap());
    let mut command = Command::new(program);
    command.current_dir(dir).args(args).env("PATH", path).env("STUB_LOG", dir.join("log"));
    command.env("CLL_REAL", env!("CARGO_BIN_EXE_cll")).env_remove("SLURM_ARRAY_TASK_ID");
    command.env_remove("SLURM_CPUS_PER_TASK");
    if let Some(task) = task {
        command.env("SLURM_ARRAY_TASK_ID", task).env("SLURM_CPUS_PER_TASK", "2");
    }
    let out = command.output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.code().unwrap_or(-1), text(out.stdout), text(out.stderr))
}

/// The folder names an adversary would try: each reaches sbatch and cll as itself, through the
/// script's words, its `--wrap` command, its comments and its `#SBATCH` lines, and nothing
/// else runs.
const HOSTILE_NAMES: &[&str] = &[
    "sl a b$(touch PWNED)",
    "it's",
    "say \"hi\" $(touch PWNED)",
    "back`touch PWNED`tick",
    "semi;touch PWNED",
    "50% of %A_%a %j",
    "-leading",
    "--table",
    "#hash # not a comment",
    "a&b|c>d<e(f)",
    "glob*?[x]{y,z}",
    "~tilde $HOME ${PATH}",
    "  spaces  around ",
    "!bang !! 'x'\"y\"",
    "ünïcode ✓",
    "nested/sub dir;touch PWNED",
];

#[test]
fn hostile_folder_names_reach_sbatch_and_cll_as_themselves() {
    let base = dir("slurm-hostile");
    for (n, name) in HOSTILE_NAMES.iter().enumerate() {
        let d = base.join(n.to_string());
        std::fs::create_dir_all(d.join("bin")).unwrap();
        std::fs::create_dir_all(d.join("log")).unwrap();
        stub(&d.join("bin"), "sbatch", "echo $((100 + n))");
        stub(&d.join("bin"), "cll", "exec \"$CLL_REAL\" \"$@\"");
        let out = format!("--out={name}");
        let args =
            ["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "2", "--episodes", "3", &out, "--slurm"];
        let (code, script, stderr) = cll_in(&d, &args);
        assert_eq!(code, 0, "{name:?}: {stderr}");
        std::fs::write(d.join("s.sh"), &script).unwrap();
        let (code, _, stderr) = shell_in(&d, "bash", &["-n", "s.sh"], None);
        assert_eq!(code, 0, "{name:?}: bash -n: {stderr}\n{script}");
        // The name as cll is to read it (`./` before a leading `-`), and in Slurm's file name
        // patterns (`%` doubled).
        let arg = if name.starts_with('-') { format!("./{name}") } else { name.to_string() };
        let pattern = arg.replace('%', "%%");
        for old in [false, true] {
            let outputs: Vec<Vec<String>> = script
                .lines()
                .filter_map(|l| l.strip_prefix("#SBATCH"))
                .map(|l| sbatch_words(l, old))
                .filter(|w| w[0].starts_with("--output"))
                .collect();
            assert_eq!(outputs, [vec![format!("--output={pattern}/slurm-%A_%a.log")]], "{name:?}\n{script}");
        }
        // Every comment line stays one: a line that is not a comment is one of the script's own.
        let code_lines = script.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()).count();
        assert_eq!(code_lines, 11, "{name:?}\n{script}");
        // `bash` submits the array, then the table job.
        let (code, stdout, stderr) = shell_in(&d, "bash", &["s.sh"], None);
        assert_eq!(code, 0, "{name:?}: {stderr}");
        assert_eq!(stdout, format!("submitted array 100 and table job 101 ({arg}/table.md)\n"), "{name:?}");
        let submitted = calls(&d.join("log"));
        let table_log = format!("--output={pattern}/slurm-table-%j.log");
        let wrap = match submitted.as_slice() {
            [(first, array), (second, table)] if first == "sbatch" && second == "sbatch" => {
                assert_eq!(array, &["--parsable", "s.sh"], "{name:?}");
                let fixed =
                    ["--parsable", "--dependency=afterok:100", "--job-name=cll-sweep-table", &table_log, "--wrap"];
                assert_eq!(table[..5], fixed, "{name:?}");
                assert_eq!(table.len(), 6, "{name:?}: {table:?}");
                table[5].clone()
            }
            other => panic!("{name:?}: expected two sbatch calls, got {other:?}"),
        };
        // Each array task runs its shard of the sweep.
        for task in ["1", "2"] {
            let (code, _, stderr) = shell_in(&d, "bash", &["s.sh"], Some(task));
            assert_eq!(code, 0, "{name:?}: task {task}: {stderr}");
            let shard = format!("{task}/2");
            let expected = ["sweep", arg.as_str(), "--shard", &shard, "--resume", "--jobs", "2"];
            assert_eq!(calls(&d.join("log")), [("cll".to_string(), expected.map(String::from).to_vec())], "{name:?}");
        }
        // The table job's command, as Slurm's `--wrap` runs it (with sh).
        let (code, _, stderr) = shell_in(&d, "sh", &["-c", &wrap], None);
        assert_eq!(code, 0, "{name:?}: {wrap}: {stderr}");
        let expected = ["sweep", arg.as_str(), "--table"].map(String::from).to_vec();
        assert_eq!(calls(&d.join("log")), [("cll".to_string(), expected)], "{name:?}");
        let folder = d.join(name);
        assert!(std::fs::read_to_string(folder.join("table.md")).unwrap().starts_with("| point | settings | runs"));
        // Nothing else ran: the folder holds the sweep, and beside it only what the test made.
        let mut expected: Vec<String> = ["bin", "bin/cll", "bin/sbatch", "log", "s.sh"].map(String::from).to_vec();
        let mut parts = String::new();
        for part in name.split('/') {
            parts = if parts.is_empty() { part.to_string() } else { format!("{parts}/{part}") };
            expected.push(parts.clone());
        }
        for file in [
            "manifest.json",
            "point-1.shard-1-of-2.jsonl",
            "point-1.shard-2-of-2.jsonl",
            "point-2.shard-1-of-2.jsonl",
            "point-2.shard-2-of-2.jsonl",
            "table.md",
        ] {
            expected.push(format!("{name}/{file}"));
        }
        expected.sort();
        assert_eq!(tree(&d), expected, "{name:?}");
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// A name no script can carry safely (a control character ends a comment or a `#SBATCH` line,
/// a backslash turns Slurm's file name patterns off) is refused, before anything is written.
#[test]
fn folder_names_a_script_cannot_carry_are_refused_before_anything_is_written() {
    let d = dir("slurm-refused");
    let refused = [
        ("new\nline$(touch PWNED)", "holds the character '\\n'"),
        ("car\rriage", "holds the character '\\r'"),
        ("tab\tbed", "holds the character '\\t'"),
        ("esc\u{1b}[2J", "holds the character '\\u{1b}'"),
        ("bidi\u{202e}txt", "holds the character '\\u{202e}'"),
        ("back\\slash", "holds a backslash"),
        ("my-PackJob", "packjob"),
    ];
    for (name, why) in refused {
        let out = format!("--out={name}");
        let args = ["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "2", &out, "--slurm"];
        let (code, stdout, stderr) = cll_in(&d, &args);
        assert_eq!(code, 2, "{name:?}: {stderr}");
        assert!(stderr.contains(why) && stderr.contains("--slurm needs a folder name a script can carry"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
        assert_eq!(stdout, "");
        assert_eq!(tree(&d), Vec::<String>::new(), "{name:?}: nothing is written");
    }
    // A folder that holds a sweep already: refused the same, the folder left as it was.
    let name = "new\nline";
    let (code, _, stderr) = cll_in(
        &d,
        &["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "2", "--episodes", "3", "--out", name],
    );
    assert_eq!(code, 0, "{stderr}");
    let before = tree(&d);
    let (code, stdout, stderr) = cll_in(&d, &["sweep", name, "--slurm"]);
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    assert!(stderr.contains("new?line: holds the character '\\n'"), "{stderr}");
    assert_eq!(tree(&d), before);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Runs `cll sweep` with `args` after the small test sweep's scenario and grid, in `dir`.
fn small_sweep(dir: &Path, out: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args =
        vec!["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--runs", "2", "--episodes", "3", "--out", out];
    args.extend(extra);
    cll_in(dir, &args)
}

/// A refused command writes nothing: every check is made before the first write.
#[test]
fn a_refused_sweep_leaves_nothing_behind() {
    let d = dir("refused");
    // No folder named (it would have been this one).
    let (code, _, stderr) = small_sweep(&d, "", &["--slurm"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("invalid value '' for '--out <OUT>': an empty path names no file or folder"), "{stderr}");
    assert_eq!(tree(&d), Vec::<String>::new());
    // An array larger than the sweep's points × runs.
    let (code, stdout, stderr) = small_sweep(&d, "s", &["--slurm", "--array-size", "99999"]);
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    assert!(
        stderr.contains("--array-size: must be between 1 and 4 (the sweep's points × runs), got 99999"),
        "{stderr}"
    );
    assert_eq!(tree(&d), Vec::<String>::new());
    // A point file that is a folder, a link or a FIFO, or holds records already (without
    // --resume): the sweep is refused before its manifest is written.
    std::fs::create_dir_all(d.join("s/point-2.jsonl")).unwrap();
    let (code, _, stderr) = small_sweep(&d, "s", &[]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-2.jsonl: is not a regular file"), "{stderr}");
    std::fs::remove_dir(d.join("s/point-2.jsonl")).unwrap();
    std::os::unix::fs::symlink("/etc/passwd", d.join("s/point-1.jsonl")).unwrap();
    let (code, _, stderr) = small_sweep(&d, "s", &[]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-1.jsonl: is a symbolic link"), "{stderr}");
    std::fs::remove_file(d.join("s/point-1.jsonl")).unwrap();
    let fifo = Command::new("mkfifo").arg(d.join("s/point-1.jsonl")).status().unwrap();
    assert!(fifo.success());
    let (code, _, stderr) = small_sweep(&d, "s", &["--resume"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-1.jsonl: is not a regular file"), "{stderr}");
    std::fs::remove_file(d.join("s/point-1.jsonl")).unwrap();
    // Two points on one file through a hard link, and a point file that is another file's
    // second name: refused, and neither file is touched.
    std::fs::write(d.join("outside.txt"), "keep\n").unwrap();
    std::fs::hard_link(d.join("outside.txt"), d.join("s/point-1.jsonl")).unwrap();
    std::fs::hard_link(d.join("outside.txt"), d.join("s/point-2.jsonl")).unwrap();
    for extra in [&[][..], &["--resume"]] {
        let (code, _, stderr) = small_sweep(&d, "s", extra);
        assert_eq!(code, 2, "{stderr}");
        assert!(
            stderr.contains("s/point-1.jsonl: has 3 names (a hard link); each point needs a file of its own"),
            "{stderr}"
        );
        assert_eq!(std::fs::read_to_string(d.join("outside.txt")).unwrap(), "keep\n");
        assert!(!d.join("s/manifest.json").exists());
    }
    for name in ["outside.txt", "s/point-1.jsonl", "s/point-2.jsonl"] {
        std::fs::remove_file(d.join(name)).unwrap();
    }
    std::fs::write(d.join("s/point-2.jsonl"), "mine\n").unwrap();
    let (code, _, stderr) = small_sweep(&d, "s", &[]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-2.jsonl: already holds records; --resume completes the sweep"), "{stderr}");
    assert_eq!(tree(&d), ["s", "s/point-2.jsonl"]);
    assert_eq!(std::fs::read_to_string(d.join("s/point-2.jsonl")).unwrap(), "mine\n");
    // With --resume the file is read (under its lock) and refused; the point before it, whose
    // file was missing, gets none.
    let (code, _, stderr) = small_sweep(&d, "s", &["--resume"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-2.jsonl: line 1"), "{stderr}");
    assert_eq!(tree(&d), ["s", "s/manifest.json", "s/point-2.jsonl"]);
    assert_eq!(std::fs::read_to_string(d.join("s/point-2.jsonl")).unwrap(), "mine\n");
    std::fs::remove_dir_all(&d).unwrap();
}

/// A sweep's own manifest is read back: one larger than a manifest may be is refused before it
/// is written, and one read is checked for its runs and its point files.
#[test]
fn manifests_are_bounded_and_checked_both_ways() {
    let d = dir("manifest");
    // 100 long descriptions × 60 values of T: 6000 points of about 1 KB each.
    let long: Vec<String> = (0..100).map(|k| format!("{k:03}{}", "x".repeat(1000))).collect();
    let descriptions = format!("description={}", long.join(","));
    let ts: Vec<String> = (0..60).map(|k| format!("{}", f64::from(k) / 100.0)).collect();
    let t = format!("ltm_probability={}", ts.join(","));
    let args = ["sweep", "lotz-8", "--grid", &descriptions, "--grid", &t, "--runs", "2", "--out", "big"];
    let (code, _, stderr) = cll_in(&d, &args);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("the sweep's manifest would hold 7.1 MB, more than the 4 MB a manifest may have"),
        "{stderr}"
    );
    let mut slurm = args.to_vec();
    slurm.push("--slurm");
    let (code, _, stderr) = cll_in(&d, &slurm);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(tree(&d), Vec::<String>::new());
    // A manifest's runs are held to the command line's limit; a product that would not fit in
    // 64 bits never comes to be.
    assert_eq!(small_sweep(&d, "s", &["--slurm"]).0, 0);
    let original = std::fs::read_to_string(d.join("s/manifest.json")).unwrap();
    let edit = |from: &str, to: &str| {
        assert!(original.contains(from));
        std::fs::write(d.join("s/manifest.json"), original.replacen(from, to, 1)).unwrap();
    };
    for runs in ["0", "10000001", "1000000000000", "18446744073709551615"] {
        edit("\"runs\": 2,", &format!("\"runs\": {runs},"));
        for extra in [&["--resume"][..], &["--slurm"], &["--table"], &["--shard", "1/3", "--resume"]] {
            let mut args = vec!["sweep", "s"];
            args.extend(extra);
            let (code, _, stderr) = cll_in(&d, &args);
            assert_eq!(code, 2, "runs {runs} {extra:?}: {stderr}");
            assert!(stderr.contains(&format!("runs: must be between 1 and 10000000, got {runs}")), "{stderr}");
        }
    }
    // Two points on one file (even by case alone), or a file name no folder should hold.
    let names = [
        ("point-2.jsonl", "points[1].file: names the same file as points[0].file (\"point-1.jsonl\")"),
        ("POINT-1.jsonl", "points[1].file: names the same file as points[0].file (\"point-1.jsonl\")"),
        ("point-2\u{1b}[2J.jsonl", "points[1].file: must be a plain file name"),
        ("point-2\n.jsonl", "points[1].file: must be a plain file name"),
        ("point-1.shard-1-of-2.jsonl", "points[1].file: must be a plain file name"),
        ("../point-2.jsonl", "points[1].file: must be a plain file name"),
        (".point-2.jsonl", "points[1].file: must be a plain file name"),
        ("point-2.json", "points[1].file: must be a plain file name"),
    ];
    for (name, message) in names {
        let escaped = serde_json::to_string(name).unwrap();
        edit("\"point-2.jsonl\"", if name == "point-2.jsonl" { "\"point-1.jsonl\"" } else { &escaped });
        let (code, _, stderr) = cll_in(&d, &["sweep", "s", "--resume"]);
        assert_eq!(code, 2, "{name:?}: {stderr}");
        assert!(stderr.contains(message), "{name:?}: {stderr}");
        assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
        assert_eq!(tree(&d), ["s", "s/manifest.json"], "{name:?}: nothing is written");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// `-0` and `0` (or `0.5`, `0.50` and `5e-1`) are one number, so one scenario and one point.
#[test]
fn numbers_that_are_equal_are_one_point() {
    let d = dir("numbers");
    for (grid, message) in [
        ("ltm_probability=0,-0", "point 2 (ltm_probability=-0) is the same scenario as point 1 (ltm_probability=0)"),
        (
            "ltm_probability=-0.0,0.0",
            "point 2 (ltm_probability=0.0) is the same scenario as point 1 (ltm_probability=-0.0)",
        ),
        ("ltm_probability=0.5,5e-1", "point 2 (ltm_probability=5e-1) is the same scenario as point 1"),
        (
            "ea.mutation_rate=0.25,-0e3,0",
            "point 3 (ea.mutation_rate=0) is the same scenario as point 2 (ea.mutation_rate=-0e3)",
        ),
    ] {
        let (code, _, stderr) = cll_in(&d, &["sweep", "lotz-8", "--grid", grid, "--runs", "1", "--out", "s"]);
        assert_eq!(code, 2, "{grid}: {stderr}");
        assert!(stderr.contains(message), "{grid}: {stderr}");
        assert_eq!(tree(&d), Vec::<String>::new());
    }
    // A batch of -0 is the batch of 0: one scenario hash, so one condition in a report.
    let hash = |value: &str| {
        let file = format!("b{value}.jsonl");
        let set = format!("ltm_probability={value}");
        let (code, _, stderr) =
            cll_in(&d, &["batch", "lotz-8", "--set", &set, "--runs", "1", "--episodes", "2", "--out", &file]);
        assert_eq!(code, 0, "{stderr}");
        let line: serde_json::Value = serde_json::from_str(&lines(&d.join(&file))[0]).unwrap();
        std::fs::remove_file(d.join(&file)).unwrap();
        line["provenance"]["scenario_hash"].as_str().unwrap().to_string()
    };
    assert_eq!(hash("-0"), hash("0"));
    assert_ne!(hash("0.25"), hash("0"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A sweep of the documented most points sets up, and its manifest reopens, whole. Its speed
/// is measured outside the tests (release build: about a quarter of a second; it took minutes
/// when every pair of points was hashed), not timed here.
#[test]
fn ten_thousand_points_set_up_and_reopen() {
    let d = dir("many");
    let values =
        |path: &str| format!("{path}={}", (1..=100).map(|k| format!("0.{k:03}")).collect::<Vec<_>>().join(","));
    let (rates, ts) = (values("ea.mutation_rate"), values("ltm_probability"));
    let (code, script, stderr) =
        cll_in(&d, &["sweep", "lotz-8", "--grid", &rates, "--grid", &ts, "--runs", "3", "--out", "s", "--slurm"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(script.contains("#SBATCH --array=1-10000\n"));
    let m = manifest(&d.join("s"));
    assert_eq!(m["points"].as_array().unwrap().len(), 10_000);
    assert_eq!(m["points"][9999]["file"], "point-10000.jsonl");
    let (code, _, stderr) = cll_in(&d, &["sweep", "s", "--slurm", "--array-size", "30000"]);
    assert_eq!(code, 0, "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// The peak memory of a running process, in kB (`VmHWM`).
fn peak_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// The jobs of a sweep are made as they are run: 4 points × 10,000,000 runs start at once, in
/// little memory.
#[test]
fn a_long_sweep_starts_at_once_in_little_memory() {
    let d = dir("long");
    let args = ["sweep", "lotz-8", "--grid", "ltm_probability=0,0.5", "--grid", "memory=ll,cll", "--runs", "10000000"];
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(&d)
        .args(args)
        .args(["--episodes", "1", "--jobs", "2", "--out", "s"])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while lines(&d.join("s/point-4.jsonl")).len() < 3 {
        assert!(start.elapsed().as_secs() < 60, "no run written in a minute");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let peak = peak_kb(child.id());
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(peak < 200_000, "peak memory {peak} kB");
    // The script of such a sweep counts its jobs without listing them.
    let (code, script, stderr) = cll_in(&d, &["sweep", "s", "--slurm", "--array-size", "40000000"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(script.contains("#SBATCH --array=1-40000000\n"));
    let (code, _, stderr) = cll_in(&d, &["sweep", "s", "--slurm", "--array-size", "40000001"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("must be between 1 and 40000000"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// A point file is locked before it is read: while another holds it, `--resume` neither reads
/// nor cuts its torn last line.
#[test]
fn resume_takes_a_point_files_lock_before_it_reads_it() {
    let d = dir("lock");
    assert_eq!(small_sweep(&d, "s", &[]).0, 0);
    let file = d.join("s/point-2.jsonl");
    let whole = lines(&file);
    let torn = format!("{}\n{}", whole[0], &whole[1][..200]);
    std::fs::write(&file, &torn).unwrap();
    let held = std::fs::OpenOptions::new().append(true).open(&file).unwrap();
    held.try_lock().unwrap();
    let (code, _, stderr) = cll_in(&d, &["sweep", "s", "--resume"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-2.jsonl: another batch is writing this file"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), torn, "the torn line is left to its writer");
    held.unlock().unwrap();
    drop(held);
    let (code, _, stderr) = cll_in(&d, &["sweep", "s", "--resume"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(lines(&file), whole);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A sweep of more points than a process may hold files open (600 here) runs a part of its
/// points at a time: every point gets its runs, and `--resume` completes one in parts too.
#[test]
fn a_sweep_of_more_points_than_open_files_runs_in_parts() {
    let d = dir("parts");
    let list =
        |path: &str, n: usize| format!("{path}={}", (1..=n).map(|k| format!("0.{k:03}")).collect::<Vec<_>>().join(","));
    let (rates, ts) = (list("ea.mutation_rate", 30), list("ltm_probability", 40));
    let limited = |extra: &[&str]| {
        let mut args = vec!["-c", "ulimit -n 600 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_cll")];
        args.extend(extra);
        let out = Command::new("sh").current_dir(&d).args(&args).output().unwrap();
        (out.status.code().unwrap_or(-1), String::from_utf8(out.stderr).unwrap())
    };
    let sweep = ["sweep", "lotz-8", "--grid", &rates, "--grid", &ts, "--runs", "2", "--episodes", "1", "--out", "s"];
    let (code, stderr) = limited(&sweep);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("1200 points; 2400 runs written, 0 kept"), "{stderr}");
    let file = |k: usize| d.join(format!("s/point-{k:04}.jsonl"));
    assert!((1..=1200).all(|k| lines(&file(k)).len() == 2));
    // Cut short: a point with one run and a torn line, another with none.
    let whole: Vec<Vec<String>> = [7, 1100].iter().map(|&k| lines(&file(k))).collect();
    std::fs::write(file(7), format!("{}\n{}", whole[0][0], &whole[0][1][..100])).unwrap();
    std::fs::remove_file(file(1100)).unwrap();
    let (code, stderr) = limited(&["sweep", "s", "--resume", "--jobs", "2"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("1200 points; 3 runs written, 2397 kept"), "{stderr}");
    assert_eq!([lines(&file(7)), lines(&file(1100))], [whole[0].clone(), whole[1].clone()]);
    // A file of another batch in the last part is refused before any part runs.
    std::fs::remove_file(file(3)).unwrap();
    std::fs::write(file(1199), "{}\n").unwrap();
    let (code, stderr) = limited(&["sweep", "s", "--resume"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("s/point-1199.jsonl: line 1"), "{stderr}");
    assert!(!file(3).exists(), "nothing ran");
    std::fs::remove_dir_all(&d).unwrap();
}

/// The table of a sweep of many points (150 mutation rates × LL and CLL, one run of one
/// episode each): one row per point in the manifest's order, each CLL point against the LL point
/// of its rate, the rows as the table has always given them (the snapshot).
#[test]
fn a_table_of_many_points_keeps_its_rows_and_their_order() {
    let d = dir("many");
    let out = d.join("s");
    let rates = format!(
        "ea.mutation_rate={}",
        (1..=150).map(|k| format!("{}", k as f64 / 1000.0)).collect::<Vec<_>>().join(",")
    );
    let o = out.to_str().unwrap();
    ok(&["sweep", "lotz-8", "--grid", &rates, "--grid", "memory=ll,cll", "--runs", "1", "--episodes", "1", "--out", o]);
    let t: serde_json::Value = serde_json::from_str(&ok(&["sweep", o, "--table", "--format", "json"])).unwrap();
    let rows = t["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 300);
    let points = manifest(&out)["points"].as_array().unwrap().clone();
    for (row, point) in rows.iter().zip(&points) {
        assert_eq!(row["file"], point["file"]);
        assert_eq!(row["runs"], 1);
    }
    // Each CLL point is compared with the LL point of its rate, the one before it.
    for (k, row) in rows.iter().enumerate().filter(|(_, r)| r["set"][1] == "memory=cll") {
        let ll = rows[k - 1]["file"].as_str().unwrap().trim_end_matches(".jsonl");
        assert_eq!(row["reference"], ll, "{row}");
    }
    let md = ok(&["sweep", o, "--table"]);
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!("sweep_table_300_points", md));
    std::fs::remove_dir_all(&d).unwrap();
}
