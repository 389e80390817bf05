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
        let claims: Vec<&String> = lesson.steps.iter().flat_map(|s| s.claim_texts()).collect();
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
    let frames = cll_lab::replay::lesson::lesson_frames(lesson, (100, 32)).unwrap();
    assert!(!frames[0].plain.contains("claim fails"), "{}", frames[0].plain);
    let last = frames[1].plain.replace(['│', '\n'], " ");
    let words: Vec<&str> = last.split_whitespace().collect();
    assert!(words.join(" ").contains("✗ Claim fails here: lo == 8 (measured 0)"), "{}", frames[1].plain);
}

fn screen(app: &cll_lab::ui::App) -> String {
    cll_lab::replay::frames::plain(&cll_lab::ui::frame(app, (100, 32)))
}

/// The lesson on `app` walked to its end: the first frame of every step (its question, when it
/// asks one).
fn walk(app: &mut cll_lab::ui::App) -> Vec<String> {
    let mut seen = vec![screen(app)];
    while !app.lesson_done() {
        let before = app.lesson_run().unwrap().shown;
        app.update(cll_lab::ui::Action::NextStep);
        if app.lesson_run().unwrap().shown != before {
            seen.push(screen(app));
        }
    }
    seen
}

/// Enter until the next step is on screen (past a question's answer), or the lesson is over.
fn next_step(app: &mut cll_lab::ui::App) {
    let before = app.lesson_run().unwrap().shown;
    while app.lesson_run().unwrap().shown == before && !app.lesson_done() {
        app.update(cll_lab::ui::Action::NextStep);
    }
}

fn following(path: &str, present: bool) -> cll_lab::ui::App {
    use cll_lab::ui::{Action, App, Budget};
    let lesson = lesson::load(path).unwrap();
    let mut app =
        App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 }).unwrap().with_present(present);
    app.update(Action::Resize(100, 32));
    app
}

/// Every built-in lesson, and the classroom lesson below (questions, focus, rows).
fn every_lesson() -> Vec<String> {
    let mut all: Vec<String> = BUILTIN_LESSONS.iter().map(|(n, _)| n.to_string()).collect();
    all.push(classroom_lesson().to_str().unwrap().to_string());
    all
}

#[test]
fn previous_step_and_restart_land_on_the_frames_seen_before() {
    use cll_lab::ui::Action;
    for name in every_lesson() {
        let mut app = following(&name, false);
        let seen = walk(&mut app);
        // Back through every step to the first: each frame exactly as it was.
        for (i, frame) in seen.iter().enumerate().rev().skip(1) {
            app.update(Action::PrevStep);
            assert_eq!(app.lesson_run().unwrap().shown, Some(i), "{name}");
            assert_eq!(&screen(&app), frame, "{name}: back at step {}", i + 1);
        }
        app.update(Action::PrevStep);
        assert!(app.notice().is_some_and(|n| n.contains("first step")), "{name}");
        // Forward again from a step reached by going back, then restart.
        next_step(&mut app);
        assert_eq!(screen(&app), seen[1], "{name}: step 2 again");
        next_step(&mut app);
        app.update(Action::RestartLesson);
        assert_eq!(screen(&app), seen[0], "{name}: restarted");
    }
}

#[test]
fn going_to_step_n_lands_on_the_frame_going_forward_shows() {
    use cll_lab::ui::Action;
    for name in every_lesson() {
        let mut app = following(&name, false);
        let seen = walk(&mut app);
        let steps = seen.len();
        // From the first step straight to each step.
        for (i, frame) in seen.iter().enumerate() {
            let mut fresh = following(&name, false);
            fresh.update(Action::GoToStep(i + 1));
            assert_eq!(fresh.lesson_run().unwrap().shown, Some(i), "{name}");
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
        assert_eq!(app.lesson_run().unwrap().shown, Some(1), "{name}");
    }
}

/// A lesson with a question, a focus panel and rows.
fn classroom_lesson() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-lessons-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("classroom.json");
    std::fs::write(
        &path,
        r#"{"name": "classroom", "title": "Ask, focus, rows", "run": {"scenario": "lotz-8", "seed": 1, "memory": "cll"},
            "steps": [
              {"when": {"layer_end": 1}, "say": "Layer 1 ends with eight leading ones.", "expect": ["lo == 8"],
               "focus": "World"},
              {"when": {"layer_end": 2}, "ask": "What happens to LO in layer 2?",
               "say": "Trailing zeros drove every one out: LO is 0, and bits 0 to 3 now hold a 0.",
               "expect": ["lo == 0", "lo == 8"], "focus": "Layer ends", "rows": [0, 1, 2, 3]}
            ]}"#,
    )
    .unwrap();
    path
}

