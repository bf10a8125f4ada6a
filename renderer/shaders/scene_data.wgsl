// scene_data.wgsl — per-object and per-material data in storage buffers, read by every pass
// that draws scene geometry (G-buffer, shadow maps). The draw's instance index is the object.

struct ObjectData {
    world_from_object: mat4x4<f32>,
    // Inverse transpose of world_from_object (for normals).
    normal_from_object: mat4x4<f32>,
    // x: material index.
    material: vec4<u32>,
};

struct MaterialData {
    // Linear diffuse albedo and alpha.
    base_color: vec4<f32>,
    // rgb: specular colour, a: gloss 0..1.
    specular_gloss: vec4<f32>,
    // x: emissive strength (multiplies albedo), y: alpha cutoff, z: 1 = alpha-tested.
    params: vec4<f32>,
    // rgb: filter colour for translucent shadows, lerp(1, base colour, alpha).
    filter_color: vec4<f32>,
    // x: metallic factor, y: roughness factor, z: 1 = glTF metallic-roughness model.
    metal_rough: vec4<f32>,
};

// What the G-buffer (and the forward transparent pass) need of a surface.
struct Surface {
    albedo: vec3<f32>,
    specular: vec3<f32>,
    gloss: f32,
};

// The surface at a pixel: for glTF's metallic-roughness model, converted per pixel from the
// base colour and the metallic-roughness texel (B metal, G rough; white when the material
// has no texture): diffuse = base * (1 - metal), F0 = mix(0.04, base, metal),
// gloss = 1 - rough. Other materials give their albedo, specular colour and gloss.
// `metal_rough_texel` is sampled by the caller in uniform control flow.
fn material_surface(material: MaterialData, base: vec4<f32>, metal_rough_texel: vec4<f32>) -> Surface {
    var s: Surface;
    if (material.metal_rough.z > 0.5) {
        let metal = clamp(material.metal_rough.x * metal_rough_texel.b, 0.0, 1.0);
        let rough = clamp(material.metal_rough.y * metal_rough_texel.g, 0.0, 1.0);
        s.albedo = base.rgb * (1.0 - metal);
        s.specular = mix(vec3<f32>(0.04), base.rgb, metal);
        s.gloss = 1.0 - rough;
    } else {
        s.albedo = base.rgb;
        s.specular = material.specular_gloss.rgb;
        s.gloss = material.specular_gloss.a;
    }
    return s;
}

// One local light (lights.wgsl's LightInstance), for the forward-lit transparent pass.
struct LightData {
    position_range: vec4<f32>,
    color: vec4<f32>,
    direction_cos_outer: vec4<f32>,
    spot: vec4<f32>,
};

@group(1) @binding(0) var<storage, read> objects: array<ObjectData>;
@group(1) @binding(1) var<storage, read> materials: array<MaterialData>;
@group(1) @binding(2) var<storage, read> scene_lights: array<LightData>;
// Per object: up to four indices into scene_lights (0xffffffff = none).
@group(1) @binding(3) var<storage, read> object_lights: array<vec4<u32>>;
@group(2) @binding(0) var base_color_texture: texture_2d<f32>;
@group(2) @binding(1) var material_sampler: sampler;
@group(2) @binding(2) var metal_rough_texture: texture_2d<f32>;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};
