//! Text from outside (scenario names, labels, paths, provenance) made safe to print: control
//! characters never reach a terminal.

/// `text` with every control character replaced by `?`.
pub fn clean(text: &str) -> String {
    text.chars().map(|c| if c.is_control() { '?' } else { c }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_newlines_are_replaced() {
        assert_eq!(clean("a\u{1b}[2Jb\nc\u{7}"), "a?[2Jb?c?");
        assert_eq!(clean("Take-off ≥ 5"), "Take-off ≥ 5");
    }
}
