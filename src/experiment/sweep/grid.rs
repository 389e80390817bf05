//! The grid of a sweep: axes of settings (`--grid PATH=V1,V2,...`), points beside it
//! (`--point PATH=V,...`), and the points they span.

use serde::{Deserialize, Serialize};

use crate::error::{BadValue, Error, Result};
use crate::scenario::Setting;

/// One axis: a scenario field by its JSON path and the values it takes, in the order given.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub path: String,
    pub(crate) values: Vec<String>,
}

/// Most points a grid may span.
pub(crate) const MAX_POINTS: usize = 10_000;

impl Axis {
    /// Parses `PATH=V1,V2,...`; commas inside brackets, braces or quotes belong to a value.
    pub(crate) fn parse(text: &str) -> std::result::Result<Self, BadValue> {
        let bad = |why: String| {
            BadValue(format!("expected PATH=V1,V2,... (a scenario field and its values): {why}, got {text:?}"))
        };
        let (path, list) = text.split_once('=').ok_or_else(|| bad("no =".into()))?;
        let path = Setting::parse(&format!("{path}=")).map_err(|_| bad("the path has an empty step".into()))?.path;
        let values = split_values(list);
        if let Some(k) = values.iter().position(|v| v.trim().is_empty()) {
            return Err(bad(format!("value {} is empty", k + 1)));
        }
        let mut seen = std::collections::HashSet::with_capacity(values.len());
        if let Some(v) = values.iter().find(|v| !seen.insert(v.as_str())) {
            return Err(bad(format!("{v:?} is given twice")));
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

/// A point beside the grid: its settings, one value per field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Beside(pub Vec<Setting>);

impl Beside {
    /// Parses `PATH=VALUE,PATH=VALUE,...` (commas inside brackets, braces or quotes belong to a
    /// value); a path given twice is refused.
    pub(crate) fn parse(text: &str) -> std::result::Result<Self, BadValue> {
        let mut settings: Vec<Setting> = Vec::new();
        for part in split_values(text) {
            let setting = Setting::parse(&part)
                .map_err(|e| BadValue(format!("expected PATH=VALUE,PATH=VALUE,... (one value for each field): {e}")))?;
            if setting.value.trim().is_empty() {
                return Err(BadValue(format!("{}: has no value, in {text:?}", setting.path)));
            }
            if settings.iter().any(|s| s.path == setting.path) {
                return Err(BadValue(format!("{}: is given twice, in {text:?}", setting.path)));
            }
            settings.push(setting);
        }
        Ok(Self(settings))
    }
}

/// The points of the grid, each as its settings (one per axis, in axis order; the first axis
/// varies slowest), then every point beside it crossed with the axes whose paths it does not
/// set (its own settings after theirs). An axis named twice, or more than [`MAX_POINTS`]
/// points, is refused.
pub(crate) fn points(axes: &[Axis], beside: &[Vec<Setting>]) -> Result<Vec<Vec<Setting>>> {
    let mut out = grid(axes)?;
    for extra in beside {
        let free: Vec<Axis> = axes.iter().filter(|a| extra.iter().all(|s| s.path != a.path)).cloned().collect();
        for mut point in grid(&free)? {
            point.extend(extra.iter().cloned());
            out.push(point);
        }
        if out.len() > MAX_POINTS {
            return Err(Error::Usage(format!("the sweep spans more than {MAX_POINTS} points")));
        }
    }
    Ok(out)
}

fn grid(axes: &[Axis]) -> Result<Vec<Vec<Setting>>> {
    for (k, axis) in axes.iter().enumerate() {
        if axes[..k].iter().any(|a| a.path == axis.path) {
            return Err(Error::Usage(format!("--grid {}: is given twice; list every value in one --grid", axis.path)));
        }
    }
    let count = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()).filter(|&n| n <= MAX_POINTS));
    if count.is_none() {
        return Err(Error::Usage(format!("the grid spans more than {MAX_POINTS} points")));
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
        let grid = points(&[t, l], &[]).unwrap();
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
        assert!(points(&[twice.clone(), twice], &[]).is_err());
    }

    #[test]
    fn points_beside_the_grid_cross_the_axes_they_do_not_set() {
        let t = Axis::parse("ltm_probability=0,0.5").unwrap();
        let l = Axis::parse("learner=ea,q").unwrap();
        let ll = Beside::parse("memory=ll,ltm_probability=0.75").unwrap().0;
        let all = points(&[t, l], &[ll]).unwrap();
        let names: Vec<String> =
            all.iter().map(|p| p.iter().map(Setting::to_string).collect::<Vec<_>>().join(" ")).collect();
        assert_eq!(names.len(), 6);
        assert_eq!(
            names[4..],
            ["learner=ea memory=ll ltm_probability=0.75", "learner=q memory=ll ltm_probability=0.75"]
        );
        assert_eq!(Beside::parse("initial_policy=[1,2],seed=3").unwrap().0.len(), 2);
        assert!(Beside::parse("memory=ll,memory=cll").is_err());
        assert!(Beside::parse("memory").is_err() && Beside::parse("memory=").is_err());
    }
}
