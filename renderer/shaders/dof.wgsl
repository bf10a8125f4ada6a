// dof.wgsl — the talk's depth of field, on the HDR image before tone mapping, in five entry
// points (renderer/src/passes/dof.rs runs them in this order). The circle of confusion of a
// full-size pixel is `signed_coc` of its linear depth (dof_shared.wgsl; negative in the near
// field), computed where it is needed rather than stored in a full-size map:
//   dof_downsample_half_fs   half size (MRT): HDR colour premultiplied by each pixel's CoC
//                            weight, (sum w*rgb, sum w) / 4 over each 2x2 block, plus the
//                            block's largest |CoC| and mean depth
//   dof_downsample_quarter_fs quarter size (MRT): the same for 2x2 half-size texels: the
//                            colour, the 4x4 CoC maximum (so blurry pixels spread) and the
//                            4x4 mean depth
//   dof_blur_half_fs         one Gaussian axis at half size: level 1
//   dof_blur_quarter_fs      one Gaussian axis at quarter size (MRT): levels 2 and 3, and
//                            the blurred CoC map + blurred depth map
//   dof_composite_fs         full size: depth-ordering test, then the two levels the
//                            effective CoC falls between, blended
// Weighting each tap by its pixel's CoC (w = max(|CoC|, DOF_MIN_WEIGHT)) and dividing by the
// summed weights at the end is the talk's "avoid sharp halos": sharp pixels do not smear
// into blurry ones. Carrying w in alpha (premultiplied) makes the separable passes and the
// bilinear upsample exactly that renormalised, CoC-weighted Gaussian. The CPU reference is
// renderer/src/reference/dof.rs.

@group(1) @binding(0) var gbuf_depth: texture_2d<f32>;
@group(1) @binding(1) var hdr_texture: texture_2d<f32>;
// Pass-dependent inputs (see passes/dof.rs `bind_groups`).
@group(1) @binding(3) var input_a: texture_2d<f32>;
@group(1) @binding(4) var input_b: texture_2d<f32>;
@group(1) @binding(5) var input_c: texture_2d<f32>;
@group(1) @binding(6) var input_d: texture_2d<f32>;
@group(1) @binding(7) var<uniform> dof: Dof;
// The composite's blur levels 1 (half size), 2 and 3 (quarter size), read with hardware
// bilinear filtering (LEVEL_FORMAT is filterable; the CoC/depth map is not, see dof_bilinear).
@group(1) @binding(8) var level1_texture: texture_2d<f32>;
@group(1) @binding(9) var level2_texture: texture_2d<f32>;
@group(1) @binding(10) var level3_texture: texture_2d<f32>;
@group(1) @binding(11) var level_sampler: sampler;

// Tap weight of a sharp pixel: small, so that an all-sharp footprint still renormalises to
// a plain Gaussian instead of dividing by zero (no black seams), yet sharp pixels barely
// reach into blurry ones.
const DOF_MIN_WEIGHT: f32 = 0.001;
// Gaussian taps per side, at most.
const DOF_MAX_TAPS: i32 = 64;

// --- downsampling -------------------------------------------------------------------------

struct HalfOut {
    // Premultiplied colour (input of level 1 and of the quarter size).
    @location(0) color: vec4<f32>,
    // x: the 2x2 block's largest |CoC|, y: its mean depth (m).
    @location(1) coc_depth: vec4<f32>,
};

