//! Arithmetic on the rows of a working memory, kept apart from the table that owns them: the
//! row maximum and its upkeep, the best successor, and copying runs of rows.

/// Writes `value` at `row[a]` and keeps `max`, the row's maximum, equal bit for bit to
/// [`fold_max`] of the row, folding only when the write may have moved it (always, if
/// `refold_always`).
pub(super) fn write_keeping_max(row: &mut [f64], max: &mut f64, a: usize, value: f64, refold_always: bool) {
    let Some(slot) = row.get_mut(a) else { return };
    let old = std::mem::replace(slot, value);
    // The fold's result is decided by the row's maximal entries alone (smaller ones and NaN are
    // passed over), and equal non-zero numbers have equal bits; so it stands unless the write
    // removes a maximal entry or brings a larger one. Equal zeros of either sign are left to the
    // fold itself, as its choice between them is its own.
    if refold_always {
        *max = fold_max(row);
    } else if value.to_bits() == old.to_bits() {
        // The row is as it was (a converged value is often written again).
    } else if value > *max {
        *max = value;
    } else if value == *max {
        if value == 0.0 {
            *max = fold_max(row);
        }
    } else if old == *max {
        *max = fold_max(row);
    }
}

/// The largest `row_max` of the states in a successor set, folded in increasing state order from
/// the first one's as it is; 0 for an empty set.
pub(super) fn successor_max(set: &[u64; 4], row_max: &[f64]) -> f64 {
    if set[0] | set[1] | set[2] | set[3] == 0 {
        // Most pairs of a row were never taken.
        return 0.0;
    }
    successor_fold(set, row_max)
}

/// [`successor_max`]'s fold itself: NaN for an empty set.
pub(super) fn successor_fold(set: &[u64; 4], row_max: &[f64]) -> f64 {
    // `f64::max` returns its other operand when one is NaN, so a fold from NaN takes the first
    // value as it is, as "the first one's, then the maximum" does, without asking which is first.
    let mut best = f64::NAN;
    for (w, &word) in set.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            let s = w * 64 + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            best = best.max(row_max.get(s).copied().unwrap_or(0.0));
        }
    }
    best
}

/// [`successor_fold`] compared with `>` from −∞: row maxima are folds from −∞, never NaN, so
/// the two differ only in which of two equal zeros they return, and the chain of comparisons is
/// one instruction long where `f64::max` takes five.
#[inline(always)]
pub(super) fn successor_best(set: &[u64; 4], row_max: &[f64]) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for (w, &word) in set.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            let s = w * 64 + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            // A set's slots are below 256, so with 256 row maxima or more no lookup is out of
            // range and none needs a bounds check.
            let v = match row_max.first_chunk::<256>() {
                Some(all) => all[s & 255],
                None => row_max.get(s).copied().unwrap_or(0.0),
            };
            debug_assert!(!v.is_nan(), "row maximum of state {s} is NaN");
            best = if v > best { v } else { best };
        }
    }
    best
}

/// The actions of a row of up to 8 whose value equals `max`, as a mask: bit `a` for action `a`
/// (0 for longer rows). Compared at the row's fixed width, so that the comparisons need no loop.
pub(crate) fn tie_mask(row: &[f64], max: f64) -> u32 {
    fn at<const N: usize>(row: &[f64], max: f64) -> u32 {
        let Some(row) = row.first_chunk::<N>() else { return 0 };
        row.iter().enumerate().fold(0, |mask, (a, &v)| mask | u32::from(v == max) << a)
    }
    match row.len() {
        1 => at::<1>(row, max),
        2 => at::<2>(row, max),
        3 => at::<3>(row, max),
        4 => at::<4>(row, max),
        5 => at::<5>(row, max),
        6 => at::<6>(row, max),
        7 => at::<7>(row, max),
        8 => at::<8>(row, max),
        _ => 0,
    }
}

