// shadow.wgsl — shadow maps for the sun and the shadowed spot light (the light's clip space
// comes from group 3). Three uses, one vertex shader:
//   (no fragment shader)  depth only: opaque casters into the opaque map, and
//                         shadow-casting transparencies into the translucent depth map
//                         (z-write on, no alpha test, less-equal)
//   shadow_fs             the same for alpha-masked casters, cut at the cutoff
//   translucent_color_fs  the transparencies again, front to back, over the opaque map as a
//                         read-only z-buffer, each multiplying the white-cleared colour buffer
//                         by its filter colour lerp(1, base colour, alpha)

struct ShadowView {
    clip_from_world: mat4x4<f32>,
};

@group(3) @binding(0) var<uniform> shadow_view: ShadowView;

// The material's constants travel as flat varyings, read once per vertex: on lavapipe a
// storage-buffer read in a fragment shader is a gather with bounds checks per pixel.
struct ShadowVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) base_color: vec4<f32>,
    @location(2) color: vec4<f32>,
    // x: 1 for an alpha-masked material, y: its alpha cutoff.
    @location(3) @interpolate(flat) alpha_mask: vec2<f32>,
};

// The base colour and alpha (texture x factor x vertex colour) a caster has at a texel;
// `uv` is the base colour's texture coordinate (slot_uv in the vertex shader).
fn caster_base(in: ShadowVaryings) -> vec4<f32> {
    var texel = vec4<f32>(1.0);
    if (TEXTURED) {
        texel = textureSample(base_color_texture, base_color_sampler, bounded_uv(base_color_texture, in.uv));
    }
    return in.base_color * texel * in.color;
}

@vertex
fn shadow_vs(v: VertexIn, instance_in: InstanceIn) -> ShadowVaryings {
    let object = instance(instance_in);
    var out: ShadowVaryings;
    out.position = shadow_view.clip_from_world * (object.world_from_object * vec4<f32>(v.position, 1.0));
    if (TEXTURED) {
        out.uv = slot_uv(SLOT_BASE, v.uv, v.uv1);
    }
    out.color = v.color;
    let material = material_data;
    out.base_color = material.base_color;
    out.alpha_mask = vec2<f32>(material.alpha_tested, material.alpha_cutoff);
    return out;
}

@fragment
fn shadow_fs(in: ShadowVaryings) {
    let alpha = caster_base(in).a;
    if (in.alpha_mask.x > 0.5 && alpha < in.alpha_mask.y) {
        discard;
    }
}

@fragment
fn translucent_color_fs(in: ShadowVaryings) -> @location(0) vec4<f32> {
    let c = caster_base(in);
    let alpha = clamp(c.a, 0.0, 1.0);
    return vec4<f32>(mix(vec3<f32>(1.0), c.rgb, alpha), 1.0);
}
