// ssao.wgsl — the talk's screen-space ambient occlusion, in five entry points:
//   ssao_downsample_fs  G-buffer depth + normal -> AO-size depth + normal (the talk's
//                       reduced-size depth buffer: the closest of each 2x2 at quarter size)
//   ssao_fs             N offset vectors per pixel in a wide and a tight set, reflected by a
//                       tiled random vector, flipped into the normal's hemisphere, limited in
//                       screen extent, projected back to the depth map and compared
//   ssao_reference_fs   brute force: hundreds of samples per pixel at full size, no limiter
//   ssao_blur_fs        edge-preserving Gaussian (one axis per pipeline)
//   ssao_upsample_fs    depth/normal-aware upsampling (ssao_upsample.wgsl) into the albedo
//                       target's alpha, where the forward path and the `ssao` view read
//                       it (the deferred ambient + sun pass upsamples in place)
// The CPU reference for the occlusion function, limiter and blur weights is
// renderer/src/reference/ssao.rs.

// `Ssao` (the uniform block of every SSAO pass): ssao_uniform.wgsl.

@group(1) @binding(0) var full_depth: texture_2d<f32>;
@group(1) @binding(1) var full_normal: texture_2d<f32>;
// AO-size texels (ao_texel.wgsl: depth, normal, AO terms; one fetch per tap): the
// downsampled geometry, and the pass's AO input (raw or a blur's output).
@group(1) @binding(2) var ao_geometry: texture_2d<u32>;
@group(1) @binding(4) var noise: texture_2d<f32>;
@group(1) @binding(5) var ao_input: texture_2d<u32>;
@group(1) @binding(6) var<uniform> ssao: Ssao;

// Fraction of the per-texel depth slope added to the occlusion bias, and how far offsets are
// lifted off the tangent plane (times their length): together they keep grazing planes
// unoccluded at the nearest-texel lookup's precision.
const SLOPE_BIAS_SCALE: f32 = 0.25;
const HEMISPHERE_LIFT: f32 = 0.3;

// --- reduced-size depth -------------------------------------------------------------------

@fragment
fn ssao_downsample_fs(in: FullscreenOut) -> @location(0) vec4<u32> {
    let ratio = i32(ssao.ratio);
    let base = vec2<i32>(in.position.xy) * ratio;
    let size = vec2<i32>(textureDimensions(full_depth));
    var best = min(base, size - 1);
    var best_depth = textureLoad(full_depth, best, 0).r;
    for (var j = 0; j < ratio; j++) {
        for (var i = 0; i < ratio; i++) {
            let p = min(base + vec2<i32>(i, j), size - 1);
            let d = textureLoad(full_depth, p, 0).r;
            if (d < best_depth) {
                best_depth = d;
                best = p;
            }
        }
    }
    return pack_ao_texel(best_depth, textureLoad(full_normal, best, 0).xyz, vec3<f32>(1.0));
}

// --- the occlusion estimate --------------------------------------------------------------

// What `occlusion` needs of a sample set, computed once per set.
struct SetFalloff {
    // Metres: 2 % of the set's radius plus `slope_bias`, which absorbs the depth map's
    // sampling: the stored depth is read at the nearest texel, which on a steep (grazing)
    // surface differs from the depth at the exact sample position by up to half a texel's
    // worth of slope.
    bias: f32,
    // 1 / (falloff scale x radius).
    inv_falloff: f32,
};

fn set_falloff(radius: f32, slope_bias: f32) -> SetFalloff {
    return SetFalloff(0.02 * radius + slope_bias, 1.0 / max(ssao.falloff_scale * radius, 1e-6));
}

// Switch (renderer/src/switches.rs): false compiles the falloff's pow out (exponent 1).
override SSAO_FALLOFF_POWER: bool = true;

