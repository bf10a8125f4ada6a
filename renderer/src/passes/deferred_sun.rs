//! Ambient + sun pass: a fullscreen triangle that clears the HDR target and writes the
//! first lighting layer — ambient times the AO term, emissive, the sun through its shadow map
//! (PCF), and the sky where the G-buffer holds no geometry. See shaders/deferred_sun.wgsl.

use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::{color_attachment, fullscreen_pipeline};
use crate::shader;
use crate::targets::HDR_FORMAT;

pub struct DeferredSunPass {
    pipeline: wgpu::RenderPipeline,
}

impl DeferredSunPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow_read: &wgpu::BindGroupLayout,
    ) -> Result<DeferredSunPass, GpuError> {
        let module = shader::module(device, &shader::DEFERRED_SUN)?;
        let layout = Layouts::pipeline_layout_with_gaps(
            device,
            "deferred sun",
            &[Some(&layouts.frame), Some(&layouts.gbuffer_read), None, Some(shadow_read)],
        );
        let pipeline = capture_errors(device, "creating the sun pipeline", || {
            fullscreen_pipeline(device, "deferred sun", &layout, &module, "deferred_sun_fs", HDR_FORMAT)
        })?;
        Ok(DeferredSunPass { pipeline })
    }

    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::BindGroup,
        gbuffer: &wgpu::BindGroup,
        shadow_read: &wgpu::BindGroup,
        hdr: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("deferred sun"),
            color_attachments: &[color_attachment(hdr, Some(wgpu::Color::BLACK))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame, &[]);
        pass.set_bind_group(1, gbuffer, &[]);
        pass.set_bind_group(3, shadow_read, &[]);
        pass.draw(0..3, 0..1);
    }
}
