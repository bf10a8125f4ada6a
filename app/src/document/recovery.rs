//! The recovery file: the whole document (scene, look file, camera, look) written to the
//! state folder every 30 s while there are unsaved changes, and by the panic hook when
//! the editor crashes. A clean exit removes it; the next start after a crash finds it and
//! offers to recover, showing what differs from the saved file.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result};
use glam::Vec3;
use lookdev_renderer::settings::ron_scan::{check_nesting, ron_options};
use lookdev_renderer::{Camera, LookSettings};
use serde::{Deserialize, Serialize};

use super::{Document, files};
use crate::timeline::shot::Shot;

/// How long unsaved edits wait before they are written to the recovery file.
pub const AUTOSAVE_INTERVAL_SECS: f64 = 30.0;

/// The recovery-file format version.
pub const RECOVERY_VERSION: u32 = 1;

/// How deep a recovery file's brackets nest: the recovery, `Some(`, the recovered sequence,
/// the sequence, its list of shots, one loaded shot and the shot, which nests
/// [`SHOT_NESTING`](crate::timeline::shot::SHOT_NESTING) in itself.
pub const RECOVERY_NESTING: usize = 6 + crate::timeline::shot::SHOT_NESTING;

/// The camera as the recovery file stores it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraPose {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    pub up: [f32; 3],
    pub fov_y_deg: f32,
    pub near_m: f32,
    pub far_m: f32,
}

impl From<&Camera> for CameraPose {
    fn from(c: &Camera) -> Self {
        CameraPose {
            eye: c.eye.into(),
            target: c.target.into(),
            up: c.up.into(),
            fov_y_deg: c.fov_y_rad.to_degrees(),
            near_m: c.near_m,
            far_m: c.far_m,
        }
    }
}

impl From<&CameraPose> for Camera {
    fn from(p: &CameraPose) -> Self {
        Camera {
            eye: Vec3::from(p.eye),
            target: Vec3::from(p.target),
            up: Vec3::from(p.up),
            fov_y_rad: p.fov_y_deg.to_radians(),
            near_m: p.near_m,
            far_m: p.far_m,
        }
    }
}

/// What the recovery file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recovery {
    pub version: u32,
    pub scene: String,
    /// The look file the document was saved to or opened from, if any.
    pub look_file: Option<PathBuf>,
    pub camera: CameraPose,
    pub look: LookSettings,
    /// The shot, when it has keys.
    #[serde(default)]
    pub shot: Option<Shot>,
    /// Story mode's look, when it differs from the look.
    #[serde(default)]
    pub story_look: Option<LookSettings>,
    /// The open sequence, whole (every shot and look it names, as edited), and its file.
    #[serde(default)]
    pub sequence: Option<RecoveredSequence>,
    /// The look volumes, when there are any.
    #[serde(default)]
    pub volumes: Option<crate::volumes::VolumeSet>,
}

/// A sequence as the recovery file keeps it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecoveredSequence {
    /// The sequence's file, once saved or opened.
    pub file: Option<PathBuf>,
    pub doc: super::sequence_doc::SequenceDoc,
}

impl Recovery {
    pub fn of(document: &Document, look_file: Option<&Path>) -> Recovery {
        Recovery::with_sequence_file(document, look_file, None)
    }

    /// [`Recovery::of`], the open sequence's file named.
    pub fn with_sequence_file(document: &Document, look_file: Option<&Path>, sequence_file: Option<&Path>) -> Recovery {
        Recovery {
            version: RECOVERY_VERSION,
            scene: document.scene.clone(),
            look_file: look_file.map(Path::to_path_buf),
            camera: CameraPose::from(&document.camera),
            look: document.look.clone(),
            shot: (!document.shot.camera.keys.is_empty() || !document.shot.tracks.is_empty())
                .then(|| document.shot.clone()),
            story_look: (document.story_look != document.look).then(|| document.story_look.clone()),
            sequence: document
                .sequence
                .as_ref()
                .map(|doc| RecoveredSequence { file: sequence_file.map(Path::to_path_buf), doc: doc.clone() }),
            volumes: (!document.volumes.volumes.is_empty()).then(|| document.volumes.clone()),
        }
    }

    /// The recovery of `session`: its document, its look's file and its sequence's file.
    /// Story mode's look is kept without its file, and a recovered look of no file names
    /// its files from the working folder, so its relative files are rebased to there.
    pub fn of_session(session: &super::Session) -> Recovery {
        let mut recovery = Recovery::with_sequence_file(
            session.document(),
            session.file.path.as_deref(),
            session.sequence_file.path.as_deref(),
        );
        // With a sequence, recovering finds the edited cut's look file again.
        if recovery.sequence.is_none()
            && let (Some(look), Some(from)) = (&mut recovery.story_look, &session.story_look_file.path)
        {
            look.rebase_files(Some(from), Path::new("recovered.look.ron"));
        }
        recovery
    }

    pub fn document(&self) -> Document {
        let mut doc = Document::new(&self.scene, self.look.clone(), Camera::from(&self.camera));
        if let Some(shot) = &self.shot {
            doc.shot = shot.clone();
        }
        if let Some(story_look) = &self.story_look {
            doc.story_look = story_look.clone();
        }
        doc.sequence = self.sequence.as_ref().map(|s| s.doc.clone());
        if let Some(volumes) = &self.volumes {
            doc.volumes = volumes.clone();
        }
        doc
    }

