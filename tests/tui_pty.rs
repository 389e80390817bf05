#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! End to end in a real pseudo-terminal: `cll tui uav-quick` opens the lab with every panel,
//! `e` finishes an episode (the status bar moves from `ep 0/180` to `ep 1/180`), `?` shows the
//! help overlay, and `q` quits with exit code 0 after leaving the alternate screen, so the
//! user's terminal is restored; so do the signals that end a process, and a stop (Ctrl-Z,
//! SIGTSTP) gives the terminal back until SIGCONT redraws the lab.

use std::io::{Read, Write};
use std::num::NonZeroU16;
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
    parser: vt100::Parser,
    parsed: usize,
}

impl Session {
    fn spawn(args: &[&str]) -> Self {
        let pair = native_pty_system()
            .openpty(PtySize { rows: ROWS, cols: COLS, pixel_width: 0, pixel_height: 0 })
            .expect("opening a pty");
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_cll"));
        cmd.args(args);
        cmd.cwd(env!("CARGO_MANIFEST_DIR"));
        cmd.env("TERM", "xterm-256color");
        cmd.env_remove("NO_COLOR");
        let child = pair.slave.spawn_command(cmd).expect("spawning cll in the pty");
        // Only the child keeps the slave side open, so the reader sees the end when it exits.
        drop(pair.slave);

        let mut source = pair.master.try_clone_reader().expect("cloning the pty reader");
        let writer = pair.master.take_writer().expect("taking the pty writer");
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&output);
        let reader = thread::spawn(move || {
            let mut chunk = [0u8; 8192];
            loop {
                match source.read(&mut chunk) {
                    // EOF, or EIO once the slave side is closed on Linux.
                    Ok(0) | Err(_) => break,
                    Ok(n) => sink.lock().unwrap().extend_from_slice(&chunk[..n]),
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
        let deadline = Instant::now() + TIMEOUT;
        loop {
            self.pump();
            if ready(self.parser.screen()) {
                return;
            }
            if Instant::now() >= deadline {
                let _ = self.child.kill();
                panic!("timed out after {TIMEOUT:?} waiting for {what}\n{}", self.dump());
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
    lab.wait_for("`ep 1/180` in the status bar after `e`", |screen| {
        screen.rows(0, COLS).last().is_some_and(|line| line.contains("ep 1/180"))
    });
    assert!(lab.last_line().contains("ep 1/180"), "{}", lab.dump());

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
