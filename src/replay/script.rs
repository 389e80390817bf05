//! Replay scripts (`*.replay`): a header naming the scenario, its overrides and the terminal
//! size, then one command a line. `#` starts a comment.
//!
//! ```text
//! scenario uav-quick        # a built-in name or a path (relative to the script's folder)
//! seed 1
//! learner ea                # ea | q
//! memory both               # ll | cll | both
//! profile paper             # paper | compat-2014
//! episodes 6                # every layer's budget
//! size 80x24
//!
//! finish-episode            # any action by its keymap name, with an optional count
//! step 17
//! jump 12                   # to the moment after 12 episodes
//! go-to-step 3              # a lesson's step 3, as going forward shows it
//! snapshot mid-episode      # write a frame called mid-episode
//! snapshot-json state       # write the lab's state as state.json
//! expect lo >= 4            # stop with an error unless the claim holds
//! ```
//!
//! docs/lessons.md ("Writing replay scripts") lists every command.

use std::collections::BTreeMap;
use std::path::Path;

use crate::claim::Claim;
use crate::named::Named;
use crate::scenario::{LearnerKind, Overrides, Profile};
use crate::ui::layout::{MIN_HEIGHT, MIN_WIDTH};
use crate::ui::{Action, MemoryChoice};

/// A parsed script.
#[derive(Clone, Debug, PartialEq)]
pub struct Script {
    pub(crate) scenario: String,
    /// The line and column that name the scenario.
    pub(crate) scenario_line: usize,
    pub(crate) scenario_column: usize,
    /// The header's seed, learner, profile and episodes.
    pub(crate) overrides: Overrides,
    /// One memory, or both side by side.
    pub(crate) memory: Option<MemoryChoice>,
    pub size: (u16, u16),
    pub(crate) commands: Vec<Command>,
}

/// One command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// An action, `count` times.
    Act { action: Action, count: u32, line: usize },
    /// Write the current frame under this name.
    Snapshot { name: String, line: usize },
    /// Write the lab's state as JSON under this name (`NAME.json`).
    SnapshotJson { name: String, line: usize },
    /// Stop with an error unless the claim holds.
    Expect { claim: Claim, line: usize, column: usize },
}

/// A problem at a line and column of a script.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: line {line}, column {column}: {message}")]
pub struct ScriptError {
    pub(crate) file: String,
    pub(crate) line: usize,
    pub(crate) column: usize,
    pub(crate) message: String,
}

impl From<ScriptError> for crate::error::Error {
    fn from(e: ScriptError) -> Self {
        let location = format!("line {}, column {}", e.line, e.column);
        Self::Input(crate::error::InputError::one(&e.file, location, e.message))
    }
}

/// Default terminal size of a replay.
pub(crate) const DEFAULT_SIZE: (u16, u16) = (80, 24);
/// Largest count of one command, and largest terminal side.
const MAX_COUNT: u32 = 1_000_000;
const MAX_SIDE: u16 = 1000;

/// Parses `WxH`, from the lab's smallest layout (below it every frame would only say the
/// terminal is too small) to [`MAX_SIDE`].
pub(crate) fn parse_size(text: &str) -> Option<(u16, u16)> {
    let (w, h) = text.split_once(['x', 'X'])?;
    let (w, h) = (w.parse::<u16>().ok()?, h.parse::<u16>().ok()?);
    ((MIN_WIDTH..=MAX_SIDE).contains(&w) && (MIN_HEIGHT..=MAX_SIDE).contains(&h)).then_some((w, h))
}

/// What `parse_size` accepts, for error messages.
pub(crate) fn size_range() -> String {
    format!("WxH from {MIN_WIDTH}x{MIN_HEIGHT} to {MAX_SIDE}x{MAX_SIDE}")
}

/// Every command a script's body may hold: the lab's actions, then the script's own.
pub(crate) fn body_commands() -> Vec<&'static str> {
    let mut names: Vec<&str> = Action::scripted().map(Action::name).collect();
    names.extend(["jump", "go-to-step", "snapshot", "snapshot-json", "expect"]);
    names
}

/// The closest command to `name`, and where all of them are listed: the list itself is longer
/// than a line of an error may be, so `cll man replay` holds it.
fn allowed_actions(name: &str) -> String {
    let guess = crate::named::did_you_mean(name, body_commands()).map(|d| format!("{d} ")).unwrap_or_default();
    format!("{guess}(every action: `cll man replay`, ACTIONS)")
}

