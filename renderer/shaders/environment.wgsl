// environment.wgsl — the environment prefilter (passes/environment.rs), compute only: the
// source cube from an equirectangular HDRI or the procedural sky, its mip chain, the
// diffuse irradiance as 9 spherical-harmonic coefficients, the GGX-prefiltered specular cube
// (importance-sampled, each sample read from the source mip its solid angle covers), and
// the split-sum BRDF table. Conventions are environment_shared.wgsl's; the CPU twins are in
// renderer/src/environment/ and renderer/src/reference/environment.rs.

// Group 0 as in every module, without the frame uniforms (binding 0), which no entry point
// here reads. One dispatch's parameters (passes/environment.rs `PrefilterUniform`).
struct Prefilter {
    // Side of the face written, texels.
    face_size: u32,
    // GGX samples per texel (the specular levels).
    sample_count: u32,
    // Perceptual roughness of the level written (alpha = roughness^2).
    roughness: f32,
    // Side of the source cube's top mip, texels.
    source_size: f32,
    // Unit vector towards the sun (world), for the sky; w: 1 when there is a sun.
    sun_direction: vec4<f32>,
};

@group(0) @binding(1) var<uniform> params: Prefilter;
@group(0) @binding(2) var cube_out: texture_storage_2d_array<rgba16float, write>;
// The equirectangular HDRI (RGBA32F, read with textureLoad, filtered by hand).
@group(0) @binding(3) var panorama: texture_2d<f32>;
// One mip of the source cube as six layers (the mip chain and the SH projection).
@group(0) @binding(4) var cube_in: texture_2d_array<f32>;
// The whole source cube, sampled (the specular prefilter).
@group(0) @binding(5) var source_cube: texture_cube<f32>;
@group(0) @binding(6) var source_sampler: sampler;
@group(0) @binding(7) var<storage, read_write> sh_out: array<vec4<f32>, 9>;
@group(0) @binding(8) var brdf_out: texture_storage_2d<rgba16float, write>;

// The panorama's radiance at a world direction, bilinear (wrapping around, clamped at the poles).
fn panorama_radiance(d: vec3<f32>) -> vec3<f32> {
    let size = vec2<f32>(textureDimensions(panorama));
    let texel = equirect_uv(d) * size - 0.5;
    let base = floor(texel);
    let f = texel - base;
    let w = i32(size.x);
    let h = i32(size.y);
    let x0 = (i32(base.x) % w + w) % w;
    let x1 = (x0 + 1) % w;
    let y0 = clamp(i32(base.y), 0, h - 1);
    let y1 = clamp(i32(base.y) + 1, 0, h - 1);
    let top = mix(textureLoad(panorama, vec2<i32>(x0, y0), 0).rgb, textureLoad(panorama, vec2<i32>(x1, y0), 0).rgb, f.x);
    let bottom = mix(textureLoad(panorama, vec2<i32>(x0, y1), 0).rgb, textureLoad(panorama, vec2<i32>(x1, y1), 0).rgb, f.x);
    return mix(top, bottom, f.y);
}

fn texel_direction(id: vec3<u32>) -> vec3<f32> {
    let uv = (vec2<f32>(id.xy) + 0.5) / f32(params.face_size);
    return cube_direction(id.z, uv);
}

// 1. The source cube's top mip from the equirectangular HDRI.
@compute @workgroup_size(8, 8, 1)
fn panorama_to_cube(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= params.face_size || id.y >= params.face_size) {
        return;
    }
    textureStore(cube_out, id.xy, id.z, vec4<f32>(panorama_radiance(texel_direction(id)), 1.0));
}

// 1'. ... or from the procedural sky.
@compute @workgroup_size(8, 8, 1)
fn sky_to_cube(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= params.face_size || id.y >= params.face_size) {
        return;
    }
    let sky = procedural_sky(texel_direction(id), params.sun_direction);
    textureStore(cube_out, id.xy, id.z, vec4<f32>(sky, 1.0));
}

// 2. One mip of the source cube: the mean of the 2x2 texels above it.
@compute @workgroup_size(8, 8, 1)
fn downsample(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= params.face_size || id.y >= params.face_size) {
        return;
    }
    let p = vec2<i32>(id.xy) * 2;
    let face = i32(id.z);
    let sum = textureLoad(cube_in, p, face, 0) + textureLoad(cube_in, p + vec2<i32>(1, 0), face, 0)
        + textureLoad(cube_in, p + vec2<i32>(0, 1), face, 0) + textureLoad(cube_in, p + vec2<i32>(1, 1), face, 0);
    textureStore(cube_out, id.xy, id.z, sum * 0.25);
}

// Van der Corput's radical inverse in base 2 and the Hammersley point i of n.
fn hammersley(i: u32, n: u32) -> vec2<f32> {
    return vec2<f32>(f32(i) / f32(n), f32(reverseBits(i)) * 2.3283064365386963e-10);
}

// A GGX half vector about +Z for the point xi (the distribution's own importance sampling).
fn ggx_half_vector(xi: vec2<f32>, alpha: f32) -> vec3<f32> {
    let phi = 2.0 * PI * xi.x;
    let cos_theta = sqrt((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y));
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    return vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// An orthonormal frame whose third axis is n.
fn tangent_frame(n: vec3<f32>) -> mat3x3<f32> {
    let up = select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0, 0.0, 0.0), abs(n.z) > 0.999);
    let t = normalize(cross(up, n));
    return mat3x3<f32>(t, cross(n, t), n);
}

