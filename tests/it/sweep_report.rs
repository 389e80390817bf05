#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `cll report` over a sweep: a sweep folder reads as its files, points are conditions named by
//! their settings, the sweep table carries the report's statistics (each CLL point against its
//! LL reference, paired on run seed), the continual-learning metrics are reported, and the
//! stability–plasticity figure draws one line per learner with LL as a reference.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn ok(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cll")).args(args).output().unwrap();
    assert!(out.status.success(), "cll {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).unwrap()
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cll-sweep-report-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A 2 × 2 sweep of uav-quick (T × learner, 4 runs of 5 episodes a layer) and the LL batches of
/// both learners beside it.
fn uav_sweep(d: &Path) -> (PathBuf, [PathBuf; 2]) {
    let sweep = d.join("t-sweep");
    let common = ["--runs", "4", "--episodes", "5"];
    let mut args = vec!["sweep", "uav-quick", "--grid", "ltm_probability=0,1", "--grid", "learner=ea,q"];
    args.extend(common);
    args.extend(["--out", s(&sweep)]);
    ok(&args);
    let ll = [d.join("ea-ll.jsonl"), d.join("q-ll.jsonl")];
    for (learner, file) in ["ea", "q"].iter().zip(&ll) {
        let mut args = vec!["batch", "uav-quick", "--learner", learner, "--memory", "ll"];
        args.extend(common);
        args.extend(["--out", s(file)]);
        ok(&args);
    }
    (sweep, ll)
}

#[test]
fn a_sweep_folder_reports_its_points_by_their_settings_against_ll() {
    let d = dir("uav");
    let (sweep, [ea_ll, q_ll]) = uav_sweep(&d);
    let report = json(&["report", s(&sweep), s(&ea_ll), s(&q_ll), "--format", "json"]);

    // Four points and two LL batches: six conditions, the points told apart by T alone.
    let conditions = report["conditions"].as_array().unwrap();
    let labels: Vec<String> = conditions
        .iter()
        .map(|c| {
            let name = format!("{} {}", c["condition"]["learner"], c["condition"]["memory"]);
            match c["condition"]["distinguished_by"].as_str() {
                Some(d) => format!("{name} [{d}]"),
                None => name,
            }
        })
        .collect();
    assert_eq!(
        labels,
        [
            r#""ea" "cll" [ltm_probability=0]"#,
            r#""ea" "cll" [ltm_probability=1]"#,
            r#""ea" "ll""#,
            r#""q" "cll" [ltm_probability=0]"#,
            r#""q" "cll" [ltm_probability=1]"#,
            r#""q" "ll""#,
        ]
    );
    assert_eq!(conditions[1]["condition"]["settings"], serde_json::json!(["ltm_probability=1", "learner=ea"]));

    let sweep_section = &report["sweep"];
    assert_eq!(
        sweep_section["axes"],
        serde_json::json!([
            {"path": "ltm_probability", "values": ["0", "1"], "numeric": true},
            {"path": "learner", "values": ["ea", "q"], "numeric": false}
        ])
    );
    let rows = sweep_section["rows"].as_array().unwrap();
    let settings: Vec<String> = rows.iter().map(|r| r["settings"].to_string()).collect();
    assert_eq!(
        settings,
        [
            r#"["ltm_probability=0","learner=ea"]"#,
            r#"["ltm_probability=0","learner=q"]"#,
            r#"["ltm_probability=1","learner=ea"]"#,
            r#"["ltm_probability=1","learner=q"]"#,
            "[]",
            "[]",
        ],
        "grid order, then the conditions without the settings"
    );
    for row in &rows[..4] {
        assert_eq!(row["runs"], 4);
        assert_eq!(row["reference"]["memory"], "ll", "{row}");
        assert_eq!(row["reference"]["learner"], row["condition"]["learner"]);
        for measure in ["final_against_reference", "mfm_even_against_reference"] {
            assert_eq!(row[measure]["design"], "paired_on_run_seed", "{measure}: {row}");
        }
        let (mean, low, high) =
            (&row["final_scores"]["runs_mean"], &row["final_mean_95"]["low"], &row["final_mean_95"]["high"]);
        assert!(low.as_f64() <= mean.as_f64() && mean.as_f64() <= high.as_f64(), "{row}");
        let at_end: Vec<&str> = row["at_end"].as_array().unwrap().iter().map(|p| p[0].as_str().unwrap()).collect();
        assert_eq!(at_end, ["refuel", "takeoff_survey", "survey"], "training order");
    }
    // The comparison in the table is the report's own, Holm p included.
    let q_t1 = &rows[3];
    let test = report["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["measure"] == "final task" && c["a"] == q_t1["condition"])
        .unwrap();
    let headline = test["tests"].as_array().unwrap().iter().find(|t| t["headline"] == true).unwrap();
    assert_eq!(q_t1["final_against_reference"]["p_holm"], headline["p_holm"]);
    assert_eq!(q_t1["final_against_reference"]["mean_difference"], test["mean_difference"]);
    assert!(rows[4]["reference"].is_null() && rows[4]["final_against_reference"].is_null());

    // The continual-learning metrics of a condition are those of its runs.
    let records: Vec<Value> =
        std::fs::read_to_string(&q_ll).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let acc: f64 = records.iter().map(|r| r["continual"]["average_accuracy"].as_f64().unwrap()).sum::<f64>() / 4.0;
    let reported = conditions[5]["continual"]["average_accuracy"]["runs_mean"].as_f64().unwrap();
    assert!((reported - acc).abs() < 1e-12, "{reported} against {acc}");
    assert_eq!(conditions[5]["continual"]["forgetting"].as_array().unwrap().len(), 2, "every layer but the last");

    // The folder reads as its point files; Markdown names points by settings, never by hash.
    let points: Vec<String> = (1..=4).map(|k| s(&sweep.join(format!("point-{k}.jsonl"))).to_string()).collect();
    let mut by_files = vec!["report"];
    by_files.extend(points.iter().map(String::as_str));
    by_files.extend([s(&ea_ll), s(&q_ll)]);
    let md = ok(&by_files);
    assert_eq!(md, ok(&["report", s(&sweep), s(&ea_ll), s(&q_ll)]));
    assert!(!md.contains("scenario hash"), "{md}");
    assert!(md.contains("### uav-quick q cll paper [ltm_probability=1] (4 runs)"), "{md}");
    assert!(md.contains("## Continual-learning metrics"), "{md}");
    assert!(
        md.contains("| settings | condition | runs | final task | 95 % | against LL | test | MFM-Even per run |"),
        "{md}"
    );
    assert!(md.contains("| ltm_probability=1 learner=q | uav-quick q cll paper | 4 | survey "), "{md}");
    let csv = ok(&["report", s(&sweep), s(&ea_ll), s(&q_ll), "--format", "csv"]);
    assert!(
        csv.contains("\nsweep,uav-quick q cll paper [ltm_probability=1],,survey,final_against_ll_mean_difference,")
    );
    assert!(csv.contains("\ncontinual,uav-quick q ll paper,,,average_accuracy_runs_mean,"));

    // A single batch is no sweep.
    let alone = json(&["report", s(&q_ll), "--format", "json"]);
    assert!(alone.get("sweep").is_none(), "{alone}");
    assert!(!ok(&["report", s(&q_ll)]).contains("## Sweep"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Every `<polyline>` of an SVG drawn with width 2 left of the legend column, as (colour,
/// opacity, points).
/// `cll report INPUTS --figures FIGURES` and its figure against T.
fn t_figure(inputs: &[&str], figures: &Path) -> String {
    let mut args = vec!["report"];
    args.extend(inputs);
    args.extend(["--figures", s(figures)]);
    ok(&args);
    std::fs::read_to_string(figures.join("stability-plasticity_ltm_probability.svg")).unwrap()
}

fn plotted_lines(svg: &str) -> Vec<(String, String, usize)> {
    let attr = |tag: &str, name: &str| -> String {
        let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[start..].split('"').next().unwrap().to_string()
    };
    svg.split("<polyline")
        .skip(1)
        .map(|t| t.split("/>").next().unwrap())
        .filter(|t| attr(t, "stroke-width") == "2")
        .filter_map(|t| {
            let text = attr(t, "points");
            let points: Vec<&str> = text.split_whitespace().collect();
            let x: i32 = points.first()?.split(',').next()?.parse().ok()?;
            (x < 760).then(|| (attr(t, "stroke"), attr(t, "opacity"), points.len()))
        })
        .collect()
}

fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>'))
        .map(|(_, rest)| rest.split("</text>").next().unwrap().trim().to_string())
        .collect()
}

#[test]
fn the_stability_plasticity_figure_has_a_line_per_learner_and_ll_as_reference() {
    let d = dir("figure");
    let (sweep, [ea_ll, q_ll]) = uav_sweep(&d);
    let figures = d.join("figures");
    let svg = t_figure(&[s(&sweep), s(&ea_ll), s(&q_ll)], &figures);
    assert!(
        !figures.join("stability-plasticity_learner.svg").exists(),
        "no curve against a setting that is not a number"
    );
    let words = texts(&svg);
    for label in ["ea cll", "q cll", "ea ll (reference)", "q ll (reference)", "band: 95 % of the mean"] {
        assert!(words.iter().any(|w| w == label), "legend lacks {label:?}: {words:?}");
    }
    for axis in ["ltm_probability", "survey at the end", "MFM-Even per run"] {
        assert_eq!(
            words.iter().filter(|w| *w == axis).count(),
            if axis == "ltm_probability" { 2 } else { 1 },
            "{axis}"
        );
    }
    assert!(words.iter().any(|w| w.starts_with("Stability and plasticity against ltm_probability")), "{words:?}");
    // Above: the final task; below: MFM-Even. Each CLL learner is a full line through both values
    // of T in both panels; each LL reference a faint line across the axis.
    let lines = plotted_lines(&svg);
    let (red, green) = ("#D62728", "#2CA02C");
    for color in [red, green] {
        let full: Vec<_> = lines.iter().filter(|(c, o, _)| c == color && o == "1").collect();
        assert_eq!(full.len(), 2, "{color}: {lines:?}");
        assert!(full.iter().all(|(_, _, n)| *n == 2), "{full:?}");
        let faint: Vec<_> = lines.iter().filter(|(c, o, _)| c == color && o == "0.45").collect();
        assert_eq!(faint.len(), 2, "{color}: {lines:?}");
    }
    assert_eq!(lines.len(), 8, "{lines:?}");
    assert_eq!(svg.matches("<circle").count(), 8, "a marker per CLL point and panel");
    std::fs::remove_dir_all(&d).unwrap();
}

/// An LL point beside a T grid names a T it never reads: it is drawn across the axis, as a
/// reference, not as a dot at its T.
#[test]
fn an_ll_point_beside_a_t_grid_is_a_reference_line_across_the_axis() {
    let d = dir("beside");
    let sw = d.join("sw");
    ok(&[
        "sweep",
        "lotz-8",
        "--memory",
        "cll",
        "--grid",
        "ltm_probability=0,0.5,1",
        "--point",
        "memory=ll,ltm_probability=0.75",
        "--runs",
        "3",
        "--episodes",
        "6",
        "--out",
        s(&sw),
    ]);
    let svg = t_figure(&[s(&sw)], &d.join("figures"));
    let lines = plotted_lines(&svg);
    let faint: Vec<_> = lines.iter().filter(|(_, o, _)| o == "0.45").collect();
    assert_eq!(faint.len(), 2, "the LL reference in both panels: {lines:?}");
    assert!(faint.iter().all(|(_, _, n)| *n == 2), "from one end of the axis to the other: {faint:?}");
    assert_eq!(svg.matches("<circle").count(), 6, "markers for the three CLL points only, in both panels");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_sweep_table_compares_each_cll_point_with_its_ll_point_paired() {
    let d = dir("table");
    let sw = d.join("sw");
    ok(&[
        "sweep",
        "lotz-8",
        "--grid",
        "ltm_probability=0,0.5",
        "--grid",
        "memory=ll,cll",
        "--runs",
        "3",
        "--episodes",
        "6",
        "--out",
        s(&sw),
    ]);
    let table = json(&["sweep", s(&sw), "--table", "--format", "json"]);
    assert_eq!(table["schema"], "cll-sweep-table/2");
    let rows = table["rows"].as_array().unwrap();
    let references: Vec<&Value> = rows.iter().map(|r| &r["reference"]).collect();
    assert_eq!(references, [&Value::Null, &Value::from("point-1"), &Value::Null, &Value::from("point-3")]);
    for row in [&rows[1], &rows[3]] {
        assert_eq!(row["final_against_reference"]["design"], "paired_on_run_seed", "{row}");
    }
    // T = 0 draws nothing from long-term memory: CLL is LL run by run, the difference 0.
    assert_eq!(rows[1]["final_against_reference"]["mean_difference"], 0.0);
    // The same numbers as the report of the folder.
    let report = json(&["report", s(&sw), "--format", "json"]);
    let report_rows = report["sweep"]["rows"].as_array().unwrap();
    for row in rows {
        let set = &row["set"];
        let same = report_rows.iter().find(|r| r["condition"]["settings"] == *set).unwrap();
        assert_eq!(row["final_mean"], same["final_scores"]["runs_mean"]);
        assert_eq!(row["final_ci_95"][0], same["final_mean_95"]["low"]);
        assert_eq!(row["mfm_even"], same["mfm_even_per_run"]["runs_mean"]);
    }
    let md = ok(&["sweep", s(&sw), "--table"]);
    assert!(md.contains("| point-4 | ltm_probability=0.5 memory=cll | 3/3 |"), "{md}");
    assert!(md.contains("| point-3 +"), "the LL point named in the comparison: {md}");
    std::fs::remove_dir_all(&d).unwrap();
}
