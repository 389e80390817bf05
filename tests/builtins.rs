//! Every built-in scenario parses, every file in `scenarios/` is built in, and `cll scenarios`
//! lists and prints them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use cll_lab::Lab;
use cll_lab::scenario::{self, Overrides, Registry};

#[test]
fn every_builtin_parses_and_builds_a_run() {
    for b in Registry::builtin().builtins() {
        let parsed = scenario::parse(b.text, b.name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(parsed.name, b.name, "a built-in's name matches its file name");
        assert!(!parsed.description.is_empty(), "{} has a description", b.name);
        Lab::open(&Registry::builtin(), b.name, &Overrides::default()).unwrap();
    }
}

#[test]
fn every_scenario_file_is_built_in() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".json").map(str::to_string))
        .collect();
    files.sort();
    let mut names: Vec<String> = Registry::builtin().builtins().iter().map(|b| b.name.to_string()).collect();
    names.sort();
    assert_eq!(files, names);
}

#[test]
fn the_interface_names_exist() {
    for name in ["lotz-8", "lotz-20"] {
        assert!(scenario::builtin(name).is_some(), "{name}");
    }
}

#[test]
fn cll_scenarios_lists_and_prints_them() {
    let list = Command::new(env!("CARGO_BIN_EXE_cll")).arg("scenarios").output().unwrap();
    assert!(list.status.success());
    let text = String::from_utf8(list.stdout).unwrap();
    assert_eq!(text.lines().count(), Registry::builtin().builtins().len());
    for b in Registry::builtin().builtins() {
        assert!(text.lines().any(|l| l.starts_with(b.name)), "{} listed", b.name);
        let one = Command::new(env!("CARGO_BIN_EXE_cll")).args(["scenarios", b.name]).output().unwrap();
        assert!(one.status.success());
        assert_eq!(String::from_utf8(one.stdout).unwrap(), b.text, "printed as shipped, ready to edit");
    }
}
