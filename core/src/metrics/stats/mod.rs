//! Statistics for comparing two conditions.
//!
//! - `describe`: mean, variance, the interquartile mean, the probability of improvement (of all
//!   pairs of runs, or of runs paired by seed) and Pearson's r.
//! - `independent`: the paper's two-tailed z-test and Welch's t-test, for independent samples.
//! - `paired`: the paired t-test, and `wilcoxon` the Wilcoxon signed-rank test, for runs paired
//!   by seed.
//! - `bootstrap`: seeded bootstrap intervals (percentile or BCa), stratified for independent
//!   samples or resampling pairs, of any statistic given as a closure.
//! - `effect`: standardised effect sizes (Cohen's d_z and d_av, Hedges' g); `exact` the
//!   Clopper–Pearson interval of a proportion.
//! - `multiplicity`: Holm's adjustment of p-values for several comparisons.
//!
//! The tests of each file check it against SciPy's values for the same inputs.

mod bootstrap;
mod describe;
mod effect;
mod exact;
mod independent;
mod multiplicity;
mod paired;
mod wilcoxon;

pub use bootstrap::{
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, BootstrapMethod, bootstrap_ci, bootstrap_ci_bca, paired_bootstrap_ci,
    paired_bootstrap_ci_of, stratified_bootstrap_ci,
};
pub use describe::{
    RELATIVE_TOLERANCE, iqm, mean, negligible, pearson_r, probability_of_improvement,
    probability_of_improvement_paired, variance,
};
pub use effect::{cohens_dav, cohens_dz, hedges_g};
pub use exact::clopper_pearson;
pub use independent::{TestResult, welch_t_test, z_test};
pub use multiplicity::holm;
pub use paired::paired_t_test;
pub use wilcoxon::{Wilcoxon, WilcoxonMethod, wilcoxon_signed_rank, wilcoxon_signed_rank_detailed};

#[cfg(test)]
mod testdata;
