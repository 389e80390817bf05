//! LO*TZ as scenarios name it: `"domain": {"lotz": {"bits": N}}`.

use serde::{Deserialize, Serialize};

use super::Lotz;
use crate::scenario::{Builtin, Cost, Spec, ValidScenario, scenario_files};

/// Longest LO*TZ bitstring (state ids are 16-bit and panels must stay readable).
pub const MAX_BITS: u32 = 4096;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LotzConfig {
    /// Length of the bitstring.
    pub bits: u32,
}

/// The LO*TZ domain.
#[derive(Clone, Copy, Debug, Default)]
pub struct LotzDomainSpec;

impl Spec for LotzDomainSpec {
    const KIND: &'static str = "lotz";
    type Config = LotzConfig;
    type Domain = Lotz;

    fn builtins(&self) -> Vec<Builtin> {
        scenario_files!["../../../../scenarios/": "lotz-8", "lotz-20"]
    }

    fn problems(&self, config: &LotzConfig, fail: &mut dyn FnMut(String, String)) {
        if !(1..=MAX_BITS).contains(&config.bits) {
            fail("domain.lotz.bits".into(), format!("must be between 1 and {MAX_BITS}, got {}", config.bits));
        }
    }

    fn subtask_ids(&self, _config: &LotzConfig) -> Vec<&'static str> {
        super::SUBTASK_IDS.to_vec()
    }

    fn score_max(&self, config: &LotzConfig, subtask: &str) -> Option<f64> {
        if !(1..=MAX_BITS).contains(&config.bits) {
            return None;
        }
        let index = super::SUBTASK_IDS.iter().position(|id| *id == subtask)?;
        Some(super::score_max(config.bits as usize, index))
    }

    fn cost(&self, config: &LotzConfig) -> Cost {
        Cost { agents: 1, steps: u64::from(config.bits), setup: None }
    }

    fn domain(&self, config: &LotzConfig, _scenario: &ValidScenario) -> Lotz {
        Lotz::new(config.bits as usize)
    }
}
