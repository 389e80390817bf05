//! The forgetting atlas in the lab (`cll tui --from BATCH…` without `--run`): the states a
//! batch's events name, most implicated first, computed off the screen's thread with its
//! progress shown; Enter opens a state's strongest run at its event, the inspector on its pair,
//! and Backspace there comes back. [`AtlasScreen`] is the screen's state, changed only by
//! [`AtlasScreen::update`]; [`view`] draws it; [`explorer`] drives it and the run it opens.

pub(crate) mod explorer;
pub mod view;

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::experiment::atlas::{Atlas, AtlasState, Heading};

pub use explorer::{Explorer, run_atlas};

/// One request to the atlas screen: a key's, or news of the work behind it.
#[derive(Clone, Debug, PartialEq)]
pub enum AtlasAction {
    Quit,
    Help,
    /// Closes the help (and does nothing else).
    Close,
    Up,
    Down,
    PageUp,
    PageDown,
    Home,
    End,
    /// Opens the selected state's strongest run (Enter).
    Open,
    Resize(u16, u16),
    /// The build's progress: runs done, of runs, seconds so far.
    Progress {
        done: u64,
        total: u64,
        seconds: f64,
    },
    Built(Box<Atlas>),
    Failed(String),
    /// The run being opened is replayed: episodes done, of the run's.
    Opening {
        done: u64,
        total: u64,
    },
    /// The run could not be opened (why).
    OpenFailed(String),
    /// The run opened, or the opening was given up: the screen takes keys again.
    Opened,
}

/// One key of the screen: the keys, how help shows them, what they do.
pub(crate) struct AtlasKey {
    pub(crate) keys: &'static [KeyCode],
    pub(crate) label: &'static str,
    pub(crate) action: AtlasAction,
    pub(crate) help: &'static str,
}

const fn key(keys: &'static [KeyCode], label: &'static str, action: AtlasAction, help: &'static str) -> AtlasKey {
    AtlasKey { keys, label, action, help }
}

/// The screen's keys, in the order help lists them. Ctrl-C quits too.
pub(crate) const KEYS: &[AtlasKey] = &[
    key(&[KeyCode::Char('q')], "q ^C", AtlasAction::Quit, "quit (the atlas' work is stopped)"),
    key(&[KeyCode::Char('?')], "?", AtlasAction::Help, "show or hide this help"),
    key(&[KeyCode::Esc], "Esc", AtlasAction::Close, "close the help"),
    key(&[KeyCode::Char('k'), KeyCode::Up], "k ↑", AtlasAction::Up, "previous state"),
    key(&[KeyCode::Char('j'), KeyCode::Down], "j ↓", AtlasAction::Down, "next state"),
    key(&[KeyCode::PageUp], "PgUp", AtlasAction::PageUp, "a page up"),
    key(&[KeyCode::PageDown], "PgDn", AtlasAction::PageDown, "a page down"),
    key(&[KeyCode::Home], "Home", AtlasAction::Home, "first state"),
    key(&[KeyCode::End], "End", AtlasAction::End, "last state"),
    key(&[KeyCode::Enter], "Enter", AtlasAction::Open, "open the run where the state mattered most"),
];

/// Lines of the screen that are not rows of the states table: the title, the table's borders
/// and header, the selected state's panel (two lines and borders) and the footer.
pub(crate) const CHROME: usize = 1 + 3 + 4 + 1;

/// The key that, in a run the atlas opened, comes back to the atlas.
pub(crate) const BACK: KeyCode = KeyCode::Backspace;

/// What the columns of the states table mean (help's legend).
pub(crate) const LEGEND: [&str; 10] = [
    " States most implicated first: by runs, then in set, then alone",
    " runs: runs in which an event names the state (any agent), of the runs",
    " agents: the same per agent · in set: runs with it in a smallest restoring set",
    " alone: mean share of the drop restoring the pair alone gives back (1 = all)",
    " before → after: runs per action at the reference and at the explained moment",
    " CLL: in LTM: runs whose lost action was in long-term memory",
    "      drawn: drawn back from long-term memory after the explained moment",
    "      back: the pair has its reference value at the run's end",
    " mattered most: the run, event and agent where restoring it alone gave most",
    " Enter opens that run at that event, inspector on the pair; Backspace returns",
];

