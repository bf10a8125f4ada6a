//! The HDRI the rendered look's environment names: read when its path changes (resolved
//! against the look's file, `environment_panel::look_file`), handed to the renderer, and
//! the reader's error or first repair kept as one line for the viewport's overlay. A look
//! whose HDRI cannot be read renders with the flat ambient.

use std::path::PathBuf;
use std::sync::Arc;

use lookdev_renderer::Renderer;

use crate::state::EditorState;

#[derive(Default)]
pub(super) struct EnvironmentImage {
    /// The file last read (None: the look names none).
    path: Option<PathBuf>,
    /// Why it could not be read, or what was repaired (one sentence).
    pub message: Option<String>,
}

impl EnvironmentImage {
    /// Read the look's HDRI if its path changed, and give it to `renderer`.
    pub fn sync(&mut self, renderer: &mut Renderer, state: &EditorState) {
        let env = &state.rendered_look().environment;
        let look_file = crate::ui::environment_panel::look_file(state);
        let path = env.resolved_file(look_file);
        if path == self.path {
            return;
        }
        self.path = path;
        let (image, message) = match lookdev_renderer::environment::load_for_look(env, look_file) {
            Ok(Some(loaded)) => (Some(Arc::new(loaded.panorama)), loaded.warnings.into_iter().next()),
            Ok(None) => (None, None),
            Err(e) => (None, Some(format!("{e}; lit by the flat ambient"))),
        };
        renderer.set_environment_image(image);
        self.message = message;
    }
}
