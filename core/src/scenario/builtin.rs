//! The built-in scenarios: the files of `scenarios/`, embedded at build time.

/// One embedded scenario file.
#[derive(Clone, Copy, Debug)]
pub struct Builtin {
    pub name: &'static str,
    pub text: &'static str,
}

macro_rules! builtins {
    ($($name:literal),* $(,)?) => {
        &[$(Builtin { name: $name, text: include_str!(concat!("../../../scenarios/", $name, ".json")) }),*]
    };
}

/// Every built-in scenario, in the order `cll scenarios` lists them.
pub const BUILTINS: &[Builtin] = builtins!["lotz-8", "lotz-20", "uav-paper", "uav-quick", "uav-mono"];

/// How outputs and messages name a scenario: `builtin:NAME` for a built-in, else the path.
pub fn label_of(source: &str) -> String {
    builtin(source).map_or_else(|| source.to_string(), |b| format!("builtin:{}", b.name))
}

/// The built-in scenario of that name.
pub fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}
