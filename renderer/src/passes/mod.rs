//! One file per pass, in frame order. Each pass is a struct with `new` (pipelines) and
//! `record` (commands into an encoder); passes that read targets also take the bind groups
//! built from them in [`crate::Renderer`].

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

/// One fullscreen-triangle pass: `pipeline` with the frame uniforms as group 0 and `group`
/// as group 1, into `targets`.
#[allow(clippy::too_many_arguments)]
pub fn fullscreen_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    pipeline: &wgpu::RenderPipeline,
    frame: &wgpu::BindGroup,
    group: &wgpu::BindGroup,
    targets: &[Option<wgpu::RenderPassColorAttachment<'_>>],
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: targets,
        depth_stencil_attachment: None,
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, frame, &[]);
    pass.set_bind_group(1, group, &[]);
    pass.draw(0..3, 0..1);
}
