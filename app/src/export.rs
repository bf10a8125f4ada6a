//! The game export (`*.game.ron`): a look resolved to what a game runtime needs, every value
//! in its runtime unit and every derived constant precomputed, under a `format` name and
//! version. `docs/game-export.md` specifies it field by field; `examples/game-reader/` reads
//! it with serde + ron alone.
//!
//! The values come from the renderer's own code wherever it computes them: the white-balance
//! matrix from [`tonemap::white_balance_matrix`], the SSAO kernel from [`ssao::kernel`] and
//! its reflection vectors from [`ssao::noise_texture`], the DoF blur widths from
//! [`dof::level_sigmas_px`]. The CoC curve is rewritten as `saturate(depth * scale + bias)`
//! and tested against [`lookdev_renderer::settings::DofSettings::coc`].
//!
//! A shot export (`lookdev export --shot`, format version 2) adds the shot: its camera and
//! keyed look parameters either as keys, each with the slopes it actually has (so that a
//! runtime evaluates the curves with no clamping logic of its own), or baked at a fixed
//! rate with [`Shot::sample`], the function `lookdev render --shot --time` renders with.
//!
//! Versioning: [`GAME_FORMAT_VERSION`] goes up with every change to the fields or to what a
//! value means. A field added later (`shots`, in version 2) carries `#[serde(default)]`, so
//! that this build's reader keeps reading every older file; a file of a newer version is
//! refused, naming both versions.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glam::Quat;
use lookdev_renderer::reference::{dof, ssao, tonemap};
use lookdev_renderer::settings::{Choice, ParamDesc, ParamKind};
use lookdev_renderer::{Camera, LookSettings};
use serde::{Deserialize, Serialize};

use crate::document::files;
use crate::timeline::curve::{self, Interpolation, ScalarKey};
use crate::timeline::shot::{CameraKey, ParamTrack, Shot, orientation_of};

/// The `format` field of every game export.
pub const GAME_FORMAT: &str = "lookdev.game";

/// The format version this build writes (and the newest it reads).
pub const GAME_FORMAT_VERSION: u32 = 2;

/// How a game export's file name ends.
pub const GAME_EXTENSION: &str = ".game.ron";

/// A game export file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameExport {
    /// Always [`GAME_FORMAT`].
    pub format: String,
    /// [`GAME_FORMAT_VERSION`] when written by this build.
    pub format_version: u32,
    /// The look's name: its file name without `.look.ron` (`warm-dusk`); for a shot export
    /// the shot's file name without `.shot.ron`. Informative only.
    pub source: String,
    /// The look, resolved for a runtime (a shot export: the look the shot starts from).
    pub look: GameLook,
    /// The shots (version 2; absent in version 1, so empty there): none in a look export,
    /// one in a shot export.
    #[serde(default)]
    pub shots: Vec<GameShot>,
}

/// A look resolved for a runtime.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameLook {
    pub lighting: GameLighting,
    pub tonemap: GameToneMap,
    pub grading: GameGrading,
    pub ssao: GameSsao,
    pub dof: GameDof,
}

/// Ambient, sun, local lights and shadows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameLighting {
    /// Ambient light as linear Rec. 709 RGB: colour times intensity (multiply by albedo and AO).
    pub ambient_rgb: [f32; 3],
    /// Multiplier on the scene's sun (its colour times its illuminance).
    pub sun_multiplier: f32,
    /// Multiplier on every point and spot light.
    pub local_light_multiplier: f32,
    /// Whether the sun and the shadowed spot light cast shadows.
    pub shadows_enabled: bool,
    /// Whether shadow-casting transparencies filter the light through their colour.
    pub translucent_shadows: bool,
    /// Depth bias, in shadow-map texels.
    pub shadow_bias_texels: f32,
    /// PCF kernel radius, in shadow-map texels (0 = hard edges).
    pub shadow_pcf_radius_texels: f32,
    /// The sun's shadow map, texels per side.
    pub shadow_map_size: u32,
}

/// Exposure and tone curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameToneMap {
    /// `AcesFitted`, `Reinhard`, `Filmic` or `Linear`.
    pub operator: String,
    /// Exposure compensation in stops.
    pub exposure_ev: f32,
    /// `2^exposure_ev`: what the scene-linear colour is multiplied by.
    pub exposure_multiplier: f32,
    /// Linear scene value (after exposure) that maps to white (Reinhard and Filmic only).
    pub white_point: f32,
}

/// Colour grading: white balance before the tone curve, the rest after it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameGrading {
    /// Row-major 3x3 matrix on exposed linear Rec. 709 RGB: `out[i] = Σ_j m[i][j] rgb[j]`.
    pub white_balance_matrix: [[f32; 3]; 3],
    /// Saturation factor around Rec. 709 luma.
    pub saturation: f32,
    /// The luma weights the saturation uses.
    pub luma_weights: [f32; 3],
    /// Contrast exponent around `contrast_pivot`.
    pub contrast: f32,
    /// Middle grey, the contrast's pivot.
    pub contrast_pivot: f32,
    /// Per-channel lift (offset of the shadows; white stays).
    pub lift: [f32; 3],
    /// Per-channel gamma.
    pub gamma: [f32; 3],
    /// `1 / gamma`, the exponent applied.
    pub inv_gamma: [f32; 3],
    /// Per-channel gain.
    pub gain: [f32; 3],
}

/// Screen-space ambient occlusion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSsao {
    pub enabled: bool,
    /// AO target size per side relative to the output: 0.5 (the talk's quarter size) or 1.0.
    pub resolution_scale: f32,
    /// Offset vectors per pixel: `wide_count + tight_count`.
    pub sample_count: u32,
    pub wide_count: u32,
    pub tight_count: u32,
    /// The wide set's offsets inside the unit ball (times `wide_radius_m`), `wide_count` of them.
    pub wide_kernel: Vec<[f32; 3]>,
    /// The tight set's offsets inside the unit ball (times `tight_radius_m`), `tight_count` of them.
    pub tight_kernel: Vec<[f32; 3]>,
    /// 4x4 tile of unit vectors each kernel offset is reflected by: pixel (x, y) of the AO
    /// target uses entry `(y % 4) * 4 + x % 4`.
    pub reflection_vectors: Vec<[f32; 3]>,
    /// Length of the wide set's offsets, metres.
    pub wide_radius_m: f32,
    /// Length of the tight set's offsets, metres.
    pub tight_radius_m: f32,
    pub wide_strength: f32,
    pub tight_strength: f32,
    /// Blend between no AO (0) and the full term (1).
    pub strength: f32,
    /// Falloff distance in units of the set's radius.
    pub falloff_scale: f32,
    /// `falloff_scale * wide_radius_m`: a blocker this far in front no longer occludes.
    pub wide_falloff_m: f32,
    /// `falloff_scale * tight_radius_m`.
    pub tight_falloff_m: f32,
    /// Shape of the falloff (1 = linear).
    pub falloff_exponent: f32,
    /// Largest screen extent of an offset, in output pixels.
    pub max_screen_radius_px: f32,
    /// Edge-preserving blur passes, each horizontal then vertical.
    pub blur_passes: u32,
    /// Taps either side of the centre in one blur direction.
    pub blur_radius_taps: u32,
    /// The blur's Gaussian standard deviation, in AO-target texels.
    pub blur_sigma_texels: f32,
    /// A tap whose depth differs from the centre's by more than this fraction of it gets no weight.
    pub blur_depth_threshold: f32,
    /// A tap whose normal's dot product with the centre's is below this gets no weight.
    pub blur_normal_threshold: f32,
    /// `AmbientOnly` or `AmbientAndLights`.
    pub apply: String,
}

