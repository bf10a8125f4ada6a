// gbuffer_read.wgsl — what the screen-space passes read back from the G-buffer: one
// surface per pixel (position rebuilt from depth, normal, material).

@group(1) @binding(0) var gbuf_depth: texture_2d<f32>;
@group(1) @binding(1) var gbuf_normal: texture_2d<f32>;
@group(1) @binding(2) var gbuf_albedo: texture_2d<f32>;
@group(1) @binding(3) var gbuf_specular: texture_2d<f32>;
@group(1) @binding(4) var gbuf_emissive: texture_2d<f32>;

struct Surface {
    depth: f32,
    view_position: vec3<f32>,
    normal: vec3<f32>,
    albedo: vec3<f32>,
    specular: vec3<f32>,
    gloss: f32,
    // Emitted radiance.
    emissive: vec3<f32>,
    // The material's baked ambient occlusion (1 = none); the SSAO term is upsampled by the
    // passes that apply it (ssao_upsample.wgsl).
    occlusion: f32,
};

fn pixel_uv(pixel: vec2<i32>) -> vec2<f32> {
    return (vec2<f32>(pixel) + 0.5) * frame.viewport.zw;
}

// Switch (renderer/src/switches.rs): false when no material writes the emissive target
// (`frame.emissive_target`): its clear value, no emission and no baked occlusion, is used
// without the fetch.
override EMISSIVE_TARGET: bool = true;

fn load_surface(pixel: vec2<i32>) -> Surface {
    var s: Surface;
    s.depth = textureLoad(gbuf_depth, pixel, 0).r;
    s.view_position = view_position_from_depth(pixel_uv(pixel), s.depth);
    let n = textureLoad(gbuf_normal, pixel, 0);
    s.normal = normalize(n.xyz);
    // Albedo and emissive colour are gamma-2 encoded (targets.rs): squared back to linear.
    var e = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    if (EMISSIVE_TARGET && frame.emissive_target > 0.5) {
        e = textureLoad(gbuf_emissive, pixel, 0);
    }
    s.emissive = e.rgb * e.rgb * n.w;
    s.occlusion = e.a;
    let a = textureLoad(gbuf_albedo, pixel, 0);
    s.albedo = select(a.rgb * a.rgb, vec3<f32>(1.0), frame.lighting_only > 0.5);
    let sp = textureLoad(gbuf_specular, pixel, 0);
    s.specular = sp.rgb;
    s.gloss = sp.a;
    return s;
}
