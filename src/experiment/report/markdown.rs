//! The report as Markdown tables. Every name from a batch file goes through `text::clean`, since
//! Markdown is read on a terminal; the CSV and JSON keep names exact.

use super::compare::{Comparison, NamedTest, WELCH_T, WILCOXON};
use super::document::Report;
use super::sweep::{AgainstReference, SweepSection};
use super::tables::{ConditionReport, ContinualRow, Design, Interval, Summary};
use crate::text::clean;

fn num(x: f64) -> String {
    if x.is_nan() { "–".into() } else { format!("{x:.4}") }
}

/// A p-value: small ones in scientific notation.
fn p(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else if x < 1e-3 {
        format!("{x:.2e}")
    } else {
        format!("{x:.4}")
    }
}

/// `runs_mean (runs_sd)` of `s`, saying when fewer runs than `runs` gave it; one run has no SD.
fn over_runs(s: &Summary, runs: usize, digits: usize) -> String {
    let sd = if s.n < 2 { "–".into() } else { format!("{:.digits$}", s.sd) };
    let text = if s.n == 0 { "–".into() } else { format!("{:.digits$} ({sd})", s.mean) };
    if s.n < runs { format!("{text} (n = {})", s.n) } else { text }
}

fn interval(i: &Option<Interval>) -> String {
    i.as_ref().map_or("–".into(), |i| format!("[{}, {}]", num(i.low), num(i.high)))
}

