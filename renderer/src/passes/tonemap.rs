//! Tone mapping + colour grading pass: reads the HDR target and writes the sRGB output
//! (exposure in EV, white balance, ACES-fitted / Reinhard / filmic / linear curve, saturation,
//! contrast, lift/gamma/gain). The math is in shaders/tonemap.wgsl and mirrored on the CPU by
//! `reference::tonemap`, which the tests compare against.

use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::{color_attachment, fullscreen_pipeline};
use crate::shader;

pub struct TonemapPass {
    pipeline: wgpu::RenderPipeline,
}

impl TonemapPass {
    /// `format` is the output's format (sRGB, so the hardware encodes).
    pub fn new(device: &wgpu::Device, layouts: &Layouts, format: wgpu::TextureFormat) -> Result<TonemapPass, GpuError> {
        let module = shader::module(device, &shader::TONEMAP)?;
        let layout = Layouts::pipeline_layout(device, "tonemap", &[&layouts.frame, &layouts.hdr_input]);
        let pipeline = capture_errors(device, "creating the tone-mapping pipeline", || {
            fullscreen_pipeline(device, "tonemap", &layout, &module, "tonemap_fs", format)
        })?;
        Ok(TonemapPass { pipeline })
    }

    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::BindGroup,
        hdr_input: &wgpu::BindGroup,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("tonemap"),
            color_attachments: &[color_attachment(output, Some(wgpu::Color::BLACK))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame, &[]);
        pass.set_bind_group(1, hdr_input, &[]);
        pass.draw(0..3, 0..1);
    }
}
