// common.wgsl — shared by every pass: the frame uniforms, position reconstruction from the
// G-buffer's linear depth, and the fullscreen triangle. Each pass's WGSL file is appended to
// this one at build time (see renderer/src/shader.rs).

// The shadow maps' projections and filtering (uniforms.rs `ShadowUniform`).
struct Shadows {
    // Light clip space from world space: the sun's orthographic map, the spot's perspective one.
    // Shadow clip space from view space (the light's clip-from-world times world-from-view).
    sun_clip_from_view: mat4x4<f32>,
    spot_clip_from_view: mat4x4<f32>,
    // Sun: depth bias (shadow clip units), PCF radius (texels), map size (texels), 1 = shadows on.
    sun_bias: f32,
    sun_pcf_texels: f32,
    sun_map_texels: f32,
    sun_on: f32,
    // Shadowed spot: depth bias (NDC), PCF radius (texels), texel size at 1 m (m), 1 = it exists.
    spot_bias: f32,
    spot_pcf_texels: f32,
    spot_texel_at_1m: f32,
    spot_on: f32,
    // The sun map's texel size in metres; 1 = transparencies filter the light (translucent shadows).
    sun_texel_m: f32,
    translucent: f32,
    _pad0: f32,
    _pad1: f32,
};

// How the SSAO term is applied (uniforms.rs `AoUniform`; SSAO's own passes read `Ssao`).
struct Ao {
    // 1 = AO also darkens the sun and the local lights (not only the ambient light).
    on_lights: f32,
    // 1 = no blur passes: the AO-size result is the raw target.
    unblurred: f32,
    enabled: f32,
    _pad: f32,
};

// Exposure, tone curve and grade (uniforms.rs `ToneUniform`, tonemap_curves.wgsl).
struct Tone {
    // Rows of the white balance matrix (applied to linear Rec.709 RGB).
    white_balance_row0: vec4<f32>,
    white_balance_row1: vec4<f32>,
    white_balance_row2: vec4<f32>,
    lift: vec4<f32>,
    inv_gamma: vec4<f32>,
    gain: vec4<f32>,
    // 2^EV.
    exposure_scale: f32,
    white_point: f32,
    saturation: f32,
    contrast: f32,
    // The tone curve: OP_* in tonemap_curves.wgsl.
    curve: u32,
    // The creative LUT (tonemap_curves.wgsl `creative_lut`): how much of it, 0 = off; its
    // points per axis; its DOMAIN_MIN and 1 / (DOMAIN_MAX - DOMAIN_MIN).
    lut_mix: f32,
    lut_size: f32,
    _pad0: f32,
    lut_domain_min: vec4<f32>,
    lut_domain_scale: vec4<f32>,
};

// Image-based lighting (uniforms.rs `EnvironmentUniform`, environment_read.wgsl).
struct Environment {
    // The environment maps' frame from view space: the camera's rotation to world space,
    // then the HDRI's rotation about +Y (environment.rotation_deg) undone.
    maps_from_view: mat3x3<f32>,
    // 1 = the environment lights the frame; 0 = the flat ambient (`ambient`).
    on: f32,
    // 2^environment.intensity_ev.
    intensity: f32,
    // environment_read.wgsl BACKGROUND_*: sharp, blurred or the flat colour.
    background: u32,
    // The blurred background's perceptual roughness.
    background_roughness: f32,
    // The source cube's mip whose texels are about one screen pixel wide (the sharp background).
    background_source_lod: f32,
    // The specular cube's last level, whose roughness is 1.
    specular_max_lod: f32,
    _pad0: f32,
    _pad1: f32,
};

// The per-frame uniform block (uniforms.rs `FrameUniforms`): the view, then the lighting
// and each effect's block, every member named.
struct Frame {
    view_from_world: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    view_from_clip: mat4x4<f32>,
    clip_from_world: mat4x4<f32>,
    // xy: size in pixels, zw: 1 / size.
    viewport: vec4<f32>,
    // x: 1 / clip_from_view[0][0], y: 1 / clip_from_view[1][1], z: near (m), w: far (m).
    projection: vec4<f32>,
    // xyz: unit vector towards the sun in view space; w: 1 when there is a sun.
    sun_dir_view: vec4<f32>,
    // rgb: sun colour x illuminance (lux) x intensity multiplier.
    sun_color: vec4<f32>,
    // rgb: ambient colour x intensity; a: the intensity alone.
    ambient: vec4<f32>,
    // Multiplier on every local light; ambient specular strength (0 = off).
    local_light_intensity: f32,
    ambient_specular: f32,
    // 1 = the lighting-only debug view (white albedo); 1 = depth of field on (its targets
    // hold this frame's CoC and image).
    lighting_only: f32,
    dof_enabled: f32,
    // The debug view's VIEW_* id; the heatmap's light budget; 1 while the heatmap shows one
    // focused light's reach (the light count target's green channel).
    debug_view: u32,
    heatmap_budget_lights: f32,
    heatmap_focus: f32,
    // 1 = some opaque material writes emission or baked occlusion into the G-buffer's
    // emissive target; 0 = the G-buffer leaves it at its clear value (no emission, no
    // occlusion) and the readers need not fetch it (gbuffer_read.wgsl `EMISSIVE_TARGET`).
    emissive_target: f32,
    shadows: Shadows,
    ao: Ao,
    tone: Tone,
    environment: Environment,
};

@group(0) @binding(0) var<uniform> frame: Frame;

