// gbuffer_read.wgsl — what the screen-space passes read back from the G-buffer: one
// surface per pixel (position rebuilt from depth, normal, material) and the sun's shadow
// test (PCF over the comparison-sampled shadow map).

@group(1) @binding(0) var gbuf_depth: texture_2d<f32>;
@group(1) @binding(1) var gbuf_normal: texture_2d<f32>;
@group(1) @binding(2) var gbuf_albedo: texture_2d<f32>;
@group(1) @binding(3) var gbuf_specular: texture_2d<f32>;
@group(1) @binding(4) var shadow_map: texture_depth_2d;
@group(1) @binding(5) var shadow_sampler: sampler_comparison;

struct Surface {
    depth: f32,
    view_position: vec3<f32>,
    normal: vec3<f32>,
    albedo: vec3<f32>,
    ao: f32,
    specular: vec3<f32>,
    gloss: f32,
    emissive: f32,
};

fn pixel_uv(pixel: vec2<i32>) -> vec2<f32> {
    return (vec2<f32>(pixel) + 0.5) * frame.viewport.zw;
}

fn load_surface(pixel: vec2<i32>) -> Surface {
    var s: Surface;
    s.depth = textureLoad(gbuf_depth, pixel, 0).r;
    s.view_position = view_position_from_depth(pixel_uv(pixel), s.depth);
    let n = textureLoad(gbuf_normal, pixel, 0);
    s.normal = normalize(n.xyz);
    s.emissive = n.w;
    let a = textureLoad(gbuf_albedo, pixel, 0);
    s.albedo = select(a.rgb, vec3<f32>(1.0), frame.misc.z > 0.5);
    s.ao = a.a;
    let sp = textureLoad(gbuf_specular, pixel, 0);
    s.specular = sp.rgb;
    s.gloss = sp.a;
    return s;
}

// Fraction of the sun that reaches a view-space point (1 = lit): opaque shadow map, PCF.
fn sun_visibility(view_position: vec3<f32>, view_normal: vec3<f32>) -> f32 {
    if (frame.shadow.w < 0.5) {
        return 1.0;
    }
    // Normal offset: push the lookup point off the surface by about a texel, against acne
    // on grazing surfaces.
    let offset_position = view_position + view_normal * (frame.misc.w * 1.5);
    let world = frame.world_from_view * vec4<f32>(offset_position, 1.0);
    let clip = frame.shadow_clip_from_world * world;
    let uv = vec2<f32>(clip.x * 0.5 + 0.5, 0.5 - clip.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || clip.z > 1.0) {
        return 1.0;
    }
    // Slope-scaled bias: grazing surfaces need more.
    let n_dot_l = clamp(dot(view_normal, frame.sun_dir_view.xyz), 0.05, 1.0);
    let slope = min(sqrt(1.0 - n_dot_l * n_dot_l) / n_dot_l, 4.0);
    let z = clip.z - frame.shadow.x * (1.0 + slope);
    let radius = frame.shadow.y;
    let texel = 1.0 / frame.shadow.z;
    if (radius < 0.01) {
        return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, z);
    }
    // 4 x 4 bilinear comparison taps spread over [-radius, radius] texels.
    var sum = 0.0;
    for (var j = 0; j < 4; j++) {
        for (var i = 0; i < 4; i++) {
            let offset = (vec2<f32>(f32(i), f32(j)) / 1.5 - 1.0) * radius * texel;
            sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + offset, z);
        }
    }
    return sum / 16.0;
}
