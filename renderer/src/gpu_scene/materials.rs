//! The materials on the GPU: each material's uniform block ([`MaterialData`], WGSL
//! `MaterialData`), its textures uploaded with their mips, and its bind group.

use super::buffer;
use crate::gpu_textures::{self, Samplers, TextureViews};
use crate::layouts::Layouts;
use crate::scene::{AlphaMode, Material, Scene, TextureSlot, UvTransform};

/// MaterialData's size: one material uniform block (the shader test checks the WGSL twin).
pub(crate) const MATERIAL_DATA_BYTES: usize = std::mem::size_of::<MaterialData>();

/// The texture slots of a material, in the order of the material bind group's textures and
/// `MaterialData::uv_rows` (scene_data.wgsl's SLOT_* constants).
const SLOTS: usize = 5;

/// WGSL `MaterialData` (scene_data.wgsl): one material's constants. Flags are 1 or 0.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct MaterialData {
    pub base_color: [f32; 4],
    /// rgb: specular colour, a: gloss.
    pub specular_gloss: [f32; 4],
    pub normal_scale: f32,
    pub alpha_cutoff: f32,
    /// 1 = alpha-tested (glTF MASK): cut where the base alpha is below the cutoff.
    pub alpha_tested: f32,
    pub occlusion_strength: f32,
    /// The filter colour of translucent shadows.
    pub filter_color: [f32; 3],
    pub double_sided: f32,
    pub metallic: f32,
    pub roughness: f32,
    /// 1 = glTF's metallic-roughness model (converted per pixel).
    pub metallic_roughness: f32,
    pub has_normal_map: f32,
    /// rgb: emitted radiance (times the emissive texture), a: unused.
    pub emissive: [f32; 4],
    /// Per slot, the two rows of its UV transform; row 0's w is the UV set (0 or 1).
    pub uv_rows: [[f32; 4]; 2 * SLOTS],
}

impl MaterialData {
    pub fn new(m: &Material) -> MaterialData {
        let filter = m.filter_color();
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        let slots = material_slots(m);
        let mut uv_rows = [[0.0; 4]; 2 * SLOTS];
        for (k, slot) in slots.iter().enumerate() {
            let (rows, set) = match slot {
                Some(slot) => (slot.transform.rows(), slot.tex_coord.min(1) as f32),
                None => (UvTransform::default().rows(), 0.0),
            };
            uv_rows[2 * k] = [rows[0][0], rows[0][1], rows[0][2], set];
            uv_rows[2 * k + 1] = [rows[1][0], rows[1][1], rows[1][2], 0.0];
        }
        MaterialData {
            base_color: m.base_color,
            specular_gloss: [m.specular_color[0], m.specular_color[1], m.specular_color[2], m.gloss],
            normal_scale: m.normal_scale,
            alpha_cutoff: m.alpha_cutoff,
            alpha_tested: flag(m.alpha_mode == AlphaMode::Mask),
            occlusion_strength: m.occlusion_strength,
            filter_color: [filter[0], filter[1], filter[2]],
            double_sided: flag(m.double_sided),
            metallic: m.metallic_roughness.map_or(0.0, |mr| mr.metallic),
            roughness: m.metallic_roughness.map_or(0.0, |mr| mr.roughness),
            metallic_roughness: flag(m.metallic_roughness.is_some()),
            has_normal_map: flag(m.normal_texture.is_some()),
            emissive: [m.emissive[0], m.emissive[1], m.emissive[2], 0.0],
            uv_rows,
        }
    }
}

/// A material's texture slots: base colour, metallic-roughness, normal, occlusion, emissive.
fn material_slots(m: &Material) -> [Option<TextureSlot>; SLOTS] {
    [
        m.base_color_texture,
        m.metallic_roughness.and_then(|mr| mr.texture),
        m.normal_texture,
        m.occlusion_texture,
        m.emissive_texture,
    ]
}

/// Whether `material` writes anything but the emissive target's clear value (no emission,
/// no baked occlusion) into the G-buffer: gbuffer.wgsl writes the emitted colour and
/// `material_occlusion`, which is 1 without an occlusion texture or at strength 0.
pub fn writes_emissive_target(material: &Material) -> bool {
    material.emissive != [0.0; 3] || (material.occlusion_texture.is_some() && material.occlusion_strength != 0.0)
}