// reference/ssao.rs `occlusion`.
fn occlusion(delta: f32, f: SetFalloff) -> f32 {
    if (delta <= f.bias) {
        return 0.0;
    }
    let t = clamp(1.0 - (delta - f.bias) * f.inv_falloff, 0.0, 1.0);
    // The default linear falloff needs no pow.
    if (!SSAO_FALLOFF_POWER || ssao.falloff_exponent == 1.0) {
        return t;
    }
    return pow(t, ssao.falloff_exponent);
}

// reference/ssao.rs `limited_radius`, in AO-target pixels.
fn limited_radius(radius: f32, depth: f32) -> f32 {
    let extent = radius * ssao.px_per_m_at_1m / max(depth, 1e-6);
    return select(radius, radius * ssao.limiter_px / extent, extent > ssao.limiter_px);
}

// Occlusion of one offset from `p` (view space); `depth_map` is read at the projected point.
// Off-screen points never occlude (the talk's far-depth border colour).
fn sample_occlusion(p: vec3<f32>, offset: vec3<f32>, falloff: SetFalloff, use_full: bool) -> f32 {
    let q = p + offset;
    // Behind the eye (clip w = -z <= 0).
    if (q.z >= 0.0) {
        return 0.0;
    }
    let uv = uv_from_view_position(q);
    if (any(uv < vec2<f32>(0.0)) || any(uv >= vec2<f32>(1.0))) {
        return 0.0;
    }
    var stored: f32;
    if (use_full) {
        stored = textureLoad(full_depth, vec2<i32>(uv * frame.viewport.xy), 0).r;
    } else {
        stored = bitcast<f32>(textureLoad(ao_geometry, vec2<i32>(uv * ssao.ao_viewport.xy), 0).x);
    }
    if (is_sky(stored)) {
        return 0.0;
    }
    // How far the stored surface lies in front of the offset point.
    return occlusion(-q.z - stored, falloff);
}

// One-sided depth difference towards `offset` in the full-size (`use_full`) or the AO-size
// depth; "none" (a huge value) off the map or across the sky, so the other side is used at
// borders and silhouettes.
fn depth_step(use_full: bool, pixel: vec2<i32>, offset: vec2<i32>, depth: f32) -> f32 {
    let size = select(vec2<i32>(ssao.ao_viewport.xy), vec2<i32>(frame.viewport.xy), use_full);
    let p = pixel + offset;
    if (any(p < vec2<i32>(0)) || any(p >= size)) {
        return 1e30;
    }
    var d: f32;
    if (use_full) {
        d = textureLoad(full_depth, p, 0).r;
    } else {
        d = bitcast<f32>(textureLoad(ao_geometry, p, 0).x);
    }
    return select(abs(d - depth), 1e30, is_sky(d));
}

// Half a texel's worth of depth change along x plus along y (the smaller one-sided
// difference per axis, so a depth edge beside the pixel doesn't count): the most a
// nearest-texel lookup can be off on this surface.
fn depth_slope(use_full: bool, pixel: vec2<i32>, depth: f32) -> f32 {
    var sx = min(depth_step(use_full, pixel, vec2<i32>(1, 0), depth), depth_step(use_full, pixel, vec2<i32>(-1, 0), depth));
    var sy = min(depth_step(use_full, pixel, vec2<i32>(0, 1), depth), depth_step(use_full, pixel, vec2<i32>(0, -1), depth));
    sx = select(sx, 0.0, sx > 1e29);
    sy = select(sy, 0.0, sy > 1e29);
    return SLOPE_BIAS_SCALE * (sx + sy);
}

// Into the normal's hemisphere (no self-occlusion), lifted slightly off the tangent plane
// by HEMISPHERE_LIFT times `v`'s length, `length_v`.
fn hemisphere(v: vec3<f32>, n: vec3<f32>, length_v: f32) -> vec3<f32> {
    let flipped = select(v, -v, dot(v, n) < 0.0);
    return flipped + n * (HEMISPHERE_LIFT * length_v);
}

