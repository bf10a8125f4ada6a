//! A [`Scene`] uploaded to the GPU: the meshes in shared vertex and index buffers (split
//! where they would pass the device's largest buffer); the objects' transforms, which the
//! geometry passes read as instance vertex attributes ([`instance_layout`]) and the forward
//! path also as a storage buffer with each object's light list; one uniform block and one
//! texture bind group per material; the light volumes' per-instance data; and the draws,
//! merged into instanced runs, each marked where its back faces cannot show (`Draw::cull_back`).
//!
//! The lights' instance data and light lists are in `lights.rs`, the materials' uniform
//! blocks, textures and bind groups in `materials.rs`, the frustum and bounding spheres in
//! `culling.rs`.

mod culling;
mod lights;
mod materials;
#[cfg(test)]
mod tests;

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

use crate::layouts::Layouts;
use crate::scene::{AlphaMode, Material, Scene, Vertex};

pub use culling::Frustum;
pub(crate) use culling::kept_runs;
use culling::{enclosing_sphere, world_bounds};
use lights::transparent_light_blocks;
pub use lights::{
    LightInstance, LightVolume, TRANSPARENT_LIGHT_BLOCK_BYTES, TRANSPARENT_LIGHTS, forward_lights, light_instances,
    light_volumes, lights_that_matter,
};
#[cfg(test)]
pub(crate) use materials::MATERIAL_DATA_BYTES;
pub(crate) use materials::MaterialData;
use materials::material_bind_groups;
pub use materials::writes_emissive_target;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ObjectData {
    world_from_object: Mat4,
    normal_from_object: Mat4,
    material: [u32; 4],
}

/// ObjectData's size (the test in shader.rs checks scene_data.wgsl's twin against it).
#[cfg(test)]
pub(crate) const OBJECT_DATA_BYTES: usize = std::mem::size_of::<ObjectData>();

/// One indexed draw of one object.
#[derive(Clone, Debug)]
pub struct Draw {
    /// Which vertex/index buffer pair ([`GpuScene::geometry`]) holds the mesh.
    pub chunk: usize,
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
    /// The first object (instance index) and how many consecutive objects the draw covers:
    /// opaque objects that share a mesh part and a material are one instanced draw.
    pub object: u32,
    pub instances: u32,
    pub material: usize,
    /// Alpha-blended (drawn after lighting, not into the G-buffer or opaque shadow map).
    pub transparent: bool,
    pub casts_shadow: bool,
    pub writes_depth_map: bool,
    /// Transparent only: some local light reaches it (the transparent pass adds them).
    pub local_lights: bool,
    /// Transparent only: its block in [`GpuScene::transparent_lights`].
    pub light_block: u32,
    /// The material reads at least one texture (else the passes use their untextured
    /// pipelines, whose shaders skip the samples: the same values, as absent textures are
    /// white and an absent normal map is not read).
    pub textured: bool,
    /// Alpha-masked: cut at the material's cutoff (else the passes use pipelines without a
    /// discard, which keeps early depth testing).
    pub alpha_test: bool,
    /// Back faces culled in the G-buffer, the forward path and the sun's shadow map: an
    /// opaque, single-sided material on a mesh that is closed and wound outwards
    /// ([`crate::scene::closed`]), under a transform that does not mirror it. Its back
    /// faces are hidden from a viewer (or the sun) outside it; half the triangles reach
    /// the rasteriser. Never set on alpha-masked draws, whose cut-outs show the inside.
    pub cull_back: bool,
    /// World-space centre and radius of the object's bounding sphere (for sorting).
    pub center: Vec3,
    pub radius: f32,
}

