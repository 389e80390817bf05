//! cll-core: the engine of cll-lab, without a terminal or a command line. Ids, the one seeded
//! generator, the error type, memories, the domain trait, the learners (the (1+1) EA and
//! Q-learning), scenarios, the built-in domains (LO*TZ and the UAV world, one folder each), the
//! engine that runs a layer schedule, and the metrics of forgetting.
//!
//! This crate has no terminal, drawing or argument-parsing dependency: the layers above it (the
//! lab, the experiments, the TUI, the command line) live in the `cll-lab` crate, and Cargo keeps
//! the dependencies pointing one way.

// `print!` and `eprint!` panic on a stream that went away (a closed terminal, a closed pipe):
// the library writes through `Write` and decides what a failed write means.
#![deny(clippy::print_stdout, clippy::print_stderr)]

pub mod builtin;
pub mod domains;
pub mod engine;
pub mod error;
pub mod fsio;
pub mod ids;
pub mod interrupt;
pub mod learners;
pub mod limits;
pub mod memory;
pub mod metrics;
pub mod named;
pub mod rng;
pub mod scenario;
pub mod text;

pub use error::{Error, Result};
