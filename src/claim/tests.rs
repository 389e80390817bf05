//! The claims' grammar, judging and measuring.
use super::*;
use crate::lab::Lab;
use crate::scenario::{LearnerKind, MemoryKind};

fn claim(q: &str, op: &str, v: &str) -> Claim {
    Claim::parse(q, op, v).unwrap()
}

#[test]
fn claims_parse_and_judge() {
    let c = claim("cll.lo", ">=", "8");
    assert_eq!((c.side, &c.quantity), (Some(MemoryKind::Cll), &Quantity::Score("lo".into())));
    assert!(c.holds(Some(8.0)) && !c.holds(Some(7.0)) && !c.holds(None));
    assert!(claim("refuel", "<", "0.1").holds(Some(0.05)));
    assert!(!claim("refuel", "<", "0.1").holds(Some(0.1)));
    assert!(claim("action:0:3", "==", "none").holds(None));
    assert!(claim("action:0:3", "!=", "none").holds(Some(1.0)));
    assert_eq!(claim("action:1:7", "==", "1").quantity, Quantity::Action { agent: 1, state: 7 });
    assert_eq!(claim("best.tz", "==", "3").quantity, Quantity::Best("tz".into()));
    assert_eq!(claim("end:2:lo", "==", "0").quantity, Quantity::LayerEnd { layer: 2, subtask: "lo".into() });
    assert_eq!(Claim::parse("end:0:lo", "==", "0").unwrap_err().word, 0);
}

#[test]
fn claims_name_other_runs_compare_quantities_and_take_a_tolerance() {
    let c = claim("seeds:1-20.cll.prior-rate", "==", "seeds:1-20.cll.eq2+-0.01");
    assert_eq!(c.pick, Pick { memory: Some(MemoryKind::Cll), learner: None, seeds: Some((1, 20)) });
    assert_eq!(c.quantity, Quantity::PriorRate);
    let other = c.other.clone().unwrap();
    assert_eq!((other.pick.seeds, other.quantity), (Some((1, 20)), Quantity::Eq2));
    assert_eq!(c.within, 0.01);
    assert!(c.names_other_runs());
    let v = c.judge_with(|t| Some(if t.quantity == Quantity::Eq2 { 0.875 } else { 0.87 }));
    assert!(v.holds);
    assert_eq!(v.to_string(), "holds  seeds:1-20.cll.prior-rate == seeds:1-20.cll.eq2+-0.01  (measured 0.87 vs 0.875)");
    assert!(!c.judge_with(|t| Some(if t.quantity == Quantity::Eq2 { 0.875 } else { 0.86 })).holds);
    // A comparison with a quantity that has no value fails.
    let c = claim("cll.end:3:lotz", ">", "ll.end:3:lotz");
    assert!(!c.names_other_runs());
    assert!(!c.judge_with(|t| (t.pick.memory == Some(MemoryKind::Cll)).then_some(16.0)).holds);
    assert!(c.judge_with(|t| Some(if t.pick.memory == Some(MemoryKind::Cll) { 16.0 } else { 12.0 })).holds);
    assert!(Claim::parse("q.ea.lo", "==", "1").unwrap_err().message.contains("names a memory or a learner twice"));
    assert!(claim("prior-rate", "==", "0.125+-0.01").holds(Some(0.118)));
    assert!(!claim("prior-rate", "==", "0.125+-0.01").holds(Some(0.113)));
    assert_eq!(Claim::parse("lo", "<", "8+-1").unwrap_err().word, 2);
    assert_eq!(Claim::parse("lo", "==", "8+-x").unwrap_err().word, 2);
    assert_eq!(Claim::parse("seeds:3-1.lo", "==", "8").unwrap_err().word, 0);
    assert_eq!(Claim::parse("seeds:1-101.lo", "==", "8").unwrap_err().word, 0);
    assert_eq!(Claim::parse("ll.cll.lo", "==", "8").unwrap_err().word, 0);
    assert_eq!(Claim::parse("lo", "==", "cll.nope nope").unwrap_err().word, 2);
}

#[test]
fn prior_draws_and_the_equations_are_measured_on_the_final_layer() {
    let mut lab =
        Lab::open(&crate::scenario::Registry::builtin(), "lotz-8", &crate::scenario::Overrides::default().seed(1))
            .unwrap();
    lab.count_prior_draws();
    assert_eq!(claim("eq1", "==", "0").measure(&lab, &[]), Some(0.0), "no layer has elapsed");
    assert_eq!(claim("eq2", "==", "0.75").measure(&lab, &[]), Some(0.75));
    assert_eq!(claim("prior-rate", "==", "none").measure(&lab, &[]), None, "no step yet");
    lab.finish_layer();
    lab.finish_layer();
    lab.run_to_end();
    assert_eq!(claim("eq1", "==", "0.125").measure(&lab, &[]), Some(0.125));
    let steps = claim("trained-steps", "==", "0").measure(&lab, &[]).unwrap();
    let draws = claim("prior-draws", "==", "0").measure(&lab, &[]).unwrap();
    assert_eq!(steps, 888.0, "the final layer's 111 episodes of 8 decisions");
    assert_eq!(claim("prior-rate", "==", "0").measure(&lab, &[]), Some(draws / steps));
    // Every mutation of the final layer draws a previous layer's action here (both are).
    assert_eq!(draws, lab.counters().decisions.mutations as f64 - mutations_before_layer_3(), "{draws}");
    let q = Lab::open(
        &crate::scenario::Registry::builtin(),
        "lotz-8",
        &crate::scenario::Overrides::default().learner(LearnerKind::Q),
    )
    .unwrap();
    assert!(claim("prior-rate", "<", "1").check_against(&q).unwrap_err().0.contains("Q-learning"));
}

