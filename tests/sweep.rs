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
    assert!(script.contains(&format!("cll sweep {out} --shard \"$SLURM_ARRAY_TASK_ID/4\" --resume")), "{script}");
    assert!(script.contains(&format!("cll sweep {out} --table > {out}/table.md")), "{script}");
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