/// Depth of field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameDof {
    pub enabled: bool,
    /// Behind the focal point: `coc = saturate(depth_m * scale + bias)`.
    pub far: GameCocCurve,
    /// In front of it, when the near field is on; the CoC is the larger of the two.
    pub near: Option<GameCocCurve>,
    /// Radius (two standard deviations) of the widest blur level, in pixels of a 720-line image.
    pub max_blur_radius_px_at_720: f32,
    /// Standard deviations of the three blur levels, in pixels of a 720-line image.
    pub level_sigmas_px_at_720: [f32; 3],
    /// A pixel is behind its neighbourhood when the blurred depth is less than
    /// `depth * (1 - depth_order_tolerance)`.
    pub depth_order_tolerance: f32,
}

/// One field's circle of confusion as a line in depth, saturated: `saturate(depth_m * scale + bias)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameCocCurve {
    /// Per metre of depth.
    pub scale: f32,
    pub bias: f32,
}

impl GameCocCurve {
    /// `saturate(depth_m * scale + bias)`.
    pub fn coc(&self, depth_m: f32) -> f32 {
        (depth_m * self.scale + self.bias).clamp(0.0, 1.0)
    }
}

impl GameDof {
    /// The CoC at `depth_m` as a runtime evaluates it (0 with DoF off).
    pub fn coc(&self, depth_m: f32) -> f32 {
        if !self.enabled {
            return 0.0;
        }
        let far = self.far.coc(depth_m);
        self.near.map_or(far, |near| far.max(near.coc(depth_m)))
    }
}

/// A story-mode shot resolved for a runtime (format version 2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameShot {
    /// The shot's name, as the shot file gives it.
    pub name: String,
    /// Seconds; the shot runs from 0 to here, and both ends hold outside it.
    pub duration_s: f32,
    /// The shot's frame rate, frames per second (informative: keys are in seconds).
    pub frame_rate: f32,
    /// The scene as the shot file names it: `game`, `story`, or a glTF path relative to
    /// the shot file.
    pub scene: String,
    /// Near clip plane, metres (not keyed).
    pub near_m: f32,
    /// Far clip plane, metres (not keyed).
    pub far_m: f32,
    /// The starting look's value of every keyable parameter, by path: the inputs `look`'s
    /// derived fields come from, for a runtime that re-derives one when a track changes
    /// one of its inputs.
    pub base_values: BTreeMap<String, f32>,
    /// The camera and the keyed parameters over time: keys or baked samples.
    pub animation: GameAnimation,
}

/// A shot's camera and keyed parameters over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum GameAnimation {
    /// The keys as the shot stores them, each with the slopes it has on its curve.
    Keys {
        /// Time-sorted; at least one.
        camera: Vec<GameCameraKey>,
        /// One per keyed look parameter, in the shot's order.
        tracks: Vec<GameTrack>,
    },
    /// The shot sampled at `fps` samples per second (`lookdev export --bake FPS`).
    Baked {
        /// Samples per second.
        fps: f32,
        /// The keyed parameters' paths, in the shot's order: every sample's `values` has
        /// exactly these.
        paths: Vec<String>,
        /// At `n / fps` for n = 0..=floor(duration_s * fps), then at `duration_s` when that
        /// is not on the grid.
        samples: Vec<GameSample>,
    },
}

/// One camera key with the slopes its curves have at it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameCameraKey {
    pub time_s: f32,
    /// Eye position, metres.
    pub position: [f32; 3],
    /// Unit quaternion (x, y, z, w), sign-continuous with the key before (their dot
    /// product is not negative): the camera looks along its -Z, up along its +Y.
    pub orientation: [f32; 4],
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    /// How the camera leaves this key: `Constant`, `Linear`, `Smooth` or `EaseInOut`.
    pub interpolation: String,
    /// Per axis, metres per second, arriving at the key (used when the key before is `Smooth`).
    pub position_in_slope: [f32; 3],
    /// Per axis, metres per second, leaving the key (used when this key is `Smooth`).
    pub position_out_slope: [f32; 3],
    /// Degrees per second, arriving at the key.
    pub fov_in_slope: f32,
    /// Degrees per second, leaving the key.
    pub fov_out_slope: f32,
}

/// One look parameter keyed over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameTrack {
    /// The look parameter's path, e.g. `dof.focal_depth_m` (see `lookdev params`).
    pub path: String,
    /// Its unit (`m`, `EV`; empty when dimensionless).
    pub unit: String,
    /// Its range: a curve's value is clamped into it (a no-op unless explicit slopes
    /// overshoot).
    pub min: f32,
    pub max: f32,
    /// Time-sorted; at least one.
    pub keys: Vec<GameScalarKey>,
}

/// One key of a look parameter's curve, with its slopes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameScalarKey {
    pub time_s: f32,
    pub value: f32,
    /// How the curve leaves this key: `Constant`, `Linear`, `Smooth` or `EaseInOut`.
    pub interpolation: String,
    /// Units per second arriving at the key (used when the key before is `Smooth`).
    pub in_slope: f32,
    /// Units per second leaving the key (used when this key is `Smooth`).
    pub out_slope: f32,
}

/// The shot at one time, as `lookdev render --shot FILE --time T` renders it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSample {
    pub time_s: f32,
    /// Eye position, metres.
    pub position: [f32; 3],
    /// Unit quaternion (x, y, z, w), sign-continuous with the sample before.
    pub orientation: [f32; 4],
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    /// Each keyed parameter's value, by path (clamped into its range, as rendered).
    pub values: BTreeMap<String, f32>,
}

/// The renderer's guard on a ramp (`max - no_blur`) that validation rejects anyway.
const MIN_RAMP_M: f64 = 1e-4;

/// `amount * (sign * (depth - focal) - no_blur) / ramp` as `depth * scale + bias`, in f64.
fn coc_curve(amount: f32, focal_m: f32, no_blur_m: f32, max_blur_m: f32, sign: f64) -> GameCocCurve {
    let ramp = (max_blur_m as f64 - no_blur_m as f64).max(MIN_RAMP_M);
    let k = amount as f64 / ramp;
    GameCocCurve { scale: (sign * k) as f32, bias: (-k * (sign * focal_m as f64 + no_blur_m as f64)) as f32 }
}

/// A choice's name as look files spell it (`AcesFitted`).
fn choice_name<T: Choice>(value: T) -> String {
    value.variant().name.to_string()
}

