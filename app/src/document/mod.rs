//! What the user owns: the [`Document`] (scene reference, look, camera), its undo history
//! with named steps, and the files it is saved to ([`files`], [`recovery`]).
//!
//! Every edit goes through one funnel, [`Session::edit`] (and the helpers built on it:
//! [`Session::set_look`], [`Session::set_param`], [`Session::set_camera`]), so undo, the
//! dirty marker and autosave see each one. Panels never hold a `&mut` to the document: they
//! read it, build the new value and hand it back. Edits made while a gesture is held (a
//! slider drag, a camera orbit) are one undo step, named after what changed ("DoF focal
//! depth", "Orbit camera").

pub mod files;
pub mod recovery;
pub mod sequence_doc;

use std::path::{Path, PathBuf};

use lookdev_renderer::settings::{ParamDesc, ParamValue};
use lookdev_renderer::{Camera, LookSettings};

use crate::timeline::sequence::Sequence;
use crate::timeline::shot::Shot;
use sequence_doc::SequenceDoc;

use crate::volumes::VolumeSet;

/// What the user owns and saves.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// The scene the look is tuned on: `game`, `story` or a glTF path.
    pub scene: String,
    /// The look of the look-dev and game modes (the `.look.ron` file).
    pub look: LookSettings,
    /// Story mode's look: the look the shot starts from (the shot's own `.look.ron`).
    pub story_look: LookSettings,
    /// The free camera.
    pub camera: Camera,
    /// The story-mode shot: camera and parameter keys over time. With a sequence open, the
    /// edited cut's shot (and `story_look` its look).
    pub shot: Shot,
    /// The open sequence, if any: its cuts and every shot and look they name.
    pub sequence: Option<SequenceDoc>,
    /// The scene's look volumes (`*.volumes.ron`): looks placed in space, blended at the
    /// camera.
    pub volumes: VolumeSet,
}

impl Document {
    /// A document on `scene` with an empty 10-second shot at 24 frames per second.
    pub fn new(scene: &str, look: LookSettings, camera: Camera) -> Document {
        let name = Path::new(scene).file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Document {
            scene: scene.to_string(),
            story_look: look.clone(),
            look,
            camera,
            shot: Shot::new(&format!("{name} shot"), scene, 10.0, 24.0),
            sequence: None,
            volumes: VolumeSet { scene: scene.to_string(), ..VolumeSet::default() },
        }
    }
}

/// A display name for a look section key, as undo steps and panels name it.
pub fn section_title(section: &str) -> &'static str {
    match section {
        "lighting" => "Lighting",
        "heatmap" => "Heatmap",
        "tonemap" => "Tone mapping",
        "grading" => "Grading",
        "ssao" => "SSAO",
        "dof" => "DoF",
        _ => "Look",
    }
}

/// "DoF focal depth": the undo step's name for an edit of `param`.
pub fn param_step_name(param: &ParamDesc) -> String {
    let mut label = param.label.to_string();
    // "Focal depth" -> "focal depth", but keep acronyms ("SSAO") as they are.
    let starts_acronym = label.chars().take(2).all(|c| c.is_uppercase());
    if !starts_acronym && let Some(first) = label.get(0..1) {
        label = first.to_lowercase() + &label[1..];
    }
    format!("{} {label}", section_title(param.section))
}

/// The name of a look change, from what differs: one parameter names itself, several in
/// one section name the section.
pub fn look_change_name(before: &LookSettings, after: &LookSettings) -> String {
    let diff = before.diff(after);
    match diff.as_slice() {
        // No parameter: a file the look names (the HDRI, the creative LUT), or nothing.
        [] => match before.file_fields().into_iter().zip(after.file_fields()).find(|(a, b)| a.1 != b.1) {
            Some(((path, _), _)) => format!("Set {}", file_field_title(path)),
            None => "Edit look".to_string(),
        },
        [one] => param_step_name(one.param),
        [first, rest @ ..] if rest.iter().all(|d| d.param.section == first.param.section) => {
            format!("Edit {}", section_title(first.param.section))
        }
        _ => "Edit look".to_string(),
    }
}

/// What a look's file field (`LookSettings::file_fields`) is called in an undo step.
fn file_field_title(path: &str) -> &'static str {
    match path {
        "environment.file" => "HDRI file",
        "grading.lut_file" => "creative LUT",
        _ => "a file",
    }
}

/// One undo step: its name and the document as it was before it (or, on the redo stack,
/// after it).
#[derive(Clone, Debug)]
struct Step {
    name: String,
    document: Document,
}

/// Undo and redo over the whole document, with one step per gesture.
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<Step>,
    redo: Vec<Step>,
    /// The name of the step a held gesture is still adding to.
    open: Option<String>,
}

impl History {
    /// How many undo steps are kept.
    pub const MAX_STEPS: usize = 500;

    pub fn undo_name(&self) -> Option<&str> {
        self.undo.last().map(|s| s.name.as_str())
    }
    pub fn redo_name(&self) -> Option<&str> {
        self.redo.last().map(|s| s.name.as_str())
    }
}

/// Where the document is saved and what was saved there last.
#[derive(Clone, Debug, PartialEq)]
pub struct LookFile {
    /// The `.look.ron` file, once saved or opened.
    pub path: Option<PathBuf>,
    /// The look as last saved or opened (New: the defaults), for the dirty marker and the
    /// changed markers.
    pub saved: LookSettings,
}

/// Where the shot is saved and what was saved there last.
#[derive(Clone, Debug, PartialEq)]
pub struct ShotFile {
    pub path: Option<PathBuf>,
    pub saved: Shot,
}

/// Where the volumes are saved and what was saved there last.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumesFile {
    pub path: Option<PathBuf>,
    pub saved: VolumeSet,
}

/// Where the sequence is saved and its files as last saved or opened, by path (None: not on
/// disk). Kept out of the document, so undo never changes what is on disk.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SequenceFile {
    pub path: Option<PathBuf>,
    pub saved: Option<Sequence>,
    pub saved_shots: Vec<(PathBuf, Shot)>,
    pub saved_looks: Vec<(PathBuf, Option<LookSettings>)>,
}