@fragment
fn dof_downsample_half_fs(in: FullscreenOut) -> HalfOut {
    let base = vec2<i32>(in.position.xy) * 2;
    let size = vec2<i32>(textureDimensions(hdr_texture));
    var color = vec4<f32>(0.0);
    var max_coc = 0.0;
    var depth_sum = 0.0;
    for (var j = 0; j < 2; j++) {
        for (var i = 0; i < 2; i++) {
            let p = min(base + vec2<i32>(i, j), size - 1);
            let depth = textureLoad(gbuf_depth, p, 0).r;
            let coc = abs(signed_coc(depth));
            let w = max(coc, DOF_MIN_WEIGHT);
            color += vec4<f32>(textureLoad(hdr_texture, p, 0).rgb * w, w);
            max_coc = max(max_coc, coc);
            depth_sum += depth;
        }
    }
    var out: HalfOut;
    out.color = color * 0.25;
    out.coc_depth = vec4<f32>(max_coc, depth_sum * 0.25, 0.0, 1.0);
    return out;
}

struct QuarterOut {
    // Premultiplied colour (input of levels 2 and 3).
    @location(0) color: vec4<f32>,
    // x: the 4x4 block's largest |CoC|, y: its mean depth (m).
    @location(1) coc_depth: vec4<f32>,
};

// The max of the 2x2 half-size maxima is the 4x4 maximum and the mean of their means the
// 4x4 mean: the same values as reading the sixteen full-size pixels.
@fragment
fn dof_downsample_quarter_fs(in: FullscreenOut) -> QuarterOut {
    let q = vec2<i32>(in.position.xy);
    // input_a: the half-size premultiplied colour; input_b: the half-size CoC max / depth.
    let half_size = vec2<i32>(textureDimensions(input_a));
    var color = vec4<f32>(0.0);
    var max_coc = 0.0;
    var depth_sum = 0.0;
    for (var j = 0; j < 2; j++) {
        for (var i = 0; i < 2; i++) {
            let p = min(q * 2 + vec2<i32>(i, j), half_size - 1);
            color += textureLoad(input_a, p, 0);
            let coc_depth = textureLoad(input_b, p, 0);
            max_coc = max(max_coc, coc_depth.x);
            depth_sum += coc_depth.y;
        }
    }
    var out: QuarterOut;
    out.color = color * 0.25;
    out.coc_depth = vec4<f32>(max_coc, depth_sum * 0.25, 0.0, 1.0);
    return out;
}

// --- separable Gaussian blurs -------------------------------------------------------------

override BLUR_AXIS: u32 = 0u;

// The weights exp(i^2 k) of one Gaussian, k = -1 / (2 sigma^2), built incrementally from the
// centre out (GPU Gems 3, ch. 40): w(i) = w(i - 1) * q(i - 1), q(i) = q(i - 1) * exp(2k),
// q(0) = exp(k); two exps per pixel instead of one per tap (a software rasteriser evaluates
// each exp as a polynomial). Weights only shrink, so a tiny sigma underflows to 0, never to
// NaN. `r` taps per side (reference/dof.rs `gaussian_taps`): 0 when sigma is (almost) zero.
struct GaussianWeights {
    r: i32,
    w: f32,
    q: f32,
    q_step: f32,
};

fn gaussian_weights(sigma: f32) -> GaussianWeights {
    if (sigma < 0.05) {
        return GaussianWeights(0, 1.0, 0.0, 0.0);
    }
    let k = -0.5 / (sigma * sigma);
    return GaussianWeights(min(i32(ceil(3.0 * sigma)), DOF_MAX_TAPS), 1.0, exp(k), exp(2.0 * k));
}

// The weight of the next tap out.
fn next_weight(g: ptr<function, GaussianWeights>) -> f32 {
    (*g).w *= (*g).q;
    (*g).q *= (*g).q_step;
    return (*g).w;
}

fn blur_axis() -> vec2<i32> {
    return select(vec2<i32>(1, 0), vec2<i32>(0, 1), BLUR_AXIS == 1u);
}

// The texels `i` taps before and after `pixel` along BLUR_AXIS, summed; edges clamp.
fn tap_pair(t: texture_2d<f32>, pixel: vec2<i32>, i: i32) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(t));
    let step = blur_axis() * i;
    return textureLoad(t, clamp(pixel + step, vec2<i32>(0), size - 1), 0)
        + textureLoad(t, clamp(pixel - step, vec2<i32>(0), size - 1), 0);
}

