//! Ambient + sun pass: a fullscreen triangle that clears the HDR target and writes the
//! first lighting layer — ambient times the AO term, emissive, the sun through its shadow map
//! (PCF), and the sky where the G-buffer holds no geometry. It upsamples the SSAO term from
//! the AO-size targets itself (no full-size AO pass on the deferred path) and leaves in HDR
//! alpha the term the light volumes apply through their blend. See shaders/deferred_sun.wgsl.

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::fullscreen_pipeline;
use crate::shader;
use crate::targets::HDR_FORMAT;

pub struct DeferredSunPass {
    pipeline: wgpu::RenderPipeline,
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
        let pipeline = capture_errors(device, "creating the sun pipeline", || {
            fullscreen_pipeline(device, "deferred sun", &layout, &module, "deferred_sun_fs", HDR_FORMAT)
        })?;
        Ok(DeferredSunPass { pipeline })
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "ambient + sun";

    /// Ambient, AO and the shadowed sun over every pixel into HDR (which it starts afresh);
    /// `ssao_term` is [`crate::passes::ssao::SsaoPass::lighting_bind_group`].
    pub fn record(&self, ctx: &mut FrameCtx, ssao_term: &wgpu::BindGroup) {
        let timestamps = ctx.scope(Self::LABEL);
        let groups = [(1, &ctx.screen.gbuffer), (2, ssao_term), (3, ctx.shadow_read)];
        ctx.fullscreen("deferred sun", &self.pipeline, &groups, &[&ctx.targets.hdr.view], timestamps);
    }
}
