// shadow.wgsl — the sun's opaque shadow map: depth only, from the sun's orthographic view.

struct ShadowVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) material: u32,
};

@vertex
fn shadow_vs(v: VertexIn, @builtin(instance_index) object_index: u32) -> ShadowVaryings {
    let object = objects[object_index];
    var out: ShadowVaryings;
    out.position = frame.shadow_clip_from_world * (object.world_from_object * vec4<f32>(v.position, 1.0));
    out.uv = v.uv;
    out.material = object.material.x;
    return out;
}

@fragment
fn shadow_fs(in: ShadowVaryings) {
    let material = materials[in.material];
    if (material.params.z > 0.5) {
        let alpha = material.base_color.a * textureSample(base_color_texture, material_sampler, in.uv).a;
        if (alpha < material.params.y) {
            discard;
        }
    }
}