impl SequenceFile {
    fn saved_shot(&self, path: &Path) -> Option<&Shot> {
        self.saved_shots.iter().find(|(p, _)| p == path).map(|(_, s)| s)
    }

    fn saved_look(&self, path: &Path) -> Option<&LookSettings> {
        self.saved_looks.iter().find(|(p, _)| p == path).and_then(|(_, l)| l.as_ref())
    }

    /// Whether both say the same of the same files (in whatever order they list them).
    fn same_as(&self, other: &SequenceFile) -> bool {
        let sorted = |f: &SequenceFile| {
            let mut shots: Vec<String> = f.saved_shots.iter().map(|(p, s)| format!("{p:?}{s:?}")).collect();
            let mut looks: Vec<String> = f.saved_looks.iter().map(|(p, l)| format!("{p:?}{l:?}")).collect();
            shots.sort();
            looks.sort();
            (shots, looks)
        };
        self.path == other.path && self.saved == other.saved && sorted(self) == sorted(other)
    }

    /// Remember `doc`'s files as they are on disk now (`path`: the sequence's file).
    fn remember(&mut self, path: Option<&Path>, doc: &SequenceDoc) {
        self.path = path.map(Path::to_path_buf).or(self.path.take());
        self.saved = self.path.as_ref().map(|_| doc.sequence.clone());
        for s in &doc.shots {
            self.saved_shots.retain(|(p, _)| *p != s.path);
            self.saved_shots.push((s.path.clone(), s.shot.clone()));
        }
        for l in &doc.looks {
            let on_disk = l.path.exists().then(|| l.look.clone());
            self.saved_looks.retain(|(p, _)| *p != l.path);
            self.saved_looks.push((l.path.clone(), on_disk));
        }
    }
}

/// The document being edited, its history and its files: the one funnel every edit goes
/// through.
#[derive(Clone, Debug)]
pub struct Session {
    document: Document,
    history: History,
    pub file: LookFile,
    pub shot_file: ShotFile,
    /// Where story mode's look is saved (beside the shot when it has no file yet).
    pub story_look_file: LookFile,
    /// The open sequence's files.
    pub sequence_file: SequenceFile,
    /// Where the volumes are saved and what was saved there last.
    pub volumes_file: VolumesFile,
    /// Goes up with every change of the document.
    revision: u64,
    /// [`Session::revision`] at the last autosave or save.
    pub autosaved_revision: u64,
}

impl Session {
    pub fn new(document: Document) -> Session {
        let saved = document.look.clone();
        let shot_file = ShotFile { path: None, saved: document.shot.clone() };
        let story_look_file = LookFile { path: None, saved: document.story_look.clone() };
        let volumes_file = VolumesFile { path: None, saved: document.volumes.clone() };
        Session {
            document,
            history: History::default(),
            file: LookFile { path: None, saved },
            shot_file,
            story_look_file,
            sequence_file: SequenceFile::default(),
            volumes_file,
            revision: 0,
            autosaved_revision: 0,
        }
    }

    pub fn document(&self) -> &Document {
        &self.document
    }

    pub fn look(&self) -> &LookSettings {
        &self.document.look
    }

    pub fn camera(&self) -> &Camera {
        &self.document.camera
    }

