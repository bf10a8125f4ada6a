//! The files a farm job's render reads, found by the rules `render --frames` follows, each
//! hashed when the job is planned and checked again before a chunk renders.
//!
//! A sequence reads its file, each cut's shot (relative to the sequence), each cut's look
//! (`--look`, else the cut's own, else its shot's; relative to the file naming it) and the
//! scene of its shots; a shot reads its file, its look and its scene. A scene is a built-in
//! one (no file) or glTF files, each with its external buffers and images
//! ([`scene::gltf_import::external_files`]). Planning also checks what `render` would
//! refuse before any frame: every look parses, the cuts are of one scene, the trims lie
//! inside their shots and the last frame inside the sequence.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use lookdev_renderer::scene;

use super::job::{Input, RenderSource, Role};
use crate::cli::frames::file_digest;
use crate::timeline::sequence::Sequence;
use crate::timeline::shot::Shot;

/// What planning learnt of a render: its name and its inputs.
#[derive(Debug)]
pub(super) struct Planned {
    pub name: String,
    pub inputs: Vec<Input>,
}

/// The inputs of the render of `source`'s frames up to `last_frame` at `fps` (None: its own
/// rate), with `look` replacing every look when given.
pub(super) fn plan_inputs(
    source: &RenderSource,
    look: Option<&Path>,
    last_frame: u32,
    fps: Option<f32>,
) -> Result<Planned> {
    let mut inputs = Inputs::default();
    if let Some(look) = look {
        inputs.look(look)?;
    }
    let name = match source {
        RenderSource::Sequence(path) => sequence_inputs(&mut inputs, path, look.is_none(), last_frame, fps)?,
        RenderSource::Shot(path) => {
            inputs.file(Role::Shot, path)?;
            let shot = read_shot(path)?;
            if look.is_none()
                && let Some(look) = shot.look_path(path)
            {
                inputs.look(&look)?;
            }
            inputs.scene(&shot.scene_ref(path))?;
            shot.name
        }
    };
    Ok(Planned { name, inputs: inputs.0 })
}

/// A sequence's inputs (its own looks unless `own_looks` is false); returns its name.
fn sequence_inputs(
    inputs: &mut Inputs,
    path: &Path,
    own_looks: bool,
    last_frame: u32,
    fps: Option<f32>,
) -> Result<String> {
    inputs.file(Role::Sequence, path)?;
    let sequence = Sequence::read(path)?.value;
    let mut scenes: Vec<String> = Vec::new();
    let mut durations_s = Vec::new();
    for i in 0..sequence.cuts.len() {
        let shot_path = sequence.shot_path(i, path);
        inputs.file(Role::Shot, &shot_path)?;
        let shot = read_shot(&shot_path)?;
        let look = if own_looks { sequence.look_path(i, path).or_else(|| shot.look_path(&shot_path)) } else { None };
        if let Some(look) = look {
            inputs.look(&look)?;
        }
        let scene = shot.scene_ref(&shot_path);
        if let Some(first) = scenes.first()
            && *first != scene
        {
            bail!(
                "{}: cuts[{i}] ({}) is of the scene \"{}\", the first cut's of \"{first}\": a sequence renders one scene",
                path.display(),
                shot_path.display(),
                shot.scene
            );
        }
        scenes.push(scene);
        durations_s.push(shot.duration_s);
    }
    if let Some(problem) = sequence.check_trims(&durations_s).first() {
        bail!("{}: {problem}", path.display());
    }
    let fps = fps.unwrap_or(sequence.frame_rate);
    let (end_s, last_s) = (sequence.duration_s(&durations_s), last_frame as f32 / fps);
    if last_s >= end_s {
        bail!(
            "frame {last_frame} (at {last_s} s) is past the end of the sequence \"{}\" ({end_s} s, its last frame at {fps} fps is {})",
            sequence.name,
            ((end_s * fps).ceil() as u32).saturating_sub(1)
        );
    }
    inputs.scene(&scenes[0])?;
    Ok(sequence.name)
}

fn read_shot(path: &Path) -> Result<Shot> {
    let loaded = Shot::read(path)?;
    for warning in &loaded.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    Ok(loaded.value)
}

/// The inputs found so far, each file once.
#[derive(Default)]
struct Inputs(Vec<Input>);

impl Inputs {
    fn file(&mut self, role: Role, path: &Path) -> Result<()> {
        let known = |input: &Input| matches!(input, Input::File { path: p, .. } if p == path);
        if self.0.iter().any(known) {
            return Ok(());
        }
        let (bytes, sha256) = match file_digest(path) {
            Ok(digest) => digest,
            Err(_) if !path.exists() => bail!("the {} {} does not exist", role.name(), path.display()),
            Err(e) => return Err(e),
        };
        self.0.push(Input::File { role, path: path.to_path_buf(), bytes, sha256 });
        Ok(())
    }

    /// A look file, checked to parse as `render` will read it.
    fn look(&mut self, path: &Path) -> Result<()> {
        crate::cli::load_look(Some(path))?;
        self.file(Role::Look, path)
    }

