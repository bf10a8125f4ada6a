//! The files a look names besides itself: its environment's HDRI (`environment.file`) and
//! its creative LUT (`grading.lut_file`), both relative to the look file as saved.
//!
//! [`LookFiles`] reads each path once and keeps what it read by path, so a sequence whose
//! cuts name different HDRIs or LUTs holds each one once and hands the renderer the one a
//! frame's look names ([`LookFiles::give`]), the editor and the command line alike. The
//! command line [`anchor`]s every look it loads (its paths made absolute against its file),
//! then [`LookFiles::load`]s them all before the first frame, so a file that cannot be read
//! stops the render with one sentence before anything is drawn.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use lookdev_renderer::Renderer;
use lookdev_renderer::cube_lut::CubeLut;
use lookdev_renderer::environment::Panorama;
use lookdev_renderer::settings::LookSettings;

/// `look`'s file paths made absolute, resolved against the look's own file `look_path`
/// (a look with no file: against the working folder), so the look can travel without it.
pub fn anchor(look: &mut LookSettings, look_path: Option<&Path>) {
    for (_, file) in look.file_fields_mut() {
        if let Some(resolved) = lookdev_renderer::settings::resolve_look_relative(file, look_path) {
            *file = std::path::absolute(&resolved).unwrap_or(resolved).display().to_string();
        }
    }
}

/// Every HDRI and creative LUT read so far, by path.
#[derive(Clone, Default)]
pub struct LookFiles {
    hdris: HashMap<PathBuf, Arc<Panorama>>,
    luts: HashMap<PathBuf, Arc<CubeLut>>,
}

impl LookFiles {
    /// Read what `look` names (relative paths against `look_path`) and is not held yet.
    /// Ok: the readers' repairs, each a sentence naming its file. Err: one sentence naming
    /// the file that could not be read.
    pub fn load(&mut self, look: &LookSettings, look_path: Option<&Path>) -> Result<Vec<String>> {
        let mut warnings = Vec::new();
        if let Some(path) = look.environment.resolved_file(look_path)
            && !self.hdris.contains_key(&path)
        {
            let loaded = lookdev_renderer::environment::hdri::load(&path)?;
            warnings.extend(loaded.warnings);
            self.hdris.insert(path, Arc::new(loaded.panorama));
        }
        if let Some(path) = look.grading.resolved_lut_file(look_path)
            && !self.luts.contains_key(&path)
        {
            let lut = CubeLut::read(&path).map_err(|e| anyhow::anyhow!("{e}"))?;
            self.luts.insert(path, Arc::new(lut));
        }
        Ok(warnings)
    }

    /// The HDRI `look`'s environment names, if it was read.
    pub fn hdri(&self, look: &LookSettings, look_path: Option<&Path>) -> Option<Arc<Panorama>> {
        look.environment.resolved_file(look_path).and_then(|path| self.hdris.get(&path).cloned())
    }

    /// The creative LUT `look` names, if it was read.
    pub fn lut(&self, look: &LookSettings, look_path: Option<&Path>) -> Option<Arc<CubeLut>> {
        look.grading.resolved_lut_file(look_path).and_then(|path| self.luts.get(&path).cloned())
    }

    /// Give `renderer` the HDRI and the creative LUT `look` (anchored, or from `look_path`)
    /// names: each only when it is not the one the renderer holds, so a frame that names
    /// the same files as the last costs nothing.
    pub fn give(&self, renderer: &mut Renderer, look: &LookSettings, look_path: Option<&Path>) {
        renderer.set_environment_image(self.hdri(look, look_path));
        renderer.set_creative_lut(self.lut(look, look_path));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchoring_makes_the_looks_files_absolute_against_its_file() {
        let mut look = LookSettings::default();
        look.environment.file = "hdri/studio.hdr".into();
        look.grading.lut_file = "/abs/film.cube".into();
        anchor(&mut look, Some(Path::new("/looks/a.look.ron")));
        assert_eq!(look.environment.file, "/looks/hdri/studio.hdr");
        assert_eq!(look.grading.lut_file, "/abs/film.cube");
        let mut empty = LookSettings::default();
        anchor(&mut empty, Some(Path::new("/looks/a.look.ron")));
        assert_eq!((empty.environment.file.as_str(), empty.grading.lut_file.as_str()), ("", ""));
    }

    #[test]
    fn each_file_is_read_once_and_a_bad_one_is_one_sentence() {
        let dir = std::env::temp_dir().join(format!("lookdev-look-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cube = dir.join("grade.cube");
        std::fs::write(&cube, "LUT_3D_SIZE 2\n".to_string() + &"0.5 0.5 0.5\n".repeat(8)).unwrap();
        let mut look = LookSettings::default();
        look.grading.lut_file = "grade.cube".into();
        let look_path = dir.join("a.look.ron");
        let mut files = LookFiles::default();
        assert!(files.load(&look, Some(&look_path)).unwrap().is_empty());
        let first = files.lut(&look, Some(&look_path)).unwrap();
        std::fs::write(&cube, "broken").unwrap();
        files.load(&look, Some(&look_path)).unwrap();
        assert!(Arc::ptr_eq(&first, &files.lut(&look, Some(&look_path)).unwrap()), "read once, kept by path");
        let mut fresh = LookFiles::default();
        let e = fresh.load(&look, Some(&look_path)).unwrap_err().to_string();
        assert!(e.starts_with(&cube.display().to_string()) && !e.contains('\n'), "{e}");
        assert!(fresh.lut(&look, Some(&look_path)).is_none());
        std::fs::remove_dir_all(&dir).ok();
    }
}