// Summed occlusion of kernel offsets `first` .. `end` (one sample set, its limited radius)
// around `p`, each reflected by the pixel's random vector.
fn set_occlusion(p: vec3<f32>, n: vec3<f32>, random: vec3<f32>, first: u32, end: u32, radius: f32, slope_bias: f32) -> f32 {
    let falloff = set_falloff(radius, slope_bias);
    var sum = 0.0;
    for (var i = first; i < end; i++) {
        let k = ssao.kernel[i];
        // A reflection keeps the length (k.w).
        let offset = hemisphere(reflect(k.xyz, random), n, k.w) * radius;
        sum += sample_occlusion(p, offset, falloff, false);
    }
    return sum;
}

@fragment
fn ssao_fs(in: FullscreenOut) -> @location(0) vec4<u32> {
    let pixel = vec2<i32>(in.position.xy);
    let packed = textureLoad(ao_geometry, pixel, 0);
    let geometry = unpack_ao_texel(packed);
    let depth = geometry.depth;
    if (is_sky(depth)) {
        return packed;
    }
    let uv = (vec2<f32>(pixel) + 0.5) * ssao.ao_viewport.zw;
    let p = view_position_from_depth(uv, depth);
    let n = normalize(geometry.normal);
    let random = normalize(textureLoad(noise, pixel % vec2<i32>(4), 0).xyz * 2.0 - 1.0);
    let slope_bias = depth_slope(false, pixel, depth);
    let samples = u32(ssao.sample_count);
    let wide = u32(ssao.wide_count);
    let wide_sum = set_occlusion(p, n, random, 0u, wide, limited_radius(ssao.wide_radius_m, depth), slope_bias);
    let tight_sum = set_occlusion(p, n, random, wide, samples, limited_radius(ssao.tight_radius_m, depth), slope_bias);
    let wide_ao = clamp(1.0 - ssao.wide_strength * wide_sum / max(f32(wide), 1.0), 0.0, 1.0);
    let tight_ao = clamp(1.0 - ssao.tight_strength * tight_sum / max(f32(samples - wide), 1.0), 0.0, 1.0);
    return with_ao_terms(packed, vec3<f32>(wide_ao * tight_ao, wide_ao, tight_ao));
}

fn hash(v: u32) -> u32 {
    var x = v;
    x ^= x >> 16u; x *= 0x7feb352du; x ^= x >> 15u; x *= 0x846ca68bu; x ^= x >> 16u;
    return x;
}

fn hash_float(v: u32) -> f32 {
    return f32(hash(v) >> 8u) / 16777216.0;
}

// Brute force over the full-size depth buffer: `reference_samples` stratified directions over
// the hemisphere per set, lengths uniform in volume, no limiter, no blur.
@fragment
fn ssao_reference_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let depth = textureLoad(full_depth, pixel, 0).r;
    if (is_sky(depth)) {
        return vec4<f32>(1.0);
    }
    let p = view_position_from_depth(in.uv, depth);
    let n = normalize(textureLoad(full_normal, pixel, 0).xyz);
    let total = u32(ssao.reference_samples);
    let wide = u32(round(f32(total) * ssao.wide_count / max(ssao.sample_count, 1.0)));
    let seed = hash(u32(pixel.x) * 1973u + u32(pixel.y) * 9277u);
    let slope_bias = depth_slope(true, pixel, depth);
    var wide_sum = 0.0;
    var tight_sum = 0.0;
    for (var i = 0u; i < total; i++) {
        let u1 = fract(f32(i) * 0.7548776662 + hash_float(seed));
        let u2 = fract(f32(i) * 0.5698402910 + hash_float(seed + 1u));
        let u3 = hash_float(seed ^ (i * 2654435761u));
        let z = 1.0 - 2.0 * u1;
        let r = sqrt(max(1.0 - z * z, 0.0));
        let phi = u2 * 6.2831853;
        let dir = vec3<f32>(r * cos(phi), r * sin(phi), z);
        let length = 0.15 + 0.85 * pow(u3, 1.0 / 3.0);
        let is_wide = i < wide;
        let radius = select(ssao.tight_radius_m, ssao.wide_radius_m, is_wide);
        let o = sample_occlusion(p, hemisphere(dir * length, n, length) * radius, set_falloff(radius, slope_bias), true);
        if (is_wide) { wide_sum += o; } else { tight_sum += o; }
    }
    let wide_ao = clamp(1.0 - ssao.wide_strength * wide_sum / max(f32(wide), 1.0), 0.0, 1.0);
    let tight_ao = clamp(1.0 - ssao.tight_strength * tight_sum / max(f32(total - wide), 1.0), 0.0, 1.0);
    return vec4<f32>(wide_ao * tight_ao, wide_ao, tight_ao, 1.0);
}

