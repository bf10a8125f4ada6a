//! Scene data the renderer draws: meshes, materials, textures, object instances, lights and
//! cameras, all on the CPU. Conventions are glTF's: right-handed, Y up, metres; light
//! intensities in KHR_lights_punctual units (candela for point and spot lights, lux for the
//! sun), colours linear.
//!
//! Scenes come from two places: [`builtin`] makes the two procedural scenes (`game`, `story`)
//! deterministically, and [`gltf_import`] reads .gltf/.glb files.

pub mod builtin;
pub mod camera_id;
pub mod closed;
pub mod gltf_animation;
pub mod gltf_import;
pub mod shapes;

use glam::{Mat4, Vec3};

pub use camera_id::{CameraId, pick_camera};

/// One vertex as the geometry passes read it (object space).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// TEXCOORD_0.
    pub uv: [f32; 2],
    /// Object-space tangent (xyz, unit) and bitangent sign (w = ±1): bitangent =
    /// cross(normal, tangent) * w (glTF's TANGENT, or MikkTSpace when a file has none).
    pub tangent: [f32; 4],
    /// TEXCOORD_1 (occlusion and light maps often use a second set).
    pub uv1: [f32; 2],
    /// COLOR_0, linear RGBA as unsigned 16-bit normalised values; multiplies the base colour.
    pub color: [u16; 4],
}

impl Vertex {
    /// A vertex with the default tangent (+X), no second UV set and white colour.
    pub fn new(position: [f32; 3], normal: [f32; 3], uv: [f32; 2]) -> Vertex {
        Vertex { position, normal, uv, ..Default::default() }
    }
}

impl Default for Vertex {
    fn default() -> Self {
        Vertex {
            position: [0.0; 3],
            normal: [0.0, 1.0, 0.0],
            uv: [0.0; 2],
            tangent: [1.0, 0.0, 0.0, 1.0],
            uv1: [0.0; 2],
            color: [u16::MAX; 4],
        }
    }
}

/// An indexed triangle list.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub name: String,
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

/// How a material's alpha is used (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum AlphaMode {
    #[default]
    Opaque,
    /// Alpha-tested at `alpha_cutoff`.
    Mask,
    /// Drawn after deferred lighting, sorted back to front (issue 5).
    Blend,
}

/// How a texture coordinate outside [0, 1] is mapped (glTF sampler `wrapS` / `wrapT`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    #[default]
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

/// How mip levels are used when a texture is minified.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MipFilter {
    /// Level 0 only (glTF's NEAREST and LINEAR minification filters).
    None,
    Nearest,
    /// Trilinear (also what a sampler without a minification filter gets).
    #[default]
    Linear,
}

/// How a texture is filtered (a glTF sampler). Mipmaps are generated on upload for every
/// texture; a sampler uses them unless its minification filter says not to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
    /// Magnification: linear (else nearest).
    pub mag_linear: bool,
    /// Minification within a level: linear (else nearest).
    pub min_linear: bool,
    pub mip: MipFilter,
}

impl Default for Sampler {
    fn default() -> Self {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag_linear: true,
            min_linear: true,
            mip: MipFilter::Linear,
        }
    }
}

/// A 2D affine transform of texture coordinates (KHR_texture_transform): scale, then
/// rotate (radians, counter-clockwise in UV space as the extension defines it), then offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    pub offset: [f32; 2],
    pub rotation_rad: f32,
    pub scale: [f32; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform { offset: [0.0; 2], rotation_rad: 0.0, scale: [1.0; 2] }
    }
}

impl UvTransform {
    /// The two rows of the 3x3 matrix T * R * S the extension specifies (its rotation is
    /// GLSL's column-major `mat3(cos, sin, 0, -sin, cos, 0, 0, 0, 1)`; the third row is
    /// 0 0 1): uv' = (row0 . (u, v, 1), row1 . (u, v, 1)).
    pub fn rows(&self) -> [[f32; 3]; 2] {
        let (s, c) = self.rotation_rad.sin_cos();
        let [sx, sy] = self.scale;
        let [ox, oy] = self.offset;
        [[c * sx, -s * sy, ox], [s * sx, c * sy, oy]]
    }

    pub fn apply(&self, uv: [f32; 2]) -> [f32; 2] {
        let [r0, r1] = self.rows();
        [r0[0] * uv[0] + r0[1] * uv[1] + r0[2], r1[0] * uv[0] + r1[1] * uv[1] + r1[2]]
    }
}

/// A material's use of a texture: which image, which UV set, how the UVs are transformed
/// and how it is sampled (glTF `textureInfo`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureSlot {
    /// Index into [`Scene::textures`].
    pub texture: usize,
    /// 0: TEXCOORD_0, 1: TEXCOORD_1.
    pub tex_coord: u32,
    pub transform: UvTransform,
    pub sampler: Sampler,
}

