//! Grid geometry and cell bitmaps (row-major, 64 cells a word), the flat structures of the
//! per-step loop.

/// A set of grid cells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bitmap {
    words_per_row: usize,
    words: Vec<u64>,
}

impl Bitmap {
    pub(crate) fn new(width: usize, height: usize) -> Self {
        let words_per_row = width.div_ceil(64).max(1);
        Self { words_per_row, words: vec![0; words_per_row * height] }
    }

    pub(crate) fn clear(&mut self) {
        self.words.fill(0);
    }

    /// How many rows the set has.
    fn rows(&self) -> usize {
        self.words.len() / self.words_per_row
    }

    /// Sets a cell; returns true if it was not set before.
    pub(crate) fn insert(&mut self, x: usize, y: usize) -> bool {
        let i = y * self.words_per_row + x / 64;
        let bit = 1u64 << (x % 64);
        match self.words.get_mut(i) {
            Some(w) => {
                let new = *w & bit == 0;
                *w |= bit;
                new
            }
            None => false,
        }
    }

    pub fn contains(&self, x: usize, y: usize) -> bool {
        self.words.get(y * self.words_per_row + x / 64).is_some_and(|w| w & (1u64 << (x % 64)) != 0)
    }

    /// Cells not in the set on row `y` between columns `c0` and `c1` inclusive.
    pub(crate) fn count_clear(&self, y: usize, c0: usize, c1: usize) -> u32 {
        if let Some(free) = self.clear_in_one_word(y, c0, c1) {
            // Most segments a search looks at are all visited, and without a popcnt instruction
            // (the baseline x86-64 target) a count takes a dozen.
            return if free == 0 { 0 } else { free.count_ones() };
        }
        let mut count = 0;
        self.for_clear_words(y, c0, c1, |_, free| {
            count += free.count_ones();
            false
        });
        count
    }

    /// The column of the `k`-th (0-based) cell not in the set on row `y` in `c0..=c1`.
    pub(crate) fn nth_clear(&self, y: usize, c0: usize, c1: usize, mut k: u32) -> Option<usize> {
        if let Some(free) = self.clear_in_one_word(y, c0, c1) {
            return nth_bit(free, k).map(|bit| c0 / 64 * 64 + bit);
        }
        let mut found = None;
        self.for_clear_words(y, c0, c1, |base, free| {
            let n = free.count_ones();
            if k >= n {
                k -= n;
                return false;
            }
            found = nth_bit(free, k).map(|bit| base + bit);
            true
        });
        found
    }

    /// The clear cells of a segment that lies within one word (most do: a grid up to 64 wide has
    /// one word a row), as a mask of that word; `None` for an empty or a wider segment.
    fn clear_in_one_word(&self, y: usize, c0: usize, c1: usize) -> Option<u64> {
        if c0 > c1 || c0 / 64 != c1 / 64 {
            return None;
        }
        let mask = (u64::MAX >> (63 - c1 % 64)) & (u64::MAX << (c0 % 64));
        let word = self.words.get(y * self.words_per_row + c0 / 64).copied().unwrap_or(u64::MAX);
        Some(!word & mask)
    }

    /// Calls `f(first column of the word, mask of clear cells in range)` word by word until it
    /// returns true.
    fn for_clear_words(&self, y: usize, c0: usize, c1: usize, mut f: impl FnMut(usize, u64) -> bool) {
        if c0 > c1 {
            return;
        }
        let row = y * self.words_per_row;
        for wi in c0 / 64..=c1 / 64 {
            let base = wi * 64;
            let lo = c0.max(base) - base;
            let hi = c1.min(base + 63) - base;
            let mask = (u64::MAX >> (63 - hi)) & (u64::MAX << lo);
            let word = self.words.get(row + wi).copied().unwrap_or(u64::MAX);
            if f(base, !word & mask) {
                return;
            }
        }
    }
}

/// The position of the `k`-th (0-based) set bit of `bits`.
pub(crate) fn nth_bit(mut bits: u64, k: u32) -> Option<usize> {
    for _ in 0..k {
        if bits == 0 {
            return None;
        }
        bits &= bits - 1;
    }
    (bits != 0).then(|| bits.trailing_zeros() as usize)
}

/// A set of cells kept both by rows and by columns, so that a search can count the unvisited
/// cells of a row segment or of a column segment with a few word operations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellMap {
    rows: Bitmap,
    /// Transposed: "row" x holds column x.
    cols: Bitmap,
}

impl CellMap {
    pub(crate) fn new(width: usize, height: usize) -> Self {
        Self { rows: Bitmap::new(width, height), cols: Bitmap::new(height, width) }
    }

    pub(crate) fn clear(&mut self) {
        self.rows.clear();
        self.cols.clear();
    }

    pub(crate) fn insert(&mut self, x: usize, y: usize) {
        // Both sets, whether the cell was new or not (setting a bit twice keeps it): a cell on
        // the grid has one bit in each, and whether it is new is not predictable.
        debug_assert!(x < self.cols.rows() && y < self.rows.rows(), "({x}, {y}) is off the map");
        self.rows.insert(x, y);
        self.cols.insert(y, x);
    }

    /// [`Self::insert`] of every cell of `cells`, in a loop of its own.
    pub(crate) fn insert_all(&mut self, cells: impl IntoIterator<Item = (u16, u16)>) {
        let (row_words, col_words) = (self.rows.words_per_row, self.cols.words_per_row);
        // Slices in locals: the words' addresses are not read again after each write.
        let (rows, cols) = (self.rows.words.as_mut_slice(), self.cols.words.as_mut_slice());
        for (x, y) in cells {
            let (x, y) = (usize::from(x), usize::from(y));
            if let Some(w) = rows.get_mut(y * row_words + x / 64) {
                *w |= 1 << (x % 64);
            }
            if let Some(w) = cols.get_mut(x * col_words + y / 64) {
                *w |= 1 << (y % 64);
            }
        }
    }

