//! The lab's own domains, one folder each: its world (a `domains::Domain`), its scenario spec
//! (a `scenario::Spec`: config, checks, subtasks, built-in scenarios, the options it reads) and
//! whatever only it uses. A domain is added here by its folder and one line of the list below;
//! nothing else of the lab names it.

mod open;

pub use open::{builtin, label_of, listing, load, load_within, open, parse, validate};

/// The built-in domains: each line declares the domain's folder and registers its spec.
macro_rules! domains {
    ($($module:ident: $spec:ident),* $(,)?) => {
        $(pub mod $module;)*

        impl crate::scenario::Registry {
            /// The lab's own domains, in the order `cll scenarios` lists their scenarios.
            pub fn builtin() -> Self {
                Self::empty()$(.with($module::$spec))*
            }
        }
    };
}

domains! {
    lotz: LotzDomainSpec,
    uav: UavDomainSpec,
}
