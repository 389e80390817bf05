//! `cll bench --ui`: the cost of one full-screen frame, and how long a key waits for its frame
//! while the lab trains at full speed. Both run the real code: the view model, the renderer and
//! the event loop, on a `TestBackend`.

use std::time::{Duration, Instant};

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::app::{App, Budget, SLICE, Speed};
use super::{Action, Events, ViewModel, event_loop, open_labs, render};
use crate::error::{Error, Result};
use crate::scenario::Overrides;

/// Timing of the UI, in milliseconds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub(crate) struct UiBench {
    pub(crate) frame_size: (u16, u16),
    pub(crate) frames: usize,
    /// Building the view model and drawing one full frame.
    pub(crate) frame_mean_ms: f64,
    pub(crate) frame_max_ms: f64,
    pub(crate) keys: usize,
    /// From a key becoming readable to the end of the frame that answers it.
    pub(crate) latency_median_ms: f64,
    pub(crate) latency_max_ms: f64,
    /// Episodes trained during the latency measurement.
    pub(crate) episodes_trained: u64,
    /// The lab was still training when the last key came (so every key met a busy loop).
    pub(crate) busy_throughout: bool,
    /// Jumps to random episodes of a whole `uav-paper` run (Q-learning) once it has been run.
    pub(crate) jumps: usize,
    pub(crate) jump_median_ms: f64,
    pub(crate) jump_max_ms: f64,
    /// Steps back after stepping far ahead, one time step at a time.
    pub(crate) back_steps: usize,
    pub(crate) back_step_mean_ms: f64,
    pub(crate) back_step_max_ms: f64,
    /// A pair's history (Enter in the inspector) of a whole `uav-paper` run (Q-learning), at its
    /// first event's lowest point: the episodes it replays, from the key to the first frame
    /// showing its progress, and to the frame showing the history.
    pub(crate) history_episodes: u64,
    pub(crate) history_first_frame_ms: f64,
    pub(crate) history_result_ms: f64,
    /// `cll tui --from FILE --run 0 --event 1` on that run's record: to the first line of
    /// progress, and until the event is explained (the lab's first frame).
    pub(crate) from_first_frame_ms: f64,
    pub(crate) from_explained_ms: f64,
}

