//! cll-lab: watch catastrophic forgetting happen in layered learning (LL) and complementary
//! layered learning (CLL), step by step, and measure it.
//!
//! The engine ([`engine::Engine`], wrapped by [`lab::Lab`]) has no terminal code; the command
//! line drives it through the same calls as every other driver.

// `print!` and `eprint!` panic on a stream that went away (a closed terminal, a closed pipe):
// the library writes through `Write` and decides what a failed write means.
#![deny(clippy::print_stdout, clippy::print_stderr)]

pub mod claim;
pub mod cli;
pub mod domains;
pub mod engine;
pub mod error;
pub mod experiment;
pub mod fsio;
pub mod ids;
pub mod interrupt;
pub mod lab;
pub mod learners;
pub mod lesson;
pub mod limits;
pub mod memory;
pub mod metrics;
pub mod named;
pub mod replay;
pub mod rng;
pub mod scenario;
pub mod text;
pub mod ui;

pub use error::{Error, Result};
pub use lab::Lab;
