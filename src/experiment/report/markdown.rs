//! The report as Markdown tables. Every name from a batch file goes through `text::clean`, since
//! Markdown is read on a terminal; the CSV and JSON keep names exact.

use super::cells::{df_text, interval_or, num, over_runs, p, significant};
use super::compare::{Comparison, EffectSize, NamedTest, WELCH_T, WILCOXON};
use super::document::Report;
use super::sweep_markdown::sweep_table;
use super::tables::{ConditionReport, ContinualRow, Design, Interval, Summary};
use crate::text::clean;

fn test_text(t: Option<&NamedTest>) -> String {
    match t {
        Some(t) => {
            let df = t.df.map_or(String::new(), |df| format!(", df {}", df_text(df)));
            let holm = t.p_holm.map_or(String::new(), |h| format!(", Holm p {}", p(h)));
            format!("{} {:.3}{df}, p {}{holm}", t.test, t.statistic, p(t.p))
        }
        None => "–".into(),
    }
}

fn effect_text(e: &EffectSize) -> String {
    let value = e.value.map_or("–".into(), |v| format!("{v:.3}"));
    let bounds = match (&e.interval_95, &e.no_interval_because) {
        (Some(i), _) => format!(" [{:.3}, {:.3}]", i.low, i.high),
        (None, Some(why)) => format!(" ({})", clean(why)),
        (None, None) => String::new(),
    };
    format!("{} {value}{bounds}", e.name)
}

fn label(c: &ConditionReport) -> String {
    clean(&c.condition.label())
}