pub struct GpuScene {
    /// Vertex and index buffer pairs, each within the device's largest buffer.
    pub geometry: Vec<(wgpu::Buffer, wgpu::Buffer)>,
    pub draws: Vec<Draw>,
    /// Indices into `draws` of the alpha-blended objects.
    pub transparent: Vec<usize>,
    pub scene_bind_group: wgpu::BindGroup,
    /// The objects (`ObjectData`), also the geometry passes' instance vertex buffer
    /// ([`instance_layout`]).
    objects: wgpu::Buffer,
    /// The transparent objects' lights in view space, one block per object every
    /// `transparent_light_stride` bytes (`Draw::light_block`; the transparent pass binds it),
    /// written for each frame's camera by [`GpuScene::write_transparent_lights`].
    pub transparent_lights: wgpu::Buffer,
    pub transparent_light_stride: u32,
    /// The same blocks in world space.
    transparent_light_blocks: Vec<[LightInstance; TRANSPARENT_LIGHTS]>,
    pub material_bind_groups: Vec<wgpu::BindGroup>,
    pub point_lights: Option<wgpu::Buffer>,
    /// What the three light instance buffers hold (points, unshadowed spots, the shadowed
    /// spot), for culling the volumes against the view frustum on the CPU.
    pub light_instances: [Vec<LightInstance>; 3],
    /// Spot lights without shadow maps.
    pub spot_lights: Option<wgpu::Buffer>,
    /// The one spot light with shadow maps, drawn with its own pipeline.
    pub shadowed_spot: Option<wgpu::Buffer>,
    /// Where each of the scene's lights (by index) is drawn in the light volume pass.
    pub light_volumes: Vec<LightVolume>,
    /// World-space bounding sphere (centre, radius) of each object, by instance index.
    pub object_bounds: Vec<(Vec3, f32)>,
    pub bounds: (Vec3, Vec3),
    /// GPU memory of the material textures with their mips, bytes.
    pub texture_bytes: u64,
    /// Some opaque material writes emission or baked occlusion into the G-buffer's emissive
    /// target; otherwise the G-buffer leaves it at its clear value (no emission, occlusion
    /// 1), which is what every material would write, and the lighting does not fetch it.
    pub emissive_target: bool,
}

/// A buffer holding `contents`.
fn buffer(device: &wgpu::Device, label: &str, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
}

/// Whether the scene's geometry fits a GPU memory budget of `budget_mib` (the renderer uses
/// [`crate::targets::budget_mib`]); the error gives the sizes. No single buffer limits it:
/// meshes are packed into, and a mesh too big for one buffer is split over, as many buffers
/// as it takes.
pub fn check_fits(scene: &Scene, budget_mib: u64) -> Result<(), crate::gpu::GpuError> {
    let vertex_size = std::mem::size_of::<Vertex>() as u64;
    let (vertices, indices) =
        scene.meshes.iter().fold((0u64, 0u64), |(v, i), m| (v + m.vertices.len() as u64, i + m.indices.len() as u64));
    let bytes = vertices * vertex_size + indices * 4;
    if bytes > budget_mib << 20 {
        return Err(crate::gpu::GpuError::TooLarge(format!(
            "the scene's geometry ({vertices} vertices, {indices} indices: {} MiB) is more than the {budget_mib} MiB GPU memory budget (set LOOKDEV_GPU_BUDGET_MIB to allow more)",
            bytes >> 20
        )));
    }
    Ok(())
}

/// A mesh's triangles in parts of at most `max_vertices` vertices and `max_indices` indices
/// each, for a mesh bigger than one GPU buffer. Each part has its own vertices (one shared
/// across a cut is copied into both parts) and indices into them, in the mesh's triangle
/// order; triangles naming a vertex the mesh does not have are dropped.
fn split_mesh(
    vertices: &[Vertex],
    indices: &[u32],
    max_vertices: usize,
    max_indices: usize,
) -> Vec<(Vec<Vertex>, Vec<u32>)> {
    assert!(max_vertices >= 3 && max_indices >= 3, "a part holds at least one triangle");
    let max_indices = max_indices - max_indices % 3;
    let mut parts = Vec::new();
    // The part's index of each mesh vertex, u32::MAX when it is not in the part yet.
    let mut local = vec![u32::MAX; vertices.len()];
    let (mut part_vertices, mut part_indices, mut taken) = (Vec::new(), Vec::new(), Vec::<u32>::new());
    for triangle in indices.chunks_exact(3) {
        if triangle.iter().any(|&i| i as usize >= vertices.len()) {
            continue;
        }
        let new = triangle.iter().filter(|&&i| local[i as usize] == u32::MAX).count();
        if part_vertices.len() + new > max_vertices || part_indices.len() + 3 > max_indices {
            for &i in &taken {
                local[i as usize] = u32::MAX;
            }
            taken.clear();
            parts.push((std::mem::take(&mut part_vertices), std::mem::take(&mut part_indices)));
        }
        for &i in triangle {
            if local[i as usize] == u32::MAX {
                local[i as usize] = part_vertices.len() as u32;
                part_vertices.push(vertices[i as usize]);
                taken.push(i);
            }
            part_indices.push(local[i as usize]);
        }
    }
    if !part_indices.is_empty() {
        parts.push((part_vertices, part_indices));
    }
    parts
}