    pub fn history(&self) -> &History {
        &self.history
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The funnel: apply `change` to the document as the step `name`. Nothing is recorded
    /// when the document ends up equal. While a gesture is open under the same name the
    /// change joins that step. Returns whether the document changed.
    pub fn edit(&mut self, name: &str, change: impl FnOnce(&mut Document)) -> bool {
        let before = self.document.clone();
        change(&mut self.document);
        let doc = &mut self.document;
        if let Some(sequence) = &mut doc.sequence {
            sequence.sync(&doc.shot, &doc.story_look);
        }
        if self.document == before {
            return false;
        }
        if self.history.open.as_deref() != Some(name) {
            self.history.undo.push(Step { name: name.to_string(), document: before });
            if self.history.undo.len() > History::MAX_STEPS {
                self.history.undo.remove(0);
            }
            self.history.open = Some(name.to_string());
        }
        self.history.redo.clear();
        self.revision += 1;
        self.resync_files();
        true
    }

    /// Replace the look, naming the step after what changed.
    pub fn set_look(&mut self, look: LookSettings) -> bool {
        if look == self.document.look {
            return false;
        }
        let name = look_change_name(&self.document.look, &look);
        self.edit(&name, |doc| doc.look = look)
    }

    /// Replace the look as the step `name` (e.g. "Reset DoF").
    pub fn set_look_named(&mut self, name: &str, look: LookSettings) -> bool {
        self.edit(name, |doc| doc.look = look)
    }

    /// Set one parameter by path, clamped into its range.
    pub fn set_param(&mut self, path: &str, value: ParamValue) -> bool {
        let Some(param) = LookSettings::param(path) else { return false };
        let value = param.clamp(&value);
        let name = param_step_name(param);
        self.edit(&name, |doc| {
            doc.look.set(path, &value);
        })
    }

    /// Move the camera as the step `name` ("Orbit camera").
    pub fn set_camera(&mut self, camera: Camera, name: &str) -> bool {
        self.edit(name, |doc| doc.camera = camera)
    }

    /// Change the scene reference and camera (a scene was loaded). Not an undo step: the
    /// scene's data is not kept by the history, so the history is cleared of camera poses
    /// that belonged to the old scene.
    pub fn replace_scene(&mut self, scene: &str, camera: Camera) {
        self.document.scene = scene.to_string();
        self.document.camera = camera;
        self.history.open = None;
        self.revision += 1;
    }

    /// The gesture that grouped edits into one step has ended (the pointer was released).
    pub fn end_gesture(&mut self) {
        self.history.open = None;
    }

    pub fn can_undo(&self) -> bool {
        !self.history.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.history.redo.is_empty()
    }

    /// Step back. Returns the name of the step undone.
    pub fn undo(&mut self) -> Option<String> {
        let step = self.history.undo.pop()?;
        let after = std::mem::replace(&mut self.document, step.document);
        self.history.redo.push(Step { name: step.name.clone(), document: after });
        self.history.open = None;
        self.revision += 1;
        self.resync_files();
        Some(step.name)
    }

    /// Step forward again. Returns the name of the step redone.
    pub fn redo(&mut self) -> Option<String> {
        let step = self.history.redo.pop()?;
        let before = std::mem::replace(&mut self.document, step.document);
        self.history.undo.push(Step { name: step.name.clone(), document: before });
        self.history.open = None;
        self.revision += 1;
        self.resync_files();
        Some(step.name)
    }

    /// Whether the look or the shot differs from the one last saved or opened.
    pub fn is_dirty(&self) -> bool {
        self.look_dirty()
            || self.shot_dirty()
            || self.story_look_dirty()
            || self.sequence_dirty()
            || self.volumes_dirty()
    }

    /// Whether the volumes differ from their file (or, never saved, from none).
    pub fn volumes_dirty(&self) -> bool {
        self.document.volumes.volumes != self.volumes_file.saved.volumes
    }

    /// Edit the volumes as the step `name` (one step per gesture).
    pub fn edit_volumes(&mut self, name: &str, change: impl FnOnce(&mut VolumeSet)) -> bool {
        self.edit(name, |doc| change(&mut doc.volumes))
    }

    /// Open the volumes file at `path` (an undo step); returns the reader's warnings.
    pub fn open_volumes(&mut self, path: &Path) -> anyhow::Result<Vec<String>> {
        let loaded = VolumeSet::read(path)?;
        self.edit("Open volumes", |doc| doc.volumes = loaded.value.clone());
        self.volumes_file = VolumesFile { path: Some(path.to_path_buf()), saved: loaded.value };
        Ok(loaded.warnings)
    }

    /// Save the volumes to `path` atomically (`.bak` kept).
    pub fn save_volumes_to(&mut self, path: &Path) -> anyhow::Result<()> {
        let path = with_extension(path, ".volumes.ron");
        files::write_atomic(&path, self.document.volumes.to_ron_string().as_bytes())?;
        self.volumes_file = VolumesFile { path: Some(path), saved: self.document.volumes.clone() };
        Ok(())
    }

    /// Whether the open sequence, or any shot or look it names, differs from its file.
    pub fn sequence_dirty(&self) -> bool {
        let Some(doc) = &self.document.sequence else { return false };
        let file = &self.sequence_file;
        file.saved.as_ref() != Some(&doc.sequence)
            || doc.shots.iter().any(|s| file.saved_shot(&s.path) != Some(&s.shot))
            || doc.looks.iter().any(|l| match file.saved_look(&l.path) {
                Some(saved) => *saved != l.look,
                None => l.look != LookSettings::default(),
            })
    }

    pub fn story_look_dirty(&self) -> bool {
        self.document.story_look != self.story_look_file.saved
    }

    pub fn look_dirty(&self) -> bool {
        self.document.look != self.file.saved
    }

    pub fn shot_dirty(&self) -> bool {
        self.document.shot != self.shot_file.saved
    }

    pub fn shot(&self) -> &Shot {
        &self.document.shot
    }

    /// Edit the shot as the step `name` (one step per gesture).
    pub fn edit_shot(&mut self, name: &str, change: impl FnOnce(&mut Shot)) -> bool {
        self.edit(name, |doc| {
            change(&mut doc.shot);
            doc.shot.normalize();
        })
    }

    /// Save the shot to `path` atomically (`.bak` kept), with story mode's look: to its own
    /// file, or beside the shot as `NAME.look.ron` when it has none yet; the shot refers to
    /// it.
    pub fn save_shot_to(&mut self, path: &Path) -> anyhow::Result<()> {
        let path = with_extension(path, ".shot.ron");
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let look_path = self.story_look_file.path.clone().unwrap_or_else(|| {
            let stem = path
                .file_name()
                .map(|n| n.to_string_lossy().trim_end_matches(".shot.ron").to_string())
                .unwrap_or_default();
            folder.join(format!("{stem}.look.ron"))
        });
        // A story look without a file of its own names its files from the working folder.
        let new_look_file = self.story_look_file.path.is_none();
        let mut story_look = self.document.story_look.clone();
        if new_look_file {
            story_look.rebase_files(None, &look_path);
        }
        if story_look != self.story_look_file.saved || !look_path.exists() {
            files::write_atomic(&look_path, story_look.to_ron_string().as_bytes())?;
        }
        if new_look_file {
            self.rebase_new_story_look(&look_path);
        }
        self.story_look_file = LookFile { path: Some(look_path.clone()), saved: self.document.story_look.clone() };
        // The shot names its look relative to its own folder where it can.
        let look_ref = match look_path.strip_prefix(&folder) {
            Ok(rel) => rel.display().to_string(),
            Err(_) => look_path.display().to_string(),
        };
        self.document.shot.look = Some(look_ref);
        files::write_atomic(&path, self.document.shot.to_ron_string().as_bytes())?;
        self.shot_file = ShotFile { path: Some(path.clone()), saved: self.document.shot.clone() };
        // A cut's shot saved on its own is saved for the sequence too.
        let doc = &mut self.document;
        if let Some(sequence) = &mut doc.sequence {
            sequence.sync(&doc.shot, &doc.story_look);
            let file = &mut self.sequence_file;
            file.saved_shots.retain(|(p, _)| *p != path);
            file.saved_shots.push((path, doc.shot.clone()));
            file.saved_looks.retain(|(p, _)| *p != look_path);
            file.saved_looks.push((look_path, Some(doc.story_look.clone())));
        }
        Ok(())
    }

    /// Open the shot at `path` (an undo step) with the look it starts from; returns the
    /// warnings and the scene the shot belongs to (resolved against its folder).
    pub fn open_shot(&mut self, path: &Path) -> anyhow::Result<(Vec<String>, String)> {
        let loaded = Shot::read(path)?;
        let mut warnings = loaded.warnings;
        let shot = loaded.value;
        let (story_look, look_path) = match shot.look_path(path) {
            Some(look_path) => {
                let l = LookSettings::read(&look_path)?;
                warnings.extend(l.warnings);
                (l.value, Some(look_path))
            }
            None => (LookSettings::default(), None),
        };
        let scene = shot.scene_ref(path);
        self.edit("Open shot", |doc| {
            // A lone shot: the open sequence (if any) closes.
            doc.sequence = None;
            doc.shot = shot.clone();
            doc.story_look = story_look.clone();
        });
        self.shot_file = ShotFile { path: Some(path.to_path_buf()), saved: shot };
        self.story_look_file = LookFile { path: look_path, saved: story_look };
        Ok((warnings, scene))
    }

    /// Open the sequence at `path` (an undo step): every shot and look it names, its first
    /// cut edited. Returns the warnings and the scene its shots are of.
    pub fn open_sequence(&mut self, path: &Path) -> anyhow::Result<(Vec<String>, String)> {
        let opened = SequenceDoc::read(path)?;
        let mut file = SequenceFile::default();
        file.remember(Some(path), &opened.doc);
        self.sequence_file = file;
        self.edit("Open sequence", |doc| {
            doc.shot = opened.doc.cut_shot(0).clone();
            doc.story_look = opened.doc.cut_look(0).clone();
            doc.sequence = Some(opened.doc.clone());
        });
        self.resync_files();
        Ok((opened.warnings, opened.scene))
    }

    /// A new sequence of one cut, the open shot (an undo step). The shot must be saved: a
    /// sequence names its shots' files.
    pub fn new_sequence(&mut self) -> anyhow::Result<()> {
        let Some(shot_path) = self.shot_file.path.clone() else {
            anyhow::bail!("save the shot first (File > Save Shot As…): a sequence names its shots' files");
        };
        let (shot, look) = (self.document.shot.clone(), self.document.story_look.clone());
        let doc = SequenceDoc::of_shot(&shot_path, &shot, self.story_look_file.path.as_deref(), &look);
        let mut file = SequenceFile::default();
        file.remember(None, &doc);
        // What the shot and its look were on disk, so their own edits stay unsaved.
        file.saved_shots = vec![(shot_path, self.shot_file.saved.clone())];
        if let Some(look_path) = &self.story_look_file.path {
            file.saved_looks = vec![(look_path.clone(), Some(self.story_look_file.saved.clone()))];
        }
        self.sequence_file = file;
        self.edit("New sequence", |d| d.sequence = Some(doc));
        Ok(())
    }

    /// Edit the open sequence as the step `name` (one step per gesture); the document's shot
    /// and look follow the edited cut. False (nothing done) without a sequence.
    pub fn edit_sequence(&mut self, name: &str, change: impl FnOnce(&mut SequenceDoc)) -> bool {
        if self.document.sequence.is_none() {
            return false;
        }
        self.edit(name, |doc| {
            let Some(sequence) = &mut doc.sequence else { return };
            change(sequence);
            doc.shot = sequence.cut_shot(sequence.editing).clone();
            doc.story_look = sequence.cut_look(sequence.editing).clone();
        })
    }

    /// Close the sequence (an undo step): the edited cut's shot stays open.
    pub fn close_sequence(&mut self) -> bool {
        self.edit("Close sequence", |doc| doc.sequence = None)
    }

    /// Save the sequence to `path` atomically, with every shot and look of it that differs
    /// from its file (each to its own file, `.bak` kept). A look made for a shot without one
    /// is written beside the shot, and the shot names it.
    pub fn save_sequence_to(&mut self, path: &Path) -> anyhow::Result<()> {
        let path = with_extension(path, ".sequence.ron");
        let Some(doc) = self.document.sequence.clone() else {
            anyhow::bail!("there is no sequence open to save (File > New Sequence makes one of the open shot)");
        };
        self.name_new_looks(&doc);
        let doc = self.document.sequence.clone().expect("still open");
        for l in &doc.looks {
            let saved = self.sequence_file.saved_look(&l.path);
            if saved != Some(&l.look) && (saved.is_some() || l.look != LookSettings::default()) {
                // A look not on disk yet names its files from the working folder.
                let new_file = !l.path.exists();
                let mut look = l.look.clone();
                if new_file {
                    look.rebase_files(None, &l.path);
                }
                files::write_atomic(&l.path, look.to_ron_string().as_bytes())?;
                if new_file {
                    self.rebase_new_story_look(&l.path);
                }
            }
        }
        let doc = self.document.sequence.clone().expect("still open");
        for s in &doc.shots {
            if self.sequence_file.saved_shot(&s.path) != Some(&s.shot) {
                files::write_atomic(&s.path, s.shot.to_ron_string().as_bytes())?;
            }
        }
        files::write_atomic(&path, doc.to_file(&path).to_ron_string().as_bytes())?;
        self.sequence_file.remember(Some(&path), &doc);
        self.resync_files();
        self.autosaved_revision = self.revision;
        Ok(())
    }

    /// Shots without a look file whose look was edited get one beside them (an edit, so the
    /// shot's `look` field is undoable like any other).
    fn name_new_looks(&mut self, doc: &SequenceDoc) {
        let unnamed: Vec<(PathBuf, String)> = (0..doc.sequence.cuts.len())
            .filter(|&i| doc.sequence.cuts[i].look.is_none() && doc.cut_shot(i).look.is_none())
            .filter(|&i| *doc.cut_look(i) != LookSettings::default())
            .map(|i| {
                let look = doc.look_path_of_cut(i);
                let name = look.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                (doc.sequence.cuts[i].shot.clone(), name)
            })
            .collect();
        if unnamed.is_empty() {
            return;
        }
        self.edit("Name shot looks", |d| {
            let Some(sequence) = &mut d.sequence else { return };
            for (shot_path, name) in &unnamed {
                if let Some(s) = sequence.shots.iter_mut().find(|s| s.path == *shot_path) {
                    s.shot.look = Some(name.clone());
                }
            }
            d.shot = sequence.cut_shot(sequence.editing).clone();
        });
    }

    /// With a sequence open, the shot and story-look files are the edited cut's (so Save
    /// Shot and the dirty marker speak of them).
    fn resync_files(&mut self) {
        let Some(doc) = &self.document.sequence else { return };
        let shot_path = doc.sequence.cuts[doc.editing].shot.clone();
        let saved =
            self.sequence_file.saved_shot(&shot_path).cloned().unwrap_or_else(|| doc.cut_shot(doc.editing).clone());
        self.shot_file = ShotFile { path: Some(shot_path), saved };
        let look_path = doc.look_path_of_cut(doc.editing);
        let saved = self.sequence_file.saved_look(&look_path).cloned().unwrap_or_default();
        self.story_look_file = LookFile { path: look_path.exists().then_some(look_path), saved };
    }

    /// Read the look file again (another program rewrote it): an undo step, unless it holds
    /// what was last saved or opened there (lookdev's own save). Returns whether it changed
    /// the document's look. On failure nothing changes.
    pub fn reload_look(&mut self, path: &Path) -> anyhow::Result<bool> {
        let loaded = LookSettings::read(path)?.value;
        if loaded == self.file.saved {
            return Ok(false);
        }
        self.edit("Reload look", |doc| doc.look = loaded.clone());
        self.file.saved = loaded;
        Ok(true)
    }

    /// Read story mode's look file again (see [`Session::reload_look`]).
    pub fn reload_story_look(&mut self, path: &Path) -> anyhow::Result<bool> {
        if self.document.sequence.is_some() {
            return self.reload_sequence();
        }
        let loaded = LookSettings::read(path)?.value;
        if loaded == self.story_look_file.saved {
            return Ok(false);
        }
        self.edit("Reload story look", |doc| doc.story_look = loaded.clone());
        self.story_look_file.saved = loaded;
        Ok(true)
    }

    /// Read the shot file again (see [`Session::reload_look`]); with a sequence open, the
    /// whole sequence.
    pub fn reload_shot(&mut self, path: &Path) -> anyhow::Result<bool> {
        if self.document.sequence.is_some() {
            return self.reload_sequence();
        }
        let loaded = Shot::read(path)?.value;
        if loaded == self.shot_file.saved {
            return Ok(false);
        }
        self.edit("Reload shot", |doc| doc.shot = loaded.clone());
        self.shot_file.saved = loaded;
        Ok(true)
    }

    /// Read the open sequence, its shots and looks again, the same cut edited (an undo
    /// step), unless they hold what was last saved or opened.
    pub fn reload_sequence(&mut self) -> anyhow::Result<bool> {
        let (Some(path), Some(doc)) = (self.sequence_file.path.clone(), &self.document.sequence) else {
            return Ok(false);
        };
        let editing = doc.editing;
        let mut opened = SequenceDoc::read(&path)?.doc;
        let mut on_disk = SequenceFile::default();
        on_disk.remember(Some(&path), &opened);
        if on_disk.same_as(&self.sequence_file) {
            return Ok(false);
        }
        opened.editing = editing.min(opened.sequence.cuts.len() - 1);
        self.sequence_file = on_disk;
        self.edit("Reload sequence", |doc| {
            doc.shot = opened.cut_shot(opened.editing).clone();
            doc.story_look = opened.cut_look(opened.editing).clone();
            doc.sequence = Some(opened);
        });
        self.resync_files();
        Ok(true)
    }

    /// Read the volumes file again (see [`Session::reload_look`]).
    pub fn reload_volumes(&mut self, path: &Path) -> anyhow::Result<bool> {
        let loaded = crate::volumes::VolumeSet::read(path)?.value;
        if loaded == self.volumes_file.saved {
            return Ok(false);
        }
        self.edit("Reload volumes", |doc| doc.volumes = loaded.clone());
        self.volumes_file.saved = loaded;
        Ok(true)
    }

    /// The files the document was read from or saved to: what live reload watches.
    pub fn document_files(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = [&self.file.path, &self.shot_file.path, &self.story_look_file.path]
            .into_iter()
            .chain([&self.sequence_file.path, &self.volumes_file.path])
            .flatten()
            .cloned()
            .collect();
        if let Some(doc) = &self.document.sequence {
            files.extend(doc.shots.iter().map(|s| s.path.clone()));
            files.extend(doc.looks.iter().map(|l| l.path.clone()));
        }
        files
    }

    /// The document's name for the title bar: the look file's name (or "untitled"), after
    /// the shot's file when one is open.
    pub fn display_name(&self) -> String {
        let name = |p: &Path| {
            p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| p.display().to_string())
        };
        let look = self.file.path.as_deref().map(name).unwrap_or_else(|| "untitled.look.ron".to_string());
        let sequence = match (&self.document.sequence, &self.sequence_file.path) {
            (None, _) => String::new(),
            (Some(_), Some(path)) => format!("{} › ", name(path)),
            (Some(_), None) => "untitled sequence › ".to_string(),
        };
        sequence
            + &match &self.shot_file.path {
                Some(shot) => {
                    let story =
                        self.story_look_file.path.as_deref().map(name).unwrap_or_else(|| "untitled story look".into());
                    format!("{} · {story}", name(shot))
                }
                None => look,
            }
    }

