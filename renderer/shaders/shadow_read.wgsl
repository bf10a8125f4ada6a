// shadow_read.wgsl — the shadow tests of the lighting (group 3 in every pass that lights):
// the talk's translucent shadows. For the sun and for the one shadowed spot light there are
// three maps: the opaque shadow map (depth of opaque casters), the translucent shadow map
// (depth of the closest shadow-casting transparency) and its colour buffer (the product of
// the filter colours of the transparencies in front of the opaque casters, white where none).
// A lit point first takes the translucent test — where it fails (the point is behind the
// closest transparency) the light is modulated by the colour buffer — and then the opaque
// test (binary per comparison, PCF).

@group(3) @binding(0) var sun_shadow_map: texture_depth_2d;
@group(3) @binding(1) var shadow_sampler: sampler_comparison;
@group(3) @binding(2) var sun_translucent_depth: texture_depth_2d;
@group(3) @binding(3) var sun_translucent_color: texture_2d<f32>;
@group(3) @binding(4) var linear_sampler: sampler;
@group(3) @binding(5) var spot_shadow_map: texture_depth_2d;
@group(3) @binding(6) var spot_translucent_depth: texture_depth_2d;
@group(3) @binding(7) var spot_translucent_color: texture_2d<f32>;

// Switches (renderer/src/switches.rs): true leaves the test to the uniform at run time; a
// pipeline specialised with one false has that work compiled out (lavapipe pays for both
// sides of a uniform branch).
override SUN_SHADOWS: bool = true;
override SUN_PCF_KERNEL: bool = true;
override SPOT_PCF_KERNEL: bool = true;
override TRANSLUCENT_SHADOWS: bool = true;

struct ShadowLookup {
    uv: vec2<f32>,
    z: f32,
    // false outside the map (lit, unfiltered)
    inside: bool,
};

// Project a view-space point (pushed off the surface by `normal_offset_m`) into a light's
// shadow clip space; `bias` is subtracted from the depth, scaled up on grazing surfaces.
fn shadow_lookup(clip_from_view: mat4x4<f32>, view_position: vec3<f32>, view_normal: vec3<f32>,
                 to_light_view: vec3<f32>, normal_offset_m: f32, bias: f32) -> ShadowLookup {
    let offset_position = view_position + view_normal * normal_offset_m;
    let clip = clip_from_view * vec4<f32>(offset_position, 1.0);
    var out: ShadowLookup;
    let ndc = clip.xyz / clip.w;
    out.uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let n_dot_l = clamp(dot(view_normal, to_light_view), 0.05, 1.0);
    let slope = min(sqrt(1.0 - n_dot_l * n_dot_l) / n_dot_l, 4.0);
    out.z = ndc.z - bias * (1.0 + slope);
    out.inside = clip.w > 0.0 && all(out.uv >= vec2<f32>(0.0)) && all(out.uv <= vec2<f32>(1.0)) && ndc.z <= 1.0;
    return out;
}

// Fraction of comparison taps that pass (1 = lit): four bilinear comparison taps (each a
// hardware 2 x 2 PCF) at (+-r/2, +-r/2) texels, so the kernel spans [-r, r] texels with
// 16 depth comparisons for 4 fetches. `kernel` false (a switch) compiles the kernel out.
fn pcf(map: texture_depth_2d, uv: vec2<f32>, z: f32, radius_texels: f32, kernel: bool) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(map));
    if (!kernel || radius_texels < 0.01) {
        return textureSampleCompareLevel(map, shadow_sampler, uv, z);
    }
    let o = 0.5 * radius_texels * texel;
    return 0.25 * (textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(-o.x, -o.y), z)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(o.x, -o.y), z)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(-o.x, o.y), z)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(o.x, o.y), z));
}

