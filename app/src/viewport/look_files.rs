//! The files the rendered look names: its HDRI (`environment.file`) and its creative LUT
//! (`grading.lut_file`), each read when its path changes (resolved against the look's
//! file, `environment_panel::look_file`) or live reload saw it rewritten, and handed to the
//! renderer, and the reader's error
//! or first repair kept as one line for the viewport's overlay. A look whose HDRI cannot be
//! read renders with the flat ambient; one whose LUT cannot be read, without it.

use std::path::PathBuf;
use std::sync::Arc;

use lookdev_renderer::Renderer;
use lookdev_renderer::cube_lut::CubeLut;

use crate::state::EditorState;

#[derive(Default)]
pub(super) struct LookFileSync {
    /// The HDRI last read (None: the look names none).
    hdri_path: Option<PathBuf>,
    /// Why it could not be read, or what was repaired (one sentence).
    hdri_message: Option<String>,
    /// The creative LUT last read (None: the look names none).
    lut_path: Option<PathBuf>,
    /// Why it could not be read (one sentence).
    lut_message: Option<String>,
    /// `EditorState::look_files_revision` when they were last read.
    revision: u64,
}

impl LookFileSync {
    /// Read the look's HDRI and LUT where their paths changed, and give them to `renderer`.
    pub fn sync(&mut self, renderer: &mut Renderer, state: &EditorState) {
        let look = state.rendered_look();
        let look_file = crate::ui::environment_panel::look_file(state);
        let rewritten = state.look_files_revision() != self.revision;
        self.revision = state.look_files_revision();
        let path = look.environment.resolved_file(look_file);
        if path != self.hdri_path || rewritten {
            self.hdri_path = path;
            let (image, message) = match lookdev_renderer::environment::load_for_look(&look.environment, look_file) {
                Ok(Some(loaded)) => (Some(Arc::new(loaded.panorama)), loaded.warnings.into_iter().next()),
                Ok(None) => (None, None),
                Err(e) => (None, Some(format!("{e}; lit by the flat ambient"))),
            };
            renderer.set_environment_image(image);
            self.hdri_message = message;
        }
        let path = look.grading.resolved_lut_file(look_file);
        if path != self.lut_path || rewritten {
            let (lut, message) = match path.as_deref().map(CubeLut::read) {
                Some(Ok(lut)) => (Some(Arc::new(lut)), None),
                Some(Err(e)) => (None, Some(format!("{e}; graded without the creative LUT"))),
                None => (None, None),
            };
            self.lut_path = path;
            renderer.set_creative_lut(lut);
            self.lut_message = message;
        }
    }

    /// The overlay's lines: the HDRI's, then the LUT's.
    pub fn messages(&self) -> impl Iterator<Item = &str> {
        self.hdri_message.iter().chain(&self.lut_message).map(String::as_str)
    }
}