fn words(frame: &str) -> String {
    frame.replace(['│', '┃', '\n'], " ").split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn a_step_that_asks_shows_its_question_first_and_the_answer_on_the_next_key() {
    use cll_lab::ui::Action;
    let mut app = following(classroom_lesson().to_str().unwrap(), false);
    next_step(&mut app);
    let question = words(&screen(&app));
    assert!(question.contains("? What happens to LO in layer 2?"), "{question}");
    assert!(question.contains("Enter: run on to the answer"), "{question}");
    // Asked where step 1 left the run, before layer 2 is played.
    assert!(question.contains("L2/3 after ep 53 of"), "{question}");
    // Neither the narration nor its claims (one of them false) before the answer.
    assert!(!question.contains("Trailing zeros drove") && !question.contains("Claim fails"), "{question}");
    assert!(!app.lesson_done());
    app.update(Action::NextStep);
    assert_eq!(app.lesson_run().unwrap().shown, Some(1), "the answer is the same step");
    let answer = words(&screen(&app));
    assert!(answer.contains("? What happens to LO in layer 2?"), "{answer}");
    assert!(answer.contains("Trailing zeros drove every one out"), "{answer}");
    assert!(answer.contains("✗ Claim fails here: lo == 8 (measured 0)"), "{answer}");
    assert!(app.lesson_done());
    // The headless frames: the question's, then the answer's; --check names the question.
    let lesson = lesson::load(classroom_lesson().to_str().unwrap()).unwrap();
    let frames = cll_lab::replay::lesson::lesson_frames(lesson, (100, 32)).unwrap();
    let names: Vec<&str> = frames.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["01-layer-1-end", "02-layer-2-end-question", "02-layer-2-end"]);
    let (code, stdout, _) = cll(&["walkthrough", classroom_lesson().to_str().unwrap(), "--check"]);
    assert_eq!(code, 1);
    assert!(
        stdout.contains(
            "step 2 layer-2-end (episode 149, time step 0)\n  asks   What happens to LO in layer 2? (asked at episode 54, time step 0)\n  holds  lo == 0"
        ),
        "{stdout}"
    );
}

#[test]
fn the_presenter_layout_shows_the_narration_large_and_marks_the_panel_and_rows_a_step_names() {
    let mut app = following(classroom_lesson().to_str().unwrap(), true);
    next_step(&mut app);
    app.update(cll_lab::ui::Action::NextStep);
    let frame = screen(&app);
    // Layer ends in a thick border, marked ◆; bits 0 to 3 marked » there; the narration two
    // fifths of the screen.
    assert!(frame.contains("┏ ◆ Layer ends"), "{frame}");
    for bit in 0..4 {
        assert!(frame.contains(&format!("»bit {bit}")), "{frame}");
    }
    assert!(!frame.contains("»bit 4"), "{frame}");
    let narration_rows = frame.lines().skip_while(|l| !l.contains("Narration")).count();
    assert_eq!(narration_rows, 32 * 2 / 5 + 1, "{frame}");
    // The normal layout marks the same panel and rows, with the narration pane small.
    let mut plain = following(classroom_lesson().to_str().unwrap(), false);
    next_step(&mut plain);
    plain.update(cll_lab::ui::Action::NextStep);
    let small = screen(&plain);
    assert!(small.contains("┏ ◆ Layer ends") && small.contains("»bit 0"), "{small}");
    assert_eq!(small.lines().skip_while(|l| !l.contains("Narration")).count(), 6 + 1, "{small}");
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!("walkthrough_present_classroom_02-layer-2-end_100x32", frame));
}

