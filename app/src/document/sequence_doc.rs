//! A sequence open in the editor ([`SequenceDoc`]): the cut list with every shot and look
//! it names loaded, and which cut is edited in place.
//!
//! 1. Paths are kept resolved (the sequence file's relative paths joined to its folder), so
//!    the document means the same files wherever it is saved; [`SequenceDoc::to_file`]
//!    writes them relative to the folder of the file being written.
//! 2. Each shot file and each look file is loaded once, however many cuts name it (the
//!    shipped sequence cuts back to its first shot): editing a shot edits every cut of it.
//!    A cut's look is its own (`look`), else its shot's look file, else a look beside the
//!    shot (`NAME.look.ron`), the defaults until it is saved.
//! 3. The document's `shot` and `story_look` are the edited cut's shot and look, so the
//!    timeline, the panels and keying work on a sequence as on a lone shot;
//!    [`SequenceDoc::sync`] copies them back after every edit (the session's funnel calls
//!    it), so the two copies never differ.
//! 4. Sequence time maps to a cut and shot time by [`Sequence::at`], the function the
//!    command line renders with; the editor's end of the sequence shows the last cut's last
//!    instant.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use lookdev_renderer::{Camera, LookSettings};
use serde::{Deserialize, Serialize};

use crate::timeline::sequence::{Cut, CutTime, Sequence};
use crate::timeline::shot::{Shot, ShotSample};

/// One shot file a cut names, loaded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadedShot {
    pub path: PathBuf,
    pub shot: Shot,
}

/// One look file a cut shows, loaded (the defaults for a look not yet on disk).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadedLook {
    pub path: PathBuf,
    pub look: LookSettings,
}

/// The open sequence (the recovery file keeps it whole, as it is).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SequenceDoc {
    /// The cut list, its paths resolved.
    pub sequence: Sequence,
    pub shots: Vec<LoadedShot>,
    pub looks: Vec<LoadedLook>,
    /// The cut edited in place: its shot and look are the document's.
    pub editing: usize,
}

/// What loading a sequence's files gives: the sequence, the reader's warnings and the scene
/// its shots are of.
pub struct OpenedSequence {
    pub doc: SequenceDoc,
    pub warnings: Vec<String>,
    pub scene: String,
}

/// The look file a shot without one gets: `NAME.look.ron` beside `NAME.shot.ron`.
fn look_beside(shot_path: &Path) -> PathBuf {
    let name = shot_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = name.strip_suffix(".shot.ron").or_else(|| name.strip_suffix(".ron")).unwrap_or(&name);
    shot_path.with_file_name(format!("{stem}.look.ron"))
}

/// `path` relative to `folder` where it lies inside it, else as it is.
pub fn relative_to(path: &Path, folder: &Path) -> PathBuf {
    path.strip_prefix(folder).map(Path::to_path_buf).unwrap_or_else(|_| path.to_path_buf())
}

impl SequenceDoc {
    /// Read the sequence at `path` and every shot and look it names. Fails with one
    /// sentence (the file and what is wrong) when a file cannot be read, a trim leaves its
    /// shot, or the shots are of different scenes.
    pub fn read(path: &Path) -> Result<OpenedSequence> {
        let loaded = Sequence::read(path)?;
        let mut warnings = loaded.warnings;
        let mut sequence = loaded.value;
        for i in 0..sequence.cuts.len() {
            let shot_path = sequence.shot_path(i, path);
            let look_path = sequence.look_path(i, path);
            sequence.cuts[i].shot = shot_path;
            sequence.cuts[i].look = look_path;
        }
        sequence.volumes = sequence.volumes.as_ref().map(|v| path.parent().unwrap_or(Path::new(".")).join(v));
        let mut doc = SequenceDoc { sequence, shots: Vec::new(), looks: Vec::new(), editing: 0 };
        let mut scene: Option<String> = None;
        for i in 0..doc.sequence.cuts.len() {
            let shot_path = doc.sequence.cuts[i].shot.clone();
            warnings.extend(doc.load_shot(&shot_path)?);
            let shot = doc.shot_of(&shot_path).expect("just loaded");
            let shot_scene = shot.scene_ref(&shot_path);
            match &scene {
                None => scene = Some(shot_scene),
                Some(first) if *first != shot_scene => bail!(
                    "{}: cuts[{i}] ({}) is of the scene \"{shot_scene}\", the first cut's of \"{first}\": a sequence shows one scene",
                    path.display(),
                    shot_path.display()
                ),
                Some(_) => {}
            }
            let look_path = doc.look_path_of_cut(i);
            warnings.extend(doc.load_look(&look_path)?);
        }
        if let Some(first) = doc.sequence.check_trims(&doc.durations_s()).first() {
            bail!("{}: {first}", path.display());
        }
        Ok(OpenedSequence { doc, warnings, scene: scene.unwrap_or_default() })
    }

