//! Debug view pass: replaces the output with a visualisation of one G-buffer channel, the
//! position-reconstruction error, the light-overlap heatmap (with its legend), the sun's
//! shadow term or the shadow map — or, with the data pipeline, writes the view's raw float
//! values to an RGBA32F target for EXR export and tests. See shaders/debug_view.wgsl.

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::fullscreen_pipeline;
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

    /// Timestamp label.
    pub const LABEL: &'static str = "debug view";

    /// The frame's debug view into `target`; with `raw_data`, its raw values (into the
    /// RGBA32F view-data target) instead of a picture.
    pub fn record(&self, ctx: &mut FrameCtx, target: &wgpu::TextureView, raw_data: bool) {
        let timestamps = if raw_data { None } else { ctx.scope(Self::LABEL) };
        let groups = [(1, &ctx.screen.gbuffer), (2, &ctx.screen.debug), (3, ctx.shadow_read)];
        let pipeline = if raw_data { &self.data } else { &self.display };
        ctx.fullscreen("debug view", pipeline, &groups, &[target], timestamps);
    }
}