/// The EA's mutations of lotz-8, seed 1, before its final layer.
fn mutations_before_layer_3() -> f64 {
    let mut lab =
        Lab::open(&crate::scenario::Registry::builtin(), "lotz-8", &crate::scenario::Overrides::default().seed(1))
            .unwrap();
    lab.finish_layer();
    lab.finish_layer();
    lab.counters().decisions.mutations as f64
}

#[test]
fn bad_claims_name_the_wrong_word() {
    assert_eq!(Claim::parse("lo", "=", "8").unwrap_err().word, 1);
    assert_eq!(Claim::parse("lo", "==", "eight!").unwrap_err().word, 2);
    assert_eq!(claim("lo", "==", "eight").other.unwrap().quantity, Quantity::Score("eight".into()));
    assert_eq!(Claim::parse("lo", "<", "none").unwrap_err().word, 2);
    let e = Claim::parse("action:x:3", "==", "1").unwrap_err();
    assert_eq!(e.word, 0);
    assert!(Claim::parse("lo lo", "==", "1").unwrap_err().message.contains("allowed"));
}

#[test]
fn claims_are_checked_against_the_run() {
    let lab =
        Lab::open(&crate::scenario::Registry::builtin(), "lotz-8", &crate::scenario::Overrides::default()).unwrap();
    assert!(claim("lo", "==", "8").check_against(&lab).is_ok());
    assert!(claim("refuel", "==", "1").check_against(&lab).unwrap_err().0.contains("lo, tz, lotz"));
    assert!(claim("action:0:8", "==", "1").check_against(&lab).unwrap_err().0.contains("states 0 to 7"));
    assert_eq!(claim("lo", "==", "none").measure(&lab, &[]), None);
    assert_eq!(claim("layer", "==", "1").measure(&lab, &[]), Some(1.0));
    assert!(claim("end:4:lo", "==", "1").check_against(&lab).unwrap_err().0.contains("layers 1 to 3"));
    let mut lab = lab;
    lab.finish_layer();
    assert_eq!(claim("end:1:lo", "==", "8").judge(&lab, &[]).to_string(), "holds  end:1:lo == 8  (measured 8)");
    assert_eq!(claim("end:2:lo", "==", "8").judge(&lab, &[]).to_string(), "FAILS  end:2:lo == 8  (measured none)");
}

#[test]
fn planned_runs_count_each_seed_once_and_read_every_quantity_from_one_run() {
    use super::runs::Runs;
    let base = crate::scenario::Request { source: "lotz-8".into(), overrides: Default::default() };
    let term = |text: &str| claim(text, ">=", "0").terms().remove(0);
    let mut runs = Runs::default();
    let first = runs.plan(&base, &term("seeds:1-3.end:1:lo")).unwrap();
    assert_eq!((first.runs, first.each, first.scenario.as_str()), (3, 96_000, "builtin:lotz-8"));
    // The same seeds for another quantity, and two more: only those two are new.
    assert_eq!(runs.plan(&base, &term("seeds:2-5.episode")).unwrap().runs, 2);
    assert_eq!(runs.plan(&base, &term("q.episode")).unwrap().runs, 1);
    assert_eq!(runs.count(), 6);
    // Read, each run is run once and kept as its values: the mean over seeds of what a run
    // of each seed measures on its own.
    let alone = |seed: u64, q: &Quantity| {
        let mut lab = Lab::new(crate::builtin::open("lotz-8", &Default::default()).unwrap().with_seed(seed)).unwrap();
        lab.count_prior_draws();
        lab.run_to_end();
        measure(q, &lab, &[]).unwrap()
    };
    let episodes = runs.read(&base, &term("seeds:2-5.episode")).unwrap();
    let want = (2..=5).map(|s| alone(s, &Quantity::Episode)).sum::<f64>() / 4.0;
    assert_eq!(episodes, want);
    assert_eq!(runs.read(&base, &term("seeds:1-3.end:1:lo")), Some(8.0));
    // A quantity nobody planned is still measured (on a run again), and counted once.
    assert_eq!(runs.read(&base, &term("seeds:9-9.layer")), Some(3.0));
    assert_eq!(runs.count(), 7);
    // A run that does not open cannot be planned; it reads as none.
    let missing = crate::scenario::Request { source: "no-such-scenario".into(), overrides: Default::default() };
    assert!(runs.plan(&missing, &term("seeds:1-2.lo")).unwrap_err().0.starts_with("the run it names does not open"));
    assert_eq!(runs.read(&missing, &term("seeds:1-2.lo")), None);
}
