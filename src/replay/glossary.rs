//! The marks and abbreviations a lesson's frames use, explained for a handout. A handout's
//! glossary lists the entries whose mark appears in its frames; [`unexplained`] names every
//! mark in a frame that no entry explains (a test keeps that empty for every built-in lesson).

/// A mark or an abbreviation, and what it means on the lab's screen.
pub(crate) struct Entry {
    pub(crate) mark: &'static str,
    pub(crate) meaning: &'static str,
}

const fn entry(mark: &'static str, meaning: &'static str) -> Entry {
    Entry { mark, meaning }
}

/// Every mark (one character) and abbreviation (a word) the lab's panels draw, in the order a
/// glossary lists them.
pub(crate) const ENTRIES: &[Entry] = &[
    entry("▶", "the current state (Working memory), or the agent deciding now (Agents)"),
    entry("Δ", "the pair changed its action since the previous layer's end (Layer ends, Working memory)"),
    entry("↺", "the pair is back to the action it had at an earlier layer's end"),
    entry("*", "the pair was mutated in this episode (Working memory)"),
    entry("^", "the bit mutated in this episode's offspring (World, LO*TZ)"),
    entry("?", "actions tie (World, LO*TZ)"),
    entry("~", "a score of an exploring training episode, not of the greedy policy (Scores)"),
    entry("▀", "a forgetting event: where a subtask's score dropped (Scores)"),
    entry("•", "the first subtask's score and curve (Scores)"),
    entry("▄", "the second subtask's score and curve (Scores)"),
    entry("⣿", "the third subtask's score and curve (Scores)"),
    entry("⡇", "the curves of the Scores chart, drawn in dots"),
    entry("½", "half of the score's range, on the Scores chart's axis (max its top)"),
    entry("▣", "a depot, where a UAV lands and refuels (World)"),
    entry("▓", "a cell every agent has seen (World)"),
    entry("░", "a cell some agents have seen (World)"),
    entry(
        "·",
        "a cell no agent has seen (World, UAVs), or a bit not yet decided (World, LO*TZ); elsewhere it separates items",
    ),
    entry("+", "a survey target (World); +6 after an action: six more actions tie with it"),
    entry("✗", "a UAV out of fuel (World)"),
    entry("→", "the action taken in a state, or an action before → after a change"),
    entry("↓", "more rows below (the panel scrolls)"),
    entry("»", "a row the narration talks about"),
    entry("◆", "the panel the narration talks about (its border is thick too)"),
    entry("!", "a pair the inspected forgetting event names"),
    entry("▸", "the selected row"),
    entry("●", "the panel the keys act on (before its title)"),
    entry("≠", "the two runs side by side differ on this pair"),
    entry("…", "text cut to fit; …#17 ends the words of state 17"),
    entry("#", "#17: state 17, by its number"),
    entry("@", "1@L1: action 1, stored in long-term memory at the end of layer 1"),
    entry("≥", "at least (buf≥5: five or more cells buffered)"),
    entry(">", "more than (>90%: fuel above 90 %)"),
    entry("<", "less than"),
    entry("×", "times"),
    entry("%", "per cent"),
    entry("|", "ll | cll: both runs, side by side"),
    entry("LO", "leading ones: the 1 bits before the first 0 (└──┘ under them in World, ┴ under a single one)"),
    entry("TZ", "trailing zeros: the 0 bits after the last 1 (╘══╛ under them in World, ╧ under a single one)"),
    entry("L1", "layer 1 (L2, L3: layers 2 and 3), or the action stored at its end"),
    entry("LTM", "long-term memory"),
    entry("ep", "episode (counted from 0)"),
    entry("t", "the time step within the episode"),
    entry("r", "origin r: the action was drawn at random (Working memory)"),
    entry("m", "origin m: the action came from a mutation (Working memory)"),
    entry("L", "origin L: the action came from long-term memory (Working memory)"),
    entry("g", "origin g: the action was given by the scenario's start policy"),
    entry("buf", "cells of survey data buffered on board, not yet transmitted"),
    entry("air", "airborne"),
    entry("gnd", "grounded"),
    entry("out", "out of fuel"),
    entry("unvisit", "fly to the closest unvisited cell"),
    entry("depot", "fly to the closest depot (or: at a depot)"),
    entry("low", "fuel low"),
];

/// Characters that draw, not mark: borders, blank space, letters and digits, and the plain
/// punctuation of words and numbers.
fn is_drawing(c: char) -> bool {
    c.is_alphanumeric() || c.is_whitespace() || ('\u{2500}'..='\u{257F}').contains(&c) || ".,:;()'\"-/`=_[]".contains(c)
}

/// The character's entry: braille dots are the curves, whichever dots they are (⣿ has its own).
fn mark_of(c: char) -> String {
    if ('\u{2800}'..='\u{28FF}').contains(&c) && c != '⣿' { "⡇".to_string() } else { c.to_string() }
}

/// Whether `frame` uses `mark`: a character anywhere, an abbreviation as a whole word.
fn uses(frame: &str, mark: &str) -> bool {
    let mut chars = mark.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if !c.is_alphanumeric() => frame.chars().any(|f| mark_of(f) == mark),
        _ => frame.split(|c: char| !c.is_alphanumeric()).any(|word| word == mark),
    }
}

/// The marks and abbreviations seen in the frames so far, for the glossary that ends a handout
/// (frames are written as they are made, never kept).
#[derive(Clone, Debug, Default)]
pub(crate) struct Seen(Vec<bool>);

impl Seen {
    /// Notes every entry `frame` uses.
    pub(crate) fn add(&mut self, frame: &str) {
        self.0.resize(ENTRIES.len(), false);
        for (seen, e) in self.0.iter_mut().zip(ENTRIES) {
            *seen = *seen || uses(frame, e.mark);
        }
    }

    /// The glossary of the entries seen, as a Markdown section.
    pub(crate) fn section(&self) -> String {
        let mut text = String::from(
            "\n## Glossary\n\nThe marks and abbreviations the frames above use.\n\n| Mark | Meaning |\n| --- | --- |\n",
        );
        for (e, _) in ENTRIES.iter().zip(&self.0).filter(|(_, seen)| **seen) {
            let mark = if e.mark == "|" { "\\|".to_string() } else { format!("`{}`", e.mark) };
            text.push_str(&format!("| {mark} | {} |\n", e.meaning.replace('|', "\\|")));
        }
        text
    }
}

/// The marks in `frame` that no entry explains.
pub fn unexplained(frame: &str) -> Vec<char> {
    let mut missing: Vec<char> =
        frame.chars().filter(|&c| !is_drawing(c)).filter(|&c| !ENTRIES.iter().any(|e| e.mark == mark_of(c))).collect();
    missing.sort_unstable();
    missing.dedup();
    missing
}
