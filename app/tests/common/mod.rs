//! Helpers shared by the command-line tests: the real `lookdev` binary with a valid
//! runtime folder, and runs that must succeed or fail with one sentence.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

pub fn lookdev() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lookdev"));
    cmd.env("XDG_RUNTIME_DIR", runtime_dir());
    cmd
}

fn runtime_dir() -> PathBuf {
    let dir = std::env::temp_dir().join("lookdev-xdg");
    std::fs::create_dir_all(&dir).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    }
    dir
}

/// A fresh temporary folder for test `name`.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lookdev-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path in the repository.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

pub fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().expect("run lookdev");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "lookdev failed ({}): {stderr}", out.status);
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The one error line lookdev printed (driver noise from Mesa filtered out).
pub fn run_err(cmd: &mut Command) -> String {
    let out = cmd.output().expect("run lookdev");
    assert!(!out.status.success(), "lookdev should have failed");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| l.starts_with("lookdev:") || l.starts_with("error")).collect();
    assert_eq!(lines.len(), 1, "expected one error sentence, got: {stderr}");
    lines[0].to_string()
}