impl TextureSlot {
    /// `texture` on TEXCOORD_0, untransformed, with the default sampler.
    pub fn new(texture: usize) -> TextureSlot {
        TextureSlot { texture, tex_coord: 0, transform: UvTransform::default(), sampler: Sampler::default() }
    }
}

/// A surface material: the G-buffer's diffuse albedo, specular colour and gloss, plus the
/// normal, occlusion and emissive inputs of glTF's material model.
#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    /// Linear RGB diffuse albedo and alpha (multiplied with the texture when there is one,
    /// and with the vertex colour).
    pub base_color: [f32; 4],
    /// sRGB-encoded colour and linear alpha.
    pub base_color_texture: Option<TextureSlot>,
    /// Linear RGB specular colour (F0).
    pub specular_color: [f32; 3],
    /// Glossiness in [0, 1]: 0 = rough (wide highlight), 1 = mirror-like (tight highlight).
    pub gloss: f32,
    /// Linear RGB emitted radiance, added on top of lighting (glTF: `emissiveFactor` times
    /// KHR_materials_emissive_strength); multiplied with the emissive texture.
    pub emissive: [f32; 3],
    /// sRGB-encoded emissive colour.
    pub emissive_texture: Option<TextureSlot>,
    /// Tangent-space normal map (linear RGB, +Y up as glTF defines it).
    pub normal_texture: Option<TextureSlot>,
    /// The normal map's X and Y scale (glTF `normalTexture.scale`).
    pub normal_scale: f32,
    /// Ambient occlusion baked into a texture (R channel, linear); it multiplies the ambient
    /// terms together with SSAO.
    pub occlusion_texture: Option<TextureSlot>,
    /// How much of the occlusion texture applies: 1 + strength * (texel - 1).
    pub occlusion_strength: f32,
    pub alpha_mode: AlphaMode,
    pub alpha_cutoff: f32,
    /// Back faces are drawn and lit with the flipped normal. Single-sided materials are
    /// drawn from both sides too (imported meshes are often open), but a back face of a
    /// single-sided material keeps its normal, as glTF leaves it undefined; on a closed
    /// mesh wound outwards ([`closed`]) the back faces of an opaque single-sided material
    /// are hidden, and culled.
    pub double_sided: bool,
    /// Casts a shadow: opaque materials into the opaque shadow map, Blend materials into the
    /// translucent shadow map, filtering light by [`Material::filter_color`].
    pub casts_shadow: bool,
    /// Blend materials only: also write the depth map (not the z-buffer) so that depth of
    /// field treats the surface as solid (the talk's compromise for slightly transparent
    /// objects). Off by default.
    pub writes_depth_map: bool,
    /// glTF's metallic-roughness model, converted to the G-buffer's diffuse albedo,
    /// specular colour and gloss per pixel (so a metalness kept in a texture works). With it,
    /// `base_color` is glTF's base colour and `specular_color` / `gloss` are only the
    /// factors' conversion (for CPU-side uses).
    pub metallic_roughness: Option<MetallicRoughness>,
}

/// glTF's metallic-roughness parameters of a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetallicRoughness {
    pub metallic: f32,
    pub roughness: f32,
    /// B = metalness, G = roughness, linear; multiplied by the factors.
    pub texture: Option<TextureSlot>,
}

impl Material {
    /// The colour light keeps after passing through this material: white blended towards the
    /// base colour by its opacity, `lerp(1, base_color.rgb, alpha)`.
    pub fn filter_color(&self) -> [f32; 3] {
        let a = self.base_color[3].clamp(0.0, 1.0);
        let c = self.base_color;
        [1.0 + (c[0] - 1.0) * a, 1.0 + (c[1] - 1.0) * a, 1.0 + (c[2] - 1.0) * a]
    }
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: String::new(),
            base_color: [0.8, 0.8, 0.8, 1.0],
            base_color_texture: None,
            specular_color: [0.04, 0.04, 0.04],
            gloss: 0.3,
            emissive: [0.0; 3],
            emissive_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            alpha_mode: AlphaMode::Opaque,
            alpha_cutoff: 0.5,
            double_sided: false,
            casts_shadow: true,
            writes_depth_map: false,
            metallic_roughness: None,
        }
    }
}

/// An RGBA8 image, rows top to bottom: sRGB-encoded where it is a colour (base colour,
/// emissive), linear where it is data (metallic-roughness, normal, occlusion); the GPU copy
/// can be read as either, and gets a full mip chain on upload.
#[derive(Clone, Debug)]
pub struct Texture {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
    /// The image file it was read from (canonical path), when it came from one: an image
    /// several materials, glTF images or merged files name is decoded and uploaded once.
    pub source: Option<String>,
}

