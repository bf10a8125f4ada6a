// environment_shared.wgsl — the environment's conventions, shared by the prefilter
// (environment.wgsl) and the passes that light with it (environment_read.wgsl); the CPU
// twins are in renderer/src/environment/mod.rs and renderer/src/reference/environment.rs.

// The world direction through texel coordinates `uv` (0..1, v down) of cube face `face`, in
// the order +X, -X, +Y, -Y, +Z, -Z and with the orientation the hardware samples cubes by.
fn cube_direction(face: u32, uv: vec2<f32>) -> vec3<f32> {
    let s = uv.x * 2.0 - 1.0;
    let t = uv.y * 2.0 - 1.0;
    var d: vec3<f32>;
    switch face {
        case 0u: { d = vec3<f32>(1.0, -t, -s); }
        case 1u: { d = vec3<f32>(-1.0, -t, s); }
        case 2u: { d = vec3<f32>(s, 1.0, t); }
        case 3u: { d = vec3<f32>(s, -1.0, -t); }
        case 4u: { d = vec3<f32>(s, -t, 1.0); }
        default: { d = vec3<f32>(-s, -t, -1.0); }
    }
    return normalize(d);
}

// Where a world direction falls in an equirectangular panorama (0..1, v down): the image's
// centre looks along -Z, a quarter to the right +X, the top row is straight up.
fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    let u = 0.5 + atan2(d.x, -d.z) / (2.0 * PI);
    let v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    return vec2<f32>(u, v);
}

// The nine real spherical harmonics of bands 0-2 at unit direction d.
fn sh_basis(d: vec3<f32>) -> array<f32, 9> {
    return array<f32, 9>(
        0.282095,
        0.488603 * d.y,
        0.488603 * d.z,
        0.488603 * d.x,
        1.092548 * d.x * d.y,
        1.092548 * d.y * d.z,
        0.315392 * (3.0 * d.z * d.z - 1.0),
        1.092548 * d.x * d.z,
        0.546274 * (d.x * d.x - d.y * d.y),
    );
}

// lookdev's procedural clear sky at world direction d: a horizon-to-zenith gradient (the
// colours of the flat ambient's background), a warm glow around the sun (no disc: the sun
// itself is the frame's directional light), a dim ground below the horizon, the whole sky
// dimmed as the sun sets. `sun.w` is 0 without a sun (a sun straight up is assumed).
fn procedural_sky(d: vec3<f32>, sun: vec4<f32>) -> vec3<f32> {
    let to_sun = select(vec3<f32>(0.0, 1.0, 0.0), sun.xyz, sun.w > 0.5);
    let up = clamp(d.y, 0.0, 1.0);
    let horizon = vec3<f32>(0.55, 0.62, 0.72);
    let zenith = vec3<f32>(0.18, 0.30, 0.55);
    var sky = mix(horizon, zenith, sqrt(up));
    let c = max(dot(d, to_sun), 0.0);
    sky += vec3<f32>(1.0, 0.82, 0.6) * (0.35 * pow(c, 6.0) + 1.5 * pow(c, 64.0));
    let ground = vec3<f32>(0.16, 0.15, 0.14);
    let above = smoothstep(-0.04, 0.02, d.y);
    let daylight = mix(0.04, 1.0, smoothstep(-0.15, 0.25, to_sun.y));
    return mix(ground, sky, above) * (0.9 * daylight);
}