    /// The window title: "name* — lookdev" (the star while there are unsaved changes).
    pub fn title(&self) -> String {
        format!("{}{} — lookdev", self.display_name(), if self.is_dirty() { "*" } else { "" })
    }

    /// Start a new look with the defaults (an undo step, so New can be undone).
    pub fn new_look(&mut self) {
        self.set_look_named("New look", LookSettings::default());
        self.file = LookFile { path: None, saved: LookSettings::default() };
    }

    /// The look was opened from `path` (an undo step, so Open can be undone).
    pub fn opened(&mut self, path: &Path, look: LookSettings) {
        self.set_look_named("Open look", look.clone());
        self.file = LookFile { path: Some(path.to_path_buf()), saved: look };
        self.autosaved_revision = self.revision;
    }

    /// The look was saved to `path`.
    pub fn saved(&mut self, path: &Path) {
        self.file = LookFile { path: Some(path.to_path_buf()), saved: self.document.look.clone() };
        self.autosaved_revision = self.revision;
    }

    /// Save the look to `path` atomically (the previous file kept as `.bak`). On failure
    /// the document and the old file are left as they were, and the error is one sentence.
    /// A look saved to another folder names the same files from there: its relative paths
    /// are rebased ([`LookSettings::rebase_files`]), in the document and in every undo step.
    pub fn save_to(&mut self, path: &Path) -> anyhow::Result<()> {
        let path = with_look_extension(path);
        let from = self.file.path.clone();
        let mut look = self.document.look.clone();
        look.rebase_files(from.as_deref(), &path);
        files::write_atomic(&path, look.to_ron_string().as_bytes())?;
        self.rebase_everywhere(|doc| {
            doc.look.rebase_files(from.as_deref(), &path);
        });
        self.saved(&path);
        Ok(())
    }

