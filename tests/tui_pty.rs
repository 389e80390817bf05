// A test binary of its own: these tests hold the lab to one-second deadlines, which the
// simulations of the shared binary (tests/it), running beside them on every core, would break.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! End to end in a real pseudo-terminal: `cll tui uav-quick` opens the lab with every panel,
//! `e` finishes an episode (the status bar moves from `ep 0/180` (episode 0 being played) to `after ep 0 of 180`), `?` shows the
//! help overlay, and `q` quits with exit code 0 after leaving the alternate screen, so the
//! user's terminal is restored; so do the signals that end a process, and a stop (Ctrl-Z,
//! SIGTSTP) gives the terminal back until SIGCONT redraws the lab. A terminal that goes away
//! (its master side closed, as a closed window, `tmux kill-session` or an ssh drop do) ends the
//! lab within a second with exit 129, idle, training at full speed or replaying a batch's run,
//! whether or not the kernel sends the hang-up signal; so do HUP and TERM in the middle of a
//! long computation.

use std::io::{Read, Write};
use std::num::NonZeroU16;
use std::os::fd::BorrowedFd;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};

const ROWS: u16 = 30;
const COLS: u16 = 100;
const TIMEOUT: Duration = Duration::from_secs(10);
const POLL: Duration = Duration::from_millis(20);
const LEAVE_ALTERNATE_SCREEN: &[u8] = b"\x1b[?1049l";
const ENTER_ALTERNATE_SCREEN: &[u8] = b"\x1b[?1049h";
const SHOW_CURSOR: &[u8] = b"\x1b[?25h";

/// The lab running in a pty, with everything it has written so far.
struct Session {
    child: Box<dyn Child + Send + Sync>,
    writer: Option<Box<dyn Write + Send>>,
    master: Option<Box<dyn MasterPty + Send>>,
    output: Arc<Mutex<Vec<u8>>>,
    reader: Option<JoinHandle<()>>,
    /// Asks the reader to stop and close its copy of the master side.
    stop_reading: Arc<AtomicBool>,
    parser: vt100::Parser,
    parsed: usize,
}

impl Session {
    /// `cll` in a pty that is its controlling terminal: closing the master hangs it up, and the
    /// kernel sends it SIGHUP.
    fn spawn(args: &[&str]) -> Self {
        Self::start(args, true)
    }

    /// `cll` in a pty that is not its controlling terminal (as under a shell that does not
    /// pass the hang-up on): closing the master only ends its input and output.
    fn spawn_without_hang_up_signal(args: &[&str]) -> Self {
        Self::start(args, false)
    }