/// Parses script text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Script, ScriptError> {
    let mut script = Script {
        scenario: String::new(),
        scenario_line: 0,
        scenario_column: 0,
        overrides: Overrides::default(),
        memory: None,
        size: DEFAULT_SIZE,
        commands: Vec::new(),
    };
    let mut snapshots: BTreeMap<String, usize> = BTreeMap::new();
    let mut quit_line: Option<usize> = None;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("");
        let words: Vec<(usize, &str)> = words(content);
        let Some(&(col, word)) = words.first() else {
            continue;
        };
        let fail = |column: usize, message: String| ScriptError { file: file.to_string(), line, column, message };
        let argument = |what: &str| -> Result<(usize, &str), ScriptError> {
            match words.as_slice() {
                [_, arg] => Ok(*arg),
                [_] => Err(fail(col + word.len(), format!("`{word}` needs {what}"))),
                [_, _, (c, extra), ..] => Err(fail(*c, format!("unexpected {extra:?}; `{word}` takes one value"))),
                [] => Err(fail(col, "empty line".into())),
            }
        };
        if let Some(at) = quit_line {
            return Err(fail(col, format!("nothing runs after `quit` (line {at}); remove this line or the `quit`")));
        }
        let header = matches!(word, "scenario" | "seed" | "learner" | "memory" | "profile" | "episodes" | "size");
        if header && !script.commands.is_empty() {
            return Err(fail(col, format!("`{word}` belongs to the header, before the first command")));
        }
        match word {
            "scenario" => {
                let (c, name) = argument("a built-in scenario name or a path")?;
                if script.scenario_line > 0 {
                    let first = script.scenario_line;
                    return Err(fail(
                        col,
                        format!("a second `scenario` line; the script's scenario is named at line {first}"),
                    ));
                }
                script.scenario = name.to_string();
                script.scenario_line = line;
                script.scenario_column = c;
            }
            "seed" => {
                let (c, v) = argument("a whole number")?;
                let seed = v.parse::<u64>().map_err(|_| fail(c, format!("seed must be 0 to 2^64 − 1, got {v:?}")))?;
                script.overrides = script.overrides.clone().seed(seed);
            }
            // The same names the command line takes, from the same types.
            "learner" => {
                let (c, v) = argument("ea or q")?;
                script.overrides =
                    script.overrides.clone().learner(LearnerKind::from_name(v).map_err(|m| fail(c, m.to_string()))?);
            }
            "memory" => {
                let (c, v) = argument("ll, cll or both")?;
                script.memory = Some(MemoryChoice::from_name(v).map_err(|m| fail(c, m.to_string()))?);
            }
            "profile" => {
                let (c, v) = argument("paper or compat-2014")?;
                script.overrides =
                    script.overrides.clone().profile(Profile::from_name(v).map_err(|m| fail(c, m.to_string()))?);
            }
            "episodes" => {
                let (c, v) = argument("a whole number")?;
                let n = v.parse::<u64>().ok().filter(|n| (1..=1_000_000_000).contains(n));
                let n = n.ok_or_else(|| fail(c, format!("episodes must be 1 to 1000000000, got {v:?}")))?;
                script.overrides = script.overrides.clone().episodes(n);
            }
            "size" => {
                let (c, v) = argument("a size WxH")?;
                script.size =
                    parse_size(v).ok_or_else(|| fail(c, format!("size must be {}, got {v:?}", size_range())))?;
            }
            "snapshot" | "snapshot-json" => {
                let (c, name) = argument("a snapshot name")?;
                let ok = name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_');
                if !ok {
                    return Err(fail(c, format!("snapshot name {name:?} may use only letters, digits, - and _")));
                }
                if let Some(first) = snapshots.insert(name.to_string(), line) {
                    return Err(fail(
                        c,
                        format!("snapshot name {name:?} is taken already at line {first}; every name is one file"),
                    ));
                }
                let name = name.to_string();
                script.commands.push(if word == "snapshot" {
                    Command::Snapshot { name, line }
                } else {
                    Command::SnapshotJson { name, line }
                });
            }
            "expect" => {
                let [_, (qc, quantity), (oc, op), (vc, value)] = words.as_slice() else {
                    let at = words.get(4).map_or(col, |w| w.0);
                    return Err(fail(
                        at,
                        "`expect` takes three words: QUANTITY OP VALUE (e.g. `expect lo == 8`)".into(),
                    ));
                };
                let claim = Claim::parse(quantity, op, value).map_err(|e| fail([*qc, *oc, *vc][e.word], e.message))?;
                script.commands.push(Command::Expect { claim, line, column: *qc });
            }
            "jump" => {
                let (c, v) = argument("an episode number")?;
                let n = v.parse::<u64>().map_err(|_| fail(c, format!("episode must be a whole number, got {v:?}")))?;
                script.commands.push(Command::Act { action: Action::Jump(n), count: 1, line });
            }
            "go-to-step" => {
                let (c, v) = argument("a step number")?;
                let n = v.parse::<usize>().ok().filter(|n| *n >= 1);
                let n = n.ok_or_else(|| fail(c, format!("step must be a whole number from 1, got {v:?}")))?;
                script.commands.push(Command::Act { action: Action::GoToStep(n), count: 1, line });
            }
            name => {
                let action = Action::by_name(name)
                    .ok_or_else(|| fail(col, format!("unknown action {name:?}; {}", allowed_actions(name))))?;
                let count = match words.as_slice() {
                    [_] => 1,
                    [_, (c, v)] => v
                        .parse::<u32>()
                        .ok()
                        .filter(|n| (1..=MAX_COUNT).contains(n))
                        .ok_or_else(|| fail(*c, format!("count must be 1 to {MAX_COUNT}, got {v:?}")))?,
                    [_, _, (c, extra), ..] => {
                        return Err(fail(*c, format!("unexpected {extra:?}; `{name}` takes a count at most")));
                    }
                    [] => 1,
                };
                if action == Action::Quit {
                    quit_line = Some(line);
                }
                script.commands.push(Command::Act { action, count, line });
            }
        }
    }
    if script.scenario_line == 0 {
        return Err(ScriptError {
            file: file.to_string(),
            line: 1,
            column: 1,
            message: "no `scenario` line; the header must name the scenario".into(),
        });
    }
    Ok(script)
}

