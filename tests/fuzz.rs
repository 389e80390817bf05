// A test binary of its own: a `#[global_allocator]` is the whole process's, so in the shared
// binary (tests/it) its cap would hold every other test too, and its abort would end them all.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Property tests over what comes from outside: batch records and replay scripts, mangled at
//! random, are read without a panic and without any one allocation above a cap (a global
//! allocator that refuses larger ones, so the process aborts on the first, naming its size).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::OnceLock;

use proptest::prelude::*;

/// The largest single allocation allowed: far above what a valid record or script needs (a
/// `lotz-8` record decodes to kilobytes), far below what a lying count would ask.
const CAP: usize = 256 << 20;

struct Capped;

unsafe impl GlobalAlloc for Capped {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > CAP { std::ptr::null_mut() } else { unsafe { System.alloc(layout) } }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > CAP { std::ptr::null_mut() } else { unsafe { System.realloc(ptr, layout, new_size) } }
    }
}

#[global_allocator]
static ALLOCATOR: Capped = Capped;

/// One real record line of a small run, to mangle.
fn record_line() -> &'static str {
    static LINE: OnceLock<String> = OnceLock::new();
    LINE.get_or_init(|| {
        let scenario = cll_lab::builtin::open("lotz-8", &Default::default()).unwrap();
        let mut lab = cll_lab::lab::Lab::new(scenario).unwrap();
        lab.run_to_end();
        cll_lab::experiment::record::BatchRecord::of(&lab, 0, 1, 1).to_line().unwrap()
    })
}

/// Numbers a hostile line would put where a count goes.
fn extreme() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e15".to_string()),
        Just("18446744073709551615".to_string()),
        Just("4294967295".to_string()),
        Just("null".to_string()),
        Just("\"\"".to_string()),
        any::<u64>().prop_map(|n| n.to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
    ]
}

/// Every number of the line, as byte ranges.
fn numbers(line: &str) -> Vec<(usize, usize)> {
    let bytes = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() && i > 0 && matches!(bytes[i - 1], b':' | b',' | b'[') {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e' | b'-')) {
                i += 1;
            }
            out.push((start, i));
        }
        i += 1;
    }
    out
}

/// A record and everything a reader does with it: checked, its curve decoded, reported beside
/// the real record in every format.
fn read(line: &str) {
    use cll_lab::experiment::record::{BatchRecord, Sourced};
    if let Ok(record) = BatchRecord::from_line(line) {
        let _ = record.curve.decode();
        let real = BatchRecord::from_line(record_line()).unwrap();
        let sourced = |record, line| Sourced { file: "fuzz.jsonl".into(), line, record };
        let report = cll_lab::experiment::report::build(&[sourced(real, 1), sourced(record, 2)]);
        let _ = (report.to_markdown(), report.to_csv(), serde_json::to_string(&report));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn a_record_with_any_number_replaced_is_read_without_panic(picks in prop::collection::vec((any::<prop::sample::Index>(), extreme()), 1..4)) {
        let mut line = record_line().to_string();
        for (index, value) in picks {
            let spots = numbers(&line);
            let (start, end) = spots[index.index(spots.len())];
            line.replace_range(start..end, &value);
        }
        read(&line);
    }

    #[test]
    fn a_record_cut_or_spliced_anywhere_is_read_without_panic(cut in any::<prop::sample::Index>(), junk in "\\PC{0,20}") {
        let line = record_line();
        let at = cut.index(line.len());
        let at = (0..=at).rev().find(|&i| line.is_char_boundary(i)).unwrap_or(0);
        read(&line[..at]);
        read(&format!("{}{junk}{}", &line[..at], &line[at..]));
    }

    #[test]
    fn any_replay_script_is_parsed_without_panic(lines in prop::collection::vec(script_line(), 0..30)) {
        let _ = cll_lab::replay::script::parse(&lines.join("\n"), "fuzz.replay");
    }
}

/// Lines of a replay script: its commands with arguments good and bad, and noise.
fn script_line() -> impl Strategy<Value = String> {
    let command = prop_oneof![
        Just("scenario"),
        Just("size"),
        Just("step"),
        Just("finish-episode"),
        Just("finish-layer"),
        Just("jump"),
        Just("snapshot"),
        Just("quit"),
        Just("press"),
        Just("back-step"),
        Just("memory"),
        Just("seed"),
        Just("learner"),
        Just("episodes"),
        Just("#"),
        Just(""),
    ];
    let argument = prop_oneof![
        Just(String::new()),
        Just("lotz-8".to_string()),
        Just("80x24".to_string()),
        Just("0x0".to_string()),
        Just("65535x65535".to_string()),
        Just("99999999999999999999".to_string()),
        any::<u32>().prop_map(|n| n.to_string()),
        "\\PC{0,12}",
    ];
    (command, argument).prop_map(|(c, a)| format!("{c} {a}"))
}
