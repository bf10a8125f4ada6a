//! One file per pass. Each pass is a struct with `new` (pipelines, and the targets it owns),
//! `prepare` (its uniforms, where it has its own) and `record(&self, &mut FrameCtx)`; the
//! order they run in is [`crate::frame`]'s. Fullscreen passes record through
//! [`crate::frame::FrameCtx::fullscreen`].

pub mod debug_view;
pub mod deferred_sun;
pub mod dof;
pub mod gbuffer;
pub mod lights;
pub mod shadow;
pub mod ssao;
pub mod tonemap;
pub mod transparent;

/// The pipeline-overridable constant that picks a material pass's textured or untextured
/// variant (`TEXTURED` in shaders/scene_data.wgsl).
pub fn textured_constant(textured: bool) -> [(&'static str, f64); 1] {
    [("TEXTURED", if textured { 1.0 } else { 0.0 })]
}

/// Colour attachment that clears to `clear` or loads.
pub fn color_attachment(
    view: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
            store: wgpu::StoreOp::Store,
        },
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
