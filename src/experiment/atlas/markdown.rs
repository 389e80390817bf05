//! The atlas as Markdown, for reading.

use std::collections::BTreeMap;

use super::{Atlas, AtlasState, RunSource, actions_named};
use crate::experiment::explain::Printed;
use crate::text::{clean, count, shell_word};

/// The command that opens `source` in the lab at `event`, explained at `at`.
pub(crate) fn open_command(source: &RunSource, event: usize, at: crate::experiment::explain::At) -> String {
    format!("cll tui --from {} --line {} --event {event} --at {at}", shell_word(&source.file), source.line)
}

/// `depot×4, unvisit×1` (with `separator` between): counts, largest first.
pub(crate) fn counted(counts: &BTreeMap<String, u64>, separator: &str) -> String {
    let mut items: Vec<(&String, &u64)> = counts.iter().collect();
    items.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
    items.iter().map(|(k, n)| format!("{}×{n}", clean(k))).collect::<Vec<_>>().join(separator)
}

/// A CLL count, `–` under LL.
pub(crate) fn optional(n: Option<u64>) -> String {
    n.map_or_else(|| "–".into(), |n| n.to_string())
}

impl Printed<'_, Atlas> {
    pub(crate) fn to_markdown(&self) -> String {
        let a = self.of;
        let layer = a.layer.map_or_else(|| "every layer".to_string(), |l| format!("layer {l}"));
        let mut out = format!(
            "# Forgetting atlas: {}, {layer}, explained at the {}\n\n{} · {} · {} · {} · {}, {} explained.\n\n",
            clean(&a.subtask),
            if a.at == crate::experiment::explain::At::Lowest { "lowest point" } else { "drop's onset" },
            clean(&a.scenario),
            a.learner,
            a.memory,
            a.profile,
            count(a.runs, "run"),
            count(a.events, "event"),
        );
        out += "Each run is run again exactly and its events explained as `cll explain --from FILE --line L` \
                explains them. `runs`: runs in which an event names the state (any agent); `agents`: the same \
                per agent; `in set`: runs in which it is in an event's smallest restoring set; `alone`: the mean \
                share of the drop restoring the pair alone gives back (1 = all of it); `before → after`: runs \
                per action at the reference and at the explained moment.";
        if a.memory == crate::scenario::MemoryKind::Cll {
            out += " `in LTM`: runs in which the action lost was in long-term memory (stored before the final \
                    layer); `drawn`: runs in which an episode after the explained moment drew the state's action \
                    from long-term memory while it held the lost one; `back`: runs in which the pair has its \
                    reference value at the run's end.";
        }
        out += "\n\n";
        if a.states.is_empty() {
            out += &format!(
                "No event of {} {} names a pair in these runs.\n",
                clean(&a.subtask),
                if a.layer.is_some() { format!("in {layer}") } else { String::new() }
            );
        } else {
            out += &self.states_table();
        }
        out += &format!(
            "\n## Never changed\n\nStates the {} evaluation visits (at each event's reference; in a run without \
             one, at the end of {}) and no event names: {}.\n\n",
            clean(&a.subtask),
            if a.layer.is_some() { layer.clone() } else { "the run".into() },
            if a.never_changed.is_empty() { "none".into() } else { count(a.never_changed.len(), "state") }
        );
        if !a.never_changed.is_empty() {
            out += "| state | label | runs |\n|---:|---|---:|\n";
            for s in &a.never_changed {
                out += &format!("| {} | {} | {}/{} |\n", s.state, clean(&s.state_label), s.runs, a.runs);
            }
        }
        let cll = a.memory == crate::scenario::MemoryKind::Cll;
        out += "\n## Runs\n\n| # | file | line | run | seed | events | pairs named |";
        out += if cll {
            " in LTM | drawn | back |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
        } else {
            "\n|---:|---|---:|---:|---:|---:|---:|\n"
        };
        for (i, r) in a.run_list.iter().enumerate() {
            let s = &r.source;
            out += &format!(
                "| {i} | {} | {} | {} | {} | {} | {} |",
                clean(&s.file),
                s.line,
                s.run,
                s.seed,
                r.events,
                r.pairs
            );
            if cll {
                let n = |v: Option<usize>| v.map_or_else(|| "–".into(), |v| v.to_string());
                out += &format!(" {} | {} | {} |", n(r.in_ltm), n(r.reintroduced), n(r.recovered));
            }
            out += "\n";
        }
        out
    }

    fn states_table(&self) -> String {
        let a = self.of;
        let cll = a.memory == crate::scenario::MemoryKind::Cll;
        let mut out = String::from("| state | label | runs | agents | in set | alone | before → after |");
        if cll {
            out += " in LTM | drawn | back |";
        }
        out += " mattered most |\n|---:|---|---:|---|---:|---:|---|";
        if cll {
            out += "---:|---:|---:|";
        }
        out += "---|\n";
        for s in &a.states {
            out += &self.state_row(s, cll);
        }
        out
    }

    fn state_row(&self, s: &AtlasState, cll: bool) -> String {
        let a = self.of;
        let mut row = format!(
            "| {} | {} | {}/{} | {} | {} | {:.2} | {} → {} |",
            s.state,
            clean(&s.state_label),
            s.runs,
            a.runs,
            counted(&s.agents, ", "),
            s.in_restoring_set,
            s.mean_restored_alone,
            counted(&actions_named(&s.before, self.info), ", "),
            counted(&actions_named(&s.after, self.info), ", ")
        );
        if cll {
            row += &format!(" {} | {} | {} |", optional(s.in_ltm), optional(s.reintroduced), optional(s.recovered));
        }
        let m = &s.strongest;
        row += &format!(
            " {} alone, agent {}, run {}: `{}` |\n",
            format_args!("{:.2}", m.restored_alone),
            clean(&m.agent),
            m.source.run,
            open_command(&m.source, m.event, a.at)
        );
        row
    }
}
