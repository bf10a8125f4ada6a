//! A [`Scene`] uploaded to the GPU: one vertex and one index buffer for all meshes, object
//! and material data in storage buffers (the draw's instance index picks the object), one
//! texture bind group per material, and the light volumes' per-instance data.

use glam::{Mat4, Vec3, Vec4};
use wgpu::util::DeviceExt;

use crate::layouts::Layouts;
use crate::scene::{AlphaMode, LocalLightKind, Scene};

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ObjectData {
    world_from_object: Mat4,
    normal_from_object: Mat4,
    material: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MaterialData {
    base_color: [f32; 4],
    specular_gloss: [f32; 4],
    params: [f32; 4],
}

/// One light volume instance (lights.wgsl's `LightInstance`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightInstance {
    pub position_range: Vec4,
    pub color: Vec4,
    pub direction_cos_outer: Vec4,
    pub spot: Vec4,
}

impl LightInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4];
}

/// One indexed draw of one object.
#[derive(Clone, Debug)]
pub struct Draw {
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: i32,
    pub object: u32,
    pub material: usize,
    pub casts_shadow: bool,
}

pub struct GpuScene {
    pub vertex_buffer: wgpu::Buffer,
    pub index_buffer: wgpu::Buffer,
    pub draws: Vec<Draw>,
    pub scene_bind_group: wgpu::BindGroup,
    pub material_bind_groups: Vec<wgpu::BindGroup>,
    pub point_lights: Option<wgpu::Buffer>,
    pub point_light_count: u32,
    pub spot_lights: Option<wgpu::Buffer>,
    pub spot_light_count: u32,
    pub bounds: (Vec3, Vec3),
}

