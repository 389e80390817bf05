//! The one random generator of the lab and the seed derivation.
//!
//! Every random draw in the engine goes through [`Rng`], a ChaCha8 stream (`rand_chacha`), seeded
//! from a `u64` with `rand_core`'s documented `seed_from_u64` expansion. The sampling helpers below
//! are written out here (not taken from a distribution crate) so that the sequence of values a
//! seed produces is fixed by this file alone.
//!
//! Seed derivation: run `i` (0-based) of a batch whose base seed is `s` uses the seed
//! [`run_seed`]`(s, i)`, which is recorded in its output; `cll run --seed <that seed>` replays it.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng as _, SeedableRng};

/// A seeded ChaCha8 stream with the few draws the engine needs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rng {
    inner: ChaCha8Rng,
}

impl Rng {
    /// The stream of one seed.
    pub fn from_seed(seed: u64) -> Self {
        Self { inner: ChaCha8Rng::seed_from_u64(seed) }
    }

    /// A uniform integer in `0..n`; `n` must be at least 1 (0 is treated as 1).
    ///
    /// Lemire's multiply-and-reject method: unbiased, one draw in the common case. A draw is
    /// rejected when the low half of its product is below `threshold = 2^32 mod n`; as
    /// `threshold < n`, a low half of at least `n` is accepted without computing it, so the
    /// division is only paid when a rejection is possible, and the values are the same.
    pub fn below(&mut self, n: u32) -> u32 {
        let n = n.max(1);
        let mut product = u64::from(self.inner.next_u32()) * u64::from(n);
        if (product as u32) < n {
            let threshold = n.wrapping_neg() % n;
            while (product as u32) < threshold {
                product = u64::from(self.inner.next_u32()) * u64::from(n);
            }
        }
        (product >> 32) as u32
    }

    /// A uniform index into a slice of length `len` (at least 1).
    pub fn index(&mut self, len: usize) -> usize {
        self.below(u32::try_from(len).unwrap_or(u32::MAX)) as usize
    }

    /// A uniform real in `[0, 1)` with 53 random bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.inner.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// True with probability `p` (the test `unit() < p`, as in the reference simulator). Certain
    /// outcomes (`p <= 0`, `p >= 1`) draw nothing.
    pub(crate) fn chance(&mut self, p: f64) -> bool {
        if p <= 0.0 || p >= 1.0 {
            return p >= 1.0;
        }
        self.unit() < p
    }
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `index` of a batch with base seed `base`.
///
/// `run_seed(s, i) = mix64(s ^ mix64(i + 0x9E37_79B9_7F4A_7C15))`, with `mix64` SplitMix64's
/// finaliser. Different runs of one batch get unrelated streams, and the seed of each run is a
/// plain `u64` that a user can pass to `--seed` to replay it alone.
pub fn run_seed(base: u64, index: u64) -> u64 {
    mix64(base ^ mix64(index.wrapping_add(0x9E37_79B9_7F4A_7C15)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stream_of_a_seed_is_fixed() {
        // Pinned values: a change here changes every recorded result.
        let mut rng = Rng::from_seed(7);
        let draws: Vec<u32> = (0..6).map(|_| rng.below(7)).collect();
        assert_eq!(draws, vec![0, 1, 1, 1, 1, 4]);
        assert_eq!(run_seed(1, 0), 0x9e01_6029_3a33_aaf7);
    }

    /// `below` as first written: the threshold computed on every call.
    fn below_with_division(rng: &mut Rng, n: u32) -> u32 {
        let n = n.max(1);
        let threshold = n.wrapping_neg() % n;
        loop {
            let product = u64::from(rng.inner.next_u32()) * u64::from(n);
            if (product as u32) >= threshold {
                return (product >> 32) as u32;
            }
        }
    }

    #[test]
    fn below_draws_what_the_division_on_every_call_drew() {
        // Large n reject often (2^31 + 1 about half the time), so the loop is well exercised.
        let fixed = [0, 1, 2, 3, 5, 7, 8, 100, 1 << 16, (1 << 31) - 1, 1 << 31, (1 << 31) + 1, u32::MAX - 1, u32::MAX];
        let mut ns = Rng::from_seed(99);
        for seed in 0..200u64 {
            let (mut new, mut old) = (Rng::from_seed(seed), Rng::from_seed(seed));
            for i in 0..2_000usize {
                let n = match fixed.get(i % 20) {
                    Some(&n) => n,
                    None => ns.inner.next_u32() >> (ns.inner.next_u32() % 32),
                };
                assert_eq!(new.below(n), below_with_division(&mut old, n), "seed {seed} draw {i} n {n}");
            }
            assert_eq!(new, old, "seed {seed}: both streams consumed the same draws");
        }
    }

    #[test]
    fn below_is_uniform_enough() {
        let mut rng = Rng::from_seed(1);
        let mut counts = [0u32; 7];
        for _ in 0..70_000 {
            counts[rng.below(7) as usize] += 1;
        }
        for c in counts {
            assert!((9_500..10_500).contains(&c), "{counts:?}");
        }
    }

    #[test]
    fn chance_matches_its_probability() {
        let mut rng = Rng::from_seed(2);
        let hits = (0..100_000).filter(|_| rng.chance(0.25)).count();
        assert!((24_000..26_000).contains(&hits), "{hits}");
    }

    #[test]
    fn run_seeds_differ_between_runs_and_bases() {
        let seeds: std::collections::BTreeSet<u64> = (0..1000).map(|i| run_seed(42, i)).collect();
        assert_eq!(seeds.len(), 1000);
        assert_ne!(run_seed(1, 3), run_seed(2, 3));
    }
}
