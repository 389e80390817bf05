#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Rules of the reference simulator that its own configs never exercise — a lone UAV is never
//! rewarded for `transmit` (REFERENCE-SIM §7.3) — and the forgetting metrics it printed for its
//! own run-averaged curves (tests/data/avg-sheets).

use cll_lab::Lab;
use cll_lab::builtin;
use cll_lab::builtin::uav::features::{MOVE_TO_UNVISITED, NOP, TAKE_OFF, TRANSMIT};
use cll_lab::builtin::uav::import_xml;
use cll_lab::builtin::uav::{ScanRule, Uav, UavConfig, UavIdentity, UavWorld};
use cll_lab::domains::{Chooser, Domain};
use cll_lab::ids::{ActionId, AgentId, StateId};
use cll_lab::rng::Rng;
use cll_lab::scenario::{LearnerKind, Overrides, Profile, Setting};

use crate::support::original_configs;

/// The UAV of each task of uav-quick that starts first, alone.
const ONE_UAV: [&str; 3] = [
    r#"domain.uav.tasks.refuel.uavs=[{"x":14,"y":14,"z":-1,"fuel":20,"grounded":false}]"#,
    r#"domain.uav.tasks.takeoff_survey.uavs=[{"x":0,"y":0,"z":-1,"fuel":100,"grounded":true}]"#,
    r#"domain.uav.tasks.survey.uavs=[{"x":0,"y":0,"z":0,"fuel":100,"grounded":true}]"#,
];

fn one_uav() -> Overrides {
    Overrides::default().set(ONE_UAV.iter().map(|s| Setting::parse(s).unwrap()).collect())
}

fn domain(overrides: &Overrides) -> Uav {
    let scenario = builtin::open("uav-quick", overrides).unwrap();
    let domain = scenario.into_inner().domain;
    let Some(config) = domain.get::<UavConfig>().cloned() else { panic!("uav-quick is a UAV scenario") };
    Uav::new(config.spec(ScanRule::Reference, UavIdentity::Distinct))
}

/// Takes off, then transmits whenever at least 10 cells are buffered and moves otherwise; keeps
/// every reward a transmit earned.
#[derive(Default)]
struct Transmitter {
    last: Vec<ActionId>,
    transmit_rewards: Vec<f64>,
    transmits: usize,
}

impl Chooser for Transmitter {
    fn choose(&mut self, agent: AgentId, state: StateId, _rng: &mut Rng) -> ActionId {
        let (grounded, buffer_10) = (state.0 & 2 != 0, state.0 & 64 != 0);
        let action = if grounded {
            TAKE_OFF
        } else if buffer_10 {
            TRANSMIT
        } else {
            MOVE_TO_UNVISITED
        };
        let k = agent.index();
        if self.last.len() <= k {
            self.last.resize(k + 1, MOVE_TO_UNVISITED);
        }
        self.last[k] = action;
        self.transmits += usize::from(action == TRANSMIT);
        action
    }

    fn reward(&mut self, agent: AgentId, reward: f64) {
        if self.last[agent.index()] == TRANSMIT {
            self.transmit_rewards.push(reward);
        }
    }
}

/// One episode of `task` with the [`Transmitter`].
fn transmitting_episode(d: &Uav, task: &str) -> Transmitter {
    let mut w: UavWorld = d.new_world();
    let mut rng = Rng::from_seed(7);
    d.reset(&mut w, d.info().subtask(task).unwrap(), &mut rng);
    let mut chooser = Transmitter::default();
    for _ in 0..w.time_steps {
        for k in 0..w.uavs.len() {
            d.step_uav(&mut w, k, &mut chooser, &mut rng);
        }
    }
    chooser
}

#[test]
fn a_lone_uav_is_never_rewarded_for_transmit() {
    let alone = domain(&one_uav());
    let team = domain(&Overrides::default());
    for task in ["takeoff_survey", "survey"] {
        let one = transmitting_episode(&alone, task);
        // A transmit in the step that empties the tank gets no reward at all.
        assert!(one.transmit_rewards.len() >= 5, "{task}: the lone UAV transmits ({} times)", one.transmits);
        assert!(one.transmit_rewards.iter().all(|&r| r == 0.0), "{task}: {:?}", one.transmit_rewards);
        // Four UAVs: a transmit with at least 5 cells buffered before the step earns 1 (in the
        // survey task only while the fuel is not low).
        let four = transmitting_episode(&team, task);
        let earned = four.transmit_rewards.iter().filter(|&&r| r == 1.0).count();
        assert!(earned >= 5, "{task}: {:?}", four.transmit_rewards);
    }
}

