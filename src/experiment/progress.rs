//! Progress of a batch on stderr: a bar with runs done, ETA and agent-steps per second on a
//! terminal; otherwise a plain line now and then (every 10 % of the runs, at most every 30 s).

use std::io::{IsTerminal, Write};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Reports a batch's progress.
pub(crate) struct Reporter {
    label: String,
    bar: Option<ProgressBar>,
    last_line: f64,
    last_tenth: u64,
}

impl Reporter {
    pub(crate) fn new(label: &str) -> Self {
        Self { label: label.to_string(), bar: None, last_line: 0.0, last_tenth: 0 }
    }

    /// After each finished run.
    pub(crate) fn update(&mut self, done: u64, total: u64, agent_steps: u64, seconds: f64) {
        let rate = agent_steps as f64 / seconds.max(1e-9) / 1e6;
        let eta = if done > 0 { seconds / done as f64 * (total - done) as f64 } else { 0.0 };
        if std::io::stderr().is_terminal() {
            let bar = self.bar.get_or_insert_with(|| {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                if let Ok(style) =
                    ProgressStyle::with_template("{prefix} {bar:30} {pos}/{len} runs · ETA {eta} · {msg}")
                {
                    bar.set_style(style);
                }
                bar.set_prefix(crate::text::clean(&self.label));
                bar
            });
            bar.set_position(done);
            bar.set_message(format!("{rate:.2} M agent-steps/s"));
            return;
        }
        let tenth = done * 10 / total.max(1);
        if tenth > self.last_tenth || seconds - self.last_line >= 30.0 || done == total {
            // A stderr that cannot be written stops nothing.
            let line = format!("{}: {done}/{total} runs, {rate:.2} M agent-steps/s, ETA {eta:.0} s", self.label);
            let _ = writeln!(std::io::stderr(), "{}", crate::text::clean(&line));
            self.last_tenth = tenth;
            self.last_line = seconds;
        }
    }

    pub(crate) fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