    fn start(args: &[&str], controlling: bool) -> Self {
        let pair = native_pty_system()
            .openpty(PtySize { rows: ROWS, cols: COLS, pixel_width: 0, pixel_height: 0 })
            .expect("opening a pty");
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_cll"));
        cmd.args(args);
        cmd.cwd(env!("CARGO_MANIFEST_DIR"));
        cmd.env("TERM", "xterm-256color");
        cmd.env_remove("NO_COLOR");
        cmd.set_controlling_tty(controlling);
        let child = pair.slave.spawn_command(cmd).expect("spawning cll in the pty");
        // Only the child keeps the slave side open, so the reader sees the end when it exits.
        drop(pair.slave);

        // Reads that do not block let the reader stop when asked, so that the master side can
        // be closed whole (every copy of it) while the child still runs.
        let fd = pair.master.as_raw_fd().expect("the master's fd");
        // SAFETY: `pair.master` owns the fd and outlives this call.
        rustix::io::ioctl_fionbio(unsafe { BorrowedFd::borrow_raw(fd) }, true).expect("a non-blocking master");
        let mut source = pair.master.try_clone_reader().expect("cloning the pty reader");
        let writer = pair.master.take_writer().expect("taking the pty writer");
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&output);
        let stop_reading = Arc::new(AtomicBool::new(false));
        let stop = Arc::clone(&stop_reading);
        let reader = thread::spawn(move || {
            let mut chunk = [0u8; 8192];
            loop {
                match source.read(&mut chunk) {
                    Ok(n) if n > 0 => sink.lock().unwrap().extend_from_slice(&chunk[..n]),
                    Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        thread::sleep(Duration::from_millis(5));
                    }
                    // EOF, or EIO once the slave side is closed on Linux.
                    _ => break,
                }
            }
        });
        let rows = NonZeroU16::new(ROWS).unwrap();
        let cols = NonZeroU16::new(COLS).unwrap();
        Session {
            child,
            writer: Some(writer),
            master: Some(pair.master),
            output,
            reader: Some(reader),
            stop_reading,
            parser: vt100::Parser::new(rows, cols, 0),
            parsed: 0,
        }
    }

    /// Feeds the parser whatever arrived since the last call.
    fn pump(&mut self) {
        let output = self.output.lock().unwrap();
        if output.len() > self.parsed {
            self.parser.process(&output[self.parsed..]);
            self.parsed = output.len();
        }
    }

    fn screen(&self) -> String {
        self.parser.screen().contents()
    }

    fn last_line(&self) -> String {
        self.parser.screen().rows(0, COLS).last().unwrap_or_default()
    }

    fn dump(&self) -> String {
        format!("---- screen ----\n{}\n----------------", self.screen())
    }

    /// Polls the parsed screen until `ready` holds; on timeout the child is killed and the test
    /// fails with the screen as it was.
    fn wait_for(&mut self, what: &str, ready: impl Fn(&vt100::Screen) -> bool) {
        self.wait_for_within(TIMEOUT, what, ready);
    }

    fn wait_for_within(&mut self, limit: Duration, what: &str, ready: impl Fn(&vt100::Screen) -> bool) {
        let deadline = Instant::now() + limit;
        loop {
            self.pump();
            if ready(self.parser.screen()) {
                return;
            }
            if Instant::now() >= deadline {
                let _ = self.child.kill();
                panic!("timed out after {limit:?} waiting for {what}\n{}", self.dump());
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                self.pump();
                panic!("cll exited ({status}) while waiting for {what}\n{}", self.dump());
            }
            thread::sleep(POLL);
        }
    }

    fn press(&mut self, keys: &[u8]) {
        let writer = self.writer.as_mut().expect("the pty writer is open");
        writer.write_all(keys).expect("writing to the pty");
        writer.flush().expect("flushing the pty");
    }

    /// Waits for the child to exit, then for the reader to drain the rest of its output.
    fn wait_exit(&mut self) -> portable_pty::ExitStatus {
        let deadline = Instant::now() + TIMEOUT;
        let status = loop {
            if let Some(status) = self.child.try_wait().expect("polling the child") {
                break status;
            }
            if Instant::now() >= deadline {
                let _ = self.child.kill();
                self.pump();
                panic!("cll did not exit within {TIMEOUT:?}\n{}", self.dump());
            }
            thread::sleep(POLL);
        };
        self.writer = None;
        let reader = self.reader.take().expect("the reader is running");
        while !reader.is_finished() {
            if Instant::now() >= deadline + TIMEOUT {
                panic!("the pty reader did not finish after cll exited\n{}", self.dump());
            }
            thread::sleep(POLL);
        }
        reader.join().expect("the pty reader panicked");
        self.master = None;
        self.pump();
        status
    }
}

impl Session {
    /// Closes the master side of the pty, every copy of it, as a closed terminal window,
    /// `tmux kill-session` or a dropped ssh connection do; returns once it is closed.
    fn hang_up(&mut self) {
        // (portable-pty's writer sends a newline and an end-of-file as it goes: two keys more.)
        self.writer = None;
        self.master = None;
        self.stop_reading.store(true, Ordering::SeqCst);
        self.reader.take().expect("the reader is running").join().expect("the pty reader panicked");
        self.pump();
    }

