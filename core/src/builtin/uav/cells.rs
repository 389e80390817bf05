//! What a cell of the grid is to the step rules, computed once per world: whether it holds a
//! depot, the squared distance to the nearest depot in the plane and that depot. A lookup
//! replaces a distance computation per depot; the step itself reads the smaller fuel-low table
//! (`low.rs`), these facts only for a move toward a depot and where that table has no threshold.

/// The facts of one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CellFacts {
    /// The smallest squared distance to a depot in the plane (∞ without depots).
    pub(crate) depot_d2: f64,
    /// The nearest depot, first in depot order on ties (`None` without depots).
    pub(crate) nearest: Option<(i32, i32)>,
    pub(crate) is_depot: bool,
}

/// The facts of every cell, row-major.
#[derive(Clone, Debug)]
pub(crate) struct CellTable {
    width: usize,
    facts: Vec<CellFacts>,
}

impl CellTable {
    pub(crate) fn new(width: usize, height: usize, depots: &[(i32, i32)]) -> Self {
        let mut facts = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                facts.push(plain::facts(depots, x as i32, y as i32));
            }
        }
        Self { width, facts }
    }

    /// The facts of cell (x, y), read at index `y · width + x` in wrapping arithmetic as the
    /// step rules always did (`None` past the table).
    #[inline]
    pub(crate) fn get(&self, x: i32, y: i32) -> Option<&CellFacts> {
        self.at(self.index(x, y))
    }

    /// The index [`Self::get`] reads for cell (x, y).
    #[inline(always)]
    pub(crate) fn index(&self, x: i32, y: i32) -> usize {
        (y as usize).wrapping_mul(self.width).wrapping_add(x as usize)
    }

    /// The facts at index `i` (`None` past the table).
    #[inline(always)]
    pub(crate) fn at(&self, i: usize) -> Option<&CellFacts> {
        self.facts.get(i)
    }

    pub(crate) fn len(&self) -> usize {
        self.facts.len()
    }
}

/// The facts as the rules define them, depot by depot.
mod plain {
    use super::CellFacts;

    pub(super) fn facts(depots: &[(i32, i32)], x: i32, y: i32) -> CellFacts {
        let mut out = CellFacts { depot_d2: f64::INFINITY, nearest: None, is_depot: false };
        for &(dx, dy) in depots {
            let d2 = f64::from((dx - x).pow(2) + (dy - y).pow(2));
            if d2 < out.depot_d2 {
                out.depot_d2 = d2;
                out.nearest = Some((dx, dy));
            }
            out.is_depot |= (dx, dy) == (x, y);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert_eq, proptest};

    proptest! {
        #[test]
        fn the_table_holds_the_depot_by_depot_facts(
            width in 1usize..60, height in 1usize..60,
            depots in proptest::collection::vec((0i32..60, 0i32..60), 0..8),
            x in -2i32..62, y in 0i32..62,
        ) {
            let table = CellTable::new(width, height, &depots);
            let (w, h) = (width as i32, height as i32);
            let on_grid = (0..w).contains(&x) && (0..h).contains(&y);
            let got = table.get(x, y).copied();
            if on_grid {
                prop_assert_eq!(got, Some(plain::facts(&depots, x, y)));
            } else if got.is_some() {
                // Off the grid the index names another cell, as the step rules always read it.
                let i = (y as usize * width).wrapping_add(x as usize);
                prop_assert_eq!(got, Some(plain::facts(&depots, (i % width) as i32, (i / width) as i32)));
            }
        }
    }

    #[test]
    fn ties_go_to_the_first_depot_and_depots_are_marked() {
        let table = CellTable::new(5, 5, &[(4, 0), (0, 0)]);
        let mid = table.get(2, 0).copied();
        assert_eq!(mid, Some(CellFacts { depot_d2: 4.0, nearest: Some((4, 0)), is_depot: false }));
        assert!(table.get(0, 0).is_some_and(|c| c.is_depot && c.depot_d2 == 0.0));
        assert_eq!(table.get(0, 5), None);
        let none = CellTable::new(2, 2, &[]);
        assert_eq!(none.get(1, 1).copied(), Some(CellFacts { depot_d2: f64::INFINITY, nearest: None, is_depot: false }));
    }
}
