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
//! Versioning: [`GAME_FORMAT_VERSION`] goes up with every change to the fields or to what a
//! value means. A field added later (shots will be the first) carries `#[serde(default)]`, so
//! that this build's reader keeps reading every older file; a file of a newer version is
//! refused, naming both versions.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use lookdev_renderer::LookSettings;
use lookdev_renderer::reference::{dof, ssao, tonemap};
use lookdev_renderer::settings::Choice;
use serde::{Deserialize, Serialize};

use crate::document::files;

/// The `format` field of every game export.
pub const GAME_FORMAT: &str = "lookdev.game";

/// The format version this build writes (and the newest it reads).
pub const GAME_FORMAT_VERSION: u32 = 1;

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
    /// The look's name: its file name without `.look.ron` (`warm-dusk`). Informative only.
    pub source: String,
    /// The look, resolved for a runtime.
    pub look: GameLook,
    // Shots come later, as `#[serde(default)] pub shots: Vec<GameShot>` (format version 2),
    // so that version-1 files still read.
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
    }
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

/// `lookdev export`: a look (or, later, a shot) resolved for a game runtime.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The look preset to export (.look.ron).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// The story-mode shot to export (.shot.ron).
    #[arg(long)]
    pub shot: Option<PathBuf>,
    /// Bake a shot's tracks at this many samples per second instead of writing keys.
    #[arg(long, value_name = "FPS")]
    pub bake: Option<f32>,
    /// Where to write the export (.game.ron).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `lookdev export`; the look reader's warnings go to stderr.
pub fn export_command(args: &ExportArgs) -> Result<()> {
    let look_path = match (&args.look, &args.shot) {
        (Some(_), Some(_)) => bail!("give either --look or --shot to export, not both"),
        (None, None) => bail!("give --look FILE.look.ron (or --shot FILE.shot.ron) to export"),
        (None, Some(_)) => bail!("shot export needs story mode's shot files, which this build does not read yet"),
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
        assert!(text.contains("format_version: 1,"), "{text}");
        assert_eq!(from_ron_str(&text, "x.game.ron").unwrap(), export);
    }

    #[test]
    fn reading_refuses_newer_versions_other_formats_and_unknown_fields() {
        let text = to_ron_string(&look_export(&LookSettings::default(), "d"));
        let newer = text.replace("format_version: 1,", "format_version: 2,");
        let err = from_ron_str(&newer, "x.game.ron").unwrap_err().to_string();
        assert_eq!(err, "x.game.ron is lookdev.game version 2, and this build reads versions 1 to 1");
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
        assert!(stale.is_empty(), "stale game exports (re-bless with LOOKDEV_BLESS=1): {stale:?}");
        // And no export without its preset.
        let mut found: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(GAME_EXTENSION))
            .collect();
        found.sort();
        expected_names.sort();
        assert_eq!(found, expected_names, "presets/exports/ holds an export without a preset");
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

        assert_eq!(
            msg(args(None, Some(&shot), None, &out)),
            "shot export needs story mode's shot files, which this build does not read yet"
        );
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
}