/// One placed mesh.
#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    pub mesh: usize,
    pub material: usize,
    pub world_from_object: Mat4,
}

/// Point or spot light shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LocalLightKind {
    Point,
    /// Cone angles from the axis, in radians (KHR_lights_punctual), inner <= outer < pi/2.
    Spot {
        inner_cone_rad: f32,
        outer_cone_rad: f32,
    },
}

/// Illuminance below which a light with no `range` is considered to end (lux). A light of
/// intensity I candela then has range sqrt(I / LIGHT_CUTOFF_LUX) metres.
pub const LIGHT_CUTOFF_LUX: f32 = 0.01;

/// A point or spot light, drawn as a sphere or cone shape over the G-buffer.
#[derive(Clone, Debug)]
pub struct LocalLight {
    pub name: String,
    pub kind: LocalLightKind,
    /// World-space position, metres.
    pub position: Vec3,
    /// World-space unit direction the spot light points along (unused for point lights).
    pub direction: Vec3,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Luminous intensity, candela.
    pub intensity_cd: f32,
    /// Where the light's volume ends, metres (always set; see [`LIGHT_CUTOFF_LUX`]).
    pub range_m: f32,
    /// Spot lights only: render a shadow map (opaque + translucent) for this light. The
    /// renderer shadows the first spot light that asks; others stay unshadowed.
    pub casts_shadows: bool,
}

impl LocalLight {
    /// The range of a light given without one: where its inverse-square falloff drops
    /// below [`LIGHT_CUTOFF_LUX`].
    pub fn default_range_m(intensity_cd: f32) -> f32 {
        (intensity_cd.max(0.0) / LIGHT_CUTOFF_LUX).sqrt().max(0.01)
    }
}

/// A camera of a scene file with its name and where the file holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedCamera {
    /// Its name, glTF camera index and node (what `--camera` picks it by).
    pub id: CameraId,
    pub camera: Camera,
    /// The camera's width / height (glTF `aspectRatio`), when the file gives one: the
    /// command line renders through it at that aspect unless `--size` says otherwise.
    pub aspect_ratio: Option<f32>,
}

impl Scene {
    /// The camera `selector` names (its name, `#N` its glTF camera index, `node:N` its
    /// node, else its position in [`Scene::cameras`]; see [`camera_id`]), or a sentence
    /// listing the cameras there are.
    pub fn find_camera(&self, selector: &str) -> Result<&NamedCamera, String> {
        let ids: Vec<&CameraId> = self.cameras.iter().map(|c| &c.id).collect();
        pick_camera(selector, &ids).map(|i| &self.cameras[i])
    }
}

/// The directional light (sun), with a shadow map.
#[derive(Clone, Debug)]
pub struct Sun {
    /// World-space unit vector pointing from the scene towards the sun.
    pub direction_to_sun: Vec3,
    pub color: Vec3,
    /// Illuminance, lux.
    pub illuminance_lux: f32,
}

/// A camera pose and lens. Vertical field of view; view space looks along -Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_y_rad: f32,
    pub near_m: f32,
    pub far_m: f32,
}

impl Camera {
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(self.fov_y_rad, aspect, self.near_m, self.far_m)
    }
    /// A camera looking at the centre of `bounds` from above and to the side, far enough
    /// back that the bounding sphere fits the vertical field of view.
    pub fn framing(bounds: (Vec3, Vec3), fov_y_rad: f32) -> Camera {
        let (lo, hi) = bounds;
        let center = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(0.01);
        let distance = radius / (fov_y_rad * 0.5).sin();
        let dir = Vec3::new(0.6, 0.5, 0.8).normalize();
        Camera {
            eye: center + dir * distance,
            target: center,
            up: Vec3::Y,
            fov_y_rad,
            near_m: (distance - radius).max(distance * 0.001).max(0.01) * 0.5,
            far_m: (distance + radius) * 1.5,
        }
    }
}

/// Everything the renderer draws.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub name: String,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    pub objects: Vec<Object>,
    pub lights: Vec<LocalLight>,
    pub sun: Option<Sun>,
    /// The scene's own camera (a built-in scene's default, a glTF file's first camera).
    pub camera: Option<Camera>,
    /// Every perspective camera a glTF file has, in traversal order, with its name, glTF
    /// camera index and node (`lookdev cameras`, `--camera`, the editor's scene panel).
    pub cameras: Vec<NamedCamera>,
    /// What the importer ignored or repaired, one sentence each naming the file (the
    /// command line prints them, the editor shows them in its log).
    pub warnings: Vec<String>,
}

/// How several scene files named together are written: `a.gltf + b.gltf`.
pub const SCENE_SEPARATOR: &str = " + ";

