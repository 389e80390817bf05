//! `cll check reference`: the original configs `EA_4UAV_LL`, `EA_4UAV_CLL`, `QL_4UAV_LL`,
//! `QL_4UAV_CLL` at 300 episodes a layer and 24 runs, against the layer-end means of
//! REFERENCE-SIM §13.3 and the forgetting metrics printed in §13.2 and §13.3.

use rayon::prelude::*;

use super::{Comparison, comparisons_to_text, two_sample_z};
use crate::builtin;
use crate::error::{Error, Result};
use crate::experiment::outcome::{Outcome, layer_curves};
use crate::lab::Lab;
use crate::metrics::{CurveMean, ForgettingSummary, MeanSd, forgetting_series};
use crate::rng::{Rng, run_seed};
use crate::scenario::{LearnerKind, MemoryKind, Overrides, Profile, Scenario};

/// The largest |z| a layer-end mean or an MFM Even may have under `compat-2014`.
pub const REFERENCE_BOUND: f64 = 3.5;

/// Per layer end, the (mean, population SD) of refuel, take-off and survey, survey.
type LayerEndTable = [[(f64, f64); 3]; 3];

/// One condition of the reduced-budget runs of REFERENCE-SIM §13 and what the reference printed
/// for it.
struct ReferenceCondition {
    name: &'static str,
    learner: LearnerKind,
    memory: MemoryKind,
    /// Layer ends at 24 runs (§13.3).
    layer_ends: LayerEndTable,
    /// AVG MFM Even at 24 runs (§13.3).
    mfm_even_24_runs: f64,
    /// AVG (STD) of every forgetting metric at 8 runs (§13.2).
    printed_8_runs: ForgettingSummary,
    /// The reference's refuel score after the take-off layer is 0 (§13.3, the Q-learning
    /// conditions): the check reports whether every run shows it.
    refuel_collapses: bool,
}

const fn mean_sd(mean: f64, sd: f64) -> MeanSd {
    MeanSd { mean, sd }
}

/// The metrics in `ForgettingSummary`'s field order, as (AVG, STD) pairs.
const fn printed(m: [(f64, f64); 5]) -> ForgettingSummary {
    ForgettingSummary {
        pd: mean_sd(m[0].0, m[0].1),
        dfm_even: mean_sd(m[1].0, m[1].1),
        mfm_even: mean_sd(m[2].0, m[2].1),
        dfm_50: mean_sd(m[3].0, m[3].1),
        mfm_50: mean_sd(m[4].0, m[4].1),
    }
}

