//! Keys to actions: one table, read both by [`action_for`] and by the help overlay, so the two
//! can never disagree.

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::action::Action;

/// One binding: the keys, how help shows them, and what they do.
#[derive(Clone, Copy, Debug)]
pub struct Binding {
    pub keys: &'static [KeyCode],
    pub label: &'static str,
    pub action: Action,
    pub help: &'static str,
}

const fn bind(keys: &'static [KeyCode], label: &'static str, action: Action, help: &'static str) -> Binding {
    Binding { keys, label, action, help }
}

/// Every binding outside the prompt, in the order help lists them. Ctrl-C quits too.
pub const BINDINGS: &[Binding] = &[
    bind(&[KeyCode::Char('q'), KeyCode::Esc], "q Esc ^C", Action::Quit, "quit"),
    bind(&[KeyCode::Char('?')], "?", Action::Help, "show or hide help"),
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
    bind(&[KeyCode::Char('a')], "a", Action::NextAgent, "next agent"),
    bind(&[KeyCode::Char('A')], "A", Action::PrevAgent, "previous agent"),
    bind(&[KeyCode::Tab], "Tab", Action::FocusNext, "focus next panel"),
    bind(&[KeyCode::BackTab], "S-Tab", Action::FocusPrev, "focus previous panel"),
    bind(&[KeyCode::Char('j'), KeyCode::Down], "j ↓", Action::ScrollDown, "scroll down"),
    bind(&[KeyCode::Char('k'), KeyCode::Up], "k ↑", Action::ScrollUp, "scroll up"),
    bind(&[KeyCode::PageDown], "PgDn", Action::PageDown, "page down"),
    bind(&[KeyCode::PageUp], "PgUp", Action::PageUp, "page up"),
    bind(&[KeyCode::Enter], "Enter", Action::NextStep, "walkthrough: next step"),
];

/// The action of a key, or `None` for a key that does nothing. `prompt_open` says whether the
/// episode prompt takes the keys.
pub fn action_for(key: KeyEvent, prompt_open: bool) -> Option<Action> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(key.code, KeyCode::Char('c')).then_some(Action::Quit);
    }
    if prompt_open {
        return match key.code {
            KeyCode::Char(c) if c.is_ascii_digit() => Some(Action::PromptChar(c)),
            KeyCode::Backspace => Some(Action::PromptBackspace),
            KeyCode::Enter => Some(Action::PromptSubmit),
            KeyCode::Esc => Some(Action::PromptCancel),
            _ => None,
        };
    }
    BINDINGS.iter().find(|b| b.keys.contains(&key.code)).map(|b| b.action)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode) -> KeyEvent {
        KeyEvent::new(code, KeyModifiers::NONE)
    }

    #[test]
    fn the_keys_scripts_rely_on() {
        assert_eq!(action_for(key(KeyCode::Char('q')), false), Some(Action::Quit));
        assert_eq!(action_for(key(KeyCode::Esc), false), Some(Action::Quit));
        assert_eq!(action_for(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL), false), Some(Action::Quit));
        assert_eq!(action_for(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL), true), Some(Action::Quit));
        assert_eq!(action_for(key(KeyCode::Char('?')), false), Some(Action::Help));
        assert_eq!(action_for(key(KeyCode::Char(' ')), false), Some(Action::Play));
        assert_eq!(action_for(key(KeyCode::Char('e')), false), Some(Action::FinishEpisode));
        assert_eq!(action_for(key(KeyCode::Char('L')), false), Some(Action::FinishLayer));
    }

    #[test]
    fn the_prompt_takes_digits_and_nothing_else() {
        assert_eq!(action_for(key(KeyCode::Char('7')), true), Some(Action::PromptChar('7')));
        assert_eq!(action_for(key(KeyCode::Char('q')), true), None);
        assert_eq!(action_for(key(KeyCode::Enter), true), Some(Action::PromptSubmit));
        assert_eq!(action_for(key(KeyCode::Esc), true), Some(Action::PromptCancel));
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
        assert_eq!(action_for(release, false), None);
    }
}