    /// Apply `rebase` to the document and to every undo and redo step's, so that undoing
    /// past a save that moved a look still names the same files. Not an undo step itself.
    fn rebase_everywhere(&mut self, rebase: impl Fn(&mut Document)) {
        rebase(&mut self.document);
        for step in self.history.undo.iter_mut().chain(self.history.redo.iter_mut()) {
            rebase(&mut step.document);
        }
    }

    /// Story mode's look (or a sequence's look) that had no file yet, its files relative
    /// to the working folder, was written to `to`: rebase its files over there, wherever
    /// the document holds it.
    fn rebase_new_story_look(&mut self, to: &Path) {
        self.rebase_everywhere(|doc| {
            let editing = doc.sequence.as_ref().map(|s| s.look_path_of_cut(s.editing));
            if editing.as_deref().is_none_or(|p| p == to) {
                doc.story_look.rebase_files(None, to);
            }
            if let Some(sequence) = &mut doc.sequence {
                for l in sequence.looks.iter_mut().filter(|l| l.path == to) {
                    l.look.rebase_files(None, to);
                }
            }
        });
    }

    /// Open the look file at `path`; returns the reader's warnings (defaults filled in,
    /// migrations). On failure nothing changes.
    pub fn open(&mut self, path: &Path) -> anyhow::Result<Vec<String>> {
        let loaded = LookSettings::read(path)?;
        self.opened(path, loaded.value);
        Ok(loaded.warnings)
    }

