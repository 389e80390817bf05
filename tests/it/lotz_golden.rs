//! The paper's LO*TZ example through `cll run`: each layer drives out the previous one's knowledge
//! and the final layer finds the balanced optimum, for every seed, with and without CLL.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use serde_json::Value;

fn run_json(scenario: &str, memory: &str, seed: u64) -> (Vec<u8>, Value) {
    let output = Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["run", scenario, "--memory", memory, "--seed", &seed.to_string(), "--format", "json"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json = serde_json::from_slice(&output.stdout).unwrap();
    (output.stdout, json)
}

/// `(lo, tz, lotz)` at each layer end.
fn layer_scores(report: &Value) -> Vec<(u64, u64, u64)> {
    report["layers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            let s = &l["scores"];
            (s["lo"].as_u64().unwrap(), s["tz"].as_u64().unwrap(), s["lotz"].as_u64().unwrap())
        })
        .collect()
}

fn check_example(scenario: &str, memory: &str, n: u64) {
    for seed in 1..=50 {
        let (_, report) = run_json(scenario, memory, seed);
        let scores = layer_scores(&report);
        assert_eq!(scores.len(), 3, "seed {seed}");
        let (lo1, tz1, _) = scores[0];
        let (lo2, tz2, _) = scores[1];
        let (lo3, tz3, lotz3) = scores[2];
        assert_eq!((lo1, tz1), (n, 0), "{scenario} {memory} seed {seed}: layer 1");
        assert_eq!((lo2, tz2), (0, n), "{scenario} {memory} seed {seed}: layer 2");
        assert_eq!((lo3, tz3, lotz3), (n / 2, n / 2, n * n / 4), "{scenario} {memory} seed {seed}: layer 3");
        assert_eq!(report["seed"], seed);
        assert_eq!(report["memory"], memory);
    }
}

#[test]
fn lotz_20_layered_learning_forgets_and_recovers_half() {
    check_example("lotz-20", "ll", 20);
}

#[test]
fn lotz_20_complementary_layered_learning_reaches_the_same_optimum() {
    check_example("lotz-20", "cll", 20);
}

#[test]
fn lotz_8_layered_learning_reaches_8_8_16() {
    check_example("lotz-8", "ll", 8);
}

#[test]
fn lotz_8_complementary_layered_learning_reaches_8_8_16() {
    check_example("lotz-8", "cll", 8);
}

#[test]
fn the_json_carries_the_interface_fields() {
    let (_, report) = run_json("lotz-8", "cll", 3);
    for field in ["schema", "version", "scenario", "scenario_hash", "seed", "learner", "memory", "layers", "pairs"] {
        assert!(report.get(field).is_some(), "missing {field}");
    }
    assert_eq!(report["schema"], "cll-run/1");
    assert_eq!(report["learner"], "ea");
    assert!(report["agent_steps"].as_u64().unwrap() > 0);
    assert!(report["forgetting"]["mfm_even"]["mean"].is_number());
    // Layer 2 turns all eight ones into zeros.
    let first = &report["pairs"]["between"][0];
    assert_eq!((first["from"].as_u64(), first["to"].as_u64(), first["changes"].as_u64()), (Some(0), Some(1), Some(8)));
    // CLL stored every bit after layers 1 and 2.
    assert_eq!(report["pairs"]["ltm_entries"], 16);
}

#[test]
fn same_seed_gives_identical_bytes_and_different_seeds_differ() {
    let (a, _) = run_json("lotz-20", "cll", 11);
    let (b, _) = run_json("lotz-20", "cll", 11);
    assert_eq!(a, b);
    let (c, _) = run_json("lotz-20", "cll", 12);
    assert_ne!(a, c);
}