impl Scene {
    /// Adds `other`'s meshes, materials, textures, objects, lights and cameras to this
    /// scene, in the same world frame (a multi-part scene: `--scene a --scene b`). The
    /// first scene's sun and camera stay; a second sun is ignored with a warning.
    pub fn merge(&mut self, other: Scene) {
        let (meshes, materials) = (self.meshes.len(), self.materials.len());
        // Textures read from the same image file as one already here are shared.
        let mut remap = Vec::with_capacity(other.textures.len());
        for texture in other.textures {
            let same = texture
                .source
                .as_ref()
                .and_then(|source| self.textures.iter().position(|t| t.source.as_ref() == Some(source)));
            remap.push(same.unwrap_or_else(|| {
                self.textures.push(texture);
                self.textures.len() - 1
            }));
        }
        let shift = |slot: &mut Option<TextureSlot>| {
            if let Some(slot) = slot {
                slot.texture = remap.get(slot.texture).copied().unwrap_or(usize::MAX);
            }
        };
        self.meshes.extend(other.meshes);
        self.materials.extend(other.materials.into_iter().map(|mut m| {
            shift(&mut m.base_color_texture);
            shift(&mut m.emissive_texture);
            shift(&mut m.normal_texture);
            shift(&mut m.occlusion_texture);
            if let Some(mr) = &mut m.metallic_roughness {
                shift(&mut mr.texture);
            }
            m
        }));
        self.objects.extend(other.objects.into_iter().map(|o| Object {
            mesh: o.mesh + meshes,
            material: o.material + materials,
            ..o
        }));
        self.lights.extend(other.lights);
        self.cameras.extend(other.cameras);
        self.camera = self.camera.or(other.camera);
        self.warnings.extend(other.warnings);
        match (&self.sun, other.sun) {
            (None, sun) => self.sun = sun,
            (Some(_), Some(_)) => self.warnings.push(format!(
                "{}: only the first scene's sun is used; the sun of {} is ignored",
                self.name, other.name
            )),
            (Some(_), None) => {}
        }
        self.name = format!("{}{SCENE_SEPARATOR}{}", self.name, other.name);
    }

    /// World-space axis-aligned bounds of all objects (min, max); a unit box when empty.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for object in &self.objects {
            for v in &self.meshes[object.mesh].vertices {
                let p = object.world_from_object.transform_point3(Vec3::from(v.position));
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if lo.x > hi.x { (Vec3::splat(-1.0), Vec3::splat(1.0)) } else { (lo, hi) }
    }

    /// The scene's own camera, or one that frames its bounds.
    pub fn default_camera(&self) -> Camera {
        self.camera.unwrap_or_else(|| Camera::framing(self.bounds(), 45f32.to_radians()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_scenes_keep_their_references() {
        let mut a = builtin::by_name("story").unwrap();
        let b = builtin::by_name("game").unwrap();
        let (objects, materials) = (a.objects.len() + b.objects.len(), a.materials.len() + b.materials.len());
        let b_textured = b.materials.iter().filter(|m| m.base_color_texture.is_some()).count();
        a.merge(b.clone());
        assert_eq!(a.objects.len(), objects);
        assert_eq!(a.materials.len(), materials);
        assert!(a.name.contains(SCENE_SEPARATOR));
        for o in &a.objects {
            assert!(o.mesh < a.meshes.len() && o.material < a.materials.len());
        }
        for m in &a.materials {
            assert!(m.base_color_texture.is_none_or(|t| t.texture < a.textures.len()));
        }
        assert!(a.materials.iter().filter(|m| m.base_color_texture.is_some()).count() >= b_textured);
        // The second file's last object is the same mesh as before the merge.
        let (last, before) = (a.objects.last().unwrap(), b.objects.last().unwrap());
        assert_eq!(a.meshes[last.mesh].vertices.len(), b.meshes[before.mesh].vertices.len());
    }

    #[test]
    fn uv_transform_is_offset_rotate_scale() {
        let t = UvTransform { offset: [0.5, 0.25], rotation_rad: std::f32::consts::FRAC_PI_2, scale: [2.0, 3.0] };
        // Scale (2, 0) -> (4, 0)... then rotate by 90°: (u, v) -> (-v, u); then offset.
        let [u, v] = t.apply([1.0, 0.0]);
        assert!((u - 0.5).abs() < 1e-6 && (v - 2.25).abs() < 1e-6, "{u} {v}");
        let [u, v] = t.apply([0.0, 1.0]);
        assert!((u - -2.5).abs() < 1e-6 && (v - 0.25).abs() < 1e-6, "{u} {v}");
        assert_eq!(UvTransform::default().apply([0.3, 0.7]), [0.3, 0.7]);
    }
}