/// The action of a key on the atlas screen, or `None` for a key that does nothing.
pub(crate) fn action_for(key: KeyEvent) -> Option<AtlasAction> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(key.code, KeyCode::Char('c')).then_some(AtlasAction::Quit);
    }
    KEYS.iter().find(|k| k.keys.contains(&key.code)).map(|k| k.action.clone())
}

/// Where the atlas' work is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Stage {
    /// Being built: runs done, of runs, seconds so far.
    Computing {
        done: u64,
        total: u64,
        seconds: f64,
    },
    Built(Box<Atlas>),
    Failed(String),
}

/// A run being opened from the atlas: its replay's progress.
#[derive(Clone, Debug, PartialEq)]
pub struct Opening {
    pub run: u64,
    pub event: usize,
    pub done: u64,
    pub(crate) total: u64,
}

/// The atlas screen's state.
#[derive(Clone, Debug, PartialEq)]
pub struct AtlasScreen {
    heading: Heading,
    stage: Stage,
    /// The selected row of the states table, and the first row shown.
    selected: usize,
    top: usize,
    help: bool,
    quit: bool,
    /// A state whose run Enter asked to open, for the driver to take.
    open: Option<usize>,
    opening: Option<Opening>,
    notice: Option<String>,
    size: (u16, u16),
    color: bool,
}

impl AtlasScreen {
    /// The screen of an atlas about to be built.
    pub fn new(heading: Heading) -> Self {
        let total = heading.runs as u64;
        Self {
            heading,
            stage: Stage::Computing { done: 0, total, seconds: 0.0 },
            selected: 0,
            top: 0,
            help: false,
            quit: false,
            open: None,
            opening: None,
            notice: None,
            size: (80, 24),
            color: true,
        }
    }

    pub fn with_color(mut self, color: bool) -> Self {
        self.color = color;
        self
    }

    pub(crate) fn heading(&self) -> &Heading {
        &self.heading
    }

    pub(crate) fn stage(&self) -> &Stage {
        &self.stage
    }

    pub fn atlas(&self) -> Option<&Atlas> {
        match &self.stage {
            Stage::Built(atlas) => Some(atlas),
            _ => None,
        }
    }

    /// The selected state, once built.
    pub fn selected_state(&self) -> Option<&AtlasState> {
        self.atlas()?.states.get(self.selected)
    }

    pub fn selected(&self) -> usize {
        self.selected
    }

    pub fn top(&self) -> usize {
        self.top
    }

    pub(crate) fn help_open(&self) -> bool {
        self.help
    }

    pub fn quit(&self) -> bool {
        self.quit
    }

    pub fn opening(&self) -> Option<&Opening> {
        self.opening.as_ref()
    }

    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    pub(crate) fn size(&self) -> (u16, u16) {
        self.size
    }

    pub(crate) fn color(&self) -> bool {
        self.color
    }

    /// The state Enter asked to open (its index), not yet taken by the driver.
    pub fn open_request(&self) -> Option<usize> {
        self.open
    }

    /// Rows of the states table on screen: the screen less the title, the table's header and
    /// borders, the selected state's panel and the footer.
    pub fn page(&self) -> usize {
        usize::from(self.size.1).saturating_sub(CHROME).max(1)
    }

    fn rows(&self) -> usize {
        self.atlas().map_or(0, |a| a.states.len())
    }

