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

use super::grid::Bitmap;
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

    fn has_row(&self, r: i32) -> bool {
        self.r0 <= r && r <= self.r1
    }
}

/// The column segments of row `r` that `square` has and `before` has not.
fn new_segments(square: Square, before: Square, r: i32) -> [(i32, i32); 2] {
    if before.has_row(r) && before.c0 <= before.c1 {
        [(square.c0, before.c0 - 1), (before.c1 + 1, square.c1)]
    } else {
        [(square.c0, square.c1), (1, 0)]
    }
}

/// Chooses an unvisited cell for a UAV at (x, y) with team map `map`; `None` if the search finds
/// none.
pub fn find_unvisited(
    map: &Bitmap,
    rule: ScanRule,
    (x, y): (i32, i32),
    (width, height): (i32, i32),
    rng: &mut Rng,
) -> Option<(i32, i32)> {
    let max_radius = 99.max(2 * width.max(height));
    let mut before = Square::EMPTY;
    for d in 1..=max_radius {
        let square = Square::at(rule, x, y, d, width, height);
        if square == before {
            return None;
        }
        let count_row = |r: i32| -> u32 {
            new_segments(square, before, r)
                .iter()
                .filter(|(a, b)| a <= b)
                .map(|&(a, b)| map.count_clear(r as usize, a as usize, b as usize))
                .sum()
        };
        let total: u32 = (square.r0..=square.r1).map(count_row).sum();
        if total > 0 {
            let mut k = rng.below(total);
            for r in square.r0..=square.r1 {
                for (a, b) in new_segments(square, before, r).into_iter().filter(|(a, b)| a <= b) {
                    let n = map.count_clear(r as usize, a as usize, b as usize);
                    if k < n {
                        return map.nth_clear(r as usize, a as usize, b as usize, k).map(|c| (c as i32, r));
                    }
                    k -= n;
                }
            }
            return None;
        }
        before = square;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn frequencies(rule: ScanRule, at: (i32, i32), marked: &[(usize, usize)]) -> BTreeMap<(i32, i32), u32> {
        let mut map = Bitmap::new(50, 50);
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
        let mut map = Bitmap::new(5, 5);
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
