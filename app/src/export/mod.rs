//! The game export (`*.game.ron`): a look resolved to what a game runtime needs, every value
//! in its runtime unit and every derived constant precomputed, under a `format` name and
//! version. `docs/game-export.md` specifies it field by field; `examples/game-reader/` reads
//! it with serde + ron alone.
//!
//! The values come from the renderer's own code wherever it computes them: the white-balance
//! matrix from [`tonemap::white_balance_matrix`], the SSAO kernel from [`ssao::kernel`] and
//! its reflection vectors from [`ssao::noise_texture`], the DoF blur widths from
//! [`dof::level_sigmas_px`]. The CoC curve is rewritten as `saturate(depth * scale + bias)`
//! and tested against [`lookdev_renderer::reference::dof::coc`].
//!
//! A shot export (`lookdev export --shot`, format version 2) adds the shot: its camera and
//! keyed look parameters either as keys, each with the slopes it actually has (so that a
//! runtime evaluates the curves with no clamping logic of its own), or baked at a fixed
//! rate with [`Shot::sample`], the function `lookdev render --shot --time` renders with.
//!
//! A sequence export (`lookdev export --sequence`, format version 3) adds the sequence: its
//! cuts in order, each with its span of sequence time, the part of its shot it shows, its
//! look, and its shot's keys or samples trimmed to that part ([`sequence_export`]), so that a
//! runtime never interpolates across a cut.
//!
//! Every look (the export's and each cut's) carries its environment (format version 5,
//! `environment.rs`): the source, the HDRI's path relative to the export file, rotation,
//! intensity, background, and the diffuse irradiance as nine SH coefficients projected by
//! the renderer's own [`sh::irradiance_of`].
//!
//! Versioning: [`GAME_FORMAT_VERSION`] goes up with every change to the fields or to what a
//! value means. A field added later (`shots` in version 2, `sequences` in version 3,
//! `volumes` in version 4, a look's `environment` in version 5) carries
//! `#[serde(default)]`, so
//! that this build's reader keeps reading every older file; a file of a newer version is
//! refused, naming both versions.
//!
//! [`tonemap::white_balance_matrix`]: lookdev_renderer::reference::tonemap::white_balance_matrix
//! [`ssao::kernel`]: lookdev_renderer::reference::ssao::kernel
//! [`ssao::noise_texture`]: lookdev_renderer::reference::ssao::noise_texture
//! [`dof::level_sigmas_px`]: lookdev_renderer::reference::dof::level_sigmas_px
//! [`Shot::sample`]: crate::timeline::shot::Shot::sample
//! [`sh::irradiance_of`]: lookdev_renderer::environment::sh::irradiance_of
//!
//! This file holds the format's types and reading and writing it; `look.rs` resolves a
//! look, `environment.rs` its environment, `shot.rs` a shot, `sequence.rs` a sequence;
//! `lut.rs` is `export --look --lut`, the look's tone map and grading as a 3D LUT (`.cube`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::ron_scan::{check_nesting, ron_options};
use serde::{Deserialize, Serialize};

use crate::document::files;

pub mod environment;
mod look;
pub mod lut;
mod sequence;
#[cfg(test)]
mod sequence_tests;
mod shot;
#[cfg(test)]
mod tests;
pub mod volumes;

pub use look::look_export;
pub use sequence::{CutSource, cut_bake_times, read_sequence_export, sequence_export, sequence_name};
pub use shot::{MAX_BAKE_FPS, bake_times, check_bake_fps, game_shot, read_shot_export, shot_export, shot_name};

/// The `format` field of every game export.
pub const GAME_FORMAT: &str = "lookdev.game";

/// The format version this build writes (and the newest it reads).
pub const GAME_FORMAT_VERSION: u32 = 5;

/// How a game export's file name ends.
pub const GAME_EXTENSION: &str = ".game.ron";

/// How deep a game export's brackets nest: the export, its sequences, a sequence, its cuts,
/// a cut, its shot, the shot's animation's `Keys(`, its tracks, a track, its keys, a key.
pub const GAME_NESTING: usize = 11;

