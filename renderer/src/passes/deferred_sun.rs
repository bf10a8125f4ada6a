//! Ambient + sun pass: a fullscreen triangle that clears the HDR target and writes the
//! first lighting layer — ambient times the AO term, emissive, the sun through its shadow map
//! (PCF), and the sky where the G-buffer holds no geometry. It upsamples the SSAO term from
//! the AO-size targets itself (no full-size AO pass on the deferred path) and leaves in HDR
//! alpha the term the light volumes apply through their blend. With an environment the
//! ambient light is the environment's, and its background is a second triangle at the far
//! plane, depth-tested against the G-buffer's z-buffer so that only the pixels no geometry
//! covers read it. See shaders/deferred_sun.wgsl.

use crate::frame::FrameCtx;
use crate::gpu::GpuError;
use crate::layouts::Layouts;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT};

pub struct DeferredSunPass {
    /// Specialised by the frame's shadow, SSAO, ambient-specular and environment switches.
    pipeline: PipelineVariants,
    /// The environment's background over the sky pixels (depth equal to the far plane).
    background: wgpu::RenderPipeline,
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
        let background = crate::gpu::capture_errors(device, "creating the environment background pipeline", || {
            Self::background_pipeline(device, layouts, shadow_read, &module)
        })?;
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
        Ok(DeferredSunPass { pipeline, background })
    }

    fn background_pipeline(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow_read: &wgpu::BindGroupLayout,
        module: &wgpu::ShaderModule,
    ) -> wgpu::RenderPipeline {
        let layout = Layouts::pipeline_layout_with_gaps(
            device,
            "environment background",
            &[Some(&layouts.frame), None, None, Some(shadow_read)],
        );
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("environment background"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("environment_background_vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Equal),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some("environment_background_fs"),
                compilation_options: Default::default(),
                targets: &[Some(HDR_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// Draw the next frames with the pipeline specialised for `switches` (None: the general pipeline).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.pipeline.select(switches);
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "ambient + sun";

    /// Ambient, AO and the shadowed sun over every pixel into HDR (which it starts afresh),
    /// then, with an `environment` lighting the frame, its background over the sky;
    /// `ssao_term` is [`crate::passes::ssao::SsaoPass::lighting_bind_group`].
    pub fn record(&self, ctx: &mut FrameCtx, ssao_term: &wgpu::BindGroup, environment: bool) {
        let timestamps = if environment { ctx.span_begin(Self::LABEL) } else { ctx.scope(Self::LABEL) };
        let groups = [(1, &ctx.screen.gbuffer), (2, ssao_term), (3, ctx.shadow_read)];
        ctx.fullscreen("deferred sun", self.pipeline.pipeline(), &groups, &[&ctx.targets.hdr.view], timestamps);
        if !environment {
            return;
        }
        let timestamps = ctx.span_end(Self::LABEL);
        let targets = ctx.targets;
        let mut pass = crate::frame::over_read_only_depth(
            ctx.encoder,
            "environment background",
            &[crate::frame::color_attachment(&targets.hdr.view, None)],
            &targets.depth.view,
            timestamps,
        );
        pass.set_pipeline(&self.background);
        pass.set_bind_group(0, ctx.frame, &[]);
        pass.set_bind_group(3, ctx.shadow_read, &[]);
        pass.draw(0..3, 0..1);
    }
}