    /// Go back to the file's look (an undo step). Err when there is no file yet.
    pub fn revert(&mut self) -> anyhow::Result<Vec<String>> {
        let path = self
            .file
            .path
            .clone()
            .ok_or_else(|| anyhow::anyhow!("the look has not been saved yet, so there is nothing to revert to"))?;
        let loaded = LookSettings::read(&path)?;
        self.set_look_named("Revert look", loaded.value.clone());
        self.file.saved = loaded.value;
        Ok(loaded.warnings)
    }

    /// Recover a crashed session's document (an undo step, and dirty until saved).
    pub fn recover(&mut self, recovered: &recovery::Recovery) {
        let mut document = recovered.document();
        if document.shot.camera.keys.is_empty() && document.shot.tracks.is_empty() {
            document.shot = self.document.shot.clone();
        }
        self.edit("Recover", |doc| *doc = document);
        let saved = recovered.look_file.as_deref().and_then(|p| LookSettings::load(p).ok()).unwrap_or_default();
        self.file = LookFile { path: recovered.look_file.clone(), saved };
        if let Some(sequence) = &recovered.sequence {
            // What is on disk now is what the recovered sequence differs from.
            let mut file = SequenceFile::default();
            let on_disk = sequence.file.as_deref().and_then(|p| SequenceDoc::read(p).ok());
            if let (Some(path), Some(opened)) = (&sequence.file, &on_disk) {
                file.remember(Some(path), &opened.doc);
            }
            self.sequence_file = file;
            self.resync_files();
        }
    }
}

/// `path` ending in `.look.ron` (a name typed without it gets it).
pub fn with_look_extension(path: &Path) -> PathBuf {
    with_extension(path, ".look.ron")
}