/// The words of a line with their 1-based columns.
fn words(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices() {
        match (c.is_whitespace(), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                out.push((line[..s].chars().count() + 1, &line[s..i]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((line[..s].chars().count() + 1, &line[s..]));
    }
    out
}

/// The scenario a script names, as `Lab::open` takes it: a built-in, or a path resolved against
/// the script's folder.
pub(crate) fn scenario_source(registry: &crate::scenario::Registry, script: &Script, script_path: &Path) -> String {
    if registry.scenario(&script.scenario).is_some() {
        return script.scenario.clone();
    }
    let relative = script_path.parent().map(|dir| dir.join(&script.scenario));
    match relative {
        Some(path) if path.exists() => path.to_string_lossy().into_owned(),
        _ => script.scenario.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_script_parses() {
        let s = parse(
            "# lesson\nscenario uav-quick\nseed 3\nmemory both\nsize 100x30\n\nfinish-episode 2 # two\nstep\njump 4\nsnapshot a-1\ngo-to-step 2\n",
            "t.replay",
        )
        .unwrap();
        assert_eq!(s.scenario, "uav-quick");
        assert_eq!((s.overrides.seed, s.memory, s.size), (Some(3), Some(MemoryChoice::Both), (100, 30)));
        assert_eq!(
            s.commands,
            vec![
                Command::Act { action: Action::FinishEpisode, count: 2, line: 7 },
                Command::Act { action: Action::Step, count: 1, line: 8 },
                Command::Act { action: Action::Jump(4), count: 1, line: 9 },
                Command::Snapshot { name: "a-1".into(), line: 10 },
                Command::Act { action: Action::GoToStep(2), count: 1, line: 11 },
            ]
        );
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = parse("scenario lotz-8\n  fly 3\n", "t.replay").unwrap_err();
        assert_eq!((e.line, e.column), (2, 3));
        assert!(e.message.contains("unknown action \"fly\"") && e.message.contains("`cll man replay`"), "{e}");
        let e = parse("scenario lotz-8\nstpe 3\n", "t.replay").unwrap_err();
        assert!(e.message.contains("did you mean `step`?"), "{e}");
        assert!(e.to_string().chars().count() < crate::text::CLIP, "the whole message is shown: {e}");
        let e = parse("scenario lotz-8\nstep x\n", "t.replay").unwrap_err();
        assert_eq!((e.line, e.column), (2, 6));
        let e = parse("scenario lotz-8\nstep\nseed 2\n", "t.replay").unwrap_err();
        assert!(e.message.contains("header"), "{e}");
        let e = parse("step\n", "t.replay").unwrap_err();
        assert!(e.message.contains("scenario"), "{e}");
        assert_eq!(e.to_string(), "t.replay: line 1, column 1: no `scenario` line; the header must name the scenario");
        let e = parse("scenario lotz-8\nsize 0x5\n", "t.replay").unwrap_err();
        assert_eq!(e.column, 6);
        let e = parse("scenario lotz-8\nsnapshot a/b\n", "t.replay").unwrap_err();
        assert!(e.message.contains("snapshot name"), "{e}");
        let e = parse("scenario lotz-8\nexpect lo == 8 now\n", "t.replay").unwrap_err();
        assert_eq!((e.line, e.column), (2, 16));
        let e = parse("scenario lotz-8\ngo-to-step 0\n", "t.replay").unwrap_err();
        assert_eq!((e.line, e.column, e.message.as_str()), (2, 12, "step must be a whole number from 1, got \"0\""));
        let e = parse("scenario lotz-8\nexpect lo == eight!\n", "t.replay").unwrap_err();
        assert_eq!((e.line, e.column), (2, 14));
    }

    #[test]
    fn expect_and_snapshot_json_lines_parse() {
        let s = parse("scenario lotz-8\nexpect cll.lo >= 4\nsnapshot-json state\n", "t.replay").unwrap();
        let Command::Expect { claim, line, column } = &s.commands[0] else { panic!("{:?}", s.commands) };
        assert_eq!((claim.text.as_str(), *line, *column), ("cll.lo >= 4", 2, 8));
        assert_eq!(s.commands[1], Command::SnapshotJson { name: "state".into(), line: 3 });
        assert_eq!((s.scenario_line, s.scenario_column), (1, 10));
    }
}
