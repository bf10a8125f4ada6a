//! Nothing lost while the editor sits idle (issue 28), as a new user would meet it: the real
//! editor in a real window under Xvfb opens the shipped story shot, gets a camera key (K, a
//! few frames in), is left alone for 35 s with no input at all, and is then killed with
//! SIGKILL (as the out-of-memory killer or a power cut would). The next start finds the
//! recovery file with that key in it and offers it.
//!
//! Needs Xvfb and xdotool (Debian: `apt-get install -y xvfb xdotool`; `./test` installs
//! them). Without them the test fails saying so; it is never skipped.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use lookdev::document::recovery::{self, Recovery};
use lookdev::timeline::shot::Shot;

fn on_path(exe: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(exe).is_file()))
}

/// An X server of its own on a free display, killed when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        // -displayfd: the server picks a free display and writes its number to stdout.
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start Xvfb");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).expect("Xvfb names its display");
        assert!(!line.trim().is_empty(), "Xvfb did not start");
        Xvfb { child, display: format!(":{}", line.trim()) }
    }

    fn xdotool(&self, args: &[&str]) -> Option<String> {
        let out = Command::new("xdotool").args(args).env("DISPLAY", &self.display).output().ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A child process SIGKILLed when dropped, so a failing assertion leaves no editor behind.
struct KillOnDrop(Child);

impl KillOnDrop {
    /// SIGKILL it now and reap it.
    fn kill(&mut self) -> std::io::Result<()> {
        self.0.kill()?;
        self.0.wait().map(|_| ())
    }
}

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.kill();
    }
}

/// Wait up to `limit` for `f` to give Some.
fn wait_for<T>(limit: Duration, mut f: impl FnMut() -> Option<T>) -> Option<T> {
    let start = Instant::now();
    while start.elapsed() < limit {
        if let Some(v) = f() {
            return Some(v);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    None
}

#[test]
fn an_edit_left_idle_for_35_s_survives_sigkill() {
    for tool in ["Xvfb", "xdotool"] {
        assert!(on_path(tool), "{tool} is missing: install it with `apt-get install -y xvfb xdotool` (./test does)");
    }
    let dir = common::out_dir("idle-autosave");
    let state_dir = dir.join("state");
    let shot_path = common::repo("presets/story-dolly-rack-focus.shot.ron");
    let keys_before = Shot::read(&shot_path).expect("the shipped shot reads").value.camera.keys.len();
    let x = Xvfb::start();
    let mut editor = KillOnDrop(
        common::lookdev()
            .arg(&shot_path)
            .env("DISPLAY", &x.display)
            .env("LOOKDEV_STATE_DIR", &state_dir)
            .env("LOOKDEV_NO_NATIVE_DIALOGS", "1")
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start the editor"),
    );
    let window = wait_for(Duration::from_secs(180), || {
        x.xdotool(&["search", "--name", "lookdev"]).and_then(|ids| ids.lines().next().map(str::to_string))
    })
    .expect("the editor's window appears within 3 minutes");
    let title = || x.xdotool(&["getwindowname", &window]).unwrap_or_default();
    // A few frames forward from the first key, then K: a camera key of its own. egui sees a
    // key once per frame however often it was pressed, so each press is its own call.
    // Keys sent before the first frames are drawn may be lost, so this repeats until the
    // title shows an unsaved edit; then, with the editor surely listening, once more, so
    // that one K lands between the shot's keys.
    let step_and_key = || {
        // Focus each time: the window may not take it before it is mapped.
        x.xdotool(&["windowfocus", "--sync", &window]);
        x.xdotool(&["mousemove", "640", "300"]);
        for _ in 0..3 {
            x.xdotool(&["key", "Right"]);
            std::thread::sleep(Duration::from_millis(700));
        }
        x.xdotool(&["key", "k"]);
        std::thread::sleep(Duration::from_secs(2));
    };
    let dirty = wait_for(Duration::from_secs(120), || {
        step_and_key();
        title().contains('*').then_some(())
    });
    assert!(dirty.is_some(), "the camera key marks the document unsaved; the title reads {:?}", title());
    step_and_key();
    let edited_at = Instant::now();
    let recovery_path = recovery::recovery_path(&state_dir);
    // No input from here on: the editor must wake itself for the autosave deadline.
    std::thread::sleep(Duration::from_secs(35));
    let written = recovery_path.exists();
    editor.kill().expect("SIGKILL the editor");
    assert!(
        written,
        "no recovery file {:.0} s after the last edit with no input: the autosave waited for the mouse",
        edited_at.elapsed().as_secs_f64()
    );
    // The next start (FileUi::new reads the same file) offers the recovery with the key.
    let offered: Recovery = Recovery::read(&recovery_path).expect("the recovery file reads").expect("it is offered");
    let shot = offered.shot.expect("the recovery holds the shot");
    assert!(
        shot.camera.keys.len() > keys_before,
        "the recovered shot has the new camera key: {} keys, the file has {keys_before}",
        shot.camera.keys.len()
    );
    let files = lookdev::ui::file_ui::FileUi::new(state_dir.clone());
    assert!(files.recovery_offer.is_some(), "the editor's start-up offers it");
    std::fs::remove_dir_all(&dir).unwrap();
}
