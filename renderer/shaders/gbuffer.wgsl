// gbuffer.wgsl — the talk's "Deferred MRTs": every opaque object writes linear view depth,
// view-space normal, diffuse albedo and specular colour + gloss, plus the hardware z-buffer.

struct GbufferVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) view_position: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) @interpolate(flat) material: u32,
};

@vertex
fn gbuffer_vs(v: VertexIn, @builtin(instance_index) object_index: u32) -> GbufferVaryings {
    let object = objects[object_index];
    let world = object.world_from_object * vec4<f32>(v.position, 1.0);
    let view = frame.view_from_world * world;
    let world_normal = (object.normal_from_object * vec4<f32>(v.normal, 0.0)).xyz;
    var out: GbufferVaryings;
    out.position = frame.clip_from_view * view;
    out.view_position = view.xyz;
    out.view_normal = (frame.view_from_world * vec4<f32>(world_normal, 0.0)).xyz;
    out.uv = v.uv;
    out.material = object.material.x;
    return out;
}

struct GbufferTargets {
    @location(0) depth: f32,
    @location(1) normal: vec4<f32>,
    @location(2) albedo: vec4<f32>,
    @location(3) specular: vec4<f32>,
};

@fragment
fn gbuffer_fs(in: GbufferVaryings, @builtin(front_facing) front_facing: bool) -> GbufferTargets {
    let material = materials[in.material];
    let texel = textureSample(base_color_texture, material_sampler, in.uv);
    let metal_rough = textureSample(metal_rough_texture, material_sampler, in.uv);
    let base = material.base_color * texel;
    if (material.params.z > 0.5 && base.a < material.params.y) {
        discard;
    }
    var n = normalize(in.view_normal);
    if (!front_facing) {
        n = -n;
    }
    var out: GbufferTargets;
    out.depth = -in.view_position.z;
    out.normal = vec4<f32>(n, material.params.x);
    let surface = material_surface(material, base, metal_rough);
    // Alpha is reserved for the ambient occlusion term (issue 3); 1 = unoccluded.
    out.albedo = vec4<f32>(surface.albedo, 1.0);
    out.specular = vec4<f32>(surface.specular, surface.gloss);
    return out;
}
