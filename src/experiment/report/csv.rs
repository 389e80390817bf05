//! The report as CSV, one row per number.

use super::tables::Report;

impl Report {
    /// One row per number: `section,condition,layer,subtask,statistic,value`.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("section,condition,layer,subtask,statistic,value\n");
        let mut row = |section: &str, condition: &str, layer: &str, subtask: &str, stat: &str, value: f64| {
            out += &format!("{section},{condition},{layer},{subtask},{stat},{value}\n");
        };
        for c in &self.conditions {
            let label = c.condition.label();
            for l in &c.layers {
                for (id, s) in &l.scores {
                    row("layer_end", &label, &l.layer.to_string(), id, "mean", s.mean);
                    row("layer_end", &label, &l.layer.to_string(), id, "sd", s.sd);
                }
            }
            row("final", &label, "", &c.final_subtask, "mean", c.final_scores.mean);
            row("final", &label, "", &c.final_subtask, "sd", c.final_scores.sd);
            row("final", &label, "", &c.final_subtask, "iqm", c.final_iqm);
            if let Some(f) = &c.forgetting {
                for (name, m) in f.curve.named() {
                    let name = name.to_lowercase().replace(' ', "_");
                    row("forgetting", &label, "", "", &format!("{name}_mean"), m.mean);
                    row("forgetting", &label, "", "", &format!("{name}_sd"), m.sd);
                }
            }
            row("pairs", &label, "", "", "reversions_mean", c.pairs.reversions.mean);
        }
        for t in &self.comparisons {
            let label = format!("{} vs {}", t.a.label(), t.b.label());
            row("test", &label, "", &t.measure, "mean_difference", t.mean_difference);
            if let Some(z) = t.z {
                row("test", &label, "", &t.measure, "z", z.statistic);
                row("test", &label, "", &t.measure, "z_p", z.p);
            }
            if let Some(w) = t.welch {
                row("test", &label, "", &t.measure, "welch_t", w.statistic);
                row("test", &label, "", &t.measure, "welch_p", w.p);
            }
            row("test", &label, "", &t.measure, "probability_of_improvement", t.probability_of_improvement);
        }
        out
    }
}
