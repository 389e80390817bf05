//! The integration tests, one module per area, built and linked as one binary. Two areas keep
//! binaries of their own, for reasons given at their top: `tests/fuzz.rs` (its allocator is
//! the whole process's) and `tests/tui_pty.rs` (its deadlines need the machine to themselves).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod architecture;
mod batch;
mod builtins;
mod cli_errors;
mod cli_output;
mod completions;
mod continual;
mod conventions;
mod engine;
mod explain;
mod fidelity;
mod fork;
mod hostile;
mod import;
mod lessons;
mod lotz_golden;
mod replays;
mod set;
mod support;
mod sweep;
mod sweep_report;
mod tui_app;
mod tui_render;
mod uav_golden;
mod uav_runs;
