//! The report as Markdown tables.

use super::tables::{Report, Summary};
use crate::metrics::stats::TestResult;

fn num(x: f64) -> String {
    if x.is_nan() { "–".into() } else { format!("{x:.4}") }
}

fn ms(s: &Summary) -> String {
    format!("{} ({})", num(s.mean), num(s.sd))
}

fn test_text(t: &Option<TestResult>) -> String {
    match t {
        Some(t) => format!("{:.3} (p {:.3e})", t.statistic, t.p),
        None => "–".into(),
    }
}

impl Report {
    /// Markdown tables.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from("# Report\n\n## Layer-end scores, mean (SD) over runs\n\n");
        for c in &self.conditions {
            let ids: Vec<&String> = c.layers.first().map(|l| l.scores.keys().collect()).unwrap_or_default();
            out += &format!("### {} ({} runs)\n\n| layer end |", c.condition.label(), c.runs);
            for id in &ids {
                out += &format!(" {id} |");
            }
            out += "\n|---|";
            out += &"---|".repeat(ids.len());
            out += "\n";
            for l in &c.layers {
                out += &format!("| {} {} |", l.layer, l.name);
                for id in &ids {
                    out += &format!(" {} |", l.scores.get(*id).map_or("–".into(), ms));
                }
                out += "\n";
            }
            out += "\n";
        }
        out += "## Final task\n\n| condition | subtask | mean (SD) | IQM |\n|---|---|---|---|\n";
        for c in &self.conditions {
            out += &format!(
                "| {} | {} | {} | {} |\n",
                c.condition.label(),
                c.final_subtask,
                ms(&c.final_scores),
                num(c.final_iqm)
            );
        }
        out += "\n## Tests\n\n| measure | a | b | mean a − b | z (p) | Welch t (p, df) | bootstrap 95 % | P(a > b) |\n|---|---|---|---|---|---|---|---|\n";
        for t in &self.comparisons {
            let welch = match &t.welch {
                Some(w) => format!("{:.3} (p {:.3e}, df {:.1})", w.statistic, w.p, w.df.unwrap_or(f64::NAN)),
                None => "–".into(),
            };
            let ci = t.bootstrap_95.map_or("–".into(), |(lo, hi)| format!("[{}, {}]", num(lo), num(hi)));
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {:.3} |\n",
                t.measure,
                t.a.label(),
                t.b.label(),
                num(t.mean_difference),
                test_text(&t.z),
                welch,
                ci,
                t.probability_of_improvement
            );
        }
        out += "\n## Forgetting metrics (run-averaged curve), mean (SD over episodes)\n\n| condition | PD | DFM-Even | MFM-Even | DFM-50 | MFM-50 | MFM-Even per run |\n|---|---|---|---|---|---|---|\n";
        for c in &self.conditions {
            if let Some(f) = &c.forgetting {
                out += &format!("| {} |", c.condition.label());
                for (_, m) in f.curve.named() {
                    out += &format!(" {} ({}) |", num(m.mean), num(m.sd));
                }
                out += &format!(" {} |\n", ms(&f.mfm_even_per_run));
            }
        }
        out += "\n## Pairs, mean (SD) over runs\n\n| condition | changes between layer ends | reversions | repaired | permanently damaged | LTM entries | LTM draws |\n|---|---|---|---|---|---|---|\n";
        for c in &self.conditions {
            let changes: Vec<String> = c.pairs.changes.iter().map(|(k, v)| format!("{k} {}", ms(v))).collect();
            let opt = |s: &Option<Summary>| s.as_ref().map_or("–".into(), ms);
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                c.condition.label(),
                changes.join("; "),
                ms(&c.pairs.reversions),
                opt(&c.pairs.repaired),
                opt(&c.pairs.permanently_damaged),
                ms(&c.pairs.ltm_entries),
                ms(&c.pairs.ltm_draws)
            );
        }
        out += "\n## Transfer, CLL against LL\n\n| CLL | LL | jumpstart | asymptotic | area CLL | area LL | transfer ratio | transfer regret* | calibrated transfer ratio* |\n|---|---|---|---|---|---|---|---|---|\n";
        for t in &self.transfer {
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                t.cll.label(),
                t.ll.label(),
                num(t.jumpstart),
                num(t.asymptotic),
                num(t.area_cll),
                num(t.area_ll),
                num(t.transfer_ratio),
                num(t.transfer_regret),
                num(t.calibrated_transfer_ratio)
            );
        }
        out += "\n## Runs that forgot most\n\n";
        for c in &self.conditions {
            if c.forgot_most.is_empty() {
                continue;
            }
            out += &format!("### {}\n\n", c.condition.label());
            for w in &c.forgot_most {
                out += &format!("- run {} (seed {}): {} — `{}`\n", w.run, w.seed, w.why, w.command);
            }
            out += "\n";
        }
        out += "\n## Notes\n\n";
        for n in &self.notes {
            out += &format!("- {n}\n");
        }
        out
    }
}
