//! The walk over a glTF document that builds the [`Scene`]: the node hierarchy, meshes
//! and their primitives, materials and textures with their samplers, lights and cameras.

use std::collections::HashMap;
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::Path;

use glam::{Mat4, Vec3};
use gltf::accessor::Dimensions;
use gltf::khr_lights_punctual::Kind as LightKind;
use gltf::mesh::{Mode, Semantic};

use super::data::{read_floats, read_indices};
use super::images::{Decoded, decode_image, decode_images, image_file};
use super::{MAX_LIGHT_INTENSITY, root_nodes};
use crate::scene::{
    AlphaMode, Camera, CameraId, LocalLight, LocalLightKind, Material, Mesh, MetallicRoughness, MipFilter, NamedCamera,
    Object, Sampler, Scene, Sun, Texture, TextureSlot, UvTransform, Vertex, Wrap, shapes,
};

impl<'a> Importer<'a> {
    /// An importer over a parsed file's buffers, filling `scene`; the images its textures use
    /// are decoded here, all at once.
    pub(super) fn new(
        label: &'a str,
        base_dir: Option<&'a Path>,
        document: &gltf::Document,
        buffers: Vec<Vec<u8>>,
        scene: Scene,
    ) -> Self {
        let image_files: Vec<Option<String>> = document.images().map(|image| image_file(&image, base_dir)).collect();
        let decoded = decode_images(document, &buffers, base_dir, &image_files);
        Importer {
            label,
            base_dir,
            decoded,
            image_files,
            buffers,
            scene,
            meshes: HashMap::new(),
            materials: HashMap::new(),
            default_material: None,
            images: HashMap::new(),
        }
    }

    pub(super) fn into_scene(self) -> Scene {
        self.scene
    }

    /// Record what was ignored or repaired (also logged).
    pub(super) fn warn(&mut self, message: String) {
        log::warn!("{message}");
        self.scene.warnings.push(message);
    }
}

pub(super) struct Importer<'a> {
    label: &'a str,
    base_dir: Option<&'a Path>,
    /// Every image the textures use, decoded up front on all cores ([`decode_images`]).
    decoded: Vec<Option<Result<Decoded, String>>>,
    /// Each glTF image's file ([`image_file`]), by image index.
    image_files: Vec<Option<String>>,
    buffers: Vec<Vec<u8>>,
    scene: Scene,
    /// glTF mesh index -> (scene mesh, scene material) per imported primitive.
    meshes: HashMap<usize, Vec<(usize, usize)>>,
    /// glTF material index -> scene material.
    materials: HashMap<usize, usize>,
    default_material: Option<usize>,
    /// glTF image index -> scene texture.
    images: HashMap<usize, usize>,
}

