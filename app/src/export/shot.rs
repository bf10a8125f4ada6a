//! A shot resolved for a runtime ([`game_shot`]): its camera and keyed look parameters as
//! keys with the slopes they actually have, or baked at a fixed rate with [`Shot::sample`];
//! for a sequence's cut, only the part of them the cut shows ([`Animate`]).

use std::path::Path;

use anyhow::{Result, bail};
use glam::Quat;
use lookdev_renderer::settings::{EnvironmentSource, ParamDesc, ParamKind};
use lookdev_renderer::{Camera, LookSettings};

use super::environment::EnvironmentResolver;
use super::{GameAnimation, GameCameraKey, GameExport, GameSample, GameScalarKey, GameShot, GameTrack, look_export};
use crate::timeline::curve::{self, Interpolation, ScalarKey};
use crate::timeline::shot::{CameraKey, ParamTrack, Shot, orientation_of};

/// A key's interpolation as the export names it.
fn interpolation_name(interpolation: Interpolation) -> String {
    match interpolation {
        Interpolation::Constant => "Constant",
        Interpolation::Linear => "Linear",
        Interpolation::Smooth => "Smooth",
        Interpolation::EaseInOut => "EaseInOut",
    }
    .to_string()
}

/// The camera track's curves, built exactly as [`Shot::camera_at`] builds them: one scalar
/// curve per position axis and one for the FOV (degrees), each key with the camera key's
/// interpolation and automatic tangents, and the orientations.
struct CameraCurves {
    axes: [Vec<ScalarKey>; 3],
    fov: Vec<ScalarKey>,
    rotations: Vec<(f32, Quat, Interpolation)>,
}

impl CameraCurves {
    fn new(keys: &[CameraKey]) -> CameraCurves {
        let axis = |i: usize| keys.iter().map(|k| ScalarKey::new(k.time_s, k.position[i], k.interpolation)).collect();
        CameraCurves {
            axes: [axis(0), axis(1), axis(2)],
            fov: keys.iter().map(|k| ScalarKey::new(k.time_s, k.fov_y_deg, k.interpolation)).collect(),
            rotations: keys.iter().map(|k| (k.time_s, k.quat(), k.interpolation)).collect(),
        }
    }
}

/// The camera keys a shot export animates: the shot's, or, when it has none, one `Constant`
/// key holding `fallback` (the camera [`Shot::sample`] then gives), with the clip planes that
/// go with them.
fn camera_keys(shot: &Shot, fallback: &Camera) -> (Vec<CameraKey>, f32, f32) {
    if shot.camera.keys.is_empty() {
        (vec![CameraKey::from_camera(0.0, fallback, Interpolation::Constant)], fallback.near_m, fallback.far_m)
    } else {
        (shot.camera.keys.clone(), shot.camera.near_m, shot.camera.far_m)
    }
}

/// A track and its parameter.
type SampledTrack<'a> = (&'a ParamTrack, &'static ParamDesc);

/// The tracks [`Shot::sample`] applies (a known parameter, at least one key), with their
/// parameters, in the shot's order.
fn sampled_tracks(shot: &Shot) -> Vec<SampledTrack<'_>> {
    shot.tracks.iter().filter(|t| !t.keys.is_empty()).filter_map(|t| Some((t, LookSettings::param(&t.path)?))).collect()
}

/// The sample times of a bake at `fps`: `n / fps` (in f32, as `lookdev render --shot
/// --frames` computes them) for n = 0..=floor(duration * fps), then the end when it is not
/// on the grid.
pub fn bake_times(duration_s: f32, fps: f32) -> Vec<f32> {
    let duration_s = duration_s.max(0.0);
    let last = (f64::from(duration_s) * f64::from(fps)).floor() as u64;
    let mut times: Vec<f32> = (0..=last).map(|n| n as f32 / fps).filter(|&t| t <= duration_s).collect();
    if times.last().is_none_or(|&t| t < duration_s) {
        times.push(duration_s);
    }
    times
}

/// The most samples per second `--bake` takes.
pub const MAX_BAKE_FPS: f32 = 1000.0;

/// Checks a `--bake` rate; the error is one sentence.
pub fn check_bake_fps(fps: f32) -> Result<()> {
    if !(fps > 0.0 && fps <= MAX_BAKE_FPS) {
        bail!("--bake {fps} must be more than 0 and at most {MAX_BAKE_FPS} samples per second");
    }
    Ok(())
}

/// How a shot's animation is exported: as keys (all of them, or those that shape the curves
/// over a cut's part `(in_s, out_s)` of the shot), or baked at these shot times.
pub(super) enum Animate {
    Keys { trim: Option<(f32, f32)> },
    Baked { fps: f32, times_s: Vec<f32> },
}

