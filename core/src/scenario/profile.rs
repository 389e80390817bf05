//! Profiles: named sets of defaults for the options where the paper's description and the
//! reference simulator differ (REFERENCE-SIM §15). Every option can also be set on its own.

use serde::{Deserialize, Serialize};

use crate::domains::uav::{ScanRule, UavIdentity};
use crate::learners::{ExploitTest, QUpdate};

/// A profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Profile {
    /// The learners as the paper describes them.
    #[default]
    #[serde(rename = "paper")]
    Paper,
    /// The reference simulator as shipped (2014 build), quirks included.
    #[serde(rename = "compat-2014")]
    Compat2014,
}

crate::named!(Profile, "profile", Profile::Paper => "paper", Profile::Compat2014 => "compat-2014");

/// How subtasks other than the layer's are measured with Q-learning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Evaluation {
    /// Greedy, with the table frozen.
    Frozen,
    /// Greedy, on a throw-away copy that keeps learning during the episode (the reference).
    Learning,
}

/// What CLL does with Q-learning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum QCll {
    /// Average Q-values from long-term memory before the final layer, and explore from it.
    AverageAndSample,
    /// Average only (the reference: its long-term-memory sampling is unreachable).
    AverageOnly,
}

/// How pairs of Q-learning policies are read for pair statistics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum PairStats {
    /// The arg-max set of the stored values.
    Raw,
    /// The arg-max set after one greedy-visit update of the row (the reference's reading).
    UpdatedRow,
}

/// Options as a scenario writes them: any left out come from the profile.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionChoices {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) scan: Option<ScanRule>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploit_test: Option<ExploitTest>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) q_update: Option<QUpdate>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) evaluation: Option<Evaluation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) q_cll: Option<QCll>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) pair_stats: Option<PairStats>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) uav_identity: Option<UavIdentity>,
}

/// Options in force for a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Options {
    pub scan: ScanRule,
    pub exploit_test: ExploitTest,
    pub q_update: QUpdate,
    pub(crate) evaluation: Evaluation,
    pub(crate) q_cll: QCll,
    pub(crate) pair_stats: PairStats,
    /// Records written before this option had every UAV distinct.
    #[serde(default)]
    pub uav_identity: UavIdentity,
}

impl Options {
    /// The defaults of a profile.
    pub fn of(profile: Profile) -> Self {
        match profile {
            Profile::Paper => Self {
                scan: ScanRule::Reference,
                exploit_test: ExploitTest::Fair,
                q_update: QUpdate::OneStep,
                evaluation: Evaluation::Frozen,
                q_cll: QCll::AverageAndSample,
                pair_stats: PairStats::Raw,
                uav_identity: UavIdentity::Distinct,
            },
            Profile::Compat2014 => Self {
                scan: ScanRule::Reference,
                exploit_test: ExploitTest::IntegerCoin,
                q_update: QUpdate::AllActions,
                evaluation: Evaluation::Learning,
                q_cll: QCll::AverageOnly,
                pair_stats: PairStats::UpdatedRow,
                uav_identity: UavIdentity::FirstCharacter,
            },
        }
    }

    /// The profile's defaults with a scenario's own choices on top.
    pub(crate) fn resolve(profile: Profile, choices: &OptionChoices) -> Self {
        let d = Self::of(profile);
        Self {
            scan: choices.scan.unwrap_or(d.scan),
            exploit_test: choices.exploit_test.unwrap_or(d.exploit_test),
            q_update: choices.q_update.unwrap_or(d.q_update),
            evaluation: choices.evaluation.unwrap_or(d.evaluation),
            q_cll: choices.q_cll.unwrap_or(d.q_cll),
            pair_stats: choices.pair_stats.unwrap_or(d.pair_stats),
            uav_identity: choices.uav_identity.unwrap_or(d.uav_identity),
        }
    }
}
