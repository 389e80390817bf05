#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `cll completions SHELL` and `cll man`: generated from the clap definitions, so every command
//! and option the binary takes is in them.

use std::process::Command;

use clap::CommandFactory;

fn cll(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap())
}

fn subcommands() -> Vec<String> {
    cll_lab::cli::Cli::command().get_subcommands().map(|c| c.get_name().to_string()).collect()
}

#[test]
fn completions_name_every_command_and_the_run_options() {
    for (shell, opening) in [("bash", "_cll() {"), ("zsh", "#compdef cll"), ("fish", "complete -c cll")] {
        let (code, script) = cll(&["completions", shell]);
        assert_eq!(code, 0, "{shell}");
        assert!(script.contains(opening), "{shell}: {}", &script[..200.min(script.len())]);
        for name in subcommands() {
            assert!(script.contains(&name), "{shell}: no {name}");
        }
        for option in ["set", "grid", "shard", "resume", "slurm", "table"] {
            assert!(script.contains(option), "{shell}: no --{option}");
        }
    }
    let (code, _) = cll(&["completions", "tcsh"]);
    assert_eq!(code, 2);
}

#[test]
fn the_bash_script_is_valid_bash() {
    let (_, script) = cll(&["completions", "bash"]);
    let path = std::env::temp_dir().join(format!("cll-completions-{}.bash", std::process::id()));
    std::fs::write(&path, script).unwrap();
    let checked = Command::new("bash").arg("-n").arg(&path).output();
    std::fs::remove_file(&path).unwrap();
    if let Ok(out) = checked {
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn the_man_page_describes_cll_and_lists_its_commands() {
    let (code, page) = cll(&["man"]);
    assert_eq!(code, 0);
    assert!(page.contains(".TH cll 1"), "{page}");
    assert!(page.contains(".SH SUBCOMMANDS"), "{page}");
    for name in subcommands() {
        assert!(page.contains(&format!("cll\\-{}", name.replace('-', "\\-"))) || page.contains(&name), "no {name}");
    }
}

/// zsh takes `cll`'s first word as a command or a scenario in one position, and dispatches on
/// it: with the scenario in a position of its own, `cll run uav-<Tab>` completed `run` as the
/// scenario and offered nothing of `run`'s.
#[test]
fn the_zsh_script_completes_a_command_s_arguments_after_the_command() {
    let (_, script) = cll(&["completions", "zsh"]);
    assert!(!script.contains("'::scenario -- Scenario to open"), "the scenario has a position of its own");
    let first = script.lines().find(|l| l.contains("_cll_commands'")).unwrap_or_default();
    assert!(first.contains("names:built-in:(lotz-8 lotz-20 uav-paper uav-quick uav-mono)"), "{first}");
    assert!(script.contains("case $line[1] in") && !script.contains("$line[2]"), "dispatched on the first word");
    assert!(script.contains("lotz lotz-ll-cll lotz-ea-q lotz-reintroduction uav-refuel"), "no lessons");
}

/// Where the shells are installed, the scripts load and complete the built-in names (zsh is
/// checked for its syntax, fish by its own completer); each one missing is said and skipped.
#[test]
fn the_scripts_load_in_their_shells_and_complete_the_names() {
    let dir = std::env::temp_dir().join(format!("cll-completions-shells-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shell = |name: &str, args: &[&str]| Command::new(name).args(args).output().ok();
    let (_, zsh) = cll(&["completions", "zsh"]);
    std::fs::write(dir.join("_cll"), zsh).unwrap();
    match shell("zsh", &["-n", dir.join("_cll").to_str().unwrap()]) {
        Some(out) => assert!(out.status.success(), "zsh: {}", String::from_utf8_lossy(&out.stderr)),
        None => eprintln!("zsh is not installed: its script's syntax is not checked"),
    }
    let (_, fish) = cll(&["completions", "fish"]);
    std::fs::write(dir.join("cll.fish"), fish).unwrap();
    let source = format!("source {}", dir.join("cll.fish").display());
    for (line, expected) in [
        ("cll run uav-", "uav-quick"),
        ("cll walkthrough lotz-", "lotz-reintroduction"),
        ("cll man wa", "walkthrough"),
        ("cll tui --learner ", "q"),
    ] {
        let script = format!("{source}; complete -C '{line}'");
        match shell("fish", &["--no-config", "-c", &script]) {
            Some(out) => {
                let offered = String::from_utf8_lossy(&out.stdout);
                assert!(offered.lines().any(|l| l.split('\t').next() == Some(expected)), "fish, {line}: {offered}");
            }
            None => {
                eprintln!("fish is not installed: its completions are not tried");
                break;
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