    /// Applies one action. The only place the screen's state changes.
    pub fn update(&mut self, action: AtlasAction) {
        if !matches!(action, AtlasAction::Progress { .. } | AtlasAction::Opening { .. } | AtlasAction::Resize(..)) {
            self.notice = None;
        }
        let last = self.rows().saturating_sub(1);
        match action {
            AtlasAction::Quit => self.quit = true,
            AtlasAction::Help => self.help = !self.help,
            AtlasAction::Close => self.help = false,
            // While a run opens, only q, ? and Esc are taken.
            _ if self.opening.is_some() && !Self::is_news(&action) => {}
            AtlasAction::Up => self.selected = self.selected.saturating_sub(1),
            AtlasAction::Down => self.selected = (self.selected + 1).min(last),
            AtlasAction::PageUp => self.selected = self.selected.saturating_sub(self.page()),
            AtlasAction::PageDown => self.selected = (self.selected + self.page()).min(last),
            AtlasAction::Home => self.selected = 0,
            AtlasAction::End => self.selected = last,
            AtlasAction::Open => match &self.stage {
                Stage::Built(atlas) if !atlas.states.is_empty() => self.open = Some(self.selected),
                Stage::Built(_) => self.notice = Some("no state to open: no event names a pair".into()),
                _ => self.notice = Some("the atlas is still being computed; Enter opens a state once it is".into()),
            },
            AtlasAction::Resize(w, h) => self.size = (w, h),
            AtlasAction::Progress { done, total, seconds } => {
                if matches!(self.stage, Stage::Computing { .. }) {
                    self.stage = Stage::Computing { done, total, seconds };
                }
            }
            AtlasAction::Built(atlas) => self.stage = Stage::Built(atlas),
            AtlasAction::Failed(why) => self.stage = Stage::Failed(why),
            AtlasAction::Opening { done, total } => {
                if let Some(i) = self.open.take() {
                    let (run, event) = self
                        .atlas()
                        .and_then(|a| a.states.get(i))
                        .map_or((0, 0), |s| (s.strongest.source.run, s.strongest.event));
                    self.opening = Some(Opening { run, event, done, total });
                } else if let Some(o) = &mut self.opening {
                    (o.done, o.total) = (done, total);
                }
            }
            AtlasAction::OpenFailed(why) => {
                (self.open, self.opening) = (None, None);
                self.notice = Some(why);
            }
            AtlasAction::Opened => (self.open, self.opening) = (None, None),
        }
        self.follow_selection();
    }

    /// News of the work behind the screen, taken whatever the screen is doing.
    fn is_news(action: &AtlasAction) -> bool {
        matches!(
            action,
            AtlasAction::Resize(..)
                | AtlasAction::Progress { .. }
                | AtlasAction::Built(_)
                | AtlasAction::Failed(_)
                | AtlasAction::Opening { .. }
                | AtlasAction::OpenFailed(_)
                | AtlasAction::Opened
        )
    }

    /// The first row shown keeps the selected one on screen.
    fn follow_selection(&mut self) {
        let page = self.page();
        if self.selected < self.top {
            self.top = self.selected;
        } else if self.selected >= self.top + page {
            self.top = self.selected + 1 - page;
        }
        self.top = self.top.min(self.rows().saturating_sub(page));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_bound_once_and_backspace_is_free_in_the_lab() {
        let mut seen = std::collections::BTreeSet::new();
        for k in KEYS {
            for code in k.keys {
                assert!(seen.insert(format!("{code:?}")), "{code:?} bound twice");
                assert_eq!(action_for(KeyEvent::new(*code, KeyModifiers::NONE)), Some(k.action.clone()));
            }
        }
        assert!(!seen.contains(&format!("{BACK:?}")));
        // The run's lab leaves Backspace to its prompts: outside them it comes back here.
        assert!(crate::ui::keymap::BINDINGS.iter().all(|b| !b.keys.contains(&BACK)));
        let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
        assert_eq!(action_for(ctrl_c), Some(AtlasAction::Quit));
    }

    #[test]
    fn enter_before_the_atlas_is_built_and_a_failed_opening_say_why() {
        let heading = Heading {
            scenario: "lotz-8".into(),
            learner: crate::scenario::LearnerKind::Ea,
            memory: crate::scenario::MemoryKind::Ll,
            profile: crate::scenario::Profile::Paper,
            runs: 2,
            subtask: "lo".into(),
            layer: None,
            at: crate::experiment::explain::At::Lowest,
            domain: crate::lab::Lab::open(
                &crate::scenario::Registry::builtin(),
                "lotz-8",
                &crate::scenario::Overrides::default(),
            )
            .unwrap()
            .snapshot()
            .info
            .clone(),
        };
        let mut screen = AtlasScreen::new(heading);
        screen.update(AtlasAction::Open);
        assert_eq!(screen.open_request(), None);
        assert!(screen.notice().is_some_and(|n| n.contains("still being computed")));
        // News of the build leaves the notice; a key clears it.
        screen.update(AtlasAction::Progress { done: 1, total: 2, seconds: 0.5 });
        assert!(screen.notice().is_some());
        screen.update(AtlasAction::Help);
        assert!(screen.help_open());
        screen.update(AtlasAction::OpenFailed("gone".into()));
        assert_eq!((screen.opening(), screen.notice()), (None, Some("gone")));
    }
}
