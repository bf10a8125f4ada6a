// ssao_transparent.wgsl — transparencies that write the depth map take part in SSAO: drawn
// into the AO-size geometry target (linear depth, view normal; ao_texel.wgsl) after the downsample, over an
// AO-size z-buffer of their own (the nearest transparency wins), each fragment also tested
// by hand against the opaque G-buffer depth (the main z-buffer is full size and cannot be
// attached at AO size).

// The SSAO pass's uniform block (ssao.wgsl `Ssao`); only `output.z`, the full-size / AO-size
// ratio, is read here.

@group(3) @binding(0) var opaque_depth: texture_2d<f32>;
@group(3) @binding(6) var<uniform> ssao_block: Ssao;

struct AoGeometryVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) view_position: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
};

@vertex
fn ao_transparent_vs(v: VertexIn, instance_in: InstanceIn) -> AoGeometryVaryings {
    let object = instance(instance_in);
    let view = frame.view_from_world * (object.world_from_object * vec4<f32>(v.position, 1.0));
    let world_normal = object.normal_from_object * v.normal;
    var out: AoGeometryVaryings;
    out.position = frame.clip_from_view * view;
    out.view_position = view.xyz;
    out.view_normal = (frame.view_from_world * vec4<f32>(world_normal, 0.0)).xyz;
    return out;
}

@fragment
fn ao_transparent_fs(in: AoGeometryVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<u32> {
    let depth = -in.view_position.z;
    let size = vec2<f32>(textureDimensions(opaque_depth));
    // The AO-size pixel covers ratio x ratio full pixels; test against its first one.
    let full_pixel = min(floor(in.position.xy) * ssao_block.ratio, size - 1.0);
    let opaque = textureLoad(opaque_depth, vec2<i32>(full_pixel), 0).r;
    if (depth > opaque * 1.001) {
        discard;
    }
    var n = normalize(in.view_normal);
    if (!front_facing) {
        n = -n;
    }
    return pack_ao_texel(depth, n, vec3<f32>(1.0));
}