const SECTION_13: [ReferenceCondition; 4] = [
    ReferenceCondition {
        name: "EA_4UAV_LL",
        learner: LearnerKind::Ea,
        memory: MemoryKind::Ll,
        layer_ends: [
            [(0.427, 0.122), (0.024, 0.035), (0.003, 0.006)],
            [(0.245, 0.140), (0.460, 0.088), (0.071, 0.014)],
            [(0.195, 0.170), (0.471, 0.162), (0.186, 0.150)],
        ],
        mfm_even_24_runs: -0.0461,
        printed_8_runs: printed([
            (1.98e-4, 1.97e-3),
            (2.76e-4, 1.77e-3),
            (-0.0507, 0.0287),
            (2.56e-4, 1.57e-3),
            (-0.0385, 0.0214),
        ]),
        refuel_collapses: false,
    },
    ReferenceCondition {
        name: "EA_4UAV_CLL",
        learner: LearnerKind::Ea,
        memory: MemoryKind::Cll,
        layer_ends: [
            [(0.440, 0.111), (0.028, 0.052), (0.005, 0.007)],
            [(0.305, 0.163), (0.493, 0.088), (0.074, 0.021)],
            [(0.305, 0.144), (0.484, 0.116), (0.236, 0.163)],
        ],
        mfm_even_24_runs: -0.0308,
        printed_8_runs: printed([
            (2.26e-4, 2.05e-3),
            (3.68e-4, 1.91e-3),
            (-0.0302, 0.0186),
            (3.33e-4, 1.69e-3),
            (-0.0228, 0.0139),
        ]),
        refuel_collapses: false,
    },
    ReferenceCondition {
        name: "QL_4UAV_LL",
        learner: LearnerKind::Q,
        memory: MemoryKind::Ll,
        layer_ends: [
            [(0.878, 0.091), (0.227, 0.117), (0.121, 0.145)],
            [(0.000, 0.000), (0.831, 0.022), (0.128, 0.006)],
            [(0.721, 0.102), (0.726, 0.028), (0.443, 0.205)],
        ],
        mfm_even_24_runs: -0.2114,
        printed_8_runs: printed([
            (5.19e-4, 0.0385),
            (6.32e-4, 0.0219),
            (-0.2152, 0.1149),
            (6.04e-4, 0.0233),
            (-0.2093, 0.0947),
        ]),
        refuel_collapses: true,
    },
    ReferenceCondition {
        name: "QL_4UAV_CLL",
        learner: LearnerKind::Q,
        memory: MemoryKind::Cll,
        layer_ends: [
            [(0.784, 0.133), (0.202, 0.126), (0.139, 0.170)],
            [(0.000, 0.000), (0.818, 0.022), (0.128, 0.004)],
            [(0.763, 0.108), (0.740, 0.023), (0.652, 0.226)],
        ],
        mfm_even_24_runs: -0.1764,
        printed_8_runs: printed([
            (7.00e-4, 0.0380),
            (6.60e-4, 0.0238),
            (-0.2064, 0.1196),
            (6.70e-4, 0.0238),
            (-0.1992, 0.1006),
        ]),
        refuel_collapses: true,
    },
];

/// Resamples of runs behind the standard error of a run-averaged metric.
const FORGETTING_RESAMPLES: usize = 200;

/// The forgetting metrics of one condition's run-averaged curve beside the reference's.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ForgettingComparison {
    pub condition: String,
    pub ours: ForgettingSummary,
    /// Bootstrap (over runs) standard error of our MFM Even mean.
    pub mfm_even_se: f64,
    /// The reference's AVG MFM Even at our number of runs, where it printed one (8 runs:
    /// §13.2, 24 runs: §13.3); MFM depends on the number of runs averaged, so no other count
    /// is compared.
    pub reference_mfm_even: Option<f64>,
    /// z of ours against it, taking the reference's standard error to be ours.
    pub z: Option<f64>,
    /// Everything the reference printed at 8 runs (§13.2), for orientation.
    pub(crate) printed_8_runs: ForgettingSummary,
}

fn compare_forgetting(reference: &ReferenceCondition, curves: &[Vec<Vec<f64>>], seed: u64) -> ForgettingComparison {
    let of = |runs: &mut dyn Iterator<Item = &Vec<Vec<f64>>>| {
        let mut mean = CurveMean::default();
        runs.for_each(|run| mean.add(run));
        ForgettingSummary::of(&forgetting_series(&mean.mean()))
    };
    let ours = of(&mut curves.iter());
    let mut rng = Rng::from_seed(seed);
    let resampled: Vec<f64> = (0..FORGETTING_RESAMPLES)
        .map(|_| of(&mut (0..curves.len()).map(|_| &curves[rng.index(curves.len())])).mfm_even.mean)
        .collect();
    let se = MeanSd::of(&resampled).sd;
    let reference_mfm_even = match curves.len() {
        8 => Some(reference.printed_8_runs.mfm_even.mean),
        24 => Some(reference.mfm_even_24_runs),
        _ => None,
    };
    // Two means with one standard error each: the SDs stand for SEs, so n = 1.
    let z = reference_mfm_even.map(|r| two_sample_z(mean_sd(ours.mfm_even.mean, se), 1.0, mean_sd(r, se), 1.0));
    ForgettingComparison {
        condition: reference.name.to_string(),
        ours,
        mfm_even_se: se,
        reference_mfm_even,
        z,
        printed_8_runs: reference.printed_8_runs,
    }
}

