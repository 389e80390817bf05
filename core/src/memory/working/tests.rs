//! The working memory against its rules as first written: the row maximum refolded on every
//! write, copies of whole tables, one `set_value` per action.

use super::*;
use proptest::prelude::{prop_assert_eq, proptest};

/// Values that make ties, NaN and signed zeros common.
const PALETTE: [f64; 10] = [0.0, -0.0, 1.0, -1.0, 0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2.0, 0.5];

/// Everything a table holds, numbers as bits, so that NaN and the sign of zero count.
#[derive(Debug, PartialEq)]
struct Contents {
    actions: Vec<u8>,
    origins: Vec<PairOrigin>,
    values: Vec<u64>,
    row_max: Vec<u64>,
    rewards: Vec<u64>,
    successors: Vec<[u64; 4]>,
    known: usize,
}

/// Bits of a zero of either sign read as +0.0's.
fn unsigned(bits: Vec<u64>) -> Vec<u64> {
    bits.into_iter().map(|b| if b << 1 == 0 { 0 } else { b }).collect()
}

fn contents(wm: &WorkingMemory) -> Contents {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    Contents {
        actions: wm.actions.clone(),
        origins: wm.origins.clone(),
        values: bits(&wm.values),
        row_max: bits(&wm.row_max),
        rewards: bits(&wm.rewards),
        successors: wm.successors.clone(),
        known: wm.known,
    }
}

/// One random write of any kind; `op` picks it, the other numbers its arguments.
fn write(wm: &mut WorkingMemory, (op, s, a, v): (u8, u16, u8, usize)) {
    let states = wm.states() as u16;
    let (s, a) = (StateId(s % states), ActionId(a % wm.num_actions() as u8));
    let v = PALETTE[v % PALETTE.len()];
    match op % 5 {
        0 => wm.set(s, a, PairOrigin::Mutation),
        1 => wm.set_value(s, a, v),
        2 => wm.set_stored_reward(s, a, v),
        3 => wm.link_successor(s, a, StateId((v.to_bits() % u64::from(states)) as u16)),
        _ => wm.set_origin(s, PairOrigin::LongTerm),
    }
}