// 3. One level of the specular cube: the source convolved with the GGX lobe of the level's
//    roughness around n = v = r (Karis 2013, "Real Shading in Unreal Engine 4"), each
//    sample read from the source mip whose texels cover the sample's solid angle
//    (Colbert & Krivanek, GPU Gems 3 ch. 20), so that few samples give no fireflies.
@compute @workgroup_size(8, 8, 1)
fn prefilter_specular(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= params.face_size || id.y >= params.face_size) {
        return;
    }
    let n = texel_direction(id);
    if (params.roughness <= 0.0) {
        // The mirror level: the source at this level's texel size.
        let lod = log2(params.source_size / f32(params.face_size));
        textureStore(cube_out, id.xy, id.z, vec4<f32>(textureSampleLevel(source_cube, source_sampler, n, lod).rgb, 1.0));
        return;
    }
    let alpha = params.roughness * params.roughness;
    let frame_n = tangent_frame(n);
    // Solid angle of one source texel at the top mip.
    let texel_solid_angle = 4.0 * PI / (6.0 * params.source_size * params.source_size);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var i = 0u; i < params.sample_count; i++) {
        let h = frame_n * ggx_half_vector(hammersley(i, params.sample_count), alpha);
        let l = 2.0 * dot(n, h) * h - n;
        let n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) {
            continue;
        }
        // pdf of l with n = v: D(h) (n.h) / (4 (v.h)) = D(h) / 4.
        let n_dot_h = clamp(dot(n, h), 0.0, 1.0);
        let d = alpha * alpha / (PI * pow(n_dot_h * n_dot_h * (alpha * alpha - 1.0) + 1.0, 2.0));
        let sample_solid_angle = 1.0 / (f32(params.sample_count) * d * 0.25 + 1e-6);
        let lod = max(0.5 * log2(sample_solid_angle / texel_solid_angle), 0.0);
        sum += textureSampleLevel(source_cube, source_sampler, l, lod).rgb * n_dot_l;
        weight += n_dot_l;
    }
    textureStore(cube_out, id.xy, id.z, vec4<f32>(sum / max(weight, 1e-6), 1.0));
}

// 4. The irradiance's 9 SH coefficients from one mip of the source cube (every texel weighted
//    by its solid angle, normalised so that the weights sum to 4 pi), convolved with the
//    clamped cosine (Ramamoorthi & Hanrahan 2001). One workgroup: each invocation sums a
//    stride of texels, then nine sum the invocations' partial sums.
const SH_INVOCATIONS: u32 = 64u;
var<workgroup> partial_sh: array<array<vec4<f32>, 9>, 64>;

@compute @workgroup_size(64, 1, 1)
fn project_sh(@builtin(local_invocation_index) index: u32) {
    let size = textureDimensions(cube_in).x;
    let texels = size * size * 6u;
    var sums: array<vec4<f32>, 9>;
    for (var k = 0u; k < 9u; k++) {
        sums[k] = vec4<f32>(0.0);
    }
    for (var t = index; t < texels; t += SH_INVOCATIONS) {
        let face = t / (size * size);
        let x = t % size;
        let y = (t / size) % size;
        let st = (vec2<f32>(f32(x), f32(y)) + 0.5) / f32(size) * 2.0 - 1.0;
        let solid_angle = 4.0 / (f32(size * size) * pow(1.0 + dot(st, st), 1.5));
        let radiance = textureLoad(cube_in, vec2<i32>(i32(x), i32(y)), i32(face), 0).rgb;
        var basis = sh_basis(cube_direction(face, (vec2<f32>(f32(x), f32(y)) + 0.5) / f32(size)));
        for (var k = 0u; k < 9u; k++) {
            sums[k] += vec4<f32>(radiance * basis[k] * solid_angle, solid_angle);
        }
    }
    for (var k = 0u; k < 9u; k++) {
        partial_sh[index][k] = sums[k];
    }
    workgroupBarrier();
    if (index < 9u) {
        var total = vec4<f32>(0.0);
        for (var i = 0u; i < SH_INVOCATIONS; i++) {
            total += partial_sh[i][index];
        }
        // The clamped cosine's band factors: pi, 2 pi / 3, pi / 4.
        let band = select(select(PI / 4.0, 2.0 * PI / 3.0, index < 4u), PI, index == 0u);
        sh_out[index] = vec4<f32>(total.rgb * (4.0 * PI / total.w) * band, 0.0);
    }
}

// 5. The split-sum BRDF table (Karis 2013): x = n.v, y = perceptual roughness; r = the scale
//    and g = the bias of F0 in the specular's directional albedo, Smith-GGX visibility with
//    k = alpha / 2. Computed once per renderer.
@compute @workgroup_size(8, 8, 1)
fn integrate_brdf(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(brdf_out);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let n_dot_v = (f32(id.x) + 0.5) / f32(size.x);
    let roughness = (f32(id.y) + 0.5) / f32(size.y);
    let alpha = roughness * roughness;
    let v = vec3<f32>(sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
    let k = alpha * 0.5;
    var ab = vec2<f32>(0.0);
    let count = 512u;
    for (var i = 0u; i < count; i++) {
        let h = ggx_half_vector(hammersley(i, count), alpha);
        let l = 2.0 * dot(v, h) * h - v;
        let n_dot_l = l.z;
        if (n_dot_l <= 0.0) {
            continue;
        }
        let n_dot_h = max(h.z, 0.0);
        let v_dot_h = max(dot(v, h), 0.0);
        let g = (n_dot_v / (n_dot_v * (1.0 - k) + k)) * (n_dot_l / (n_dot_l * (1.0 - k) + k));
        let g_vis = g * v_dot_h / max(n_dot_h * n_dot_v, 1e-6);
        let fc = pow(1.0 - v_dot_h, 5.0);
        ab += vec2<f32>((1.0 - fc) * g_vis, fc * g_vis);
    }
    textureStore(brdf_out, id.xy, vec4<f32>(ab / f32(count), 0.0, 1.0));
}
