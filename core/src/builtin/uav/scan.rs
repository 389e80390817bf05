//! The search of `moveToClosestUnvisitedCoordinate` for an unvisited cell.
//!
//! Reference rule (REFERENCE-SIM §4): for d = 1, 2, ... collect every cell of the square with
//! columns x-d..=x+d and rows y-d..=y+d-1 (the bottom row y+d is never looked at; when y-d < 0
//! the rows start at 1, so row 0 is skipped) that the UAV's team map does not hold, stop at the
//! first d that finds any and choose uniformly among all of them. The ring rule is the clean
//! alternative: cells at Chebyshev distance exactly d, uniform ties.
//!
//! Every square the search passed without a find holds only visited cells, so at radius d only
//! the cells the square gained since d-1 need looking at: the search costs the area it covers.

use serde::{Deserialize, Serialize};

use super::grid::{CellMap, nth_bit};
use crate::rng::Rng;

/// Which cells the search looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ScanRule {
    /// The reference simulator's square scan, with its skipped rows.
    #[default]
    Reference,
    /// A true nearest-cell search: Chebyshev rings, uniform among the nearest.
    Ring,
}

/// Rows and columns (inclusive) of the square looked at for radius `d`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Square {
    r0: i32,
    r1: i32,
    c0: i32,
    c1: i32,
}

impl Square {
    fn at(rule: ScanRule, x: i32, y: i32, d: i32, width: i32, height: i32) -> Self {
        let (r0, r1) = match rule {
            ScanRule::Reference => (if y - d < 0 { 1 } else { y - d }, (y + d - 1).min(height - 1)),
            ScanRule::Ring => ((y - d).max(0), (y + d).min(height - 1)),
        };
        Self { r0, r1, c0: (x - d).max(0), c1: (x + d).min(width - 1) }
    }

    const EMPTY: Self = Self { r0: 1, r1: 0, c0: 1, c1: 0 };
}

/// A run of cells the square gained over the one before: part of a row or part of a column.
#[derive(Clone, Copy, Debug)]
enum Piece {
    Row { y: usize, c0: usize, c1: usize },
    Column { x: usize, r0: usize, r1: usize },
}

/// Calls `f` on the pieces of `square` that `before` lacks (rows it does not have, then the
/// columns it gained on the rows both have) until `f` returns true.
fn for_new_pieces(square: Square, before: Square, mut f: impl FnMut(Piece) -> bool) {
    let (r0, r1) = (square.r0, square.r1);
    let overlap = before.r0 <= before.r1 && before.c0 <= before.c1;
    let (shared0, shared1) = if overlap { (r0.max(before.r0), r1.min(before.r1)) } else { (1, 0) };
    let row = |y: i32| Piece::Row { y: y as usize, c0: square.c0 as usize, c1: square.c1 as usize };
    if shared0 > shared1 {
        // No row in common: every row is new, and no column piece is left.
        for y in r0..=r1 {
            if f(row(y)) {
                return;
            }
        }
        return;
    }
    // The rows above the shared ones, then those below: the rows of the square in order, less
    // the shared ones, without passing by them.
    for y in (r0..shared0).chain(shared1 + 1..=r1) {
        if f(row(y)) {
            return;
        }
    }
    let left = square.c0..=(before.c0 - 1).min(square.c1);
    let right = (before.c1 + 1).max(square.c0)..=square.c1;
    for x in left.chain(right) {
        if f(Piece::Column { x: x as usize, r0: shared0 as usize, r1: shared1 as usize }) {
            return;
        }
    }
}

/// A row of the first square: its clear cells as a mask of the word whose first column is
/// `base`, and how many they are.
#[derive(Clone, Copy, Debug, Default)]
struct FirstRow {
    y: usize,
    base: usize,
    free: u64,
    count: u32,
}

/// The first square's rows (all new), when there are at most three of them and each is at most
/// three cells within one word (rows past them hold no clear cell): most searches end at radius
/// 1, and this reads each of its rows once. `None` otherwise.
fn first_rows(map: &CellMap, square: Square) -> Option<[FirstRow; 3]> {
    let (r0, r1) = (square.r0, square.r1);
    if square.c0 < 0 || r0 < 0 || r1 - r0 >= 3 || square.c1 - square.c0 >= 3 {
        return None;
    }
    let (c0, c1) = (square.c0 as usize, square.c1 as usize);
    // Set bits among three in a row, counted by table: the baseline x86-64 target has no
    // instruction for a count, and its dozen would be paid on every row of most searches.
    const COUNT_OF_3: [u32; 8] = [0, 1, 1, 2, 1, 2, 2, 3];
    let mut rows = [FirstRow::default(); 3];
    for (slot, y) in rows.iter_mut().zip(r0..=r1) {
        let (base, free) = map.clear_word_in_row(y as usize, c0, c1)?;
        // The mask's bits lie within columns c0..=c1 of its word, at most three from c0 on.
        let count = COUNT_OF_3[(free >> (c0 - base) & 7) as usize];
        debug_assert_eq!(count, free.count_ones());
        *slot = FirstRow { y: y as usize, base, free, count };
    }
    Some(rows)
}