impl UiBench {
    /// The measurements as lines of text.
    pub(crate) fn to_text(&self) -> String {
        format!(
            "full frame {}x{} (view model + draw), {} frames: mean {:.3} ms, max {:.3} ms\n\
             key to frame while training at full speed, {} keys: median {:.1} ms, max {:.1} ms \
             ({} episodes trained meanwhile; still training at the last key: {})\n\
             jump anywhere in a 30,000-episode run, {} jumps: median {:.1} ms, max {:.1} ms\n\
             back one time step after stepping ahead, {} steps: mean {:.3} ms, max {:.3} ms\n\
             pair history in a 30,000-episode run ({} episodes replayed): first frame with progress \
             {:.1} ms, history shown {:.1} ms\n\
             tui --from a batch at an event: first frame with progress {:.1} ms, event explained {:.1} ms\n",
            self.frame_size.0,
            self.frame_size.1,
            self.frames,
            self.frame_mean_ms,
            self.frame_max_ms,
            self.keys,
            self.latency_median_ms,
            self.latency_max_ms,
            self.episodes_trained,
            self.busy_throughout,
            self.jumps,
            self.jump_median_ms,
            self.jump_max_ms,
            self.back_steps,
            self.back_step_mean_ms,
            self.back_step_max_ms,
            self.history_episodes,
            self.history_first_frame_ms,
            self.history_result_ms,
            self.from_first_frame_ms,
            self.from_explained_ms
        )
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

fn failed(e: impl std::fmt::Display) -> Error {
    Error::Draw(format!("drawing into the test backend: {e}"))
}

/// A lab in the middle of a CLL run of `uav-paper`, mid-episode, with memories filled.
fn busy_app() -> Result<App> {
    // Budgets large enough that the final layer is still training when the keys come.
    let overrides = Overrides::default().seed(1).episodes(60_000);
    let mut app = App::new(
        open_labs(&crate::scenario::Registry::builtin(), "uav-paper", &overrides, None)?,
        Budget::Unlimited { episodes_per_tick: 1 },
    );
    app.update(Action::FinishLayer);
    app.update(Action::FinishLayer);
    for _ in 0..300 {
        app.update(Action::Step);
    }
    Ok(app)
}

/// Keys arriving every `every` while the loop runs; records when each is read and when the
/// loop comes back for input after drawing its answer.
struct TimedKeys {
    every: Duration,
    left: usize,
    due: Instant,
    /// The due time of the key just handed out, until its frame is drawn.
    pending: Option<Instant>,
    /// Calls since the key was handed out: the second one follows the answering frame.
    calls_since: u8,
    latencies: Vec<Duration>,
}

impl Events for TimedKeys {
    fn next(&mut self, timeout: Duration) -> std::io::Result<Option<Event>> {
        let now = Instant::now();
        if let Some(due) = self.pending {
            self.calls_since += 1;
            if self.calls_since >= 2 {
                self.latencies.push(now.saturating_duration_since(due));
                self.pending = None;
            }
        }
        if self.pending.is_none() && now >= self.due {
            if self.left == 0 {
                return Ok(Some(Event::Key(KeyEvent::new(KeyCode::Char('q'), KeyModifiers::NONE))));
            }
            self.left -= 1;
            self.pending = Some(self.due);
            self.calls_since = 0;
            self.due += self.every;
            // Selecting the next agent: a key that changes the frame but not the training.
            return Ok(Some(Event::Key(KeyEvent::new(KeyCode::Char('a'), KeyModifiers::NONE))));
        }
        // Waiting as the terminal would, but no longer than until the next key is due.
        let wait = timeout.min(self.due.saturating_duration_since(now));
        if !wait.is_zero() {
            std::thread::sleep(wait);
        }
        Ok(None)
    }
}

/// Jumps to `jumps` episodes of a whole uav-paper run (Q-learning, the costlier learner), drawn
/// from a fixed seed; each is timed from the key to the lab standing at its episode.
fn bench_jumps(jumps: usize) -> Result<Vec<Duration>> {
    let overrides = Overrides::default().seed(1).learner(crate::scenario::LearnerKind::Q);
    let mut app = App::new(
        open_labs(&crate::scenario::Registry::builtin(), "uav-paper", &overrides, None)?,
        Budget::Unlimited { episodes_per_tick: 1 },
    );
    let total = app.lead().setup().total_episodes();
    app.update(Action::Jump(total));
    let mut rng = crate::rng::Rng::from_seed(7);
    Ok((0..jumps)
        .map(|_| {
            let target = u64::from(rng.below(u32::try_from(total).unwrap_or(u32::MAX)));
            let start = Instant::now();
            app.update(Action::Jump(target));
            start.elapsed()
        })
        .collect())
}

/// Steps `steps` time steps into uav-paper's survey layer, then back as many, timing each step
/// back.
fn bench_back_steps(steps: usize) -> Result<Vec<Duration>> {
    let overrides = Overrides::default().seed(1).episodes(20);
    let mut app = App::new(
        open_labs(&crate::scenario::Registry::builtin(), "uav-paper", &overrides, None)?,
        Budget::Unlimited { episodes_per_tick: 1 },
    );
    app.update(Action::FinishLayer);
    app.update(Action::FinishLayer);
    for _ in 0..steps {
        app.update(Action::Step);
    }
    Ok((0..steps)
        .map(|_| {
            let start = Instant::now();
            app.update(Action::BackStep);
            start.elapsed()
        })
        .collect())
}

/// Times of opening a batch's run at an event, and of a pair's history there.
struct FromTimes {
    first_frame: Duration,
    explained: Duration,
    history_episodes: u64,
    history_first_frame: Duration,
    history_result: Duration,
}

/// Writes the record of a whole `uav-paper` run (Q-learning) to a batch file of its own, opens
/// it as `cll tui --from FILE --run 0 --event 1` does, then asks for the history of the
/// inspector's first pair (Enter), drawing a frame of `size` after every slice as the terminal
/// would.
fn bench_from_and_history(size: (u16, u16)) -> Result<FromTimes> {
    use crate::experiment::explain::At;
    use crate::experiment::record::{BatchRecord, Pick};
    let base_seed = 1;
    let overrides =
        Overrides::default().seed(crate::rng::run_seed(base_seed, 0)).learner(crate::scenario::LearnerKind::Q);
    let mut labs = open_labs(&crate::scenario::Registry::builtin(), "uav-paper", &overrides, None)?;
    let mut lab = labs.pop().ok_or_else(|| Error::Internal("uav-paper opened no run".into()))?;
    lab.navigate();
    lab.run_to_end();
    let dir = tempfile::tempdir().map_err(Error::io("a directory for the bench's batch file"))?;
    let file = dir.path().join("bench.jsonl");
    let line = BatchRecord::of(&lab, 0, 1, base_seed).to_line()?;
    std::fs::write(&file, format!("{line}\n")).map_err(Error::io(file.display().to_string()))?;
    drop(lab);

    let start = Instant::now();
    let mut first = None;
    let app = super::open_from_telling(&file, Pick::Run(0), Some(1), At::Lowest, |_, _| {
        first.get_or_insert_with(|| start.elapsed());
    })?;
    let explained = start.elapsed();
    let first_frame = first.unwrap_or(explained);

    let mut app = app.with_budget(Budget::Clock(SLICE));
    let mut terminal = Terminal::new(TestBackend::new(size.0, size.1)).map_err(failed)?;
    let start = Instant::now();
    app.update(Action::Select);
    let history_episodes = app.lead().moment().episode;
    let mut history_first_frame = None;
    loop {
        let vm = ViewModel::build(&app);
        terminal.draw(|f| render::draw(f, &vm)).map_err(failed)?;
        if vm.status.notice.as_deref().is_some_and(|n| n.starts_with("pair history")) {
            history_first_frame.get_or_insert_with(|| start.elapsed());
        }
        if matches!(app.overlays().last(), Some(super::app::Overlay::History { .. })) {
            break;
        }
        if app.history_progress().is_none() || crate::interrupt::is_ending() {
            return Err(Error::Internal("the pair history did not open".into()));
        }
        app.update(Action::Tick);
    }
    let history_result = start.elapsed();
    Ok(FromTimes {
        first_frame,
        explained,
        history_episodes,
        history_first_frame: history_first_frame.unwrap_or(history_result),
        history_result,
    })
}

/// Measures `frames` full frames at `size`, then `keys` keys during full-speed training, then
/// jumps and steps back, then a pair's history and `tui --from` at an event.
pub(crate) fn bench_ui(size: (u16, u16), frames: usize, keys: usize) -> Result<UiBench> {
    let app = busy_app()?;
    let mut terminal = Terminal::new(TestBackend::new(size.0, size.1)).map_err(failed)?;
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let start = Instant::now();
        let vm = ViewModel::build(&app);
        terminal.draw(|f| render::draw(f, &vm)).map_err(failed)?;
        times.push(start.elapsed());
    }
    let frame_mean_ms = ms(times.iter().sum::<Duration>()) / frames.max(1) as f64;
    let frame_max_ms = times.iter().copied().max().map_or(0.0, ms);

    let mut app = app.with_budget(Budget::Clock(SLICE));
    while app.speed() != Speed::Full {
        app.update(Action::Faster);
    }
    let before = app.lead().position().episode;
    app.update(Action::Play);
    let every = Duration::from_millis(37);
    let mut source = TimedKeys {
        every,
        left: keys,
        due: Instant::now() + every,
        pending: None,
        calls_since: 0,
        latencies: Vec::with_capacity(keys),
    };
    event_loop(&mut terminal, &mut app, &mut source)?;
    let busy_throughout = !app.all_finished();
    let mut jumps = bench_jumps(20)?;
    jumps.sort();
    let back = bench_back_steps(3000)?;
    let from = bench_from_and_history(size)?;
    let mut latencies = source.latencies;
    latencies.sort();
    Ok(UiBench {
        frame_size: size,
        frames,
        frame_mean_ms,
        frame_max_ms,
        keys: latencies.len(),
        latency_median_ms: latencies.get(latencies.len() / 2).copied().map_or(0.0, ms),
        latency_max_ms: latencies.last().copied().map_or(0.0, ms),
        episodes_trained: app.lead().position().episode - before,
        busy_throughout,
        jumps: jumps.len(),
        jump_median_ms: jumps.get(jumps.len() / 2).copied().map_or(0.0, ms),
        jump_max_ms: jumps.last().copied().map_or(0.0, ms),
        back_steps: back.len(),
        back_step_mean_ms: ms(back.iter().sum::<Duration>()) / back.len().max(1) as f64,
        back_step_max_ms: back.iter().copied().max().map_or(0.0, ms),
        history_episodes: from.history_episodes,
        history_first_frame_ms: ms(from.history_first_frame),
        history_result_ms: ms(from.history_result),
        from_first_frame_ms: ms(from.first_frame),
        from_explained_ms: ms(from.explained),
    })
}

/// `cll bench --ui`: a full frame at 160×48 over 200 frames, and the wait of 100 keys, written
/// to `out`.
pub(crate) fn bench_command(out: &mut dyn std::io::Write) -> Result<()> {
    crate::fsio::write_out(out, &bench_ui((160, 48), 200, 100)?.to_text())
}