// --- edge-preserving blur ----------------------------------------------------------------

override BLUR_AXIS: u32 = 0u;

// Switch (renderer/src/switches.rs): false blurs only the combined AO term, which is all the
// lighting reads, and passes the wide and tight sets' terms through unblurred; only the
// `ssao-wide` and `ssao-tight` views show those.
override SSAO_SET_TERMS: bool = true;

fn blur_set_terms() -> bool {
    return SSAO_SET_TERMS && (frame.debug_view == VIEW_SSAO_WIDE || frame.debug_view == VIEW_SSAO_TIGHT);
}

// Each tap is one fetch of a packed texel (its depth, normal and AO terms); the output
// keeps the centre's depth and normal, so the next pass reads the same layout.
@fragment
fn ssao_blur_fs(in: FullscreenOut) -> @location(0) vec4<u32> {
    let pixel = vec2<i32>(in.position.xy);
    let size = vec2<i32>(ssao.ao_viewport.xy);
    let packed = textureLoad(ao_input, pixel, 0);
    let centre = unpack_ao_texel(packed);
    if (is_sky(centre.depth)) {
        return packed;
    }
    let axis = select(vec2<i32>(1, 0), vec2<i32>(0, 1), BLUR_AXIS == 1u);
    let sets = blur_set_terms();
    var sum = vec3<f32>(0.0);
    var weight_sum = 0.0;
    for (var i = -4; i <= 4; i++) {
        let p = clamp(pixel + axis * i, vec2<i32>(0), size - 1);
        var tap = unpack_ao_texel(textureLoad(ao_input, p, 0));
        // Without the sets, the centre's terms pass through (and with the switch off the
        // driver drops the unpacking of the tap's).
        if (!sets) {
            tap.terms = vec3<f32>(tap.terms.x, centre.terms.yz);
        }
        // reference/ssao.rs `bilateral_weight` with sigma 2.
        var w = exp(-f32(i * i) / 8.0);
        if (abs(tap.depth - centre.depth) > ssao.blur_depth_threshold * centre.depth
            || dot(tap.normal, centre.normal) < ssao.blur_normal_cos) {
            w = 0.0;
        }
        sum += tap.terms * w;
        weight_sum += w;
    }
    let blurred = sum / max(weight_sum, 1e-6);
    return with_ao_terms(packed, select(vec3<f32>(blurred.x, centre.terms.yz), blurred, sets));
}

// --- upsampling into the G-buffer --------------------------------------------------------

// `ssao_term` is in ssao_upsample.wgsl (the ambient + sun pass upsamples the same way).
// This pass writes it into the albedo target's alpha for the forward path and the `ssao`
// view; the deferred path's ambient + sun pass upsamples in place instead.
@fragment
fn ssao_upsample_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let depth = textureLoad(full_depth, pixel, 0).r;
    var ao = 1.0;
    if (!is_sky(depth)) {
        let normal = normalize(textureLoad(full_normal, pixel, 0).xyz);
        ao = ssao_term(ao_input, pixel, depth, normal);
    }
    // Only alpha is written (colour write mask), keeping the albedo.
    return vec4<f32>(0.0, 0.0, 0.0, ao);
}