    /// The child's exit status and how long it took from now, failing after `limit`.
    fn exit_within(&mut self, limit: Duration, what: &str) -> (portable_pty::ExitStatus, Duration) {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("polling the child") {
                return (status, start.elapsed());
            }
            if start.elapsed() > limit {
                let state = std::fs::read_to_string(format!("/proc/{}/stat", self.child.process_id().unwrap()));
                let _ = self.child.kill();
                panic!("cll still runs {limit:?} after {what} ({state:?})\n{}", self.dump());
            }
            thread::sleep(Duration::from_millis(10));
        }
    }

    fn running(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        // A failed step must not leave the lab running.
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

fn rfind(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).rposition(|w| w == needle)
}

#[test]
fn tui_opens_steps_shows_help_and_quits_cleanly() {
    let mut lab = Session::spawn(&["tui", "uav-quick"]);

    let titles = ["World", "Agents", "Working memory", "Long-term memory", "Layer ends", "Scores"];
    lab.wait_for("every panel title", |screen| {
        let text = screen.contents();
        titles.iter().all(|title| text.contains(title))
    });

    lab.wait_for("`ep 0/180` in the status bar", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("ep 0/180"))
    });
    lab.press(b"e");
    lab.wait_for("`after ep 0 of 180` in the status bar after `e`", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("after ep 0 of 180"))
    });
    assert!(lab.last_line().contains("after ep 0 of 180"), "{}", lab.dump());

    lab.press(b"?");
    lab.wait_for("the help overlay after `?`", |screen| {
        let text = screen.contents();
        text.contains("Help") && text.contains("finish the episode")
    });
    // Everything up to here is the lab's frames, the help frame last.
    let frames_end = lab.parsed;

    lab.press(b"q");
    let status = lab.wait_exit();
    assert!(status.success(), "cll exited with {status}\n{}", lab.dump());
    assert_eq!(status.exit_code(), 0);

    let output = lab.output.lock().unwrap().clone();
    let entered = rfind(&output, ENTER_ALTERNATE_SCREEN).expect("cll entered the alternate screen");
    let left = rfind(&output, LEAVE_ALTERNATE_SCREEN).expect("cll left the alternate screen");
    assert!(entered < frames_end, "the frames were drawn outside the alternate screen");
    assert!(left > entered, "the alternate screen was entered again after leaving it");
    assert!(left >= frames_end, "the alternate screen was not left after the last frame");
    assert!(!lab.parser.screen().alternate_screen(), "the terminal is still on the alternate screen");
}

fn signal(lab: &Session, name: &str) {
    let pid = lab.child.process_id().expect("the child's pid").to_string();
    let status = std::process::Command::new("kill").args([&format!("-{name}"), &pid]).status().unwrap();
    assert!(status.success(), "kill -{name} {pid}");
}

/// The bytes written since `from`.
fn since(lab: &Session, from: usize) -> Vec<u8> {
    lab.output.lock().unwrap()[from..].to_vec()
}

fn wait_for_panels(lab: &mut Session) {
    lab.wait_for("the lab's panels", |screen| screen.contents().contains("Working memory"));
}

/// A signal that ends the process ends the lab first: the terminal leaves the alternate screen
/// with its cursor shown and cooked mode back, and the exit status is 128 + the signal.
#[test]
fn ending_signals_restore_the_terminal() {
    for (name, number) in [("TERM", 15), ("HUP", 1), ("INT", 2), ("QUIT", 3), ("USR1", 10), ("ALRM", 14), ("XCPU", 24)]
    {
        let mut lab = Session::spawn(&["tui", "lotz-8"]);
        wait_for_panels(&mut lab);
        let drawn = lab.parsed;
        signal(&lab, name);
        let status = lab.wait_exit();
        assert_eq!(status.exit_code(), 128 + number, "SIG{name}: {status}\n{}", lab.dump());
        let after = since(&lab, drawn);
        assert!(rfind(&after, LEAVE_ALTERNATE_SCREEN).is_some(), "SIG{name}: the alternate screen was not left");
        assert!(rfind(&after, SHOW_CURSOR).is_some(), "SIG{name}: the cursor was not shown again");
        assert!(!lab.parser.screen().alternate_screen(), "SIG{name}: still on the alternate screen");
        assert!(!lab.parser.screen().hide_cursor(), "SIG{name}: the cursor is hidden");
    }
}

