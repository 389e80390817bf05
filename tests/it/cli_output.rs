//! Snapshots of the command line's text output (kept in the top-level `snapshots/`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

fn cll(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).unwrap()
}

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_omit_expression(true);
    s.set_prepend_module_to_snapshot(false);
    s
}

#[test]
fn run_text_table_of_the_8_bit_example() {
    settings().bind(|| {
        insta::assert_snapshot!("cli_run_lotz-8_seed-1_ll", cll(&["run", "lotz-8", "--seed", "1"]));
        insta::assert_snapshot!(
            "cli_run_lotz-20_seed-1_cll",
            cll(&["run", "lotz-20", "--seed", "1", "--memory", "cll"])
        );
    });
}

#[test]
fn scenario_list() {
    settings().bind(|| insta::assert_snapshot!("cli_scenarios", cll(&["scenarios"])));
}

#[test]
fn explain_in_markdown_and_json() {
    settings().bind(|| {
        insta::assert_snapshot!("cli_explain_lotz-8_ll", cll(&["explain", "lotz-8", "--memory", "ll"]));
        insta::assert_snapshot!(
            "cli_explain_lotz-8_ll_event-1_json",
            cll(&["explain", "lotz-8", "--memory", "ll", "--event", "1", "--format", "json"])
        );
        insta::assert_snapshot!(
            "cli_explain_lotz-8_ll_pair-0-3",
            cll(&["explain", "lotz-8", "--memory", "ll", "--pair", "0:3"])
        );
        insta::assert_snapshot!(
            "cli_explain_lotz-8_ll_pair-0-3_json",
            cll(&["explain", "lotz-8", "--memory", "ll", "--pair", "0:3", "--format", "json"])
        );
        // Filters that leave nothing say so, with how many events the run has.
        insta::assert_snapshot!(
            "cli_explain_lotz-8_ll_no_match",
            cll(&["explain", "lotz-8", "--memory", "ll", "--event", "1", "--subtask", "tz"])
        );
        // Q-learning's reference is its training episode's score: a drop restoring cannot end is
        // said to be one, with what the reference policy scores greedily.
        insta::assert_snapshot!(
            "cli_explain_lotz-8_q_ll_event-1",
            cll(&["explain", "lotz-8", "--learner", "q", "--memory", "ll", "--event", "1"])
        );
    });
}

