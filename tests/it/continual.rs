#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The continual-learning metrics in `cll run --format json` are those of the layer-end scores it
//! prints beside them (docs/continual.md).

use std::process::Command;

use serde_json::Value;

fn run(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn lotz_metrics_follow_from_the_layer_end_scores() {
    let v = run(&["run", "lotz-20", "--seed", "3", "--format", "json"]);
    let layers = v["layers"].as_array().unwrap();
    let max = |s: &str| if s == "lotz" { 100.0 } else { 20.0 };
    let subtasks: Vec<&str> = layers.iter().map(|l| l["subtask"].as_str().unwrap()).collect();
    let r = |j: usize, i: usize| layers[j]["scores"][subtasks[i]].as_f64().unwrap() / max(subtasks[i]);
    let c = &v["continual"];
    let close = |a: &Value, b: f64| (a.as_f64().unwrap() - b).abs() < 1e-12;
    assert!(close(&c["average_accuracy"], (r(2, 0) + r(2, 1) + r(2, 2)) / 3.0), "{c}");
    assert!(close(&c["bwt"], ((r(2, 0) - r(0, 0)) + (r(2, 1) - r(1, 1))) / 2.0), "{c}");
    assert!(close(&c["forgetting"][0], r(0, 0).max(r(1, 0)) - r(2, 0)), "{c}");
    assert!(close(&c["forgetting"][1], r(1, 1) - r(2, 1)), "{c}");
    assert!(c["forgetting"][2].is_null());
    let fwt = c["fwt"].as_f64().unwrap();
    assert!((-1.0..=1.0).contains(&fwt), "{c}");
}

#[test]
fn one_layer_has_no_transfer_or_forgetting() {
    let v = run(&["run", "uav-mono", "--episodes", "3", "--format", "json"]);
    let c = &v["continual"];
    assert!(c["bwt"].is_null() && c["fwt"].is_null() && c["average_forgetting"].is_null(), "{c}");
    let survey = v["layers"][0]["scores"]["survey"].as_f64().unwrap();
    assert!((c["average_accuracy"].as_f64().unwrap() - survey).abs() < 1e-12, "{c}");
}