    /// A new sequence of one cut: the whole of the shot saved at `shot_path`, with `look`
    /// (its look file `look_path`, or none yet).
    pub fn of_shot(shot_path: &Path, shot: &Shot, look_path: Option<&Path>, look: &LookSettings) -> SequenceDoc {
        let name = shot.name.clone();
        let cut = Cut { shot: shot_path.to_path_buf(), in_s: 0.0, out_s: None, look: None };
        let sequence = Sequence {
            version: 1,
            name: format!("{name} sequence"),
            frame_rate: shot.frame_rate,
            cuts: vec![cut],
            volumes: None,
        };
        let look_path = look_path.map(Path::to_path_buf).unwrap_or_else(|| look_beside(shot_path));
        SequenceDoc {
            sequence,
            shots: vec![LoadedShot { path: shot_path.to_path_buf(), shot: shot.clone() }],
            looks: vec![LoadedLook { path: look_path, look: look.clone() }],
            editing: 0,
        }
    }

    /// Load the shot at `path` unless it is loaded; returns the reader's warnings.
    fn load_shot(&mut self, path: &Path) -> Result<Vec<String>> {
        if self.shot_of(path).is_some() {
            return Ok(Vec::new());
        }
        let loaded = Shot::read(path)?;
        self.shots.push(LoadedShot { path: path.to_path_buf(), shot: loaded.value });
        Ok(loaded.warnings)
    }

    /// Load the look at `path` unless it is loaded (the defaults when no such file exists
    /// yet: a shot without a look file); returns the reader's warnings.
    fn load_look(&mut self, path: &Path) -> Result<Vec<String>> {
        if self.looks.iter().any(|l| l.path == path) {
            return Ok(Vec::new());
        }
        let (look, warnings) = if path.exists() {
            let loaded = LookSettings::read(path)?;
            (loaded.value, loaded.warnings)
        } else {
            (LookSettings::default(), Vec::new())
        };
        self.looks.push(LoadedLook { path: path.to_path_buf(), look });
        Ok(warnings)
    }

    /// Append a cut of the whole shot at `path` (read from disk unless already loaded).
    pub fn add_cut(&mut self, path: &Path) -> Result<Vec<String>> {
        let mut warnings = self.load_shot(path)?;
        let shot = self.shot_of(path).expect("just loaded");
        let look_path = shot.look_path(path).unwrap_or_else(|| look_beside(path));
        warnings.extend(self.load_look(&look_path)?);
        self.sequence.cuts.push(Cut { shot: path.to_path_buf(), in_s: 0.0, out_s: None, look: None });
        Ok(warnings)
    }

    pub fn shot_of(&self, path: &Path) -> Option<&Shot> {
        self.shots.iter().find(|s| s.path == path).map(|s| &s.shot)
    }

    /// Cut `i`'s shot.
    pub fn cut_shot(&self, i: usize) -> &Shot {
        self.shot_of(&self.sequence.cuts[i].shot).expect("every cut's shot is loaded")
    }

    /// The look file cut `i` shows: its own, else its shot's, else the one beside its shot.
    pub fn look_path_of_cut(&self, i: usize) -> PathBuf {
        let cut = &self.sequence.cuts[i];
        if let Some(look) = &cut.look {
            return look.clone();
        }
        self.shot_of(&cut.shot).and_then(|s| s.look_path(&cut.shot)).unwrap_or_else(|| look_beside(&cut.shot))
    }

    /// Cut `i`'s look.
    pub fn cut_look(&self, i: usize) -> &LookSettings {
        let path = self.look_path_of_cut(i);
        &self.looks.iter().find(|l| l.path == path).expect("every cut's look is loaded").look
    }

