//! The conventions of the command line people expect from other tools: "did you mean" for a
//! mistyped name, a man page for every command (the lab's listing its keys), completions of the
//! built-in names, options only where they mean something, and a summary instead of frames when
//! a replay writes them elsewhere.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use clap::CommandFactory;

/// `cll` in `dir` with no terminal on any stream; the exit code, stdout and stderr.
fn cll_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out =
        Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(dir).args(args).stdin(Stdio::null()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn cll(args: &[&str]) -> (i32, String, String) {
    cll_in(&std::env::temp_dir(), args)
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-conventions-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_kind_of_mistyped_name_gets_a_suggestion_and_exit_2() {
    for (args, suggestion, listed) in [
        (&["rnu"][..], "did you mean `cll run`?", ""),
        (&["rnu", "lotz-8"][..], "did you mean `cll run`?", ""),
        (&["bach", "lotz-8", "--runs", "3"][..], "did you mean `cll batch`?", ""),
        (&["frobnicate", "lotz-8"][..], "no such command, scenario or file", "(commands: tui, run,"),
        (&["lotz8"][..], "did you mean `lotz-8`?", "(built-ins: lotz-8, lotz-20,"),
        (&["tui", "uav-papr"][..], "did you mean `uav-paper`?", "(built-ins: lotz-8, lotz-20,"),
        (&["run", "lotz8"][..], "did you mean `lotz-8`?", "(built-ins: lotz-8, lotz-20,"),
        (&["scenarios", "uav-quik"][..], "did you mean `uav-quick`?", "(built-ins: lotz-8, lotz-20,"),
        (&["scenarios", "imprt"][..], "did you mean `import`?", "; or `import FILE.xml`)"),
        (&["scenarios", "imprt", "x.xml"][..], "did you mean `import`?", "only `cll scenarios import FILE.xml`"),
        (&["completions", "zhs"][..], "a similar value exists: 'zsh'", "[possible values: bash, elvish,"),
        (&["walkthrough", "lots"][..], "did you mean `lotz`?", "(built-in lessons: lotz, lotz-ll-cll,"),
        (&["walkthrough", "uav-refule", "--headless"][..], "did you mean `uav-refuel`?", "(built-in lessons:"),
        (&["man", "tiu"][..], "did you mean `tui`?", "(commands: tui, run,"),
        (&["man", "check", "polcies"][..], "did you mean `policies`?", "(commands: policies, reference"),
        (&["run", "lotz-8", "--learner", "qq"][..], "a similar value exists: 'q'", "[possible values: ea, q]"),
        (&["check", "reference", "--profile", "compat"][..], "a similar value exists: 'compat-2014'", ""),
        (&["tui", "--memory", "bth"][..], "a similar value exists: 'both'", "[possible values: ll, cll, both]"),
    ] {
        let (code, stdout, stderr) = cll(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(suggestion), "{args:?}: {stderr}");
        assert!(stderr.contains(listed), "{args:?}: the valid names are still listed: {stderr}");
        assert!(!stderr.contains("terminal"), "{args:?}: the name is checked before the terminal: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
    }
    // A name close to nothing gets no guess, only the list.
    let (code, _, stderr) = cll(&["run", "zzzz"]);
    assert_eq!(code, 2);
    assert!(!stderr.contains("did you mean") && stderr.contains("(built-ins: lotz-8"), "{stderr}");
}

#[test]
fn names_in_scripts_get_a_suggestion_too() {
    let d = temp_dir("script-names");
    for (script, suggestion) in [
        ("scenario lotz8\nsize 80x24\nsnapshot a\n", "did you mean `lotz-8`?"),
        ("scenario lotz-8\nlearner qq\nsize 80x24\nsnapshot a\n", "did you mean `q`? allowed: ea, q"),
        (
            "scenario lotz-8\nsize 80x24\nfinsh-episode\n",
            "did you mean `finish-episode`? (every action: `cll man replay`",
        ),
    ] {
        std::fs::write(d.join("s.replay"), script).unwrap();
        let (code, _, stderr) = cll_in(&d, &["replay", "s.replay"]);
        assert_eq!(code, 2, "{script}: {stderr}");
        assert!(stderr.contains(suggestion), "{script}: {stderr}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// Every command's path of words (`["check", "policies"]`), from the clap definitions.
fn command_paths() -> Vec<Vec<String>> {
    fn walk(cmd: &clap::Command, path: Vec<String>, out: &mut Vec<Vec<String>>) {
        for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
            let mut inner = path.clone();
            inner.push(sub.get_name().to_string());
            out.push(inner.clone());
            walk(sub, inner, out);
        }
    }
    let mut out = Vec::new();
    walk(&cll_lab::cli::Cli::command(), Vec::new(), &mut out);
    out
}

/// Text as it appears in the roff of a man page.
fn roff(text: &str) -> String {
    text.replace('-', "\\-")
}

#[test]
fn every_command_has_its_man_page() {
    let paths = command_paths();
    assert!(paths.len() > 15, "{paths:?}");
    for path in paths {
        let words: Vec<&str> = path.iter().map(String::as_str).collect();
        let (code, page, stderr) = cll(&[&["man"][..], &words].concat());
        assert_eq!(code, 0, "{path:?}: {stderr}");
        assert!(page.contains(&format!(".TH cll-{} 1", words.join("-"))), "{path:?}: {}", &page[..200]);
        assert!(page.contains(&format!("\\fBcll {}\\fR", words.join(" "))), "{path:?}: its synopsis");
        assert_eq!(page.matches(".SH NAME").count(), 1, "{path:?}");
    }
}

#[test]
fn the_pages_named_in_see_also_exist() {
    let (code, page, _) = cll(&["man"]);
    assert_eq!(code, 0);
    let see_also = &page[page.find(".SH \"SEE ALSO\"").unwrap()..];
    let named: Vec<&str> = see_also.split([',', ' ', '\n']).filter_map(|w| w.strip_suffix("(1)")).collect();
    assert_eq!(named.len(), command_paths().iter().filter(|p| p.len() == 1).count(), "{see_also}");
    for name in named {
        let words: Vec<String> = name.replace("\\-", "-").split('-').skip(1).map(str::to_string).collect();
        // `walkthrough`, `check` and the rest are one word each; the words name the page.
        let (code, _, stderr) =
            cll(&[&["man".to_string()][..], &words].concat().iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 0, "{name}: {stderr}");
    }
    assert!(!page.contains("cll\\-help(1)"), "no page for help");
}

#[test]
fn the_lab_page_lists_every_key_of_the_keymap() {
    let (code, page, _) = cll(&["man", "tui"]);
    assert_eq!(code, 0);
    let keys = &page[page.find(".SH KEYS").expect("a KEYS section")..];
    let listing: Vec<(&str, &str)> = cll_lab::ui::keymap::listing().collect();
    assert!(listing.len() > 20);
    for (label, help) in listing {
        assert!(keys.contains(&format!("\\fB{}\\fR\n{}\n", roff(label), roff(help))), "{label}: {help}");
    }
    assert!(!cll(&["man", "report"]).1.contains(".SH KEYS"), "keys only where the lab opens");
}

#[test]
fn completions_offer_the_built_in_scenarios_and_lessons() {
    let scenarios = cll_lab::scenario::Registry::builtin().names();
    let lessons: Vec<&str> = cll_lab::lesson::BUILTIN_LESSONS.iter().map(|(n, _)| *n).collect();
    assert!(scenarios.contains(&"uav-quick") && lessons.contains(&"lotz-reintroduction"));
    for shell in ["bash", "zsh", "fish"] {
        let (code, script, stderr) = cll(&["completions", shell]);
        assert_eq!(code, 0, "{shell}: {stderr}");
        assert!(script.contains(&scenarios.join(" ")), "{shell}: no scenario names");
        assert!(script.contains(&lessons.join(" ")), "{shell}: no lesson names");
    }
    // Files beside the names where a file is taken.
    let zsh = cll(&["completions", "zsh"]).1;
    let both = format!(r#"{{_alternative "names:built-in:({})" "files:file:_files"}}"#, lessons.join(" "));
    assert!(zsh.contains(&both), "zsh: lessons and files");
    let fish = cll(&["completions", "fish"]).1;
    let run = format!("complete -c cll -n \"__fish_cll_using_subcommand run\" -a \"{}\"", scenarios.join(" "));
    assert!(fish.contains(&run), "fish: the scenarios of run, files not excluded");
    // `man`'s words: `completions::man_completes_each_word_from_the_commands_under_the_words_before`.
}

#[test]
fn run_limits_are_options_of_the_commands_that_run() {
    for args in [
        &["man", "--max-curve-mb", "1"][..],
        &["completions", "bash", "--max-agent-steps", "5"][..],
        &["scenarios", "--max-setup", "5"][..],
        &["report", "x.jsonl", "--max-lesson-steps", "5"][..],
    ] {
        let (code, _, stderr) = cll(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains("unexpected argument '--max-"), "{args:?}: {stderr}");
    }
    let (code, _, stderr) = cll(&["run", "lotz-8", "--episodes", "3", "--max-curve-mb", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = cll(&["run", "uav-quick", "--max-agent-steps", "1000"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("(--max-agent-steps raises it)"), "{stderr}");
    let (_, man_page, _) = cll(&["man", "man"]);
    assert!(!man_page.contains("max\\-curve"), "{man_page}");
}

/// Options before a command's name are the lab's: the error says where they go (the line as it
/// would run) or that the command has no such option; an option's value that is a command's
/// name, `--help` and `--version` keep clap's answers.
#[test]
fn options_before_a_command_say_where_they_go() {
    let cases: [(&[&str], i32, &str); 7] = [
        (
            &["--max-curve-mb", "5", "run", "lotz-8"],
            2,
            "--max-curve-mb 5: options of `cll run` come after its name: `cll run --max-curve-mb 5 lotz-8`",
        ),
        (&["--seed=3", "-h", "batch"], 0, "Usage: cll"),
        (
            &["--seed", "3", "report", "x.jsonl"],
            2,
            "--seed is an option of the lab (`cll [OPTIONS] [SCENARIO]`), not of `cll report`",
        ),
        (&["--learner", "run", "lotz-8"], 2, "invalid value 'run' for '--learner <LEARNER>'"),
        (&["--episodes=2", "--learner", "q", "batch", "lotz-8"], 2, "`cll batch --episodes=2 --learner q lotz-8`"),
        (&["--version", "run"], 0, "cll "),
        (&["--seed", "3", "help", "run"], 2, "--seed 3: `cll help` takes no options: `cll help run`"),
    ];
    for (args, code, expected) in cases {
        let (got, stdout, stderr) = cll(args);
        assert_eq!(got, code, "{args:?}: {stderr}");
        assert!(stdout.contains(expected) || stderr.contains(expected), "{args:?}: {stdout}{stderr}");
    }
}

#[test]
fn a_replay_that_writes_its_frames_elsewhere_prints_one_summary_line() {
    let d = temp_dir("replay");
    std::fs::write(d.join("s.replay"), "scenario lotz-8\nsize 80x24\nsnapshot start\nfinish-episode\nsnapshot two\n")
        .unwrap();
    let (code, stdout, stderr) = cll_in(&d, &["replay", "s.replay", "--cast", "lab.cast"]);
    assert_eq!(code, 0, "{stderr}");
    let frames = std::fs::read_to_string(d.join("lab.cast")).unwrap().lines().count() - 1;
    assert!(frames >= 3, "{frames}");
    assert_eq!(stdout, format!("wrote a recording of {frames} frames into lab.cast (asciicast v2, 80x24)\n"));
    let (code, stdout, stderr) = cll_in(&d, &["replay", "s.replay", "--out", "frames", "--cast", "both.cast"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stdout,
        format!("wrote 2 snapshots into frames; a recording of {frames} frames into both.cast (asciicast v2, 80x24)\n")
    );
    assert!(d.join("frames/start.txt").exists() && d.join("frames/two.txt").exists());
    // Without an output the frames are the output, as before.
    let (code, stdout, _) = cll_in(&d, &["replay", "s.replay"]);
    assert_eq!(code, 0);
    assert!(stdout.starts_with("── start ──\n") && stdout.contains("── two ──\n"), "{stdout}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// `cll help COMMAND` is clap's help of that command, as in every clap tool; a mistyped
/// command after it gets clap's suggestion, never taken for a mistyped `help`.
#[test]
fn help_of_a_command_is_that_command_s_help() {
    let (code, stdout, stderr) = cll(&["help", "run"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("Usage: cll run"), "{stdout}");
    let (code, stdout, _) = cll(&["help", "check", "policies"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("Usage: cll check policies"), "{stdout}");
    let (code, _, stderr) = cll(&["help", "rnu"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("did you mean `cll help run`?"), "{stderr}");
    let (code, _, stderr) = cll(&["help", "zzzz"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("unrecognized subcommand 'zzzz'"), "{stderr}");
}
