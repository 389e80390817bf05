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