    /// Each cut's shot's duration, seconds.
    pub fn durations_s(&self) -> Vec<f32> {
        (0..self.sequence.cuts.len()).map(|i| self.cut_shot(i).duration_s).collect()
    }

    /// The sequence's length, seconds.
    pub fn duration_s(&self) -> f32 {
        self.sequence.duration_s(&self.durations_s())
    }

    /// Where each cut starts in sequence time, seconds, and its length.
    pub fn cut_spans_s(&self) -> Vec<(f32, f32)> {
        let mut start = 0.0;
        let lengths = self.sequence.cut_lengths_s(&self.durations_s());
        lengths
            .into_iter()
            .map(|length| {
                let span = (start, length);
                start += length;
                span
            })
            .collect()
    }

    /// The cut and shot time at sequence time `time_s`; at (and past) the end, the last
    /// cut's last instant.
    pub fn at(&self, time_s: f32) -> CutTime {
        let durations = self.durations_s();
        self.sequence.at(time_s.max(0.0), &durations).unwrap_or_else(|| {
            let last = self.sequence.cuts.len() - 1;
            let cut = &self.sequence.cuts[last];
            CutTime { cut: last, shot_time_s: cut.out_s.unwrap_or(durations[last]) }
        })
    }

    /// What the sequence shows at `time_s`: the cut's shot sampled with the cut's look.
    pub fn sample(&self, time_s: f32, fallback: &Camera) -> (CutTime, ShotSample) {
        let at = self.at(time_s);
        (at, self.cut_shot(at.cut).sample(at.shot_time_s, self.cut_look(at.cut), fallback))
    }

    /// Sequence time minus this, for the edited cut, is its shot's time (the timeline draws
    /// that shot's keys in sequence time).
    pub fn shot_offset_s(&self) -> f32 {
        let (start, _) = self.cut_spans_s()[self.editing];
        start - self.sequence.cuts[self.editing].in_s
    }

    /// Copy the document's shot and look (the edited cut's) back into the loaded files.
    pub fn sync(&mut self, shot: &Shot, look: &LookSettings) {
        let cut_shot = self.sequence.cuts[self.editing].shot.clone();
        let look_path = self.look_path_of_cut(self.editing);
        if let Some(s) = self.shots.iter_mut().find(|s| s.path == cut_shot) {
            s.shot = shot.clone();
        }
        if let Some(l) = self.looks.iter_mut().find(|l| l.path == look_path) {
            l.look = look.clone();
        }
    }

    /// Move cut `from` to position `to` (the cuts after it close up); the edited cut stays
    /// the same cut.
    pub fn move_cut(&mut self, from: usize, to: usize) {
        let n = self.sequence.cuts.len();
        if from >= n || to >= n || from == to {
            return;
        }
        let cut = self.sequence.cuts.remove(from);
        self.sequence.cuts.insert(to, cut);
        let e = self.editing;
        self.editing = if e == from {
            to
        } else if from < e && to >= e {
            e - 1
        } else if from > e && to <= e {
            e + 1
        } else {
            e
        };
    }

    /// Trim cut `i` to `in_s`..`out_s` of its shot's time, kept inside the shot and at least
    /// `min_length_s` long.
    pub fn trim(&mut self, i: usize, in_s: f32, out_s: f32, min_length_s: f32) {
        let duration = self.cut_shot(i).duration_s;
        let in_s = in_s.clamp(0.0, (duration - min_length_s).max(0.0));
        let out_s = out_s.clamp((in_s + min_length_s).min(duration), duration);
        let cut = &mut self.sequence.cuts[i];
        cut.in_s = in_s;
        cut.out_s = Some(out_s);
    }

    /// Remove cut `i` (not the last one left); the files only it named are dropped.
    pub fn remove_cut(&mut self, i: usize) -> bool {
        if self.sequence.cuts.len() <= 1 || i >= self.sequence.cuts.len() {
            return false;
        }
        self.sequence.cuts.remove(i);
        if self.editing > i || self.editing >= self.sequence.cuts.len() {
            self.editing = self.editing.saturating_sub(1);
        }
        let shots: Vec<PathBuf> = self.sequence.cuts.iter().map(|c| c.shot.clone()).collect();
        self.shots.retain(|s| shots.contains(&s.path));
        let looks: Vec<PathBuf> = (0..self.sequence.cuts.len()).map(|c| self.look_path_of_cut(c)).collect();
        self.looks.retain(|l| looks.contains(&l.path));
        true
    }

