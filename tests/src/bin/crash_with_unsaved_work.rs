//! A child process for the panic test (`tests/tests/saving.rs`): holds an edited document
//! the way the editor does (remembered for the crash handler), installs the editor's panic
//! hook and panics. The recovery file (the first argument) must hold the edit afterwards.

use lookdev::document::Document;
use lookdev::document::recovery::{Recovery, install_panic_hook, remember_for_crash};
use lookdev_renderer::LookSettings;
use lookdev_renderer::scene::builtin;

fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).expect("usage: crash_with_unsaved_work FILE"));
    let scene = builtin::by_name("story").expect("the story scene");
    let mut look = LookSettings::default();
    look.grading.saturation = 0.25;
    let document = Document::new("story", look, scene.default_camera());
    install_panic_hook();
    remember_for_crash(&path, Recovery::of(&document, None));
    panic!("a bug in a panel");
}