#[test]
fn a_lone_uavs_q_table_never_stores_a_transmit_reward() {
    // The reward is the world's (no profile changes it); compat-2014's all-actions update keeps
    // the latest reward of every pair, so a whole run shows it: transmit's is 0 in every state.
    let overrides = one_uav().learner(LearnerKind::Q).profile(Profile::Compat2014).episodes(40);
    let mut lab = Lab::open(&cll_lab::scenario::Registry::builtin(), "uav-quick", &overrides).unwrap();
    lab.run_to_end();
    let snapshot = lab.snapshot();
    assert_eq!(snapshot.policies.len(), 1, "one policy");
    let table = &snapshot.policies[0];
    let states: Vec<StateId> = table.known_states().collect();
    assert!(states.len() > 5, "{states:?}");
    let rewarded = |action| states.iter().filter(|&&s| table.stored_reward(s, action) > 0.0).count();
    assert_eq!(rewarded(TRANSMIT), 0);
    assert!(rewarded(MOVE_TO_UNVISITED) > 0, "other actions are rewarded");
}

/// The `AVG X: v` / `STD X: v` lines the reference printed, as (metric key, mean or sd, value).
fn printed(text: &str) -> Vec<(String, &'static str, f64)> {
    text.lines()
        .map(|line| {
            let (name, value) = line.split_once(": ").unwrap_or_else(|| panic!("{line}"));
            let (stat, metric) = name.split_once(' ').unwrap();
            let stat = match stat {
                "AVG" => "mean",
                "STD" => "sd",
                other => panic!("{other} in {line}"),
            };
            (metric.to_lowercase().replace(' ', "_"), stat, value.parse().unwrap())
        })
        .collect()
}

