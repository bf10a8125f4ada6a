// ssao_uniform.wgsl — the SSAO passes' uniform block, declared once (passes/ssao.rs
// `SsaoUniforms`, built from SsaoSettings in `SsaoPass::prepare`); included by ssao.wgsl's
// module and by the transparencies' AO geometry (ssao_transparent.wgsl).

struct Ssao {
    // xyz: unit-ball offset; w: its length (reflection and the hemisphere flip keep it). The
    // first `wide_count` are the wide set, the rest the tight set.
    kernel: array<vec4<f32>, 32>,
    sample_count: f32,
    wide_count: f32,
    wide_radius_m: f32,
    tight_radius_m: f32,
    wide_strength: f32,
    tight_strength: f32,
    // Falloff start (x radius) and exponent.
    falloff_scale: f32,
    falloff_exponent: f32,
    // The screen-radius limiter (AO-target pixels); AO-target pixels per metre at 1 m depth.
    limiter_px: f32,
    px_per_m_at_1m: f32,
    // Blur edge thresholds: depth (x depth) and normal (cosine).
    blur_depth_threshold: f32,
    blur_normal_cos: f32,
    strength: f32,
    reference_samples: f32,
    // Full-size / AO-size ratio.
    ratio: f32,
    _pad: f32,
    // xy: AO-target size, zw: 1 / size.
    ao_viewport: vec4<f32>,
};
