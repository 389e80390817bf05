//! Saved moments of a run and what it had recorded beyond its present (the data of
//! [`super::timeline`]).

use super::core::Core;
use super::record::LayerEnd;
use super::snapshot::Moment;
use crate::domains::Domain;

/// Sparse checkpoints over a whole run.
pub(crate) const SPARSE: u64 = 64;
/// Recent checkpoints a driver's [`Engine::remember`] keeps.
pub(crate) const RECENT: usize = 32;
/// Time steps between step checkpoints.
pub(crate) const STEP_SPACING: usize = 64;

/// Why a checkpoint was saved, which decides how long it is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tier {
    Pinned,
    Sparse,
    Recent,
    Step,
}

/// A saved moment of a run; restoring it and stepping again replays the run exactly.
#[derive(Clone, Debug)]
pub struct Checkpoint<D: Domain> {
    pub(super) core: Core<D>,
    pub(super) curve_len: usize,
    pub(super) layer_ends_len: usize,
    pub(super) moment: Moment,
    pub(super) tier: Tier,
}

impl<D: Domain> Checkpoint<D> {}

/// What the run had recorded beyond the present before it went back.
#[derive(Clone, Debug)]
pub(super) struct Ahead<D: Domain> {
    /// Curve values (row after row) from the present's row on.
    pub(super) values: Vec<f64>,
    /// How many of `values` the run has since recorded again.
    pub(super) used: usize,
    pub(super) layer_ends: Vec<LayerEnd>,
    pub(super) used_ends: usize,
    /// Checkpoints after the present, in time order.
    pub(super) checkpoints: Vec<Checkpoint<D>>,
}

/// The checkpoints of a run, and what lies ahead of its present.
#[derive(Clone, Debug)]
pub(crate) struct Timeline<D: Domain> {
    pub(super) checkpoints: Vec<Checkpoint<D>>,
    pub(super) ahead: Option<Ahead<D>>,
    /// Sparse and step checkpoints are saved (a driver that moves through the run asked).
    pub(super) navigation: bool,
    pub(super) spacing: u64,
}

impl<D: Domain> Timeline<D> {
    pub(crate) fn new(total_episodes: u64) -> Self {
        Self {
            checkpoints: Vec::new(),
            ahead: None,
            navigation: false,
            spacing: total_episodes.div_ceil(SPARSE).max(16),
        }
    }
}