impl Report {
    /// Markdown tables.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from("# Report\n\n");
        out += &self.layer_tables();
        out += &self.final_table();
        out += &self.test_table();
        out += &self.forgetting_table();
        out += &self.continual_table();
        out += &self.pairs_table();
        out += &self.transfer_table();
        if let Some(sweep) = &self.sweep {
            out += &sweep_table(sweep);
        }
        out += "\n## Runs that forgot most\n\n";
        for c in self.conditions.iter().filter(|c| !c.forgot_most.is_empty()) {
            out += &format!("### {}\n\n", label(c));
            for w in &c.forgot_most {
                out += &format!("- run {} (seed {}): {} — `{}`\n", w.run, w.seed, clean(&w.why), clean(&w.command));
            }
            out += "\n";
        }
        out += "\n## Notes\n\n";
        for n in &self.notes {
            out += &format!("- {n}\n");
        }
        out
    }

    fn layer_tables(&self) -> String {
        let mut out = String::from("## Layer-end scores, runs_mean (runs_sd) over runs\n\n");
        for c in &self.conditions {
            let ids = c.score_ids();
            out += &format!("### {} ({} runs)\n\n| layer end |", label(c), c.runs);
            for id in &ids {
                out += &format!(" {} |", clean(id));
            }
            out += &format!("\n|---|{}\n", "---|".repeat(ids.len()));
            for l in &c.layers {
                out += &format!("| {} {} |", l.layer, clean(&l.name));
                for id in &ids {
                    out += &format!(" {} |", l.scores.get(id).map_or("–".into(), |s| over_runs(s, c.runs, 4)));
                }
                out += "\n";
            }
            out += "\n";
        }
        out
    }

    fn final_table(&self) -> String {
        let mut out = String::from(
            "## Final task\n\n| condition | n | subtask | runs_mean (runs_sd) | IQM | IQM 95 % |\n|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            out += &format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                label(c),
                c.final_scores.n,
                clean(&c.final_subtask),
                over_runs(&c.final_scores, c.runs, 4),
                num(c.final_iqm),
                interval_or(&c.final_iqm_95, &c.no_interval_because, "final_iqm_95")
            );
        }
        out
    }

    fn test_table(&self) -> String {
        let mut out = String::from(
            "\n## Tests\n\n| measure | a | b | design | n | mean a − b [95 %] | effect sizes [95 %] | headline test (Holm family) | Wilcoxon signed-rank, unadjusted | Welch t, ignoring pairs, unadjusted | P(a > b) [95 %], estimand | z-test as the paper computes it, unadjusted |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for t in &self.comparisons {
            out += &comparison_row(t);
        }
        let m = &self.multiplicity;
        let families: Vec<String> = m
            .families
            .iter()
            .map(|f| {
                let mut words = format!("{}: m = {}", clean(&f.name), f.hypotheses);
                if f.identical_dropped > 0 {
                    words += &format!(", {} identical comparison(s) counted once", f.identical_dropped);
                }
                if f.without_test > 0 {
                    words += &format!(", {} without a test", f.without_test);
                }
                words
            })
            .collect();
        out += &format!(
            "\n{} comparisons, {} tests made; Holm p: {}. Families: {}. The headline test is the paired t-test when the runs are paired on run seed, Welch's t-test otherwise. P(a > b): per seed pair, P(a_i > b_i) + ½ P(a_i = b_i) over the pairs of one seed; over all run pairs, rliable's P(a > b) + ½ P(a = b) over all n_a × n_b pairs of runs.\n",
            m.comparisons,
            m.tests,
            m.adjustment,
            if families.is_empty() { "none".to_string() } else { families.join("; ") }
        );
        out
    }

    fn forgetting_table(&self) -> String {
        let mut out = String::from(
            "\n## Forgetting metrics\n\nPD, DFM and MFM of the run-averaged curve: curve_mean (curve_sd_over_episodes), a spread over episodes, not over runs. MFM-Even per run: each run's own mean MFM-Even over its episodes (from its record's exact scores), runs_mean (runs_sd) over runs.\n\n| condition | n | PD | DFM-Even | MFM-Even | DFM-50 | MFM-50 | MFM-Even per run |\n|---|---|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            out += &format!("| {} | {} |", label(c), c.runs);
            match (&c.forgetting, &c.no_forgetting_curve_because) {
                (Some(f), _) => {
                    for (_, m) in f.curve.named() {
                        out += &format!(" {} ({}) |", significant(m.mean), significant(m.sd));
                    }
                }
                (None, why) => {
                    out +=
                        &format!(" – ({}) | – | – | – | – |", clean(why.as_deref().unwrap_or("no run-averaged curve")));
                }
            }
            out += &format!(" {} |\n", over_runs(&c.mfm_even_per_run, c.runs, 4));
        }
        out
    }

    fn continual_table(&self) -> String {
        let mut out = String::from(
            "\n## Continual-learning metrics\n\nFrom each run's layer-end scores as fractions of each subtask's best (docs/continual.md): average accuracy (ACC), backward and forward transfer (BWT, FWT; Lopez-Paz & Ranzato 2017), forgetting (Chaudhry et al. 2018) on average and per layer but the last; runs_mean (runs_sd) over runs.\n\n| condition | n | ACC | BWT | FWT | forgetting | forgetting per layer |\n|---|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            let k = &c.continual;
            let per_layer: Vec<String> = k
                .forgetting
                .iter()
                .map(|f| format!("L{} {} {}", f.layer, clean(&f.subtask), over_runs(&f.forgetting, c.runs, 4)))
                .collect();
            let [acc, bwt, fwt, forgetting] = continual_cells(k, c.runs);
            out += &format!(
                "| {} | {} | {acc} | {bwt} | {fwt} | {forgetting} | {} |\n",
                label(c),
                c.runs,
                per_layer.join("; ")
            );
        }
        out
    }

    fn pairs_table(&self) -> String {
        let mut out = String::from(
            "\n## Pairs\n\nCounts per run, summed over the agents' policies; each cell is runs_mean (runs_sd) over runs.\n\n| condition | n | changes between layer ends | reversions | repaired | permanently damaged | LTM entries | LTM draws |\n|---|---|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            let count = |s: &Summary| over_runs(s, c.runs, 1);
            let changes: Vec<String> = c.pairs.changes.iter().map(|(k, v)| format!("{k} {}", count(v))).collect();
            let opt = |s: &Option<Summary>| s.as_ref().map_or("–".into(), count);
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                label(c),
                c.runs,
                changes.join("; "),
                count(&c.pairs.reversions),
                opt(&c.pairs.repaired),
                opt(&c.pairs.permanently_damaged),
                count(&c.pairs.ltm_entries),
                count(&c.pairs.ltm_draws)
            );
        }
        out
    }

    fn transfer_table(&self) -> String {
        let mut out = String::from(
            "\n## Transfer, CLL against LL\n\nEach value with its 95 % bootstrap interval over runs, the runs resampled by the design. Each run's final layer from its own start, every run; over the longest final layer compared (episodes), a final layer that halted before holding its last score (halted).\n\n| CLL | LL | design | n | episodes (halted) | jumpstart | asymptotic | area CLL | area LL | transfer ratio | transfer regret* | calibrated transfer ratio* |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for t in &self.transfer {
            let why = &t.no_interval_because;
            let with =
                |value: f64, i: &Option<Interval>, field| format!("{} {}", num(value), interval_or(i, why, field));
            let n = if t.n_pairs > 0 { format!("{} pairs", t.n_pairs) } else { format!("{} / {}", t.n_cll, t.n_ll) };
            out += &format!(
                "| {} | {} | {} | {n} | {} ({}) | {} | {} | {} | {} | {} | {} | {} |\n",
                clean(&t.cll.label()),
                clean(&t.ll.label()),
                t.design_words,
                t.episodes,
                t.halted_runs,
                with(t.jumpstart, &t.jumpstart_95, "jumpstart_95"),
                with(t.asymptotic, &t.asymptotic_95, "asymptotic_95"),
                num(t.area_cll),
                num(t.area_ll),
                with(t.transfer_ratio, &t.transfer_ratio_95, "transfer_ratio_95"),
                num(t.transfer_regret),
                with(t.calibrated_transfer_ratio, &t.calibrated_transfer_ratio_95, "calibrated_transfer_ratio_95")
            );
        }
        out
    }
}