/// What `cll explain` cannot find is a usage error (exit 2) that names what there is.
#[test]
fn explain_refuses_events_and_pairs_the_run_does_not_have() {
    for (args, message) in [
        (&["--event", "99"][..], "error: --event 99: the run has 2 forgetting events (1 to 2)"),
        (&["--subtask", "fly"][..], "error: --subtask: unknown subtask \"fly\"; allowed: lo, tz, lotz"),
        (&["--layer", "4"][..], "error: --layer: no layer 4; the run has layers 1 to 3"),
        (&["--pair", "B:1"][..], "error: --pair: no agent \"B\"; the run's agents are bitstring (or 0 to 0)"),
        (&["--pair", "bitstring:8"][..], "error: --pair: no state 8; the domain's states are 0 to 7"),
        (&["--pair", "x"][..], "expected AGENT:STATE"),
        (&["--pair", "0:2", "--event", "99"][..], "cannot be used with"),
        (&["--pair", "0:2", "--layer", "7"][..], "cannot be used with"),
        (&["--pair", "0:2", "--subtask", "nope"][..], "cannot be used with"),
        (&["--pair", "0:2", "--at", "lowest"][..], "cannot be used with"),
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_cll"))
            .args(["explain", "lotz-8", "--memory", "ll"])
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// Every README block that shows a `$ cll …` command (a line of its own, right after the
/// block's opening fence) shows what that command prints now; a block ending in `...` shows
/// its beginning.
#[test]
fn the_readmes_shown_outputs_are_what_the_commands_print() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let mut checked = 0;
    for block in readme.split("```\n$ cll ").skip(1) {
        let (command, rest) = block.split_once('\n').unwrap();
        let shown = &rest[..rest.find("```").unwrap()];
        let args: Vec<&str> = command.split_whitespace().collect();
        let printed = cll(&args);
        match shown.strip_suffix("...\n") {
            Some(start) => assert!(printed.starts_with(start), "README: $ cll {command}\n{printed}"),
            None => assert_eq!(printed.trim_end(), shown.trim_end(), "README: $ cll {command}"),
        }
        checked += 1;
    }
    assert!(checked >= 1);
}

/// `explain --from` explains a batch's run as the batch ran it: the same output as naming its
/// scenario, choices and run seed; by `--line` too. `--pair` takes a state's words for its id.
#[test]
fn explain_from_a_batch_is_the_run_it_records_and_pairs_take_state_words() {
    let dir = std::env::temp_dir().join(format!("cll-cli-output-explain-from-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("q.jsonl");
    let file = file.to_str().unwrap();
    cll(&["batch", "lotz-8", "--learner", "q", "--memory", "cll", "--runs", "2", "--out", file]);
    let records: Vec<serde_json::Value> =
        std::fs::read_to_string(file).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    for (line, record) in records.iter().enumerate() {
        let (run, seed) = (record["run"].as_u64().unwrap().to_string(), record["seed"].as_u64().unwrap().to_string());
        let direct =
            cll(&["explain", "lotz-8", "--learner", "q", "--memory", "cll", "--seed", &seed, "--format", "json"]);
        assert_eq!(cll(&["explain", "--from", file, "--run", &run, "--format", "json"]), direct, "run {run}");
        let line = (line + 1).to_string();
        assert_eq!(cll(&["explain", "--from", file, "--line", &line, "--format", "json"]), direct, "run {run}");
    }
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(records.len(), 2);
    let by_words = cll(&["explain", "lotz-8", "--memory", "ll", "--pair", "bitstring:BIT  3"]);
    assert_eq!(by_words, cll(&["explain", "lotz-8", "--memory", "ll", "--pair", "0:3"]));
    // States 1 and 17 are both "airborne low" in words (a buffer of none or of one cell); a UAV
    // deciding is never without one, so the run meets only 17 (REFERENCE-SIM §3).
    let uav = ["explain", "uav-quick", "--learner", "q", "--episodes", "20"];
    let words = cll(&[&uav[..], &["--pair", "B:airborne low"]].concat());
    assert!(words.contains("## History of B in state airborne low (17)"), "{words}");
    assert_eq!(words, cll(&[&uav[..], &["--pair", "B:17"]].concat()));
}

/// The states each run's events name, as `cll explain --from FILE --run I` names them, with the
/// runs whose smallest restoring set holds each.
fn explained_states(file: &str, run: u64, filters: &[&str]) -> (BTreeSet<u64>, BTreeSet<u64>) {
    let run = run.to_string();
    let args = [&["explain", "--from", file, "--run", &run, "--format", "json"][..], filters].concat();
    let explained: serde_json::Value = serde_json::from_str(&cll(&args)).unwrap();
    let (mut named, mut in_set) = (BTreeSet::new(), BTreeSet::new());
    for event in explained["events"].as_array().unwrap() {
        named.extend(event["pairs"].as_array().unwrap().iter().map(|p| p["state"].as_u64().unwrap()));
        if let Some(pairs) = event["restoring"]["pairs"].as_array() {
            in_set.extend(pairs.iter().map(|p| p[1].as_u64().unwrap()));
        }
    }
    (named, in_set)
}

/// Over 20 lotz-20 EA LL runs (and a CLL batch, a subtask and a layer chosen), every state's
/// run count, run list and restoring-set count are what `cll explain --from … --run I` names
/// run by run; the never-changed states are named by no run; the JSON is the same whatever the
/// thread count.
#[test]
fn the_atlas_counts_what_explain_names_run_by_run() {
    let dir = std::env::temp_dir().join(format!("cll-cli-output-atlas-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (memory, filters) in [("ll", &[][..]), ("cll", &["--subtask", "tz", "--layer", "3", "--at", "drop"][..])] {
        let file = dir.join(format!("{memory}.jsonl"));
        let file = file.to_str().unwrap();
        cll(&["batch", "lotz-20", "--memory", memory, "--runs", "20", "--out", file]);
        let atlas_args = [&["atlas", file, "--format", "json"][..], filters].concat();
        let text = cll(&[&atlas_args[..], &["--jobs", "1"]].concat());
        assert_eq!(text, cll(&[&atlas_args[..], &["--jobs", "2"]].concat()), "thread count");
        let atlas: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(atlas["schema"], "cll-atlas/1");
        assert_eq!(atlas["runs"], 20);
        let explain_filters: Vec<&str> =
            if filters.is_empty() { vec!["--subtask", "lo", "--at", "lowest"] } else { filters.to_vec() };
        let mut runs_of: BTreeMap<u64, Vec<u64>> = BTreeMap::new();
        let mut in_set_of: BTreeMap<u64, u64> = BTreeMap::new();
        for (index, run) in atlas["run_list"].as_array().unwrap().iter().enumerate() {
            let (named, in_set) = explained_states(file, run["run"].as_u64().unwrap(), &explain_filters);
            for s in named {
                runs_of.entry(s).or_default().push(index as u64);
            }
            for s in in_set {
                *in_set_of.entry(s).or_default() += 1;
            }
        }
        let states = atlas["states"].as_array().unwrap();
        assert!(!states.is_empty(), "{memory}: some state is named");
        let listed: BTreeMap<u64, Vec<u64>> = states
            .iter()
            .map(|s| {
                let runs: Vec<u64> = s["in_runs"].as_array().unwrap().iter().map(|r| r.as_u64().unwrap()).collect();
                assert_eq!(s["runs"].as_u64().unwrap(), runs.len() as u64);
                (s["state"].as_u64().unwrap(), runs)
            })
            .collect();
        assert_eq!(listed, runs_of, "{memory}: runs per state");
        for s in states {
            let state = s["state"].as_u64().unwrap();
            assert_eq!(s["in_restoring_set"].as_u64().unwrap(), in_set_of.get(&state).copied().unwrap_or(0));
            assert_eq!(s["in_ltm"].is_null(), memory == "ll", "{memory}: long-term memory columns");
        }
        for s in atlas["never_changed"].as_array().unwrap() {
            assert!(!runs_of.contains_key(&s["state"].as_u64().unwrap()), "{memory}: never changed yet named: {s}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn atlas_in_markdown() {
    let dir = std::env::temp_dir().join(format!("cll-cli-output-atlas-md-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    cll(&["batch", "lotz-8", "--memory", "cll", "--runs", "4", "--out", file.to_str().unwrap()]);
    // Paths in the output are the ones given: run from the folder so that they do not vary.
    let output = Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["atlas", "b.jsonl", "--subtask", "lo"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    settings().bind(|| insta::assert_snapshot!("cli_atlas_lotz-8_cll", String::from_utf8(output.stdout).unwrap()));
    std::fs::remove_dir_all(&dir).ok();
}

/// LO*TZ under a built-in name of its own, registered as a program outside the library
/// registers its domain: only a registry holding it knows the scenario `mini`.
mod outside {
    use cll_lab::builtin::lotz::{Lotz, LotzConfig, LotzDomainSpec};
    use cll_lab::scenario::{Builtin, Cost, Registry, Spec, ValidScenario};

    const MINI: &str = r#"{
  "name": "mini",
  "description": "4-bit LO*TZ known only to the registry that holds it",
  "seed": 3,
  "domain": { "lotz": { "bits": 4 } },
  "learner": "ea",
  "memory": "cll",
  "ltm_probability": 0.5,
  "ea": { "mutation_rate": 0.25, "mutation_draw": "other" },
  "layers": [
    { "name": "Leading ones", "subtask": "lo", "episodes": 60 },
    { "name": "Trailing zeros", "subtask": "tz", "episodes": 60 },
    { "name": "LO*TZ", "subtask": "lotz", "episodes": 60 }
  ]
}
"#;

    struct MiniLotz;

    impl Spec for MiniLotz {
        const KIND: &'static str = "lotz";
        type Config = LotzConfig;
        type Domain = Lotz;

        fn builtins(&self) -> Vec<Builtin> {
            vec![Builtin { name: "mini", text: MINI }]
        }

        fn problems(&self, config: &LotzConfig, fail: &mut dyn FnMut(String, String)) {
            <LotzDomainSpec as Spec>::problems(&LotzDomainSpec, config, fail)
        }

        fn subtask_ids(&self, config: &LotzConfig) -> Vec<&'static str> {
            <LotzDomainSpec as Spec>::subtask_ids(&LotzDomainSpec, config)
        }

        fn score_max(&self, config: &LotzConfig, subtask: &str) -> Option<f64> {
            <LotzDomainSpec as Spec>::score_max(&LotzDomainSpec, config, subtask)
        }

        fn cost(&self, config: &LotzConfig) -> Cost {
            <LotzDomainSpec as Spec>::cost(&LotzDomainSpec, config)
        }

        fn domain(&self, config: &LotzConfig, scenario: &ValidScenario) -> Lotz {
            <LotzDomainSpec as Spec>::domain(&LotzDomainSpec, config, scenario)
        }
    }

    /// One command line run in this process on `registry`: its output, or its error's words.
    fn run(registry: &Registry, args: &[&str]) -> Result<String, String> {
        use clap::Parser;
        let cli = cll_lab::cli::Cli::try_parse_from(std::iter::once("cll").chain(args.iter().copied()))
            .map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        cll_lab::cli::run(cli, registry, &mut out).map_err(|e| e.to_string())?;
        Ok(String::from_utf8(out).unwrap())
    }

    #[test]
    fn a_registrys_own_domain_reaches_every_command_that_reopens_its_scenario() {
        let dir = std::env::temp_dir().join(format!("cll-outside-domain-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let batch = dir.join("mini.jsonl").display().to_string();
        let sweep = dir.join("sweep").display().to_string();
        let registry = Registry::builtin().with(MiniLotz);
        run(&registry, &["batch", "mini", "--runs", "3", "--out", &batch]).unwrap();

        let explained = run(&registry, &["explain", "--from", &batch, "--run", "1"]).unwrap();
        assert!(explained.contains("mini"), "{explained}");
        let json = run(&registry, &["explain", "--from", &batch, "--line", "2", "--format", "json"]).unwrap();
        assert_eq!(
            json,
            run(&registry, &["explain", "mini", "--seed", &seed_of_run(&batch, 1), "--format", "json"]).unwrap()
        );
        let atlas = run(&registry, &["atlas", &batch]).unwrap();
        assert!(atlas.contains("mini") && atlas.contains("3 runs"), "{atlas}");
        let report = run(&registry, &["report", &batch]).unwrap();
        assert!(report.contains("### mini ea cll paper (3 runs)"), "{report}");
        run(&registry, &["sweep", "mini", "--grid", "ea.mutation_rate=0.125,0.25", "--runs", "2", "--out", &sweep])
            .unwrap();
        let table = run(&registry, &["sweep", &sweep, "--table"]).unwrap();
        assert!(table.contains("ea.mutation_rate=0.25"), "{table}");
        let swept = run(&registry, &["report", &sweep]).unwrap();
        assert!(swept.contains("mini"), "{swept}");

        // The built-in domains alone do not know `mini`: each of these read it through the
        // registry given, not the built-in one.
        let builtin = Registry::builtin();
        for args in [
            vec!["explain", "--from", batch.as_str(), "--run", "0"],
            vec!["atlas", batch.as_str()],
            vec!["sweep", sweep.as_str(), "--table"],
        ] {
            let refused = run(&builtin, &args).unwrap_err();
            assert!(
                refused.contains("mini") && refused.contains("no built-in scenario of that name"),
                "{args:?}: {refused}"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The run seed of run `run` of the batch file at `path`.
    fn seed_of_run(path: &str, run: u64) -> String {
        let text = std::fs::read_to_string(path).unwrap();
        let record = text
            .lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
            .find(|r| r["run"] == run)
            .unwrap();
        record["seed"].to_string()
    }
}

/// `cll bench` with scenarios: the built-in conditions' lines as ever, then one line per named
/// scenario (an imported original config here) at the budget and runs asked for.
#[test]
fn bench_measures_named_scenarios_after_the_built_in_conditions() {
    let dir = std::env::temp_dir().join(format!("cll-bench-scenarios-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xml = dir.join("EA_4UAV_LL.xml");
    std::fs::write(&xml, crate::support::original_configs::config_xml("EA_4UAV_LL")).unwrap();
    let json = dir.join("EA_4UAV_LL.json");
    std::fs::write(&json, cll(&["scenarios", "import", xml.to_str().unwrap()])).unwrap();
    let args = ["bench", "--episodes", "2", json.to_str().unwrap(), "lotz-8", "--runs", "2", "--profile", "paper"];
    let out = cll(&args);
    std::fs::remove_dir_all(&dir).unwrap();
    let names: Vec<&str> = out.lines().map(|l| l.split("  ").next().unwrap_or("")).collect();
    assert_eq!(
        names[..7],
        [
            "workload",
            "baseline: 20M generator draws",
            "ea paper (uav-paper, 2 episodes a layer)",
            "q paper (uav-paper, 2 episodes a layer)",
            "q compat-2014 (uav-paper, 2 episodes a layer)",
            "EA_4UAV_LL: ea paper ll (2 episodes a layer, 2 runs)",
            "lotz-8: ea paper ll (2 episodes a layer, 2 runs)",
        ],
        "{out}"
    );
    for line in &out.lines().collect::<Vec<_>>()[5..7] {
        let steps: u64 = line.split_whitespace().rev().nth(3).unwrap().parse().unwrap();
        assert!(steps > 0, "{line}");
    }
    // Scenario options need scenarios.
    let alone = Command::new(env!("CARGO_BIN_EXE_cll")).args(["bench", "--runs", "2"]).output().unwrap();
    assert_eq!(alone.status.code(), Some(2), "{}", String::from_utf8_lossy(&alone.stderr));
}