/// A shot resolved for a runtime: its keys with the slopes they have, or, with `bake`
/// (samples per second, see [`check_bake_fps`]), samples of [`Shot::sample`]. `base` is the
/// look the shot starts from and `fallback` the camera it uses when it has no camera keys
/// (the scene's, as `lookdev render --shot` uses).
pub fn game_shot(shot: &Shot, base: &LookSettings, fallback: &Camera, bake: Option<f32>) -> GameShot {
    let animate = match bake {
        None => Animate::Keys { trim: None },
        Some(fps) => Animate::Baked { fps, times_s: bake_times(shot.duration_s, fps) },
    };
    resolved_shot(shot, base, fallback, animate)
}

/// [`game_shot`] with the animation exported as `animate` says.
pub(super) fn resolved_shot(shot: &Shot, base: &LookSettings, fallback: &Camera, animate: Animate) -> GameShot {
    let (keys, near_m, far_m) = camera_keys(shot, fallback);
    let tracks = sampled_tracks(shot);
    let animation = match animate {
        Animate::Keys { trim } => keys_animation(&keys, &tracks, trim),
        Animate::Baked { fps, times_s } => baked_animation(shot, &keys, &tracks, (base, fallback), fps, times_s),
    };
    let base_values = LookSettings::params()
        .iter()
        .filter(|p| p.keyable)
        .filter_map(|p| Some((p.path.to_string(), base.get(p.path)?.as_f32()?)))
        .collect();
    GameShot {
        name: shot.name.clone(),
        duration_s: shot.duration_s,
        frame_rate: shot.frame_rate,
        scene: shot.scene.clone(),
        near_m,
        far_m,
        base_values,
        animation,
    }
}

/// The keys (time-sorted) that shape a curve between shot times `in_s` and `out_s`: those
/// inside, the last at or before `in_s` and the first at or after `out_s` (a curve holds its
/// end keys outside them), and `context` more keys on either side.
fn trim_keys<K>(keys: Vec<K>, time_s: impl Fn(&K) -> f32, (in_s, out_s): (f32, f32), context: usize) -> Vec<K> {
    let last = keys.len().saturating_sub(1);
    let first = keys.iter().rposition(|k| time_s(k) <= in_s).unwrap_or(0).saturating_sub(context);
    let end = keys.iter().position(|k| time_s(k) >= out_s).unwrap_or(last).saturating_add(context).min(last);
    keys.into_iter().skip(first).take((end + 1).saturating_sub(first)).collect()
}

/// The keys with their slopes; with `trim`, only those that shape the curves over that part
/// of the shot ([`trim_keys`]): the camera keeps one more key either side, which the
/// `Smooth` orientation's control points at the kept end keys are computed from.
fn keys_animation(keys: &[CameraKey], tracks: &[SampledTrack<'_>], trim: Option<(f32, f32)>) -> GameAnimation {
    let (camera, tracks) = all_keys(keys, tracks);
    let Some(span) = trim else {
        return GameAnimation::Keys { camera, tracks };
    };
    GameAnimation::Keys {
        camera: trim_keys(camera, |k| k.time_s, span, 1),
        tracks: tracks.into_iter().map(|t| GameTrack { keys: trim_keys(t.keys, |k| k.time_s, span, 0), ..t }).collect(),
    }
}

/// Every camera key and track key with the slopes it has on its curve.
fn all_keys(keys: &[CameraKey], tracks: &[SampledTrack<'_>]) -> (Vec<GameCameraKey>, Vec<GameTrack>) {
    let curves = CameraCurves::new(keys);
    let mut orientations: Vec<Quat> = keys.iter().map(CameraKey::quat).collect();
    curve::make_sign_continuous(&mut orientations);
    let camera = keys
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let slopes = curves.axes.each_ref().map(|axis| curve::key_tangents(axis, i));
            let (fov_in_slope, fov_out_slope) = curve::key_tangents(&curves.fov, i);
            GameCameraKey {
                time_s: k.time_s,
                position: k.position,
                orientation: orientations[i].to_array(),
                fov_y_deg: k.fov_y_deg,
                interpolation: interpolation_name(k.interpolation),
                position_in_slope: slopes.map(|s| s.0),
                position_out_slope: slopes.map(|s| s.1),
                fov_in_slope,
                fov_out_slope,
            }
        })
        .collect();
    let tracks = tracks
        .iter()
        .map(|(track, param)| {
            let (min, max) = match param.kind {
                ParamKind::Float { min, max, .. } => (min, max),
                _ => (f32::NEG_INFINITY, f32::INFINITY),
            };
            let keys = track
                .keys
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let (in_slope, out_slope) = curve::key_tangents(&track.keys, i);
                    GameScalarKey {
                        time_s: k.time_s,
                        value: k.value,
                        interpolation: interpolation_name(k.interpolation),
                        in_slope,
                        out_slope,
                    }
                })
                .collect();
            GameTrack { path: track.path.clone(), unit: param.unit.to_string(), min, max, keys }
        })
        .collect();
    (camera, tracks)
}