/// The look resolved for a runtime. `source` names where it came from (the look's name).
pub fn look_export(look: &LookSettings, source: &str) -> GameExport {
    let l = &look.lighting;
    let lighting = GameLighting {
        ambient_rgb: l.ambient_color.map(|c| c * l.ambient_intensity),
        sun_multiplier: l.sun_intensity,
        local_light_multiplier: l.local_light_intensity,
        shadows_enabled: l.shadows_enabled,
        translucent_shadows: l.translucent_shadows,
        shadow_bias_texels: l.shadow_bias_texels,
        shadow_pcf_radius_texels: l.shadow_pcf_radius_texels,
        shadow_map_size: l.shadow_map_size,
    };

    let t = &look.tonemap;
    let tonemap = GameToneMap {
        operator: choice_name(t.operator),
        exposure_ev: t.exposure_ev,
        // As the renderer's frame uniforms compute it.
        exposure_multiplier: 2f32.powf(t.exposure_ev),
        white_point: t.filmic_white_point,
    };

    let g = &look.grading;
    let grading = GameGrading {
        white_balance_matrix: tonemap::white_balance_matrix(g.temperature, g.tint),
        saturation: g.saturation,
        luma_weights: tonemap::REC709_LUMA,
        contrast: g.contrast,
        contrast_pivot: tonemap::MIDDLE_GREY,
        lift: g.lift,
        gamma: g.gamma,
        inv_gamma: g.gamma.map(|x| 1.0 / x),
        gain: g.gain,
    };

    let s = &look.ssao;
    let (samples, full_resolution, blur_passes) = s.effective();
    let wide = s.wide_count(samples);
    // The kernel the SSAO pass uploads: the first `wide` entries (w = 0) are the wide set.
    let kernel = ssao::kernel(samples, wide);
    let set = |w: f32| kernel.iter().filter(|k| k[3] == w).map(|k| [k[0], k[1], k[2]]).collect::<Vec<_>>();
    let (wide_kernel, tight_kernel) = (set(0.0), set(1.0));
    let ssao = GameSsao {
        enabled: s.enabled,
        resolution_scale: if full_resolution { 1.0 } else { 0.5 },
        sample_count: kernel.len() as u32,
        wide_count: wide_kernel.len() as u32,
        tight_count: tight_kernel.len() as u32,
        wide_kernel,
        tight_kernel,
        reflection_vectors: reflection_vectors(),
        wide_radius_m: s.wide_radius_m,
        tight_radius_m: s.tight_radius_m,
        wide_strength: s.wide_strength,
        tight_strength: s.tight_strength,
        strength: s.strength,
        falloff_scale: s.falloff_scale,
        wide_falloff_m: s.falloff_scale * s.wide_radius_m,
        tight_falloff_m: s.falloff_scale * s.tight_radius_m,
        falloff_exponent: s.falloff_exponent,
        max_screen_radius_px: s.max_screen_radius_px,
        blur_passes,
        blur_radius_taps: ssao::BLUR_RADIUS as u32,
        blur_sigma_texels: ssao::BLUR_SIGMA,
        blur_depth_threshold: s.blur_depth_threshold,
        blur_normal_threshold: s.blur_normal_threshold,
        apply: choice_name(s.apply),
    };

    let d = &look.dof;
    let dof = GameDof {
        enabled: d.enabled,
        far: coc_curve(d.dof_amount, d.focal_depth_m, d.no_blur_range_m, d.max_blur_range_m, 1.0),
        near: d
            .near_enabled
            .then(|| coc_curve(d.near_amount, d.focal_depth_m, d.near_no_blur_range_m, d.near_max_blur_range_m, -1.0)),
        max_blur_radius_px_at_720: d.max_blur_radius_px,
        level_sigmas_px_at_720: dof::level_sigmas_px(d, dof::REFERENCE_HEIGHT_PX as u32),
        depth_order_tolerance: dof::BEHIND_TOLERANCE,
    };

    GameExport {
        format: GAME_FORMAT.to_string(),
        format_version: GAME_FORMAT_VERSION,
        source: source.to_string(),
        look: GameLook { lighting, tonemap, grading, ssao, dof },
        shots: Vec::new(),
    }
}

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

