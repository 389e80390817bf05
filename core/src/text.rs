//! Text from outside (scenario names, labels, paths, provenance) made safe to print: control
//! characters never reach a terminal.

/// Whether a character may change how a terminal shows what follows it: a control character,
/// a line or paragraph separator (which breaks a line as a newline does), or a bidirectional
/// override, isolate or mark (which can make text read backwards).
fn unsafe_to_print(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{2028}' | '\u{2029}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{200E}' | '\u{200F}' | '\u{061C}'
        )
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

/// Where a text from outside lands in a generated shell script: each place reads it by rules
/// of its own, so each has its own quoting, and a text that cannot be written safely there is
/// refused rather than bent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shell {
    /// One word of a command: the shell reads it back as itself, whatever it holds. A command
    /// passed as one word (`sbatch --wrap CMD`) is quoted twice: its words, then itself.
    Word,
    /// The rest of a `#` comment line: shown as it is, but never ending the comment.
    Comment,
    /// The value of a `#SBATCH` line, which sbatch parses itself (whitespace splits, `'` and `"`
    /// quote, `\` escapes the next character, `#` starts a comment, and old versions blank
    /// out the word `packjob`).
    Directive,
}

/// Why a text cannot be written into a generated script.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Unscriptable {
    #[error("holds the character {0:?}, which a generated script cannot carry safely")]
    Character(char),
    #[error("holds the word \"packjob\", which sbatch blanks out of a #SBATCH line")]
    Packjob,
    #[error("is empty")]
    Empty,
    /// In a Slurm file name pattern (`--output`), a backslash turns every expansion off.
    #[error("holds a backslash, which turns off Slurm's file name patterns (%A, %a, %j)")]
    Backslash,
}

/// `text` written for `place` in a generated script, or why it cannot be. A control character
/// (a newline ends a comment or a directive) or a bidirectional override (which makes the
/// script read otherwise than it runs) is refused everywhere.
pub fn shell(text: &str, place: Shell) -> Result<String, Unscriptable> {
    if let Some(c) = text.chars().find(|&c| unsafe_to_print(c)) {
        return Err(Unscriptable::Character(c));
    }
    match place {
        Shell::Word => Ok(shell_word(text)),
        Shell::Comment => Ok(text.to_string()),
        Shell::Directive => directive(text),
    }
}

/// A `#SBATCH` value, as sbatch reads it back: in double quotes unless it is plain (a
/// backslash before a space would end the word), every ASCII character but a letter, a digit,
/// a space or one of `-_./=:,%@+` escaped with a backslash (a `#` even in quotes ends an old
/// sbatch's line).
fn directive(text: &str) -> Result<String, Unscriptable> {
    if text.to_ascii_lowercase().contains("packjob") {
        return Err(Unscriptable::Packjob);
    }
    if text.is_empty() {
        return Err(Unscriptable::Empty);
    }
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./=:,%@+".contains(c) || !c.is_ascii();
    if text.chars().all(plain) {
        return Ok(text.to_string());
    }
    let mut out = String::from('"');
    for c in text.chars() {
        if !plain(c) && c != ' ' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    Ok(out)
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
    fn generated_scripts_quote_for_the_place_or_refuse() {
        assert_eq!(shell("it's $(x)", Shell::Word).unwrap(), "'it'\\''s $(x)'");
        assert_eq!(shell("plain/dir-1", Shell::Word).unwrap(), "plain/dir-1");
        assert_eq!(shell("a # b", Shell::Comment).unwrap(), "a # b");
        assert_eq!(shell("--output=d/x-%A.log", Shell::Directive).unwrap(), "--output=d/x-%A.log");
        assert_eq!(shell("--output=a b#'\"$", Shell::Directive).unwrap(), "\"--output=a b\\#\\'\\\"\\$\"");
        for place in [Shell::Word, Shell::Comment, Shell::Directive] {
            assert_eq!(shell("a\nb", place), Err(Unscriptable::Character('\n')));
            assert!(shell("a\nb", place).unwrap_err().to_string().contains("'\\n'"));
            assert!(shell("a\u{202e}b", place).is_err());
        }
        assert_eq!(shell("my packjob", Shell::Directive), Err(Unscriptable::Packjob));
    }

    #[test]
    fn escapes_and_newlines_are_replaced() {
        assert_eq!(clean("a\u{1b}[2Jb\nc\u{7}"), "a?[2Jb?c?");
        assert_eq!(clean("Take-off ≥ 5"), "Take-off ≥ 5");
        // Line and paragraph separators break a line as a newline does; U+061C is a bidi mark.
        assert_eq!(clean("a\u{2028}b\u{2029}c\u{85}d\u{61C}e"), "a?b?c?d?e");
    }
}
