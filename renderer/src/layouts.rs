//! Bind group layouts shared between passes. Group 0 is always the frame uniforms; geometry
//! passes use [`Layouts::scene`] (objects + materials) and [`Layouts::material`] (texture);
//! screen-space passes use [`Layouts::gbuffer_read`].

pub struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub scene: wgpu::BindGroupLayout,
    pub material: wgpu::BindGroupLayout,
    pub gbuffer_read: wgpu::BindGroupLayout,
    pub hdr_input: wgpu::BindGroupLayout,
    pub debug: wgpu::BindGroupLayout,
    /// The tone map's creative 3D LUT (passes/tonemap.rs `CreativeLut`): the table and its
    /// trilinear sampler, group 2 of the tone-map pass and the fused DoF composite.
    pub creative_lut: wgpu::BindGroupLayout,
}

const VF: wgpu::ShaderStages = wgpu::ShaderStages::VERTEX_FRAGMENT;
const F: wgpu::ShaderStages = wgpu::ShaderStages::FRAGMENT;

fn entry(binding: u32, visibility: wgpu::ShaderStages, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility, ty, count: None }
}

/// A texture read with textureLoad (float, not filtered).
pub fn unfiltered_texture() -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Float { filterable: false },
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

/// A uniform buffer (a frame's or an effect's uniform block).
pub fn uniform_buffer() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

/// An unsigned-integer texture (the packed AO-size SSAO texels).
pub fn uint_texture() -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Uint,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

pub fn depth_texture() -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Depth,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

fn storage() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Layouts {
        let layout = |label: &str, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
        };
        Layouts {
            frame: layout("frame", &[entry(0, VF, uniform_buffer())]),
            scene: layout(
                "scene",
                // Objects, lights, the forward path's light lists (materials are per draw, in
                // the material group).
                &[entry(0, VF, storage()), entry(2, VF, storage()), entry(4, VF, storage())],
            ),
            // Base colour, metallic-roughness, normal, occlusion, emissive (gpu_scene/materials.rs
            // `material_slots`), then one sampler per texture (glTF samplers are per texture).
            // ... and at binding 10 the material's constants (scene_data.wgsl `MaterialData`)
            // as a uniform block: the vertex stages read it with constant indices, a plain
            // load where a storage-buffer read per vertex is a gather on lavapipe.
            material: layout(
                "material",
                &(0..11)
                    .map(|binding| {
                        if binding == 10 {
                            return entry(binding, VF, uniform_buffer());
                        }
                        let ty = if binding < 5 {
                            wgpu::BindingType::Texture {
                                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                                view_dimension: wgpu::TextureViewDimension::D2,
                                multisampled: false,
                            }
                        } else {
                            wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)
                        };
                        entry(binding, F, ty)
                    })
                    .collect::<Vec<_>>(),
            ),
            gbuffer_read: layout(
                "gbuffer read",
                &[
                    entry(0, F, unfiltered_texture()),
                    entry(1, F, unfiltered_texture()),
                    entry(2, F, unfiltered_texture()),
                    entry(3, F, unfiltered_texture()),
                    // Emissive colour (rgb) and the material's baked occlusion (a).
                    entry(4, F, unfiltered_texture()),
                ],
            ),
            hdr_input: layout("hdr input", &[entry(0, F, unfiltered_texture())]),
            debug: layout(
                "debug view inputs",
                &[
                    entry(0, F, unfiltered_texture()),
                    entry(1, F, unfiltered_texture()),
                    entry(2, F, depth_texture()),
                    // The SSAO texels before and after the blur, the brute-force reference.
                    entry(3, F, uint_texture()),
                    entry(4, F, uint_texture()),
                    entry(5, F, unfiltered_texture()),
                    // Depth of field: its uniform block (for the CoC), blurred CoC / depth
                    // maps, the DoF image.
                    entry(6, F, uniform_buffer()),
                    entry(7, F, unfiltered_texture()),
                    entry(8, F, unfiltered_texture()),
                    // The look volumes' shapes (volume_shapes.rs `VolumeShapesUniform`).
                    entry(9, F, uniform_buffer()),
                ],
            ),
            creative_lut: layout(
                "creative lut",
                &[
                    entry(
                        0,
                        F,
                        wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: true },
                            view_dimension: wgpu::TextureViewDimension::D3,
                            multisampled: false,
                        },
                    ),
                    entry(1, F, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
                ],
            ),
        }
    }

    /// A pipeline layout over these groups, in order.
    pub fn pipeline_layout(
        device: &wgpu::Device,
        label: &str,
        groups: &[&wgpu::BindGroupLayout],
    ) -> wgpu::PipelineLayout {
        let groups: Vec<Option<&wgpu::BindGroupLayout>> = groups.iter().map(|g| Some(*g)).collect();
        Self::pipeline_layout_with_gaps(device, label, &groups)
    }

    /// A pipeline layout where some group indices are unused (None).
    pub fn pipeline_layout_with_gaps(
        device: &wgpu::Device,
        label: &str,
        groups: &[Option<&wgpu::BindGroupLayout>],
    ) -> wgpu::PipelineLayout {
        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: groups,
            immediate_size: 0,
        })
    }
}