    pub fn contains(&self, x: usize, y: usize) -> bool {
        self.rows.contains(x, y)
    }

    /// Cells not in the set on row `y`, columns `c0..=c1`.
    pub(crate) fn clear_in_row(&self, y: usize, c0: usize, c1: usize) -> u32 {
        self.rows.count_clear(y, c0, c1)
    }

    /// Cells not in the set in column `x`, rows `r0..=r1`.
    pub(crate) fn clear_in_column(&self, x: usize, r0: usize, r1: usize) -> u32 {
        self.cols.count_clear(x, r0, r1)
    }

    /// The clear cells of a row segment that lies within one word: the word's first column and
    /// the mask of those cells in it (`None` for an empty or a wider segment).
    #[inline]
    pub(crate) fn clear_word_in_row(&self, y: usize, c0: usize, c1: usize) -> Option<(usize, u64)> {
        self.rows.clear_in_one_word(y, c0, c1).map(|free| (c0 / 64 * 64, free))
    }

    /// The `k`-th clear cell of a row segment: its column.
    pub(crate) fn nth_clear_in_row(&self, y: usize, c0: usize, c1: usize, k: u32) -> Option<usize> {
        self.rows.nth_clear(y, c0, c1, k)
    }

    /// The `k`-th clear cell of a column segment: its row.
    pub(crate) fn nth_clear_in_column(&self, x: usize, r0: usize, r1: usize, k: u32) -> Option<usize> {
        self.cols.nth_clear(x, r0, r1, k)
    }
}

/// One step toward a point: each coordinate moves by the sign of its difference (8-neighbourhood).
pub(crate) fn step_toward(x: i32, y: i32, tx: i32, ty: i32) -> (i32, i32) {
    (x + (tx - x).signum(), y + (ty - y).signum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert_eq, proptest};

    proptest! {
        #[test]
        fn counts_and_picks_match_a_cell_by_cell_reading(
            width in 1usize..200, height in 1usize..4, cells in proptest::collection::vec((0usize..200, 0usize..4), 0..300),
            y in 0usize..5, c0 in 0usize..210, len in 0usize..140,
        ) {
            let mut b = Bitmap::new(width, height);
            for (x, row) in cells {
                if x < width && row < height {
                    b.insert(x, row);
                }
            }
            // An empty segment now and then (c1 < c0).
            let c1 = if len % 7 == 6 && c0 > 0 { c0 - 1 } else { c0 + len };
            // Cell by cell: rows past the map read as full, columns past its width as clear
            // while their word is stored (the word reading of the bitmap).
            let clear: Vec<usize> = (c0..=c1.max(c0)).filter(|&x| {
                let word = b.words.get(y * b.words_per_row + x / 64).copied().unwrap_or(u64::MAX);
                c1 >= c0 && word & (1 << (x % 64)) == 0
            }).collect();
            prop_assert_eq!(b.count_clear(y, c0, c1) as usize, clear.len());
            for k in 0..=clear.len() as u32 {
                prop_assert_eq!(b.nth_clear(y, c0, c1, k), clear.get(k as usize).copied());
            }
            prop_assert_eq!(b.nth_clear(y, c0, c1, u32::MAX), None);
        }
    }

    proptest! {
        #[test]
        fn inserting_a_buffer_at_once_is_inserting_its_cells_one_by_one(
            width in 1usize..140, height in 1usize..70, seed: u64, len in 0usize..40,
        ) {
            let mut rng = crate::rng::Rng::from_seed(seed);
            let cells: Vec<(u16, u16)> = (0..len)
                .map(|_| (rng.below(width as u32) as u16, rng.below(height as u32) as u16))
                .collect();
            let mut start = CellMap::new(width, height);
            let mut set = std::collections::BTreeSet::new();
            for _ in 0..len / 2 {
                let (x, y) = (rng.below(width as u32) as usize, rng.below(height as u32) as usize);
                start.insert(x, y);
                set.insert((x, y));
            }
            let (mut at_once, mut one_by_one) = (start.clone(), start);
            at_once.insert_all(cells.iter().copied());
            for &(x, y) in &cells {
                one_by_one.insert(usize::from(x), usize::from(y));
                set.insert((usize::from(x), usize::from(y)));
            }
            prop_assert_eq!(&at_once, &one_by_one);
            // Both the rows and the transposed columns hold exactly the cells inserted.
            for x in 0..width {
                let in_column = set.iter().filter(|&&(cx, _)| cx == x).count();
                prop_assert_eq!(at_once.clear_in_column(x, 0, height - 1) as usize, height - in_column);
                for y in 0..height {
                    prop_assert_eq!(at_once.contains(x, y), set.contains(&(x, y)));
                }
            }
        }
    }

    #[test]
    fn counts_and_finds_clear_cells_across_words() {
        let mut b = Bitmap::new(100, 3);
        assert!(b.insert(3, 1));
        assert!(!b.insert(3, 1));
        b.insert(70, 1);
        assert_eq!(b.count_clear(1, 0, 99), 98);
        assert_eq!(b.count_clear(1, 3, 3), 0);
        assert_eq!(b.nth_clear(1, 0, 99, 3), Some(4));
        assert_eq!(b.nth_clear(1, 60, 99, 10), Some(71));
        assert_eq!(b.nth_clear(1, 0, 99, 98), None);
        assert!(b.contains(70, 1) && !b.contains(70, 0));
    }
}