#[test]
fn the_handouts_of_the_lessons_are_their_steps_claims_and_frames_without_key_hints() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    for (name, _) in BUILTIN_LESSONS {
        let lesson = lesson::load(name).unwrap();
        let text = cll_lab::replay::handout::handout(lesson.clone(), (100, 32)).unwrap();
        // Deterministic: the same lesson, the same handout.
        assert_eq!(text, cll_lab::replay::handout::handout(lesson.clone(), (100, 32)).unwrap(), "{name}");
        // Every step with its narration and checks in words, each with its value; a frame for
        // each step and each question.
        assert_eq!(text.matches("\n## Step ").count(), lesson.steps.len(), "{name}");
        let questions = lesson.steps.iter().filter(|s| s.question().is_some()).count();
        for step in &lesson.steps {
            assert!(text.contains(&step.say), "{name}: {}", step.say);
        }
        let checks = lesson.steps.iter().flat_map(|s| s.claim_texts()).count();
        assert_eq!(text.matches(" | holds |\n").count(), checks, "{name}");
        assert_eq!(text.matches("**Answer.** ").count(), questions, "{name}");
        // No claim notation and no key names.
        for claim in lesson.steps.iter().flat_map(|s| s.claim_texts()) {
            assert!(!text.contains(claim.as_str()), "{name}: {claim}");
        }
        for notation in [" == ", "end:", "seeds:", "Enter", "Press"] {
            assert!(!text.contains(notation), "{name}: {notation:?} in the handout");
        }
        assert_eq!(text.matches("```text\n").count(), lesson.steps.len() + questions, "{name}");
        assert!(!text.contains("**fails**"), "{name}");
        assert!(text.contains("\n## Glossary\n"), "{name}");
        // No key hints in the frames: neither the narration pane's (the handout prints the
        // narration itself) nor the status bar's nor a panel's.
        let frames: Vec<&str> = text.split("```text\n").skip(1).map(|f| f.split("```").next().unwrap()).collect();
        for hint in ["Enter", "? help", "q quits", "(n / N", "step/f", "Narration ·"] {
            assert!(frames.iter().all(|f| !f.contains(hint)), "{name}: {hint:?} in a frame");
        }
        settings.bind(|| insta::assert_snapshot!(format!("handout_{name}"), text));
    }
}

