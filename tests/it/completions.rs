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
        ("cll man check ", "policies"),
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

/// Each of `man`'s words is completed from the names that may follow the words before it, in
/// bash and (where installed) fish: a command's own commands after it, no page after a command
/// that has none (bash falls back to files there, as it does wherever nothing is offered),
/// never the top-level names again.
#[test]
fn man_completes_each_word_from_the_commands_under_the_words_before() {
    let dir = std::env::temp_dir().join(format!("cll-completions-man-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, bash) = cll(&["completions", "bash"]);
    std::fs::write(dir.join("cll.bash"), bash).unwrap();
    let (_, fish) = cll(&["completions", "fish"]);
    std::fs::write(dir.join("cll.fish"), fish).unwrap();
    let fish_offers = |line: &str| -> Option<Vec<String>> {
        let script = format!("source {}; complete -C '{line}'", dir.join("cll.fish").display());
        let out = Command::new("fish").args(["--no-config", "-c", &script]).current_dir(&dir).output().ok()?;
        Some(String::from_utf8_lossy(&out.stdout).lines().map(|l| l.split('\t').next().unwrap().to_string()).collect())
    };
    let mut commands = subcommands();
    commands.sort();
    let pages = ["forgetting", "policies", "reference"];
    // The pages among what is offered (not options, not the folder's files).
    let names = |offered: &[String]| -> Vec<String> {
        let page = |n: &&String| commands.contains(n) || pages.contains(&n.as_str());
        let mut names: Vec<String> = offered.iter().filter(page).cloned().collect();
        names.sort();
        names
    };
    for (line, expected) in [
        ("cll man ", commands.clone()),
        ("cll man check ", vec!["forgetting".to_string(), "policies".to_string(), "reference".to_string()]),
        ("cll man check ref", vec!["reference".to_string()]),
        ("cll man run ", vec![]),
        ("cll man walkthrough ", vec![]),
    ] {
        assert_eq!(names(&bash_offers_in(&dir, &dir.join("cll.bash"), line)), expected, "bash, {line}");
        match fish_offers(line) {
            Some(offered) => assert_eq!(names(&offered), expected, "fish, {line}"),
            None => eprintln!("fish is not installed: `{line}` is not tried in it"),
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A mistyped shell gets the "did you mean" every other mistyped name gets.
#[test]
fn a_mistyped_shell_is_a_usage_error_naming_the_closest() {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(["completions", "zhs"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let error = String::from_utf8_lossy(&out.stderr);
    assert!(error.contains("a similar value exists: 'zsh'"), "{error}");
    assert!(error.contains("[possible values: bash, elvish, fish, powershell, zsh]"), "{error}");
}

/// Only where a file is named are files offered: an option that takes a number, a setting or
/// a name (`--set`, `--seed`, `--size`) offers nothing in bash, zsh or fish; `--cast`, `--out`
/// and `--handout` offer the files there.
#[test]
fn files_are_offered_only_where_a_file_is_named() {
    let dir = std::env::temp_dir().join(format!("cll-completions-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "").unwrap();
    let (_, bash) = cll(&["completions", "bash"]);
    std::fs::write(dir.join("cll.bash"), &bash).unwrap();
    let (_, fish) = cll(&["completions", "fish"]);
    std::fs::write(dir.join("cll.fish"), &fish).unwrap();
    let (_, zsh) = cll(&["completions", "zsh"]);
    let zsh_lines =
        |option: &str| -> Vec<&str> { zsh.lines().filter(|l| l.contains(&format!("--{option}=["))).collect() };
    for option in ["set", "seed", "episodes", "size", "max-curve-mb"] {
        let lines = zsh_lines(option);
        assert!(
            !lines.is_empty() && lines.iter().all(|l| !l.contains("_default") && !l.contains("_files")),
            "zsh: {lines:?}"
        );
    }
    for option in ["cast", "handout", "out"] {
        let lines = zsh_lines(option);
        assert!(!lines.is_empty() && lines.iter().all(|l| l.contains("_files")), "zsh: {lines:?}");
    }
    let fish_offers = |line: &str| -> Option<Vec<String>> {
        let script = format!("source {}; complete -C '{line}'", dir.join("cll.fish").display());
        let out = Command::new("fish").args(["--no-config", "-c", &script]).current_dir(&dir).output().ok()?;
        Some(String::from_utf8_lossy(&out.stdout).lines().map(|l| l.split('\t').next().unwrap().to_string()).collect())
    };
    for (line, files) in [
        ("cll run lotz-8 --set ", false),
        ("cll run lotz-8 --seed ", false),
        ("cll walkthrough lotz --size ", false),
        ("cll batch lotz-8 --runs ", false),
        ("cll replay x.replay --cast ", true),
        ("cll batch lotz-8 --out ", true),
        ("cll walkthrough lotz --handout ", true),
    ] {
        let offered = bash_offers_in(&dir, &dir.join("cll.bash"), line);
        assert_eq!(offered.iter().any(|o| o == "notes.txt"), files, "bash, {line}: {offered:?}");
        match fish_offers(line) {
            Some(offered) => assert_eq!(offered.iter().any(|o| o == "notes.txt"), files, "fish, {line}: {offered:?}"),
            None => eprintln!("fish is not installed: `{line}` is not tried in it"),
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// What bash offers after `line` in `dir`, with bash's own fallback to file names (`-o
/// bashdefault -o default`, as the script registers itself) when the function offers none.
fn bash_offers_in(dir: &std::path::Path, script: &std::path::Path, line: &str) -> Vec<String> {
    let driver = format!(
        r#"source {script}
line="$1"; read -ra COMP_WORDS <<< "$line"; [[ "$line" == *" " ]] && COMP_WORDS+=("")
COMP_CWORD=$(( ${{#COMP_WORDS[@]}} - 1 )); COMP_LINE="$line"; COMP_POINT=${{#line}}
_cll cll "${{COMP_WORDS[COMP_CWORD]}}" "${{COMP_WORDS[COMP_CWORD-1]}}"
if [[ ${{#COMPREPLY[@]}} -eq 0 ]]; then COMPREPLY=($(compgen -f -- "${{COMP_WORDS[COMP_CWORD]}}")); fi
printf '%s\n' "${{COMPREPLY[@]}}""#,
        script = script.display()
    );
    let out = Command::new("bash").args(["-c", &driver, "bash", line]).current_dir(dir).output().unwrap();
    assert!(out.status.success(), "bash, {line}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).lines().filter(|l| !l.is_empty()).map(str::to_string).collect()
}

/// fish, whose script clap writes with no positional argument, offers the shells after `cll
/// completions` as bash and zsh do.
#[test]
fn fish_offers_the_shells_after_completions() {
    let dir = std::env::temp_dir().join(format!("cll-completions-shellnames-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, fish) = cll(&["completions", "fish"]);
    assert!(
        fish.contains("__fish_cll_using_subcommand completions\" -f -a \"bash elvish fish powershell zsh\""),
        "{fish}"
    );
    std::fs::write(dir.join("cll.fish"), &fish).unwrap();
    let script = format!("source {}; complete -C 'cll completions '", dir.join("cll.fish").display());
    if let Ok(out) = Command::new("fish").args(["--no-config", "-c", &script]).current_dir(&dir).output() {
        let offered: Vec<String> =
            String::from_utf8_lossy(&out.stdout).lines().map(|l| l.split('\t').next().unwrap().to_string()).collect();
        for shell in ["bash", "fish", "zsh"] {
            assert!(offered.iter().any(|o| o == shell), "fish: no {shell}: {offered:?}");
        }
    } else {
        eprintln!("fish is not installed: its completions are not tried");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `cll man replay` lists every command a script may hold: the list an unknown action's error
/// points to, as the error's one line cannot hold it.
#[test]
fn the_replay_page_lists_every_script_action() {
    let (code, page) = cll(&["man", "replay"]);
    assert_eq!(code, 0);
    let actions = page.split(".SH ACTIONS\n").nth(1).expect("an ACTIONS section");
    for action in ["step", "finish\\-episode", "open\\-jump", "go\\-to\\-step", "snapshot\\-json", "expect"] {
        assert!(actions.contains(&format!("\\fB{action}\\fR")), "{action}: {actions}");
    }
    let (_, tui) = cll(&["man", "tui"]);
    assert!(!tui.contains(".SH ACTIONS"), "only the replay page lists them");
}
