//! Ambient + sun pass: a fullscreen triangle that clears the HDR target and writes the
//! first lighting layer — ambient times the AO term, emissive, the sun through its shadow map
//! (PCF), and the sky where the G-buffer holds no geometry. It upsamples the SSAO term from
//! the AO-size targets itself (no full-size AO pass on the deferred path) and leaves in HDR
//! alpha the term the light volumes apply through their blend. See shaders/deferred_sun.wgsl.

use crate::frame::FrameCtx;
use crate::gpu::GpuError;
use crate::layouts::Layouts;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};
use crate::targets::HDR_FORMAT;

pub struct DeferredSunPass {
    /// Specialised by the frame's shadow, SSAO and ambient-specular switches.
    pipeline: PipelineVariants,
}

impl DeferredSunPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        ssao_term: &wgpu::BindGroupLayout,
        shadow_read: &wgpu::BindGroupLayout,
    ) -> Result<DeferredSunPass, GpuError> {
        let module = shader::module(device, &shader::DEFERRED_SUN)?;
        let layout = Layouts::pipeline_layout_with_gaps(
            device,
            "deferred sun",
            &[Some(&layouts.frame), Some(&layouts.gbuffer_read), Some(ssao_term), Some(shadow_read)],
        );
        let pipeline = super::fullscreen_variants(
            device,
            &shader::DEFERRED_SUN,
            super::FullscreenDesc {
                label: "deferred sun",
                layout,
                module,
                fragment_entry: "deferred_sun_fs",
                targets: vec![Some(HDR_FORMAT.into())],
                constants: Vec::new(),
            },
        )?;
        Ok(DeferredSunPass { pipeline })
    }

    /// Draw the next frames with the pipeline specialised for `switches` (None: the general pipeline).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.pipeline.select(switches);
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "ambient + sun";

    /// Ambient, AO and the shadowed sun over every pixel into HDR (which it starts afresh);
    /// `ssao_term` is [`crate::passes::ssao::SsaoPass::lighting_bind_group`].
    pub fn record(&self, ctx: &mut FrameCtx, ssao_term: &wgpu::BindGroup) {
        let timestamps = ctx.scope(Self::LABEL);
        let groups = [(1, &ctx.screen.gbuffer), (2, ssao_term), (3, ctx.shadow_read)];
        ctx.fullscreen("deferred sun", self.pipeline.pipeline(), &groups, &[&ctx.targets.hdr.view], timestamps);
    }
}
