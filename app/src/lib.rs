//! lookdev: the editor (eframe/egui over lookdev-renderer) and the command line.
//! The arrow goes one way: this crate uses the renderer, never the other way round.

pub mod camera_control;
pub mod cli;
pub mod clock;
pub mod compare;
pub mod dock;
pub mod document;
pub mod editor;
pub mod export;
pub mod import_shot;
pub mod look_files;
pub mod render_job;
pub mod scene_loading;
pub mod state;
pub mod timeline;
pub mod ui;
pub mod viewport;
pub mod volumes;
pub mod watch;

/// A fresh, empty folder for unit test `name` (`lookdev-NAME-PID` in the system's temporary
/// folder; whatever an earlier run left there is removed). The command-line tests have
/// theirs in `tests/common`, the workspace's in `lookdev_tests::temp_dir`.
#[cfg(test)]
pub(crate) fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lookdev-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
