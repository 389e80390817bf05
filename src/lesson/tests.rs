//! Lessons as files: the built-in ones load, a malformed one is one clear error.
use super::*;

#[test]
fn the_built_in_lessons_parse() {
    for (name, _) in BUILTIN_LESSONS {
        let lesson = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(lesson.name, name);
    }
}

#[test]
fn a_malformed_lesson_is_one_clear_error() {
    let e = parse(
        r#"{"name": "x", "title": "t", "run": {"scenario": "lotz-8"}, "steps": [{"when": "soon", "say": "a"}]}"#,
        "l.json",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("l.json: steps[0].when"), "{e}");
    let e = parse(r#"{"name": "x", "title": "t", "run": {"scenario": "lotz-8"}, "steps": [{"when": {"optimum": "nope"}, "say": "a"}]}"#, "l.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("steps[0].when: unknown subtask \"nope\"; allowed: lo, tz, lotz"), "{e}");
    let e = parse(r#"{"name": "x", "title": "t", "run": {"scenario": "lotz-8"}, "steps": [], "extra": 1}"#, "l.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("extra"), "{e}");
    let bad = |claim: &str| {
        let text = format!(
            r#"{{"name": "x", "title": "t", "run": {{"scenario": "lotz-8"}}, "steps": [{{"when": "now", "say": "a", "expect": ["{claim}"]}}]}}"#
        );
        parse(&text, "l.json").unwrap_err().to_string()
    };
    assert!(bad("lo == 8 now").contains("steps[0].expect[0]: \"lo == 8 now\" must be three words"));
    assert!(bad("refuel < 1").contains("steps[0].expect[0]: unknown subtask \"refuel\""));
    assert!(bad("q.seeds:1-3.prior-rate < 1").contains("steps[0].expect[0]: prior draws and the equations read"));
    assert!(bad("seeds:5-1.lo == 1").contains("steps[0].expect[0]: \"seeds:5-1\" must be seeds:FROM-TO"));
    assert!(bad("lo == cll.refuel").contains("steps[0].expect[0]: unknown subtask \"refuel\""));
    let field = |field: &str| {
        let text = format!(
            r#"{{"name": "x", "title": "t", "run": {{"scenario": "lotz-8"}}, "steps": [{{"when": "now", "say": "a", {field}}}]}}"#
        );
        parse(&text, "l.json").map(|_| ()).map_err(|e| e.to_string())
    };
    assert_eq!(
        field(r#""focus": "Wrld""#).unwrap_err(),
        "l.json: steps[0].focus: unknown panel \"Wrld\"; allowed: World, Agents, Working memory, Long-term memory, Layer ends, Scores"
    );
    assert_eq!(field(r#""focus": "Working memory", "rows": [0, 7]"#), Ok(()));
    assert_eq!(
        field(r#""rows": [3, 8]"#).unwrap_err(),
        "l.json: steps[0].rows[1]: state 8 does not exist; the run has states 0 to 7"
    );
    assert!(field(r#""ask": " ""#).unwrap_err().starts_with("l.json: steps[0].ask: must not be empty"));
    assert_eq!(field(r#""ask": "What happens to LO?""#), Ok(()));
}