/// ACC, BWT, FWT and average forgetting as table cells.
fn continual_cells(k: &ContinualRow, runs: usize) -> [String; 4] {
    let opt = |s: &Option<Summary>| s.as_ref().map_or("–".into(), |s| over_runs(s, runs, 4));
    [over_runs(&k.average_accuracy, runs, 4), opt(&k.bwt), opt(&k.fwt), opt(&k.average_forgetting)]
}

fn comparison_row(t: &Comparison) -> String {
    let n = if t.design == Design::PairedOnRunSeed {
        if t.n_pairs == t.n_a && t.n_pairs == t.n_b {
            t.n_pairs.to_string()
        } else {
            format!("{} pairs of {} / {}", t.n_pairs, t.n_a, t.n_b)
        }
    } else if t.n_a == t.n_b {
        t.n_a.to_string()
    } else {
        format!("{} / {}", t.n_a, t.n_b)
    };
    let z = t.test(super::compare::PAPER_Z).map_or("–".into(), |z| format!("{:.3} (p {})", z.statistic, p(z.p)));
    let why = &t.no_interval_because;
    let headline = match (t.headline(), &t.no_test_because) {
        (None, Some(why)) => format!("– ({})", clean(why)),
        (h, _) => test_text(h),
    };
    let mut family = format!("{}, m = {}", clean(&t.holm_family), t.holm_family_size);
    if let Some(first) = &t.identical_to {
        family += &format!("; identical to {}, counted once", clean(first));
    }
    let estimand = if t.design == Design::PairedOnRunSeed {
        format!("per seed pair ({})", t.n_pairs)
    } else {
        format!("over all {} × {} run pairs", t.n_a, t.n_b)
    };
    let effects: Vec<String> = t.effect_sizes.iter().map(effect_text).collect();
    format!(
        "| {} | {} | {} | {} | {} | {} {} | {} | {headline} ({family}) | {} | {} | {:.3} {} {estimand} | {} |\n",
        clean(&t.measure),
        clean(&t.a.label()),
        clean(&t.b.label()),
        clean(&t.design_words),
        n,
        num(t.mean_difference),
        interval_or(&t.mean_difference_95, why, "mean_difference_95"),
        effects.join("; "),
        t.test(WILCOXON).map_or("–".into(), |w| test_text(Some(w))),
        if t.design == Design::PairedOnRunSeed { test_text(t.test(WELCH_T)) } else { "(headline)".into() },
        t.probability_of_improvement,
        interval_or(&t.probability_of_improvement_95, why, "probability_of_improvement_95"),
        z
    )
}
