#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `cll batch`: records independent of `--jobs` and `--shard`, whole lines after a SIGKILL, and
//! `--resume` completing a batch to the same records as an uninterrupted one.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn cll(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stderr).unwrap())
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cll-batch-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sorted_lines(paths: &[&Path]) -> Vec<String> {
    let mut lines: Vec<String> = paths
        .iter()
        .flat_map(|p| std::fs::read_to_string(p).unwrap().lines().map(String::from).collect::<Vec<_>>())
        .collect();
    lines.sort();
    lines
}

/// The arguments of the small test batch (6 runs of uav-quick, 10 episodes a layer) into `out`.
fn batch_args<'a>(out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["batch", "uav-quick", "--runs", "6", "--episodes", "10", "--out", out.to_str().unwrap()];
    args.extend(extra);
    args
}

fn batch(out: &Path, extra: &[&str]) {
    let (code, stderr) = cll(&batch_args(out, extra));
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn records_do_not_depend_on_jobs_or_shards() {
    let d = dir("jobs");
    let (one, two, s1, s2) = (d.join("j1.jsonl"), d.join("j2.jsonl"), d.join("s1.jsonl"), d.join("s2.jsonl"));
    batch(&one, &["--jobs", "1"]);
    batch(&two, &["--jobs", "2"]);
    // The two shards as separate processes, at the same time.
    let spawn = |shard: &str, out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_cll")).args(batch_args(out, &["--shard", shard])).output().unwrap()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| spawn("1/2", &s1));
        let b = s.spawn(|| spawn("2/2", &s2));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.status.success() && b.status.success());
    // Lines are written in run order, so the files are byte-identical whatever the thread count.
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    let reference = sorted_lines(&[&one]);
    assert_eq!(reference.len(), 6);
    assert_eq!(reference, sorted_lines(&[&two]));
    assert_eq!(reference, sorted_lines(&[&s1, &s2]));
    assert_eq!(std::fs::read_to_string(&s1).unwrap().lines().count(), 3);
    // Every record names its run, its seeds and the scenario it came from.
    let first: serde_json::Value = serde_json::from_str(&reference[0]).unwrap();
    assert_eq!(first["record"], "cll-batch/1");
    assert_eq!(first["provenance"]["base_seed"], 1);
    assert!(first["provenance"]["scenario_hash"].as_str().unwrap().len() == 64);
    assert_eq!(first["curve"]["episodes"], 30);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_killed_batch_leaves_whole_lines_and_resume_completes_it() {
    let d = dir("kill");
    let (whole, killed) = (d.join("whole.jsonl"), d.join("killed.jsonl"));
    let args = |out: &Path| {
        vec![
            "batch".to_string(),
            "uav-quick".into(),
            "--runs".into(),
            "16".into(),
            // Runs of a tenth of a second or so: killed after three lines, most are still to
            // come however fast the machine.
            "--episodes".into(),
            "1000".into(),
            "--jobs".into(),
            "2".into(),
            "--out".into(),
            out.to_str().unwrap().to_string(),
        ]
    };
    let (code, stderr) = cll(&args(&whole).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(args(&killed))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while std::fs::read_to_string(&killed).map_or(0, |t| t.lines().count()) < 3 {
        assert!(start.elapsed() < Duration::from_secs(60), "the batch wrote nothing");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let text = std::fs::read_to_string(&killed).unwrap();
    let lines = text.lines().count();
    assert!(lines < 16, "the batch finished before it was killed; make the runs longer");
    assert!(text.ends_with('\n'), "a torn last line");
    for line in text.lines() {
        serde_json::from_str::<serde_json::Value>(line).unwrap();
    }
    let mut resume = args(&killed);
    resume.push("--resume".into());
    let (code, stderr) = cll(&resume.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains(&format!("{} kept", lines)), "{stderr}");
    assert_eq!(sorted_lines(&[&whole]), sorted_lines(&[&killed]));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn resume_drops_a_torn_last_line_and_refuses_another_batch() {
    let d = dir("torn");
    let (whole, torn) = (d.join("whole.jsonl"), d.join("torn.jsonl"));
    batch(&whole, &[]);
    let text = std::fs::read_to_string(&whole).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.sort();
    // Two whole lines and half of a third.
    let cut = format!("{}\n{}\n{}", lines[0], lines[1], &lines[2][..lines[2].len() / 2]);
    std::fs::write(&torn, cut).unwrap();
    let (code, stderr) = cll(&batch_args(&torn, &[]));
    assert_eq!(code, 2, "an existing file needs --resume: {stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    batch(&torn, &["--resume"]);
    assert_eq!(sorted_lines(&[&whole]), sorted_lines(&[&torn]));
    let (code, stderr) = cll(&batch_args(&torn, &["--seed", "9", "--resume"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("another batch") && !stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// `cll tui --from` opens only a run its batch ran, as `--resume` keeps only those: a record
/// whose seed is not `run_seed(base_seed, run)`, or whose run is not one of the batch's
/// `runs`, is refused with exit 2 and its line, before the lab asks for a terminal (these
/// commands have none), and the file is left as it was. A true record gets as far as that ask.
#[test]
fn tui_from_refuses_a_record_its_batch_never_ran() {
    use cll_lab::rng::run_seed;
    let d = dir("from-trust");
    let good = d.join("good.jsonl");
    cll_ok(&["batch", "uav-quick", "--runs", "3", "--episodes", "10", "--out", good.to_str().unwrap()]);
    let text = std::fs::read_to_string(&good).unwrap();
    let records: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let at = |run: u64| records.iter().position(|r| r["run"] == run).unwrap();

    // The true record of run 1: only the terminal is missing.
    let (code, stderr) = cll(&["tui", "--from", good.to_str().unwrap(), "--run", "1"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("the lab needs a terminal"), "{stderr}");

    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit, u64, u64, &str); 4] = [
        ("another seed", |r| r["provenance"]["seed"] = 12345.into(), 1, 12345, "runs 0 to 2 from base seed 1"),
        (
            "run past runs",
            |r| {
                r["run"] = 5.into();
                r["provenance"]["seed"] = run_seed(1, 5).into();
            },
            5,
            run_seed(1, 5),
            "runs 0 to 2 from base seed 1",
        ),
        ("another base seed", |r| r["provenance"]["base_seed"] = 2.into(), 1, run_seed(1, 1), "from base seed 2"),
        ("another run's seed", |r| r["provenance"]["seed"] = run_seed(1, 2).into(), 1, run_seed(1, 2), "0 to 2"),
    ];
    for (what, edit, run, seed, batch) in cases {
        let mut edited = records.clone();
        edit(&mut edited[at(1)]);
        let lines: Vec<String> = edited.iter().map(|r| serde_json::to_string(r).unwrap()).collect();
        let file = d.join(format!("{}.jsonl", what.replace(' ', "-")));
        std::fs::write(&file, lines.join("\n") + "\n").unwrap();
        let before = std::fs::read(&file).unwrap();
        let line = at(1) + 1;
        for pick in [["--run", &run.to_string()], ["--line", &line.to_string()]] {
            let (code, stderr) = cll(&["tui", "--from", file.to_str().unwrap(), pick[0], pick[1]]);
            assert_eq!(code, 2, "{what} {pick:?}: {stderr}");
            let expected = format!(
                "error: {}: line {line}: run {run} with seed {seed} is not a run of its batch (",
                file.display()
            );
            assert!(stderr.starts_with(&expected), "{what} {pick:?}: {stderr}");
            assert!(stderr.contains(batch) && stderr.contains("the lab opens only the runs a batch ran"), "{stderr}");
            assert_eq!(stderr.lines().count(), 1, "{what}: {stderr}");
            assert_eq!(std::fs::read(&file).unwrap(), before, "{what}: the batch file was changed");
        }
    }
    // A batch of no runs, or of more than a batch may have, is no batch: every reader refuses
    // the record (the lab, the report), naming the field and its range.
    for runs in [0, 10_000_001, u64::MAX] {
        let mut edited = records.clone();
        edited[at(1)]["provenance"]["runs"] = runs.into();
        let lines: Vec<String> = edited.iter().map(|r| serde_json::to_string(r).unwrap()).collect();
        let file = d.join(format!("runs-{runs}.jsonl"));
        std::fs::write(&file, lines.join("\n") + "\n").unwrap();
        for args in [&["tui", "--from", file.to_str().unwrap(), "--run", "1"][..], &["report", file.to_str().unwrap()]]
        {
            let (code, stderr) = cll(args);
            assert_eq!(code, 2, "{args:?}: {stderr}");
            let expected = format!("provenance.runs: must be between 1 and 10000000, got {runs}");
            assert!(stderr.contains(&expected), "{args:?}: {stderr}");
            assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        }
    }
    assert_eq!(std::fs::read_to_string(&good).unwrap(), text);
    let left: Vec<String> =
        std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(left.len(), 8, "only the batch files: {left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

fn cll_ok(args: &[&str]) {
    let (code, stderr) = cll(args);
    assert_eq!(code, 0, "{args:?}: {stderr}");
}

#[test]
fn report_reads_batches_and_prints_the_tables_in_every_format() {
    let d = dir("report");
    let (ll, cll_file) = (d.join("ll.jsonl"), d.join("cll.jsonl"));
    batch(&ll, &["--memory", "ll"]);
    batch(&cll_file, &["--memory", "cll"]);
    let figures = d.join("figures");
    let files = [ll.to_str().unwrap(), cll_file.to_str().unwrap()];
    let run = |format: &str| {
        let mut args = vec!["report", files[0], files[1], "--format", format];
        if format == "md" {
            args.extend(["--figures", figures.to_str().unwrap()]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(&args).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let md = run("md");
    for heading in [
        "## Layer-end scores",
        "## Final task",
        "## Tests",
        "## Forgetting metrics",
        "## Pairs",
        "## Transfer",
        "## Notes",
    ] {
        assert!(md.contains(heading), "{heading} missing:\n{md}");
    }
    assert!(md.contains("uav-quick ea cll paper (6 runs)") && md.contains("no published definition"), "{md}");
    let json: serde_json::Value = serde_json::from_str(&run("json")).unwrap();
    assert_eq!(json["conditions"].as_array().unwrap().len(), 2);
    assert_eq!(json["comparisons"][0]["measure"], "final task");
    let csv = run("csv");
    assert!(csv.starts_with("section,condition,layer,subtask,statistic,value,method\n"));
    assert!(csv.lines().skip(1).all(|l| l.split(',').count() == 7), "{csv}");
    // Layer-end columns in training order, in every form that lists them.
    assert!(md.contains("| layer end | refuel | takeoff_survey | survey |"), "{md}");
    let subtasks: Vec<&str> = csv
        .lines()
        .filter(|l| l.contains(",1,") && l.contains(",runs_mean,"))
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(subtasks[..3], ["refuel", "takeoff_survey", "survey"], "{csv}");
    let svgs = std::fs::read_dir(&figures).unwrap().count();
    assert_eq!(svgs, 7, "three figures per condition, and CLL against LL");
    let compared = svg_texts(&figures.join("curves_uav-quick_ea_cll_paper_vs_uav-quick_ea_ll_paper.svg"));
    for label in ["refuel cll", "refuel ll", "survey cll", "survey ll", "band: 95 % over runs"] {
        assert!(compared.iter().any(|(_, t)| t == label), "{label} missing from {compared:?}");
    }
    let forgetting = svg_texts(&figures.join("forgetting_uav-quick_ea_cll_paper.svg"));
    let legend: Vec<&(f64, String)> = forgetting.iter().filter(|(_, t)| t.contains("FM-") || t == "PD").collect();
    assert_eq!(legend.len(), 5, "MFM and DFM, Even and 50, and PD: {forgetting:?}");
    // The legend stands right of the plotted area (760 of the 960 pixels), never on the data.
    assert!(legend.iter().all(|(x, _)| *x >= 760.0), "{legend:?}");
    assert!(
        forgetting.iter().all(|(_, t)| !t.starts_with("-0") || !t.trim_start_matches(['-', '0', '.']).is_empty()),
        "{forgetting:?}"
    );
    // A file that is not a batch is a clear error.
    std::fs::write(d.join("bad.jsonl"), "{\"x\": 1}\n").unwrap();
    let (code, stderr) = cll(&["report", d.join("bad.jsonl").to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("line 1") && !stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Every text of an SVG file with its x position.
fn svg_texts(path: &Path) -> Vec<(f64, String)> {
    let svg = std::fs::read_to_string(path).unwrap();
    svg.split("<text ")
        .skip(1)
        .map(|t| {
            let x = t.split("x=\"").nth(1).and_then(|r| r.split('"').next()).unwrap().parse().unwrap();
            let body = t.split_once('>').unwrap().1.split("</text>").next().unwrap().trim().to_string();
            (x, body)
        })
        .collect()
}

fn stdout_of(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn check_forgetting_on_reported_curves_gives_the_reports_metrics() {
    let d = dir("curves");
    let file = d.join("cll.jsonl");
    batch(&file, &["--memory", "cll"]);
    let curves = d.join("curves");
    let report: serde_json::Value = serde_json::from_str(&stdout_of(&[
        "report",
        file.to_str().unwrap(),
        "--format",
        "json",
        "--curves",
        curves.to_str().unwrap(),
    ]))
    .unwrap();
    let table = curves.join("curves_uav-quick_ea_cll_paper.csv");
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(text.starts_with("episode,L1_refuel,L2_takeoff_survey,L3_survey\n1,"), "{text}");
    assert_eq!(text.lines().count(), 1 + 30, "a row per episode of the three 10-episode layers");
    let check: serde_json::Value =
        serde_json::from_str(&stdout_of(&["check", "forgetting", table.to_str().unwrap(), "--format", "json"]))
            .unwrap();
    let reported = &report["conditions"][0]["forgetting"];
    for metric in ["pd", "dfm_even", "mfm_even", "dfm_50", "mfm_50"] {
        assert_eq!(check["summary"][metric]["mean"], reported[metric]["curve_mean"], "{metric}");
        assert_eq!(check["summary"][metric]["sd"], reported[metric]["curve_sd_over_episodes"], "{metric}");
    }
    assert_ne!(reported["mfm_even"]["curve_sd_over_episodes"], 0.0, "a curve that moves");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn check_forgetting_reproduces_the_worked_example() {
    let d = dir("worked");
    let (table, series) = (d.join("avg.csv"), d.join("series.csv"));
    // Per-generation averages of refuel, take-off and survey, and the metrics printed beside them.
    std::fs::write(
        &table,
        "g,refuel,takeoff,survey\n0,0,0,0\n1,0.8,0,0\n2,0.3,0.7,0.1\n3,0.3,0.4,0.3\n4,0.6,0.4,0.5\n",
    )
    .unwrap();
    let expected = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.2667, 0.2667, 0.2, 0.2],
        [0.1, 0.1, 0.1, 0.1, 0.1],
        [0.2, -0.0333, -0.2, 0.025, -0.1],
        [0.2, 0.1667, -0.1, 0.175, -0.025],
    ];
    let text = stdout_of(&["check", "forgetting", table.to_str().unwrap(), "--series", series.to_str().unwrap()]);
    let written = std::fs::read_to_string(&series).unwrap();
    let mut lines = written.lines();
    assert_eq!(lines.next(), Some("g,PD,DFM_Even,MFM_Even,DFM_50,MFM_50"));
    for (g, (line, want)) in lines.zip(expected).enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells[0], g as f64);
        for (got, want) in cells[1..].iter().zip(want) {
            assert!((got - want).abs() < 5e-5, "g {g}: {line} vs {want:?}");
        }
    }
    // AVG is the mean over the five generations, STD their population SD: MFM Even
    // (0 + 0.2667 + 0.1 - 0.2 - 0.1) / 5 = 0.01333.
    let mfm = text.lines().find(|l| l.starts_with("MFM Even")).unwrap();
    let avg: f64 = mfm.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!((avg - 0.013333).abs() < 1e-6, "{text}");
    // A malformed table is a usage error naming the file, line and column.
    std::fs::write(&table, "g,refuel\n0,0.1\n1,high\n").unwrap();
    let (code, stderr) = cll(&["check", "forgetting", table.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("avg.csv: line 3, column refuel: \"high\" is not a number between -1e12 and 1e12"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// The report's comparison of CLL against LL on the final task, as JSON.
fn final_task_comparison(files: &[&Path]) -> serde_json::Value {
    let mut args = vec!["report"];
    args.extend(files.iter().map(|f| f.to_str().unwrap()));
    args.extend(["--format", "json"]);
    let report: serde_json::Value = serde_json::from_str(&stdout_of(&args)).unwrap();
    report["comparisons"].as_array().unwrap().iter().find(|c| c["measure"] == "final task").unwrap().clone()
}

#[test]
fn report_pairs_conditions_on_the_run_seeds_they_share() {
    let d = dir("design");
    let (ll, cll_same, cll_other) = (d.join("ll.jsonl"), d.join("cll.jsonl"), d.join("cll9.jsonl"));
    batch(&ll, &["--memory", "ll"]);
    batch(&cll_same, &["--memory", "cll"]);
    batch(&cll_other, &["--memory", "cll", "--seed", "9"]);
    // Half the runs from the same base seed, half from another: seeds match only in places.
    let (half_same, half_other) = (d.join("h1.jsonl"), d.join("h2.jsonl"));
    batch(&half_same, &["--memory", "cll", "--shard", "1/2"]);
    batch(&half_other, &["--memory", "cll", "--seed", "9", "--shard", "2/2"]);

    let paired = final_task_comparison(&[&ll, &cll_same]);
    assert_eq!(paired["design"], "paired_on_run_seed");
    let tests: Vec<&str> = paired["tests"].as_array().unwrap().iter().map(|t| t["test"].as_str().unwrap()).collect();
    assert_eq!(tests, ["paired t", "Wilcoxon signed-rank", "Welch t", "z-test as the paper computes it"]);
    assert_eq!(paired["tests"][2]["headline"], false, "Welch's test only beside the paired ones");
    assert_eq!(paired["tests"][0]["headline"], true);
    assert_eq!(paired["tests"][0]["df"], 5.0);
    assert_eq!(paired["mean_difference_95"]["method"], "BCa bootstrap resampling pairs");
    assert_eq!(paired["probability_of_improvement_over"], "pairs");

    let unpaired = final_task_comparison(&[&ll, &cll_other]);
    assert_eq!((unpaired["design"].as_str(), unpaired["n_pairs"].as_u64()), (Some("unpaired"), Some(0)));
    assert_eq!(unpaired["design_words"], "unpaired (run seeds differ)");
    assert_eq!(unpaired["tests"][0]["test"], "Welch t");
    assert_eq!(unpaired["tests"][0]["headline"], true);
    assert_eq!(unpaired["probability_of_improvement_over"], "all pairs of runs");
    assert_eq!(unpaired["effect_sizes"][0]["name"], "hedges_g");
    // An LL batch against a CLL shard of the same base seed shares three seeds: paired on
    // them, with the LL runs left out said so, never called different seeds.
    let shard = final_task_comparison(&[&ll, &half_same]);
    assert_eq!((shard["design"].as_str(), shard["n_pairs"].as_u64()), (Some("paired_on_run_seed"), Some(3)), "{shard}");
    assert_eq!(shard["design_words"], "paired on 3 shared run seeds (3 of b's 6 runs left out)");
    assert_eq!((shard["n_a"].as_u64(), shard["n_b"].as_u64()), (Some(3), Some(6)));
    assert_eq!(shard["tests"][0]["test"], "paired t");
    assert_eq!(shard["tests"][0]["df"], 2.0, "df from the 3 pairs");
    // Half the CLL runs of the same base seed and half of another: paired on the shared half.
    let mixed = final_task_comparison(&[&ll, &half_same, &half_other]);
    assert_eq!((mixed["n_pairs"].as_u64(), mixed["n_a"].as_u64()), (Some(3), Some(6)), "{mixed}");
    assert_eq!(mixed["design_words"], "paired on 3 shared run seeds (3 of a's 6 runs and 3 of b's 6 runs left out)");
    let md = stdout_of(&["report", ll.to_str().unwrap(), half_same.to_str().unwrap()]);
    assert!(md.contains("| paired on 3 shared run seeds (3 of b's 6 runs left out) | 3 pairs of 3 / 6 |"), "{md}");

    // Percentile intervals only when asked, and said so.
    let json: serde_json::Value = serde_json::from_str(&stdout_of(&[
        "report",
        ll.to_str().unwrap(),
        cll_same.to_str().unwrap(),
        "--format",
        "json",
        "--bootstrap",
        "percentile",
    ]))
    .unwrap();
    let c = &json["comparisons"][0];
    assert_eq!(c["mean_difference_95"]["method"], "percentile bootstrap resampling pairs", "{c}");
    assert_eq!(c["tests"], paired["tests"], "the tests do not depend on the intervals");
    assert!(
        json["notes"][2].as_str().unwrap().starts_with("Intervals are 95 % percentile bootstrap intervals, as asked")
    );
    assert_eq!(json["transfer"][0]["jumpstart_95"]["method"], "percentile bootstrap resampling pairs");
    let (code, stderr) = cll(&["report", ll.to_str().unwrap(), "--bootstrap", "normal"]);
    assert_eq!(code, 2, "{stderr}");

    // Transfer intervals resample the runs by the same design.
    for (other, design, method) in [
        (&cll_same, "paired_on_run_seed", "BCa bootstrap resampling pairs"),
        (&cll_other, "unpaired", "BCa bootstrap resampling each condition on its own"),
    ] {
        let json: serde_json::Value = serde_json::from_str(&stdout_of(&[
            "report",
            ll.to_str().unwrap(),
            other.to_str().unwrap(),
            "--format",
            "json",
        ]))
        .unwrap();
        let t = &json["transfer"][0];
        assert_eq!(t["design"], design, "{t}");
        for metric in ["jumpstart", "asymptotic", "transfer_ratio", "calibrated_transfer_ratio"] {
            let i = &t[format!("{metric}_95")];
            assert_eq!(i["method"], method, "{metric}: {t}");
            assert!(i["low"].as_f64().unwrap() <= i["high"].as_f64().unwrap(), "{metric}: {t}");
        }
    }
    // The Markdown says which design each row used; the CSV names it beside the numbers.
    let md = stdout_of(&["report", ll.to_str().unwrap(), cll_same.to_str().unwrap()]);
    assert!(md.contains("| paired on run seed | 6 |") && md.contains("paired t "), "{md}");
    assert!(md.contains("2 comparisons, 8 tests made"), "{md}");
    let md = stdout_of(&["report", ll.to_str().unwrap(), cll_other.to_str().unwrap()]);
    assert!(md.contains("| unpaired (run seeds differ) | 6 |") && md.contains("Welch t "), "{md}");
    let csv = stdout_of(&["report", ll.to_str().unwrap(), cll_same.to_str().unwrap(), "--format", "csv"]);
    assert!(csv.contains(",final task,paired,1,paired on run seed\n"), "{csv}");
    assert!(csv.contains(",final task,df,5,paired t\n"), "{csv}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn report_keeps_other_scenario_hashes_and_crate_versions_apart_and_names_them() {
    let d = dir("hashes");
    let (ten, twelve, older) = (d.join("e10.jsonl"), d.join("e12.jsonl"), d.join("old.jsonl"));
    batch(&ten, &["--memory", "ll"]);
    let mut args = batch_args(&twelve, &["--memory", "ll"]);
    args[5] = "12";
    let (code, stderr) = cll(&args);
    assert_eq!(code, 0, "{stderr}");
    // The same runs as `ten`, as an older version of the lab would have recorded them.
    let text = std::fs::read_to_string(&ten).unwrap();
    let version = format!("\"crate_version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text.contains(&version), "{text}");
    std::fs::write(&older, text.replace(&version, "\"crate_version\":\"0.0.1\"")).unwrap();

    let files = [ten.to_str().unwrap(), twelve.to_str().unwrap(), older.to_str().unwrap()];
    let json: serde_json::Value =
        serde_json::from_str(&stdout_of(&["report", files[0], files[1], files[2], "--format", "json"])).unwrap();
    let conditions = json["conditions"].as_array().unwrap();
    assert_eq!(conditions.len(), 3, "{json}");
    for c in conditions {
        assert_eq!(c["runs"], 6);
        assert!(c["forgetting"].is_object(), "each condition has its own run-averaged curve: {c}");
        let words = c["condition"]["distinguished_by"].as_str().unwrap();
        assert!(words.starts_with("scenario hash ") && words.contains(", cll-lab "), "{words}");
    }
    let md = stdout_of(&["report", files[0], files[1], files[2]]);
    assert!(md.contains("uav-quick ea ll paper [scenario hash ") && md.contains("cll-lab 0.0.1] (6 runs)"), "{md}");
    // One condition alone needs no such words.
    let md = stdout_of(&["report", files[0]]);
    assert!(md.contains("### uav-quick ea ll paper (6 runs)"), "{md}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn report_figures_refuse_a_score_of_1e308_and_draw_the_largest_allowed_at_once() {
    let d = dir("huge");
    let file = d.join("ll.jsonl");
    batch(&file, &["--memory", "ll"]);
    let lines: Vec<serde_json::Value> =
        std::fs::read_to_string(&file).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let write = |name: &str, max: f64, score: f64| {
        let mut text = String::new();
        for (i, line) in lines.iter().enumerate() {
            let mut r = line.clone();
            r["curve"]["series"][0]["max"] = max.into();
            if i == 0 {
                r["layers"][0]["scores"]["refuel"] = score.into();
            }
            text += &format!("{r}\n");
        }
        let path = d.join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let huge = write("huge.jsonl", 1.0, 1e308);
    let started = Instant::now();
    let (code, stderr) = cll(&["report", huge.to_str().unwrap(), "--figures", d.join("f1").to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("huge.jsonl: line 1") && stderr.contains("layers[0].scores.refuel: must be between 0 and 1")
    );
    assert!(!d.join("f1").join("curves_uav-quick_ea_ll_paper.svg").exists());
    let largest = write("largest.jsonl", 1e9, 1e9);
    let (code, stderr) = cll(&["report", largest.to_str().unwrap(), "--figures", d.join("f2").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read_dir(d.join("f2")).unwrap().count(), 3);
    assert!(started.elapsed() < Duration::from_secs(20), "{:?}", started.elapsed());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn report_markdown_cleans_names_from_records_and_json_keeps_them_exact() {
    let d = dir("escapes");
    let file = d.join("ll.jsonl");
    batch(&file, &["--memory", "ll"]);
    let hostile = "refuel\u{1b}[2J\u{1b}]0;pwned\u{7}";
    let text: String = std::fs::read_to_string(&file)
        .unwrap()
        .lines()
        .map(|l| {
            let mut r: serde_json::Value = serde_json::from_str(l).unwrap();
            r["layers"][0]["name"] = hostile.into();
            format!("{r}\n")
        })
        .collect();
    let edited = d.join("edited.jsonl");
    std::fs::write(&edited, text).unwrap();
    let md = stdout_of(&["report", edited.to_str().unwrap()]);
    assert!(!md.contains('\u{1b}') && !md.contains('\u{7}'), "{md:?}");
    assert!(md.contains("| 1 refuel?[2J?]0;pwned? |"), "{md}");
    let json: serde_json::Value =
        serde_json::from_str(&stdout_of(&["report", edited.to_str().unwrap(), "--format", "json"])).unwrap();
    assert_eq!(json["conditions"][0]["layers"][0]["name"], hostile);
    std::fs::remove_dir_all(&d).unwrap();
}

/// `cll batch lotz-8 --runs N --learner L --memory M EXTRA` into `out`.
fn lotz_batch(out: &Path, runs: &str, learner: &str, memory: &str, extra: &[&str]) {
    let mut args = vec!["batch", "lotz-8", "--runs", runs, "--learner", learner, "--memory", memory];
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    let (code, stderr) = cll(&args);
    assert_eq!(code, 0, "{stderr}");
}

fn report_json(files: &[&Path]) -> serde_json::Value {
    let mut args = vec!["report"];
    args.extend(files.iter().map(|f| f.to_str().unwrap()));
    args.extend(["--format", "json"]);
    serde_json::from_str(&stdout_of(&args)).unwrap()
}

#[test]
fn report_says_what_happened_where_an_interval_would_have_no_width() {
    let d = dir("degenerate");
    // The EA with T = 0 repeats LL run by run: every difference is 0.
    let (ll, same) = (d.join("ll.jsonl"), d.join("t0.jsonl"));
    lotz_batch(&ll, "30", "ea", "ll", &[]);
    lotz_batch(&same, "30", "ea", "cll", &["--set", "ltm_probability=0"]);
    let json = report_json(&[&ll, &same]);
    for c in json["comparisons"].as_array().unwrap() {
        assert!(c["mean_difference_95"].is_null(), "{c}");
        assert_eq!(c["no_interval_because"]["mean_difference_95"], "all 30 differences are 0", "{c}");
        assert_eq!(c["no_interval_because"]["probability_of_improvement_95"], "all 30 differences are 0");
        assert_eq!(c["probability_of_improvement"], 0.5);
        assert_eq!(c["no_test_because"], "all 30 differences are 0: no spread to test against");
        assert!(c["tests"].as_array().unwrap().iter().all(|t| !t["headline"].as_bool().unwrap()), "{c}");
    }
    let md = stdout_of(&["report", ll.to_str().unwrap(), same.to_str().unwrap()]);
    assert!(md.contains("0.0000 (no interval: all 30 differences are 0)"), "{md}");
    assert!(!md.contains("[0.0000, 0.0000]") && !md.contains("[0.5000, 0.5000]"), "{md}");
    let csv = stdout_of(&["report", ll.to_str().unwrap(), same.to_str().unwrap(), "--format", "csv"]);
    assert!(csv.contains(",final task,mean_difference_95_none,NaN,all 30 differences are 0\n"), "{csv}");

    // Q-learning's LL reaches the ceiling (16) in every run, its CLL in most: IQM 16 for both.
    let (q_ll, q_cll) = (d.join("q-ll.jsonl"), d.join("q-cll.jsonl"));
    lotz_batch(&q_ll, "30", "q", "ll", &[]);
    lotz_batch(&q_cll, "30", "q", "cll", &[]);
    let json = report_json(&[&q_ll, &q_cll]);
    let conditions = json["conditions"].as_array().unwrap();
    let of = |memory: &str| conditions.iter().find(|c| c["condition"]["memory"] == memory).unwrap();
    assert_eq!(of("ll")["final_scores"]["runs_sd"], 0.0);
    assert!(of("ll")["final_iqm_95"].is_null());
    assert_eq!(of("ll")["no_interval_because"]["final_iqm_95"], "all 30 runs score 16");
    assert!(of("cll")["final_scores"]["runs_sd"].as_f64().unwrap() > 1.0, "CLL varies: {}", of("cll"));
    assert_eq!(
        of("cll")["no_interval_because"]["final_iqm_95"],
        "every bootstrap resample gives 16: no spread to bound"
    );
    // Layers halt: no run-averaged curve, and the forgetting table says why in every row.
    let md = stdout_of(&["report", q_ll.to_str().unwrap(), q_cll.to_str().unwrap()]);
    for c in conditions {
        assert!(c["forgetting"].is_null());
        assert!(c["no_forgetting_curve_because"].as_str().unwrap().contains("a layer halted early"), "{c}");
        assert_eq!(c["mfm_even_per_run"]["n"], 30);
    }
    assert_eq!(
        md.matches("| 30 | – (no run-averaged curve: its runs' layers ran different numbers").count(),
        2,
        "{md}"
    );

    // One run, two runs: no interval, no test, and the report says which.
    for (runs, interval, test) in [
        ("1", "n = 1 pairs: too few for an interval", Some("n = 1 pairs: no test")),
        ("2", "n = 2 pairs: too few for an interval", None),
    ] {
        let (a, b) = (d.join(format!("ll{runs}.jsonl")), d.join(format!("cll{runs}.jsonl")));
        lotz_batch(&a, runs, "q", "ll", &[]);
        lotz_batch(&b, runs, "q", "cll", &[]);
        let json = report_json(&[&a, &b]);
        let c = &json["comparisons"][0];
        assert_eq!(c["n_pairs"].as_u64(), Some(runs.parse().unwrap()));
        assert_eq!(c["no_interval_because"]["mean_difference_95"], interval, "{c}");
        if let Some(test) = test {
            assert_eq!(c["no_test_because"], test, "{c}");
        }
        let condition = &json["conditions"][0];
        assert_eq!(
            condition["no_interval_because"]["final_iqm_95"],
            format!("n = {runs}: too few runs for an interval")
        );
        assert!(json["transfer"][0]["jumpstart_95"].is_null());
        assert_eq!(json["transfer"][0]["no_interval_because"]["jumpstart_95"], interval);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn transfer_on_a_scenario_whose_layers_halt_uses_every_run_aligned_by_layer() {
    let d = dir("halting-transfer");
    let (ll, cll_file) = (d.join("q-ll.jsonl"), d.join("q-cll.jsonl"));
    lotz_batch(&ll, "30", "q", "ll", &[]);
    lotz_batch(&cll_file, "30", "q", "cll", &[]);
    let json = report_json(&[&ll, &cll_file]);
    let t = &json["transfer"][0];
    assert_eq!((t["n_cll"].as_u64(), t["n_ll"].as_u64(), t["n_pairs"].as_u64()), (Some(30), Some(30), Some(30)), "{t}");
    assert_eq!(t["design_words"], "paired on run seed");
    // Every run's final layer from its own start: the longest is compared, the others held.
    let records: Vec<serde_json::Value> = [&ll, &cll_file]
        .iter()
        .flat_map(|f| {
            std::fs::read_to_string(f).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect::<Vec<_>>()
        })
        .collect();
    let finals: Vec<u64> =
        records.iter().map(|r| r["layers"].as_array().unwrap().last().unwrap()["episodes"].as_u64().unwrap()).collect();
    let longest = *finals.iter().max().unwrap();
    assert!(finals.iter().any(|&e| e != longest), "some final layers halted earlier: {finals:?}");
    assert_eq!(t["episodes"].as_u64(), Some(longest));
    assert_eq!(t["halted_runs"].as_u64(), Some(finals.iter().filter(|&&e| e < longest).count() as u64));
    let md = stdout_of(&["report", ll.to_str().unwrap(), cll_file.to_str().unwrap()]);
    assert!(md.contains("| paired on run seed | 30 pairs |"), "{md}");
    // Largest drops of one size are said to tie, and ranked by MFM-Even per run, lowest first.
    let ties: Vec<f64> = md
        .lines()
        .filter(|l| l.contains("a tie of") && l.contains("q-cll.jsonl"))
        .map(|l| l.split("ranked by MFM-Even per run ").nth(1).unwrap().split(')').next().unwrap().parse().unwrap())
        .collect();
    assert!(ties.len() > 1 && ties.windows(2).all(|w| w[0] <= w[1]), "{ties:?}\n{md}");
    // MFM-Even per run has one source: each record's own value, under that name everywhere.
    let mean_of = |file: &Path| -> f64 {
        let values: Vec<f64> = std::fs::read_to_string(file)
            .unwrap()
            .lines()
            .map(|l| {
                serde_json::from_str::<serde_json::Value>(l).unwrap()["forgetting"]["mfm_even"]["mean"]
                    .as_f64()
                    .unwrap()
            })
            .collect();
        values.iter().sum::<f64>() / values.len() as f64
    };
    let conditions = json["conditions"].as_array().unwrap();
    for (file, memory) in [(&cll_file, "cll"), (&ll, "ll")] {
        let c = conditions.iter().find(|c| c["condition"]["memory"] == memory).unwrap();
        let reported = c["mfm_even_per_run"]["runs_mean"].as_f64().unwrap();
        assert!((reported - mean_of(file)).abs() < 1e-12, "{memory}: {reported}");
    }
    let mfm = json["comparisons"].as_array().unwrap().iter().find(|c| c["measure"] == "MFM-Even per run").unwrap();
    let difference = mfm["mean_difference"].as_f64().unwrap();
    assert!((difference - (mean_of(&cll_file) - mean_of(&ll))).abs() < 1e-12, "{difference}");
    assert!(!md.contains("lowest MFM-Even:") && md.contains("lowest MFM-Even per run:"), "{md}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_comparisons_holm_family_is_its_question_not_the_files_beside_it() {
    let d = dir("family");
    let (ll, cll_file) = (d.join("ll.jsonl"), d.join("cll.jsonl"));
    batch(&ll, &["--memory", "ll", "--learner", "q"]);
    batch(&cll_file, &["--memory", "cll", "--learner", "q"]);
    let (lotz_ll, lotz_cll) = (d.join("lotz-ll.jsonl"), d.join("lotz-cll.jsonl"));
    lotz_batch(&lotz_ll, "6", "q", "ll", &[]);
    lotz_batch(&lotz_cll, "6", "q", "cll", &[]);
    let holm = |json: &serde_json::Value| -> Vec<(String, serde_json::Value, serde_json::Value)> {
        json["comparisons"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["a"]["scenario"] == "uav-quick")
            .map(|c| {
                let headline = c["tests"].as_array().unwrap().iter().find(|t| t["headline"] == true).unwrap();
                (c["measure"].as_str().unwrap().to_string(), headline["p_holm"].clone(), c["holm_family_size"].clone())
            })
            .collect()
    };
    let alone = report_json(&[&ll, &cll_file]);
    let beside = report_json(&[&ll, &cll_file, &lotz_ll, &lotz_cll]);
    assert_eq!(holm(&alone).len(), 2);
    assert_eq!(holm(&alone), holm(&beside));
    assert!(holm(&alone).iter().all(|(_, p, m)| p.is_f64() && *m == 2), "{:?}", holm(&alone));
    let families: Vec<&str> =
        beside["multiplicity"]["families"].as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(families, ["lotz-8 q", "uav-quick q"]);
    // Only the headline test is adjusted; the others are unadjusted sensitivity checks.
    for c in beside["comparisons"].as_array().unwrap() {
        for t in c["tests"].as_array().unwrap().iter().filter(|t| t["headline"] == false) {
            assert!(t["p_holm"].is_null(), "{t}");
        }
    }
    let md = stdout_of(&["report", ll.to_str().unwrap(), cll_file.to_str().unwrap()]);
    assert!(md.contains("(uav-quick q, m = 2)") && md.contains("Families: uav-quick q: m = 2."), "{md}");
    std::fs::remove_dir_all(&d).unwrap();
}