fn test_text(t: Option<&NamedTest>) -> String {
    match t {
        Some(t) => {
            let df = t.df.map_or(String::new(), |df| format!(", df {df:.1}"));
            format!("{} {:.3}{df}, p {}, Holm p {}", t.test, t.statistic, p(t.p), p(t.p_holm))
        }
        None => "–".into(),
    }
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
            "## Final task\n\n| condition | subtask | runs_mean (runs_sd) | IQM | IQM 95 % |\n|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            out += &format!(
                "| {} | {} | {} | {} | {} |\n",
                label(c),
                clean(&c.final_subtask),
                over_runs(&c.final_scores, c.runs, 4),
                num(c.final_iqm),
                interval(&c.final_iqm_95)
            );
        }
        out
    }

    fn test_table(&self) -> String {
        let mut out = String::from(
            "\n## Tests\n\n| measure | a | b | design | n | mean a − b [95 %] | headline test | Wilcoxon signed-rank | Welch t, ignoring pairs | P(a > b) [95 %] | z-test as the paper computes it |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for t in &self.comparisons {
            out += &comparison_row(t);
        }
        let m = &self.multiplicity;
        out += &format!(
            "\n{} comparisons, {} tests made; Holm p: {}. The headline test is the paired t-test when the runs are paired on run seed, Welch's t-test otherwise.\n",
            m.comparisons, m.tests, m.adjustment
        );
        out
    }

    fn forgetting_table(&self) -> String {
        let mut out = String::from(
            "\n## Forgetting metrics\n\nPD, DFM and MFM of the run-averaged curve: curve_mean (curve_sd_over_episodes), a spread over episodes, not over runs. MFM-Even per run: each run's own mean MFM-Even, runs_mean (runs_sd) over runs.\n\n| condition | PD | DFM-Even | MFM-Even | DFM-50 | MFM-50 | MFM-Even per run |\n|---|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            if let Some(f) = &c.forgetting {
                out += &format!("| {} |", label(c));
                for (_, m) in f.curve.named() {
                    out += &format!(" {} ({}) |", num(m.mean), num(m.sd));
                }
                out += &format!(" {} |\n", over_runs(&f.mfm_even_per_run, c.runs, 4));
            }
        }
        out
    }

    fn continual_table(&self) -> String {
        let mut out = String::from(
            "\n## Continual-learning metrics\n\nFrom each run's layer-end scores as fractions of each subtask's best (docs/continual.md): average accuracy (ACC), backward and forward transfer (BWT, FWT; Lopez-Paz & Ranzato 2017), forgetting (Chaudhry et al. 2018) on average and per layer but the last; runs_mean (runs_sd) over runs.\n\n| condition | ACC | BWT | FWT | forgetting | forgetting per layer |\n|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            let k = &c.continual;
            let per_layer: Vec<String> = k
                .forgetting
                .iter()
                .map(|f| format!("L{} {} {}", f.layer, clean(&f.subtask), over_runs(&f.forgetting, c.runs, 4)))
                .collect();
            let [acc, bwt, fwt, forgetting] = continual_cells(k, c.runs);
            out += &format!("| {} | {acc} | {bwt} | {fwt} | {forgetting} | {} |\n", label(c), per_layer.join("; "));
        }
        out
    }

    fn pairs_table(&self) -> String {
        let mut out = String::from(
            "\n## Pairs\n\nCounts per run, summed over the agents' policies; each cell is runs_mean (runs_sd) over runs.\n\n| condition | changes between layer ends | reversions | repaired | permanently damaged | LTM entries | LTM draws |\n|---|---|---|---|---|---|---|\n",
        );
        for c in &self.conditions {
            let count = |s: &Summary| over_runs(s, c.runs, 1);
            let changes: Vec<String> = c.pairs.changes.iter().map(|(k, v)| format!("{k} {}", count(v))).collect();
            let opt = |s: &Option<Summary>| s.as_ref().map_or("–".into(), count);
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                label(c),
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
            "\n## Transfer, CLL against LL\n\nEach value with its 95 % bootstrap interval over runs, the runs resampled by the design.\n\n| CLL | LL | design | jumpstart | asymptotic | area CLL | area LL | transfer ratio | transfer regret* | calibrated transfer ratio* |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for t in &self.transfer {
            let with = |value: f64, i: &Option<Interval>| format!("{} {}", num(value), interval(i));
            out += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                clean(&t.cll.label()),
                clean(&t.ll.label()),
                t.design.words(),
                with(t.jumpstart, &t.jumpstart_95),
                with(t.asymptotic, &t.asymptotic_95),
                num(t.area_cll),
                num(t.area_ll),
                with(t.transfer_ratio, &t.transfer_ratio_95),
                num(t.transfer_regret),
                with(t.calibrated_transfer_ratio, &t.calibrated_transfer_ratio_95)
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

/// `Δ [95 %] design` and `test p (Holm p)` of a comparison with the LL reference.
fn against_cells(a: &Option<AgainstReference>) -> (String, String) {
    match a {
        Some(a) => {
            let design = if a.design == Design::PairedOnRunSeed { "paired" } else { "unpaired" };
            let test = match (a.test, a.p, a.p_holm) {
                (Some(test), Some(x), Some(holm)) => format!("{test} p {} (Holm {})", p(x), p(holm)),
                _ => "– (every difference the same)".into(),
            };
            (format!("{:+.4} {} {design}", a.mean_difference, interval(&a.mean_difference_95)), test)
        }
        None => ("–".into(), "–".into()),
    }
}

/// The sweep's table: one row per condition, labelled by the settings that vary.
fn sweep_table(sweep: &SweepSection) -> String {
    let subtasks: Vec<&str> = sweep
        .rows
        .iter()
        .find(|r| !r.at_end.is_empty())
        .map_or(Vec::new(), |r| r.at_end.iter().map(|(s, _)| s.as_str()).collect());
    let axes: Vec<String> = sweep.axes.iter().map(|a| clean(&a.path)).collect();
    let mut out = format!(
        "\n## Sweep\n\nOne row per condition, in the order of the settings that vary ({}). Final task: the final layer's subtask at the end of each run; MFM-Even: each run's own mean MFM-Even; both runs_mean (runs_sd) over runs, with the 95 % bootstrap interval of the mean. Against LL: this condition minus its LL reference (same scenario, learner, profile and other settings) with the 95 % bootstrap interval of the difference, paired on run seed when the seeds are shared, and the headline test with its Holm p (the Tests section). Subtasks at the end, ACC, BWT, FWT, forgetting (docs/continual.md) and LTM draws: runs_mean over runs.\n\n| settings | condition | runs | final task | 95 % | against LL | test | MFM-Even per run | 95 % | against LL | test |",
        axes.join(", ")
    );
    for s in &subtasks {
        out += &format!(" {} at end |", clean(s));
    }
    out += " ACC | BWT | FWT | forgetting | LTM draws |\n|---|---|---:|---|---|---|---|---|---|---|---|";
    out += &"---:|".repeat(subtasks.len() + 5);
    out += "\n";
    for r in &sweep.rows {
        let settings = if r.settings.is_empty() { "(none)".to_string() } else { clean(&r.settings.join(" ")) };
        let (final_delta, final_test) = against_cells(&r.final_against_reference);
        let (mfm_delta, mfm_test) = against_cells(&r.mfm_even_against_reference);
        out += &format!(
            "| {settings} | {} | {} | {} {} | {} | {final_delta} | {final_test} | {} | {} | {mfm_delta} | {mfm_test} |",
            clean(&r.condition.name()),
            r.runs,
            clean(&r.final_subtask),
            over_runs(&r.final_scores, r.runs, 4),
            interval(&r.final_mean_95),
            over_runs(&r.mfm_even_per_run, r.runs, 5),
            interval(&r.mfm_even_mean_95),
        );
        for s in &subtasks {
            let cell = r.at_end.iter().find(|(id, _)| id == s).map_or("–".into(), |(_, v)| num(v.mean));
            out += &format!(" {cell} |");
        }
        let mean = |s: &Option<Summary>| s.as_ref().map_or("–".into(), |s| num(s.mean));
        let k = &r.continual;
        out += &format!(
            " {} | {} | {} | {} | {:.1} |\n",
            num(k.average_accuracy.mean),
            mean(&k.bwt),
            mean(&k.fwt),
            mean(&k.average_forgetting),
            r.ltm_draws.mean
        );
    }
    out
}

fn comparison_row(t: &Comparison) -> String {
    let n = if t.n_a == t.n_b { t.n_a.to_string() } else { format!("{} / {}", t.n_a, t.n_b) };
    let z = t.test(super::compare::PAPER_Z).map_or("–".into(), |z| format!("{:.3} (p {})", z.statistic, p(z.p)));
    format!(
        "| {} | {} | {} | {} | {} | {} {} | {} | {} | {} | {:.3} {} over {} | {} |\n",
        clean(&t.measure),
        clean(&t.a.label()),
        clean(&t.b.label()),
        t.design.words(),
        n,
        num(t.mean_difference),
        interval(&t.mean_difference_95),
        test_text(t.headline()),
        t.test(WILCOXON).map_or("–".into(), |w| test_text(Some(w))),
        if t.design == Design::PairedOnRunSeed { test_text(t.test(WELCH_T)) } else { "(headline)".into() },
        t.probability_of_improvement,
        interval(&t.probability_of_improvement_95),
        t.probability_of_improvement_over,
        z
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    // The first note: a cell from fewer runs than its heading gives its n; one run has no SD.
    #[test]
    fn cells_from_fewer_runs_say_so_and_one_run_has_no_sd() {
        let s = |n, mean, sd| Summary { n, mean, sd };
        assert_eq!(over_runs(&s(30, 0.5, 0.1), 30, 4), "0.5000 (0.1000)");
        assert_eq!(over_runs(&s(12, 0.5, 0.1), 30, 4), "0.5000 (0.1000) (n = 12)");
        assert_eq!(over_runs(&s(1, 0.5, 0.0), 30, 4), "0.5000 (–) (n = 1)");
        assert_eq!(over_runs(&s(1, 0.5, 0.0), 1, 4), "0.5000 (–)");
        assert_eq!(over_runs(&s(0, 0.0, 0.0), 30, 4), "– (n = 0)");
        assert_eq!(over_runs(&s(30, 40876.5, 301.25), 30, 1), "40876.5 (301.2)");
    }

    #[test]
    fn p_values_small_ones_in_scientific_notation() {
        assert_eq!(p(0.0470), "0.0470");
        assert_eq!(p(3.58e-14), "3.58e-14");
        assert_eq!(p(f64::NAN), "–");
    }
}