// The talk's "Position Reconstruction": the pixel's coordinates normalised to [-1..1],
// multiplied by the sampled linear depth, through the inverse projection. View space looks
// along -Z, so a surface at depth d has z = -d.
fn view_position_from_depth(uv: vec2<f32>, depth: f32) -> vec3<f32> {
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    return vec3<f32>(ndc * frame.projection.xy * depth, -depth);
}

// The inverse: the screen uv (0..1, y down) a view-space point in front of the camera
// projects to, through the same symmetric perspective (two divisions instead of a matrix).
fn uv_from_view_position(q: vec3<f32>) -> vec2<f32> {
    let ndc = q.xy / (-q.z * frame.projection.xy);
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
}

// The same position through the full inverse projection of the hardware depth buffer;
// only the position-error debug view uses it, to check the fast path above.
fn view_position_from_hardware_depth(uv: vec2<f32>, z_ndc: f32) -> vec3<f32> {
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    let p = frame.view_from_clip * vec4<f32>(ndc, z_ndc, 1.0);
    return p.xyz / p.w;
}

// Depth written for pixels no geometry covers (sky).
fn is_sky(depth: f32) -> bool {
    return depth >= frame.projection.w;
}

// The sky's radiance at screen position `uv`: a horizon-to-zenith gradient scaled by the
// ambient intensity (drawn where no geometry is).
fn sky_radiance(uv: vec2<f32>) -> vec3<f32> {
    let dir = normalize(view_position_from_depth(uv, 1.0));
    let up = (frame.world_from_view * vec4<f32>(dir, 0.0)).y;
    let horizon = vec3<f32>(0.55, 0.62, 0.72);
    let zenith = vec3<f32>(0.18, 0.30, 0.55);
    return mix(horizon, zenith, clamp(up, 0.0, 1.0)) * frame.ambient.a * 2.5;
}

struct FullscreenOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

// One triangle covering the screen; uv (0,0) is the top-left pixel corner.
@vertex
fn fullscreen_vs(@builtin(vertex_index) index: u32) -> FullscreenOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: FullscreenOut;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

const PI: f32 = 3.14159265358979;

// Blinn-Phong with the normalisation (n + 8) / (8 pi); gloss 0..1 maps to exponent 2..2048.
fn specular_exponent(gloss: f32) -> f32 {
    return exp2(1.0 + gloss * 10.0);
}

fn shade(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, illuminance: vec3<f32>, albedo: vec3<f32>,
         spec_color: vec3<f32>, gloss: f32) -> vec3<f32> {
    let n_dot_l = max(dot(n, l), 0.0);
    if (n_dot_l <= 0.0) {
        return vec3<f32>(0.0);
    }
    let h = normalize(l + v);
    let exponent = specular_exponent(gloss);
    let spec = spec_color * ((exponent + 8.0) / (8.0 * PI)) * pow(max(dot(n, h), 0.0), exponent);
    return (albedo / PI + spec) * illuminance * n_dot_l;
}

// KHR_lights_punctual's recommended range window times inverse-square falloff.
fn distance_attenuation(distance: f32, range: f32) -> f32 {
    let ratio = distance / range;
    let window = clamp(1.0 - ratio * ratio * ratio * ratio, 0.0, 1.0);
    return window * window / max(distance * distance, 1e-4);
}

// lookdev's addition to the talk, which has no ambient specular: the reflection of the
// ambient light, so a metal lit by ambient light alone is visibly metal, not black. The
// environment is the ambient colour (a radiance) as a sky-over-ground hemisphere, brighter
// above the horizon than below, flattened towards its mean for rough surfaces; the BRDF's
// integral over it is Karis' analytic fit of the split-sum environment BRDF ("Physically
// Based Shading on Mobile", 2014), which includes Fresnel. Strength: the look's
// lighting.ambient_specular (frame.ambient_specular). The caller multiplies in the occlusion terms.
// Switch (renderer/src/switches.rs): false compiles the ambient reflection out.
override AMBIENT_SPECULAR: bool = true;

fn ambient_specular(n: vec3<f32>, v: vec3<f32>, spec_color: vec3<f32>, gloss: f32) -> vec3<f32> {
    if (!AMBIENT_SPECULAR || frame.ambient_specular <= 0.0) {
        return vec3<f32>(0.0);
    }
    let n_dot_v = clamp(dot(n, v), 1e-4, 1.0);
    let roughness = clamp(1.0 - gloss, 0.0, 1.0);
    let r = roughness * vec4<f32>(-1.0, -0.0275, -0.572, 0.022) + vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let a004 = min(r.x * r.x, exp2(-9.28 * n_dot_v)) * r.x + r.y;
    let ab = vec2<f32>(-1.04, 1.04) * a004 + r.zw;
    let brdf = spec_color * ab.x + ab.y;
    let reflected_world = (frame.world_from_view * vec4<f32>(reflect(-v, n), 0.0)).xyz;
    let hemisphere = mix(0.5, 1.5, smoothstep(-0.2, 0.4, reflected_world.y));
    let env = frame.ambient.rgb * mix(hemisphere, 1.0, roughness * roughness);
    return env * brdf * frame.ambient_specular;
}

// The IEC 61966-2-1 sRGB transfer function and its inverse, per channel (the CPU
// reference's srgb_encode / srgb_decode): the creative LUT and the debug views' colours.
fn linear_to_srgb(x: vec3<f32>) -> vec3<f32> {
    return select(1.055 * pow(max(x, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055, x * 12.92, x <= vec3<f32>(0.0031308));
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045));
}
