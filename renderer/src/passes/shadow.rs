//! Sun shadow map pass: every opaque caster drawn depth-only from the sun's orthographic
//! view (fitted around the scene's bounding sphere, see `uniforms::sun_shadow_clip_from_world`).
//! The lighting passes compare against it with a comparison sampler and PCF.
//! The map is re-rendered only when the scene, the sun or the shadow settings change.

use crate::gpu::{GpuError, capture_errors};
use crate::gpu_scene::{GpuScene, vertex_layout};
use crate::layouts::Layouts;
use crate::shader;
use crate::targets::SHADOW_FORMAT;

pub struct ShadowPass {
    pipeline: wgpu::RenderPipeline,
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> Result<ShadowPass, GpuError> {
        let module = shader::module(device, "shadow", &[shader::SCENE_DATA, include_str!("../../shaders/shadow.wgsl")])?;
        let layout = Layouts::pipeline_layout(device, "shadow", &[&layouts.frame, &layouts.scene, &layouts.material]);
        let pipeline = capture_errors(device, "creating the shadow pipeline", || {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("shadow"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("shadow_vs"),
                    compilation_options: Default::default(),
                    buffers: &[Some(vertex_layout())],
                },
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: SHADOW_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("shadow_fs"),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: None,
            })
        })?;
        Ok(ShadowPass { pipeline })
    }

    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::BindGroup,
        scene: &GpuScene,
        shadow_map: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadow"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: shadow_map,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame, &[]);
        scene.draw_objects(&mut pass, true);
    }
}