impl Importer<'_> {
    pub(super) fn run(&mut self, document: &gltf::Document) -> Result<(), String> {
        let node_count = document.nodes().count();
        let roots = root_nodes(document);
        let mut visited = vec![false; node_count];
        // Depth first, in document order, without recursion (deep hierarchies are fine).
        let mut stack: Vec<(gltf::Node, Mat4)> = roots.into_iter().rev().map(|n| (n, Mat4::IDENTITY)).collect();
        while let Some((node, parent)) = stack.pop() {
            if std::mem::replace(&mut visited[node.index()], true) {
                return Err(format!("{} appears more than once in the node hierarchy", node_name(&node)));
            }
            let local = Mat4::from_cols_array_2d(&node.transform().matrix());
            let world = parent * local;
            if !world.is_finite() {
                return Err(format!("{} has a non-finite transform", node_name(&node)));
            }
            self.node(&node, world)?;
            let children: Vec<gltf::Node> = node.children().collect();
            for child in children.into_iter().rev() {
                stack.push((child, world));
            }
        }
        Ok(())
    }

    fn node(&mut self, node: &gltf::Node, world: Mat4) -> Result<(), String> {
        if let Some(mesh) = node.mesh() {
            let parts = self.mesh(&mesh)?;
            let base =
                node.name().or(mesh.name()).map(str::to_string).unwrap_or_else(|| format!("node {}", node.index()));
            for (k, &(mesh, material)) in parts.iter().enumerate() {
                let name = if parts.len() > 1 { format!("{base} {k}") } else { base.clone() };
                self.scene.objects.push(Object { name, mesh, material, world_from_object: world });
            }
        }
        if let Some(light) = node.light() {
            self.light(node, &light, world)?;
        }
        if let Some(camera) = node.camera() {
            self.camera(node, &camera, world);
        }
        Ok(())
    }

    fn light(
        &mut self,
        node: &gltf::Node,
        light: &gltf::khr_lights_punctual::Light,
        world: Mat4,
    ) -> Result<(), String> {
        let name =
            light.name().or(node.name()).map(str::to_string).unwrap_or_else(|| format!("light {}", light.index()));
        let color = Vec3::from(light.color());
        let intensity = light.intensity();
        if !color.is_finite() || !intensity.is_finite() {
            return Err(format!("light \"{name}\" has a non-finite colour or intensity"));
        }
        let intensity = self.light_intensity(&name, intensity);
        let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        let kind = match light.kind() {
            LightKind::Directional => {
                if self.scene.sun.is_some() {
                    self.warn(format!(
                        "{}: only the first directional light is used; \"{name}\" is ignored",
                        self.label
                    ));
                } else {
                    self.scene.sun = Some(Sun {
                        direction_to_sun: world.transform_vector3(Vec3::Z).normalize_or(Vec3::Y),
                        color,
                        illuminance_lux: intensity,
                    });
                }
                return Ok(());
            }
            LightKind::Point => LocalLightKind::Point,
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                self.spot_cone(&name, inner_cone_angle, outer_cone_angle)
            }
        };
        if let Some(r) = light.range().filter(|r| !(r.is_finite() && *r > 0.0)) {
            self.warn(format!(
                "{}: light \"{name}\" has a range of {r}, which must be positive; it ends where its light falls below {} lux instead",
                self.label,
                crate::scene::LIGHT_CUTOFF_LUX
            ));
        }
        let range = light
            .range()
            .filter(|r| r.is_finite() && *r > 0.0)
            .unwrap_or_else(|| LocalLight::default_range_m(intensity));
        self.scene.lights.push(LocalLight {
            name,
            kind,
            position: world.transform_point3(Vec3::ZERO),
            direction,
            color,
            intensity_cd: intensity,
            range_m: range,
            casts_shadows: false,
        });
        Ok(())
    }

    /// A light's intensity (cd, or lux for a directional light) clamped to 0 ..
    /// [`MAX_LIGHT_INTENSITY`], with a warning where it was outside.
    fn light_intensity(&mut self, name: &str, intensity: f32) -> f32 {
        if intensity < 0.0 {
            self.warn(format!("{}: light \"{name}\" has a negative intensity ({intensity}); using 0", self.label));
            0.0
        } else if intensity > MAX_LIGHT_INTENSITY {
            self.warn(format!(
                "{}: light \"{name}\" has an intensity of {intensity:e}, beyond any real light; using {MAX_LIGHT_INTENSITY:e}",
                self.label
            ));
            MAX_LIGHT_INTENSITY
        } else {
            intensity
        }
    }

    /// A spot light's cone, its outer angle clamped inside (0, pi/2) and its inner angle to
    /// 0 .. the outer one, with a warning for each that was outside.
    fn spot_cone(&mut self, name: &str, inner_cone_angle: f32, outer_cone_angle: f32) -> LocalLightKind {
        let outer =
            if outer_cone_angle.is_finite() { outer_cone_angle.clamp(1e-3, FRAC_PI_2 - 1e-3) } else { PI / 4.0 };
        if outer != outer_cone_angle {
            self.warn(format!(
                "{}: spot light \"{name}\" has an outer cone angle of {outer_cone_angle} rad, outside (0, pi/2); using {outer:.4}",
                self.label
            ));
        }
        let inner = if inner_cone_angle.is_finite() { inner_cone_angle.clamp(0.0, outer) } else { 0.0 };
        if inner != inner_cone_angle {
            self.warn(format!(
                "{}: spot light \"{name}\" has an inner cone angle of {inner_cone_angle} rad, outside 0 to its outer angle; using {inner:.4}",
                self.label
            ));
        }
        LocalLightKind::Spot { inner_cone_rad: inner, outer_cone_rad: outer }
    }

    fn camera(&mut self, node: &gltf::Node, camera: &gltf::Camera, world: Mat4) {
        let gltf::camera::Projection::Perspective(p) = camera.projection() else {
            self.warn(format!("{}: orthographic camera on {} is ignored", self.label, node_name(node)));
            return;
        };
        let eye = world.transform_point3(Vec3::ZERO);
        let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        let mut up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
        if up.cross(forward).length_squared() < 1e-8 {
            up = forward.any_orthonormal_vector();
        }
        let fov = p.yfov();
        let fov = if fov.is_finite() && fov > 1e-3 && fov < PI - 1e-3 {
            fov
        } else {
            self.warn(format!(
                "{}: camera yfov {fov} on {} is outside (0, pi); using 45 degrees",
                self.label,
                node_name(node)
            ));
            PI / 4.0
        };
        let near = p.znear();
        let near = if near.is_finite() && near > 0.0 {
            near
        } else {
            self.warn(format!(
                "{}: camera znear {near} on {} must be positive; using 0.01 m",
                self.label,
                node_name(node)
            ));
            0.01
        };
        let far = match p.zfar() {
            Some(f) if f.is_finite() && f > near => f,
            _ => 1000f32.max(near * 10.0),
        };
        let converted = Camera { eye, target: eye + forward, up, fov_y_rad: fov, near_m: near, far_m: far };
        let name = camera
            .name()
            .map(str::to_string)
            .or_else(|| node.name().map(str::to_string))
            .unwrap_or_else(|| format!("camera {}", self.scene.cameras.len()));
        let aspect_ratio = p.aspect_ratio().filter(|a| a.is_finite() && *a > 0.01 && *a < 100.0);
        let id = CameraId {
            name,
            gltf_camera: camera.index(),
            node: node.index(),
            node_name: node.name().map(str::to_string),
        };
        self.scene.cameras.push(NamedCamera { id, camera: converted, aspect_ratio });
        // The first camera is the scene's own.
        self.scene.camera.get_or_insert(converted);
    }

    fn mesh(&mut self, mesh: &gltf::Mesh) -> Result<Vec<(usize, usize)>, String> {
        if let Some(parts) = self.meshes.get(&mesh.index()) {
            return Ok(parts.clone());
        }
        let mesh_name = match mesh.name() {
            Some(name) => format!("mesh \"{name}\""),
            None => format!("mesh {}", mesh.index()),
        };
        let mut parts = Vec::new();
        if mesh.primitives().len() == 0 {
            self.warn(format!("{}: {mesh_name} has no primitives; it draws nothing", self.label));
        }
        for primitive in mesh.primitives() {
            let what = format!("{mesh_name} primitive {}", primitive.index());
            if primitive.mode() != Mode::Triangles {
                self.warn(format!(
                    "{}: {what} is {:?}, not a triangle list; it is skipped",
                    self.label,
                    primitive.mode()
                ));
                continue;
            }
            let Some(mut imported) = self.primitive(&primitive, &what)? else {
                continue;
            };
            imported.name = match (mesh.name(), mesh.primitives().len()) {
                (Some(name), 1) => name.to_string(),
                (Some(name), _) => format!("{name} {}", primitive.index()),
                (None, _) => format!("mesh {} {}", mesh.index(), primitive.index()),
            };
            let material = self.material(&primitive.material())?;
            self.scene.meshes.push(imported);
            parts.push((self.scene.meshes.len() - 1, material));
        }
        self.meshes.insert(mesh.index(), parts.clone());
        Ok(parts)
    }

    /// One triangle-list primitive as a mesh; `None` (with a warning) when it is empty.
    fn primitive(&mut self, primitive: &gltf::Primitive, what: &str) -> Result<Option<Mesh>, String> {
        let attributes = self.attributes(primitive, what)?;
        let n = attributes.vertex_count();
        let indices = match primitive.indices() {
            Some(accessor) => {
                let indices = read_indices(&self.buffers, &accessor)
                    .map_err(|e| format!("{what} index accessor {}: {e}", accessor.index()))?;
                if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
                    return Err(format!("{what} has index {bad}, out of range for its {n} vertices"));
                }
                indices
            }
            None => (0..n as u32).collect(),
        };
        if indices.len() % 3 != 0 {
            return Err(format!("{what} has {} indices, which is not a whole number of triangles", indices.len()));
        }
        if indices.is_empty() {
            self.warn(format!("{}: {what} has no triangles; it is skipped", self.label));
            return Ok(None);
        }
        let vertices = (0..n).map(|i| attributes.vertex(i)).collect();
        let mut mesh = Mesh { name: String::new(), vertices, indices };
        if attributes.normals.is_none() {
            shapes::generate_normals(&mut mesh);
        }
        // Normal maps need tangents: MikkTSpace (what bakers use) when the file has none,
        // on the UV set the normal map reads.
        let normal_map_uv = self.normal_map_uv_set(&primitive.material());
        if attributes.tangents.is_none()
            && let Some(set) = normal_map_uv
        {
            if set == 1 && attributes.uvs1.is_none() || set == 0 && attributes.uvs.is_none() {
                self.warn(format!(
                    "{}: {what} has a normal map but no TEXCOORD_{set}; its normal map is flat",
                    self.label
                ));
            } else {
                shapes::generate_tangents(&mut mesh, set);
            }
        }
        Ok(Some(mesh))
    }

    /// The primitive's vertex attributes, their counts checked against POSITION's.
    fn attributes(&self, primitive: &gltf::Primitive, what: &str) -> Result<Attributes, String> {
        let attribute = |semantic: Semantic, name: &str, dims: usize| {
            primitive
                .get(&semantic)
                .map(|accessor| {
                    read_floats(&self.buffers, &accessor, dims)
                        .map_err(|e| format!("{what} {name} accessor {}: {e}", accessor.index()))
                })
                .transpose()
        };
        let positions = attribute(Semantic::Positions, "POSITION", 3)?
            .ok_or_else(|| format!("{what} has no POSITION attribute"))?;
        if positions.iter().any(|c| !c.is_finite()) {
            return Err(format!("{what} has non-finite POSITION values"));
        }
        let normals = attribute(Semantic::Normals, "NORMAL", 3)?;
        let uvs = attribute(Semantic::TexCoords(0), "TEXCOORD_0", 2)?;
        let uvs1 = attribute(Semantic::TexCoords(1), "TEXCOORD_1", 2)?;
        let tangents = attribute(Semantic::Tangents, "TANGENT", 4)?;
        // COLOR_0 is RGB or RGBA.
        let colors = match primitive.get(&Semantic::Colors(0)) {
            Some(accessor) => {
                let dims = if accessor.dimensions() == Dimensions::Vec3 { 3 } else { 4 };
                let values = read_floats(&self.buffers, &accessor, dims)
                    .map_err(|e| format!("{what} COLOR_0 accessor {}: {e}", accessor.index()))?;
                Some((values, dims))
            }
            None => None,
        };
        let n = positions.len() / 3;
        for (name, len, dims) in [
            ("NORMAL", normals.as_ref().map(Vec::len), 3),
            ("TEXCOORD_0", uvs.as_ref().map(Vec::len), 2),
            ("TEXCOORD_1", uvs1.as_ref().map(Vec::len), 2),
            ("TANGENT", tangents.as_ref().map(Vec::len), 4),
            ("COLOR_0", colors.as_ref().map(|(v, _)| v.len()), colors.as_ref().map_or(4, |(_, d)| *d)),
        ] {
            if let Some(len) = len
                && len / dims != n
            {
                return Err(format!("{what} has {} {name} values for {n} positions", len / dims));
            }
        }
        Ok(Attributes { positions, normals, uvs, uvs1, tangents, colors })
    }

    /// The UV set of a material's normal map, if it has one.
    fn normal_map_uv_set(&self, material: &gltf::Material) -> Option<u32> {
        material.normal_texture().map(|t| t.tex_coord().min(1))
    }

    fn material(&mut self, material: &gltf::Material) -> Result<usize, String> {
        let Some(index) = material.index() else {
            return Ok(*self.default_material.get_or_insert_with(|| {
                self.scene.materials.push(Material { name: "default".into(), ..Default::default() });
                self.scene.materials.len() - 1
            }));
        };
        if let Some(&m) = self.materials.get(&index) {
            return Ok(m);
        }
        let name = material.name().map(str::to_string).unwrap_or_else(|| format!("material {index}"));
        let pbr = material.pbr_metallic_roughness();
        let finite01 = |x: f32, default: f32| {
            if x.is_finite() { x.clamp(0.0, 1.0) } else { default }
        };
        let base = pbr.base_color_factor().map(|c| finite01(c, 1.0));
        let metallic = finite01(pbr.metallic_factor(), 1.0);
        let roughness = finite01(pbr.roughness_factor(), 1.0);
        let rgb = Vec3::new(base[0], base[1], base[2]);
        let specular = Vec3::splat(0.04).lerp(rgb, metallic);
        let base_color_texture = self.slot(&name, "base colour", pbr.base_color_texture().map(|t| info(&t)))?;
        let metal_rough_texture =
            self.slot(&name, "metallic-roughness", pbr.metallic_roughness_texture().map(|t| info(&t)))?;
        let normal = material.normal_texture();
        let normal_texture = self.slot(
            &name,
            "normal",
            normal.as_ref().map(|t| Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: None }),
        )?;
        let occlusion = material.occlusion_texture();
        let occlusion_texture = self.slot(
            &name,
            "occlusion",
            occlusion.as_ref().map(|t| Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: None }),
        )?;
        let emissive_texture = self.slot(&name, "emissive", material.emissive_texture().map(|t| info(&t)))?;
        let strength = material.emissive_strength().unwrap_or(1.0);
        let strength = if strength.is_finite() { strength.max(0.0) } else { 1.0 };
        let emissive = material.emissive_factor().map(|c| if c.is_finite() { c.max(0.0) * strength } else { 0.0 });
        let cutoff = material.alpha_cutoff().unwrap_or(0.5);
        let finite_or = |x: f32, default: f32| if x.is_finite() { x } else { default };
        let converted = Material {
            name,
            // glTF's base colour as it is: the G-buffer splits it into diffuse and specular
            // per pixel, with the metalness of the texture (`metallic_roughness`).
            base_color: base,
            base_color_texture,
            specular_color: specular.to_array(),
            gloss: 1.0 - roughness,
            emissive,
            emissive_texture,
            normal_texture,
            normal_scale: normal.as_ref().map_or(1.0, |t| finite_or(t.scale(), 1.0)),
            occlusion_texture,
            occlusion_strength: occlusion.as_ref().map_or(1.0, |t| finite_or(t.strength(), 1.0).clamp(0.0, 1.0)),
            alpha_mode: match material.alpha_mode() {
                gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                gltf::material::AlphaMode::Mask => AlphaMode::Mask,
                gltf::material::AlphaMode::Blend => AlphaMode::Blend,
            },
            alpha_cutoff: if cutoff.is_finite() { cutoff.max(0.0) } else { 0.5 },
            double_sided: material.double_sided(),
            casts_shadow: extra_flag(material.extras(), "lookdev_casts_shadow").unwrap_or(true),
            writes_depth_map: extra_flag(material.extras(), "lookdev_writes_depth_map").unwrap_or(false),
            metallic_roughness: Some(MetallicRoughness { metallic, roughness, texture: metal_rough_texture }),
        };
        self.scene.materials.push(converted);
        let m = self.scene.materials.len() - 1;
        self.materials.insert(index, m);
        Ok(m)
    }

    /// A material's texture reference as a [`TextureSlot`]: its image, UV set (TEXCOORD_0
    /// or _1; a higher set is read as _0 with a warning), KHR_texture_transform (whose own
    /// `texCoord` overrides the reference's) and sampler.
    fn slot(&mut self, material: &str, what: &str, info: Option<Info>) -> Result<Option<TextureSlot>, String> {
        let Some(info) = info else { return Ok(None) };
        let mut tex_coord = info.tex_coord;
        let mut transform = UvTransform::default();
        if let Some(t) = &info.transform {
            let finite2 = |v: [f32; 2], d: f32| v.map(|x| if x.is_finite() { x } else { d });
            transform = UvTransform {
                offset: finite2(t.offset(), 0.0),
                rotation_rad: if t.rotation().is_finite() { t.rotation() } else { 0.0 },
                scale: finite2(t.scale(), 1.0),
            };
            if let Some(set) = t.tex_coord() {
                tex_coord = set;
            }
        }
        if tex_coord > 1 {
            self.warn(format!(
                "{}: material \"{material}\" reads its {what} texture from TEXCOORD_{tex_coord}; lookdev reads TEXCOORD_0 and _1, so TEXCOORD_0 is used",
                self.label
            ));
            tex_coord = 0;
        }
        let texture = self.texture(&info.texture)?;
        Ok(Some(TextureSlot { texture, tex_coord, transform, sampler: sampler_of(&info.texture.sampler()) }))
    }

    fn texture(&mut self, texture: &gltf::Texture) -> Result<usize, String> {
        let image = texture.source();
        if let Some(&t) = self.images.get(&image.index()) {
            return Ok(t);
        }
        // Another glTF image naming the same file: one decode, one texture.
        let source = self.image_files.get(image.index()).cloned().flatten();
        if let Some(t) =
            source.as_ref().and_then(|f| self.scene.textures.iter().position(|t| t.source.as_ref() == Some(f)))
        {
            self.images.insert(image.index(), t);
            return Ok(t);
        }
        let decoded = match self.decoded.get_mut(image.index()).and_then(Option::take) {
            Some(result) => result?,
            // Not decoded up front (cannot happen for a texture's image; kept for safety).
            None => decode_image(&image, &self.buffers, self.base_dir)?,
        };
        let Decoded { image: decoded, warning } = decoded;
        if let Some(warning) = warning {
            self.warn(format!("{}: {warning}", self.label));
        }
        let name = image.name().map(str::to_string).unwrap_or_else(|| format!("image {}", image.index()));
        self.scene.textures.push(Texture {
            name,
            width: decoded.width(),
            height: decoded.height(),
            rgba8: decoded.into_raw(),
            source,
        });
        let t = self.scene.textures.len() - 1;
        self.images.insert(image.index(), t);
        Ok(t)
    }
}