/// Ctrl-Z (and SIGTSTP) gives the terminal back and stops the lab; continued, it takes the
/// alternate screen again and redraws every panel; `q` still quits cleanly.
#[test]
fn a_stop_gives_the_terminal_back_and_a_continue_redraws() {
    for stop in ["ctrl-z", "TSTP"] {
        let mut lab = Session::spawn(&["tui", "lotz-8"]);
        wait_for_panels(&mut lab);
        let drawn = lab.parsed;
        match stop {
            "ctrl-z" => lab.press(b"\x1a"),
            _ => signal(&lab, stop),
        }
        lab.wait_for("the terminal given back", |screen| !screen.alternate_screen());
        assert!(!lab.parser.screen().hide_cursor(), "{stop}: the cursor is hidden while stopped");
        let stopped = lab.parsed;
        assert!(rfind(&since(&lab, drawn), LEAVE_ALTERNATE_SCREEN).is_some());
        signal(&lab, "CONT");
        lab.wait_for("the lab redrawn", |screen| {
            screen.alternate_screen() && screen.contents().contains("Working memory")
        });
        assert!(rfind(&since(&lab, stopped), ENTER_ALTERNATE_SCREEN).is_some(), "{stop}");
        lab.press(b"q");
        let status = lab.wait_exit();
        assert_eq!(status.exit_code(), 0, "{stop}: {status}\n{}", lab.dump());
        assert!(!lab.parser.screen().alternate_screen());
    }
}

/// How soon a lab must end once its terminal has gone or a signal came.
const PROMPTLY: Duration = Duration::from_secs(1);

/// Closes the terminal under `lab` and checks that it ends within [`PROMPTLY`] with 129.
fn hang_up_ends(mut lab: Session, what: &str) {
    assert!(lab.running(), "{what}: cll ended before the terminal was closed\n{}", lab.dump());
    lab.hang_up();
    let (status, took) = lab.exit_within(PROMPTLY, &format!("its terminal closed ({what})"));
    assert_eq!(status.exit_code(), 129, "{what}: {status} after {took:?}");
}

type Spawn = fn(&[&str]) -> Session;

/// Both ways a terminal goes: with the kernel's SIGHUP (the pty is the controlling terminal),
/// and without it, when only the end of its input and output tells.
const BOTH_WAYS: [(Spawn, &str); 2] =
    [(Session::spawn, "hang-up signal"), (Session::spawn_without_hang_up_signal, "no hang-up signal")];

#[test]
fn closing_the_terminal_ends_an_idle_lab() {
    for (spawn, how) in BOTH_WAYS {
        let mut lab = spawn(&["tui", "uav-quick"]);
        wait_for_panels(&mut lab);
        // Paused, with a key answered: the lab waits for the next one.
        lab.press(b"e");
        lab.wait_for("`after ep 0 of 180` after `e`", |screen| {
            screen.rows(0, COLS).last().is_some_and(|line| line.contains("after ep 0 of 180"))
        });
        hang_up_ends(lab, &format!("idle, {how}"));
    }
}

/// The lab playing a long run at full speed, well into it (many slices drawn).
fn training_at_full_speed(spawn: Spawn) -> Session {
    let mut lab = spawn(&["tui", "uav-quick", "--episodes", "100000"]);
    wait_for_panels(&mut lab);
    lab.press(b"+++++ ");
    lab.wait_for("full-speed play", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("full speed") && line.contains("playing"))
    });
    thread::sleep(Duration::from_millis(300));
    lab
}

