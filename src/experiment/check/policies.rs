//! `cll check policies`: the hand-written policies of REFERENCE-SIM §12 fact 16 against the
//! table's means.

use rayon::prelude::*;

use super::{Comparison, two_sample_z};
use crate::builtin::uav::{ScanRule, Uav, UavConfig, UavIdentity};
use crate::builtin::{self, uav};
use crate::domains::{Domain, DomainInfo};
use crate::error::{Error, Result};
use crate::ids::SubtaskId;
use crate::learners::{DecisionCounters, MutationDraw, ea};
use crate::memory::{PairOrigin, TableKind, WorkingMemory};
use crate::metrics::MeanSd;
use crate::rng::{Rng, run_seed};
use crate::scenario::PolicyRule;

/// The largest |z| a hand policy's mean may have against the table.
pub const POLICY_BOUND: f64 = 3.0;

fn rule(when: &[&str], action: &str) -> PolicyRule {
    PolicyRule { when: when.iter().map(|s| s.to_string()).collect(), action: action.to_string() }
}

/// The hand-written policies of fact 16, by name.
pub fn hand_policies() -> Vec<(&'static str, Vec<PolicyRule>)> {
    let refuel_first = vec![
        rule(&["grounded", "at_depot", "!fuel_above_90"], "refuel"),
        rule(&["grounded"], "take_off"),
        rule(&["fuel_low", "at_depot"], "land"),
        rule(&["fuel_low"], "move_to_depot"),
    ];
    let mut p2 = refuel_first.clone();
    p2.extend([rule(&["buffer_20"], "transmit"), rule(&[], "move_to_unvisited")]);
    let mut p3 = refuel_first;
    p3.push(rule(&[], "move_to_unvisited"));
    vec![
        ("NOP", vec![rule(&[], "nop")]),
        ("P1", vec![rule(&["grounded"], "take_off"), rule(&[], "move_to_unvisited")]),
        ("P2", p2),
        ("P3", p3),
    ]
}

/// Episodes behind each mean of fact 16.
const FACT_16_EPISODES: f64 = 1000.0;

/// Fact 16's table: per policy, (mean, population SD) for refuel, take-off and survey, survey.
const FACT_16: [(&str, [(f64, f64); 3]); 4] = [
    ("NOP", [(0.0, 0.0), (0.010101, 0.0), (0.0016, 0.0)]),
    ("P1", [(0.0, 0.0), (0.70159, 0.03827), (0.11124, 0.00607)]),
    ("P2", [(1.0, 0.0), (0.74308, 0.02654), (0.99994, 0.00020)]),
    ("P3", [(1.0, 0.0), (0.67085, 0.03605), (0.51115, 0.01080)]),
];

fn paper_world() -> Result<Uav> {
    match builtin::load("uav-paper")?.domain.get::<UavConfig>() {
        Some(config) => Ok(Uav::new(config.spec(ScanRule::Reference, UavIdentity::Distinct))),
        None => Err(Error::Usage("uav-paper is not a UAV scenario".into())),
    }
}

/// Scores of `episodes` episodes of a fixed policy on one subtask.
fn play_fixed(domain: &Uav, policy: &[WorkingMemory], subtask: SubtaskId, episodes: u64, rng: &mut Rng) -> Vec<f64> {
    let info = domain.info();
    let mut world = domain.new_world();
    let mut tables = policy.to_vec();
    let mut marks = vec![vec![0u8; info.states]; info.agents()];
    let mut counters = DecisionCounters::default();
    (0..episodes)
        .map(|_| {
            tables.clone_from_slice(policy);
            marks.iter_mut().for_each(|m| m.fill(0));
            domain.reset(&mut world, subtask, rng);
            ea::play_unmutated(
                domain,
                &mut world,
                &mut tables,
                &mut marks,
                MutationDraw::Any,
                &mut counters,
                rng,
                &mut (),
            );
            domain.score(&world)
        })
        .collect()
}

fn policy_tables(info: &DomainInfo, rules: &[PolicyRule]) -> Vec<WorkingMemory> {
    let mut table = WorkingMemory::new(info.states, info.actions(), TableKind::Actions);
    for (s, action) in uav::compile_policy(rules).into_iter().enumerate() {
        if let Some(a) = action {
            table.set(crate::ids::StateId(s as u16), a, PairOrigin::Given);
        }
    }
    vec![table; info.agents()]
}

/// Fact 16: every hand policy on every subtask, `episodes` episodes each. Cell `c` (policy
/// `c / 3`, subtask `c % 3`) plays from seed `run_seed(seed, c)`, so cells are independent and
/// the result does not depend on the thread count.
pub fn check_policies(episodes: u64, seed: u64) -> Result<Vec<Comparison>> {
    let domain = paper_world()?;
    let info = domain.info().clone();
    let mut cells = Vec::new();
    for ((name, rules), (_, reference)) in hand_policies().into_iter().zip(FACT_16) {
        let tables = policy_tables(&info, &rules);
        for (j, &(mean, sd)) in reference.iter().enumerate() {
            cells.push((name, tables.clone(), j, MeanSd { mean, sd }));
        }
    }
    Ok(cells
        .into_par_iter()
        .enumerate()
        .map(|(c, (name, tables, j, reference))| {
            let mut rng = Rng::from_seed(run_seed(seed, c as u64));
            let scores = play_fixed(&domain, &tables, SubtaskId(j as u8), episodes, &mut rng);
            let ours = MeanSd::of(&scores);
            Comparison {
                condition: name.to_string(),
                row: "episode".into(),
                subtask: info.subtasks[j].id,
                ours,
                reference,
                z: two_sample_z(ours, episodes as f64, reference, FACT_16_EPISODES),
            }
        })
        .collect())
}

/// The check's verdict: an error naming how many cells lie outside [`POLICY_BOUND`].
pub fn policies_verdict(rows: &[Comparison]) -> Result<()> {
    let outside = rows.iter().filter(|r| r.z.abs() > POLICY_BOUND).count();
    if outside > 0 {
        return Err(Error::CheckFailed(format!("{outside} hand-policy means differ from the reference by over 3 SE")));
    }
    Ok(())
}
