//! What a user (or a replay script) can ask of the lab. Every key and every script line becomes
//! one of these; [`super::App::update`] is the only place that acts on them.
//!
//! A script writes an action by its variant's name in kebab-case (`FinishEpisode` is
//! `finish-episode`); the names come from the enum itself, so scripts and code cannot disagree.

use strum::{EnumIter, EnumString, IntoEnumIterator, IntoStaticStr};

/// One request to the lab.
#[derive(Clone, Copy, Debug, PartialEq, Eq, EnumString, IntoStaticStr, EnumIter)]
#[strum(serialize_all = "kebab-case")]
pub enum Action {
    Quit,
    /// Closes the topmost overlay or prompt (and does nothing else).
    Close,
    /// Shows or hides the help overlay.
    Help,
    /// Starts or pauses play.
    Play,
    /// One time step (one decision of every active agent).
    Step,
    FinishEpisode,
    FinishLayer,
    BackStep,
    BackEpisode,
    Faster,
    Slower,
    /// Opens the prompt for an episode number.
    OpenJump,
    /// Moves to the moment after this many episodes (`jump N` in scripts).
    Jump(u64),
    NextEvent,
    PrevEvent,
    /// Shows or hides the list of forgetting events.
    Events,
    /// Cycles the subtask the events are filtered by (all, then each subtask).
    EventSubtask,
    /// Cycles the layer the events are filtered by.
    EventLayer,
    /// Explains the selected event (in the list) or the latest one up to now: the pairs behind
    /// the drop.
    Inspect,
    /// In the inspector: the event at its next moment (lowest point, onset, the lab's present).
    EventMoment,
    /// The history of the selected Working memory row's pair.
    History,
    /// Cycles which rows the memory panels show: all, changed, reverted, from long-term memory,
    /// named by the inspected event.
    MemoryFilter,
    /// Opens the prompt for words a state's name must contain.
    Search,
    /// Acts on the selected row of the open list (Enter).
    Select,
    NextAgent,
    PrevAgent,
    FocusNext,
    FocusPrev,
    ScrollDown,
    ScrollUp,
    PageDown,
    PageUp,
    /// Home: the top of the help, the first row of the list or memory panel, the panel's top.
    ScrollTop,
    /// End: the bottom of the help, the last row, the panel's end.
    ScrollBottom,
    /// A character typed into the open prompt.
    PromptChar(char),
    PromptBackspace,
    PromptSubmit,
    PromptCancel,
    /// Following a lesson: run on to the lesson's next step.
    NextStep,
    /// Following a lesson: back to the moment the previous step was shown.
    PrevStep,
    /// Following a lesson: the lesson from its first step, on a fresh run.
    RestartLesson,
    /// Following a lesson: opens the prompt for a step number to go to.
    OpenGoToStep,
    /// Following a lesson: to step N (from 1) exactly as going forward shows it (`go-to-step N` in
    /// scripts).
    GoToStep(usize),
    /// Time passes: while playing, the engine does one slice of work.
    Tick,
    /// The terminal has a new size.
    Resize(u16, u16),
}

impl Action {
    /// The script name of an action.
    pub(crate) fn name(self) -> &'static str {
        self.into()
    }

    /// Whether a script names this action by itself: not those that carry a value (`jump N` is
    /// read apart) nor the prompt's own keys.
    fn is_scripted(self) -> bool {
        !matches!(
            self,
            Self::Jump(_)
                | Self::GoToStep(_)
                | Self::PromptChar(_)
                | Self::PromptBackspace
                | Self::PromptSubmit
                | Self::PromptCancel
                | Self::Resize(..)
        )
    }

    /// The action of a script name.
    pub(crate) fn by_name(name: &str) -> Option<Self> {
        name.parse().ok().filter(|a: &Self| a.is_scripted())
    }

    /// Every action a script can name by itself, in declaration order.
    pub(crate) fn scripted() -> impl Iterator<Item = Self> {
        Self::iter().filter(|a| a.is_scripted())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let names: Vec<&str> = Action::scripted().map(Action::name).collect();
        assert!(names.contains(&"finish-episode") && names.contains(&"next-step") && names.contains(&"help"));
        for action in Action::scripted() {
            assert_eq!(Action::by_name(action.name()), Some(action));
        }
        assert_eq!(Action::Jump(3).name(), "jump");
        assert_eq!(Action::by_name("jump"), None, "jump takes an argument");
        assert_eq!(Action::GoToStep(2).name(), "go-to-step");
        assert_eq!(Action::by_name("go-to-step"), None, "go-to-step takes an argument");
        assert_eq!(Action::by_name("resize"), None);
        assert_eq!(Action::by_name("fly"), None);
    }
}
