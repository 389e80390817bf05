//! What a user (or a replay script) can ask of the lab. Every key and every script line becomes
//! one of these; [`super::App::update`] is the only place that acts on them.

/// One request to the lab.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Quit,
    ToggleHelp,
    TogglePlay,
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
    /// Moves to the moment after this many episodes.
    JumpTo(u64),
    NextEvent,
    PrevEvent,
    NextAgent,
    PrevAgent,
    FocusNext,
    FocusPrev,
    ScrollDown,
    ScrollUp,
    PageDown,
    PageUp,
    /// A character typed into the open prompt.
    PromptChar(char),
    PromptBackspace,
    PromptSubmit,
    PromptCancel,
    /// Guided mode: run on to the lesson's next step.
    Advance,
    /// Time passes: while playing, the engine does one slice of work.
    Tick,
    /// The terminal has a new size.
    Resize(u16, u16),
}

/// Script names of the actions that take no argument, as replay scripts write them.
pub const NAMED: [(&str, Action); 23] = [
    ("quit", Action::Quit),
    ("help", Action::ToggleHelp),
    ("play", Action::TogglePlay),
    ("step", Action::Step),
    ("finish-episode", Action::FinishEpisode),
    ("finish-layer", Action::FinishLayer),
    ("back-step", Action::BackStep),
    ("back-episode", Action::BackEpisode),
    ("faster", Action::Faster),
    ("slower", Action::Slower),
    ("open-jump", Action::OpenJump),
    ("next-event", Action::NextEvent),
    ("prev-event", Action::PrevEvent),
    ("next-agent", Action::NextAgent),
    ("prev-agent", Action::PrevAgent),
    ("focus-next", Action::FocusNext),
    ("focus-prev", Action::FocusPrev),
    ("scroll-down", Action::ScrollDown),
    ("scroll-up", Action::ScrollUp),
    ("page-down", Action::PageDown),
    ("page-up", Action::PageUp),
    ("next-step", Action::Advance),
    ("tick", Action::Tick),
];

impl Action {
    /// The script name of an action; `jump` for [`Action::JumpTo`].
    pub fn name(self) -> &'static str {
        match self {
            Action::JumpTo(_) => "jump",
            Action::PromptChar(_) => "type",
            Action::PromptBackspace => "backspace",
            Action::PromptSubmit => "submit",
            Action::PromptCancel => "cancel",
            Action::Resize(..) => "resize",
            other => NAMED.iter().find(|(_, a)| *a == other).map_or("?", |(n, _)| n),
        }
    }

    /// The argument-free action of this script name.
    pub fn by_name(name: &str) -> Option<Self> {
        NAMED.iter().find(|(n, _)| *n == name).map(|(_, a)| *a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for (name, action) in NAMED {
            assert_eq!(action.name(), name);
            assert_eq!(Action::by_name(name), Some(action));
        }
        assert_eq!(Action::JumpTo(3).name(), "jump");
        assert_eq!(Action::by_name("fly"), None);
    }
}
