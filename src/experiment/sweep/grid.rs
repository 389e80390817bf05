//! The grid of a sweep: axes of settings (`--grid PATH=V1,V2,...`) and the points they span.

use serde::{Deserialize, Serialize};

use crate::scenario::Setting;

/// One axis: a scenario field by its JSON path and the values it takes, in the order given.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub path: String,
    pub values: Vec<String>,
}

/// Most points a grid may span.
pub const MAX_POINTS: usize = 10_000;

impl Axis {
    /// Parses `PATH=V1,V2,...`; commas inside brackets, braces or quotes belong to a value.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad =
            |why: String| format!("expected PATH=V1,V2,... (a scenario field and its values): {why}, got {text:?}");
        let (path, list) = text.split_once('=').ok_or_else(|| bad("no =".into()))?;
        let path = Setting::parse(&format!("{path}=")).map_err(|_| bad("the path has an empty step".into()))?.path;
        let values = split_values(list);
        if let Some(k) = values.iter().position(|v| v.trim().is_empty()) {
            return Err(bad(format!("value {} is empty", k + 1)));
        }
        for (k, v) in values.iter().enumerate() {
            if values[..k].contains(v) {
                return Err(bad(format!("{v:?} is given twice")));
            }
        }
        Ok(Self { path, values })
    }

    fn setting(&self, k: usize) -> Setting {
        Setting { path: self.path.clone(), value: self.values[k].clone() }
    }
}

/// `a,b,[1,2]` into `a`, `b`, `[1,2]`.
fn split_values(list: &str) -> Vec<String> {
    let (mut out, mut here, mut depth, mut quoted) = (Vec::new(), String::new(), 0i32, false);
    for c in list.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth <= 0 => {
                out.push(std::mem::take(&mut here));
                continue;
            }
            _ => {}
        }
        here.push(c);
    }
    out.push(here);
    out
}

/// The points of the grid, each as its settings (one per axis, in axis order); the first axis
/// varies slowest. An axis named twice, or a grid of more than [`MAX_POINTS`], is refused.
pub fn points(axes: &[Axis]) -> Result<Vec<Vec<Setting>>, String> {
    for (k, axis) in axes.iter().enumerate() {
        if axes[..k].iter().any(|a| a.path == axis.path) {
            return Err(format!("--grid {}: is given twice; list every value in one --grid", axis.path));
        }
    }
    let count = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()).filter(|&n| n <= MAX_POINTS));
    if count.is_none() {
        return Err(format!("the grid spans more than {MAX_POINTS} points"));
    }
    let mut out: Vec<Vec<Setting>> = vec![Vec::new()];
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|point| {
                (0..axis.values.len()).map(move |k| {
                    let mut next = point.clone();
                    next.push(axis.setting(k));
                    next
                })
            })
            .collect();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_span_the_grid_first_axis_slowest() {
        let t = Axis::parse("ltm_probability=0,0.5").unwrap();
        let l = Axis::parse("learner=ea,q").unwrap();
        let grid = points(&[t, l]).unwrap();
        let names: Vec<String> =
            grid.iter().map(|p| p.iter().map(Setting::to_string).collect::<Vec<_>>().join(" ")).collect();
        assert_eq!(
            names,
            [
                "ltm_probability=0 learner=ea",
                "ltm_probability=0 learner=q",
                "ltm_probability=0.5 learner=ea",
                "ltm_probability=0.5 learner=q"
            ]
        );
        assert_eq!(Axis::parse("initial_policy=[1,2],null").unwrap().values, ["[1,2]", "null"]);
        assert!(Axis::parse("x=1,,2").is_err() && Axis::parse("x=1,1").is_err() && Axis::parse("x").is_err());
        let twice = Axis::parse("x=1").unwrap();
        assert!(points(&[twice.clone(), twice]).is_err());
    }
}
