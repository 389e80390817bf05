//! The Holm families of a report's comparisons. A family is a question, not the files passed:
//! the comparisons of one scenario and learner (CLL against LL, LL against its monolithic
//! baseline, on the measures compared), so that adding another scenario's files leaves a
//! comparison's adjusted p as it was. Within a family, comparisons of the same values (the EA's
//! `paper` and `compat-2014` conditions are one learner, the same records) are one hypothesis,
//! counted once. Only each comparison's headline test is adjusted; the others are unadjusted
//! sensitivity checks.

use std::collections::BTreeMap;

use serde::Serialize;

use super::compare::Comparison;
use crate::metrics::stats;
use crate::named::Named;

/// One Holm family.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Family {
    pub(crate) name: String,
    /// Distinct hypotheses with a headline test: Holm's m.
    pub(crate) hypotheses: usize,
    /// Comparisons of the family's values counted once.
    pub(crate) identical_dropped: usize,
    /// Comparisons without a headline test (no spread to test against).
    pub(crate) without_test: usize,
}

/// How many tests a report made, and how their p-values were adjusted.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Multiplicity {
    pub(crate) comparisons: usize,
    pub(crate) tests: usize,
    pub(crate) adjustment: &'static str,
    pub(crate) families: Vec<Family>,
}

pub(crate) const HOLM_WORDS: &str = "Holm over each family (one scenario and learner: the measures and conditions it compares) on headline tests only with identical comparisons counted once; the other tests unadjusted";

/// The family a comparison belongs to.
pub(crate) fn family_of(c: &Comparison) -> String {
    format!("{} {}", c.a.scenario, c.a.learner.name())
}

fn same_hypothesis(x: &Comparison, y: &Comparison) -> bool {
    let bits = |v: &[f64]| v.iter().map(|e| e.to_bits()).collect::<Vec<u64>>();
    x.measure == y.measure
        && x.design == y.design
        && bits(&x.compared.0) == bits(&y.compared.0)
        && bits(&x.compared.1) == bits(&y.compared.1)
}

