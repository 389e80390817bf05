//! Which runs of two conditions are compared pair by pair. Runs of one base seed share their
//! seeds (common random numbers), whatever the condition: an LL shard, or 12 LL runs beside 30
//! CLL runs, share some of them. Those runs are paired on their seeds; the others are left out
//! of the paired analysis and said to be.

use std::collections::BTreeMap;

use super::tables::Design;

/// Runs that share at least this many seeds are paired on them (a single pair has no test and
/// no interval, and says so, but is never called independent).
const MIN_PAIRS: usize = 1;

/// How two conditions' runs are compared: the pairs `(index in a, index in b)` when paired, in
/// a's run order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pairing {
    pub(crate) design: Design,
    pub(crate) pairs: Vec<(usize, usize)>,
    pub(crate) n_a: usize,
    pub(crate) n_b: usize,
}

/// Seed → index of the seeds that occur exactly once.
fn once(seeds: &[u64]) -> BTreeMap<u64, usize> {
    let mut count: BTreeMap<u64, (usize, usize)> = BTreeMap::new();
    for (i, &s) in seeds.iter().enumerate() {
        count.entry(s).or_insert((0, i)).0 += 1;
    }
    count.into_iter().filter(|(_, (n, _))| *n == 1).map(|(s, (_, i))| (s, i)).collect()
}

/// Pairs the runs of `a` and `b` (their seeds, one per value) on the seeds both have once.
/// Values without a seed each (a run without the measure) cannot be placed: unpaired then.
pub(crate) fn pair(seeds_a: &[u64], values_a: usize, seeds_b: &[u64], values_b: usize) -> Pairing {
    let unpaired = Pairing { design: Design::Unpaired, pairs: Vec::new(), n_a: values_a, n_b: values_b };
    if seeds_a.len() != values_a || seeds_b.len() != values_b {
        return unpaired;
    }
    let in_b = once(seeds_b);
    let in_a = once(seeds_a);
    let pairs: Vec<(usize, usize)> = seeds_a
        .iter()
        .enumerate()
        .filter(|(_, s)| in_a.contains_key(s))
        .filter_map(|(i, s)| in_b.get(s).map(|&j| (i, j)))
        .collect();
    if pairs.len() < MIN_PAIRS {
        return unpaired;
    }
    Pairing { design: Design::PairedOnRunSeed, pairs, n_a: values_a, n_b: values_b }
}

impl Pairing {
    pub(crate) fn n_pairs(&self) -> usize {
        self.pairs.len()
    }

    /// The values of the pairs, `a`'s and `b`'s, in a's run order.
    pub(crate) fn apply<T: Clone>(&self, a: &[T], b: &[T]) -> (Vec<T>, Vec<T>) {
        self.pairs.iter().map(|&(i, j)| (a[i].clone(), b[j].clone())).unzip()
    }

    /// The design in words, with what pairing left out.
    pub(crate) fn words(&self) -> String {
        match self.design {
            Design::PairedOnRunSeed => {
                let n = self.n_pairs();
                let (left_a, left_b) = (self.n_a - n, self.n_b - n);
                if left_a == 0 && left_b == 0 {
                    return Design::PairedOnRunSeed.words().to_string();
                }
                let left = |k: usize, of: &str, all: usize| (k > 0).then(|| format!("{k} of {of}'s {all} runs"));
                let parts: Vec<String> =
                    [left(left_a, "a", self.n_a), left(left_b, "b", self.n_b)].into_iter().flatten().collect();
                let seeds = if n == 1 { "seed" } else { "seeds" };
                format!("paired on {n} shared run {seeds} ({} left out)", parts.join(" and "))
            }
            Design::Unpaired => Design::Unpaired.words().to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_paired_on_the_seeds_they_share() {
        let all = pair(&[1, 2, 3], 3, &[1, 2, 3], 3);
        assert_eq!((all.design, all.n_pairs(), all.words()), (Design::PairedOnRunSeed, 3, "paired on run seed".into()));
        // 12 LL runs beside 30 CLL runs of the same base seed: 12 pairs, 18 CLL runs left out.
        let seeds: Vec<u64> = (100..130).collect();
        let p = pair(&seeds, 30, &seeds[..12], 12);
        assert_eq!((p.design, p.n_pairs()), (Design::PairedOnRunSeed, 12));
        assert_eq!(p.words(), "paired on 12 shared run seeds (18 of a's 30 runs left out)");
        assert_eq!(p.apply(&seeds, &seeds[..12]).0, seeds[..12].to_vec());
        // Places need not match: seeds do.
        let p = pair(&[7, 8, 9], 3, &[9, 7], 2);
        assert_eq!(p.pairs, [(0, 1), (2, 0)]);
        assert_eq!(p.words(), "paired on 2 shared run seeds (1 of a's 3 runs left out)");
        // A seed twice in a condition tells no pair.
        assert_eq!(pair(&[1, 1, 2, 3], 4, &[1, 2, 3], 3).pairs, [(2, 1), (3, 2)]);
    }

    #[test]
    fn no_shared_seed_or_runs_without_their_seed_are_unpaired() {
        let p = pair(&[1, 2, 3], 3, &[3, 4, 5], 3);
        assert_eq!(p.words(), "paired on 1 shared run seed (2 of a's 3 runs and 2 of b's 3 runs left out)");
        assert_eq!(pair(&[1, 2], 2, &[5, 6], 2).words(), "unpaired (run seeds differ)");
        assert_eq!(pair(&[1, 2, 3], 2, &[1, 2, 3], 3).design, Design::Unpaired);
        assert_eq!(pair(&[], 0, &[], 0).design, Design::Unpaired);
    }
}
