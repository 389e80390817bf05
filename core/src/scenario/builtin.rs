//! The built-in scenarios: files of `scenarios/` embedded at build time, each brought by its
//! domain's [`super::Spec::builtins`] and listed by the [`super::Registry`].

/// One embedded scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Builtin {
    pub name: &'static str,
    pub text: &'static str,
}

/// The named files of the top-level `scenarios/` folder, embedded.
macro_rules! scenario_files {
    ($($name:literal),* $(,)?) => {
        vec![$($crate::scenario::Builtin { name: $name, text: include_str!(concat!("../../../scenarios/", $name, ".json")) }),*]
    };
}
pub(super) use scenario_files;

/// How outputs and messages name a scenario of the built-in domains: `builtin:NAME` for a
/// built-in, else the path ([`super::Registry::label_of`]).
pub fn label_of(source: &str) -> String {
    super::Registry::builtin().label_of(source)
}

/// The built-in scenario of that name, among the built-in domains'.
pub fn builtin(name: &str) -> Option<Builtin> {
    super::Registry::builtin().scenario(name)
}