/// A game export file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameExport {
    /// Always [`GAME_FORMAT`].
    pub format: String,
    /// [`GAME_FORMAT_VERSION`] when written by this build.
    pub format_version: u32,
    /// The look's name: its file name without `.look.ron` (`warm-dusk`); for a shot export
    /// the shot's file name without `.shot.ron`, for a sequence export the sequence's without
    /// `.sequence.ron`. Informative only.
    pub source: String,
    /// The look, resolved for a runtime (a shot export: the look the shot starts from; a
    /// sequence export: the look its first cut starts from).
    pub look: GameLook,
    /// The shots (version 2; absent in version 1, so empty there): none in a look or
    /// sequence export, one in a shot export.
    #[serde(default)]
    pub shots: Vec<GameShot>,
    /// The sequences (version 3; absent before, so empty there): one in a sequence export,
    /// none in the others.
    #[serde(default)]
    pub sequences: Vec<GameSequence>,
    /// The look volumes to blend `look` by at the camera (version 4; absent before, and in
    /// an export without them): [`volumes::GameVolumes`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volumes: Option<volumes::GameVolumes>,
}

/// A sequence resolved for a runtime (format version 3): its cuts, one after another.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSequence {
    /// The sequence's name, as its file gives it.
    pub name: String,
    /// Frames per second of its renders: frame N shows sequence time N / frame_rate.
    pub frame_rate: f32,
    /// Seconds: the last cut's `end_s`.
    pub duration_s: f32,
    /// In order; at least one. Each starts where the one before ends.
    pub cuts: Vec<GameCut>,
}

/// One cut of a sequence: a part of a shot, shown from `start_s` to `end_s` of sequence time.
/// At sequence time `t` with `start_s <= t < end_s` it shows shot time
/// `in_s + (t - start_s)`, the mapping `lookdev render --sequence` renders with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameCut {
    /// The shot file as the sequence names it (relative to the sequence file). Informative.
    pub shot_file: String,
    /// Sequence time the cut starts, seconds (0 for the first; the cut before's `end_s`).
    pub start_s: f32,
    /// Sequence time it ends, seconds: the next cut's `start_s`, which owns that instant.
    pub end_s: f32,
    /// Shot time shown at `start_s`, seconds.
    pub in_s: f32,
    /// Shot time the cut leaves at `end_s`, seconds.
    pub out_s: f32,
    /// The look the cut starts from (the cut's own, else its shot's, else the defaults).
    pub look: GameLook,
    /// The cut's shot, resolved as a shot export's is but only the part the cut shows: its
    /// keys that shape the curves from `in_s` to `out_s`, or its samples from `in_s` to
    /// `out_s`. Times are shot times; `base_values` are the cut's look's.
    pub shot: GameShot,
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
    /// The look's environment (version 5; absent before, so None there):
    /// [`environment::GameEnvironment`].
    #[serde(default)]
    pub environment: Option<environment::GameEnvironment>,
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
    /// The creative LUT applied after the grade (version 5; absent before, and None when
    /// the look names none): [`GameCreativeLut`].
    #[serde(default)]
    pub creative_lut: Option<GameCreativeLut>,
}

/// A look's creative LUT (`grading.lut_file`): a 3D `.cube` whose input and output are
/// display-encoded sRGB. After the grade and its clamp to [0, 1]: `e = srgb_encode(c)`;
/// `e = clamp(mix(e, lut(e), mix), 0, 1)`, `lut` sampled trilinearly over the file's
/// `DOMAIN_MIN`..`DOMAIN_MAX`; the display shows `e`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameCreativeLut {
    /// The `.cube` file, relative to the export file's folder (absolute where no relative
    /// path reaches it).
    pub file: String,
    /// How much of the LUT's answer is blended in (`grading.lut_mix`, 0..1).
    pub mix: f32,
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
        /// is not on the grid; in a sequence's cut, at the shot times of the sequence's grid
        /// inside the cut, from `in_s` to `out_s` ([`cut_bake_times`]).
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
    check_nesting(text, file_label, "a game export", GAME_NESTING)?;
    let header: Header =
        ron_options().from_str(text).map_err(|e| anyhow::anyhow!("{file_label} is not a game export: {e}"))?;
    if header.format != GAME_FORMAT {
        bail!("{file_label} has format \"{}\", not \"{GAME_FORMAT}\"", header.format);
    }
    if header.format_version > GAME_FORMAT_VERSION || header.format_version == 0 {
        bail!(
            "{file_label} is {GAME_FORMAT} version {}, and this build reads versions 1 to {GAME_FORMAT_VERSION}",
            header.format_version
        );
    }
    ron_options().from_str(text).map_err(|e| anyhow::anyhow!("{file_label}: {e}"))
}

