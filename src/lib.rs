//! cll-lab: watch catastrophic forgetting happen in layered learning (LL) and complementary
//! layered learning (CLL), step by step, and measure it.
//!
//! The engine ([`engine::Engine`], wrapped by [`lab::Lab`]) has no terminal code; the command
//! line drives it through the same calls as every other driver.

// `print!` and `eprint!` panic on a stream that went away (a closed terminal, a closed pipe):
// the library writes through `Write` and decides what a failed write means.
#![deny(clippy::print_stdout, clippy::print_stderr)]

pub(crate) mod claim;
pub mod cli;
pub mod experiment;
pub mod lab;
pub mod lesson;
pub mod replay;
pub mod ui;

// The engine's modules, where the layers above have always found them (`crate::engine::…`).
pub use cll_core::{Error, Result};
pub use cll_core::{
    builtin, domains, engine, error, fsio, ids, interrupt, learners, limits, memory, metrics, named, rng, scenario,
    text,
};
pub use lab::Lab;