fn clear_cells(map: &CellMap, piece: Piece) -> u32 {
    match piece {
        Piece::Row { y, c0, c1 } => map.clear_in_row(y, c0, c1),
        Piece::Column { x, r0, r1 } => map.clear_in_column(x, r0, r1),
    }
}

/// Chooses an unvisited cell for a UAV at (x, y) with team map `map`; `None` if the search finds
/// none.
pub(crate) fn find_unvisited(
    map: &CellMap,
    rule: ScanRule,
    at: (i32, i32),
    size: (i32, i32),
    rng: &mut Rng,
) -> Option<(i32, i32)> {
    nth_candidate::<true>(map, rule, at, size, |total| rng.below(total))
}

/// The candidate numbered `pick(number of candidates)` of the first square with any; with
/// `FIRST_ROWS`, radius 1 reads its rows at once where [`first_rows`] can.
fn nth_candidate<const FIRST_ROWS: bool>(
    map: &CellMap,
    rule: ScanRule,
    (x, y): (i32, i32),
    (width, height): (i32, i32),
    pick: impl FnOnce(u32) -> u32,
) -> Option<(i32, i32)> {
    let max_radius = 99.max(2 * width.max(height));
    let mut before = Square::EMPTY;
    for d in 1..=max_radius {
        let square = Square::at(rule, x, y, d, width, height);
        if square == before {
            return None;
        }
        if FIRST_ROWS
            && d == 1
            && let Some(rows) = first_rows(map, square)
        {
            let total = rows.iter().map(|r| r.count).sum::<u32>();
            if total == 0 {
                before = square;
                continue;
            }
            let mut k = pick(total);
            for row in rows {
                if k < row.count {
                    return nth_bit(row.free, k).map(|bit| ((row.base + bit) as i32, row.y as i32));
                }
                k -= row.count;
            }
            return None;
        }
        let mut total = 0;
        for_new_pieces(square, before, |piece| {
            total += clear_cells(map, piece);
            false
        });
        if total > 0 {
            let mut k = pick(total);
            let mut found = None;
            for_new_pieces(square, before, |piece| {
                let n = clear_cells(map, piece);
                if k >= n {
                    k -= n;
                    return false;
                }
                found = match piece {
                    Piece::Row { y, c0, c1 } => map.nth_clear_in_row(y, c0, c1, k).map(|c| (c as i32, y as i32)),
                    Piece::Column { x, r0, r1 } => map.nth_clear_in_column(x, r0, r1, k).map(|r| (x as i32, r as i32)),
                };
                true
            });
            return found;
        }
        before = square;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert_eq, proptest};
    use std::collections::{BTreeMap, BTreeSet};

    /// The rule as REFERENCE-SIM §4 states it, cell by cell: the candidates of the first radius
    /// that has any.
    fn naive_candidates(map: &CellMap, rule: ScanRule, (x, y): (i32, i32), (w, h): (i32, i32)) -> BTreeSet<(i32, i32)> {
        for d in 1..=99.max(2 * w.max(h)) {
            let rows = match rule {
                ScanRule::Reference => (if y - d < 0 { 1 } else { y - d })..=(y + d - 1),
                ScanRule::Ring => (y - d)..=(y + d),
            };
            let mut found = BTreeSet::new();
            for r in rows.filter(|&r| (0..h).contains(&r)) {
                for c in ((x - d).max(0))..=((x + d).min(w - 1)) {
                    let on_ring = (c - x).abs().max((r - y).abs()) == d;
                    let looked_at = rule == ScanRule::Reference || on_ring;
                    if looked_at && (c, r) != (x, y) && !map.contains(c as usize, r as usize) {
                        found.insert((c, r));
                    }
                }
            }
            if !found.is_empty() {
                return found;
            }
        }
        BTreeSet::new()
    }

    /// Every candidate the fast search can return, in the order of its pick.
    fn fast_candidates<const FIRST_ROWS: bool>(
        map: &CellMap,
        rule: ScanRule,
        at: (i32, i32),
        size: (i32, i32),
    ) -> Vec<Option<(i32, i32)>> {
        let mut total = 0;
        nth_candidate::<FIRST_ROWS>(map, rule, at, size, |n| {
            total = n;
            0
        });
        (0..total).map(|k| nth_candidate::<FIRST_ROWS>(map, rule, at, size, |_| k)).collect()
    }

    proptest! {
        #[test]
        fn the_fast_search_offers_exactly_the_rule_s_candidates(
            w in 1i32..70, h in 1i32..70, fill in 0.0f64..1.0, seed: u64, ring: bool,
            px in 0.0f64..1.0, py in 0.0f64..1.0,
        ) {
            let rule = if ring { ScanRule::Ring } else { ScanRule::Reference };
            let at = (((w as f64) * px) as i32 % w, ((h as f64) * py) as i32 % h);
            let mut map = CellMap::new(w as usize, h as usize);
            let mut rng = Rng::from_seed(seed);
            for x in 0..w as usize {
                for y in 0..h as usize {
                    if rng.unit() < fill {
                        map.insert(x, y);
                    }
                }
            }
            map.insert(at.0 as usize, at.1 as usize);
            let fast = fast_candidates::<true>(&map, rule, at, (w, h));
            // Radius 1 read row by row names the cell the pieces name, pick by pick.
            prop_assert_eq!(&fast, &fast_candidates::<false>(&map, rule, at, (w, h)));
            let offered: BTreeSet<(i32, i32)> = fast.iter().map(|c| c.expect("every pick names a cell")).collect();
            prop_assert_eq!(offered.len(), fast.len());
            prop_assert_eq!(offered, naive_candidates(&map, rule, at, (w, h)));
        }
    }

    fn frequencies(rule: ScanRule, at: (i32, i32), marked: &[(usize, usize)]) -> BTreeMap<(i32, i32), u32> {
        let mut map = CellMap::new(50, 50);
        map.insert(at.0 as usize, at.1 as usize);
        for &(cx, cy) in marked {
            map.insert(cx, cy);
        }
        let mut rng = Rng::from_seed(1);
        let mut out = BTreeMap::new();
        for _ in 0..3000 {
            *out.entry(find_unvisited(&map, rule, at, (50, 50), &mut rng).unwrap()).or_insert(0) += 1;
        }
        out
    }

    fn cells(f: &BTreeMap<(i32, i32), u32>) -> Vec<(i32, i32)> {
        f.keys().copied().collect()
    }

    #[test]
    fn reference_scan_candidate_sets() {
        // REFERENCE-SIM §12 fact 10.
        assert_eq!(cells(&frequencies(ScanRule::Reference, (0, 0), &[])), vec![(0, 1), (1, 1), (2, 1)]);
        assert_eq!(
            cells(&frequencies(ScanRule::Reference, (25, 0), &[])),
            (23..=27).map(|c| (c, 1)).collect::<Vec<_>>()
        );
        assert_eq!(
            cells(&frequencies(ScanRule::Reference, (25, 1), &[])),
            vec![(24, 0), (24, 1), (25, 0), (26, 0), (26, 1)]
        );
        assert_eq!(cells(&frequencies(ScanRule::Reference, (0, 25), &[])), vec![(0, 24), (1, 24), (1, 25)]);
        assert_eq!(cells(&frequencies(ScanRule::Reference, (49, 49), &[])), vec![(48, 48), (48, 49), (49, 48)]);
    }

    #[test]
    fn reference_scan_chooses_uniformly() {
        for (cell, n) in frequencies(ScanRule::Reference, (0, 0), &[]) {
            assert!((850..1150).contains(&n), "{cell:?} chosen {n} of 3000");
        }
    }

    #[test]
    fn a_finished_square_widens_and_finds_the_next_cells() {
        // Everything at radius 1 of (10,10) is visited: radius 2 is searched, its new cells only.
        let mut marked = vec![];
        for c in 9..=11 {
            for r in 9..=10 {
                marked.push((c, r));
            }
        }
        let found = cells(&frequencies(ScanRule::Reference, (10, 10), &marked));
        assert!(found.iter().all(|&(c, r)| (8..=12).contains(&c) && (8..=11).contains(&r)));
        assert!(found.contains(&(8, 8)) && found.contains(&(12, 11)) && !found.contains(&(10, 12)));
        assert_eq!(found.len(), 5 * 4 - 6);
    }

    #[test]
    fn ring_scan_finds_only_the_nearest_ring() {
        assert_eq!(cells(&frequencies(ScanRule::Ring, (0, 0), &[])), vec![(0, 1), (1, 0), (1, 1)]);
        let found = cells(&frequencies(ScanRule::Ring, (25, 25), &[]));
        assert_eq!(found.len(), 8);
    }

    #[test]
    fn a_full_map_has_nothing_to_find() {
        let mut map = CellMap::new(5, 5);
        for x in 0..5 {
            for y in 0..5 {
                map.insert(x, y);
            }
        }
        let mut rng = Rng::from_seed(3);
        assert_eq!(find_unvisited(&map, ScanRule::Reference, (2, 2), (5, 5), &mut rng), None);
        assert_eq!(find_unvisited(&map, ScanRule::Ring, (2, 2), (5, 5), &mut rng), None);
    }
}