/// What [`Importer::slot`] needs of a glTF texture reference (`textureInfo` and its normal
/// and occlusion variants).
struct Info<'a> {
    texture: gltf::Texture<'a>,
    tex_coord: u32,
    transform: Option<gltf::texture::TextureTransform<'a>>,
}

fn info<'a>(t: &gltf::texture::Info<'a>) -> Info<'a> {
    Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: t.texture_transform() }
}

/// A glTF sampler's wrap modes and filters. A sampler without a minification filter gets
/// trilinear filtering over the generated mips (as viewers do); NEAREST and LINEAR, which
/// name no mip mode, read level 0 only, as the file asks.
fn sampler_of(sampler: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
    };
    let (min_linear, mip) = match sampler.min_filter() {
        None | Some(MinFilter::LinearMipmapLinear) => (true, MipFilter::Linear),
        Some(MinFilter::Linear) => (true, MipFilter::None),
        Some(MinFilter::Nearest) => (false, MipFilter::None),
        Some(MinFilter::NearestMipmapNearest) => (false, MipFilter::Nearest),
        Some(MinFilter::LinearMipmapNearest) => (true, MipFilter::Nearest),
        Some(MinFilter::NearestMipmapLinear) => (false, MipFilter::Linear),
    };
    Sampler {
        wrap_u: wrap(sampler.wrap_s()),
        wrap_v: wrap(sampler.wrap_t()),
        mag_linear: sampler.mag_filter() != Some(MagFilter::Nearest),
        min_linear,
        mip,
    }
}