    pub fn to_ron_string(&self) -> String {
        let mut s = ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::new().depth_limit(3))
            .expect("a recovery always serialises");
        s.push('\n');
        s
    }

    /// The recovery file at `path`, if there is one that can be read.
    pub fn read(path: &Path) -> Result<Option<Recovery>> {
        if !path.exists() {
            return Ok(None);
        }
        let text = lookdev_renderer::settings::file::read_text_file(path)?;
        check_nesting(&text, &path.display().to_string(), "a recovery file", RECOVERY_NESTING)?;
        let recovery: Recovery = ron_options()
            .from_str(&text)
            .with_context(|| format!("{}: the recovery file is damaged", path.display()))?;
        Ok(Some(recovery))
    }

    /// The parameters that differ between the recovered look and the saved file (or the
    /// defaults when it was never saved), one line each: "path: saved → recovered".
    pub fn differences(&self) -> Vec<String> {
        let saved = self.look_file.as_deref().and_then(|p| LookSettings::load(p).ok()).unwrap_or_default();
        let file = self.look_file.as_deref();
        saved
            .diff(&self.look)
            .iter()
            .map(|d| {
                let unit = if d.param.unit.is_empty() { String::new() } else { format!(" {}", d.param.unit) };
                format!("{}: {}{unit} → {}{unit}", d.param.path, d.mine, d.theirs)
            })
            .chain(saved.file_diffs(file, &self.look, file).iter().map(|d| d.to_string().replace(" -> ", " → ")))
            .collect()
    }
}

/// Where the recovery file is kept.
pub fn recovery_path(state_dir: &Path) -> PathBuf {
    state_dir.join("recovery.look-session.ron")
}

/// Write `recovery` to `path` atomically (creating the state folder).
pub fn write(path: &Path, recovery: &Recovery) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    files::write_atomic_with(path, false, |tmp| Ok(std::fs::write(tmp, recovery.to_ron_string())?))
}

/// The newest document, kept where the panic hook can reach it.
static LATEST: Mutex<Option<(PathBuf, Recovery)>> = Mutex::new(None);

/// Keep `recovery` as what the panic hook writes to `path` if the editor crashes.
pub fn remember_for_crash(path: &Path, recovery: Recovery) {
    if let Ok(mut latest) = LATEST.lock() {
        *latest = Some((path.to_path_buf(), recovery));
    }
}

/// Install a panic hook that writes the last remembered document to its recovery file
/// before the default hook reports the panic.
pub fn install_panic_hook() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        // try_lock: a panic while the lock is held must not deadlock the hook.
        if let Ok(latest) = LATEST.try_lock()
            && let Some((path, recovery)) = latest.as_ref()
        {
            match write(path, recovery) {
                Ok(()) => eprintln!("lookdev: the editor crashed; your work is saved in {}", path.display()),
                Err(e) => eprintln!("lookdev: the editor crashed and the recovery file could not be written: {e:#}"),
            }
        }
        default_hook(info);
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::scene::builtin;

    #[test]
    fn a_recovery_round_trips_and_lists_its_differences() {
        let scene = builtin::by_name("story").unwrap();
        let mut doc = Document::new("story", LookSettings::default(), scene.default_camera());
        doc.look.tonemap.exposure_ev = 1.5;
        let dir = crate::temp_dir("recovery");
        let path = recovery_path(&dir);
        let recovery = Recovery::of(&doc, None);
        write(&path, &recovery).unwrap();
        let back = Recovery::read(&path).unwrap().unwrap();
        assert_eq!(back, recovery);
        let restored = back.document();
        assert_eq!(restored.look, doc.look);
        assert!((restored.camera.eye - doc.camera.eye).length() < 1e-5);
        assert_eq!(back.differences(), ["tonemap.exposure_ev: 0 EV → 1.5 EV"]);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(Recovery::read(&path).unwrap().is_none());
    }

    #[test]
    fn a_recovery_nests_as_deep_as_it_says_and_deeper_is_refused() {
        use crate::timeline::curve::ScalarKey;
        use lookdev_renderer::settings::ron_scan::{MAX_NESTING, nesting_depth};
        // The deepest a recovery goes: a key's tangents in its shot.
        let scene = builtin::by_name("story").unwrap();
        let mut doc = Document::new("story", LookSettings::default(), scene.default_camera());
        doc.shot.set_param_key("dof.focal_depth_m", 0.0, 2.0);
        doc.shot.tracks[0].keys[0] = ScalarKey { tangents: Some((0.5, 0.5)), ..doc.shot.tracks[0].keys[0] };
        // ...and the same shot in an open sequence.
        let shot_path = std::path::PathBuf::from("/s/a.shot.ron");
        doc.sequence = Some(super::super::sequence_doc::SequenceDoc::of_shot(
            &shot_path,
            &doc.shot,
            None,
            &LookSettings::default(),
        ));
        let text = Recovery::of(&doc, None).to_ron_string();
        assert_eq!(nesting_depth(&text, MAX_NESTING), Ok(RECOVERY_NESTING));
        let dir = crate::temp_dir("recovery-deep");
        let path = recovery_path(&dir);
        write(&path, &Recovery::of(&doc, None)).unwrap();
        std::fs::write(&path, "{".repeat(100_000)).unwrap();
        let err = Recovery::read(&path).unwrap_err().to_string();
        assert_eq!(
            err,
            format!("{}:1:129: nesting deeper than 128 levels; a recovery file needs at most 13", path.display())
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
