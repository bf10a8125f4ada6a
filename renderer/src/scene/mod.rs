//! Scene data the renderer draws: meshes, materials, textures, object instances, lights and
//! cameras, all on the CPU. Conventions are glTF's: right-handed, Y up, metres; light
//! intensities in KHR_lights_punctual units (candela for point and spot lights, lux for the
//! sun), colours linear.
//!
//! Scenes come from two places: [`builtin`] makes the two procedural scenes (`game`, `story`)
//! deterministically, and [`gltf_import`] reads .gltf/.glb files.

pub mod builtin;
pub mod gltf_import;
pub mod shapes;

use glam::{Mat4, Vec3};

/// One vertex as the G-buffer pass reads it (object space).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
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

/// A surface material: the G-buffer's diffuse albedo, specular colour and gloss.
#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    /// Linear RGB diffuse albedo and alpha (multiplied with the texture when there is one).
    pub base_color: [f32; 4],
    /// Index into [`Scene::textures`]; sRGB-encoded RGBA8.
    pub base_color_texture: Option<usize>,
    /// Linear RGB specular colour (F0).
    pub specular_color: [f32; 3],
    /// Glossiness in [0, 1]: 0 = rough (wide highlight), 1 = mirror-like (tight highlight).
    pub gloss: f32,
    /// Linear RGB emitted radiance, added on top of lighting.
    pub emissive: [f32; 3],
    pub alpha_mode: AlphaMode,
    pub alpha_cutoff: f32,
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
    /// Index into [`Scene::textures`]: B = metalness, G = roughness, linear; multiplied by
    /// the factors.
    pub texture: Option<usize>,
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
/// emissive), linear where it is data (metallic-roughness); the GPU copy can be read as
/// either.
#[derive(Clone, Debug)]
pub struct Texture {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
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

/// A camera of a scene file with its name.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedCamera {
    pub name: String,
    pub camera: Camera,
}

impl Scene {
    /// The camera `name_or_index` names (its name, else its index in [`Scene::cameras`]), or
    /// a sentence listing the cameras there are.
    pub fn find_camera(&self, name_or_index: &str) -> Result<&NamedCamera, String> {
        if let Some(c) = self.cameras.iter().find(|c| c.name == name_or_index) {
            return Ok(c);
        }
        if let Ok(i) = name_or_index.trim().parse::<usize>()
            && let Some(c) = self.cameras.get(i)
        {
            return Ok(c);
        }
        let names: Vec<String> = self.cameras.iter().enumerate().map(|(i, c)| format!("{i} \"{}\"", c.name)).collect();
        Err(if names.is_empty() {
            format!("no camera \"{name_or_index}\": the scene has no cameras of its own")
        } else {
            format!("no camera \"{name_or_index}\": the cameras are {}", names.join(", "))
        })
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
    /// Every camera a glTF file has, in node order, with its name (`lookdev cameras`,
    /// `--camera NAME|INDEX`, the editor's scene panel).
    pub cameras: Vec<NamedCamera>,
    /// What the importer ignored or repaired, one sentence each naming the file (the
    /// command line prints them, the editor shows them in its log).
    pub warnings: Vec<String>,
}

impl Scene {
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