impl GpuScene {
    /// Write the transparent objects' light blocks for a camera with this view transform:
    /// each light's position and direction in view space, so the transparent pass reads
    /// them as they are instead of transforming them at every pixel. The blocks are read
    /// as uniforms with the light loop's uniform index, so each light is a plain load on
    /// lavapipe, where a storage buffer indexed by the object is a gather per pixel.
    pub fn write_transparent_lights(&self, queue: &wgpu::Queue, view_from_world: Mat4) {
        if self.transparent_light_blocks.is_empty() {
            return;
        }
        let stride = self.transparent_light_stride as usize;
        let mut bytes = vec![0u8; stride * self.transparent_light_blocks.len()];
        for (block, lights) in self.transparent_light_blocks.iter().enumerate() {
            let in_view: [LightInstance; TRANSPARENT_LIGHTS] = lights.map(|light| LightInstance {
                position: view_from_world.transform_point3(light.position),
                direction: view_from_world.transform_vector3(light.direction).normalize_or_zero(),
                ..light
            });
            let at = block * stride;
            let data = bytemuck::bytes_of(&in_view);
            bytes[at..at + data.len()].copy_from_slice(data);
        }
        queue.write_buffer(&self.transparent_lights, 0, &bytes);
    }

    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, layouts: &Layouts, scene: &Scene) -> GpuScene {
        let (geometry, mesh_ranges) = upload_geometry(device, scene);

        let volumes = light_volumes(scene);
        let (points, spots) = light_instances(scene, &volumes);
        let all_lights: Vec<LightInstance> = points.iter().chain(spots.iter()).copied().collect();
        let ObjectsBuilt { mut objects, mut draws, light_blocks, object_bounds, mut forward_light_indices } =
            build_objects(scene, &mesh_ranges, &all_lights);
        // Fewer material switches: group draws by material, then by mesh part.
        draws.sort_by_key(|d| (d.material, d.chunk, d.first_index));
        let draws = merge_instances(draws);
        let transparent: Vec<usize> = (0..draws.len()).filter(|&i| draws[i].transparent).collect();
        let emissive_target = draws
            .iter()
            .filter(|d| !d.transparent)
            .any(|d| scene.materials.get(d.material).is_some_and(writes_emissive_target));
        if objects.is_empty() {
            objects.push(ObjectData {
                world_from_object: Mat4::IDENTITY,
                normal_from_object: Mat4::IDENTITY,
                material: [0; 4],
            });
        }
        let mut materials: Vec<MaterialData> = scene.materials.iter().map(MaterialData::new).collect();
        if materials.is_empty() {
            materials.push(MaterialData::new(&Material::default()));
        }
        let object_buffer = buffer(
            device,
            "objects",
            bytemuck::cast_slice(&objects),
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX,
        );
        let mut all_lights = all_lights;
        if all_lights.is_empty() {
            all_lights.push(bytemuck::Zeroable::zeroed());
        }
        let light_buffer = buffer(device, "lights", bytemuck::cast_slice(&all_lights), wgpu::BufferUsages::STORAGE);
        let transparent_light_blocks = transparent_light_blocks(&all_lights, &light_blocks);
        let transparent_light_stride = (TRANSPARENT_LIGHT_BLOCK_BYTES as u32)
            .next_multiple_of(device.limits().min_uniform_buffer_offset_alignment);
        let transparent_lights = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("transparent light blocks"),
            size: u64::from(transparent_light_stride) * transparent_light_blocks.len().max(1) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        if forward_light_indices.is_empty() {
            forward_light_indices.push(0);
        }
        let forward_light_buffer = buffer(
            device,
            "forward light lists",
            bytemuck::cast_slice(&forward_light_indices),
            wgpu::BufferUsages::STORAGE,
        );
        let scene_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &layouts.scene,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: object_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: light_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: forward_light_buffer.as_entire_binding() },
            ],
        });

        let (material_bind_groups, texture_bytes) = material_bind_groups(device, queue, layouts, scene, &materials);

        let (shadowed_spot, unshadowed_spots): (Vec<LightInstance>, Vec<LightInstance>) =
            spots.iter().partition(|l| l.shadowed > 0.5);
        let instance_buffer = |label: &str, data: &[LightInstance]| {
            (!data.is_empty()).then(|| buffer(device, label, bytemuck::cast_slice(data), wgpu::BufferUsages::VERTEX))
        };
        GpuScene {
            geometry,
            draws,
            scene_bind_group,
            objects: object_buffer,
            transparent_lights,
            transparent_light_stride,
            transparent_light_blocks,
            material_bind_groups,
            point_lights: instance_buffer("point lights", &points),
            spot_lights: instance_buffer("spot lights", &unshadowed_spots),
            shadowed_spot: instance_buffer("shadowed spot light", &shadowed_spot),
            light_instances: [points, unshadowed_spots, shadowed_spot],
            light_volumes: volumes,
            object_bounds,
            bounds: scene.bounds(),
            transparent,
            texture_bytes,
            emissive_target,
        }
    }

    /// The opaque draws roughly front to back from `eye` (distance to the bounding sphere's
    /// centre plus its radius, so large objects such as terrain come last), so that early
    /// depth testing skips the G-buffer work of hidden surfaces.
    pub fn opaque_front_to_back(&self, eye: Vec3) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.draws.len()).filter(|&i| !self.draws[i].transparent).collect();
        let key = |i: usize| self.draws[i].center.distance(eye) + self.draws[i].radius;
        order.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
        order
    }

    /// The transparent draws, farthest from `eye` first (the order they blend in).
    pub fn transparent_back_to_front(&self, eye: Vec3) -> Vec<usize> {
        let mut order = self.transparent.clone();
        order.sort_by(|&a, &b| {
            let da = self.draws[a].center.distance_squared(eye);
            let db = self.draws[b].center.distance_squared(eye);
            db.total_cmp(&da)
        });
        order
    }

    /// Whether a frame with `lighting` draws and reads the translucent shadow maps:
    /// translucent shadows are on and some transparent draw casts a shadow.
    pub fn draws_translucent_shadows(&self, lighting: &crate::settings::LightingSettings) -> bool {
        lighting.translucent_shadows && self.transparent.iter().any(|&i| self.draws[i].casts_shadow)
    }

    /// Shadow-casting transparent draws, nearest to the light first along `towards_light`
    /// (a unit vector from the scene towards the light; the talk's "sort front to back").
    pub fn translucent_casters_front_to_back(&self, towards_light: Vec3) -> Vec<usize> {
        let mut order: Vec<usize> = self.transparent.iter().copied().filter(|&i| self.draws[i].casts_shadow).collect();
        order.sort_by(|&a, &b| {
            self.draws[b].center.dot(towards_light).total_cmp(&self.draws[a].center.dot(towards_light))
        });
        order
    }

    /// Bind vertex/index buffer pair `chunk` unless it is the one bound.
    fn bind_geometry(&self, pass: &mut wgpu::RenderPass<'_>, chunk: usize, bound: &mut usize) {
        if *bound != chunk {
            let (vertices, indices) = &self.geometry[chunk];
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            *bound = chunk;
        }
    }

    /// Record the given draws in order, each with `pipelines[variant(draw)]` (set when it
    /// changes); groups 1 and 2 are set here.
    pub fn draw_list_with(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        list: &[usize],
        pipelines: &[&wgpu::RenderPipeline],
        variant: impl Fn(&Draw) -> usize,
    ) {
        self.draw_visible_with(pass, list, None, pipelines, variant);
    }

    /// [`GpuScene::draw_list_with`], leaving out the objects whose bounding sphere lies
    /// wholly outside `frustum` (an instanced draw is cut into runs of visible instances).
    pub fn draw_visible_with(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        list: &[usize],
        frustum: Option<&Frustum>,
        pipelines: &[&wgpu::RenderPipeline],
        variant: impl Fn(&Draw) -> usize,
    ) {
        let mut bound_pipeline = usize::MAX;
        self.draw_each(pass, list, frustum, |pass, draw| {
            let v = variant(draw);
            if v != bound_pipeline {
                pass.set_pipeline(pipelines[v]);
                bound_pipeline = v;
            }
        });
    }

    /// The opaque (and alpha-tested) draws that cast shadows, in upload order (grouped by
    /// material): what the opaque shadow maps draw.
    pub fn opaque_casters(&self) -> Vec<usize> {
        (0..self.draws.len()).filter(|&i| !self.draws[i].transparent && self.draws[i].casts_shadow).collect()
    }

    /// Record the given draws in order with the pipeline the pass set; groups 1 and 2 are
    /// set here.
    pub fn draw_list(&self, pass: &mut wgpu::RenderPass<'_>, list: &[usize]) {
        self.draw_each(pass, list, None, |_, _| {});
    }

    /// The runs of consecutive instances of `draw` whose objects `frustum` can see (all of
    /// them without a frustum), into `runs` (cleared first; one buffer serves every draw).
    fn visible_runs(&self, draw: &Draw, frustum: Option<&Frustum>, runs: &mut Vec<std::ops::Range<u32>>) {
        runs.clear();
        let all = draw.object..draw.object + draw.instances;
        let Some(frustum) = frustum else {
            runs.push(all);
            return;
        };
        kept_runs(all, runs, |object| {
            let (center, radius) = self.object_bounds.get(object as usize).copied().unwrap_or((Vec3::ZERO, f32::MAX));
            frustum.may_see(center, radius)
        });
    }

    /// The one draw loop: `before(pass, draw)`, then the draw's geometry and material bound
    /// when they change, then its instanced draw.
    fn draw_each(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        list: &[usize],
        frustum: Option<&Frustum>,
        mut before: impl FnMut(&mut wgpu::RenderPass<'_>, &Draw),
    ) {
        pass.set_bind_group(1, &self.scene_bind_group, &[]);
        pass.set_vertex_buffer(1, self.objects.slice(..));
        let mut bound_material = usize::MAX;
        let mut bound_chunk = usize::MAX;
        let mut runs = Vec::new();
        for &i in list {
            let draw = &self.draws[i];
            self.visible_runs(draw, frustum, &mut runs);
            if runs.is_empty() {
                continue;
            }
            before(pass, draw);
            self.bind_geometry(pass, draw.chunk, &mut bound_chunk);
            if draw.material != bound_material {
                pass.set_bind_group(2, &self.material_bind_groups[draw.material], &[]);
                bound_material = draw.material;
            }
            for instances in runs.iter().cloned() {
                pass.draw_indexed(draw.first_index..draw.first_index + draw.index_count, draw.base_vertex, instances);
            }
        }
    }
}

