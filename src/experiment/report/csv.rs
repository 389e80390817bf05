//! The report as CSV, one row per number: `section,condition,layer,subtask,statistic,value,method`.
//! `method` names the test, interval or design a number comes from (empty for plain
//! descriptions). Statistics are named as in the JSON: `runs_mean`/`runs_sd` over runs,
//! `curve_mean`/`curve_sd_over_episodes` of the run-averaged curve. An interval the report does
//! not give is a row `<field>_none`, value NaN, with the reason as its method.

use super::document::Report;
use super::tables::{Design, Interval, NoInterval, Summary};

/// A field as CSV: quoted when it holds a comma, a quote or a line break, text kept exact.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}

#[derive(Default)]
struct Rows(String);

impl Rows {
    fn row(&mut self, place: [&str; 4], statistic: &str, value: f64, method: &str) {
        let [section, condition, layer, subtask] = place.map(field);
        self.0 += &format!("{section},{condition},{layer},{subtask},{},{value},{}\n", field(statistic), field(method));
    }

    fn summary(&mut self, place: [&str; 4], prefix: &str, s: &Summary) {
        self.row(place, &format!("{prefix}n"), s.n as f64, "");
        self.row(place, &format!("{prefix}runs_mean"), s.mean, "");
        self.row(place, &format!("{prefix}runs_sd"), s.sd, "");
    }

    /// Each absent interval: `<field>_none`, no value, and why in the method column.
    fn absent(&mut self, place: [&str; 4], why: &NoInterval) {
        for (field, reason) in why {
            self.row(place, &format!("{field}_none"), f64::NAN, reason);
        }
    }

    fn interval(&mut self, place: [&str; 4], name: &str, i: &Option<Interval>) {
        if let Some(i) = i {
            self.row(place, &format!("{name}_95_low"), i.low, i.method);
            self.row(place, &format!("{name}_95_high"), i.high, i.method);
        }
    }
}

