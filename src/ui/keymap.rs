//! Keys to actions: one table, read both by [`action_for`] and by the help overlay, so the two
//! can never disagree.

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::action::Action;

/// One binding: the keys, how help shows them, and what they do.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Binding {
    pub(crate) keys: &'static [KeyCode],
    pub(crate) label: &'static str,
    pub(crate) action: Action,
    pub(crate) help: &'static str,
}

const fn bind(keys: &'static [KeyCode], label: &'static str, action: Action, help: &'static str) -> Binding {
    Binding { keys, label, action, help }
}

/// Every binding outside the prompt, in the order help lists them. Ctrl-C quits too.
pub(crate) const BINDINGS: &[Binding] = &[
    bind(&[KeyCode::Char('q')], "q ^C", Action::Quit, "quit"),
    bind(&[KeyCode::Esc], "Esc", Action::Close, "close the topmost overlay"),
    bind(&[KeyCode::Char('?')], "?", Action::Help, "help, its next page, hide"),
    bind(&[KeyCode::Char(' ')], "space", Action::Play, "play / pause"),
    bind(&[KeyCode::Char('s'), KeyCode::Right], "s →", Action::Step, "one time step"),
    bind(&[KeyCode::Char('e')], "e", Action::FinishEpisode, "finish the episode"),
    bind(&[KeyCode::Char('L')], "L", Action::FinishLayer, "finish the layer"),
    bind(&[KeyCode::Char('b'), KeyCode::Left], "b ←", Action::BackStep, "back one time step"),
    bind(&[KeyCode::Char('B')], "B", Action::BackEpisode, "back one episode"),
    bind(&[KeyCode::Char('+'), KeyCode::Char('=')], "+", Action::Faster, "faster, to full speed"),
    bind(&[KeyCode::Char('-')], "-", Action::Slower, "slower, to 1 step a frame"),
    bind(&[KeyCode::Char('g')], "g", Action::OpenJump, "jump to an episode"),
    bind(&[KeyCode::Char('n')], "n", Action::NextEvent, "next forgetting event"),
    bind(&[KeyCode::Char('N')], "N", Action::PrevEvent, "prev. forgetting event"),
    bind(&[KeyCode::Char('v')], "v", Action::Events, "list forgetting events"),
    bind(&[KeyCode::Char('f')], "f", Action::EventSubtask, "events of a subtask / all"),
    bind(&[KeyCode::Char('l')], "l", Action::EventLayer, "events of one layer / all"),
    bind(&[KeyCode::Char('i')], "i", Action::Inspect, "explain an event's pairs"),
    bind(&[KeyCode::Char('m')], "m", Action::EventMoment, "inspector: lowest, onset, now"),
    bind(&[KeyCode::Char('h')], "h", Action::History, "history of selected pair"),
    bind(&[KeyCode::Char('F')], "F", Action::MemoryFilter, "memory rows: all, Δ, ↺, …"),
    bind(&[KeyCode::Char('/')], "/", Action::Search, "memory rows: search words"),
    bind(&[KeyCode::Char('a')], "a", Action::NextAgent, "next agent"),
    bind(&[KeyCode::Char('A')], "A", Action::PrevAgent, "previous agent"),
    bind(&[KeyCode::Tab], "Tab", Action::FocusNext, "focus next panel"),
    bind(&[KeyCode::BackTab], "S-Tab", Action::FocusPrev, "focus previous panel"),
    bind(&[KeyCode::Char('j'), KeyCode::Down], "j ↓", Action::ScrollDown, "next row / scroll down"),
    bind(&[KeyCode::Char('k'), KeyCode::Up], "k ↑", Action::ScrollUp, "previous row / scroll up"),
    bind(&[KeyCode::PageDown], "PgDn", Action::PageDown, "page down"),
    bind(&[KeyCode::PageUp], "PgUp", Action::PageUp, "page up"),
    bind(&[KeyCode::Home], "Home", Action::ScrollTop, "first row / top"),
    bind(&[KeyCode::End], "End", Action::ScrollBottom, "last row / bottom"),
    bind(&[KeyCode::Enter], "Enter", Action::NextStep, "open selected / next step"),
    bind(&[KeyCode::Char('p')], "p", Action::PrevStep, "walkthrough: previous step"),
    bind(&[KeyCode::Char('r')], "r", Action::RestartLesson, "walkthrough: restart"),
    bind(&[KeyCode::Char('G')], "G", Action::OpenGoToStep, "walkthrough: go to step N"),
];

