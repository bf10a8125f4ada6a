//! Tone mapping + colour grading pass: reads the HDR target and writes the sRGB output
//! (exposure in EV, white balance, ACES-fitted / Reinhard / filmic / linear curve, saturation,
//! contrast, lift/gamma/gain). The math is in shaders/tonemap.wgsl and mirrored on the CPU by
//! `reference::tonemap`, which the tests compare against.

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::fullscreen_pipeline;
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

    /// Timestamp label.
    pub const LABEL: &'static str = "tonemap";

    /// Exposure, the tone curve and the grade from `hdr_input` into the sRGB output.
    pub fn record(&self, ctx: &mut FrameCtx, hdr_input: &wgpu::BindGroup) {
        let timestamps = ctx.scope(Self::LABEL);
        ctx.fullscreen("tonemap", &self.pipeline, &[(1, hdr_input)], &[&ctx.targets.output.view], timestamps);
    }
}