/// The look's name from its file name: `presets/warm-dusk.look.ron` gives `warm-dusk`.
pub fn look_name(path: &Path) -> String {
    file_name_without(path, ".look.ron")
}

/// A file's name without `suffix` (else without `.ron`), as exports name their source:
/// `presets/warm-dusk.look.ron` less `.look.ron` is `warm-dusk`.
fn file_name_without(path: &Path, suffix: &str) -> String {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    match name.strip_suffix(suffix).or_else(|| name.strip_suffix(".ron")) {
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
/// the source is the export's own name (the editor names it after the look file). An HDRI
/// path relative to a look file is resolved against the working folder here: give the look
/// file with [`write_look_export_for`].
pub fn write_look_export(look: &LookSettings, path: &Path) -> Result<()> {
    write_look_export_for(look, None, path)
}

/// [`write_look_export`] of a look read from (or saved to) `look_path`, which its
/// environment's HDRI path is relative to.
pub fn write_look_export_for(look: &LookSettings, look_path: Option<&Path>, path: &Path) -> Result<()> {
    let name = check_export_path(path)?;
    let mut resolver = environment::EnvironmentResolver::default();
    let export = resolved_look_export(look, look_path, &name, &mut resolver)?;
    write_export(export, path)
}

/// [`write_look_export`] with the `source` given (the look not from a file).
pub fn write_look_export_with_source(look: &LookSettings, source: &str, path: &Path) -> Result<()> {
    check_export_path(path)?;
    let mut resolver = environment::EnvironmentResolver::default();
    write_export(resolved_look_export(look, None, source, &mut resolver)?, path)
}

/// [`look_export`] with the look's environment resolved ([`environment::EnvironmentResolver`]):
/// its HDRI read from the file the look at `look_path` names, the sky lit by the look's
/// default sun.
pub fn resolved_look_export(
    look: &LookSettings,
    look_path: Option<&Path>,
    source: &str,
    resolver: &mut environment::EnvironmentResolver,
) -> Result<GameExport> {
    // The files the look names, absolute (relative_files makes them relative to the export).
    let mut look = look.clone();
    crate::look_files::anchor(&mut look, look_path);
    let look = &look;
    let mut export = look_export(look, source);
    export.look.environment = Some(resolver.resolve(look, look_path, environment::default_sky_sun(look))?);
    Ok(export)
}

/// Writes `export` to `path` atomically, its HDRI paths made relative to the file's folder.
fn write_export(mut export: GameExport, path: &Path) -> Result<()> {
    check_creative_luts(&export)?;
    environment::relative_files(&mut export, path);
    files::write_atomic(path, to_ron_string(&export).as_bytes())
}

/// Every creative LUT an export names reads as a `.cube` (one sentence naming the file and
/// line where it does not), so a runtime is never handed a broken one.
fn check_creative_luts(export: &GameExport) -> Result<()> {
    let looks =
        std::iter::once(&export.look).chain(export.sequences.iter().flat_map(|s| s.cuts.iter().map(|c| &c.look)));
    for lut in looks.filter_map(|look| look.grading.creative_lut.as_ref()) {
        lookdev_renderer::cube_lut::CubeLut::read(Path::new(&lut.file)).map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(())
}

/// `lookdev export`: a look, a shot and the look it starts from, or a sequence's cuts with
/// their looks, resolved for a game runtime.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The look preset to export (.look.ron).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// The story-mode shot to export (.shot.ron).
    #[arg(long)]
    pub shot: Option<PathBuf>,
    /// The sequence to export (.sequence.ron): each cut's look and the part of its shot it
    /// shows, placed in sequence time.
    #[arg(long)]
    pub sequence: Option<PathBuf>,
    /// Bake a shot's (or each cut's) camera and tracks at this many samples per second (more
    /// than 0, at most 1000) instead of writing its keys.
    #[arg(long, value_name = "FPS")]
    pub bake: Option<f32>,
    /// Where to write the export (.game.ron).
    #[arg(long, required_unless_present = "lut")]
    pub out: Option<PathBuf>,
    /// Instead of a game export, write the look's exposure, tone map and grading as a 3D LUT
    /// in the .cube format, over a log2 shaper of the scene-linear input (`lut.rs`).
    #[arg(long, value_name = "FILE.cube")]
    pub lut: Option<PathBuf>,
    /// With --look: the look volumes (.volumes.ron) to export with it, for a runtime to
    /// blend the look by at its camera (format version 4).
    #[arg(long, requires = "look")]
    pub volumes: Option<PathBuf>,
    /// The LUT's points per axis, 2 to 65 (default 33).
    #[arg(long = "size", value_name = "N", requires = "lut")]
    pub lut_size: Option<u32>,
}

/// Runs `lookdev export`; the readers' warnings go to stderr.
pub fn export_command(args: &ExportArgs) -> Result<()> {
    if let Some(lut_path) = &args.lut {
        return lut::lut_export_command(args, lut_path);
    }
    let out = args.out.as_deref().ok_or_else(|| anyhow!("give --out FILE.game.ron: where the export goes"))?;
    let look_path = match (&args.look, &args.shot, &args.sequence) {
        (None, None, None) => {
            bail!("give --look FILE.look.ron (or --shot FILE.shot.ron, or --sequence FILE.sequence.ron) to export")
        }
        (None, Some(shot), None) => return export_timed_command(shot, args.bake, out, read_shot_export),
        (None, None, Some(sequence)) => {
            return export_timed_command(sequence, args.bake, out, read_sequence_export);
        }
        (Some(look), None, None) => look,
        _ => bail!("give only one of --look, --shot and --sequence to export"),
    };
    if args.bake.is_some() {
        bail!("--bake applies to shot and sequence exports, and --look exports a look");
    }
    check_export_path(out)?;
    files::check_writable(out)?;
    let loaded = LookSettings::read(look_path)?;
    for warning in &loaded.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    let mut resolver = environment::EnvironmentResolver::default();
    let mut export = resolved_look_export(&loaded.value, Some(look_path), &look_name(look_path), &mut resolver)
        .with_context(|| format!("cannot export {}", look_path.display()))?;
    for warning in &resolver.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    if let Some(volumes_path) = &args.volumes {
        let set = crate::volumes::VolumeSet::read(volumes_path)?;
        for warning in &set.warnings {
            eprintln!("lookdev: warning: {warning}");
        }
        export.volumes = Some(volumes::volumes_export(&set.value, &loaded.value));
    }
    write_export(export, out).with_context(|| format!("cannot export {}", look_path.display()))
}

/// A reader of a shot or sequence file and a `--bake` rate into its export and the readers'
/// warnings ([`read_shot_export`], [`read_sequence_export`]).
type ReadTimed = fn(&Path, Option<f32>) -> Result<(GameExport, Vec<String>)>;

/// `lookdev export --shot FILE` or `--sequence FILE`, `[--bake FPS] --out FILE.game.ron`:
/// `read` resolves the file into its export and the readers' warnings.
fn export_timed_command(path: &Path, bake: Option<f32>, out: &Path, read: ReadTimed) -> Result<()> {
    if let Some(fps) = bake {
        check_bake_fps(fps)?;
    }
    check_export_path(out)?;
    files::check_writable(out)?;
    let (export, warnings) = read(path, bake)?;
    for warning in &warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    write_export(export, out).with_context(|| format!("cannot export {}", path.display()))
}