    /// A scene reference as a shot resolves it: built-in names, or glTF files joined by
    /// [`scene::SCENE_SEPARATOR`].
    fn scene(&mut self, scene_ref: &str) -> Result<()> {
        for part in scene_ref.split(scene::SCENE_SEPARATOR).map(str::trim) {
            if scene::builtin::by_name(part).is_some() {
                if !self.0.iter().any(|i| matches!(i, Input::BuiltinScene(name) if name == part)) {
                    self.0.push(Input::BuiltinScene(part.to_string()));
                }
                continue;
            }
            let gltf = PathBuf::from(part);
            self.file(Role::Gltf, &gltf)?;
            for external in scene::gltf_import::external_files(&gltf)? {
                let role = match external.kind {
                    scene::gltf_import::ExternalKind::Buffer => Role::Buffer,
                    scene::gltf_import::ExternalKind::Image => Role::Image,
                };
                self.file(role, &external.path)?;
            }
        }
        Ok(())
    }
}

impl Role {
    /// The role in a sentence ("the look ...").
    pub fn name(self) -> &'static str {
        match self {
            Role::Sequence => "sequence",
            Role::Shot => "shot",
            Role::Look => "look",
            Role::Gltf => "glTF file",
            Role::Buffer => "glTF buffer",
            Role::Image => "glTF image",
        }
    }
}

/// Every input file as the plan recorded it (same size and SHA-256); the first that is not
/// is one sentence naming it.
pub(super) fn check_inputs(inputs: &[Input]) -> Result<()> {
    for input in inputs {
        let Input::File { role, path, bytes, sha256 } = input else { continue };
        match file_digest(path) {
            Ok((b, hash)) if b == *bytes && hash == *sha256 => {}
            Ok(_) => bail!(
                "the {} {} changed since the job was planned (its SHA-256 is not the one job.ron records): plan the job again into a new folder",
                role.name(),
                path.display()
            ),
            Err(_) => bail!(
                "the {} {} cannot be read here: it was an input of the job when it was planned (is the shared folder mounted on this node?)",
                role.name(),
                path.display()
            ),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn presets(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../presets").join(name)
    }

    #[test]
    fn a_sequences_inputs_are_its_file_shots_looks_and_scene_each_once() {
        let sequence = presets("story-sequence.sequence.ron");
        let planned = plan_inputs(&RenderSource::Sequence(sequence.clone()), None, 167, None).unwrap();
        assert_eq!(planned.name, "story: three cuts");
        let listed: Vec<(Option<Role>, String)> = planned
            .inputs
            .iter()
            .map(|i| match i {
                Input::File { role, path, .. } => {
                    (Some(*role), path.file_name().unwrap().to_string_lossy().into_owned())
                }
                Input::BuiltinScene(name) => (None, name.clone()),
            })
            .collect();
        let file = |role, name: &str| (Some(role), name.to_string());
        assert_eq!(
            listed,
            [
                file(Role::Sequence, "story-sequence.sequence.ron"),
                file(Role::Shot, "story-dolly-rack-focus.shot.ron"),
                file(Role::Look, "story-closeup.look.ron"),
                file(Role::Shot, "story-side-push.shot.ron"),
                file(Role::Look, "warm-dusk.look.ron"),
                (None, "story".to_string()),
            ]
        );
        check_inputs(&planned.inputs).unwrap();
        let err = plan_inputs(&RenderSource::Sequence(sequence), None, 168, None).unwrap_err().to_string();
        assert!(err.contains("frame 168") && err.contains("past the end"), "{err}");
    }

    #[test]
    fn a_changed_or_missing_input_is_one_sentence_naming_it() {
        let dir = crate::temp_dir("farm-inputs");
        let (look, scene) = (dir.join("a.look.ron"), dir.join("scene.gltf"));
        std::fs::copy(presets("warm-dusk.look.ron"), &look).unwrap();
        let gltf = r#"{"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "mesh.bin"}]}"#;
        std::fs::write(&scene, gltf).unwrap();
        std::fs::write(dir.join("mesh.bin"), [0u8; 4]).unwrap();
        let mut inputs = Inputs::default();
        inputs.look(&look).unwrap();
        inputs.scene(&format!("{} + story", scene.display())).unwrap();
        let roles: Vec<_> = inputs.0.iter().map(|i| matches!(i, Input::File { role: Role::Buffer, .. })).collect();
        assert_eq!(roles, [false, false, true, false], "the look, the glTF, its buffer, the built-in scene");
        check_inputs(&inputs.0).unwrap();
        std::fs::write(dir.join("mesh.bin"), [1u8; 4]).unwrap();
        let err = check_inputs(&inputs.0).unwrap_err().to_string();
        assert!(
            err.starts_with("the glTF buffer ") && err.contains("mesh.bin changed since the job was planned"),
            "{err}"
        );
        std::fs::remove_file(&look).unwrap();
        let err = check_inputs(&inputs.0).unwrap_err().to_string();
        assert!(err.contains("a.look.ron cannot be read here"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