proptest! {
    #[test]
    fn the_kept_row_maximum_is_the_fold_of_the_row(
        writes in proptest::collection::vec((0u16..4, 0u8..6, 0usize..40, proptest::bool::ANY), 1..200),
    ) {
        // The rule as first written: store, then fold the state's row again. Actions 4 and 5
        // lie outside the rows of 4 actions: such a write lands in the next row, whose
        // maximum it leaves as it was.
        let (mut values, mut row_max) = (vec![0.0f64; 16], vec![0.0f64; 4]);
        let mut wm = WorkingMemory::new(4, 4, TableKind::Values);
        for (s, a, v, palette) in writes {
            let value = if palette { PALETTE[v % PALETTE.len()] } else { v as f64 / 8.0 - 2.0 };
            let (s, a) = (usize::from(s), usize::from(a));
            if let Some(slot) = values.get_mut(s * 4 + a) {
                *slot = value;
                row_max[s] = values[s * 4..s * 4 + 4].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            }
            wm.set_value(StateId(s as u16), ActionId(a as u8), value);
            prop_assert_eq!(contents(&wm).values, values.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
            // Between equal zeros f64::max may return either (two copies of one fold,
            // compiled apart, choose differently), so a zero maximum counts without its sign.
            // No run stores −0.0: values start at +0.0, every write is q + t (−0.0 only for
            // q = −0.0) or a mean of stored values (−0.0 only if all of them are).
            let expected: Vec<u64> = row_max.iter().map(|x| x.to_bits()).collect();
            prop_assert_eq!(unsigned(contents(&wm).row_max), unsigned(expected));
        }
    }

    #[test]
    fn copying_into_a_used_table_gives_the_source(
        kind in 0u8..3,
        source_writes in proptest::collection::vec((0u8..5, 0u16..200, 0u8..8, 0usize..10), 0..60),
        target_writes in proptest::collection::vec((0u8..5, 0u16..200, 0u8..8, 0usize..10), 0..60),
        later in proptest::collection::vec((0u8..5, 0u16..200, 0u8..8, 0usize..10), 0..30),
    ) {
        let kind = [TableKind::Actions, TableKind::Values, TableKind::LinkedValues][usize::from(kind)];
        let fresh = WorkingMemory::new(130, 3, kind);
        let (mut source, mut target) = (fresh.clone(), fresh.clone());
        source_writes.into_iter().for_each(|w| write(&mut source, w));
        target_writes.into_iter().for_each(|w| write(&mut target, w));
        // Untouched states hold a new table's rows.
        for s in (0..130u16).map(StateId) {
            if source.touched[s.index() / 64] & (1 << (s.index() % 64)) == 0 {
                prop_assert_eq!(source.action(s), None);
                prop_assert_eq!(source.values(s), fresh.values(s));
            }
        }
        target.clone_from(&source);
        prop_assert_eq!(contents(&target), contents(&source));
        prop_assert_eq!(&target.touched, &source.touched);
        // And the copy goes on like the source.
        for w in later {
            write(&mut source, w);
            write(&mut target, w);
        }
        prop_assert_eq!(contents(&target), contents(&source));
    }
}

proptest! {
    #[test]
    fn a_row_update_is_a_write_per_action(
        kind in 0u8..3,
        writes in proptest::collection::vec((0u8..5, 0u16..12, 0u8..3, 0usize..10), 0..80),
        updates in proptest::collection::vec(0u16..12, 1..20),
    ) {
        let kind = [TableKind::Actions, TableKind::Values, TableKind::LinkedValues][usize::from(kind)];
        let mut by_row = WorkingMemory::new(12, 3, kind);
        writes.into_iter().for_each(|w| write(&mut by_row, w));
        let mut by_pair = by_row.clone();
        let f = |q: f64, r: f64, m: f64| q + 0.2 * ((0.9 * m + r) - q);
        for s in updates.into_iter().map(StateId) {
            by_row.update_row(s, f);
            for a in (0..3).map(ActionId) {
                let (m, q, r) = (by_pair.max_over_successors(s, a), by_pair.value(s, a), by_pair.stored_reward(s, a));
                by_pair.set_value(s, a, f(q, r, m));
            }
        }
        // Zeros compared without their sign (see the row maximum test).
        let signless = |wm: &WorkingMemory| {
            let c = contents(wm);
            Contents { values: unsigned(c.values), row_max: unsigned(c.row_max), rewards: unsigned(c.rewards), ..c }
        };
        prop_assert_eq!(signless(&by_row), signless(&by_pair));
        prop_assert_eq!(&by_row.touched, &by_pair.touched);
    }
}

#[test]
fn copying_between_shapes_copies_everything() {
    let mut source = WorkingMemory::new(3, 2, TableKind::LinkedValues);
    source.set_value(StateId(2), ActionId(1), 4.0);
    let mut target = WorkingMemory::new(5, 2, TableKind::Actions);
    target.clone_from(&source);
    assert_eq!(target, source);
    assert_eq!(target.max_value(StateId(2)), 4.0);
}

#[test]
fn a_table_knows_only_what_was_set() {
    let mut wm = WorkingMemory::new(4, 2, TableKind::Actions);
    assert!(wm.is_empty());
    wm.set(StateId(2), ActionId(1), PairOrigin::Random);
    wm.set(StateId(2), ActionId(0), PairOrigin::Mutation);
    assert_eq!(wm.len(), 1);
    assert_eq!(wm.action(StateId(2)), Some(ActionId(0)));
    assert_eq!(wm.origin(StateId(2)), Some(PairOrigin::Mutation));
    assert_eq!(wm.action(StateId(1)), None);
    assert_eq!(wm.pair_mask(StateId(2)), 0b01);
    assert_eq!(wm.known_states().collect::<Vec<_>>(), vec![StateId(2)]);
}

#[test]
fn q_tables_pair_is_the_arg_max_set() {
    let mut wm = WorkingMemory::new(2, 3, TableKind::Values);
    wm.set(StateId(0), ActionId(0), PairOrigin::Random);
    for (a, v) in [0.5, 0.1, 0.5].into_iter().enumerate() {
        wm.set_value(StateId(0), ActionId(a as u8), v);
    }
    assert_eq!(wm.max_value(StateId(0)), 0.5);
    assert_eq!(wm.pair_mask(StateId(0)), 0b101);
}

#[test]
fn restoring_a_state_copies_its_whole_row_known_or_not() {
    let mut before = WorkingMemory::new(3, 2, TableKind::Values);
    before.set(StateId(0), ActionId(1), PairOrigin::Random);
    before.set_value(StateId(0), ActionId(1), 0.7);
    let mut after = before.clone();
    after.set_value(StateId(0), ActionId(0), 0.9);
    after.set(StateId(2), ActionId(0), PairOrigin::Random);
    after.restore_state_from(&before, StateId(0));
    after.restore_state_from(&before, StateId(2));
    assert_eq!(after, before);
    assert_eq!(after.len(), 1);
    // A copy made from the restored table holds the restored rows.
    let mut copy = WorkingMemory::new(3, 2, TableKind::Values);
    copy.clone_from(&after);
    assert_eq!(copy, before);
}

/// The successor mask a linked table keeps, as its sets give it.
fn linked_from_sets(wm: &WorkingMemory) -> Vec<u8> {
    let n = wm.num_actions();
    (0..wm.states())
        .map(|s| (0..n.min(8)).filter(|a| wm.successors[s * n + a] != [0; 4]).fold(0, |m, a| m | (1 << a)))
        .collect()
}

proptest! {
    #[test]
    fn the_fast_row_update_is_the_plain_one(
        states in 2u16..300,
        steps in proptest::collection::vec((0u8..9, 0u16..300, 0u8..7, 0usize..10), 1..300),
        alpha_gamma in 0usize..3,
    ) {
        // Rows of 7 actions as the UAV world's, few states (a state often follows itself) or
        // more than a successor set holds (sets then name a state's slot modulo 256).
        let (alpha, gamma) = [(0.2, 0.9), (0.1, 0.95), (1.0, 0.0)][alpha_gamma];
        let f = move |q: f64, r: f64, m: f64| q + alpha * ((gamma * m + r) - q);
        let mut fast = WorkingMemory::new(usize::from(states), 7, TableKind::LinkedValues);
        let mut plain = fast.clone();
        let mut saved = fast.clone();
        for (op, s, a, v) in steps {
            let state = StateId(s % states);
            match op {
                3 => {
                    // A third of the links lead back to the state itself; the pairs of a few
                    // states take most links, so that many have several successors.
                    let state = if v < 5 { StateId(s % states.min(3)) } else { state };
                    let next = if v % 3 == 0 { state } else { StateId((s % states + v as u16) % states) };
                    let action = ActionId(if v < 5 { a % 3 } else { a });
                    fast.link_successor(state, action, next);
                    plain.link_successor(state, action, next);
                }
                0..=4 => {
                    write(&mut fast, (op, s, a, v));
                    write(&mut plain, (op, s, a, v));
                }
                5 | 6 => {
                    let state = if op == 5 { StateId(s % states.min(3)) } else { state };
                    fast.update_row(state, f);
                    plain.update_row_in_order(state, f);
                }
                7 => {
                    // Copies carry the successor mask along.
                    fast.restore_state_from(&saved, state);
                    plain.restore_state_from(&saved, state);
                }
                _ => {
                    saved.clone_from(&fast);
                    fast.clone_from(&plain);
                    plain.clone_from(&saved);
                }
            }
            // Bit for bit: the fast fold may differ from the plain one in a zero's sign, which
            // the update does not pass on (`qlearning::tests`).
            prop_assert_eq!(contents(&fast), contents(&plain));
            prop_assert_eq!(&fast.linked, &linked_from_sets(&fast));
            prop_assert_eq!(&fast.touched, &plain.touched);
        }
    }
}

#[test]
fn a_state_that_follows_itself_sees_its_row_move_within_the_update() {
    let mut wm = WorkingMemory::new(2, 2, TableKind::LinkedValues);
    wm.set_value(StateId(0), ActionId(0), 1.0);
    wm.set_value(StateId(1), ActionId(0), 3.0);
    wm.set_stored_reward(StateId(0), ActionId(0), 2.0);
    // Action 1 of state 0 leads back to state 0 and to state 1.
    wm.link_successor(StateId(0), ActionId(1), StateId(0));
    wm.link_successor(StateId(0), ActionId(1), StateId(1));
    wm.update_row(StateId(0), |q, r, m| q + 0.5 * ((m + r) - q));
    // Q(0, 0) = 1 + 0.5 · (2 − 1) = 1.5, then Q(0, 1) = 0 + 0.5 · max(1.5, 3) = 1.5.
    assert_eq!(wm.values(StateId(0)), &[1.5, 1.5]);
    assert_eq!(wm.max_value(StateId(0)), 1.5);
    wm.update_row(StateId(0), |q, r, m| q + 0.5 * ((m + r) - q));
    // Q(0, 0) = 1.5 + 0.5 · (2 − 1.5) = 1.75, then Q(0, 1) = 1.5 + 0.5 · (3 − 1.5) = 2.25.
    assert_eq!(wm.values(StateId(0)), &[1.75, 2.25]);
    assert_eq!(wm.max_value(StateId(0)), 2.25);
}