#[test]
fn closing_the_terminal_ends_a_lab_training_at_full_speed() {
    for (spawn, how) in BOTH_WAYS {
        hang_up_ends(training_at_full_speed(spawn), &format!("training at full speed, {how}"));
    }
}

#[test]
fn an_ending_signal_ends_a_lab_training_at_full_speed() {
    let mut lab = training_at_full_speed(Session::spawn);
    let drawn = lab.parsed;
    signal(&lab, "TERM");
    let (status, took) = lab.exit_within(PROMPTLY, "SIGTERM at full speed");
    assert_eq!(status.exit_code(), 143, "{status} after {took:?}");
    lab.wait_exit();
    assert!(rfind(&since(&lab, drawn), LEAVE_ALTERNATE_SCREEN).is_some(), "the alternate screen was not left");
    assert!(!lab.parser.screen().alternate_screen() && !lab.parser.screen().hide_cursor());
}

/// The lab has taken the terminal (the alternate screen).
fn drew(lab: &Session) -> bool {
    rfind(&lab.output.lock().unwrap(), ENTER_ALTERNATE_SCREEN).is_some()
}

/// A batch file of one long run of uav-quick (seconds to replay, on a machine twice as fast as
/// well), made once for the tests that replay it.
fn long_batch() -> std::path::PathBuf {
    static MADE: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    MADE.get_or_init(|| {
        let file = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("tui_pty-long-uav-quick.jsonl");
        let _ = std::fs::remove_file(&file);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
            .args(["batch", "uav-quick", "--runs", "1", "--episodes", "30000", "--out", file.to_str().unwrap()])
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "the long batch: {status}");
        file
    })
    .clone()
}

#[test]
fn closing_the_terminal_ends_a_replay_of_a_batch_run() {
    let file = long_batch();
    let before = std::fs::read(&file).unwrap();
    let args = ["tui", "--from", file.to_str().unwrap(), "--run", "0", "--event", "1"];
    for (spawn, how) in BOTH_WAYS {
        let mut lab = spawn(&args);
        // The lab is on screen at once while it replays the whole run to find its events.
        thread::sleep(Duration::from_millis(400));
        assert!(drew(&lab), "{how}: nothing on screen during the replay\n{}", lab.dump());
        assert!(lab.running(), "{how}: the replay ended before the terminal closed\n{}", lab.dump());
        hang_up_ends(lab, &format!("replaying a batch's run, {how}"));
    }
    assert_eq!(std::fs::read(&file).unwrap(), before, "the batch file is left as it was");
}

/// An ending signal sent while the lab replays a batch's run (on screen at once, the event not
/// yet opened) ends it within a second, with 128 + the signal.
#[test]
fn ending_signals_end_a_replay_of_a_batch_run() {
    let file = long_batch();
    let before = std::fs::read(&file).unwrap();
    for (name, number) in [("TERM", 15), ("HUP", 1)] {
        let mut lab = Session::spawn(&["tui", "--from", file.to_str().unwrap(), "--run", "0", "--event", "1"]);
        thread::sleep(Duration::from_millis(400));
        assert!(lab.running(), "SIG{name}: the replay ended before the signal");
        signal(&lab, name);
        let (status, took) = lab.exit_within(PROMPTLY, &format!("SIG{name} during a replay"));
        assert_eq!(status.exit_code(), 128 + number, "SIG{name}: {status} after {took:?}");
        lab.wait_exit();
        assert!(drew(&lab), "SIG{name}: nothing on screen during the replay\n{}", lab.dump());
    }
    assert_eq!(std::fs::read(&file).unwrap(), before, "the batch file is left as it was");
}

