//! The built-in scenarios: files of `scenarios/` embedded at build time, each brought by its
//! domain's [`super::Spec::builtins`] and listed by the [`super::Registry`].

/// One embedded scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Builtin {
    pub name: &'static str,
    pub text: &'static str,
}

/// The named files of the top-level `scenarios/` folder, embedded; the folder is given as a path
/// from the file that names them (as `include_str!` reads it).
macro_rules! scenario_files {
    ($folder:literal: $($name:literal),* $(,)?) => {
        vec![$($crate::scenario::Builtin { name: $name, text: include_str!(concat!($folder, $name, ".json")) }),*]
    };
}
pub(crate) use scenario_files;
