//! The explanation as Markdown, for reading.

use super::{ExplainedEvent, Explanation, Measured, PairHistory, Printed};
use crate::domains::DomainInfo;
use crate::text::count;

fn score(x: f64) -> String {
    format!("{x:.4}")
}

/// A subtask's score as the lab shows it: whole numbers for counts.
fn shown(x: f64, integral: bool) -> String {
    if integral { format!("{x:.0}") } else { format!("{x:.2}") }
}

impl Printed<'_, Explanation> {
    pub fn to_markdown(&self) -> String {
        let (x, info) = (self.of, self.info);
        let mut out = format!(
            "# Explanation: {} (seed {}, {} {} {})\n\n",
            crate::text::clean(&x.run.scenario),
            x.run.seed,
            x.run.learner,
            x.run.memory,
            x.run.profile
        );
        if let Some(events) = &x.events {
            if events.is_empty() {
                out += &match x.events_in_run {
                    Some(n) if n > 0 => format!(
                        "No event matches {} (the run has {}; `cll explain` without filters lists them).\n",
                        x.filters.join(" "),
                        count(n, "forgetting event")
                    ),
                    _ => "No forgetting event in this run.\n".into(),
                };
            }
            for e in events {
                out += &event_section(e, info);
            }
        }
        if let Some(h) = &x.history {
            out += &history_section(h, info);
        }
        out
    }
}

/// Where a pair changed: after an episode, or at a layer's start after it.
fn changed_at(episode: Option<usize>, at_layer_start: Option<usize>) -> String {
    match (episode, at_layer_start) {
        (None, _) => "–".into(),
        (Some(e), None) => e.to_string(),
        (Some(e), Some(layer)) => format!("{e}, at L{layer}'s start"),
    }
}

fn event_section(e: &ExplainedEvent, info: &DomainInfo) -> String {
    let n = e.integral;
    let mut out = format!(
        "## Event {}: {} {} → {}, from ep {}, lowest ep {} (L{})\n\nReference: episode {}, score {} ({}). Drop: \
         episode {}, score {}; lowest {} at episode {}. Pairs compared at the {}; the drop ends at {} or more.\n",
        e.index,
        e.subtask,
        shown(e.reference.score, n),
        shown(e.lowest.score, n),
        e.drop.episode,
        e.lowest.episode,
        e.layer,
        e.reference.episode,
        score(e.reference.score),
        match e.reference_measured_by {
            Measured::Evaluation => "a greedy evaluation",
            Measured::Training => "its training episode's own score",
        },
        e.drop.episode,
        score(e.drop.score),
        score(e.lowest.score),
        e.lowest.episode,
        crate::named::Named::name(e.explained_at),
        score(e.ended_from),
    );
    out += &format!(
        "Replaying that evaluation: {} with no pair restored, {} with {} restored",
        score(e.unrestored_score),
        score(e.restored_all_score),
        match e.pairs.len() {
            0 => "no changed pair".to_string(),
            1 => "the 1 changed pair".to_string(),
            k => format!("all {k} changed pairs"),
        }
    );
    // Agents by name, as the table names them (`B:17`).
    let agent =
        |a: usize| e.pairs.iter().find(|p| p.agent == a).map_or_else(|| a.to_string(), |p| p.agent_name.clone());
    let named =
        |r: &super::Restoring| r.pairs.iter().map(|&(a, s)| format!("{}:{s}", agent(a))).collect::<Vec<_>>().join(" ");
    out += &match &e.restoring {
        Some(r) if e.restored_all_score < e.ended_from => format!(
            ": restoring them all does not end the drop (the pairs interfere), but restoring {} ({}) does: {}.\n",
            count(r.pairs.len(), "pair"),
            named(r),
            score(r.score)
        ),
        Some(r) if r.pairs.len() < e.pairs.len() => {
            format!("; restoring {} ({}) is enough: {}.\n", count(r.pairs.len(), "pair"), named(r), score(r.score))
        }
        Some(_) if e.pairs.len() == 1 => ": restoring it ends the drop.\n".into(),
        Some(_) => ": every one of them is needed to end the drop.\n".into(),
        None if e.pairs.is_empty() => ".\n".into(),
        None => ": restoring them one by one, most useful first, never ends the drop.\n".into(),
    };
    if e.pairs.is_empty() {
        out += "The policy is the same at both moments: the drop is in how the score was measured, not forgetting.\n";
    } else if e.reference_policy_score < e.ended_from {
        out += &format!(
            "Measured as the drop is, the whole policy of the reference moment scores {}: {}\n",
            score(e.reference_policy_score),
            match e.reference_measured_by {
                Measured::Training => {
                    "the reference is a training episode's score (exploration included), not a greedy \
                     evaluation of the policy, so this drop is partly a change of measure, not forgetting."
                }
                Measured::Evaluation => "the drop is not undone by going back to that policy.",
            }
        );
    }
    out += "\n";
    if e.pairs.is_empty() {
        out += "No pair changed between the two moments.\n\n";
        return out;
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
            info.mask_label(p.before),
            info.mask_label(p.after),
            changed_at(p.changed_at, p.at_layer_start),
            p.cause.map_or("–", crate::named::Named::name),
            p.visits_reference,
            p.visits_drop
        );
    }
    out + "\n"
}

fn history_section(h: &PairHistory, info: &DomainInfo) -> String {
    let p = &h.pair;
    let mut out = format!("## History of {} in state {} ({})\n\n", p.agent_name, p.state_label, p.state);
    if h.history.is_empty() {
        out += "The pair never changed.\n";
    } else {
        out += "| after episode | before → after | cause | scores |\n|---|---|---|---|\n";
        for c in &h.history {
            let scores: Vec<String> = c.scores.iter().map(|(id, v)| format!("{id} {}", score(*v))).collect();
            out += &format!(
                "| {} | {} → {} | {} | {} |\n",
                changed_at(Some(c.episode), c.at_layer_start),
                info.mask_label(c.before),
                info.mask_label(c.after),
                crate::named::Named::name(c.cause),
                scores.join(", ")
            );
        }
    }
    let ends: Vec<String> =
        p.layer_ends.iter().map(|v| format!("L{} {}", v.layer, info.mask_label(v.action))).collect();
    out += &format!("\nAt the layer ends: {}.\n", if ends.is_empty() { "none yet".into() } else { ends.join(", ") });
    let stored: Vec<String> =
        p.long_term.iter().map(|v| format!("{}@L{}", info.mask_label(v.action), v.layer)).collect();
    out += &format!("In long-term memory: {}.\n", if stored.is_empty() { "nothing".into() } else { stored.join(" ") });
    out
}
