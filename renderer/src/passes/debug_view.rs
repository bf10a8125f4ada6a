//! Debug view pass: replaces the output with a visualisation of one G-buffer channel, the
//! position-reconstruction error, the light-overlap heatmap (with its legend), the sun's
//! shadow term or the shadow map — or, with the data pipeline, writes the view's raw float
//! values to an RGBA32F target for EXR export and tests. See shaders/debug_view.wgsl.

use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::{color_attachment, fullscreen_pipeline};
use crate::shader;
use crate::targets::{OUTPUT_FORMAT, VIEW_DATA_FORMAT};

pub struct DebugViewPass {
    display: wgpu::RenderPipeline,
    data: wgpu::RenderPipeline,
}

impl DebugViewPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow_read: &wgpu::BindGroupLayout,
    ) -> Result<DebugViewPass, GpuError> {
        let module = shader::module(device, &shader::DEBUG_VIEW)?;
        let layout = Layouts::pipeline_layout(
            device,
            "debug view",
            &[&layouts.frame, &layouts.gbuffer_read, &layouts.debug, shadow_read],
        );
        let (display, data) = capture_errors(device, "creating the debug view pipelines", || {
            (
                fullscreen_pipeline(device, "debug display", &layout, &module, "debug_display_fs", OUTPUT_FORMAT),
                fullscreen_pipeline(device, "debug data", &layout, &module, "debug_data_fs", VIEW_DATA_FORMAT),
            )
        })?;
        Ok(DebugViewPass { display, data })
    }

    /// `raw_data`: write raw values (to the RGBA32F view-data target) instead of a picture.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::BindGroup,
        gbuffer: &wgpu::BindGroup,
        inputs: &wgpu::BindGroup,
        shadow_read: &wgpu::BindGroup,
        target: &wgpu::TextureView,
        raw_data: bool,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("debug view"),
            color_attachments: &[color_attachment(target, Some(wgpu::Color::BLACK))],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(if raw_data { &self.data } else { &self.display });
        pass.set_bind_group(0, frame, &[]);
        pass.set_bind_group(1, gbuffer, &[]);
        pass.set_bind_group(2, inputs, &[]);
        pass.set_bind_group(3, shadow_read, &[]);
        pass.draw(0..3, 0..1);
    }
}
