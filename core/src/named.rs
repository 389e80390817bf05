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
#[error("unknown {what} {text:?}; allowed: {}", allowed.join(", "))]
pub struct UnknownName {
    /// What the values are (`learner`).
    pub what: &'static str,
    pub(crate) text: String,
    pub(crate) allowed: Vec<&'static str>,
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
}