/// One part of a mesh in the shared buffers: (first index, index count, base vertex, the
/// buffer pair it is in).
type MeshPart = (u32, u32, i32, usize);

/// The meshes packed into vertex and index buffer pairs, and each mesh's parts in them.
fn upload_geometry(device: &wgpu::Device, scene: &Scene) -> (Vec<(wgpu::Buffer, wgpu::Buffer)>, Vec<Vec<MeshPart>>) {
    // Meshes packed into as few vertex/index buffer pairs as the device's largest buffer
    // allows (a 9-million-vertex scene is several); a mesh bigger than one buffer is
    // split into parts that each fit. Each draw names its pair.
    let max = device.limits().max_buffer_size;
    let vertex_size = std::mem::size_of::<Vertex>() as u64;
    let (max_vertices, max_indices) = ((max / vertex_size) as usize, (max / 4) as usize);
    let mut chunks: Vec<(Vec<Vertex>, Vec<u32>)> = vec![(Vec::new(), Vec::new())];
    // Per mesh, its parts: (first index, index count, base vertex, chunk).
    let mut mesh_ranges: Vec<Vec<MeshPart>> = Vec::new();
    for mesh in &scene.meshes {
        let split;
        let parts: Vec<(&[Vertex], &[u32])> =
            if mesh.vertices.len() <= max_vertices && mesh.indices.len() <= max_indices {
                vec![(&mesh.vertices, &mesh.indices)]
            } else {
                split = split_mesh(&mesh.vertices, &mesh.indices, max_vertices, max_indices);
                split.iter().map(|(v, i)| (v.as_slice(), i.as_slice())).collect()
            };
        let mut ranges = Vec::new();
        for (part_vertices, part_indices) in parts {
            let (v, i) = chunks.last().unwrap();
            let fits = v.len() + part_vertices.len() <= max_vertices && i.len() + part_indices.len() <= max_indices;
            if !fits && !v.is_empty() {
                chunks.push((Vec::new(), Vec::new()));
            }
            let chunk = chunks.len() - 1;
            let (v, i) = chunks.last_mut().unwrap();
            ranges.push((i.len() as u32, part_indices.len() as u32, v.len() as i32, chunk));
            v.extend_from_slice(part_vertices);
            i.extend_from_slice(part_indices);
        }
        mesh_ranges.push(ranges);
    }
    let geometry: Vec<(wgpu::Buffer, wgpu::Buffer)> = chunks
        .into_iter()
        .map(|(mut vertices, mut indices)| {
            if vertices.is_empty() {
                vertices.push(Default::default());
                indices.extend_from_slice(&[0, 0, 0]);
            }
            let vertex_buffer =
                buffer(device, "scene vertices", bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX);
            let index_buffer =
                buffer(device, "scene indices", bytemuck::cast_slice(&indices), wgpu::BufferUsages::INDEX);
            (vertex_buffer, index_buffer)
        })
        .collect();
    (geometry, mesh_ranges)
}