/// `path` ending in `.ron`, else with `extension` (".look.ron", ".shot.ron") added.
pub fn with_extension(path: &Path, extension: &str) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if name.ends_with(".ron") || name.is_empty() {
        path.to_path_buf()
    } else {
        path.with_file_name(format!("{name}{extension}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::scene::builtin;

    fn session() -> Session {
        let scene = builtin::by_name("story").unwrap();
        Session::new(Document::new("story", LookSettings::default(), scene.default_camera()))
    }

    #[test]
    fn a_gesture_is_one_named_step() {
        let mut s = session();
        assert!(s.set_param("dof.focal_depth_m", ParamValue::Float(5.0)));
        assert!(s.set_param("dof.focal_depth_m", ParamValue::Float(6.0)));
        s.end_gesture();
        assert!(s.set_param("tonemap.exposure_ev", ParamValue::Float(1.0)));
        s.end_gesture();
        assert_eq!(s.history().undo_name(), Some("Tone mapping exposure"));
        assert_eq!(s.undo().as_deref(), Some("Tone mapping exposure"));
        assert_eq!(s.undo().as_deref(), Some("DoF focal depth"));
        assert_eq!(s.look().dof.focal_depth_m, 36.0, "the drag from 36 to 6 was one step");
        assert!(s.undo().is_none());
        assert_eq!(s.redo().as_deref(), Some("DoF focal depth"));
        assert_eq!(s.look().dof.focal_depth_m, 6.0);
        // A new edit clears the redo stack.
        s.set_param("lighting.sun_intensity", ParamValue::Float(3.0));
        assert!(!s.can_redo());
    }

    #[test]
    fn camera_moves_are_undoable_and_do_not_dirty_the_look() {
        let mut s = session();
        let before = *s.camera();
        let mut moved = before;
        moved.eye.x += 1.0;
        assert!(s.set_camera(moved, "Orbit camera"));
        assert!(!s.is_dirty());
        assert_eq!(s.undo().as_deref(), Some("Orbit camera"));
        assert_eq!(*s.camera(), before);
    }

    #[test]
    fn dirty_follows_the_saved_look() {
        let mut s = session();
        assert!(!s.is_dirty());
        assert_eq!(s.title(), "untitled.look.ron — lookdev");
        s.set_param("grading.saturation", ParamValue::Float(0.5));
        assert!(s.is_dirty());
        assert!(s.title().contains('*'));
        s.saved(Path::new("/tmp/a.look.ron"));
        assert!(!s.is_dirty());
        assert_eq!(s.title(), "a.look.ron — lookdev");
        s.undo();
        assert!(s.is_dirty(), "undoing past the save is a change against the file");
    }

    #[test]
    fn save_open_revert() {
        let dir = crate::temp_dir("doc");
        let mut s = session();
        s.set_param("tonemap.exposure_ev", ParamValue::Float(2.0));
        s.save_to(&dir.join("mine")).unwrap();
        let path = dir.join("mine.look.ron");
        assert_eq!(s.file.path.as_deref(), Some(path.as_path()));
        assert!(!s.is_dirty());
        s.set_param("tonemap.exposure_ev", ParamValue::Float(3.0));
        s.revert().unwrap();
        assert_eq!(s.look().tonemap.exposure_ev, 2.0);
        assert!(!s.is_dirty());
        let mut other = session();
        assert!(other.open(&path).unwrap().is_empty());
        assert_eq!(other.look().tonemap.exposure_ev, 2.0);
        // A failed save keeps the document and reports the path.
        let err = other.save_to(&dir.join("none/x.look.ron")).unwrap_err().to_string();
        assert!(err.contains("does not exist"), "{err}");
        assert_eq!(other.file.path.as_deref(), Some(path.as_path()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn opening_a_shot_opens_its_look_and_names_both() {
        let mut s = session();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story-dolly-rack-focus.shot.ron");
        let (warnings, scene) = s.open_shot(&path).unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(scene, "story");
        assert_eq!(s.display_name(), "story-dolly-rack-focus.shot.ron · story-closeup.look.ron");
        assert!(!s.is_dirty());
        assert_eq!(s.document().story_look.dof.focal_depth_m, 3.6, "the shot's look is story mode's look");
        assert_eq!(s.look(), &LookSettings::default(), "the look-dev look stays");
        assert_eq!(s.shot().camera.keys.len(), 3);
        assert_eq!(s.history().undo_name(), Some("Open shot"));
    }

    #[test]
    fn saving_a_new_shot_writes_its_look_beside_it() {
        let dir = crate::temp_dir("shot-save");
        let mut s = session();
        let camera = *s.camera();
        s.edit_shot("Key camera", |shot| shot.set_camera_key(0.0, &camera));
        s.edit("Edit story look", |doc| doc.story_look.dof.focal_depth_m = 4.0);
        assert!(s.is_dirty());
        s.save_shot_to(&dir.join("pan")).unwrap();
        assert!(!s.shot_dirty() && !s.story_look_dirty());
        let shot = Shot::read(&dir.join("pan.shot.ron")).unwrap().value;
        assert_eq!(shot.look.as_deref(), Some("pan.look.ron"));
        assert_eq!(LookSettings::load(&dir.join("pan.look.ron")).unwrap().dof.focal_depth_m, 4.0);
        let mut other = session();
        other.open_shot(&dir.join("pan.shot.ron")).unwrap();
        assert_eq!(other.document().story_look.dof.focal_depth_m, 4.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_sequence_keeps_every_cuts_edits_through_cut_switches_undo_and_recovery() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story-sequence.sequence.ron");
        let mut s = session();
        let (warnings, scene) = s.open_sequence(&path).unwrap();
        assert!(warnings.is_empty() && scene == "story", "{warnings:?}");
        assert!(!s.is_dirty(), "opened: nothing to save");
        assert!(s.display_name().starts_with("story-sequence.sequence.ron › story-dolly-rack-focus.shot.ron"));
        // Edit the first cut's shot, switch to the second cut and edit its look.
        s.edit_shot("Shot timing", |shot| shot.duration_s = 6.5);
        s.edit_sequence("Edit cut 2", |q| q.editing = 1);
        assert_eq!(s.shot().duration_s, 4.0, "the second cut's shot is the document's now");
        s.edit("Edit story look", |doc| doc.story_look.tonemap.exposure_ev = 2.0);
        let doc = s.document().sequence.clone().unwrap();
        assert_eq!(doc.cut_shot(0).duration_s, 6.5, "the first cut kept its edit");
        assert_eq!(doc.cut_shot(2).duration_s, 6.5, "and the third, the same shot");
        assert_eq!(doc.cut_look(1).tonemap.exposure_ev, 2.0);
        assert!(s.sequence_dirty());
        // The recovery file brings the whole sequence back, dirty against its files.
        let recovery = recovery::Recovery::with_sequence_file(s.document(), None, Some(&path));
        let text = recovery.to_ron_string();
        let back: recovery::Recovery = ron::from_str(&text).unwrap();
        let mut other = session();
        other.recover(&back);
        assert_eq!(other.document().sequence, s.document().sequence);
        assert_eq!(other.sequence_file.path.as_deref(), Some(path.as_path()));
        assert!(other.sequence_dirty(), "recovered edits are unsaved");
        // Undo walks back through the cut switch to the first cut's edit.
        assert_eq!(s.undo().as_deref(), Some("Edit story look"));
        assert_eq!(s.undo().as_deref(), Some("Edit cut 2"));
        assert_eq!(s.shot().duration_s, 6.5, "back on the first cut, with its edit");
        assert_eq!(s.undo().as_deref(), Some("Shot timing"));
        assert!(!s.is_dirty(), "all undone: as opened");
    }

    /// `path` with `dir/..` folded (the disk not read), to compare where two paths lead.
    fn lexical(path: &Path) -> PathBuf {
        let mut out = PathBuf::new();
        for c in std::path::absolute(path).unwrap().components() {
            match c {
                std::path::Component::ParentDir => {
                    out.pop();
                }
                std::path::Component::CurDir => {}
                c => out.push(c),
            }
        }
        out
    }

    fn hdri_look(file: &str) -> LookSettings {
        let mut look = LookSettings::default();
        look.environment.source = lookdev_renderer::settings::EnvironmentSource::Hdri;
        look.environment.file = file.into();
        look
    }

    #[test]
    fn save_as_to_another_folder_names_the_same_hdri_and_undo_does_too() {
        let dir = crate::temp_dir("doc-rebase");
        let (looks, other) = (dir.join("looks"), dir.join("other"));
        std::fs::create_dir_all(&looks).unwrap();
        std::fs::create_dir_all(&other).unwrap();
        let hdri = looks.join("hdri/studio.hdr");
        let from = looks.join("a.look.ron");
        std::fs::write(&from, hdri_look("hdri/studio.hdr").to_ron_string()).unwrap();
        let mut s = session();
        s.open(&from).unwrap();
        s.set_param("tonemap.exposure_ev", ParamValue::Float(1.0));
        s.end_gesture();
        let to = other.join("b.look.ron");
        s.save_to(&to).unwrap();
        let saved = LookSettings::load(&to).unwrap();
        assert_eq!(saved.environment.file, "../looks/hdri/studio.hdr");
        assert_eq!(lexical(&saved.environment.resolved_file(Some(&to)).unwrap()), lexical(&hdri));
        assert_eq!(s.look(), &saved, "the document's look is the file's: the same HDRI from its new file");
        assert!(!s.is_dirty());
        // Undo past the save still names the same HDRI from the look's file now.
        assert_eq!(s.undo().as_deref(), Some("Tone mapping exposure"));
        assert_eq!(s.look().environment.file, "../looks/hdri/studio.hdr");
        // Saved again to the same file: nothing is rewritten.
        s.save_to(&to).unwrap();
        assert_eq!(LookSettings::load(&to).unwrap().environment.file, "../looks/hdri/studio.hdr");
        // A failed save to another folder leaves the document as it was.
        assert!(s.save_to(&dir.join("none/x.look.ron")).is_err());
        assert_eq!(s.look().environment.file, "../looks/hdri/studio.hdr");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_new_story_look_saved_beside_its_shot_names_the_hdri_it_named_from_the_working_folder() {
        let dir = crate::temp_dir("shot-rebase");
        let mut s = session();
        s.edit("Edit story look", |doc| doc.story_look = hdri_look("hdri/studio.hdr"));
        s.save_shot_to(&dir.join("pan")).unwrap();
        let look_path = dir.join("pan.look.ron");
        let saved = LookSettings::load(&look_path).unwrap();
        let wanted = lexical(Path::new("hdri/studio.hdr"));
        assert_eq!(lexical(&saved.environment.resolved_file(Some(&look_path)).unwrap()), wanted);
        assert_eq!(s.document().story_look, saved);
        assert!(!s.story_look_dirty());
        // The recovery keeps a story look without its file: it names the HDRI from the
        // working folder, as a recovered look of no file is read.
        let recovery = recovery::Recovery::of_session(&s);
        let kept = recovery.story_look.as_ref().expect("the story look differs from the look");
        assert_eq!(lexical(&kept.environment.resolved_file(None).unwrap()), wanted);
        let mut other = session();
        other.recover(&recovery);
        assert_eq!(other.story_look_file.path, None);
        let recovered = other.document().story_look.environment.resolved_file(None).unwrap();
        assert_eq!(lexical(&recovered), wanted);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_sequence_look_written_for_the_first_time_names_the_hdri_it_named() {
        let dir = crate::temp_dir("sequence-rebase");
        // Two shots; the second's look file is not on disk yet.
        let mut s = session();
        s.save_shot_to(&dir.join("b")).unwrap();
        std::fs::remove_file(dir.join("b.look.ron")).unwrap();
        let mut s = session();
        s.save_shot_to(&dir.join("a")).unwrap();
        s.new_sequence().unwrap();
        s.edit_sequence("Add cut", |q| {
            q.add_cut(&dir.join("b.shot.ron")).unwrap();
            q.editing = 1;
        });
        assert_eq!(s.story_look_file.path, None, "a look not on disk names its files from the working folder");
        s.edit("Edit story look", |doc| doc.story_look = hdri_look("hdri/studio.hdr"));
        s.save_sequence_to(&dir.join("cuts")).unwrap();
        let look_path = dir.join("b.look.ron");
        let saved = LookSettings::load(&look_path).unwrap();
        let resolved = saved.environment.resolved_file(Some(&look_path)).unwrap();
        assert_eq!(lexical(&resolved), lexical(Path::new("hdri/studio.hdr")));
        assert_eq!(s.document().story_look, saved, "the edited cut's look is the file's");
        assert_eq!(s.story_look_file.path.as_deref(), Some(look_path.as_path()));
        assert!(!s.is_dirty(), "{}", s.title());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn values_are_clamped_and_steps_named_from_the_diff() {
        let mut s = session();
        s.set_param("dof.focal_depth_m", ParamValue::Float(-5.0));
        assert_eq!(s.look().dof.focal_depth_m, 0.0);
        let mut look = s.look().clone();
        look.ssao.wide_radius_m = 2.0;
        look.ssao.tight_radius_m = 0.5;
        s.end_gesture();
        s.set_look(look);
        assert_eq!(s.history().undo_name(), Some("Edit SSAO"));
        assert!(!s.set_look(s.look().clone()), "no change, no step");
    }
}
