// scene_data.wgsl — per-object and per-material data, read by every pass that draws scene
// geometry (G-buffer, shadow maps, transparent, forward). The draw's instances are its
// objects: their transforms arrive as instance attributes (InstanceIn), the draw's material
// as a uniform block (material_data); the storage buffers hold what is indexed otherwise.

struct ObjectData {
    world_from_object: mat4x4<f32>,
    // Inverse transpose of world_from_object (for normals).
    normal_from_object: mat4x4<f32>,
    // x: material index; y: 1 when world_from_object mirrors (its determinant is negative);
    // z, w: the first index and the count of the object's lights in forward_light_indices.
    material: vec4<u32>,
};

// gpu_scene.rs `MaterialData` (MaterialData::new).
struct MaterialData {
    // Linear diffuse albedo (glTF: base colour) and alpha.
    base_color: vec4<f32>,
    // rgb: specular colour, a: gloss 0..1.
    specular_gloss: vec4<f32>,
    normal_scale: f32,
    alpha_cutoff: f32,
    // 1 = alpha-tested (glTF MASK): cut where the base alpha is below the cutoff.
    alpha_tested: f32,
    occlusion_strength: f32,
    // The filter colour for translucent shadows, lerp(1, base colour, alpha).
    filter_color: vec3<f32>,
    double_sided: f32,
    metallic: f32,
    roughness: f32,
    // 1 = glTF's metallic-roughness model (converted per pixel: `material_surface`).
    metallic_roughness: f32,
    has_normal_map: f32,
    // rgb: emitted radiance (times the emissive texture).
    emissive: vec4<f32>,
    // Per texture slot (SLOT_*), two rows of its UV transform; row 0's w: the UV set.
    uv_rows: array<vec4<f32>, 10>,
};

const SLOT_BASE: u32 = 0u;
const SLOT_METAL_ROUGH: u32 = 1u;
const SLOT_NORMAL: u32 = 2u;
const SLOT_OCCLUSION: u32 = 3u;
const SLOT_EMISSIVE: u32 = 4u;

// The texture coordinate of slot `slot` of material `m`: its UV set, through its
// KHR_texture_transform matrix. Called in vertex shaders only: the transform is affine, so
// transforming per vertex and interpolating is exact, and fragment shaders then compute
// texture derivatives from plain varyings (a storage-buffer read in a fragment shader's
// helper invocations is not guaranteed to return the data on every driver).
fn slot_uv(slot: u32, uv0: vec2<f32>, uv1: vec2<f32>) -> vec2<f32> {
    let r0 = material_data.uv_rows[slot * 2u];
    let r1 = material_data.uv_rows[slot * 2u + 1u];
    let uv = vec3<f32>(select(uv0, uv1, r0.w > 0.5), 1.0);
    return vec2<f32>(dot(r0.xyz, uv), dot(r1.xyz, uv));
}

// Every texture coordinate a material reads, packed for varyings: base colour (xy) and
// metallic-roughness (zw); normal (xy) and occlusion (zw); emissive (xy).
struct MaterialUvs {
    base_metal_rough: vec4<f32>,
    normal_occlusion: vec4<f32>,
    emissive: vec2<f32>,
};

fn material_uvs(uv0: vec2<f32>, uv1: vec2<f32>) -> MaterialUvs {
    var out: MaterialUvs;
    out.base_metal_rough = vec4<f32>(slot_uv(SLOT_BASE, uv0, uv1), slot_uv(SLOT_METAL_ROUGH, uv0, uv1));
    out.normal_occlusion = vec4<f32>(slot_uv(SLOT_NORMAL, uv0, uv1), slot_uv(SLOT_OCCLUSION, uv0, uv1));
    out.emissive = slot_uv(SLOT_EMISSIVE, uv0, uv1);
    return out;
}

// Every texel a material reads at a pixel, sampled in uniform control flow.
struct MaterialTexels {
    base: vec4<f32>,
    metal_rough: vec4<f32>,
    normal: vec4<f32>,
    occlusion: vec4<f32>,
    emissive: vec4<f32>,
};