#[test]
fn a_handout_is_written_as_every_output_is() {
    let dir = std::env::temp_dir().join(format!("cll-handout-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("lotz.md");
    let path = file.to_str().unwrap();
    let (code, stdout, stderr) = cll(&["walkthrough", "lotz-ll-cll", "--handout", path]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    let first = std::fs::read_to_string(&file).unwrap();
    assert!(first.starts_with("# LO*TZ: LL and CLL on the same seed\n"), "{first}");
    // Not over a file that exists, unless --force.
    let (code, _, stderr) = cll(&["walkthrough", "lotz-ll-cll", "--handout", path]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(stderr.trim_end(), format!("error: {path}: already exists; --force replaces it"));
    let (code, _, stderr) = cll(&["walkthrough", "lotz-ll-cll", "--handout", path, "--force"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), first, "the same handout again");
    // Never onto its own lesson, --force or not.
    let lesson = dir.join("mine.json");
    std::fs::copy(false_lesson(), &lesson).unwrap();
    let before = std::fs::read_to_string(&lesson).unwrap();
    let mine = lesson.to_str().unwrap();
    let (code, _, stderr) = cll(&["walkthrough", mine, "--handout", mine, "--force"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is also an input of this command"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&lesson).unwrap(), before);
    // --force needs an output to replace.
    let (code, _, _) = cll(&["walkthrough", "lotz", "--force"]);
    assert_eq!(code, 2);
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-lessons-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_lesson(dir: &std::path::Path, run: &str, steps: serde_json::Value) -> PathBuf {
    let path = dir.join("l.json");
    let lesson =
        serde_json::json!({ "name": "l", "title": "t", "run": { "scenario": run, "seed": 1 }, "steps": steps });
    std::fs::write(&path, lesson.to_string()).unwrap();
    path
}

/// The runs a lesson's claims read are measured and dropped, not kept: 100 claims over 100
/// seeds each, 10,000 runs of `lotz-8`, are checked in a 100 MB address space (every run kept,
/// they took some 200 MB).
#[test]
fn the_runs_claims_read_over_seeds_are_measured_then_dropped() {
    let dir = temp_dir("seeds");
    let claims: Vec<String> =
        (0..100).map(|k| format!("seeds:{}-{}.end:1:lo >= 0", k * 100 + 1, k * 100 + 100)).collect();
    let path = write_lesson(&dir, "lotz-8", serde_json::json!([{ "when": "now", "say": "a", "expect": claims }]));
    let out = Command::new("sh")
        .args(["-c", "ulimit -v 100000 && exec \"$@\"", "sh", env!("CARGO_BIN_EXE_cll")])
        .args(["walkthrough", path.to_str().unwrap(), "--check"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("  holds  seeds:9901-10000.end:1:lo >= 0  (measured 8)\n"), "{stdout}");
    assert!(stdout.ends_with("100 claims, all hold\n"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A handout is written a step at a time as the lesson runs, never held whole: while the
/// command runs, its temporary file beside the output already holds the first steps, and at
/// the end the handout is in place with every step and nothing else is left.
#[test]
fn a_handout_is_written_step_by_step_as_the_lesson_runs() {
    let dir = temp_dir("handout-stream");
    let steps: Vec<serde_json::Value> = (1..=30)
        .map(|k| serde_json::json!({ "when": { "episode": k * 2 }, "say": format!("Episode {}.", k * 2) }))
        .collect();
    let path = write_lesson(&dir, "uav-quick", serde_json::json!(steps));
    let out = dir.join("h.md");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["walkthrough", path.to_str().unwrap(), "--handout", out.to_str().unwrap(), "--size", "400x120"])
        .spawn()
        .unwrap();
    let steps_in = |text: &str| text.matches("\n## Step ").count();
    let mut seen_partway = None;
    while child.try_wait().unwrap().is_none() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            if name.ends_with(".partial")
                && let Ok(text) = std::fs::read_to_string(dir.join(&name))
                && (1..30).contains(&steps_in(&text))
            {
                seen_partway = Some(steps_in(&text));
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(child.wait().unwrap().success());
    assert!(seen_partway.is_some(), "the handout appeared only whole");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(steps_in(&text), 30);
    assert!(text.contains("\n## Step 30 of 30 · episode-60 (episode 60, time step 0)\n"), "{}", &text[..300]);
    let mut names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["h-scores-1.svg", "h.md", "l.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The status line of a frame: where the run stands.
fn status_line(frame: &str) -> &str {
    frame.lines().last().unwrap_or_default()
}

/// Predict before you see: every built-in lesson asks at least two questions, each before the
/// run is played to what answers it. Its frame shows the run where the step before left it (or
/// a run just opened, not yet played), and none of its answer's claims that read the run on
/// screen holds yet; `--check` says so for each.
#[test]
fn every_built_in_lesson_asks_two_questions_before_the_run_shows_their_answers() {
    for (name, _) in BUILTIN_LESSONS {
        let lesson = lesson::load(name).unwrap();
        let asking: Vec<_> = lesson.steps.iter().filter(|s| s.question().is_some()).collect();
        assert!(asking.len() >= 2, "{name}: {} questions", asking.len());
        let frames = cll_lab::replay::lesson::lesson_frames(lesson.clone(), (100, 32)).unwrap();
        for (k, frame) in frames.iter().enumerate().filter(|(_, f)| f.name.ends_with("-question")) {
            let step: usize = frame.name[..2].parse().unwrap();
            let opens = lesson.steps[step - 1].opens_a_run();
            let status = status_line(&frame.plain);
            if opens {
                assert!(status.contains(" ep 0/"), "{name} {}: {status}", frame.name);
            } else {
                assert_eq!(status, status_line(&frames[k - 1].plain), "{name} {}: the run moved", frame.name);
            }
            // The answer is not in the narration yet.
            assert!(!words(&frame.plain).contains(&lesson.steps[step - 1].say[..40]), "{name} {}", frame.name);
        }
        let (code, stdout, stderr) = cll(&["walkthrough", name, "--check"]);
        assert_eq!(code, 0, "{name}: {stdout}{stderr}");
        assert!(!stdout.contains("  SHOWN  "), "{name}: {stdout}");
        assert_eq!(stdout.matches("  asks   ").count(), asking.len(), "{name}: {stdout}");
        // Every question's answer is measured: at least one claim of the run on screen, unseen
        // when asked.
        for question in stdout.split("  asks   ").skip(1) {
            let until_next = question.split("\nstep ").next().unwrap();
            assert!(until_next.contains("\n  unseen "), "{name}: {question}");
        }
    }
}

/// A question asked where the screen already shows its answer fails the check by name.
#[test]
fn a_question_whose_answer_is_on_screen_fails_the_check() {
    let dir = temp_dir("shown-answer");
    let path = write_lesson(
        &dir,
        "lotz-8",
        serde_json::json!([
            { "when": { "layer_end": 1 }, "say": "Layer 1 ends.", "expect": ["lo == 8"] },
            { "when": "now", "ask": "How many leading ones?", "say": "Eight.", "answer": ["lo == 8"] }
        ]),
    );
    let (code, stdout, stderr) = cll(&["walkthrough", path.to_str().unwrap(), "--check"]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("  SHOWN  lo == 8  (holds when asked: measured 8)"), "{stdout}");
    assert!(stderr.contains("step 2: the answer lo == 8 holds when the question is asked"), "{stderr}");
    // In the lab, the narration says so while the question is on screen.
    let mut app = following(path.to_str().unwrap(), false);
    next_step(&mut app);
    assert!(words(&screen(&app)).contains("✗ The screen shows the answer already: lo == 8 holds"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// No lesson's narration or question names a key: the pane's hint line says what Enter does,
/// and a handout has no keys to press.
#[test]
fn no_built_in_lesson_names_a_key_in_its_text() {
    for (name, _) in BUILTIN_LESSONS {
        let lesson = lesson::load(name).unwrap();
        for step in &lesson.steps {
            for text in std::iter::once(step.say.as_str()).chain(step.question()) {
                for key in ["Enter", "Press", "press", "Esc", "key"] {
                    assert!(!text.contains(key), "{name}: {key:?} in {text:?}");
                }
            }
        }
    }
}

/// The student's handout of every built-in lesson: its questions with room to answer, without
/// their answers, keys or claim notation, frames whole, the curves as figures, and a glossary
/// that explains every mark its frames use.
#[test]
fn the_student_handouts_ask_without_answering_and_explain_every_mark() {
    use cll_lab::replay::handout::{HANDOUT_SIZE, Reader, handout_for};
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    for (name, _) in BUILTIN_LESSONS {
        let lesson = lesson::load(name).unwrap();
        let text = handout_for(lesson.clone(), HANDOUT_SIZE, Reader::Student).unwrap();
        let questions: Vec<_> = lesson.steps.iter().filter(|s| s.question().is_some()).collect();
        assert_eq!(text.matches("**Your answer:**").count(), questions.len(), "{name}");
        for step in &lesson.steps {
            match step.question() {
                Some(q) => {
                    assert!(text.contains(q), "{name}: {q}");
                    assert!(!text.contains(&step.say), "{name}: an answer in the handout: {}", step.say);
                }
                None => assert!(text.contains(&step.say), "{name}: {}", step.say),
            }
        }
        for claim in lesson.steps.iter().flat_map(|s| s.claim_texts()) {
            assert!(!text.contains(claim.as_str()), "{name}: {claim}");
        }
        for word in [
            "Enter",
            "Press",
            "Esc",
            "? help",
            "q quits",
            "PgDn",
            "Tab",
            " == ",
            "end:",
            "| holds |",
            "**Answer",
            "Claim",
        ] {
            assert!(!text.contains(word), "{name}: {word:?} in the student's handout");
        }
        // One figure for each run the student sees played, named beside the handout; a run
        // shown only before its first episode (its questions asked first) has no curve to draw.
        let runs = 1 + lesson.steps.iter().filter(|s| s.opens_a_run()).count();
        for run in 1..=runs {
            let figure = format!("]({name}-scores-{run}.svg)\n");
            let caption = text.split(&figure).next().and_then(|t| t.rsplit("![").next()).unwrap_or_default();
            assert!(run > 1 || text.contains(&figure), "{name}: run 1's figure");
            assert!(
                !text.contains(&figure) || !caption.ends_with("scores to episode 0"),
                "{name}: run {run}: {caption}"
            );
        }
        // Frames whole: no panel's rows cut short, every mark in the glossary.
        let frames: Vec<&str> = text.split("```text\n").skip(1).map(|f| f.split("```").next().unwrap()).collect();
        assert_eq!(frames.len(), lesson.steps.len(), "{name}: a frame a step (a question's, for one that asks)");
        let glossary = text.split("\n## Glossary\n").nth(1).unwrap_or_else(|| panic!("{name}: no glossary"));
        for frame in &frames {
            assert_eq!(cll_lab::replay::glossary::unexplained(frame), Vec::<char>::new(), "{name}");
        }
        for mark in ["Δ", "↺", "▶", "LO", "ep", "½"] {
            if frames.iter().any(|f| f.contains(mark)) {
                assert!(glossary.contains(&format!("| `{mark}` |")), "{name}: {mark} not in the glossary");
            }
        }
        // Marks drawn as box lines are explained too: a single bit's LO or TZ mark, and an
        // undecided bit of LO*TZ.
        for (mark, entry) in [("┴", "LO"), ("╧", "TZ"), ("········", "·")] {
            if frames.iter().any(|f| f.contains(mark)) {
                let line = glossary.lines().find(|l| l.starts_with(&format!("| `{entry}` |"))).unwrap_or_default();
                assert!(line.contains(mark) || line.contains("a bit not yet decided"), "{name}: {mark}: {line}");
            }
        }
        settings.bind(|| insta::assert_snapshot!(format!("handout_student_{name}"), text));
    }
}

/// A mark the glossary does not explain is found.
#[test]
fn a_mark_without_a_glossary_entry_is_named() {
    assert_eq!(cll_lab::replay::glossary::unexplained("│▶ bit 0 Δ1 ↺ ⡇⣀ ok"), Vec::<char>::new());
    assert_eq!(cll_lab::replay::glossary::unexplained("│▶ bit 0 ☂ Δ1 ♠"), vec!['☂', '♠']);
}

#[test]
fn a_student_handout_is_written_with_its_figures_beside_it() {
    let dir = temp_dir("student");
    let file = dir.join("class.md");
    let (code, stdout, stderr) =
        cll(&["walkthrough", "lotz-ll-cll", "--handout", file.to_str().unwrap(), "--student", "--size", "100x32"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("](class-scores-1.svg)") && text.contains("](class-scores-2.svg)"), "{text}");
    for run in 1..=2 {
        let svg = std::fs::read_to_string(dir.join(format!("class-scores-{run}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("episode"), "{svg}");
    }
    // --student needs a handout.
    let (code, _, _) = cll(&["walkthrough", "lotz", "--student"]);
    assert_eq!(code, 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn walkthrough_list_names_every_lesson_with_its_title() {
    let (code, stdout, stderr) = cll(&["walkthrough", "--list"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout.lines().count(), BUILTIN_LESSONS.len(), "{stdout}");
    for ((name, _), line) in BUILTIN_LESSONS.iter().zip(stdout.lines()) {
        let lesson = lesson::load(name).unwrap();
        assert!(line.starts_with(&format!("{name} ")) && line.ends_with(&lesson.title), "{line}");
    }
}

fn screen_at(app: &cll_lab::ui::App, size: (u16, u16)) -> String {
    cll_lab::replay::frames::plain(&cll_lab::ui::frame(app, size))
}

/// At 80×24 a narration longer than its pane says that it continues, Enter shows the rest
/// before moving on, and the title keeps the step counter whole, cutting the lesson's title.
#[test]
fn a_long_narration_at_80_by_24_is_marked_and_enter_shows_the_rest() {
    use cll_lab::ui::{Action, App, Budget};
    let lesson = lesson::load("uav-refuel").unwrap();
    let steps = lesson.steps.len();
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 }).unwrap();
    app.update(Action::Resize(80, 24));
    let first = screen_at(&app, (80, 24));
    assert!(first.contains(&format!("step 1/{steps} · UAVs")), "{first}");
    assert!(first.contains("… ┐") || first.contains("… ─"), "the cut title is marked: {first}");
    assert!(first.contains("▼ ") && first.contains("Enter: the rest"), "{first}");
    assert!(!words(&first).contains("Next: the layer trains."), "{first}");
    app.update(Action::NextStep);
    assert_eq!(app.lesson_run().unwrap().shown, Some(0), "Enter shows the rest first");
    let rest = screen_at(&app, (80, 24));
    assert!(words(&rest).contains("Next: the layer trains."), "{rest}");
    assert!(rest.contains("Enter: next step"), "{rest}");
    app.update(Action::NextStep);
    assert_eq!(app.lesson_run().unwrap().shown, Some(1));
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::assert_snapshot!("walkthrough_uav-refuel_01-now_80x24", first);
        insta::assert_snapshot!("walkthrough_uav-refuel_01-now_80x24_rest", rest);
    });
}

/// The presenter layout shows the narration and the panels the step is about, large, and
/// hides the rest; its marks need no colour.
#[test]
fn the_presenter_shows_the_steps_panels_large_and_hides_the_rest() {
    use cll_lab::ui::{Action, App, Budget};
    let lesson = lesson::load("lotz-ea-q").unwrap();
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })
        .unwrap()
        .with_present(true)
        .with_color(false);
    app.update(Action::Resize(100, 32));
    app.update(Action::GoToStep(3));
    let frame = screen(&app);
    // Step 3 is about Layer ends: it and Scores, nothing else.
    assert!(frame.contains("┏ ◆ Layer ends"), "{frame}");
    assert!(frame.contains("Scores"), "{frame}");
    for hidden in ["World", "Agents", "Working memory", "Long-term memory"] {
        assert!(!frame.contains(&format!("┌ {hidden}")), "{hidden} shown: {frame}");
    }
    assert!(frame.contains("Narration · step 3/"), "{frame}");
}