/// A shot resolved for a runtime: its keys with the slopes they have, or, with `bake`
/// (samples per second, see [`check_bake_fps`]), samples of [`Shot::sample`]. `base` is the
/// look the shot starts from and `fallback` the camera it uses when it has no camera keys
/// (the scene's, as `lookdev render --shot` uses).
pub fn game_shot(shot: &Shot, base: &LookSettings, fallback: &Camera, bake: Option<f32>) -> GameShot {
    let (keys, near_m, far_m) = camera_keys(shot, fallback);
    let tracks = sampled_tracks(shot);
    let animation = match bake {
        None => keys_animation(&keys, &tracks),
        Some(fps) => baked_animation(shot, &keys, &tracks, base, fallback, fps),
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

fn keys_animation(keys: &[CameraKey], tracks: &[SampledTrack<'_>]) -> GameAnimation {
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
    GameAnimation::Keys { camera, tracks }
}

fn baked_animation(
    shot: &Shot,
    keys: &[CameraKey],
    tracks: &[SampledTrack<'_>],
    base: &LookSettings,
    fallback: &Camera,
    fps: f32,
) -> GameAnimation {
    let curves = CameraCurves::new(keys);
    let paths: Vec<String> = tracks.iter().map(|(t, _)| t.path.clone()).collect();
    let mut previous: Option<Quat> = None;
    let samples = bake_times(shot.duration_s, fps)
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
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    match name.strip_suffix(".shot.ron").or_else(|| name.strip_suffix(".ron")) {
        Some(stem) if !stem.is_empty() => stem.to_string(),
        _ => name,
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
    let base = match shot.look_path(shot_path) {
        Some(look_path) => {
            let look = LookSettings::read(&look_path)?;
            warnings.extend(look.warnings);
            look.value
        }
        None => LookSettings::default(),
    };
    let fallback = if shot.camera.keys.is_empty() {
        crate::cli::load_scene(&shot.scene_ref(shot_path))?.default_camera()
    } else {
        // Not used: the shot's own keys give the camera.
        Camera::framing((glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0)), 45f32.to_radians())
    };
    Ok((shot_export(&shot, &base, &fallback, &shot_name(shot_path), bake), warnings))
}

/// The SSAO pass's 4x4 reflection vectors as its shader reads them: each RGBA8 texel of
/// [`ssao::noise_texture`] mapped from [0, 1] to [-1, 1] and normalised.
fn reflection_vectors() -> Vec<[f32; 3]> {
    ssao::noise_texture()
        .chunks_exact(4)
        .map(|t| {
            let v = [t[0], t[1], t[2]].map(|c| c as f32 / 255.0 * 2.0 - 1.0);
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-12);
            v.map(|c| c / len)
        })
        .collect()
}

/// The first line of every export (RON comments are ignored by readers).
const HEADER: &str = "// lookdev game export: see docs/game-export.md\n";

/// Pretty RON; the same export always gives the same bytes.
pub fn to_ron_string(export: &GameExport) -> String {
    let config = ron::ser::PrettyConfig::new().indentor("    ").new_line("\n");
    let body = ron::ser::to_string_pretty(export, config).expect("a game export always serialises to RON");
    format!("{HEADER}{body}\n")
}

/// Just the format and version, to check them before the strict parse.
#[derive(Deserialize)]
struct Header {
    format: String,
    format_version: u32,
}

/// Reads a game export back: the format and version are checked first (a newer version is
/// refused), then every field strictly. `file_label` names the file in messages.
pub fn from_ron_str(text: &str, file_label: &str) -> Result<GameExport> {
    let header: Header = ron::from_str(text).map_err(|e| anyhow::anyhow!("{file_label} is not a game export: {e}"))?;
    if header.format != GAME_FORMAT {
        bail!("{file_label} has format \"{}\", not \"{GAME_FORMAT}\"", header.format);
    }
    if header.format_version > GAME_FORMAT_VERSION || header.format_version == 0 {
        bail!(
            "{file_label} is {GAME_FORMAT} version {}, and this build reads versions 1 to {GAME_FORMAT_VERSION}",
            header.format_version
        );
    }
    ron::from_str(text).map_err(|e| anyhow::anyhow!("{file_label}: {e}"))
}

/// The look's name from its file name: `presets/warm-dusk.look.ron` gives `warm-dusk`.
pub fn look_name(path: &Path) -> String {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    match name.strip_suffix(".look.ron").or_else(|| name.strip_suffix(".ron")) {
        Some(stem) if !stem.is_empty() => stem.to_string(),
        _ => name,
    }
}

/// The export's name without `.game.ron`, when it ends so.
fn export_name(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_string_lossy().into_owned();
    name.strip_suffix(GAME_EXTENSION).filter(|stem| !stem.is_empty()).map(str::to_string)
}

fn check_export_path(path: &Path) -> Result<String> {
    match export_name(path) {
        Some(name) => Ok(name),
        None => bail!("cannot export to {}: a game export's file name must end in {GAME_EXTENSION}", path.display()),
    }
}

/// Writes `look` as a game export to `path` (which must end in `.game.ron`), atomically;
/// the source is the export's own name (the editor names it after the look file).
pub fn write_look_export(look: &LookSettings, path: &Path) -> Result<()> {
    let name = check_export_path(path)?;
    write_look_export_with_source(look, &name, path)
}

/// [`write_look_export`] with the `source` given.
pub fn write_look_export_with_source(look: &LookSettings, source: &str, path: &Path) -> Result<()> {
    check_export_path(path)?;
    let text = to_ron_string(&look_export(look, source));
    files::write_atomic(path, text.as_bytes())
}

/// `lookdev export`: a look, or a shot and the look it starts from, resolved for a game
/// runtime.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The look preset to export (.look.ron).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// The story-mode shot to export (.shot.ron).
    #[arg(long)]
    pub shot: Option<PathBuf>,
    /// Bake a shot's camera and tracks at this many samples per second (more than 0, at
    /// most 1000) instead of writing its keys.
    #[arg(long, value_name = "FPS")]
    pub bake: Option<f32>,
    /// Where to write the export (.game.ron).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `lookdev export`; the readers' warnings go to stderr.
pub fn export_command(args: &ExportArgs) -> Result<()> {
    let look_path = match (&args.look, &args.shot) {
        (Some(_), Some(_)) => bail!("give either --look or --shot to export, not both"),
        (None, None) => bail!("give --look FILE.look.ron (or --shot FILE.shot.ron) to export"),
        (None, Some(shot)) => return export_shot_command(shot, args.bake, &args.out),
        (Some(look), None) => look,
    };
    if args.bake.is_some() {
        bail!("--bake applies to shot exports only, and --look exports a look");
    }
    check_export_path(&args.out)?;
    files::check_writable(&args.out)?;
    let loaded = LookSettings::read(look_path)?;
    for warning in &loaded.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    write_look_export_with_source(&loaded.value, &look_name(look_path), &args.out)
        .with_context(|| format!("cannot export {}", look_path.display()))
}

/// `lookdev export --shot FILE [--bake FPS] --out FILE.game.ron`.
fn export_shot_command(shot_path: &Path, bake: Option<f32>, out: &Path) -> Result<()> {
    if let Some(fps) = bake {
        check_bake_fps(fps)?;
    }
    check_export_path(out)?;
    files::check_writable(out)?;
    let (export, warnings) = read_shot_export(shot_path, bake)?;
    for warning in &warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    files::write_atomic(out, to_ron_string(&export).as_bytes())
        .with_context(|| format!("cannot export {}", shot_path.display()))
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
    use lookdev_renderer::settings::{DofSettings, ToneOperator};

    fn workspace() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
    }

    fn presets() -> Vec<PathBuf> {
        let mut out: Vec<PathBuf> = std::fs::read_dir(workspace().join("presets"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.to_string_lossy().ends_with(".look.ron"))
            .collect();
        out.sort();
        assert!(!out.is_empty());
        out
    }

    /// A fresh, empty folder for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lookdev-export-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn depths() -> impl Iterator<Item = f32> {
        // Dense near the camera, then out to 10 km.
        (0..=4000).map(|i| i as f32 * 0.025).chain((1..=1000).map(|i| 100.0 + i as f32 * 9.9))
    }

    fn assert_curve_matches(d: &DofSettings) {
        let look = LookSettings { dof: d.clone(), ..Default::default() };
        let exported = look_export(&look, "t").look.dof;
        // f32 rounding of the linear form grows with |bias| (a far focus over a short ramp).
        let tolerance = 2e-6 * (1.0 + exported.far.bias.abs() + exported.near.map_or(0.0, |n| n.bias.abs()));
        for depth in depths() {
            let expected = d.coc(depth);
            let got = exported.coc(depth);
            assert!((got - expected).abs() <= tolerance, "{d:?} at {depth} m: {got} != {expected}");
            let by_hand = (depth * exported.far.scale + exported.far.bias).clamp(0.0, 1.0);
            if d.enabled && !d.near_enabled {
                assert!((by_hand - expected).abs() <= tolerance, "{d:?} at {depth} m");
            }
        }
    }

    #[test]
    fn coc_curve_equals_the_renderers_at_many_depths() {
        for preset in presets() {
            assert_curve_matches(&LookSettings::load(&preset).unwrap().dof);
        }
        let base = DofSettings::default();
        assert_curve_matches(&base);
        assert_curve_matches(&DofSettings { enabled: false, ..base.clone() });
        assert_curve_matches(&DofSettings { near_enabled: true, ..base.clone() });
        assert_curve_matches(&DofSettings { dof_amount: 0.0, near_amount: 0.0, near_enabled: true, ..base.clone() });
        for focal in [0.0, 0.3, 2.0, 10.0, 36.0, 250.0] {
            for (no_blur, max_blur) in [(0.0, 0.5), (1.0, 7.0), (4.0, 40.0), (20.0, 300.0)] {
                for amount in [0.25, 1.0, 3.5] {
                    assert_curve_matches(&DofSettings {
                        focal_depth_m: focal,
                        no_blur_range_m: no_blur,
                        max_blur_range_m: max_blur,
                        dof_amount: amount,
                        near_enabled: true,
                        near_amount: amount * 0.5,
                        near_no_blur_range_m: no_blur * 0.5,
                        near_max_blur_range_m: max_blur * 0.5,
                        ..base.clone()
                    });
                }
            }
        }
    }

    #[test]
    fn coc_curve_matches_the_brief_formula() {
        let d = DofSettings {
            focal_depth_m: 10.0,
            no_blur_range_m: 2.0,
            max_blur_range_m: 6.0,
            dof_amount: 1.0,
            near_enabled: true,
            near_no_blur_range_m: 1.0,
            near_max_blur_range_m: 5.0,
            near_amount: 0.5,
            ..Default::default()
        };
        let e = look_export(&LookSettings { dof: d, ..Default::default() }, "t").look.dof;
        // far: scale = amount / (max - no), bias = -amount * (focal + no) / (max - no)
        assert_eq!(e.far, GameCocCurve { scale: 0.25, bias: -3.0 });
        // near: scale = -amount / (max - no), bias = amount * (focal - no) / (max - no)
        assert_eq!(e.near, Some(GameCocCurve { scale: -0.125, bias: 1.125 }));
        assert!((e.coc(13.0) - 0.25).abs() < 1e-6);
        assert!((e.coc(7.0) - 0.25).abs() < 1e-6);
        assert_eq!(e.coc(10.0), 0.0);
        assert_eq!(e.level_sigmas_px_at_720, [20.0 / 6.0, 20.0 / 3.0, 10.0]);
    }

    #[test]
    fn values_are_resolved_as_the_renderer_resolves_them() {
        let mut look = LookSettings::default();
        look.lighting.ambient_color = [0.5, 0.25, 1.0];
        look.lighting.ambient_intensity = 2.0;
        look.tonemap.operator = ToneOperator::Filmic;
        look.tonemap.exposure_ev = -1.5;
        look.grading.temperature = 40.0;
        look.grading.tint = -10.0;
        look.grading.gamma = [2.0, 0.5, 1.0];
        look.ssao.full_resolution = true;
        look.ssao.sample_count = 12;
        look.ssao.wide_fraction = 0.25;
        let e = look_export(&look, "t").look;
        assert_eq!(e.lighting.ambient_rgb, [1.0, 0.5, 2.0]);
        assert_eq!(e.tonemap.operator, "Filmic");
        assert_eq!(e.tonemap.exposure_multiplier, 2f32.powf(-1.5));
        assert_eq!(e.grading.white_balance_matrix, tonemap::white_balance_matrix(40.0, -10.0));
        assert_eq!(e.grading.inv_gamma, [0.5, 2.0, 1.0]);
        assert_eq!(e.ssao.resolution_scale, 1.0);
        assert_eq!((e.ssao.sample_count, e.ssao.wide_count, e.ssao.tight_count), (12, 3, 9));
        // The kernel is the one the SSAO pass uploads, split into its two sets.
        let kernel = ssao::kernel(12, look.ssao.wide_count(12));
        let flat: Vec<[f32; 3]> = e.ssao.wide_kernel.iter().chain(&e.ssao.tight_kernel).copied().collect();
        assert_eq!(flat, kernel.iter().map(|k| [k[0], k[1], k[2]]).collect::<Vec<_>>());
        assert_eq!(e.ssao.reflection_vectors.len(), 16);
        for v in &e.ssao.reflection_vectors {
            assert!(((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() - 1.0).abs() < 1e-5);
        }
        assert_eq!(e.ssao.apply, "AmbientOnly");
        assert_eq!(e.ssao.wide_falloff_m, look.ssao.falloff_scale * look.ssao.wide_radius_m);
        let d = look_export(&LookSettings::default(), "t").look;
        assert_eq!(d.ssao.resolution_scale, 0.5);
        assert_eq!(d.ssao.wide_count + d.ssao.tight_count, 16);
        assert!(d.dof.near.is_none());
    }

    #[test]
    fn ron_round_trips_with_stable_bytes() {
        let mut look = LookSettings::default();
        look.dof.near_enabled = true;
        let export = look_export(&look, "default");
        let text = to_ron_string(&export);
        assert_eq!(text, to_ron_string(&look_export(&look, "default")));
        assert!(text.starts_with("// lookdev game export"));
        assert!(text.contains("format: \"lookdev.game\""), "{text}");
        assert!(text.contains("format_version: 2,"), "{text}");
        assert!(text.contains("    shots: [],\n"), "{text}");
        assert_eq!(from_ron_str(&text, "x.game.ron").unwrap(), export);
    }

    #[test]
    fn version_1_files_still_read() {
        let export = look_export(&LookSettings::default(), "d");
        let v2 = to_ron_string(&export);
        let v1 = v2.replace("format_version: 2,", "format_version: 1,").replace("    shots: [],\n", "");
        assert!(!v1.contains("shots"), "{v1}");
        let read = from_ron_str(&v1, "old.game.ron").unwrap();
        assert_eq!(read.format_version, 1);
        assert_eq!(read, GameExport { format_version: 1, ..export });
    }

    #[test]
    fn reading_refuses_newer_versions_other_formats_and_unknown_fields() {
        let text = to_ron_string(&look_export(&LookSettings::default(), "d"));
        let newer = text.replace("format_version: 2,", "format_version: 3,");
        let err = from_ron_str(&newer, "x.game.ron").unwrap_err().to_string();
        assert_eq!(err, "x.game.ron is lookdev.game version 3, and this build reads versions 1 to 2");
        let other = text.replace("\"lookdev.game\"", "\"other\"");
        assert!(from_ron_str(&other, "x").unwrap_err().to_string().contains("not \"lookdev.game\""));
        let typo = text.replace("sun_multiplier", "sun_multiplyer");
        assert!(from_ron_str(&typo, "x").is_err());
    }

    #[test]
    fn shipped_exports_are_up_to_date() {
        let dir = workspace().join("presets").join("exports");
        let bless = std::env::var_os("LOOKDEV_BLESS").is_some_and(|v| v == "1");
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
        }
        let mut expected_names = Vec::new();
        let mut stale = Vec::new();
        for preset in presets() {
            let name = look_name(&preset);
            let loaded = LookSettings::read(&preset).unwrap();
            assert!(loaded.warnings.is_empty(), "{}: {:?}", preset.display(), loaded.warnings);
            let text = to_ron_string(&look_export(&loaded.value, &name));
            let path = dir.join(format!("{name}{GAME_EXTENSION}"));
            expected_names.push(format!("{name}{GAME_EXTENSION}"));
            if bless {
                // Not write_atomic: no .bak files beside the committed exports.
                std::fs::write(&path, &text).unwrap();
            } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                stale.push(path.display().to_string());
            }
        }
        // The shipped story shot, as keys and baked at 24 samples per second.
        let shot = workspace().join("presets/story-dolly-rack-focus.shot.ron");
        for (bake, file) in
            [(None, "story-dolly-rack-focus.game.ron"), (Some(24.0), "story-dolly-rack-focus.baked-24.game.ron")]
        {
            let (export, warnings) = read_shot_export(&shot, bake).unwrap();
            assert!(warnings.is_empty(), "{}: {warnings:?}", shot.display());
            let text = to_ron_string(&export);
            let path = dir.join(file);
            expected_names.push(file.to_string());
            if bless {
                std::fs::write(&path, &text).unwrap();
            } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                stale.push(path.display().to_string());
            }
        }
        assert!(stale.is_empty(), "stale game exports (re-bless with LOOKDEV_BLESS=1): {stale:?}");
        // And no export without its preset or shot.
        let mut found: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(GAME_EXTENSION))
            .collect();
        found.sort();
        expected_names.sort();
        assert_eq!(found, expected_names, "presets/exports/ holds an export without a preset or shot");
    }

    #[test]
    fn write_look_export_needs_the_extension_and_writes_a_readable_file() {
        let dir = scratch("write");
        let bad = dir.join("look.ron");
        let err = write_look_export(&LookSettings::default(), &bad).unwrap_err().to_string();
        assert!(err.ends_with("a game export's file name must end in .game.ron"), "{err}");
        assert!(!bad.exists());
        let good = dir.join("night.game.ron");
        write_look_export(&LookSettings::default(), &good).unwrap();
        let text = std::fs::read_to_string(&good).unwrap();
        let export = from_ron_str(&text, "night.game.ron").unwrap();
        assert_eq!(export.source, "night");
        assert_eq!(export, look_export(&LookSettings::default(), "night"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn args(look: Option<&Path>, shot: Option<&Path>, bake: Option<f32>, out: &Path) -> ExportArgs {
        ExportArgs {
            look: look.map(Path::to_path_buf),
            shot: shot.map(Path::to_path_buf),
            bake,
            out: out.to_path_buf(),
        }
    }

    #[test]
    fn export_command_checks_its_arguments() {
        let dir = scratch("command");
        let preset = workspace().join("presets/warm-dusk.look.ron");
        let out = dir.join("warm-dusk.game.ron");
        let shot = dir.join("a.shot.ron");
        let msg = |a: ExportArgs| export_command(&a).unwrap_err().to_string();

        assert!(msg(args(None, Some(&shot), None, &out)).contains("a.shot.ron"));
        assert!(msg(args(Some(&preset), Some(&shot), None, &out)).contains("not both"));
        assert!(msg(args(None, None, None, &out)).contains("--look"));
        assert!(msg(args(Some(&preset), None, Some(24.0), &out)).contains("--bake"));
        assert!(msg(args(Some(&preset), None, None, &dir.join("x.ron"))).contains("must end in .game.ron"));
        // The output folder is checked before the look is read.
        let nowhere = dir.join("missing").join("x.game.ron");
        let missing_look = dir.join("missing.look.ron");
        assert!(msg(args(Some(&missing_look), None, None, &nowhere)).contains("does not exist"));
        assert!(!msg(args(Some(&missing_look), None, None, &out)).is_empty());
        assert!(!out.exists());

        export_command(&args(Some(&preset), None, None, &out)).unwrap();
        let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
        assert_eq!(export, look_export(&LookSettings::load(&preset).unwrap(), "warm-dusk"));
        assert_eq!(export.source, "warm-dusk");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn look_names() {
        assert_eq!(look_name(Path::new("presets/warm-dusk.look.ron")), "warm-dusk");
        assert_eq!(look_name(Path::new("a.ron")), "a");
        assert_eq!(look_name(Path::new("weird")), "weird");
    }

    // ---- shots ----

    fn story_camera() -> Camera {
        lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera()
    }

    fn q(axis: glam::Vec3, deg: f32) -> [f32; 4] {
        Quat::from_axis_angle(axis.normalize(), deg.to_radians()).to_array()
    }

    /// A shot whose key times lie on a 24 (and 4) samples-per-second grid, with every
    /// interpolation, a key stored with the opposite quaternion sign, and explicit tangents.
    fn grid_shot() -> Shot {
        use glam::Vec3;
        let mut shot = Shot::new("grid", "story", 2.0, 24.0);
        let key = |time_s, position, orientation, fov_y_deg, interpolation| CameraKey {
            time_s,
            position,
            orientation,
            fov_y_deg,
            interpolation,
        };
        let flipped = q(Vec3::new(0.2, 1.0, 0.1), 70.0).map(|c| -c);
        shot.camera.keys = vec![
            key(0.0, [2.8, 2.3, 2.8], q(Vec3::new(-0.3, 1.0, 0.0), 35.0), 35.0, Interpolation::Smooth),
            key(0.5, [2.2, 1.9, 2.1], q(Vec3::new(-0.2, 1.0, 0.05), 50.0), 33.0, Interpolation::Linear),
            key(1.25, [1.0, 1.6, 1.5], flipped, 28.0, Interpolation::Smooth),
            key(1.5, [0.4, 1.5, 1.2], q(Vec3::new(0.1, 1.0, 0.3), 95.0), 24.0, Interpolation::EaseInOut),
            key(1.75, [0.0, 1.2, 1.0], q(Vec3::new(0.0, 1.0, 0.2), 100.0), 30.0, Interpolation::Constant),
            key(2.0, [-0.5, 1.1, 0.8], q(Vec3::Y, 110.0), 40.0, Interpolation::Smooth),
        ];
        let k = ScalarKey::new;
        shot.tracks = vec![
            ParamTrack {
                path: "dof.focal_depth_m".into(),
                keys: vec![
                    k(0.0, 5.5, Interpolation::Smooth),
                    k(0.5, 4.6, Interpolation::EaseInOut),
                    ScalarKey { tangents: Some((-2.0, 1.5)), ..k(1.25, 3.1, Interpolation::Smooth) },
                    k(2.0, 3.3, Interpolation::Smooth),
                ],
            },
            ParamTrack {
                path: "tonemap.exposure_ev".into(),
                keys: vec![
                    k(0.25, 0.0, Interpolation::Linear),
                    k(1.0, -1.0, Interpolation::Smooth),
                    k(1.5, 0.5, Interpolation::Smooth),
                ],
            },
            ParamTrack {
                path: "grading.saturation".into(),
                keys: vec![k(0.0, 1.0, Interpolation::Constant), k(1.0, 0.6, Interpolation::Constant)],
            },
        ];
        shot
    }

    /// `q` and `-q` are the same rotation.
    fn same_rotation(a: [f32; 4], b: [f32; 4], tolerance: f32) -> bool {
        let close = |s: f32| (0..4).all(|i| (a[i] - s * b[i]).abs() <= tolerance);
        close(1.0) || close(-1.0)
    }

    fn baked(export: &GameShot) -> (f32, &[String], &[GameSample]) {
        match &export.animation {
            GameAnimation::Baked { fps, paths, samples } => (*fps, paths, samples),
            other => panic!("not baked: {other:?}"),
        }
    }

    fn keyed(export: &GameShot) -> (&[GameCameraKey], &[GameTrack]) {
        match &export.animation {
            GameAnimation::Keys { camera, tracks } => (camera, tracks),
            other => panic!("not keys: {other:?}"),
        }
    }

    #[test]
    fn bake_times_cover_the_shot_on_the_grid_and_its_end() {
        assert_eq!(bake_times(1.0, 4.0), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(bake_times(1.1, 2.0), [0.0, 0.5, 1.0, 1.1]);
        assert_eq!(bake_times(6.0, 24.0).len(), 145);
        assert_eq!(bake_times(6.0, 24.0)[60], 2.5);
        assert_eq!(bake_times(0.1, 30.0), [0.0, 1.0 / 30.0, 2.0 / 30.0, 0.1]);
        for (duration, fps) in [(6.0, 24.0), (0.7, 10.0), (8.0, 29.97), (1.0, 1000.0), (0.01, 0.5)] {
            let times = bake_times(duration, fps);
            assert_eq!(times[0], 0.0);
            assert_eq!(*times.last().unwrap(), duration);
            assert!(times.windows(2).all(|w| w[0] < w[1]), "{duration} at {fps}: {times:?}");
        }
    }

    #[test]
    fn bake_rates_are_checked_in_one_sentence() {
        for bad in [0.0, -24.0, f32::NAN, 1000.5, f32::INFINITY] {
            let msg = check_bake_fps(bad).unwrap_err().to_string();
            assert!(msg.starts_with(&format!("--bake {bad} must be more than 0")), "{msg}");
            assert!(!msg.contains('\n'));
        }
        check_bake_fps(1000.0).unwrap();
        check_bake_fps(0.5).unwrap();
    }

    #[test]
    fn baked_on_the_key_grid_gives_exactly_the_keys() {
        let shot = grid_shot();
        let base = LookSettings::default();
        for fps in [4.0, 24.0] {
            let export = game_shot(&shot, &base, &story_camera(), Some(fps));
            let (rate, paths, samples) = baked(&export);
            assert_eq!(rate, fps);
            assert_eq!(paths, ["dof.focal_depth_m", "tonemap.exposure_ev", "grading.saturation"]);
            assert_eq!(samples.len(), 2 * fps as usize + 1);
            let at = |t: f32| samples.iter().find(|s| s.time_s == t).unwrap_or_else(|| panic!("no sample at {t}"));
            for k in &shot.camera.keys {
                let s = at(k.time_s);
                assert_eq!(s.position, k.position, "position at {}", k.time_s);
                assert_eq!(s.fov_y_deg, k.fov_y_deg, "fov at {}", k.time_s);
                assert!(
                    same_rotation(s.orientation, k.orientation, 1e-5),
                    "{:?} vs {:?}",
                    s.orientation,
                    k.orientation
                );
            }
            for track in &shot.tracks {
                for k in &track.keys {
                    assert_eq!(at(k.time_s).values[&track.path], k.value, "{} at {}", track.path, k.time_s);
                }
            }
            // Unit and sign-continuous.
            for w in samples.windows(2) {
                let (a, b) = (Quat::from_array(w[0].orientation), Quat::from_array(w[1].orientation));
                assert!((b.length() - 1.0).abs() < 1e-5 && a.dot(b) >= 0.0, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn baked_samples_are_what_render_shot_renders() {
        let check = |shot: &Shot, base: &LookSettings, fps: f32| {
            let export = game_shot(shot, base, &story_camera(), Some(fps));
            let (_, paths, samples) = baked(&export);
            for s in samples {
                let expected = shot.sample(s.time_s, base, &story_camera());
                assert_eq!(s.position, expected.camera.eye.to_array());
                assert_eq!(s.fov_y_deg.to_radians(), expected.camera.fov_y_rad);
                let q = orientation_of(&expected.camera).to_array();
                assert!(same_rotation(s.orientation, q, 1e-5), "at {}: {:?} vs {q:?}", s.time_s, s.orientation);
                assert_eq!(s.values.len(), paths.len());
                for (path, value) in &s.values {
                    assert_eq!(Some(*value), expected.look.get(path).and_then(|v| v.as_f32()), "{path}");
                }
            }
        };
        check(&grid_shot(), &LookSettings::default(), 30.0);
        let presets = workspace().join("presets");
        for name in ["story-dolly-rack-focus", "game-flyover"] {
            let path = presets.join(format!("{name}.shot.ron"));
            let shot = Shot::read(&path).unwrap().value;
            let base = shot.look_path(&path).map_or_else(LookSettings::default, |p| LookSettings::load(&p).unwrap());
            check(&shot, &base, 24.0);
            check(&shot, &base, 7.0);
        }
    }

    #[test]
    fn exported_slopes_are_the_keys_tangents() {
        let shot = grid_shot();
        let export = game_shot(&shot, &LookSettings::default(), &story_camera(), None);
        let (camera, tracks) = keyed(&export);
        let keys = &shot.camera.keys;
        assert_eq!(camera.len(), keys.len());
        for axis in 0..3 {
            let curve: Vec<ScalarKey> =
                keys.iter().map(|k| ScalarKey::new(k.time_s, k.position[axis], k.interpolation)).collect();
            for (i, k) in camera.iter().enumerate() {
                let (inn, out) = curve::key_tangents(&curve, i);
                assert_eq!((k.position_in_slope[axis], k.position_out_slope[axis]), (inn, out));
            }
        }
        let fov: Vec<ScalarKey> = keys.iter().map(|k| ScalarKey::new(k.time_s, k.fov_y_deg, k.interpolation)).collect();
        for (i, k) in camera.iter().enumerate() {
            assert_eq!((k.fov_in_slope, k.fov_out_slope), curve::key_tangents(&fov, i));
            assert_eq!(k.position, keys[i].position);
            assert_eq!(k.interpolation, format!("{:?}", keys[i].interpolation));
        }
        // Some slopes are not zero: the middle Smooth keys of the dolly.
        assert!(camera[2].position_out_slope.iter().any(|s| *s != 0.0), "{:?}", camera[2]);
        assert_eq!(tracks.len(), shot.tracks.len());
        for (got, track) in tracks.iter().zip(&shot.tracks) {
            assert_eq!(got.path, track.path);
            for (i, k) in got.keys.iter().enumerate() {
                assert_eq!((k.in_slope, k.out_slope), curve::key_tangents(&track.keys, i));
                assert_eq!((k.time_s, k.value), (track.keys[i].time_s, track.keys[i].value));
            }
        }
        // Explicit tangents come through as they are.
        assert_eq!((tracks[0].keys[2].in_slope, tracks[0].keys[2].out_slope), (-2.0, 1.5));
        assert_eq!((tracks[0].unit.as_str(), tracks[0].min, tracks[0].max), ("m", 0.0, 10000.0));
        // Orientations are unit and sign-continuous (the third key was stored flipped).
        for w in camera.windows(2) {
            let (a, b) = (Quat::from_array(w[0].orientation), Quat::from_array(w[1].orientation));
            assert!((a.length() - 1.0).abs() < 1e-6 && a.dot(b) >= 0.0);
        }
        assert!(same_rotation(camera[2].orientation, keys[2].orientation, 1e-6));
        assert_ne!(camera[2].orientation, keys[2].orientation);
    }

    #[test]
    fn shot_exports_round_trip_through_ron() {
        let shot = grid_shot();
        for bake in [None, Some(24.0)] {
            let export = shot_export(&shot, &LookSettings::default(), &story_camera(), "grid", bake);
            let text = to_ron_string(&export);
            assert_eq!(
                text,
                to_ron_string(&shot_export(&shot, &LookSettings::default(), &story_camera(), "grid", bake))
            );
            assert!(text.contains(if bake.is_some() { "animation: Baked(" } else { "animation: Keys(" }), "{text}");
            let back = from_ron_str(&text, "grid.game.ron").unwrap();
            assert_eq!(back, export);
            assert_eq!(back.look, look_export(&LookSettings::default(), "grid").look);
            let typo = text.replace("fov_y_deg", "fov_deg");
            assert!(from_ron_str(&typo, "x").is_err());
        }
    }

    #[test]
    fn a_shot_without_camera_keys_holds_the_scenes_camera() {
        let mut shot = grid_shot();
        shot.camera.keys.clear();
        let fallback = story_camera();
        let export = game_shot(&shot, &LookSettings::default(), &fallback, None);
        let (camera, _) = keyed(&export);
        assert_eq!(camera.len(), 1);
        assert_eq!((camera[0].time_s, camera[0].interpolation.as_str()), (0.0, "Constant"));
        assert_eq!(camera[0].position, fallback.eye.to_array());
        assert_eq!((export.near_m, export.far_m), (fallback.near_m, fallback.far_m));
        let export = game_shot(&shot, &LookSettings::default(), &fallback, Some(4.0));
        for s in baked(&export).2 {
            assert_eq!(s.position, fallback.eye.to_array());
            assert!(same_rotation(s.orientation, orientation_of(&fallback).to_array(), 1e-6));
            assert_eq!(s.fov_y_deg, fallback.fov_y_rad.to_degrees());
        }
    }

    #[test]
    fn base_values_are_the_starting_looks_keyable_values() {
        let mut look = LookSettings::default();
        look.dof.no_blur_range_m = 0.3;
        let export = game_shot(&grid_shot(), &look, &story_camera(), None);
        assert_eq!(export.base_values["dof.no_blur_range_m"], 0.3);
        assert_eq!(export.base_values["tonemap.exposure_ev"], 0.0);
        let keyable = LookSettings::params().iter().filter(|p| p.keyable).count();
        assert_eq!(export.base_values.len(), keyable);
        assert!(!export.base_values.contains_key("lighting.shadow_map_size"));
    }

    // A runtime's evaluation of the keys exactly as docs/game-export.md specifies it, with
    // nothing from lookdev but the exported numbers.

    fn smoothstep(u: f32) -> f32 {
        u * u * (3.0 - 2.0 * u)
    }

    /// The segment containing `t`: Err(index to hold) outside the keys.
    fn doc_segment(times: &[f32], t: f32) -> Result<(usize, f32), usize> {
        let n = times.len();
        if n == 1 || t <= times[0] {
            return Err(0);
        }
        if t >= times[n - 1] {
            return Err(n - 1);
        }
        let i = (0..n - 1).rev().find(|&i| times[i] <= t).unwrap();
        Ok((i, (t - times[i]) / (times[i + 1] - times[i])))
    }

    fn doc_scalar(keys: &[(f32, f32, &str, f32, f32)], t: f32) -> f32 {
        let times: Vec<f32> = keys.iter().map(|k| k.0).collect();
        let (i, u) = match doc_segment(&times, t) {
            Err(i) => return keys[i].1,
            Ok(s) => s,
        };
        let ((t0, v0, interp, _, m0), (t1, v1, _, m1, _)) = (keys[i], keys[i + 1]);
        let h = t1 - t0;
        match interp {
            "Constant" => v0,
            "Linear" => v0 + (v1 - v0) * u,
            "EaseInOut" => v0 + (v1 - v0) * smoothstep(u),
            "Smooth" => {
                let (u2, u3) = (u * u, u * u * u);
                (2.0 * u3 - 3.0 * u2 + 1.0) * v0
                    + (u3 - 2.0 * u2 + u) * h * m0
                    + (-2.0 * u3 + 3.0 * u2) * v1
                    + (u3 - u2) * h * m1
            }
            other => panic!("{other}"),
        }
    }

    fn doc_slerp(a: Quat, b: Quat, u: f32) -> Quat {
        let b = if a.dot(b) < 0.0 { -b } else { b };
        a.slerp(b, u).normalize()
    }

    fn doc_log(q: Quat) -> glam::Vec3 {
        let v = glam::Vec3::new(q.x, q.y, q.z);
        if v.length() < 1e-7 { glam::Vec3::ZERO } else { v / v.length() * v.length().atan2(q.w) }
    }

    fn doc_exp(v: glam::Vec3) -> Quat {
        let a = v.length();
        if a < 1e-7 {
            return Quat::IDENTITY;
        }
        let s = a.sin() / a;
        Quat::from_xyzw(v.x * s, v.y * s, v.z * s, a.cos()).normalize()
    }

    fn doc_control(qs: &[Quat], i: usize) -> Quat {
        if i == 0 || i + 1 == qs.len() {
            return qs[i];
        }
        let inv = qs[i].inverse();
        let (a, b) = (doc_log(inv * qs[i + 1]), doc_log(inv * qs[i - 1]));
        (qs[i] * doc_exp(-(a + b) / 4.0)).normalize()
    }

    fn doc_orientation(keys: &[GameCameraKey], t: f32) -> Quat {
        let times: Vec<f32> = keys.iter().map(|k| k.time_s).collect();
        let qs: Vec<Quat> = keys.iter().map(|k| Quat::from_array(k.orientation)).collect();
        let (i, u) = match doc_segment(&times, t) {
            Err(i) => return qs[i],
            Ok(s) => s,
        };
        match keys[i].interpolation.as_str() {
            "Constant" => qs[i],
            "Linear" => doc_slerp(qs[i], qs[i + 1], u),
            "EaseInOut" => doc_slerp(qs[i], qs[i + 1], smoothstep(u)),
            "Smooth" => {
                let outer = doc_slerp(qs[i], qs[i + 1], u);
                let inner = doc_slerp(doc_control(&qs, i), doc_control(&qs, i + 1), u);
                doc_slerp(outer, inner, 2.0 * u * (1.0 - u))
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn keys_evaluated_as_documented_match_the_shot() {
        let presets = workspace().join("presets");
        let shipped = ["story-dolly-rack-focus", "game-flyover"].map(|n| {
            let path = presets.join(format!("{n}.shot.ron"));
            Shot::read(&path).unwrap().value
        });
        for shot in [grid_shot()].iter().chain(&shipped) {
            let base = LookSettings::default();
            let export = game_shot(shot, &base, &story_camera(), None);
            let (camera, tracks) = keyed(&export);
            for n in 0..=400 {
                let t = shot.duration_s * n as f32 / 400.0;
                let expected = shot.sample(t, &base, &story_camera());
                let axis = |a: usize| {
                    let keys: Vec<_> = camera
                        .iter()
                        .map(|k| {
                            (
                                k.time_s,
                                k.position[a],
                                k.interpolation.as_str(),
                                k.position_in_slope[a],
                                k.position_out_slope[a],
                            )
                        })
                        .collect();
                    doc_scalar(&keys, t)
                };
                let eye = expected.camera.eye;
                for (a, e) in [eye.x, eye.y, eye.z].into_iter().enumerate() {
                    assert!(
                        (axis(a) - e).abs() <= 1e-4 * (1.0 + e.abs()),
                        "{} axis {a} at {t}: {} vs {e}",
                        shot.name,
                        axis(a)
                    );
                }
                let fov: Vec<_> = camera
                    .iter()
                    .map(|k| (k.time_s, k.fov_y_deg, k.interpolation.as_str(), k.fov_in_slope, k.fov_out_slope))
                    .collect();
                let fov_deg = expected.camera.fov_y_rad.to_degrees();
                assert!((doc_scalar(&fov, t) - fov_deg).abs() < 1e-3, "{} fov at {t}", shot.name);
                let q = doc_orientation(camera, t);
                let want = orientation_of(&expected.camera);
                assert!(q.dot(want).abs() > 1.0 - 1e-6, "{} orientation at {t}: {q:?} vs {want:?}", shot.name);
                for track in tracks {
                    let keys: Vec<_> = track
                        .keys
                        .iter()
                        .map(|k| (k.time_s, k.value, k.interpolation.as_str(), k.in_slope, k.out_slope))
                        .collect();
                    let v = doc_scalar(&keys, t).clamp(track.min, track.max);
                    let e = expected.look.get(&track.path).unwrap().as_f32().unwrap();
                    assert!((v - e).abs() <= 1e-5 * (1.0 + e.abs()), "{} {} at {t}: {v} vs {e}", shot.name, track.path);
                }
            }
        }
    }

    #[test]
    fn export_command_writes_shot_exports() {
        let dir = scratch("shot-command");
        let shot = workspace().join("presets/story-dolly-rack-focus.shot.ron");
        let out = dir.join("dolly.game.ron");
        let msg = |a: ExportArgs| export_command(&a).unwrap_err().to_string();
        assert!(msg(args(None, Some(&shot), Some(0.0), &out)).starts_with("--bake 0 must be more than 0"));
        assert!(msg(args(None, Some(&shot), None, &dir.join("x.ron"))).contains("must end in .game.ron"));
        assert!(msg(args(None, Some(&shot), None, &dir.join("no").join("x.game.ron"))).contains("does not exist"));
        assert!(!out.exists());
        export_command(&args(None, Some(&shot), None, &out)).unwrap();
        let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
        assert_eq!(export.source, "story-dolly-rack-focus");
        assert_eq!(
            export.look,
            look_export(&LookSettings::load(&workspace().join("presets/story-closeup.look.ron")).unwrap(), "x").look
        );
        assert_eq!(export.shots.len(), 1);
        assert_eq!(export.shots[0].name, "story dolly with a rack focus");
        assert_eq!(export.shots[0].scene, "story");
        export_command(&args(None, Some(&shot), Some(24.0), &out)).unwrap();
        let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
        assert_eq!(baked(&export.shots[0]).2.len(), 145);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn shot_names() {
        assert_eq!(shot_name(Path::new("presets/game-flyover.shot.ron")), "game-flyover");
        assert_eq!(shot_name(Path::new("a.ron")), "a");
    }
}