// Whether the pipeline's materials read textures (each pass has an untextured variant for
// materials without any: absent textures are white, and an absent normal map is not read,
// so skipping the samples gives the same values at none of their cost).
override TEXTURED: bool = true;

fn sample_material(uvs: MaterialUvs) -> MaterialTexels {
    var t: MaterialTexels;
    if (!TEXTURED) {
        let white = vec4<f32>(1.0);
        return MaterialTexels(white, white, vec4<f32>(0.5, 0.5, 1.0, 1.0), white, white);
    }
    t.base = textureSample(base_color_texture, base_color_sampler, bounded_uv(base_color_texture, uvs.base_metal_rough.xy));
    t.metal_rough = textureSample(metal_rough_texture, metal_rough_sampler, bounded_uv(metal_rough_texture, uvs.base_metal_rough.zw));
    t.normal = textureSample(normal_texture, normal_sampler, bounded_uv(normal_texture, uvs.normal_occlusion.xy));
    t.occlusion = textureSample(occlusion_texture, occlusion_sampler, bounded_uv(occlusion_texture, uvs.normal_occlusion.zw));
    t.emissive = textureSample(emissive_texture, emissive_sampler, bounded_uv(emissive_texture, uvs.emissive));
    return t;
}

// The material samplers' anisotropy (gpu_textures.rs `MATERIAL_ANISOTROPY`; a test keeps
// them equal).
const MATERIAL_ANISOTROPY: f32 = 4.0;

