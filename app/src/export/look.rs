//! A look resolved for a runtime ([`look_export`]): each value in its runtime unit, the
//! derived constants (CoC curves, blur widths, the white-balance matrix, the SSAO kernel
//! and reflection vectors) computed by the renderer's own code.

use lookdev_renderer::LookSettings;
use lookdev_renderer::reference::{dof, ssao, tonemap};
use lookdev_renderer::settings::{
    Choice, DofSettings, GradingSettings, LightingSettings, SsaoSettings, ToneMapSettings,
};

use super::environment;
use super::{
    GAME_FORMAT, GAME_FORMAT_VERSION, GameCocCurve, GameDof, GameExport, GameGrading, GameLighting, GameLook, GameSsao,
    GameToneMap,
};

/// The renderer's guard on a ramp (`max - no_blur`) that validation rejects anyway.
const MIN_RAMP_M: f64 = 1e-4;

/// `amount * (sign * (depth - focal) - no_blur) / ramp` as `depth * scale + bias`, in f64.
fn coc_curve(amount: f32, focal_m: f32, no_blur_m: f32, max_blur_m: f32, sign: f64) -> GameCocCurve {
    let ramp = (max_blur_m as f64 - no_blur_m as f64).max(MIN_RAMP_M);
    let k = amount as f64 / ramp;
    GameCocCurve { scale: (sign * k) as f32, bias: (-k * (sign * focal_m as f64 + no_blur_m as f64)) as f32 }
}

/// A choice's name as look files spell it (`AcesFitted`).
pub(super) fn choice_name<T: Choice>(value: T) -> String {
    value.variant().name.to_string()
}

/// The look resolved for a runtime. `source` names where it came from (the look's name).
/// Its environment is resolved without reading a file: a sky lit by the look's default sun;
/// an HDRI with the path as the look names it and no coefficients. The exports lookdev
/// writes read the HDRI ([`super::resolved_look_export`]).
pub fn look_export(look: &LookSettings, source: &str) -> GameExport {
    GameExport {
        format: GAME_FORMAT.to_string(),
        format_version: GAME_FORMAT_VERSION,
        source: source.to_string(),
        look: GameLook {
            lighting: game_lighting(&look.lighting),
            tonemap: game_tonemap(&look.tonemap),
            grading: game_grading(&look.grading),
            ssao: game_ssao(&look.ssao),
            dof: game_dof(&look.dof),
            environment: Some(environment::game_environment(look, environment::default_sky_sun(look), None)),
        },
        shots: Vec::new(),
        sequences: Vec::new(),
        volumes: None,
    }
}

/// The lighting: the ambient colour times its intensity, the multipliers, the shadows.
fn game_lighting(l: &LightingSettings) -> GameLighting {
    GameLighting {
        ambient_rgb: l.ambient_color.map(|c| c * l.ambient_intensity),
        sun_multiplier: l.sun_intensity,
        local_light_multiplier: l.local_light_intensity,
        shadows_enabled: l.shadows_enabled,
        translucent_shadows: l.translucent_shadows,
        shadow_bias_texels: l.shadow_bias_texels,
        shadow_pcf_radius_texels: l.shadow_pcf_radius_texels,
        shadow_map_size: l.shadow_map_size,
    }
}

/// The tone mapping, with the exposure as the multiplier the shader applies.
fn game_tonemap(t: &ToneMapSettings) -> GameToneMap {
    GameToneMap {
        operator: choice_name(t.operator),
        exposure_ev: t.exposure_ev,
        // As the renderer's frame uniforms compute it.
        exposure_multiplier: 2f32.powf(t.exposure_ev),
        white_point: t.filmic_white_point,
    }
}

/// The grading as the shader applies it: the white-balance matrix, the constants, 1 / gamma.
fn game_grading(g: &GradingSettings) -> GameGrading {
    GameGrading {
        white_balance_matrix: tonemap::white_balance_matrix(g.temperature, g.tint),
        saturation: g.saturation,
        luma_weights: tonemap::REC709_LUMA,
        contrast: g.contrast,
        contrast_pivot: tonemap::MIDDLE_GREY,
        lift: g.lift,
        gamma: g.gamma,
        inv_gamma: g.gamma.map(|x| 1.0 / x),
        gain: g.gain,
        creative_lut: (!g.lut_file.trim().is_empty())
            .then(|| super::GameCreativeLut { file: g.lut_file.trim().replace('\\', "/"), mix: g.lut_mix }),
    }
}

/// SSAO at its effective quality: the kernels and reflection vectors the pass uploads, the
/// radii and falloffs in metres, the blur.
fn game_ssao(s: &SsaoSettings) -> GameSsao {
    let (samples, full_resolution, blur_passes) = s.effective();
    let wide = s.wide_count(samples);
    // The kernel the SSAO pass uploads: the first `wide` entries (w = 0) are the wide set.
    let kernel = ssao::kernel(samples, wide);
    let set = |w: f32| kernel.iter().filter(|k| k[3] == w).map(|k| [k[0], k[1], k[2]]).collect::<Vec<_>>();
    let (wide_kernel, tight_kernel) = (set(0.0), set(1.0));
    GameSsao {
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
    }
}

/// Depth of field as CoC curves (near only when on) and the blur levels' widths.
fn game_dof(d: &DofSettings) -> GameDof {
    GameDof {
        enabled: d.enabled,
        far: coc_curve(d.dof_amount, d.focal_depth_m, d.no_blur_range_m, d.max_blur_range_m, 1.0),
        near: d
            .near_enabled
            .then(|| coc_curve(d.near_amount, d.focal_depth_m, d.near_no_blur_range_m, d.near_max_blur_range_m, -1.0)),
        max_blur_radius_px_at_720: d.max_blur_radius_px,
        level_sigmas_px_at_720: dof::level_sigmas_px(d, dof::REFERENCE_HEIGHT_PX as u32),
        depth_order_tolerance: dof::BEHIND_TOLERANCE,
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
