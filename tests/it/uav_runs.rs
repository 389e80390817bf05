//! Whole UAV runs: the hand-written policies of REFERENCE-SIM §12 fact 16 against the table,
//! determinism, and the stepping grains agreeing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use cll_lab::Lab;
use cll_lab::builtin;
use cll_lab::builtin::uav::UavDomainSpec;
use cll_lab::experiment::Outcome;
use cll_lab::experiment::check::check_policies;
use cll_lab::scenario::{self, LearnerKind, MemoryKind, Overrides, Profile, Spec};

use crate::support::original_configs;

#[test]
fn hand_policies_match_the_reference_means_within_3_standard_errors() {
    let rows = check_policies(1000, 1).unwrap();
    assert_eq!(rows.len(), 12);
    for r in rows {
        assert!(
            r.z.abs() <= 3.0,
            "{} {}: ours {:?} reference {:?} z {}",
            r.condition,
            r.subtask,
            r.ours,
            r.reference,
            r.z
        );
    }
}

fn quick(learner: LearnerKind, memory: MemoryKind, profile: Profile, seed: u64) -> Lab {
    let overrides = Overrides {
        seed: Some(seed),
        learner: Some(learner),
        memory: Some(memory),
        profile: Some(profile),
        episodes: Some(12),
        set: Vec::new(),
        limits: None,
    };
    Lab::open(&cll_lab::scenario::Registry::builtin(), "uav-quick", &overrides).unwrap()
}

#[test]
fn time_steps_and_whole_episodes_give_the_same_run_for_every_learner() {
    for (learner, profile) in
        [(LearnerKind::Ea, Profile::Paper), (LearnerKind::Q, Profile::Paper), (LearnerKind::Q, Profile::Compat2014)]
    {
        let mut whole = quick(learner, MemoryKind::Cll, profile, 3);
        whole.run_to_end();
        let mut stepped = quick(learner, MemoryKind::Cll, profile, 3);
        while !stepped.is_finished() {
            stepped.step();
        }
        assert_eq!(Outcome::of(&whole), Outcome::of(&stepped), "{learner:?} {profile:?}");
        assert_eq!(whole.snapshot(), stepped.snapshot(), "{learner:?} {profile:?}");
    }
}

#[test]
fn stepping_back_replays_a_uav_run_exactly() {
    let mut lab = quick(LearnerKind::Q, MemoryKind::Cll, Profile::Compat2014, 8);
    lab.finish_layer();
    lab.run_episode();
    for _ in 0..40 {
        lab.step();
    }
    let reference = lab.clone();
    let here = lab.moment();
    lab.seek(cll_lab::engine::Moment { episode: here.episode - 2, time_step: 0 });
    lab.seek(here);
    assert_eq!(lab.snapshot(), reference.snapshot());
}

fn run_json(args: &[&str]) -> Vec<u8> {
    let output = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    output.stdout
}

#[test]
fn uav_runs_are_deterministic_and_seeds_matter() {
    for extra in [["--learner", "ea", "--profile", "paper"], ["--learner", "q", "--profile", "compat-2014"]] {
        let args = |seed: &'static str| {
            let mut a = vec!["run", "uav-quick", "--episodes", "8", "--format", "json", "--seed", seed];
            a.extend(extra);
            a
        };
        assert_eq!(run_json(&args("4")), run_json(&args("4")));
        assert_ne!(run_json(&args("4")), run_json(&args("5")));
    }
}

#[test]
fn q_learning_forgets_refuelling_in_the_take_off_layer() {
    // The forgetting exhibit of the paper: refuel collapses to 0 after layer 2, in both profiles.
    for profile in [Profile::Paper, Profile::Compat2014] {
        for seed in 1..=4 {
            let mut lab = quick(LearnerKind::Q, MemoryKind::Ll, profile, seed);
            lab.run_to_end();
            let report = Outcome::of(&lab);
            assert_eq!(report.layers[1].scores.get("refuel"), Some(0.0), "{profile:?} seed {seed}");
        }
    }
}

#[test]
fn the_profile_sets_option_defaults_and_the_scenario_can_override_one() {
    let mut s = builtin::load("uav-quick").unwrap().into_inner();
    s.profile = Profile::Compat2014;
    let compat = builtin::validate(s.clone(), "uav-quick").unwrap().options();
    assert_eq!(compat, scenario::Options::of(Profile::Compat2014, &Spec::options(&UavDomainSpec)));
    assert_eq!(compat.domain["uav_identity"], "first_character", "the UAV world's own option follows the profile");
    s.options.exploit_test = Some(cll_lab::learners::ExploitTest::Fair);
    let mixed = builtin::validate(s, "uav-quick").unwrap().options();
    assert_eq!(mixed.exploit_test, cll_lab::learners::ExploitTest::Fair);
    assert_eq!(mixed.q_update, compat.q_update);
}

#[test]
fn the_imported_original_configs_match_the_reference_program_under_compat_2014() {
    let dir = std::env::temp_dir().join(format!("cll-uav-runs-original-configs-{}", std::process::id()));
    original_configs::write_all(&dir);
    let configs = dir.to_str().unwrap();
    let check = cll_lab::experiment::check::check_reference(24, 300, Profile::Compat2014, 1, Some(configs));
    std::fs::remove_dir_all(&dir).unwrap();
    let check = check.unwrap();
    assert_eq!(check.rows.len(), 36);
    for r in &check.rows {
        assert!(
            r.z.abs() <= 3.5,
            "{} {} {}: ours {:?} reference {:?} z {}",
            r.condition,
            r.row,
            r.subtask,
            r.ours,
            r.reference,
            r.z
        );
    }
    // The forgetting metrics of the run-averaged curves, against the reference's printed
    // AVG MFM Even at the same budget (REFERENCE-SIM §13.3).
    assert_eq!(check.forgetting.len(), 4);
    for f in &check.forgetting {
        assert!(f.mfm_even_se > 0.0 && f.ours.mfm_even.mean < 0.0, "{f:?}");
        let z = f.z.unwrap();
        assert!(
            z.abs() <= 3.5,
            "{}: ours {:?} reference {:?} z {z}",
            f.condition,
            f.ours.mfm_even,
            f.reference_mfm_even
        );
    }
    assert_eq!(check.ql_refuel_zero_after_takeoff.len(), 2);
    assert!(
        check.ql_refuel_zero_after_takeoff.iter().all(|(_, zero)| *zero),
        "{:?}",
        check.ql_refuel_zero_after_takeoff
    );
}