// Normalised Gaussian along BLUR_AXIS (reference/dof.rs `gaussian_taps`).
fn gaussian(t: texture_2d<f32>, pixel: vec2<i32>, sigma: f32) -> vec4<f32> {
    var g = gaussian_weights(sigma);
    var sum = textureLoad(t, pixel, 0);
    var weight_sum = 1.0;
    for (var i = 1; i <= g.r; i++) {
        let w = next_weight(&g);
        sum += tap_pair(t, pixel, i) * w;
        weight_sum += 2.0 * w;
    }
    return sum / weight_sum;
}

@fragment
fn dof_blur_half_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return gaussian(input_a, vec2<i32>(in.position.xy), dof.level1_sigma_texels);
}

struct QuarterBlurOut {
    @location(0) level2: vec4<f32>,
    @location(1) level3: vec4<f32>,
    @location(2) coc_depth: vec4<f32>,
};

// Levels 2 and 3 and the CoC / depth map along one axis. The CoC / depth map is blurred with
// level 3's width, so it takes level 3's weights (computed once); and along
// x both levels blur the same quarter-size colour (dof.rs binds it as input_a and input_c),
// so one fetch per tap serves both. The sums are the same as three separate `gaussian`s.
@fragment
fn dof_blur_quarter_fs(in: FullscreenOut) -> QuarterBlurOut {
    let pixel = vec2<i32>(in.position.xy);
    let same_colour = BLUR_AXIS == 0u;
    var out: QuarterBlurOut;
    var g3 = gaussian_weights(dof.level3_sigma_texels);
    var level3 = textureLoad(input_c, pixel, 0);
    var coc_depth = textureLoad(input_b, pixel, 0);
    var weight_sum3 = 1.0;
    if (same_colour) {
        var g2 = gaussian_weights(dof.level2_sigma_texels);
        var level2 = level3;
        var weight_sum2 = 1.0;
        for (var i = 1; i <= max(g2.r, g3.r); i++) {
            let colour = tap_pair(input_c, pixel, i);
            if (i <= g2.r) {
                let w = next_weight(&g2);
                level2 += colour * w;
                weight_sum2 += 2.0 * w;
            }
            if (i <= g3.r) {
                let w = next_weight(&g3);
                level3 += colour * w;
                coc_depth += tap_pair(input_b, pixel, i) * w;
                weight_sum3 += 2.0 * w;
            }
        }
        out.level2 = level2 / weight_sum2;
    } else {
        out.level2 = gaussian(input_a, pixel, dof.level2_sigma_texels);
        for (var i = 1; i <= g3.r; i++) {
            let w = next_weight(&g3);
            level3 += tap_pair(input_c, pixel, i) * w;
            coc_depth += tap_pair(input_b, pixel, i) * w;
            weight_sum3 += 2.0 * w;
        }
    }
    out.level3 = level3 / weight_sum3;
    out.coc_depth = coc_depth / weight_sum3;
    return out;
}

// --- composite ----------------------------------------------------------------------------

// Level k (1..3) at a full-size pixel: bilinear over the premultiplied texels, then divided
// by the summed CoC weights (the renormalisation).
// The same bilinear weights as dof_bilinear: a reduced texel centre i sits at full-size
// position (i + 0.5) * ratio, so the full-size pixel centre maps to (pixel + 0.5) / ratio
// reduced texels; the sampler clamps at the edges as dof_bilinear does.
fn dof_filtered(t: texture_2d<f32>, pixel: vec2<i32>, ratio: f32) -> vec4<f32> {
    let uv = (vec2<f32>(pixel) + 0.5) / (ratio * vec2<f32>(textureDimensions(t)));
    return textureSampleLevel(t, level_sampler, uv, 0.0);
}