/// What the scene's objects become on the GPU, in instance order.
struct ObjectsBuilt {
    objects: Vec<ObjectData>,
    draws: Vec<Draw>,
    /// Per transparent object: its (at most four) chosen lights, a uniform block each.
    light_blocks: Vec<[u32; TRANSPARENT_LIGHTS]>,
    object_bounds: Vec<(Vec3, f32)>,
    /// The forward path's light lists, each object's run named by its `ObjectData`.
    forward_light_indices: Vec<u32>,
}

/// One draw per object and mesh part (not yet merged into instanced runs), the objects'
/// data and bounds, the transparent objects' chosen lights and the forward path's lists.
fn build_objects(scene: &Scene, mesh_ranges: &[Vec<MeshPart>], all_lights: &[LightInstance]) -> ObjectsBuilt {
    let mut objects = Vec::new();
    let mut draws = Vec::new();
    // Per transparent object: its (at most four) chosen lights, a uniform block each.
    let mut light_blocks: Vec<[u32; TRANSPARENT_LIGHTS]> = Vec::new();
    let mut object_bounds = Vec::new();
    let mut forward_light_indices: Vec<u32> = Vec::new();
    let default_material = Material::default();
    let closed: Vec<bool> = scene.meshes.iter().map(crate::scene::closed::closed_outward).collect();
    // Objects ordered by material and mesh, so that those sharing both get consecutive
    // instance indices and can be drawn as one instanced draw (below).
    let material_of = |o: &crate::scene::Object| o.material.min(scene.materials.len().saturating_sub(1));
    let mut order: Vec<&crate::scene::Object> = scene.objects.iter().collect();
    order.sort_by_key(|o| (material_of(o), o.mesh));
    for object in order {
        let Some(parts) = mesh_ranges.get(object.mesh) else { continue };
        let material_index = material_of(object);
        let material = scene.materials.get(material_index).unwrap_or(&default_material);
        let transparent = material.alpha_mode == AlphaMode::Blend;
        let (center, radius) = world_bounds(&scene.meshes[object.mesh], object.world_from_object);
        let chosen = if transparent { lights_that_matter(all_lights, center, radius) } else { [u32::MAX; 4] };
        if transparent {
            light_blocks.push(chosen);
        }
        let light_block = light_blocks.len().saturating_sub(1) as u32;
        let textured = [
            &material.base_color_texture,
            &material.normal_texture,
            &material.occlusion_texture,
            &material.emissive_texture,
            &material.metallic_roughness.as_ref().and_then(|m| m.texture),
        ]
        .iter()
        .any(|slot| slot.as_ref().is_some_and(|t| t.texture < scene.textures.len()));
        for &(first_index, index_count, base_vertex, chunk) in parts {
            draws.push(Draw {
                local_lights: chosen[0] != u32::MAX,
                light_block,
                textured,
                alpha_test: material.alpha_mode == AlphaMode::Mask,
                cull_back: material.alpha_mode == AlphaMode::Opaque
                    && !material.double_sided
                    && closed[object.mesh]
                    && object.world_from_object.determinant() > 0.0,
                chunk,
                first_index,
                index_count,
                base_vertex,
                object: objects.len() as u32,
                instances: 1,
                material: material_index,
                transparent,
                casts_shadow: material.casts_shadow,
                writes_depth_map: transparent && material.writes_depth_map,
                center,
                radius,
            });
        }
        object_bounds.push((center, radius));
        let first_forward_light = forward_light_indices.len() as u32;
        if !transparent {
            forward_light_indices.extend(forward_lights(all_lights, center, radius));
        }
        objects.push(ObjectData {
            world_from_object: object.world_from_object,
            normal_from_object: object.world_from_object.inverse().transpose(),
            // y: 1 when the transform mirrors (the bitangent flips), so no vertex computes it;
            // z, w: the object's run of forward_light_indices (the forward path's lights).
            material: [
                material_index as u32,
                u32::from(object.world_from_object.determinant() < 0.0),
                first_forward_light,
                forward_light_indices.len() as u32 - first_forward_light,
            ],
        });
    }
    ObjectsBuilt { objects, draws, light_blocks, object_bounds, forward_light_indices }
}

