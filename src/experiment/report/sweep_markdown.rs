//! The sweep table of the report's Markdown: one row per condition, labelled by the settings
//! that vary, each CLL point against its LL reference.

use super::cells::{interval, interval_or, num, over_runs, p};
use super::sweep::{AgainstReference, SweepSection};
use super::tables::{Design, Summary};
use crate::text::clean;

/// `Δ [95 %] design` and `test p (Holm p)` of a comparison with the LL reference.
fn against_cells(a: &Option<AgainstReference>) -> (String, String) {
    match a {
        Some(a) => {
            let design = if a.design == Design::PairedOnRunSeed { "paired" } else { "unpaired" };
            let test = match (a.test, a.p, a.p_holm) {
                (Some(test), Some(x), Some(holm)) => format!("{test} p {} (Holm {})", p(x), p(holm)),
                _ => format!("– ({})", clean(a.no_test_because.as_deref().unwrap_or("no test"))),
            };
            let bounds = match (&a.mean_difference_95, &a.no_interval_because) {
                (None, Some(why)) => format!("(no interval: {})", clean(why)),
                (i, _) => interval(i),
            };
            (format!("{:+.4} {bounds} {design}", a.mean_difference), test)
        }
        None => ("–".into(), "–".into()),
    }
}

/// The sweep's table: one row per condition, labelled by the settings that vary.
pub(super) fn sweep_table(sweep: &SweepSection) -> String {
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
            interval_or(&r.final_mean_95, &r.no_interval_because, "final_mean_95"),
            over_runs(&r.mfm_even_per_run, r.runs, 5),
            interval_or(&r.mfm_even_mean_95, &r.no_interval_because, "mfm_even_mean_95"),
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
