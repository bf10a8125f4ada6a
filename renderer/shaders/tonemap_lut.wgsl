// tonemap_lut.wgsl — the creative LUT after the grade (`tonemap_color`), for the tone-map
// pass and the fused DoF composite, which bind it at group 2 (passes/tonemap.rs). The CPU
// reference is renderer/src/reference/tonemap.rs `creative_lut` (step 8).

// TONE_CREATIVE_LUT false compiles out the creative LUT (none held, or a mix of 0).
override TONE_CREATIVE_LUT: bool = true;

// The creative 3D LUT (`grading.lut_file`, passes/tonemap.rs `CreativeLut`): display-encoded
// sRGB in, display-encoded sRGB out, red along x. A 2x2x2 identity when none is held.
@group(2) @binding(0) var creative_lut_texture: texture_3d<f32>;
@group(2) @binding(1) var creative_lut_sampler: sampler;

// The creative LUT on linear display RGB `c` in [0, 1]: encoded to sRGB, into the LUT's
// domain, sampled trilinearly between its lattice points (texel centres: (t (N - 1) + 0.5) / N),
// mixed with the input by `lut_mix`, and decoded again for the sRGB output's encoding.
fn creative_lut(c: vec3<f32>) -> vec3<f32> {
    let encoded = linear_to_srgb(c);
    let t = clamp((encoded - frame.tone.lut_domain_min.xyz) * frame.tone.lut_domain_scale.xyz, vec3<f32>(0.0), vec3<f32>(1.0));
    let n = frame.tone.lut_size;
    let looked_up = textureSampleLevel(creative_lut_texture, creative_lut_sampler, (t * (n - 1.0) + 0.5) / n, 0.0).rgb;
    let mixed = clamp(mix(encoded, looked_up, frame.tone.lut_mix), vec3<f32>(0.0), vec3<f32>(1.0));
    return srgb_to_linear(mixed);
}

// The whole chain: the grade, then the creative LUT where one is held and mixed in.
fn tonemap_color(hdr: vec3<f32>) -> vec3<f32> {
    let c = tonemap_graded(hdr);
    if (TONE_CREATIVE_LUT && frame.tone.lut_mix > 0.0) {
        return creative_lut(c);
    }
    return c;
}
