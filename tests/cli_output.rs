//! Snapshots of the command line's text output (kept in the top-level `snapshots/`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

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