#[test]
fn check_forgetting_reproduces_every_number_the_reference_printed_for_its_avg_sheets() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/avg-sheets");
    for learner in ["ea", "ql"] {
        let csv = format!("{dir}/{learner}-ll-8x300-avg.csv");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
            .args(["check", "forgetting", &csv, "--format", "json"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let check: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(check["rows"], 900, "{learner}: 3 layers of 300 generations");
        let text = std::fs::read_to_string(format!("{dir}/{learner}-ll-8x300-avg.printed.txt")).unwrap();
        let lines = printed(&text);
        assert_eq!(lines.len(), 10, "{learner}: PD, DFM and MFM Even and 50, each AVG and STD");
        for (metric, stat, want) in lines {
            let got = check["summary"][&metric][stat].as_f64().unwrap_or_else(|| panic!("{learner} {metric} {stat}"));
            // The same double: Java's Double.toString reads back as the double it printed.
            assert_eq!(got.to_bits(), want.to_bits(), "{learner} {metric} {stat}: {got} against the printed {want}");
        }
    }
}

// ---- UAV identity: the simulator compares UAVs by the first character of their id ----

/// The world of the imported EA_4UAV_CLL with its UAVs `A` to `D` renamed `ids`, under `profile`.
fn imported_world(ids: [&str; 4], profile: Profile) -> Uav {
    let xml = ["A", "B", "C", "D"].iter().zip(ids).fold(original_configs::config_xml("EA_4UAV_CLL"), |xml, (a, b)| {
        xml.replace(&format!("<uav id=\"{a}\">"), &format!("<uav id=\"{b}\">"))
    });
    let imported = import_xml(&xml, "renamed.xml").unwrap();
    assert_eq!(imported.scenario.profile, Profile::Compat2014, "an import runs under compat-2014");
    let scenario =
        builtin::validate(imported.scenario.with_overrides(&Overrides::default().profile(profile)), "renamed.xml")
            .unwrap();
    let options = scenario.options();
    let Some(config) = scenario.domain.get::<UavConfig>() else { panic!("an imported scenario is a UAV world") };
    Uav::new(config.spec(options.domain_option("scan"), options.domain_option("uav_identity")))
}

/// UAV 0 takes `first` at every step, the others `nop` (they stay on their start cells); the
/// team maps after 10 steps of the refuel task.
fn team_maps_after(d: &Uav, first: ActionId) -> Vec<cll_lab::builtin::uav::grid::CellMap> {
    let mut w: UavWorld = d.new_world();
    let mut rng = Rng::from_seed(3);
    d.reset(&mut w, d.info().subtask("refuel").unwrap(), &mut rng);
    let mut chooser = Fixed(first);
    for _ in 0..10 {
        d.step(&mut w, &mut chooser, &mut rng);
    }
    assert!(w.uavs.iter().all(|u| u.active), "every UAV still flies, so every one could receive");
    w.team_maps
}

struct Fixed(ActionId);

impl Chooser for Fixed {
    fn choose(&mut self, agent: AgentId, _state: StateId, _rng: &mut Rng) -> ActionId {
        if agent.index() == 0 { self.0 } else { NOP }
    }
}

/// Which of UAVs 1 to 3 UAV 0's transmits reach: those whose map differs from the run where UAV 0
/// does `nop` instead, and then holds UAV 0's cell.
fn reached(ids: [&str; 4], profile: Profile) -> Vec<usize> {
    let d = imported_world(ids, profile);
    let (sent, silent) = (team_maps_after(&d, TRANSMIT), team_maps_after(&d, NOP));
    let start = &d.spec().tasks[0].uavs[0];
    assert!(!silent[1..].iter().any(|m| m.contains(start.x as usize, start.y as usize)), "UAV 0's cell is its own");
    (1..4)
        .filter(|&j| {
            let changed = sent[j] != silent[j];
            assert_eq!(changed, sent[j].contains(start.x as usize, start.y as usize), "UAV {j}");
            changed
        })
        .collect()
}

#[test]
fn under_compat_2014_a_transmit_reaches_only_uavs_whose_id_begins_differently() {
    let numbered = ["U1", "U2", "U3", "U4"];
    // A UAV that only transmits leaves every other UAV's team map unchanged: to the simulator
    // they are all the sender.
    assert_eq!(reached(numbered, Profile::Compat2014), Vec::<usize>::new());
    // The authors' ids, and any ids under paper, reach every other UAV.
    assert_eq!(reached(["A", "B", "C", "D"], Profile::Compat2014), [1, 2, 3]);
    assert_eq!(reached(numbered, Profile::Paper), [1, 2, 3]);
    assert_eq!(reached(["A", "B", "C", "D"], Profile::Paper), [1, 2, 3]);
    // Only the first character counts.
    assert_eq!(reached(["U1", "U2", "V1", "V2"], Profile::Compat2014), [2, 3]);
    assert_eq!(reached(["Alpha", "Bravo", "Charlie", "Delta"], Profile::Compat2014), [1, 2, 3]);
}

#[test]
fn the_uav_identity_option_overrides_the_profile() {
    let mut json: serde_json::Value = serde_json::from_str(builtin::builtin("uav-quick").unwrap().text).unwrap();
    for (k, uav) in json["domain"]["uav"]["tasks"]["refuel"]["uavs"].as_array_mut().unwrap().iter_mut().enumerate() {
        uav["id"] = serde_json::json!(format!("U{k}"));
    }
    let options = |profile: &str, choice: Option<&str>| {
        let mut json = json.clone();
        json["profile"] = serde_json::json!(profile);
        if let Some(choice) = choice {
            json["options"]["uav_identity"] = serde_json::json!(choice);
        }
        builtin::parse(&json.to_string(), "ids.json").unwrap().options().domain_option::<UavIdentity>("uav_identity")
    };
    assert_eq!(options("compat-2014", None), UavIdentity::FirstCharacter);
    assert_eq!(options("paper", None), UavIdentity::Distinct);
    assert_eq!(options("compat-2014", Some("distinct")), UavIdentity::Distinct);
    assert_eq!(options("paper", Some("first_character")), UavIdentity::FirstCharacter);
    json["options"]["uav_identity"] = serde_json::json!("by_name");
    let e = builtin::parse(&json.to_string(), "ids.json").map(|_| ()).unwrap_err();
    assert!(e.problems[0].location.starts_with("options.uav_identity"), "{e}");
    assert!(e.problems[0].message.contains("distinct") && e.problems[0].message.contains("first_character"), "{e}");
}
