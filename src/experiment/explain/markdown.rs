//! The explanation as Markdown, for reading.

use super::Explanation;

fn score(x: f64) -> String {
    format!("{x:.4}")
}

/// A subtask's score as the lab shows it: whole numbers for counts.
fn shown(x: f64, integral: bool) -> String {
    if integral { format!("{x:.0}") } else { format!("{x:.2}") }
}

impl Explanation {
    pub fn to_markdown(&self) -> String {
        let mut out = format!(
            "# Explanation: {} (seed {}, {} {} {})\n\n",
            crate::text::clean(&self.scenario),
            self.seed,
            self.learner,
            self.memory,
            self.profile
        );
        if let Some(events) = &self.events {
            if events.is_empty() {
                out += "No forgetting event in this run.\n";
            }
            for e in events {
                let n = e.integral;
                out += &format!(
                    "## Event {}: {} {} → {} at ep {} (L{})\n\nReference: episode {}, score {}. Drop: episode {}, score {}; \
                     lowest {} at episode {}. Pairs compared at the {}.\n\
                     Replaying that evaluation: {} with no pair restored, {} with all {} restored; restoring {} of \
                     them ({}) gives {}.\n\n",
                    e.index,
                    e.subtask,
                    shown(e.reference.score, n),
                    shown(e.drop.score, n),
                    e.drop.episode,
                    e.layer,
                    e.reference.episode,
                    score(e.reference.score),
                    e.drop.episode,
                    score(e.drop.score),
                    score(e.lowest.score),
                    e.lowest.episode,
                    crate::named::Named::name(e.explained_at),
                    score(e.unrestored_score),
                    score(e.restored_all_score),
                    e.pairs.len(),
                    e.restoring.pairs.len(),
                    e.restoring.pairs.iter().map(|(a, s)| format!("{a}:{s}")).collect::<Vec<_>>().join(" "),
                    score(e.restoring.score)
                );
                if e.pairs.is_empty() {
                    out += "No pair changed between the two moments.\n\n";
                    continue;
                }
                out += "| restored alone | agent | state | before → after | changed at | cause | visits ref / drop |\n\
                        |---|---|---|---|---|---|---|\n";
                for p in &e.pairs {
                    out += &format!(
                        "| {} | {} | {} ({}) | {} → {} | {} | {} | {} / {} |\n",
                        score(p.restored_score),
                        p.agent_name,
                        p.state_label,
                        p.state,
                        p.before,
                        p.after,
                        p.changed_at.map_or("–".into(), |e| e.to_string()),
                        p.cause.map_or("–", crate::named::Named::name),
                        p.visits_reference,
                        p.visits_drop
                    );
                }
                out += "\n";
            }
        }
        if let Some(h) = &self.history {
            out += &format!("## History of {} in state {} ({})\n\n", h.agent_name, h.state_label, h.state);
            if h.history.is_empty() {
                out += "The pair never changed.\n";
            } else {
                out += "| after episode | before → after | cause | scores |\n|---|---|---|---|\n";
                for c in &h.history {
                    let scores: Vec<String> = c.scores.iter().map(|(id, v)| format!("{id} {}", score(*v))).collect();
                    out += &format!(
                        "| {} | {} → {} | {} | {} |\n",
                        c.episode,
                        c.before,
                        c.after,
                        crate::named::Named::name(c.cause),
                        scores.join(", ")
                    );
                }
            }
            let ends: Vec<String> = h.layer_ends.iter().map(|(l, a)| format!("L{l} {a}")).collect();
            out += &format!(
                "\nAt the layer ends: {}.\n",
                if ends.is_empty() { "none yet".into() } else { ends.join(", ") }
            );
            out += &format!(
                "In long-term memory: {}.\n",
                if h.long_term.is_empty() { "nothing".into() } else { h.long_term.join(" ") }
            );
        }
        out
    }
}
