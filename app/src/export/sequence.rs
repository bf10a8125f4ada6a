//! A sequence resolved for a runtime ([`sequence_export`]): its cuts in order, each with its
//! span of sequence time ([`Sequence::cut_spans_s`], what [`Sequence::at`] and so
//! `lookdev render --sequence` map a time with), the part of its shot it shows, the look it
//! starts from, and its shot's keys or samples trimmed to that part. Each cut carries its
//! own curves, so that a runtime never interpolates across a cut: at a cut the camera and
//! the look switch at once.

use std::path::Path;

use anyhow::{Result, bail};
use lookdev_renderer::{Camera, LookSettings};

use super::environment::{EnvironmentResolver, GameEnvironment};
use super::shot::{Animate, fallback_camera, resolved_shot, sky_sun};
use super::{GameCut, GameExport, GameLook, GameSequence, check_bake_fps, look_export};
use crate::timeline::sequence::Sequence;
use crate::timeline::shot::Shot;

/// What one cut of a sequence shows: its shot, the look it starts from (the cut's own, else
/// the shot's, else the defaults), that look's environment resolved (None: as
/// [`look_export`] resolves it, reading no file) and the camera its shot falls back to
/// without camera keys.
pub struct CutSource {
    pub shot: Shot,
    pub look: LookSettings,
    pub environment: Option<GameEnvironment>,
    pub fallback: Camera,
}

impl CutSource {
    /// The cut's look resolved for a runtime, with its environment.
    fn game_look(&self) -> GameLook {
        let mut look = look_export(&self.look, "").look;
        if let Some(environment) = &self.environment {
            look.environment = Some(environment.clone());
        }
        look
    }
}

/// The sequence's name from its file name: `presets/story-sequence.sequence.ron` gives
/// `story-sequence`.
pub fn sequence_name(path: &Path) -> String {
    super::file_name_without(path, ".sequence.ron")
}

/// The shot times a cut is baked at, `fps` samples per second on the sequence's grid: the
/// cut spans `start_s..end_s` of sequence time and shows `in_s..out_s` of its shot, and each
/// sequence time `n / fps` (in f32, as `render --sequence --fps` computes a frame's time)
/// inside the span gives the shot time `in_s + (n / fps - start_s)` that [`Sequence::at`]
/// gives for it. The first sample is at `in_s` and the last at `out_s`, added when they are
/// not on the grid, so that a runtime interpolates inside the cut only.
pub fn cut_bake_times((start_s, end_s): (f32, f32), (in_s, out_s): (f32, f32), fps: f32) -> Vec<f32> {
    let mut times = vec![in_s];
    let mut n = (f64::from(start_s) * f64::from(fps)).floor().max(0.0) as u64;
    loop {
        let time_s = n as f32 / fps;
        if time_s >= end_s {
            break;
        }
        let shot_time_s = in_s + (time_s - start_s);
        if time_s >= start_s && times.last().is_some_and(|&t| shot_time_s > t) && shot_time_s < out_s {
            times.push(shot_time_s);
        }
        n += 1;
    }
    if times.last().is_some_and(|&t| t < out_s) {
        times.push(out_s);
    }
    times
}

/// A sequence export: the first cut's look as its `look` and the sequence with every cut
/// ([`GameCut`]): keys trimmed to the cut's part of its shot, or, with `bake` (samples per
/// second, see [`check_bake_fps`]), samples at [`cut_bake_times`]. `cuts` has one entry per
/// cut of `sequence`, in order.
pub fn sequence_export(sequence: &Sequence, cuts: &[CutSource], source: &str, bake: Option<f32>) -> GameExport {
    let durations_s: Vec<f32> = cuts.iter().map(|c| c.shot.duration_s).collect();
    let spans = sequence.cut_spans_s(&durations_s);
    let game_cuts: Vec<GameCut> = sequence
        .cuts
        .iter()
        .zip(cuts)
        .zip(&spans)
        .map(|((cut, shown), &(start_s, end_s))| {
            let out_s = cut.out_s.unwrap_or(shown.shot.duration_s);
            let animate = match bake {
                None => Animate::Keys { trim: Some((cut.in_s, out_s)) },
                Some(fps) => Animate::Baked { fps, times_s: cut_bake_times((start_s, end_s), (cut.in_s, out_s), fps) },
            };
            GameCut {
                shot_file: cut.shot.to_string_lossy().replace('\\', "/"),
                start_s,
                end_s,
                in_s: cut.in_s,
                out_s,
                look: shown.game_look(),
                shot: resolved_shot(&shown.shot, &shown.look, &shown.fallback, animate),
            }
        })
        .collect();
    let first_look = cuts.first().map_or_else(LookSettings::default, |c| c.look.clone());
    let mut export = look_export(&first_look, source);
    if let Some(first) = cuts.first() {
        export.look = first.game_look();
    }
    GameExport {
        sequences: vec![GameSequence {
            name: sequence.name.clone(),
            frame_rate: sequence.frame_rate,
            duration_s: spans.last().map_or(0.0, |s| s.1),
            cuts: game_cuts,
        }],
        ..export
    }
}

/// Reads the sequence at `sequence_path`, each cut's shot and look (resolved against the
/// sequence and shot files as `lookdev render --sequence` resolves them) and, for a shot
/// without camera keys, its scene's camera, checks the trims, and resolves it for a runtime.
/// Returns the export and the readers' warnings.
pub fn read_sequence_export(sequence_path: &Path, bake: Option<f32>) -> Result<(GameExport, Vec<String>)> {
    if let Some(fps) = bake {
        check_bake_fps(fps)?;
    }
    let loaded = Sequence::read(sequence_path)?;
    let mut warnings = loaded.warnings;
    let sequence = loaded.value;
    let mut cuts = Vec::new();
    let mut resolver = EnvironmentResolver::default();
    for i in 0..sequence.cuts.len() {
        let shot_path = sequence.shot_path(i, sequence_path);
        let loaded = Shot::read(&shot_path)?;
        warnings.extend(loaded.warnings);
        let shot = loaded.value;
        let look_path = sequence.look_path(i, sequence_path).or_else(|| shot.look_path(&shot_path));
        let mut look = match &look_path {
            Some(look_path) => {
                let look = LookSettings::read(look_path)?;
                warnings.extend(look.warnings);
                look.value
            }
            None => LookSettings::default(),
        };
        crate::look_files::anchor(&mut look, look_path.as_deref());
        let fallback = fallback_camera(&shot, &shot_path)?;
        let sun = sky_sun(&shot, &shot_path, &look)?;
        let environment = Some(resolver.resolve(&look, look_path.as_deref(), sun)?);
        cuts.push(CutSource { shot, look, environment, fallback });
    }
    warnings.extend(resolver.warnings);
    let durations_s: Vec<f32> = cuts.iter().map(|c| c.shot.duration_s).collect();
    if let Some(first) = sequence.check_trims(&durations_s).first() {
        bail!("{}: {first}", sequence_path.display());
    }
    Ok((sequence_export(&sequence, &cuts, &sequence_name(sequence_path), bake), warnings))
}