impl Report {
    pub fn to_csv(&self) -> String {
        let mut out = Rows(String::from("section,condition,layer,subtask,statistic,value,method\n"));
        for c in &self.conditions {
            let label = c.condition.label();
            for l in &c.layers {
                let layer = l.layer.to_string();
                for id in c.score_ids() {
                    if let Some(s) = l.scores.get(&id) {
                        out.summary(["layer_end", &label, &layer, &id], "", s);
                    }
                }
            }
            let place = ["final", label.as_str(), "", c.final_subtask.as_str()];
            out.summary(place, "", &c.final_scores);
            out.row(place, "iqm", c.final_iqm, "");
            out.interval(place, "iqm", &c.final_iqm_95);
            out.absent(place, &c.no_interval_because);
            if let Some(f) = &c.forgetting {
                let place = ["forgetting", label.as_str(), "", ""];
                for (name, m) in f.curve.named() {
                    let name = name.to_lowercase().replace(' ', "_");
                    out.row(place, &format!("{name}_curve_mean"), m.mean, "");
                    out.row(place, &format!("{name}_curve_sd_over_episodes"), m.sd, "");
                }
                out.summary(place, "mfm_even_per_run_", &f.mfm_even_per_run);
            }
            let place = ["pairs", label.as_str(), "", ""];
            for (step, s) in &c.pairs.changes {
                out.summary(place, &format!("changes_{step}_"), s);
            }
            out.summary(place, "reversions_", &c.pairs.reversions);
            if let Some(s) = &c.pairs.repaired {
                out.summary(place, "repaired_", s);
            }
            if let Some(s) = &c.pairs.permanently_damaged {
                out.summary(place, "permanently_damaged_", s);
            }
            out.summary(place, "ltm_entries_", &c.pairs.ltm_entries);
            out.summary(place, "ltm_draws_", &c.pairs.ltm_draws);
            let place = ["continual", label.as_str(), "", ""];
            let k = &c.continual;
            out.summary(place, "average_accuracy_", &k.average_accuracy);
            for (name, s) in [("bwt_", &k.bwt), ("fwt_", &k.fwt), ("average_forgetting_", &k.average_forgetting)] {
                if let Some(s) = s {
                    out.summary(place, name, s);
                }
            }
            for f in &k.forgetting {
                out.summary(
                    ["continual", label.as_str(), &f.layer.to_string(), &f.subtask],
                    "forgetting_",
                    &f.forgetting,
                );
            }
        }
        for t in &self.comparisons {
            let label = format!("{} vs {}", t.a.label(), t.b.label());
            let place = ["test", label.as_str(), "", t.measure.as_str()];
            let design = t.design_words.as_str();
            out.row(place, "paired", f64::from(u8::from(t.design == Design::PairedOnRunSeed)), design);
            out.row(place, "n_a", t.n_a as f64, design);
            out.row(place, "n_b", t.n_b as f64, design);
            out.row(place, "n_pairs", t.n_pairs as f64, design);
            out.row(place, "holm_family_size", t.holm_family_size as f64, &t.holm_family);
            for e in &t.effect_sizes {
                if let Some(v) = e.value {
                    out.row(place, e.name, v, "");
                }
                out.interval(place, e.name, &e.interval_95);
            }
            out.row(place, "mean_difference", t.mean_difference, "");
            out.interval(place, "mean_difference", &t.mean_difference_95);
            let over = format!("over {}", t.probability_of_improvement_over);
            out.row(place, "probability_of_improvement", t.probability_of_improvement, &over);
            out.interval(place, "probability_of_improvement", &t.probability_of_improvement_95);
            out.absent(place, &t.no_interval_because);
            if let Some(r) = t.pair_correlation {
                out.row(place, "pair_correlation", r, "Pearson r");
            }
            for test in &t.tests {
                out.row(place, "statistic", test.statistic, test.test);
                if let Some(df) = test.df {
                    out.row(place, "df", df, test.test);
                }
                out.row(place, "p", test.p, test.test);
                if let Some(holm) = test.p_holm {
                    out.row(place, "p_holm", holm, test.test);
                }
                out.row(place, "headline", f64::from(u8::from(test.headline)), test.test);
            }
        }
        let m = &self.multiplicity;
        out.row(["multiplicity", "", "", ""], "comparisons", m.comparisons as f64, m.adjustment);
        out.row(["multiplicity", "", "", ""], "tests", m.tests as f64, m.adjustment);
        for t in &self.transfer {
            let label = format!("{} vs {}", t.cll.label(), t.ll.label());
            let place = ["transfer", label.as_str(), "", ""];
            for (name, value) in t.named() {
                out.row(place, name, value, "run-averaged curves");
            }
            out.row(place, "paired", f64::from(u8::from(t.design == Design::PairedOnRunSeed)), &t.design_words);
            out.row(place, "n_cll", t.n_cll as f64, "");
            out.row(place, "n_ll", t.n_ll as f64, "");
            out.row(place, "n_pairs", t.n_pairs as f64, &t.design_words);
            out.row(place, "episodes", t.episodes as f64, "");
            for (name, i) in [
                ("jumpstart", &t.jumpstart_95),
                ("asymptotic", &t.asymptotic_95),
                ("transfer_ratio", &t.transfer_ratio_95),
                ("calibrated_transfer_ratio", &t.calibrated_transfer_ratio_95),
            ] {
                out.interval(place, name, i);
            }
            out.absent(place, &t.no_interval_because);
        }
        if let Some(sweep) = &self.sweep {
            for r in &sweep.rows {
                let label = r.condition.label();
                let place = ["sweep", label.as_str(), "", r.final_subtask.as_str()];
                out.summary(place, "final_", &r.final_scores);
                out.interval(place, "final_mean", &r.final_mean_95);
                out.summary(place, "mfm_even_per_run_", &r.mfm_even_per_run);
                out.interval(place, "mfm_even_per_run_mean", &r.mfm_even_mean_95);
                for (name, a) in
                    [("final", &r.final_against_reference), ("mfm_even_per_run", &r.mfm_even_against_reference)]
                {
                    let Some(a) = a else { continue };
                    let design = a.design.words();
                    out.row(place, &format!("{name}_against_ll_mean_difference"), a.mean_difference, design);
                    out.interval(place, &format!("{name}_against_ll_mean_difference"), &a.mean_difference_95);
                    if let (Some(test), Some(p), Some(holm)) = (a.test, a.p, a.p_holm) {
                        out.row(place, &format!("{name}_against_ll_p"), p, test);
                        out.row(place, &format!("{name}_against_ll_p_holm"), holm, test);
                    }
                }
            }
        }
        out.0
    }
}
