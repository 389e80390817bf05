//! Every built-in scenario parses, every file in `scenarios/` is built in, and `cll scenarios`
//! lists and prints them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use cll_lab::Lab;
use cll_lab::builtin;
use cll_lab::scenario::{Overrides, Registry};

#[test]
fn every_builtin_parses_and_builds_a_run() {
    for b in Registry::builtin().builtins() {
        let parsed = builtin::parse(b.text, b.name).unwrap_or_else(|e| panic!("{e}"));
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
        assert!(builtin::builtin(name).is_some(), "{name}");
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

mod registry {
    use cll_lab::builtin::lotz::{LotzConfig, LotzDomainSpec};
    use cll_lab::builtin::uav::UavDomainSpec;
    use cll_lab::scenario::Registry;

    const LOTZ: &str = r#"{"name": "x", "seed": 1, "domain": {"lotz": {"bits": 4}}, "learner": "ea", "memory": "ll",
        "layers": [{"name": "a", "subtask": "lo", "episodes": 5}]}"#;

    fn problems(registry: &Registry, text: &str) -> Vec<String> {
        match registry.parse(text, "t.json") {
            Ok(_) => Vec::new(),
            Err(e) => e.problems.iter().map(|p| format!("{}: {}", p.location, p.message)).collect(),
        }
    }

    #[test]
    fn a_domain_is_read_only_by_a_registry_that_has_it() {
        assert!(problems(&Registry::builtin(), LOTZ).is_empty());
        let said = problems(&Registry::empty().with(UavDomainSpec), LOTZ);
        assert_eq!(said.len(), 1, "{said:?}");
        assert!(said[0].starts_with("domain (line 1, column "), "{said:?}");
        assert!(said[0].ends_with("unknown variant `lotz`, expected `uav`"), "{said:?}");
    }

    #[test]
    fn errors_about_the_domain_list_the_registry_s_domains() {
        let with = |domain: &str| LOTZ.replace(r#"{"lotz": {"bits": 4}}"#, domain);
        let two = problems(&Registry::builtin(), &with(r#"{"lotz": {"bits": 4}, "uav": {}}"#));
        assert_eq!(two, ["domain: must name exactly one domain (allowed: lotz, uav), got 2"]);
        let unknown = problems(&Registry::builtin(), &with(r#"{"grid": {}}"#));
        assert!(unknown[0].ends_with("unknown variant `grid`, expected `lotz` or `uav`"), "{unknown:?}");
        let number = problems(&Registry::builtin(), &with("3"));
        assert_eq!(
            number,
            [r#"domain: must be an object naming one domain ({"lotz": {...}} or {"uav": {...}}), got a number"#]
        );
        let lotz_only = problems(&Registry::empty().with(LotzDomainSpec), &with("3"));
        assert_eq!(lotz_only, [r#"domain: must be an object naming one domain ({"lotz": {...}}), got a number"#]);
    }

    #[test]
    fn a_later_domain_of_the_same_kind_takes_the_place_of_the_first() {
        let registry = Registry::builtin().with(LotzDomainSpec);
        assert_eq!(registry.kinds(), ["lotz", "uav"]);
        assert_eq!(registry.names(), ["lotz-8", "lotz-20", "uav-paper", "uav-quick", "uav-mono"]);
    }

    #[test]
    fn a_config_is_written_and_read_back_as_its_own_type() {
        let valid = Registry::builtin().parse(LOTZ, "t.json").unwrap();
        assert_eq!(serde_json::to_string(&valid.domain).unwrap(), r#"{"lotz":{"bits":4}}"#);
        assert_eq!(valid.domain.get::<LotzConfig>(), Some(&LotzConfig { bits: 4 }));
        assert_eq!(valid.domain.kind(), "lotz");
    }
}
