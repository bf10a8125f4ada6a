// environment_read.wgsl — image-based lighting from the prefiltered environment
// (passes/environment.rs), in group 3 beside the shadow maps: the ambient light of every
// pass that lights (the deferred ambient + sun pass, the forward path, the transparencies)
// and the background where no geometry is. With the look's environment off (`frame.
// environment.on` 0) the callers keep the talk's flat ambient, exactly as before.

@group(3) @binding(9) var env_specular: texture_cube<f32>;
@group(3) @binding(10) var env_source: texture_cube<f32>;
@group(3) @binding(11) var env_brdf: texture_2d<f32>;
@group(3) @binding(12) var env_sampler: sampler;

// The irradiance's SH9 coefficients (band factors folded in), rgb, written by the prefilter.
struct EnvironmentSh {
    coefficients: array<vec4<f32>, 9>,
};
@group(3) @binding(13) var<uniform> env_sh: EnvironmentSh;

// Switch (renderer/src/switches.rs): 2 (the general pipeline) leaves it to the uniform;
// a specialised pipeline has 0 (the flat ambient alone: the environment compiled out) or 1
// (the environment alone: the flat ambient compiled out; lavapipe runs both sides of a
// branch, a uniform one too).
override ENVIRONMENT: u32 = 2u;

// Side of the split-sum BRDF table (passes/environment.rs `BRDF_SIZE`).
const BRDF_TABLE_SIZE: f32 = 64.0;
const BACKGROUND_SHARP: u32 = 0u;
const BACKGROUND_BLURRED: u32 = 1u;

fn environment_on() -> bool {
    return ENVIRONMENT == 1u || (ENVIRONMENT == 2u && frame.environment.on > 0.5);
}

// A view-space direction in the environment maps' own frame: to world space, then turned
// back by the look's rotation about +Y (one matrix, made on the CPU).
fn environment_direction(view_dir: vec3<f32>) -> vec3<f32> {
    return frame.environment.maps_from_view * view_dir;
}

// The irradiance over pi at normal d (maps' frame): a white Lambertian's reflected radiance.
// The basis of environment_shared.wgsl `sh_basis`, written out term by term: no array
// indexed per pixel (lavapipe keeps such an array in memory).
fn environment_diffuse(d: vec3<f32>) -> vec3<f32> {
    let c = env_sh.coefficients;
    var e = c[0].rgb * 0.282095;
    e += (c[1].rgb * d.y + c[2].rgb * d.z + c[3].rgb * d.x) * 0.488603;
    e += (c[4].rgb * (d.x * d.y) + c[5].rgb * (d.y * d.z) + c[7].rgb * (d.x * d.z)) * 1.092548;
    e += c[6].rgb * (0.315392 * (3.0 * d.z * d.z - 1.0)) + c[8].rgb * (0.546274 * (d.x * d.x - d.y * d.y));
    return max(e, vec3<f32>(0.0)) / PI;
}

// The environment's light on a surface (view-space normal n and view vector v): the diffuse
// irradiance times the albedo and `ao` (SSAO and baked occlusion), plus, scaled by the look's
// ambient specular, the split-sum specular: the GGX-prefiltered radiance at the reflection,
// times the BRDF table's F0 scale and bias, with the multiple-scattering compensation of
// Fdez-Agüera ("A Multiple-Scattering Microfacet Model for Real-Time Image-based
// Lighting", 2019), darkened by Lagarde's specular occlusion from `ao` ("Moving Frostbite to
// PBR", 2014). Times 2^intensity_ev.
fn environment_ambient(n: vec3<f32>, v: vec3<f32>, albedo: vec3<f32>, spec_color: vec3<f32>, gloss: f32,
                       ao: f32) -> vec3<f32> {
    let irradiance = environment_diffuse(environment_direction(n));
    var color = albedo * irradiance * ao;
    if (AMBIENT_SPECULAR && frame.ambient_specular > 0.0) {
        let roughness = clamp(1.0 - gloss, 0.0, 1.0);
        let n_dot_v = clamp(dot(n, v), 1e-4, 1.0);
        let r = environment_direction(reflect(-v, n));
        let lod = roughness * frame.environment.specular_max_lod;
        let prefiltered = textureSampleLevel(env_specular, env_sampler, r, lod).rgb;
        // The table's nearest texel (64², smooth): one fetch, where filtering takes four.
        let texel = min(vec2<i32>(vec2<f32>(n_dot_v, roughness) * BRDF_TABLE_SIZE), vec2<i32>(i32(BRDF_TABLE_SIZE) - 1));
        let ab = textureLoad(env_brdf, texel, 0).rg;
        let single = spec_color * ab.x + ab.y;
        let e_ms = 1.0 - (ab.x + ab.y);
        let f_avg = spec_color + (1.0 - spec_color) / 21.0;
        let f_ms = single * f_avg / max(1.0 - e_ms * f_avg, vec3<f32>(1e-4));
        let occlusion = clamp(pow(n_dot_v + ao, exp2(-16.0 * roughness - 1.0)) - 1.0 + ao, 0.0, 1.0);
        color += (prefiltered * single + irradiance * f_ms * e_ms) * (occlusion * frame.ambient_specular);
    }
    return color * frame.environment.intensity;
}

// What is seen where no geometry is, at screen position uv: with the environment on, the
// environment (sharp from the source cube at the pixel's footprint, or blurred from the
// specular cube at the look's roughness) or the look's flat ambient colour; else the flat
// ambient's sky gradient (common.wgsl `sky_radiance`).
fn background_radiance(uv: vec2<f32>) -> vec3<f32> {
    if (!environment_on()) {
        return sky_radiance(uv);
    }
    let e = frame.environment;
    if (e.background != BACKGROUND_SHARP && e.background != BACKGROUND_BLURRED) {
        return frame.ambient.rgb;
    }
    let d = environment_direction(normalize(view_position_from_depth(uv, 1.0)));
    if (e.background == BACKGROUND_BLURRED) {
        let lod = e.background_roughness * e.specular_max_lod;
        return textureSampleLevel(env_specular, env_sampler, d, lod).rgb * e.intensity;
    }
    return textureSampleLevel(env_source, env_sampler, d, e.background_source_lod).rgb * e.intensity;
}