/// The lab at episode 500000 of a long run (well into its third layer), after a jump;
/// returns how long the jump took (replaying that much again costs about as much). Long enough
/// that a fast machine still takes seconds over it.
fn far_into_a_long_run() -> (Session, Duration) {
    let mut lab = Session::spawn(&["tui", "uav-quick", "--episodes", "200000"]);
    wait_for_panels(&mut lab);
    let start = Instant::now();
    lab.press(b"g500000\r");
    lab.wait_for_within(12 * TIMEOUT, "episode 500000 after the jump", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("after ep 499999 of"))
    });
    (lab, start.elapsed())
}

/// A pair's history replays the run from its start in slices, its progress on screen at once
/// and still moving while keys are answered; an ending signal sent meanwhile ends the lab
/// within a second all the same. One test per signal: each costs seconds of simulation, and
/// the harness runs them side by side.
#[test]
fn sigterm_ends_a_long_history_at_once() {
    an_ending_signal_ends_a_long_history_at_once("TERM", 15);
}

#[test]
fn sighup_ends_a_long_history_at_once() {
    an_ending_signal_ends_a_long_history_at_once("HUP", 1);
}

fn an_ending_signal_ends_a_long_history_at_once(name: &str, number: u32) {
    let (mut lab, jump) = far_into_a_long_run();
    // The history costs about two thirds of the jump: seconds more than PROMPTLY.
    assert!(jump > PROMPTLY * 5 / 2, "the run is too short to tell: the jump took {jump:?}");
    // A Working memory row selected (World, Agents, Scores, Working memory), then its history.
    lab.press(b"\t\t\tj");
    lab.wait_for("a selected Working memory row", |screen| screen.contents().contains("▸ #"));
    let drawn = lab.parsed;
    lab.press(b"h");
    lab.wait_for_within(PROMPTLY, "the pair history's progress", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("pair history of #"))
    });
    // A key meanwhile is answered (help opens) while the replay goes on.
    lab.press(b"?");
    lab.wait_for_within(PROMPTLY, "the help over the replay", |screen| screen.contents().contains("Help"));
    thread::sleep(Duration::from_millis(300));
    signal(&lab, name);
    let (status, took) = lab.exit_within(PROMPTLY, &format!("SIG{name} during a pair's history"));
    assert_eq!(status.exit_code(), 128 + number, "SIG{name}: {status} after {took:?}");
    lab.wait_exit();
    assert!(
        rfind(&since(&lab, drawn), LEAVE_ALTERNATE_SCREEN).is_some(),
        "SIG{name}: the alternate screen was not left"
    );
    assert!(!lab.parser.screen().alternate_screen(), "SIG{name}: still on the alternate screen");
}

/// `tui --from BATCH` without `--run` opens the atlas: its progress is on screen at once and
/// keys are answered while the worker computes; `q` quits at once (exit 0, the terminal
/// restored) and TERM ends it with 143, neither waiting for the run being explained.
#[test]
fn the_atlas_tells_its_progress_at_once_and_quits_while_it_computes() {
    let file = long_batch();
    let args = ["tui", "--from", file.to_str().unwrap()];
    let mut lab = Session::spawn(&args);
    lab.wait_for("the atlas' progress", |screen| screen.contents().contains("atlas: run 1 of 1"));
    lab.press(b"?");
    lab.wait_for("the atlas' help", |screen| screen.contents().contains("Atlas help"));
    lab.press(b"q");
    let (status, took) = lab.exit_within(PROMPTLY, "q while the atlas computes");
    assert_eq!(status.exit_code(), 0, "{status} after {took:?}\n{}", lab.dump());
    lab.wait_exit();
    assert!(!lab.parser.screen().alternate_screen(), "the terminal is still on the alternate screen");
    let mut lab = Session::spawn(&args);
    lab.wait_for("the atlas' progress", |screen| screen.contents().contains("atlas: run 1 of 1"));
    signal(&lab, "TERM");
    let (status, took) = lab.exit_within(PROMPTLY, "SIGTERM while the atlas computes");
    assert_eq!(status.exit_code(), 143, "{status} after {took:?}");
    lab.wait_exit();
}