/// The per-instance layout every geometry pass reads alongside [`vertex_layout`]: the
/// object's transforms and its material/flags word straight from the objects buffer (the
/// draw's instance range is its objects). Read as vertex attributes, each vertex's object
/// data is a plain fetch on lavapipe; a storage-buffer read indexed by the instance was a
/// gather with bounds checks per vertex (about a third of the G-buffer pass).
pub fn instance_layout() -> wgpu::VertexBufferLayout<'static> {
    // world_from_object's columns at 3..6, normal_from_object's first three at 10..12 (the
    // fourth never reaches a normal), the material word at 13 (scene_data.wgsl `InstanceIn`).
    const ATTRIBUTES: [wgpu::VertexAttribute; 8] = [
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 0, shader_location: 3 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 16, shader_location: 4 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 32, shader_location: 5 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 48, shader_location: 6 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 64, shader_location: 10 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 80, shader_location: 11 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 96, shader_location: 12 },
        wgpu::VertexAttribute { format: wgpu::VertexFormat::Uint32x4, offset: 128, shader_location: 13 },
    ];
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<ObjectData>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    }
}

/// The vertex layout every geometry pass reads (scene::Vertex).
pub fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    // Locations 3..6 and 10..13 are the instance attributes (instance_layout); scene vertices
    // take 0..2 and 7..9.
    const ATTRIBUTES: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 7 => Float32x4, 8 => Float32x2, 9 => Unorm16x4
    ];
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<crate::scene::Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// Consecutive opaque draws of one mesh part and material on consecutive objects, as one
/// instanced draw each (the game scene's 422 objects are 72 draws: on a software rasterizer
/// each draw call has a fixed cost, on any GPU fewer calls are cheaper to record). The
/// bounding sphere grows to hold them all. Transparent draws stay one per object: they are
/// sorted back to front.
fn merge_instances(draws: Vec<Draw>) -> Vec<Draw> {
    let mut merged: Vec<Draw> = Vec::with_capacity(draws.len());
    for draw in draws {
        if let Some(last) = merged.last_mut()
            && !last.transparent
            && !draw.transparent
            && (last.chunk, last.first_index, last.index_count, last.base_vertex, last.material)
                == (draw.chunk, draw.first_index, draw.index_count, draw.base_vertex, draw.material)
            && (last.casts_shadow, last.textured, last.alpha_test, last.cull_back)
                == (draw.casts_shadow, draw.textured, draw.alpha_test, draw.cull_back)
            && draw.object == last.object + last.instances
        {
            last.instances += draw.instances;
            (last.center, last.radius) = enclosing_sphere((last.center, last.radius), (draw.center, draw.radius));
            continue;
        }
        merged.push(draw);
    }
    merged
}