// `uv`, or where a pixel's footprint in `texture` is longer than MATERIAL_ANISOTROPY times the
// texture (a texture repeated many times inside one pixel: a tiled street at a thumbnail's
// size), `uv` scaled towards 0 by the same factor over the 2x2 pixel quad so that the
// footprint is that long. lavapipe's anisotropic filter visits every texel of the footprint at
// the level it picks, which cost such frames up to seconds. The sample is the same: a
// footprint that long already puts the level of detail at the last mip level (the longest
// gradient over the anisotropy covers the whole texture), where every coordinate reads the
// same texels. Elsewhere `uv` is returned as it is.
fn bounded_uv(texture: texture_2d<f32>, uv: vec2<f32>) -> vec2<f32> {
    let texels = vec2<f32>(textureDimensions(texture));
    let longest = max(length(dpdxCoarse(uv) * texels), length(dpdyCoarse(uv) * texels));
    let bound = MATERIAL_ANISOTROPY * max(texels.x, texels.y);
    return select(uv, uv * (bound / longest), longest > bound);
}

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
fn material_surface(material: SurfaceMaterial, base: vec4<f32>, metal_rough_texel: vec4<f32>) -> Surface {
    var s: Surface;
    if (material.metallic_roughness > 0.5) {
        let metal = clamp(material.metallic * metal_rough_texel.b, 0.0, 1.0);
        let rough = clamp(material.roughness * metal_rough_texel.g, 0.0, 1.0);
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

// The shading normal at a pixel (view space): the interpolated normal, turned to face the
// viewer on back faces (both sides are drawn), tilted by the tangent-space normal map when
// the material has one. `tangent` is the view-space tangent, w the bitangent sign
// (bitangent = cross(normal, tangent) * w, as glTF and MikkTSpace define it).
fn shading_normal(material: SurfaceMaterial, normal: vec3<f32>, tangent: vec4<f32>, texel: vec4<f32>,
                  front_facing: bool) -> vec3<f32> {
    var n = normalize(normal);
    let side = select(-1.0, 1.0, front_facing);
    // Untextured pipelines draw only materials without a normal map: the tangent frame is
    // compiled out of them (TEXTURED).
    if (!TEXTURED || material.has_normal_map < 0.5) {
        return n * side;
    }
    // Gram-Schmidt: the tangent made perpendicular to the interpolated normal.
    var t = tangent.xyz - n * dot(n, tangent.xyz);
    let t_len = length(t);
    t = select(n.yzx, t / max(t_len, 1e-8), t_len > 1e-6);
    let b = cross(n, t) * select(-1.0, 1.0, tangent.w >= 0.0);
    let scale = material.normal_scale;
    let m = (texel.xyz * 2.0 - 1.0) * vec3<f32>(scale, scale, 1.0);
    // A back face of a double-sided material is lit with the whole tangent frame flipped.
    return normalize((t * m.x + b * m.y + n * m.z) * side);
}

// The material's baked ambient occlusion: 1 + strength * (texel - 1).
fn material_occlusion(material: SurfaceMaterial, texel: vec4<f32>) -> f32 {
    return clamp(1.0 + material.occlusion_strength * (texel.r - 1.0), 0.0, 1.0);
}

// One local light (gpu_scene.rs `LightInstance`, whose members lights.wgsl's instance
// attributes are), for the forward path and the transparent pass.
struct LightData {
    position: vec3<f32>,
    range_m: f32,
    // Linear colour x intensity (cd).
    color: vec3<f32>,
    _pad: f32,
    direction: vec3<f32>,
    cos_outer: f32,
    cos_inner: f32,
    tan_outer: f32,
    // 1 = the spot light with the spot shadow maps.
    shadowed: f32,
    // 1 = a spot light, 0 = a point light.
    is_spot: f32,
};

@group(1) @binding(0) var<storage, read> objects: array<ObjectData>;
@group(1) @binding(2) var<storage, read> scene_lights: array<LightData>;
// The forward path's light lists (indices into scene_lights), one run per opaque object.
@group(1) @binding(4) var<storage, read> forward_light_indices: array<u32>;
// The material's textures (white where it has none) and their glTF samplers.
@group(2) @binding(0) var base_color_texture: texture_2d<f32>;
@group(2) @binding(1) var metal_rough_texture: texture_2d<f32>;
@group(2) @binding(2) var normal_texture: texture_2d<f32>;
@group(2) @binding(3) var occlusion_texture: texture_2d<f32>;
@group(2) @binding(4) var emissive_texture: texture_2d<f32>;
@group(2) @binding(5) var base_color_sampler: sampler;
@group(2) @binding(6) var metal_rough_sampler: sampler;
@group(2) @binding(7) var normal_sampler: sampler;
@group(2) @binding(8) var occlusion_sampler: sampler;
@group(2) @binding(9) var emissive_sampler: sampler;
// The drawn material's constants, read by the vertex stages: a uniform load, where a
// storage read per vertex is a gather on lavapipe.
@group(2) @binding(10) var<uniform> material_data: MaterialData;

// scene::Vertex. Locations 3..6 and 10..13 are the instance attributes (InstanceIn below; the
// light volumes have their own at 3..6).
struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(7) tangent: vec4<f32>,
    @location(8) uv1: vec2<f32>,
    @location(9) color: vec4<f32>,
};

// The drawn object (ObjectData's fields) as instance attributes (gpu_scene.rs
// `instance_layout`): a plain fetch per vertex, where a storage read indexed by the instance
// is a gather with bounds checks on lavapipe.
struct InstanceIn {
    @location(3) world_0: vec4<f32>,
    @location(4) world_1: vec4<f32>,
    @location(5) world_2: vec4<f32>,
    @location(6) world_3: vec4<f32>,
    @location(10) normal_0: vec4<f32>,
    @location(11) normal_1: vec4<f32>,
    @location(12) normal_2: vec4<f32>,
    @location(13) material: vec4<u32>,
};

// The object's transforms and material word from its instance attributes.
struct Instance {
    world_from_object: mat4x4<f32>,
    // Upper 3x3 of ObjectData's normal_from_object (what normals need).
    normal_from_object: mat3x3<f32>,
    material: vec4<u32>,
};

fn instance(i: InstanceIn) -> Instance {
    return Instance(mat4x4<f32>(i.world_0, i.world_1, i.world_2, i.world_3),
                    mat3x3<f32>(i.normal_0.xyz, i.normal_1.xyz, i.normal_2.xyz), i.material);
}

// What the G-buffer and transparent passes interpolate: one vertex stage, `scene_vs`.
struct SceneVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) view_position: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    @location(2) uv_emissive: vec2<f32>,
    // (location 3 is free: the material reaches the fragment stage as SurfaceMaterial.)
    @location(4) @interpolate(flat) object: u32,
    // xyz: view-space tangent, w: bitangent sign (flipped for mirroring transforms).
    @location(5) view_tangent: vec4<f32>,
    @location(6) uv_base_metal_rough: vec4<f32>,
    // The vertex colour times the material's base colour (see SurfaceMaterial).
    @location(7) color: vec4<f32>,
    @location(8) uv_normal_occlusion: vec4<f32>,
    // The material's shading constants (SurfaceMaterial), flat; packed four to a varying:
    // (normal_scale, alpha_cutoff, alpha_tested, occlusion_strength) and
    // (metallic, roughness, metallic_roughness, has_normal_map).
    @location(9) @interpolate(flat) specular_gloss: vec4<f32>,
    @location(10) @interpolate(flat) material_params: vec4<f32>,
    @location(11) @interpolate(flat) metal_rough: vec4<f32>,
    @location(12) @interpolate(flat) emissive: vec4<f32>,
};

