//! One file per pass. Each pass is a struct with `new` (pipelines, and the targets it owns),
//! `resize` (what depends on a size or on the targets it binds, where it has any), `prepare`
//! (its uniforms, where it has its own) and `record(&self, &mut FrameCtx)`; the order they
//! run in is [`crate::frame`]'s. Fullscreen passes record through
//! [`crate::frame::FrameCtx::fullscreen`].

pub mod debug_view;
pub mod deferred_sun;
pub mod dof;
pub mod environment;
pub mod forward;
pub mod gbuffer;
pub mod lights;
pub mod shadow;
pub mod ssao;
pub mod tonemap;
pub mod transparent;

/// A bilinear sampler clamped at the edges, optionally a depth-comparison one (`compare`):
/// the shadow lookups' and the DoF composite's.
pub fn linear_clamp_sampler(
    device: &wgpu::Device,
    label: &str,
    compare: Option<wgpu::CompareFunction>,
) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare,
        ..Default::default()
    })
}

/// A fullscreen-triangle pipeline writing one colour target.
pub fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    fragment_entry: &str,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    fullscreen_pipeline_with(device, label, layout, module, fragment_entry, &[Some(format.into())], &[])
}

/// A full-screen pass's pipeline as [`fullscreen_variants`] builds each of its
/// specialisations.
pub struct FullscreenDesc {
    pub label: &'static str,
    pub layout: wgpu::PipelineLayout,
    pub module: wgpu::ShaderModule,
    pub fragment_entry: &'static str,
    pub targets: Vec<Option<wgpu::ColorTargetState>>,
    /// Constants every variant sets besides the shader switches (a blur's axis).
    pub constants: Vec<(&'static str, f64)>,
}

/// A full-screen pipeline specialised on the shader switches its `source` declares
/// ([`PipelineVariants`](crate::switches::PipelineVariants)): the general one now, each
/// specialisation when first used.
pub fn fullscreen_variants(
    device: &wgpu::Device,
    source: &crate::shader::Source,
    desc: FullscreenDesc,
) -> Result<crate::switches::PipelineVariants, crate::gpu::GpuError> {
    let build_device = device.clone();
    crate::switches::PipelineVariants::new(device, desc.label, source, move |switches| {
        let constants: Vec<(&str, f64)> = switches.iter().copied().chain(desc.constants.iter().copied()).collect();
        fullscreen_pipeline_with(
            &build_device,
            desc.label,
            &desc.layout,
            &desc.module,
            desc.fragment_entry,
            &desc.targets,
            &constants,
        )
    })
}

/// A fullscreen-triangle pipeline with any colour targets and pipeline-overridable constants.
pub fn fullscreen_pipeline_with(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    fragment_entry: &str,
    targets: &[Option<wgpu::ColorTargetState>],
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("fullscreen_vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A pipeline that draws the scene's meshes (`gpu_scene::vertex_layout`), double-sided
/// (imported files often have open or flipped meshes) unless `cull_back`.
pub struct ScenePipeline<'a> {
    pub label: &'a str,
    pub layout: &'a wgpu::PipelineLayout,
    pub module: &'a wgpu::ShaderModule,
    pub vertex_entry: &'a str,
    /// None: depth only, no fragment shader (the cheapest raster there is).
    pub fragment_entry: Option<&'a str>,
    /// The `TEXTURED` override (scene_data.wgsl) for both stages; None leaves the module's.
    pub textured: Option<bool>,
    /// The `ALPHA_TEST` override of the fragment stage, for modules that declare it.
    pub alpha_test: Option<bool>,
    pub depth_format: wgpu::TextureFormat,
    pub depth_write: bool,
    pub depth_compare: wgpu::CompareFunction,
    pub targets: &'a [Option<wgpu::ColorTargetState>],
    /// Cull back faces (counter-clockwise triangles are the front, as in glTF): for the
    /// draws of closed meshes, [`crate::gpu_scene::Draw::cull_back`].
    pub cull_back: bool,
}

/// Build a [`ScenePipeline`].
pub fn scene_pipeline(device: &wgpu::Device, p: &ScenePipeline) -> wgpu::RenderPipeline {
    let mut constants: Vec<(&str, f64)> = Vec::new();
    if let Some(textured) = p.textured {
        constants.push(("TEXTURED", f64::from(u8::from(textured))));
    }
    let vertex_constants = constants.clone();
    if let Some(alpha_test) = p.alpha_test {
        constants.push(("ALPHA_TEST", f64::from(u8::from(alpha_test))));
    }
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(p.label),
        layout: Some(p.layout),
        vertex: wgpu::VertexState {
            module: p.module,
            entry_point: Some(p.vertex_entry),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &vertex_constants,
                ..Default::default()
            },
            buffers: &[Some(crate::gpu_scene::vertex_layout()), Some(crate::gpu_scene::instance_layout())],
        },
        primitive: wgpu::PrimitiveState { cull_mode: p.cull_back.then_some(wgpu::Face::Back), ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: p.depth_format,
            depth_write_enabled: Some(p.depth_write),
            depth_compare: Some(p.depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: p.fragment_entry.map(|entry| wgpu::FragmentState {
            module: p.module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            targets: p.targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}