/// Uploads every texture the materials use with its mip chain (built on all cores), and
/// returns the views (None for an image with no valid data) and their total size in bytes.
pub(super) fn upload_textures(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &Scene,
) -> (Vec<Option<TextureViews>>, u64) {
    // A texture is a colour where a material reads it as base colour or emissive.
    let mut srgb = vec![false; scene.textures.len()];
    for m in &scene.materials {
        for slot in [m.base_color_texture, m.emissive_texture].into_iter().flatten() {
            if let Some(flag) = srgb.get_mut(slot.texture) {
                *flag = true;
            }
        }
    }
    let valid = |t: &crate::scene::Texture| {
        t.width > 0 && t.height > 0 && t.rgba8.len() as u64 == t.width as u64 * t.height as u64 * 4
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(scene.textures.len().max(1));
    let chains: Vec<Option<Vec<u8>>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                let srgb = &srgb;
                s.spawn(move || {
                    (w..scene.textures.len())
                        .step_by(threads)
                        .map(|i| {
                            let t = &scene.textures[i];
                            (i, valid(t).then(|| gpu_textures::mip_chain(&t.rgba8, t.width, t.height, srgb[i])))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut chains: Vec<Option<Vec<u8>>> = vec![None; scene.textures.len()];
        for worker in workers {
            for (i, chain) in worker.join().unwrap_or_default() {
                chains[i] = chain;
            }
        }
        chains
    });
    let views: Vec<Option<TextureViews>> = scene
        .textures
        .iter()
        .zip(chains)
        .map(|(t, chain)| chain.map(|c| gpu_textures::upload_levels(device, queue, &t.name, t.width, t.height, &c)))
        .collect();
    let bytes = views.iter().flatten().map(|v| v.bytes).sum();
    (views, bytes)
}

/// Each material's bind group (its textures, sRGB views for the colour ones, its samplers and
/// its uniform block), with the GPU memory of the scene's textures and their mips, bytes.
pub(super) fn material_bind_groups(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layouts: &Layouts,
    scene: &Scene,
    materials: &[MaterialData],
) -> (Vec<wgpu::BindGroup>, u64) {
    let (textures, texture_bytes) = upload_textures(device, queue, scene);
    let white = gpu_textures::upload(device, queue, "white", 1, 1, &[255, 255, 255, 255], false);
    let mut samplers = Samplers::default();
    let material_count = scene.materials.len().max(1);
    // Each material's constants, one uniform block per `material_stride` bytes, bound by
    // its bind group (binding 10).
    let material_stride =
        (MATERIAL_DATA_BYTES as u64).next_multiple_of(u64::from(device.limits().min_uniform_buffer_offset_alignment));
    let mut material_bytes = vec![0u8; material_stride as usize * materials.len()];
    for (i, m) in materials.iter().enumerate() {
        let at = i * material_stride as usize;
        material_bytes[at..at + MATERIAL_DATA_BYTES].copy_from_slice(bytemuck::bytes_of(m));
    }
    let material_uniforms = buffer(device, "material uniforms", &material_bytes, wgpu::BufferUsages::UNIFORM);
    let material_bind_groups: Vec<wgpu::BindGroup> = (0..material_count)
        .map(|i| {
            let slots = scene.materials.get(i).map(material_slots).unwrap_or_default();
            // Base colour and emissive are colours (sRGB decoded); the others are data.
            let views: Vec<&wgpu::TextureView> = slots
                .iter()
                .enumerate()
                .map(|(k, slot)| {
                    let srgb = k == 0 || k == 4;
                    match slot.and_then(|s| textures.get(s.texture).and_then(|v| v.as_ref())) {
                        Some(v) if srgb => &v.srgb,
                        Some(v) => &v.linear,
                        None => &white.linear,
                    }
                })
                .collect();
            let sampler_objects: Vec<wgpu::Sampler> =
                slots.iter().map(|slot| samplers.get(device, slot.map(|s| s.sampler).unwrap_or_default())).collect();
            let mut entries: Vec<wgpu::BindGroupEntry> = views
                .iter()
                .enumerate()
                .map(|(k, view)| wgpu::BindGroupEntry {
                    binding: k as u32,
                    resource: wgpu::BindingResource::TextureView(view),
                })
                .collect();
            entries.extend(sampler_objects.iter().enumerate().map(|(k, sampler)| wgpu::BindGroupEntry {
                binding: (SLOTS + k) as u32,
                resource: wgpu::BindingResource::Sampler(sampler),
            }));
            let block = i.min(materials.len() - 1) as u64;
            entries.push(wgpu::BindGroupEntry {
                binding: 10,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &material_uniforms,
                    offset: block * material_stride,
                    size: wgpu::BufferSize::new(MATERIAL_DATA_BYTES as u64),
                }),
            });
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("material"),
                layout: &layouts.material,
                entries: &entries,
            })
        })
        .collect();
    (material_bind_groups, texture_bytes)
}
