//! Measures of forgetting: pair changes and reversions between layer ends, and the forgetting
//! metrics (PD, DFM, MFM) of score curves, and the continual-learning metrics of the
//! layer-end score matrix.

pub(crate) mod continual;
pub mod events;
pub mod forgetting;
pub(crate) mod pairs;
pub mod stats;

pub use continual::{ContinualMetrics, continual_metrics};
pub use events::{EventFinder, ForgettingEvent};
pub use forgetting::{
    CurveMean, ForgettingSeries, ForgettingSummary, METRIC_NAMES, MeanSd, forgetting_rows, forgetting_series,
};
pub use pairs::{PairCounts, Reversions, compare, repaired_damaged, returns_at, reversions, reverted};