/// A row's maximum the way it was always defined: a fold of `f64::max` from −∞ (NaN values are
/// passed over; a row of NaN gives −∞).
pub(super) fn fold_max(row: &[f64]) -> f64 {
    row.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Calls `f(start, end)` on every maximal run of states set in `a` or `b` (runs are cut at word
/// boundaries).
pub(super) fn for_each_run(a: &[u64], b: &[u64], mut f: impl FnMut(usize, usize)) {
    for (w, (x, y)) in a.iter().zip(b).enumerate() {
        let mut bits = x | y;
        while bits != 0 {
            let start = bits.trailing_zeros();
            let end = start + (!(bits >> start)).trailing_zeros();
            f(w * 64 + start as usize, w * 64 + end as usize);
            bits &= u64::MAX.checked_shl(end).unwrap_or(0);
        }
    }
}

/// Copies `source[start..end]` over `target[start..end]` (nothing if out of range).
pub(super) fn copy_range<T: Copy>(target: &mut [T], source: &[T], start: usize, end: usize) {
    if let (Some(t), Some(s)) = (target.get_mut(start..end), source.get(start..end)) {
        t.copy_from_slice(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert, prop_assert_eq, proptest};

    const PALETTE: [f64; 9] = [0.0, -0.0, 1.0, -1.0, 0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2.0];

    proptest! {
        #[test]
        fn the_successor_maximum_is_the_first_then_max_fold(
            set: [u64; 4], thin in 0u32..4, row_max in proptest::collection::vec(0usize..9, 0..300),
        ) {
            // Thinned: sets as sparse as those of taken pairs, and full ones.
            let set = set.map(|w| (0..thin).fold(w, |w, i| w & w.rotate_left(7 + i)));
            let row_max: Vec<f64> = row_max.into_iter().map(|i| PALETTE[i]).collect();
            // As first written: an Option, the first successor's value taken as it is.
            let mut best: Option<f64> = None;
            for s in (0..256).filter(|&s| set[s / 64] & (1 << (s % 64)) != 0) {
                let v = row_max.get(s).copied().unwrap_or(0.0);
                best = Some(best.map_or(v, |b: f64| b.max(v)));
            }
            let (got, want) = (successor_max(&set, &row_max), best.unwrap_or(0.0));
            // Between equal zeros f64::max may return either (see the working memory's tests).
            let same = got.to_bits() == want.to_bits() || (got == 0.0 && want == 0.0) || (got.is_nan() && want.is_nan());
            prop_assert!(same, "{got} {want}");
        }

        #[test]
        fn the_compared_successor_best_is_the_fold_of_row_maxima(
            set: [u64; 4], thin in 0u32..4, row_max in proptest::collection::vec(0usize..9, 0..300),
        ) {
            let set = set.map(|w| (0..thin).fold(w, |w, i| w & w.rotate_left(7 + i)));
            // Row maxima as a table holds them: any number but NaN.
            let row_max: Vec<f64> = row_max.into_iter().map(|i| PALETTE[i]).filter(|v| !v.is_nan()).collect();
            let (got, want) = (successor_best(&set, &row_max), successor_fold(&set, &row_max));
            if set == [0; 4] {
                prop_assert_eq!(got, f64::NEG_INFINITY);
            } else {
                prop_assert!(got.to_bits() == want.to_bits() || (got == 0.0 && want == 0.0), "{got} {want}");
            }
        }

        #[test]
        fn the_tie_mask_marks_the_actions_equal_to_the_maximum(
            row in proptest::collection::vec(0usize..9, 0..12), at_max: bool, other in 0usize..9,
        ) {
            let row: Vec<f64> = row.into_iter().map(|i| PALETTE[i]).collect();
            // The row's own maximum, or any number (NaN too).
            let max = if at_max { fold_max(&row) } else { PALETTE[other] };
            let plain = row.iter().enumerate().filter(|(_, v)| **v == max).fold(0u32, |mask, (a, _)| mask | 1 << a);
            prop_assert_eq!(tie_mask(&row, max), if row.len() <= 8 { plain } else { 0 });
        }

        #[test]
        fn runs_cover_the_states_of_either_set(a: [u64; 2], b: [u64; 2]) {
            let union = [a[0] | b[0], a[1] | b[1]];
            let is_set = |s: usize| union[s / 64] & (1 << (s % 64)) != 0;
            let (mut covered, mut last_end, mut maximal) = ([0u64; 2], 0, true);
            for_each_run(&a, &b, |start, end| {
                maximal &= start >= last_end && start < end && (start % 64 == 0 || !is_set(start - 1));
                maximal &= end % 64 == 0 || !is_set(end);
                (start..end).for_each(|s| covered[s / 64] |= 1 << (s % 64));
                last_end = end;
            });
            prop_assert!(maximal);
            prop_assert_eq!(covered, union);
        }
    }
}