// The translucent test: white where the point is in front of every shadow-casting
// transparency, the colour buffer's filter where it is behind the closest one (one bilinear
// comparison tap: filter edges are soft anyway).
fn translucent_filter(depth_map: texture_depth_2d, color_map: texture_2d<f32>, l: ShadowLookup) -> vec3<f32> {
    if (!TRANSLUCENT_SHADOWS || frame.shadows.translucent < 0.5) {
        return vec3<f32>(1.0);
    }
    let in_front = textureSampleCompareLevel(depth_map, shadow_sampler, l.uv, l.z);
    if (in_front >= 1.0) {
        return vec3<f32>(1.0);
    }
    let filter_rgb = textureSampleLevel(color_map, linear_sampler, l.uv, 0.0).rgb;
    return mix(filter_rgb, vec3<f32>(1.0), in_front);
}

fn sun_lookup(view_position: vec3<f32>, view_normal: vec3<f32>) -> ShadowLookup {
    return shadow_lookup(frame.shadows.sun_clip_from_view, view_position, view_normal, frame.sun_dir_view.xyz,
                         frame.shadows.sun_texel_m * 1.5, frame.shadows.sun_bias);
}

// Opaque sun visibility alone, 1 = lit (the `shadow` debug view).
fn sun_visibility(view_position: vec3<f32>, view_normal: vec3<f32>) -> f32 {
    if (!SUN_SHADOWS || frame.shadows.sun_on < 0.5) {
        return 1.0;
    }
    let l = sun_lookup(view_position, view_normal);
    if (!l.inside) {
        return 1.0;
    }
    return pcf(sun_shadow_map, l.uv, l.z, frame.shadows.sun_pcf_texels, SUN_PCF_KERNEL);
}

// The translucent filter alone (the `translucent-shadow` debug view).
fn sun_translucent(view_position: vec3<f32>, view_normal: vec3<f32>) -> vec3<f32> {
    if (!SUN_SHADOWS || frame.shadows.sun_on < 0.5) {
        return vec3<f32>(1.0);
    }
    let l = sun_lookup(view_position, view_normal);
    if (!l.inside) {
        return vec3<f32>(1.0);
    }
    return translucent_filter(sun_translucent_depth, sun_translucent_color, l);
}

// What reaches a point of the sun's light: translucent filter, then the opaque test.
fn sun_shadow(view_position: vec3<f32>, view_normal: vec3<f32>) -> vec3<f32> {
    if (!SUN_SHADOWS || frame.shadows.sun_on < 0.5) {
        return vec3<f32>(1.0);
    }
    let l = sun_lookup(view_position, view_normal);
    if (!l.inside) {
        return vec3<f32>(1.0);
    }
    let filter_rgb = translucent_filter(sun_translucent_depth, sun_translucent_color, l);
    return filter_rgb * pcf(sun_shadow_map, l.uv, l.z, frame.shadows.sun_pcf_texels, SUN_PCF_KERNEL);
}

// The shadowed spot light's translucent filter alone, white outside its shadow frustum.
fn spot_translucent(view_position: vec3<f32>, view_normal: vec3<f32>) -> vec3<f32> {
    if (frame.shadows.spot_on < 0.5) {
        return vec3<f32>(1.0);
    }
    let l = shadow_lookup(frame.shadows.spot_clip_from_view, view_position, view_normal, view_normal, 0.0, frame.shadows.spot_bias);
    if (!l.inside) {
        return vec3<f32>(1.0);
    }
    return translucent_filter(spot_translucent_depth, spot_translucent_color, l);
}

// The same for the shadowed spot light (perspective map); `to_light_view` is the unit
// vector from the point to the light.
fn spot_shadow(view_position: vec3<f32>, view_normal: vec3<f32>, to_light_view: vec3<f32>, distance: f32) -> vec3<f32> {
    // Normal offset grows with distance (perspective texels get larger).
    let texel_m = distance * frame.shadows.spot_texel_at_1m;
    let l = shadow_lookup(frame.shadows.spot_clip_from_view, view_position, view_normal, to_light_view, texel_m * 1.5, frame.shadows.spot_bias);
    if (!l.inside) {
        return vec3<f32>(1.0);
    }
    let filter_rgb = translucent_filter(spot_translucent_depth, spot_translucent_color, l);
    return filter_rgb * pcf(spot_shadow_map, l.uv, l.z, frame.shadows.spot_pcf_texels, SPOT_PCF_KERNEL);
}