/// Who takes the keys now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Lab,
    /// A list overlay is open: Enter acts on its selected row.
    List,
    /// The episode prompt: digits only.
    Digits,
    /// The search prompt: any text.
    Text,
}

/// The action of a key, or `None` for a key that does nothing.
pub fn action_for(key: KeyEvent, mode: Mode) -> Option<Action> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(key.code, KeyCode::Char('c')).then_some(Action::Quit);
    }
    match (mode, key.code) {
        (Mode::Digits | Mode::Text, KeyCode::Backspace) => Some(Action::PromptBackspace),
        (Mode::Digits | Mode::Text, KeyCode::Enter) => Some(Action::PromptSubmit),
        (Mode::Digits | Mode::Text, KeyCode::Esc) => Some(Action::PromptCancel),
        (Mode::Digits, KeyCode::Char(c)) if c.is_ascii_digit() => Some(Action::PromptChar(c)),
        (Mode::Text, KeyCode::Char(c)) => Some(Action::PromptChar(c)),
        (Mode::Digits | Mode::Text, _) => None,
        (Mode::List, KeyCode::Enter) => Some(Action::Select),
        _ => BINDINGS.iter().find(|b| b.keys.contains(&key.code)).map(|b| b.action),
    }
}

/// Every binding as help lists it: its keys as shown, and what they do (the lab's man page
/// lists them from here).
pub fn listing() -> impl Iterator<Item = (&'static str, &'static str)> {
    BINDINGS.iter().map(|b| (b.label, b.help))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode) -> KeyEvent {
        KeyEvent::new(code, KeyModifiers::NONE)
    }

    #[test]
    fn the_keys_scripts_rely_on() {
        let lab = Mode::Lab;
        assert_eq!(action_for(key(KeyCode::Char('q')), lab), Some(Action::Quit));
        assert_eq!(action_for(key(KeyCode::Esc), lab), Some(Action::Close), "Esc never quits");
        assert_eq!(action_for(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL), lab), Some(Action::Quit));
        let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
        assert_eq!(action_for(ctrl_c, Mode::Digits), Some(Action::Quit));
        assert_eq!(action_for(key(KeyCode::Char('?')), lab), Some(Action::Help));
        assert_eq!(action_for(key(KeyCode::Char(' ')), lab), Some(Action::Play));
        assert_eq!(action_for(key(KeyCode::Char('e')), lab), Some(Action::FinishEpisode));
        assert_eq!(action_for(key(KeyCode::Char('L')), lab), Some(Action::FinishLayer));
        assert_eq!(action_for(key(KeyCode::Enter), Mode::List), Some(Action::Select));
    }

    #[test]
    fn the_prompt_takes_digits_and_nothing_else() {
        assert_eq!(action_for(key(KeyCode::Char('7')), Mode::Digits), Some(Action::PromptChar('7')));
        assert_eq!(action_for(key(KeyCode::Char('q')), Mode::Digits), None);
        assert_eq!(action_for(key(KeyCode::Char('q')), Mode::Text), Some(Action::PromptChar('q')));
        assert_eq!(action_for(key(KeyCode::Enter), Mode::Digits), Some(Action::PromptSubmit));
        assert_eq!(action_for(key(KeyCode::Esc), Mode::Digits), Some(Action::PromptCancel));
    }

    #[test]
    fn no_key_is_bound_twice_and_releases_do_nothing() {
        let mut seen = std::collections::BTreeSet::new();
        for b in BINDINGS {
            for k in b.keys {
                assert!(seen.insert(format!("{k:?}")), "{k:?} bound twice");
            }
        }
        let mut release = key(KeyCode::Char('q'));
        release.kind = KeyEventKind::Release;
        assert_eq!(action_for(release, Mode::Lab), None);
    }
}