// What a fragment shader needs of its material (MaterialData's fields of the same names),
// read once per vertex by `scene_vs` and passed flat: a storage-buffer read per fragment is
// costly on a software rasteriser such as lavapipe (each one a gather over the SIMD lanes
// with bounds checks: two vec4 reads cost a 1280x720 G-buffer pass 35 ms there), and the
// values are constant across an object. The base colour is folded into the interpolated
// vertex colour (a constant times an interpolated value interpolates exactly).
struct SurfaceMaterial {
    specular_gloss: vec4<f32>,
    normal_scale: f32,
    alpha_cutoff: f32,
    alpha_tested: f32,
    occlusion_strength: f32,
    metallic: f32,
    roughness: f32,
    metallic_roughness: f32,
    has_normal_map: f32,
    emissive: vec4<f32>,
};

fn surface_material(in: SceneVaryings) -> SurfaceMaterial {
    let p = in.material_params;
    let m = in.metal_rough;
    return SurfaceMaterial(in.specular_gloss, p.x, p.y, p.z, p.w, m.x, m.y, m.z, m.w, in.emissive);
}

@vertex
fn scene_vs(v: VertexIn, instance_in: InstanceIn, @builtin(instance_index) object_index: u32) -> SceneVaryings {
    let object = instance(instance_in);
    let world = object.world_from_object * vec4<f32>(v.position, 1.0);
    let view = frame.view_from_world * world;
    let world_normal = object.normal_from_object * v.normal;
    let world_tangent = (object.world_from_object * vec4<f32>(v.tangent.xyz, 0.0)).xyz;
    var out: SceneVaryings;
    out.position = frame.clip_from_view * view;
    out.view_position = view.xyz;
    out.view_normal = (frame.view_from_world * vec4<f32>(world_normal, 0.0)).xyz;
    out.view_tangent = vec4<f32>((frame.view_from_world * vec4<f32>(world_tangent, 0.0)).xyz,
                                 v.tangent.w * select(1.0, -1.0, object.material.y != 0u));
    // Untextured pipelines read no UVs: none are computed (the varyings stay zero).
    if (TEXTURED) {
        let uvs = material_uvs(v.uv, v.uv1);
        out.uv_base_metal_rough = uvs.base_metal_rough;
        out.uv_normal_occlusion = uvs.normal_occlusion;
        out.uv_emissive = uvs.emissive;
    }
    let material = material_data;
    // Base colour times vertex colour: SceneVaryings' `color` is the whole base factor.
    out.color = v.color * material.base_color;
    out.specular_gloss = material.specular_gloss;
    out.material_params =
        vec4<f32>(material.normal_scale, material.alpha_cutoff, material.alpha_tested, material.occlusion_strength);
    out.metal_rough =
        vec4<f32>(material.metallic, material.roughness, material.metallic_roughness, material.has_normal_map);
    out.emissive = material.emissive;
    out.object = object_index;
    return out;
}

// The material's texels at a fragment of `scene_vs`.
fn sample_material_at(in: SceneVaryings) -> MaterialTexels {
    return sample_material(MaterialUvs(in.uv_base_metal_rough, in.uv_normal_occlusion, in.uv_emissive));
}