/// The shot sampled at `times_s` (shot time) with [`Shot::sample`] from `base` and `fallback`
/// (the look it starts from and its camera without keys); `fps` is the rate the file names.
fn baked_animation(
    shot: &Shot,
    keys: &[CameraKey],
    tracks: &[SampledTrack<'_>],
    (base, fallback): (&LookSettings, &Camera),
    fps: f32,
    times_s: Vec<f32>,
) -> GameAnimation {
    let curves = CameraCurves::new(keys);
    let paths: Vec<String> = tracks.iter().map(|(t, _)| t.path.clone()).collect();
    let mut previous: Option<Quat> = None;
    let samples = times_s
        .into_iter()
        .map(|time_s| {
            let sample = shot.sample(time_s, base, fallback);
            // The FOV in degrees and the orientation as `Shot::camera_at` computes them
            // (its camera holds the FOV in radians and the orientation as a target and up).
            let t = time_s.clamp(0.0, shot.duration_s.max(0.0));
            let fov_y_deg = curve::sample_scalar(&curves.fov, t).unwrap_or(sample.camera.fov_y_rad.to_degrees());
            let q = curve::sample_orientation(&curves.rotations, t).unwrap_or_else(|| orientation_of(&sample.camera));
            let q = previous.map_or(q, |p| curve::same_hemisphere(q, p));
            previous = Some(q);
            let values = paths.iter().filter_map(|p| Some((p.clone(), sample.look.get(p)?.as_f32()?))).collect();
            GameSample { time_s, position: sample.camera.eye.to_array(), orientation: q.to_array(), fov_y_deg, values }
        })
        .collect();
    GameAnimation::Baked { fps, paths, samples }
}

/// A shot export: `base` (the look the shot starts from) resolved as its `look`, and the
/// shot ([`game_shot`]).
pub fn shot_export(shot: &Shot, base: &LookSettings, fallback: &Camera, source: &str, bake: Option<f32>) -> GameExport {
    GameExport { shots: vec![game_shot(shot, base, fallback, bake)], ..look_export(base, source) }
}

/// The shot's name from its file name: `presets/game-flyover.shot.ron` gives `game-flyover`.
pub fn shot_name(path: &Path) -> String {
    super::file_name_without(path, ".shot.ron")
}

/// The camera a shot shows when it has no camera keys: its scene's default camera, as
/// `lookdev render --shot` uses (the scene is loaded only then).
pub(super) fn fallback_camera(shot: &Shot, shot_path: &Path) -> Result<Camera> {
    if shot.camera.keys.is_empty() {
        Ok(crate::scene_loading::load_scene(&shot.scene_ref(shot_path))?.default_camera())
    } else {
        // Not used: the shot's own keys give the camera.
        Ok(Camera::framing((glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0)), 45f32.to_radians()))
    }
}

/// Reads the shot at `shot_path` and what it starts from (its look, resolved against the
/// shot file, else the defaults; its scene's camera when it has no camera keys) and
/// resolves it for a runtime. Returns the export and the readers' warnings.
pub fn read_shot_export(shot_path: &Path, bake: Option<f32>) -> Result<(GameExport, Vec<String>)> {
    if let Some(fps) = bake {
        check_bake_fps(fps)?;
    }
    let loaded = Shot::read(shot_path)?;
    let mut warnings = loaded.warnings;
    let shot = loaded.value;
    let look_path = shot.look_path(shot_path);
    let mut base = match &look_path {
        Some(look_path) => {
            let look = LookSettings::read(look_path)?;
            warnings.extend(look.warnings);
            look.value
        }
        None => LookSettings::default(),
    };
    crate::look_files::anchor(&mut base, look_path.as_deref());
    let fallback = fallback_camera(&shot, shot_path)?;
    let mut export = shot_export(&shot, &base, &fallback, &shot_name(shot_path), bake);
    let mut resolver = EnvironmentResolver::default();
    let sun = sky_sun(&shot, shot_path, &base)?;
    export.look.environment = Some(resolver.resolve(&base, look_path.as_deref(), sun)?);
    warnings.extend(resolver.warnings);
    Ok((export, warnings))
}

/// The sun a sky look follows in `shot`: its scene's frame sun (the scene's own; else, for a
/// scene with no lights, the look's default sun; else none), as lookdev renders the shot.
/// The scene is loaded only for a look whose environment is the sky.
pub(super) fn sky_sun(shot: &Shot, shot_path: &Path, look: &LookSettings) -> Result<Option<glam::Vec3>> {
    if look.environment.source != EnvironmentSource::Sky {
        return Ok(None);
    }
    let scene = crate::scene_loading::load_scene(&shot.scene_ref(shot_path))?;
    let sun = match scene.sun {
        Some(sun) => Some(sun),
        None if scene.lights.is_empty() => Some(look.lighting.default_sun()),
        None => None,
    };
    Ok(sun.map(|s| s.direction_to_sun))
}
