//! A UAV's buffer of cells not yet transmitted (REFERENCE-SIM §4): every step appends the UAV's
//! cell, duplicates kept, and its length is part of the state; a transmit reads only which cells
//! it holds. A UAV that stays on its cell appends the same one at every step, so the buffer
//! keeps runs of one cell with their counts: a transmit inserts each run's cell once (the maps
//! are sets) and a settled UAV's steps only add to a count.

/// One cell appended `count` times in a row: 8 bytes, twice a cell's, so that a UAV that moves at
/// every step holds at most twice what a list of its cells would. A count is at most an
/// episode's time steps (`config::MAX_TIME_STEPS`, a million).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    cell: (u16, u16),
    count: u32,
}

/// The cells appended since the buffer was last emptied, in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CellBuffer {
    /// Runs in order, each of a cell other than the one before.
    runs: Vec<Run>,
    /// The cells appended: the runs' counts summed.
    len: usize,
}

impl CellBuffer {
    /// How many cells it holds, duplicates counted.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends `cell`.
    #[inline(always)]
    pub(crate) fn push(&mut self, cell: (u16, u16)) {
        self.push_n(cell, 1);
    }

    /// Appends `cell` `times` times.
    #[inline(always)]
    pub(crate) fn push_n(&mut self, cell: (u16, u16), times: usize) {
        if times == 0 {
            return;
        }
        // A run's count is at most the buffer's length, so a length that fits holds every count.
        debug_assert!(u32::try_from(self.len + times).is_ok(), "{} cells: more than an episode's steps", self.len + times);
        let count = u32::try_from(times).unwrap_or(u32::MAX);
        match self.runs.last_mut() {
            Some(run) if run.cell == cell => run.count = run.count.saturating_add(count),
            _ => self.runs.push(Run { cell, count }),
        }
        self.len += times;
    }

    /// Empties it; the allocation stays for the next cells.
    pub(crate) fn clear(&mut self) {
        self.runs.clear();
        self.len = 0;
    }

    /// Its cells in order, each once for a run of it.
    pub(crate) fn cells(&self) -> impl Iterator<Item = (u16, u16)> + '_ {
        self.runs.iter().map(|run| run.cell)
    }

    /// Every cell it holds, in order, duplicates repeated.
    pub fn to_vec(&self) -> Vec<(u16, u16)> {
        self.runs.iter().flat_map(|run| std::iter::repeat_n(run.cell, run.count as usize)).collect()
    }
}

impl FromIterator<(u16, u16)> for CellBuffer {
    fn from_iter<I: IntoIterator<Item = (u16, u16)>>(cells: I) -> Self {
        let mut buffer = Self::default();
        cells.into_iter().for_each(|cell| buffer.push(cell));
        buffer
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert_eq, proptest};

    proptest! {
        /// The buffer is the list of the cells appended, as a `Vec` keeps them.
        #[test]
        fn runs_are_the_cells_appended(ops in proptest::collection::vec((0u8..4, 0u16..3, 0usize..4), 0..60)) {
            let (mut buffer, mut plain) = (CellBuffer::default(), Vec::new());
            for (op, c, times) in ops {
                let cell = (c, c % 2);
                match op {
                    0 => {
                        buffer.push(cell);
                        plain.push(cell);
                    }
                    1 | 2 => {
                        buffer.push_n(cell, times);
                        plain.extend(std::iter::repeat_n(cell, times));
                    }
                    _ => {
                        buffer.clear();
                        plain.clear();
                    }
                }
                prop_assert_eq!(buffer.len(), plain.len());
                prop_assert_eq!(buffer.is_empty(), plain.is_empty());
                prop_assert_eq!(&buffer.to_vec(), &plain);
                let mut distinct = plain.clone();
                distinct.dedup();
                prop_assert_eq!(buffer.cells().collect::<Vec<_>>(), distinct);
            }
        }
    }

    #[test]
    fn a_run_takes_two_cells_room() {
        assert_eq!(std::mem::size_of::<Run>(), 2 * std::mem::size_of::<(u16, u16)>());
    }

    #[test]
    fn equal_buffers_hold_the_same_cells_in_the_same_order() {
        let of = |cells: &[(u16, u16)]| cells.iter().copied().collect::<CellBuffer>();
        // Same cells and length, other order of the repeats.
        assert_ne!(of(&[(0, 0), (0, 0), (1, 1)]), of(&[(0, 0), (1, 1), (1, 1)]));
        let mut twice = of(&[(0, 0)]);
        twice.push_n((0, 0), 1);
        assert_eq!(twice, of(&[(0, 0), (0, 0)]));
    }
}
