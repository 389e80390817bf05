//! Text from outside (scenario names, labels, paths, provenance) made safe to print: control
//! characters never reach a terminal.

/// Whether a character may change how a terminal shows what follows it: a control character,
/// or a bidirectional override or isolate (which can make text read backwards).
fn unsafe_to_print(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{200E}' | '\u{200F}')
}

/// `text` with every such character replaced by `?`: what every name, path or value from
/// outside goes through before it reaches a terminal.
pub fn clean(text: &str) -> String {
    text.chars().map(|c| if unsafe_to_print(c) { '?' } else { c }).collect()
}

/// [`clean`] for a text of several lines (a table, a report): line breaks are kept, nothing is
/// clipped.
pub fn printable(text: &str) -> String {
    text.chars().map(|c| if unsafe_to_print(c) && c != '\n' { '?' } else { c }).collect()
}

/// [`clean`] and [`clip`]: one line of a message, whatever it holds. A newline in a path or a
/// value is a control character like the others and never starts a line of its own, so that no
/// name can forge a second `error:` line; a message of several lines is printed line by line.
pub fn one_line(text: &str) -> String {
    clip(&clean(text))
}

/// Most characters of one value or line shown in a message.
pub const CLIP: usize = 300;

/// `text` cut to [`CLIP`] characters, saying how much was left out (a value from a file can be
/// megabytes long).
pub fn clip(text: &str) -> String {
    let n = text.chars().count();
    if n <= CLIP {
        return text.to_string();
    }
    let kept: String = text.chars().take(CLIP).collect();
    format!("{kept}… ({} more characters)", n - CLIP)
}

/// A word a POSIX shell reads back as itself: single-quoted unless it is plain.
pub fn shell_word(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_.,/=:+@%".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// `1 thing`, `n things`.
pub fn count(n: usize, thing: &str) -> String {
    if n == 1 { format!("1 {thing}") } else { format!("{n} {thing}s") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_is_one_line_with_long_values_clipped() {
        assert_eq!(one_line("a\u{1b}]0;x\u{7}\nerror: b\r\n"), "a?]0;x??error: b??");
        let long = "x".repeat(CLIP + 5);
        assert!(clip(&long).ends_with("… (5 more characters)"));
    }

    #[test]
    fn escapes_and_newlines_are_replaced() {
        assert_eq!(clean("a\u{1b}[2Jb\nc\u{7}"), "a?[2Jb?c?");
        assert_eq!(clean("Take-off ≥ 5"), "Take-off ≥ 5");
    }
}