fn node_name(node: &gltf::Node) -> String {
    match node.name() {
        Some(name) => format!("node \"{name}\""),
        None => format!("node {}", node.index()),
    }
}

/// A boolean from a glTF object's `extras`, e.g. a material's
/// `"extras": { "lookdev_writes_depth_map": true }` (lookdev's per-material options that
/// glTF has no field for: `lookdev_writes_depth_map`, `lookdev_casts_shadow`).
fn extra_flag(extras: &gltf::json::Extras, key: &str) -> Option<bool> {
    let raw = extras.as_ref()?;
    let value: serde_json::Value = serde_json::from_str(raw.get()).ok()?;
    value.get(key)?.as_bool()
}

/// A primitive's vertex attributes as floats, each as many per vertex as its kind has.
struct Attributes {
    positions: Vec<f32>,
    normals: Option<Vec<f32>>,
    uvs: Option<Vec<f32>>,
    uvs1: Option<Vec<f32>>,
    tangents: Option<Vec<f32>>,
    /// COLOR_0 and its channels per vertex (3 or 4).
    colors: Option<(Vec<f32>, usize)>,
}

impl Attributes {
    fn vertex_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// Vertex `i`, with what is missing or not finite replaced: normal +Y, tangent +X,
    /// UVs 0, colour white; normals and tangents normalised, colours clamped to 0..1.
    fn vertex(&self, i: usize) -> Vertex {
        let finite2 = |v: &Option<Vec<f32>>| {
            v.as_ref().map_or([0.0; 2], |v| {
                let uv = [v[2 * i], v[2 * i + 1]];
                if uv.iter().all(|c| c.is_finite()) { uv } else { [0.0; 2] }
            })
        };
        let (positions, normals, tangents, colors) = (&self.positions, &self.normals, &self.tangents, &self.colors);
        let normal = normals.as_ref().map_or(Vec3::Y, |v| {
            let n = Vec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
            if n.is_finite() { n.normalize_or(Vec3::Y) } else { Vec3::Y }
        });
        let tangent = tangents.as_ref().map_or([1.0, 0.0, 0.0, 1.0], |v| {
            let t = Vec3::new(v[4 * i], v[4 * i + 1], v[4 * i + 2]);
            let w = if v[4 * i + 3] < 0.0 { -1.0 } else { 1.0 };
            if t.is_finite() { t.normalize_or(Vec3::X).extend(w).to_array() } else { [1.0, 0.0, 0.0, 1.0] }
        });
        let color = colors.as_ref().map_or([u16::MAX; 4], |(v, dims)| {
            let channel = |c: usize| {
                let x = if c < *dims { v[dims * i + c] } else { 1.0 };
                (if x.is_finite() { x.clamp(0.0, 1.0) } else { 1.0 } * 65535.0 + 0.5) as u16
            };
            [channel(0), channel(1), channel(2), channel(3)]
        });
        Vertex {
            position: [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]],
            normal: normal.to_array(),
            uv: finite2(&self.uvs),
            tangent,
            uv1: finite2(&self.uvs1),
            color,
        }
    }
}