fn upload_texture(device: &wgpu::Device, queue: &wgpu::Queue, label: &str, width: u32, height: u32, rgba8: &[u8]) -> wgpu::TextureView {
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        rgba8,
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

fn luminance(c: [f32; 3]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

impl GpuScene {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, layouts: &Layouts, scene: &Scene) -> GpuScene {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut mesh_ranges = Vec::new();
        for mesh in &scene.meshes {
            mesh_ranges.push((indices.len() as u32, mesh.indices.len() as u32, vertices.len() as i32));
            vertices.extend_from_slice(&mesh.vertices);
            indices.extend_from_slice(&mesh.indices);
        }
        if vertices.is_empty() {
            vertices.push(Default::default());
            indices.extend_from_slice(&[0, 0, 0]);
        }
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("scene vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("scene indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });

        let mut objects = Vec::new();
        let mut draws = Vec::new();
        for object in &scene.objects {
            let Some(&(first_index, index_count, base_vertex)) = mesh_ranges.get(object.mesh) else { continue };
            let material_index = object.material.min(scene.materials.len().saturating_sub(1));
            let opaque_caster = scene.materials.get(material_index).is_none_or(|m| m.alpha_mode != AlphaMode::Blend);
            draws.push(Draw {
                first_index,
                index_count,
                base_vertex,
                object: objects.len() as u32,
                material: material_index,
                casts_shadow: opaque_caster,
            });
            objects.push(ObjectData {
                world_from_object: object.world_from_object,
                normal_from_object: object.world_from_object.inverse().transpose(),
                material: [material_index as u32, 0, 0, 0],
            });
        }
        // Fewer material switches: group draws by material.
        draws.sort_by_key(|d| d.material);
        if objects.is_empty() {
            objects.push(ObjectData { world_from_object: Mat4::IDENTITY, normal_from_object: Mat4::IDENTITY, material: [0; 4] });
        }
        let mut materials: Vec<MaterialData> = scene
            .materials
            .iter()
            .map(|m| {
                let emissive = luminance(m.emissive) / luminance([m.base_color[0], m.base_color[1], m.base_color[2]]).max(1e-3);
                MaterialData {
                    base_color: m.base_color,
                    specular_gloss: [m.specular_color[0], m.specular_color[1], m.specular_color[2], m.gloss],
                    params: [emissive, m.alpha_cutoff, if m.alpha_mode == AlphaMode::Mask { 1.0 } else { 0.0 }, 0.0],
                }
            })
            .collect();
        if materials.is_empty() {
            materials.push(MaterialData { base_color: [0.8, 0.8, 0.8, 1.0], specular_gloss: [0.04, 0.04, 0.04, 0.3], params: [0.0; 4] });
        }
        let object_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("objects"),
            contents: bytemuck::cast_slice(&objects),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let material_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("materials"),
            contents: bytemuck::cast_slice(&materials),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let scene_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &layouts.scene,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: object_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: material_buffer.as_entire_binding() },
            ],
        });

        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("material"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let white = upload_texture(device, queue, "white", 1, 1, &[255, 255, 255, 255]);
        let textures: Vec<Option<wgpu::TextureView>> = scene
            .textures
            .iter()
            .map(|t| {
                (t.width > 0 && t.height > 0 && t.rgba8.len() == (t.width * t.height * 4) as usize)
                    .then(|| upload_texture(device, queue, &t.name, t.width, t.height, &t.rgba8))
            })
            .collect();
        let material_count = scene.materials.len().max(1);
        let material_bind_groups = (0..material_count)
            .map(|i| {
                let view = scene
                    .materials
                    .get(i)
                    .and_then(|m| m.base_color_texture)
                    .and_then(|t| textures.get(t).and_then(|v| v.as_ref()))
                    .unwrap_or(&white);
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("material"),
                    layout: &layouts.material,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(view) },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
                    ],
                })
            })
            .collect();

        let mut points = Vec::new();
        let mut spots = Vec::new();
        for light in &scene.lights {
            let color = (light.color * light.intensity_cd).extend(0.0);
            let position_range = light.position.extend(light.range_m.max(0.01));
            match light.kind {
                LocalLightKind::Point => points.push(LightInstance {
                    position_range,
                    color,
                    direction_cos_outer: Vec4::new(0.0, -1.0, 0.0, -2.0),
                    spot: Vec4::ZERO,
                }),
                LocalLightKind::Spot { inner_cone_rad, outer_cone_rad } => {
                    let outer = outer_cone_rad.clamp(0.001, 1.55);
                    let inner = inner_cone_rad.clamp(0.0, outer);
                    spots.push(LightInstance {
                        position_range,
                        color,
                        direction_cos_outer: light.direction.normalize_or(Vec3::NEG_Y).extend(outer.cos()),
                        spot: Vec4::new(inner.cos(), outer.tan(), 0.0, 0.0),
                    })
                }
            }
        }
        let instance_buffer = |label: &str, data: &[LightInstance]| {
            (!data.is_empty()).then(|| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytemuck::cast_slice(data),
                    usage: wgpu::BufferUsages::VERTEX,
                })
            })
        };
        GpuScene {
            vertex_buffer,
            index_buffer,
            draws,
            scene_bind_group,
            material_bind_groups,
            point_lights: instance_buffer("point lights", &points),
            point_light_count: points.len() as u32,
            spot_lights: instance_buffer("spot lights", &spots),
            spot_light_count: spots.len() as u32,
            bounds: scene.bounds(),
        }
    }

    /// Record every (opaque-caster, when `shadow_casters_only`) draw; groups 1 and 2 are set here.
    pub fn draw_objects(&self, pass: &mut wgpu::RenderPass<'_>, shadow_casters_only: bool) {
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.set_bind_group(1, &self.scene_bind_group, &[]);
        let mut bound_material = usize::MAX;
        for draw in &self.draws {
            if shadow_casters_only && !draw.casts_shadow {
                continue;
            }
            if draw.material != bound_material {
                pass.set_bind_group(2, &self.material_bind_groups[draw.material], &[]);
                bound_material = draw.material;
            }
            pass.draw_indexed(draw.first_index..draw.first_index + draw.index_count, draw.base_vertex, draw.object..draw.object + 1);
        }
    }
}

/// The vertex layout every geometry pass reads (scene::Vertex).
pub fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<crate::scene::Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}