// Level `t` (1: half size, 2 and 3: quarter size) at a full-size pixel, renormalised.
fn dof_level(t: texture_2d<f32>, pixel: vec2<i32>, ratio: f32) -> vec3<f32> {
    let v = dof_filtered(t, pixel, ratio);
    return v.rgb / max(v.a, 1e-12);
}

// The composite alone (the DoF debug views and raw reads), rounded to half precision by
// `round_to_half` as the fused pass below rounds it, so that the final view can tone-map
// the kept composite after a DoF debug view and give the fused pass's pixels whatever
// rounding the driver's half-float conversion uses (lavapipe's rounds towards zero).
@fragment
fn dof_composite_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return round_to_half(dof_composite(in));
}

// x rounded to the nearest half float, ties to even, subnormals kept: a value a half-float
// target stores exactly, whatever rounding the driver's own conversion uses (Vulkan allows
// to nearest or towards zero; lavapipe's is towards zero). Cheaper than quantizeToF16 on
// lavapipe (the fused composite 0.92x), which may also flush subnormals. Normal halves: the
// float's 13 low mantissa bits rounded away, ties to even; below 2^-14 halves are the
// multiples of 2^-24, and round() rounds half to even. Values above the largest finite half
// float, 65504, are held to it first (the composite is never negative).
fn round_to_half(value: vec4<f32>) -> vec4<f32> {
    let x = min(value, vec4<f32>(65504.0));
    let bits = bitcast<vec4<u32>>(x);
    let normal = bitcast<vec4<f32>>((bits + vec4<u32>(0xfffu) + ((bits >> vec4<u32>(13u)) & vec4<u32>(1u))) & vec4<u32>(0xffffe000u));
    let subnormal = round(x * 16777216.0) * (1.0 / 16777216.0);
    return select(normal, subnormal, abs(x) < vec4<f32>(6.103515625e-5));
}

struct TonemappedComposite {
    @location(0) output: vec4<f32>,
    @location(1) composite: vec4<f32>,
};

// The composite tone-mapped straight into the sRGB output (the final and lighting views),
// saving the separate tone-mapping pass; the composite itself is kept too (half floats),
// so an exposure or grading edit tone-maps it again without re-running this pass. The
// value tone-mapped here is the one the half-float target stores, so both give the same
// pixels: `round_to_half` gives a half float, which the target stores exactly.
@fragment
fn dof_composite_tonemapped_fs(in: FullscreenOut) -> TonemappedComposite {
    let composite = round_to_half(dof_composite(in));
    return TonemappedComposite(vec4<f32>(tonemap_color(composite.rgb), 1.0), composite);
}

fn dof_composite(in: FullscreenOut) -> vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let sharp = textureLoad(hdr_texture, pixel, 0);
    let depth = textureLoad(gbuf_depth, pixel, 0).r;
    let own = abs(signed_coc(depth));
    let blurred = dof_bilinear(input_d, pixel, 4.0);
    let coc = dof_effective_coc(own, depth, blurred.x, blurred.y).x;
    // reference/dof.rs `blend_weights`: level 0 is the sharp source, and the pixel blends the
    // two levels its CoC falls between. Each level is read once and the pair chosen by
    // `select`: lavapipe runs both sides of a branch, so reading them per branch fetched
    // six times instead of three.
    let p = saturate(coc) * 3.0;
    let i = min(u32(floor(p)), 2u);
    let t = p - f32(i);
    let level1 = dof_level(level1_texture, pixel, 2.0);
    let level2 = dof_level(level2_texture, pixel, 4.0);
    let level3 = dof_level(level3_texture, pixel, 4.0);
    let lo = select(select(level2, level1, i == 1u), sharp.rgb, i == 0u);
    let hi = select(select(level3, level2, i == 1u), level1, i == 0u);
    return select(vec4<f32>(mix(lo, hi, t), sharp.a), sharp, p <= 0.0);
}