/// The outcome of the reference check.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ReferenceCheck {
    pub rows: Vec<Comparison>,
    /// The forgetting metrics of every condition's run-averaged curve.
    pub forgetting: Vec<ForgettingComparison>,
    /// Q-learning conditions whose refuel score after the take-off layer was 0 in every run.
    pub ql_refuel_zero_after_takeoff: Vec<(String, bool)>,
}

/// The scenario of one condition: the imported config if `configs` names a folder, else the
/// built-in `uav-paper` with the condition's learner and memory (the same world and schedule).
fn condition_scenario(name: &str, learner: LearnerKind, memory: MemoryKind, configs: Option<&str>) -> Result<Scenario> {
    match configs {
        Some(dir) => {
            let path = format!("{}/{name}.xml", dir.trim_end_matches('/'));
            let text = crate::fsio::read_text(std::path::Path::new(&path), crate::fsio::Kind::Xml)?;
            Ok(builtin::uav::import_xml(&text, &path)?.scenario)
        }
        None => Ok(builtin::load("uav-paper")?
            .into_inner()
            .with_overrides(&Overrides::default().learner(learner).memory(memory))),
    }
}

/// Runs the four reduced-budget conditions (`runs` runs each, in parallel) under `profile`.
pub fn check_reference(
    runs: u64,
    episodes: u64,
    profile: Profile,
    seed: u64,
    configs: Option<&str>,
) -> Result<ReferenceCheck> {
    if let Some(dir) = configs.filter(|d| !std::path::Path::new(d).is_dir()) {
        return Err(crate::error::InputError::one(
            dir,
            "--configs",
            "is not a folder; expected the folder of the original XML configs",
        )
        .into());
    }
    let mut rows = Vec::new();
    let mut zero_refuel = Vec::new();
    let mut forgetting = Vec::new();
    for condition in &SECTION_13 {
        let ReferenceCondition { name, learner, memory, layer_ends: table, refuel_collapses, .. } = *condition;
        let base = condition_scenario(name, learner, memory, configs)?;
        let overrides = Overrides::default().episodes(episodes).profile(profile);
        let scenario = builtin::validate(base.with_overrides(&overrides), name)?;
        let reports: Vec<_> = (0..runs)
            .into_par_iter()
            .map(|i| {
                let mut lab = Lab::new(scenario.clone().with_seed(run_seed(seed, i)))?;
                lab.run_to_end();
                Ok((Outcome::of(&lab), layer_curves(&lab)))
            })
            .collect::<Result<_>>()?;
        let (reports, curves): (Vec<_>, Vec<_>) = reports.into_iter().unzip();
        // Runs cut short (a layer that halts at a target) have no common run-averaged curve.
        if curves.iter().all(|c| c.iter().map(Vec::len).eq(curves[0].iter().map(Vec::len))) {
            forgetting.push(compare_forgetting(condition, &curves, run_seed(seed, runs)));
        }
        for (layer, reference) in table.iter().enumerate() {
            for (j, &(mean, sd)) in reference.iter().enumerate() {
                let id = ["refuel", "takeoff_survey", "survey"][j];
                let values: Vec<f64> =
                    reports.iter().filter_map(|r| r.layers.get(layer).and_then(|l| l.scores.get(id))).collect();
                let ours = MeanSd::of(&values);
                let reference = MeanSd { mean, sd };
                let z = two_sample_z(ours, values.len() as f64, reference, 24.0);
                rows.push(Comparison {
                    condition: name.to_string(),
                    row: format!("end L{layer}"),
                    subtask: id,
                    ours,
                    reference,
                    z,
                });
            }
        }
        if refuel_collapses {
            let all_zero = reports.iter().all(|r| r.layers.get(1).and_then(|l| l.scores.get("refuel")) == Some(0.0));
            zero_refuel.push((name.to_string(), all_zero));
        }
    }
    Ok(ReferenceCheck { rows, forgetting, ql_refuel_zero_after_takeoff: zero_refuel })
}

