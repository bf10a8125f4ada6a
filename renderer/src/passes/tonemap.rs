//! Tone mapping + colour grading pass: reads the HDR target and writes the sRGB output
//! (exposure in EV, white balance, ACES-fitted / Reinhard / filmic / linear curve, saturation,
//! contrast, lift/gamma/gain). The math is in shaders/tonemap.wgsl and mirrored on the CPU by
//! `reference::tonemap`, which the tests compare against.

use crate::frame::FrameCtx;
use crate::gpu::GpuError;
use crate::layouts::Layouts;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};

pub struct TonemapPass {
    /// Specialised by the frame's tone-curve switches.
    pipeline: PipelineVariants,
}

impl TonemapPass {
    /// `format` is the output's format (sRGB, so the hardware encodes).
    pub fn new(device: &wgpu::Device, layouts: &Layouts, format: wgpu::TextureFormat) -> Result<TonemapPass, GpuError> {
        let module = shader::module(device, &shader::TONEMAP)?;
        let layout = Layouts::pipeline_layout(device, "tonemap", &[&layouts.frame, &layouts.hdr_input]);
        let pipeline = super::fullscreen_variants(
            device,
            &shader::TONEMAP,
            super::FullscreenDesc {
                label: "tonemap",
                layout,
                module,
                fragment_entry: "tonemap_fs",
                targets: vec![Some(format.into())],
                constants: Vec::new(),
            },
        )?;
        Ok(TonemapPass { pipeline })
    }

    /// Draw the next frames with the pipeline specialised for `switches` (None: the general pipeline).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.pipeline.select(switches);
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "tonemap";

    /// Exposure, the tone curve and the grade from `hdr_input` into the sRGB output.
    pub fn record(&self, ctx: &mut FrameCtx, hdr_input: &wgpu::BindGroup) {
        let timestamps = ctx.scope(Self::LABEL);
        ctx.fullscreen("tonemap", self.pipeline.pipeline(), &[(1, hdr_input)], &[&ctx.targets.output.view], timestamps);
    }
}
