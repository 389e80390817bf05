#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Lessons say what holds: `cll walkthrough NAME --check` on every built-in lesson, and a lesson
//! with a false claim failing by name, on the command line and in the narration.

use std::path::PathBuf;
use std::process::Command;

use cll_lab::lesson::{self, BUILTIN_LESSONS};

fn cll(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    (out.status.code().unwrap(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn every_built_in_lesson_checks_and_prints_every_claim() {
    for (name, _) in BUILTIN_LESSONS {
        let (code, stdout, stderr) = cll(&["walkthrough", name, "--check"]);
        assert_eq!(code, 0, "{name}: {stdout}{stderr}");
        let lesson = lesson::load(name).unwrap();
        let claims: Vec<&String> = lesson.steps.iter().flat_map(|s| &s.expect).collect();
        // Every step says something checked.
        assert!(lesson.steps.iter().all(|s| !s.expect.is_empty()), "{name}: a step without claims");
        let held: Vec<&str> = stdout.lines().filter(|l| l.starts_with("  holds  ")).collect();
        assert_eq!(held.len(), claims.len(), "{name}: {stdout}");
        for (line, claim) in held.iter().zip(&claims) {
            assert!(line.starts_with(&format!("  holds  {claim}  (measured ")), "{name}: {line}");
        }
        assert!(stdout.ends_with(&format!("{} claims, all hold\n", claims.len())), "{name}: {stdout}");
    }
}

#[test]
fn the_refuel_lesson_measures_what_it_says() {
    let (_, stdout, _) = cll(&["walkthrough", "uav-refuel", "--check"]);
    // LL and CLL end with the same refuel score on this seed, and the lesson says so.
    assert_eq!(stdout.matches("holds  end:3:refuel == 0.75  (measured 0.75)").count(), 2, "{stdout}");
    assert!(stdout.contains("holds  end:2:refuel == 0  (measured 0)"), "{stdout}");
}

fn false_lesson() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-lessons-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("false.json");
    std::fs::write(
        &path,
        r#"{"name": "false", "title": "A false claim", "run": {"scenario": "lotz-8", "seed": 1},
            "steps": [
              {"when": {"layer_end": 1}, "say": "Layer 1 is solved.", "expect": ["lo == 8"]},
              {"when": {"layer_end": 2}, "say": "The ones survive.", "expect": ["lo == 8", "tz == 8"]}
            ]}"#,
    )
    .unwrap();
    path
}

#[test]
fn a_false_claim_fails_the_check_by_name_and_value() {
    let path = false_lesson();
    let (code, stdout, stderr) = cll(&["walkthrough", path.to_str().unwrap(), "--check"]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stdout.contains(
            "step 2 layer-2-end (episode 149, time step 0)\n  FAILS  lo == 8  (measured 0)\n  holds  tz == 8"
        ),
        "{stdout}"
    );
    assert_eq!(stderr.trim_end(), "error: lesson false: 1 of 3 claims fail: step 2: lo == 8 (measured 0)");
}

#[test]
fn the_narration_says_plainly_when_a_claim_fails() {
    let lesson = lesson::load(false_lesson().to_str().unwrap()).unwrap();
    let frames = cll_lab::replay::walkthrough::walkthrough_frames(lesson, (100, 32)).unwrap();
    assert!(!frames[0].plain.contains("claim fails"), "{}", frames[0].plain);
    let last = frames[1].plain.replace(['│', '\n'], " ");
    let words: Vec<&str> = last.split_whitespace().collect();
    assert!(words.join(" ").contains("✗ Claim fails here: lo == 8 (measured 0)"), "{}", frames[1].plain);
}

fn screen(app: &cll_lab::ui::App) -> String {
    cll_lab::replay::frames::plain(&cll_lab::ui::frame(app, (100, 32)))
}

#[test]
fn previous_step_and_restart_land_on_the_frames_seen_before() {
    use cll_lab::ui::{Action, App, Budget};
    for (name, _) in BUILTIN_LESSONS {
        let mut app = App::guided(lesson::load(name).unwrap(), Budget::Unlimited { episodes_per_tick: 1 }).unwrap();
        app.update(Action::Resize(100, 32));
        let mut seen = vec![screen(&app)];
        while !app.lesson_done() {
            app.update(Action::NextStep);
            seen.push(screen(&app));
        }
        // Back through every step to the first: each frame exactly as it was.
        for (i, frame) in seen.iter().enumerate().rev().skip(1) {
            app.update(Action::PrevStep);
            assert_eq!(app.guide().unwrap().shown, Some(i), "{name}");
            assert_eq!(&screen(&app), frame, "{name}: back at step {}", i + 1);
        }
        app.update(Action::PrevStep);
        assert!(app.notice().is_some_and(|n| n.contains("first step")), "{name}");
        // Forward again from a step reached by going back, then restart.
        app.update(Action::NextStep);
        assert_eq!(screen(&app), seen[1], "{name}: step 2 again");
        app.update(Action::NextStep);
        app.update(Action::RestartLesson);
        assert_eq!(screen(&app), seen[0], "{name}: restarted");
    }
}

#[test]
fn going_to_step_n_lands_on_the_frame_going_forward_shows() {
    use cll_lab::ui::{Action, App, Budget};
    let open = |name: &str| {
        let mut app = App::guided(lesson::load(name).unwrap(), Budget::Unlimited { episodes_per_tick: 1 }).unwrap();
        app.update(Action::Resize(100, 32));
        app
    };
    for (name, _) in BUILTIN_LESSONS {
        let mut app = open(name);
        let mut seen = vec![screen(&app)];
        while !app.lesson_done() {
            app.update(Action::NextStep);
            seen.push(screen(&app));
        }
        let steps = seen.len();
        // From the first step straight to each step.
        for (i, frame) in seen.iter().enumerate() {
            let mut fresh = open(name);
            fresh.update(Action::GoToStep(i + 1));
            assert_eq!(fresh.guide().unwrap().shown, Some(i), "{name}");
            assert_eq!(&screen(&fresh), frame, "{name}: went to step {}", i + 1);
        }
        // From the last step back to each, and on again from there to the last.
        for (i, frame) in seen.iter().enumerate() {
            app.update(Action::GoToStep(i + 1));
            assert_eq!(&screen(&app), frame, "{name}: back to step {}", i + 1);
            app.update(Action::GoToStep(steps));
            assert_eq!(screen(&app), seen[steps - 1], "{name}: from step {} to the last", i + 1);
        }
        // The prompt (G, digits, Enter) does the same; a step the lesson does not have is said.
        app.update(Action::OpenGoToStep);
        app.update(Action::PromptChar('2'));
        app.update(Action::PromptSubmit);
        assert_eq!(screen(&app), seen[1], "{name}: G 2 Enter");
        app.update(Action::GoToStep(steps + 1));
        assert!(app.notice().is_some_and(|n| n.contains(&format!("steps 1 to {steps}"))), "{name}");
        assert_eq!(app.guide().unwrap().shown, Some(1), "{name}");
    }
}