    /// The sequence as its file at `path` says it: paths relative to that file's folder.
    pub fn to_file(&self, path: &Path) -> Sequence {
        let folder = path.parent().unwrap_or(Path::new(""));
        let mut sequence = self.sequence.clone();
        for cut in &mut sequence.cuts {
            cut.shot = relative_to(&cut.shot, folder);
            cut.look = cut.look.as_ref().map(|l| relative_to(l, folder));
        }
        sequence.volumes = sequence.volumes.as_ref().map(|v| relative_to(v, folder));
        sequence
    }

    /// A cut's name on the timeline: its shot's file name without `.shot.ron`, and its own
    /// look's where it has one.
    pub fn cut_label(&self, i: usize) -> String {
        let stem = |p: &Path| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            name.trim_end_matches(".ron").trim_end_matches(".shot").trim_end_matches(".look").to_string()
        };
        let cut = &self.sequence.cuts[i];
        match &cut.look {
            Some(look) => format!("{} · {}", stem(&cut.shot), stem(look)),
            None => stem(&cut.shot),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story-sequence.sequence.ron")
    }

    #[test]
    fn the_shipped_sequence_loads_each_file_once_and_maps_time_as_the_command_line_does() {
        let opened = SequenceDoc::read(&preset()).unwrap();
        assert!(opened.warnings.is_empty(), "{:?}", opened.warnings);
        assert_eq!(opened.scene, "story");
        let doc = opened.doc;
        assert_eq!(doc.sequence.cuts.len(), 3);
        assert_eq!(doc.shots.len(), 2, "the first and last cut share a shot");
        assert_eq!(doc.cut_spans_s(), [(0.0, 2.0), (2.0, 3.0), (5.0, 2.0)]);
        assert_eq!(doc.duration_s(), 7.0);
        let durations = doc.durations_s();
        for frame in 0..(7 * 24) {
            let t = frame as f32 / 24.0;
            assert_eq!(Some(doc.at(t)), doc.sequence.at(t, &durations), "frame {frame}");
        }
        assert_eq!(doc.at(7.0), CutTime { cut: 2, shot_time_s: 6.0 }, "the end shows the last instant");
        assert_ne!(doc.cut_look(1), doc.cut_look(0), "the middle cut has a look of its own");
        assert_eq!(doc.cut_label(1), "story-side-push · warm-dusk");
        // Written back beside the preset, the paths are the file's own.
        let file = doc.to_file(&preset());
        assert_eq!(file, Sequence::read(&preset()).unwrap().value);
    }

    #[test]
    fn moving_trimming_and_removing_cuts_keep_the_edited_cut() {
        let mut doc = SequenceDoc::read(&preset()).unwrap().doc;
        doc.editing = 1;
        doc.move_cut(0, 2);
        assert_eq!(doc.editing, 0, "the edited cut moved up one");
        assert_eq!(doc.cut_label(0), "story-side-push · warm-dusk");
        doc.move_cut(0, 1);
        assert_eq!(doc.editing, 1);
        doc.trim(1, -1.0, 99.0, 1.0 / 24.0);
        let cut = &doc.sequence.cuts[1];
        assert_eq!((cut.in_s, cut.out_s), (0.0, Some(doc.cut_shot(1).duration_s)), "kept inside the shot");
        doc.trim(1, 2.0, 1.0, 0.5);
        assert_eq!((doc.sequence.cuts[1].in_s, doc.sequence.cuts[1].out_s), (2.0, Some(2.5)), "at least the minimum");
        assert!(doc.remove_cut(1));
        assert_eq!(doc.editing, 1, "the edited cut removed, the one in its place is edited");
        assert_eq!(doc.shots.len(), 1, "the removed cut's shot is dropped");
        assert_eq!(doc.looks.len(), 1, "and its look");
        assert!(doc.remove_cut(0));
        assert_eq!(doc.editing, 0);
        assert!(!doc.remove_cut(0), "the last cut stays");
    }
}