impl ReferenceCheck {
    /// The whole check as text: every cell, the forgetting metrics, the refuel collapse.
    pub(crate) fn to_text(&self, profile: Profile) -> String {
        let mut text = comparisons_to_text(&self.rows, REFERENCE_BOUND);
        text.push_str(&forgetting_to_text(&self.forgetting));
        for (name, zero) in &self.ql_refuel_zero_after_takeoff {
            text.push_str(&format!("{name}: refuel after the take-off layer is 0 in every run: {zero}\n"));
        }
        if profile != Profile::Compat2014 {
            text.push_str("(profile paper: a finding, not a check; the bar applies to compat-2014)\n");
        }
        text
    }

    /// The verdict: under `compat-2014` every layer-end mean and MFM Even within
    /// [`REFERENCE_BOUND`], and Q-learning's refuel 0 after the take-off layer; under `paper` a
    /// finding, always passed.
    pub(crate) fn verdict(&self, profile: Profile) -> Result<()> {
        if profile != Profile::Compat2014 {
            return Ok(());
        }
        let outside = self.rows.iter().filter(|r| r.z.abs() > REFERENCE_BOUND).count();
        let forgetting_outside =
            self.forgetting.iter().filter(|f| f.z.is_some_and(|z| z.abs() > REFERENCE_BOUND)).count();
        let refuel_ok = self.ql_refuel_zero_after_takeoff.iter().all(|(_, zero)| *zero);
        if outside > 0 || forgetting_outside > 0 || !refuel_ok {
            return Err(Error::CheckFailed(format!(
                "{outside} layer-end means and {forgetting_outside} MFM Even means outside |z| <= 3.5; \
                 Q-learning refuel zero after take-off: {refuel_ok}"
            )));
        }
        Ok(())
    }
}

/// The forgetting comparisons as text: ours beside the reference's 24-run MFM Even and its
/// 8-run printed metrics.
pub fn forgetting_to_text(rows: &[ForgettingComparison]) -> String {
    let mut out = format!(
        "forgetting metrics of the run-averaged curve, mean (SD) over episodes; MFM Even against the \
         reference's at the same number of runs (8 or 24)\n{:<14} {:<9} {:>22} {:>22} {:>10} {:>6}\n",
        "condition", "metric", "ours", "reference, 8 runs", "reference", "z"
    );
    for r in rows {
        for ((name, ours), (_, printed)) in r.ours.named().into_iter().zip(r.printed_8_runs.named()) {
            let (reference, z) = match (name, r.reference_mfm_even, r.z) {
                ("MFM Even", Some(reference), Some(z)) => (format!("{reference:.4}"), format!("{z:.2}")),
                _ => (String::new(), String::new()),
            };
            out.push_str(&format!(
                "{:<14} {name:<9} {:>10.3e} ({:.2e}) {:>10.3e} ({:.2e}) {reference:>10} {z:>6}\n",
                r.condition, ours.mean, ours.sd, printed.mean, printed.sd
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Our weights make DFM-50 = 3/4 DFM-Even + 1/4 PD for three layers; the reference's printed
    /// means (three significant digits) obey it, which other weights, or a weighted PD, would not.
    #[test]
    fn the_references_printed_dfm_50_follows_from_its_pd_and_dfm_even() {
        for ReferenceCondition { printed_8_runs: printed, .. } in SECTION_13 {
            let implied = 0.75 * printed.dfm_even.mean + 0.25 * printed.pd.mean;
            // Half a unit in the third digit of each printed number (all are of order 1e-4).
            let rounding = (0.75 + 0.25 + 1.0) * 0.005e-4;
            assert!((implied - printed.dfm_50.mean).abs() <= rounding, "{printed:?}: implied {implied:e}");
        }
        let blended = forgetting_series(&[vec![0.1, 0.5, 0.2], vec![0.0, 0.3, 0.9], vec![0.2, 0.1, 0.4]]);
        for g in 0..3 {
            let implied = 0.75 * blended.dfm_even[g] + 0.25 * blended.pd[g];
            assert!((implied - blended.dfm_50[g]).abs() < 1e-15);
        }
    }
}
