//! lookdev: the editor (eframe/egui over lookdev-renderer) and the command line.
//! The arrow goes one way: this crate uses the renderer, never the other way round.

pub mod camera_control;
pub mod cli;
pub mod clock;
pub mod dock;
pub mod document;
pub mod editor;
pub mod export;
pub mod import_shot;
pub mod state;
pub mod timeline;
pub mod ui;
pub mod viewport;