/// Sets every headline test's `p_holm` over its family, and each comparison's family.
pub(crate) fn adjust(comparisons: &mut [Comparison]) -> Multiplicity {
    let mut by_family: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, c) in comparisons.iter().enumerate() {
        by_family.entry(family_of(c)).or_default().push(i);
    }
    let mut families = Vec::new();
    for (name, members) in by_family {
        // Each member's first identical comparison (itself when it is the first).
        let first: Vec<usize> = members
            .iter()
            .map(|&i| *members.iter().find(|&&j| same_hypothesis(&comparisons[j], &comparisons[i])).unwrap_or(&i))
            .collect();
        let distinct: Vec<usize> = members.iter().zip(&first).filter(|(i, f)| *i == *f).map(|(i, _)| *i).collect();
        let tested: Vec<(usize, f64)> =
            distinct.iter().filter_map(|&i| comparisons[i].headline().map(|t| (i, t.p))).collect();
        let adjusted: BTreeMap<usize, f64> = tested
            .iter()
            .map(|(i, _)| *i)
            .zip(stats::holm(&tested.iter().map(|(_, p)| *p).collect::<Vec<_>>()))
            .collect();
        for (&i, &f) in members.iter().zip(&first) {
            let identical_to = (i != f).then(|| comparisons[f].title());
            let c = &mut comparisons[i];
            c.holm_family = name.clone();
            c.holm_family_size = tested.len();
            c.identical_to = identical_to;
            for t in c.tests.iter_mut() {
                t.p_holm = if t.headline { adjusted.get(&f).copied() } else { None };
            }
        }
        families.push(Family {
            name,
            hypotheses: tested.len(),
            identical_dropped: members.len() - distinct.len(),
            without_test: distinct.len() - tested.len(),
        });
    }
    Multiplicity {
        comparisons: comparisons.len(),
        tests: comparisons.iter().map(|c| c.tests.len()).sum(),
        adjustment: HOLM_WORDS,
        families,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::report::compare::{NamedTest, PAIRED_T, PAPER_Z};
    use crate::experiment::report::tables::{Condition, Design};
    use crate::scenario::{LearnerKind, MemoryKind, Profile};

    fn condition(scenario: &str, memory: MemoryKind, profile: Profile) -> Condition {
        Condition {
            scenario: scenario.into(),
            learner: LearnerKind::Ea,
            memory,
            profile,
            monolithic: false,
            scenario_hash: "h".into(),
            crate_version: "v".into(),
            settings: Vec::new(),
            distinguished_by: None,
        }
    }

    fn comparison(scenario: &str, profile: Profile, p: f64, values: f64) -> Comparison {
        let test = |test, p, headline| NamedTest { test, statistic: 0.0, df: None, p, p_holm: None, headline };
        Comparison {
            measure: "final task".into(),
            a: condition(scenario, MemoryKind::Cll, profile),
            b: condition(scenario, MemoryKind::Ll, profile),
            design: Design::PairedOnRunSeed,
            design_words: "paired on run seed".into(),
            n_a: 3,
            n_b: 3,
            n_pairs: 3,
            mean_difference: 0.0,
            mean_difference_95: None,
            probability_of_improvement: 0.5,
            probability_of_improvement_over: "pairs",
            probability_of_improvement_estimand: "",
            probability_of_improvement_95: None,
            pair_correlation: None,
            effect_sizes: Vec::new(),
            tests: vec![test(PAIRED_T, p, true), test(PAPER_Z, 0.5, false)],
            no_test_because: None,
            holm_family: String::new(),
            holm_family_size: 0,
            identical_to: None,
            no_interval_because: Default::default(),
            compared: (vec![values, 1.0, 2.0], vec![0.0, 1.0, 2.0]),
        }
    }

    // statsmodels 0.15.0: multipletests([0.01, 0.04, 0.03], method='holm')[1] → [0.03, 0.06, 0.06]
    #[test]
    fn holm_adjusts_the_headline_tests_of_a_family_and_no_other() {
        let mut cs: Vec<Comparison> = [(0.01, 1.0), (0.04, 2.0), (0.03, 3.0)]
            .iter()
            .map(|&(p, v)| comparison("s", Profile::Paper, p, v))
            .collect();
        let m = adjust(&mut cs);
        assert_eq!((m.comparisons, m.tests, m.families.len(), m.families[0].hypotheses), (3, 6, 1, 3));
        let holm: Vec<f64> = cs.iter().map(|c| c.headline().unwrap().p_holm.unwrap()).collect();
        for (got, want) in holm.iter().zip([0.03, 0.06, 0.06]) {
            assert!((got - want).abs() < 1e-12, "{holm:?}");
        }
        assert!(cs.iter().all(|c| c.test(PAPER_Z).unwrap().p_holm.is_none()), "sensitivity checks unadjusted");
        assert_eq!(cs[0].headline().unwrap().p, 0.01, "raw p kept beside the adjusted");
        assert_eq!((cs[0].holm_family.as_str(), cs[0].holm_family_size), ("s ea", 3));
    }

    #[test]
    fn a_family_is_its_scenario_and_learner_whatever_else_is_reported_and_counts_identical_comparisons_once() {
        let mut alone = vec![comparison("s", Profile::Paper, 0.01, 1.0), comparison("s", Profile::Paper, 0.04, 2.0)];
        adjust(&mut alone);
        let mut with_others = alone.clone();
        with_others
            .extend([comparison("other", Profile::Paper, 0.001, 1.0), comparison("other", Profile::Paper, 0.2, 2.0)]);
        let m = adjust(&mut with_others);
        assert_eq!(m.families.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(), ["other ea", "s ea"]);
        for (x, y) in alone.iter().zip(&with_others) {
            assert_eq!(x.headline().unwrap().p_holm, y.headline().unwrap().p_holm, "{}", x.title());
        }
        // The same records under two profiles: one hypothesis, the second names the first.
        let mut twice =
            vec![comparison("s", Profile::Paper, 0.01, 1.0), comparison("s", Profile::Compat2014, 0.01, 1.0)];
        let m = adjust(&mut twice);
        assert_eq!((m.families[0].hypotheses, m.families[0].identical_dropped), (1, 1));
        assert_eq!(twice[1].headline().unwrap().p_holm, Some(0.01), "m = 1");
        assert_eq!(twice[1].identical_to.as_deref(), Some(twice[0].title().as_str()));
    }
}
