//! Closed sets of named values (a learner, a memory, a profile, ...): one name per value, read
//! and written by that name in scenario files, scripts, records and on the command line. The
//! command line builds its parsers from [`Named::ALL`], so the core types know nothing of it.

/// A value of a closed set, known by one name.
pub trait Named: Copy + PartialEq + Sized + 'static {
    /// What the values are, for messages (`learner`).
    const WHAT: &'static str;
    /// Every value, in the order help lists them.
    const ALL: &'static [Self];

    /// The value's name (`ea`).
    fn name(self) -> &'static str;

    /// The value of a name; the error lists the allowed names.
    fn from_name(text: &str) -> Result<Self, UnknownName> {
        Self::ALL.iter().copied().find(|v| v.name() == text).ok_or_else(|| UnknownName {
            what: Self::WHAT,
            text: text.to_string(),
            allowed: Self::names(),
        })
    }

    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|v| v.name()).collect()
    }
}

/// A name that is none of a closed set's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {text:?}; {}allowed: {}", guess(text, allowed), allowed.join(", "))]
pub struct UnknownName {
    /// What the values are (`learner`).
    pub what: &'static str,
    pub(crate) text: String,
    pub(crate) allowed: Vec<&'static str>,
}

/// The name of `names` that `word` most likely misspells: one typo away per three characters
/// (a letter wrong, missing, extra, or two neighbours swapped: `rnu` for `run`), or the start of
/// it (`walk` for `walkthrough`); `None` when none is that close. Every "did you mean" of the
/// command line, the scenario and lesson names and the closed sets of names asks it.
pub fn closest<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let length = word.chars().count();
    names
        .into_iter()
        .filter(|name| *name != word)
        .filter_map(|name| {
            let typos = strsim::osa_distance(word, name);
            let longer = length.max(name.chars().count());
            // Never every letter wrong: `x` is no typo of `q`.
            let within = typos <= (longer / 3).max(1) && typos < longer;
            let similar = strsim::jaro_winkler(word, name);
            (within || (length >= 3 && similar >= 0.85)).then_some((typos, similar, name))
        })
        .min_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)))
        .map(|(_, _, name)| name)
}

/// `did you mean `NAME`?` for the name of `names` that `word` most likely misspells.
pub fn did_you_mean<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(word, names).map(|name| format!("did you mean `{name}`?"))
}

/// `did you mean `NAME`? ` before the allowed names of an [`UnknownName`], or nothing.
fn guess(text: &str, allowed: &[&str]) -> String {
    did_you_mean(text, allowed.iter().copied()).map(|d| format!("{d} ")).unwrap_or_default()
}

/// Implements [`Named`], `Display` and `FromStr` for a fieldless enum: `named!(Kind, "kind",
/// Kind::A => "a", Kind::B => "b")`.
#[macro_export]
macro_rules! named {
    ($ty:ty, $what:literal, $($value:path => $name:literal),+ $(,)?) => {
        impl $crate::named::Named for $ty {
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = &[$($value),+];

            fn name(self) -> &'static str {
                match self {
                    $($value => $name),+
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::named::Named::name(*self))
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::named::UnknownName;

            fn from_str(text: &str) -> Result<Self, $crate::named::UnknownName> {
                <$ty as $crate::named::Named>::from_name(text)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::Named;

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Shade {
        Light,
        Dark,
    }
    crate::named!(Shade, "shade", Shade::Light => "light", Shade::Dark => "dark");

    #[test]
    fn names_round_trip_and_errors_list_the_names() {
        for v in Shade::ALL {
            assert_eq!(Shade::from_name(v.name()), Ok(*v));
        }
        assert_eq!("dark".parse::<Shade>(), Ok(Shade::Dark));
        assert_eq!(Shade::Light.to_string(), "light");
        assert_eq!(
            Shade::from_name("grey").map_err(|e| e.to_string()),
            Err("unknown shade \"grey\"; allowed: light, dark".to_string())
        );
    }

    #[test]
    fn the_closest_name_is_a_typo_away_or_its_start() {
        let commands = ["tui", "run", "batch", "sweep", "report", "walkthrough", "replay", "man"];
        for (word, meant) in
            [("rnu", "run"), ("bach", "batch"), ("walk", "walkthrough"), ("sweeep", "sweep"), ("rn", "run")]
        {
            assert_eq!(super::closest(word, commands), Some(meant), "{word}");
        }
        let scenarios = ["lotz-8", "lotz-20", "uav-paper", "uav-quick", "uav-mono"];
        for (word, meant) in
            [("lotz8", "lotz-8"), ("uav-papr", "uav-paper"), ("lotz-2", "lotz-20"), ("uav-mon", "uav-mono")]
        {
            assert_eq!(super::closest(word, scenarios), Some(meant), "{word}");
        }
        for far in ["x", "q", "zzz", "hello", "uav", ""] {
            assert_eq!(super::closest(far, ["ea", "lotz-8"]), None, "{far}");
        }
        assert_eq!(super::closest("lotz-8", ["lotz-8"]), None, "a name is not its own misspelling");
        assert_eq!(super::closest("qq", ["ea", "q"]), Some("q"));
        assert_eq!(
            Shade::from_name("drak").map_err(|e| e.to_string()),
            Err("unknown shade \"drak\"; did you mean `dark`? allowed: light, dark".to_string())
        );
        assert_eq!(super::did_you_mean("lots", ["lotz", "uav-refuel"]).as_deref(), Some("did you mean `lotz`?"));
    }
}
