//! Whether two conditions' runs can be compared pair by pair.

/// True when the runs of two conditions are paired by seed: the same number of runs, and the
/// run at each position (runs sorted by run index) has the same seed in both. Paired procedures
/// (the paired t-test, the signed-rank test, the paired bootstrap) apply only then. False for no
/// runs at all.
pub fn paired_by_seed(seeds_a: &[u64], seeds_b: &[u64]) -> bool {
    !seeds_a.is_empty() && seeds_a == seeds_b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_need_the_same_seeds_in_the_same_places() {
        assert!(paired_by_seed(&[7, 8, 9], &[7, 8, 9]));
        assert!(!paired_by_seed(&[7, 8, 9], &[7, 9, 8]));
        assert!(!paired_by_seed(&[7, 8, 9], &[7, 8]));
        assert!(!paired_by_seed(&[7, 8], &[7, 5]));
        assert!(!paired_by_seed(&[], &[]));
    }
}
