//! Forward lighting pass, the reference path (`--path forward`) the talk's deferred
//! lighting is measured against (`lookdev bench --sweep lights=...`). It replaces the
//! deferred "ambient + sun" and "light volumes" passes: the sky is drawn fullscreen, then
//! every opaque object again over the G-buffer's z-buffer (depth test less-equal, no depth
//! write: the G-buffer pass is this path's depth pre-pass, whose linear depth, normals and
//! SSAO term the screen-space effects still read), each lit in one pass by the ambient
//! light, the sun and all local lights in its list (gpu_scene/lights.rs `forward_lights`: every
//! light whose range reaches the object's bounding sphere). Alpha-masked materials are cut
//! as in the G-buffer. Same material and lighting functions as the deferred passes; see
//! shaders/forward.wgsl. The heatmap's light-overlap count is the light volumes' and
//! stays empty on this path.

use crate::frame::FrameCtx;
use crate::frame::color_attachment;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::{Layouts, unfiltered_texture};
use crate::passes::shadow::ShadowPass;
use crate::passes::{ScenePipeline, fullscreen_pipeline, scene_pipeline};
use crate::shader;
use crate::targets::{DEPTH_FORMAT, HDR_FORMAT, ScreenTargets};

pub struct ForwardPass {
    sky: wgpu::RenderPipeline,
    /// One per (textured, alpha-tested) pair, as in the G-buffer pass.
    /// By [`super::gbuffer::variant`], as the G-buffer's.
    pipelines: [wgpu::RenderPipeline; 6],
    /// Group 3: the shadow-read bindings plus the screen's SSAO term.
    read_layout: wgpu::BindGroupLayout,
    read_bind_group: wgpu::BindGroup,
}

impl ForwardPass {
    /// Timestamp label.
    pub const LABEL: &'static str = "forward lighting";

    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow: &ShadowPass,
        targets: &ScreenTargets,
    ) -> Result<ForwardPass, GpuError> {
        let module = shader::module(device, &shader::FORWARD)?;
        let read_layout = ShadowPass::read_layout_plus(device, "forward read", unfiltered_texture());
        let layout = Layouts::pipeline_layout(
            device,
            "forward",
            &[&layouts.frame, &layouts.scene, &layouts.material, &read_layout],
        );
        // The sky reads the environment (group 3) for the background.
        let sky_layout = Layouts::pipeline_layout_with_gaps(
            device,
            "forward sky",
            &[Some(&layouts.frame), None, None, Some(&read_layout)],
        );
        let targets_hdr = [Some(HDR_FORMAT.into())];
        let (sky, pipelines) = capture_errors(device, "creating the forward pipelines", || {
            let pipeline = |v: (bool, bool, bool)| {
                let (textured, alpha_test, cull_back) = v;
                scene_pipeline(
                    device,
                    &ScenePipeline {
                        label: &super::gbuffer::variant_label("forward lighting", v),
                        layout: &layout,
                        module: &module,
                        vertex_entry: "scene_vs",
                        fragment_entry: Some("forward_fs"),
                        textured: Some(textured),
                        alpha_test: Some(alpha_test),
                        depth_format: DEPTH_FORMAT,
                        depth_write: false,
                        depth_compare: wgpu::CompareFunction::LessEqual,
                        targets: &targets_hdr,
                        cull_back,
                    },
                )
            };
            (
                fullscreen_pipeline(device, "forward sky", &sky_layout, &module, "forward_sky_fs", HDR_FORMAT),
                super::gbuffer::VARIANTS.map(pipeline),
            )
        })?;
        let read_bind_group = Self::read_group(device, &read_layout, shadow, targets);
        Ok(ForwardPass { sky, pipelines, read_layout, read_bind_group })
    }

    fn read_group(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        shadow: &ShadowPass,
        targets: &ScreenTargets,
    ) -> wgpu::BindGroup {
        let ao = wgpu::BindingResource::TextureView(&targets.gbuf_albedo.view);
        shadow.read_group_plus(device, "forward read", layout, ao)
    }

    /// Rebuild the group over new shadow maps or screen targets.
    pub fn resize(&mut self, device: &wgpu::Device, shadow: &ShadowPass, targets: &ScreenTargets) {
        self.read_bind_group = Self::read_group(device, &self.read_layout, shadow, targets);
    }

    /// The sky, then each opaque object front to back, lit by its lights, into HDR.
    pub fn record(&self, ctx: &mut FrameCtx) {
        let (targets, scene) = (ctx.targets, ctx.scene);
        let timestamps = ctx.span_begin(Self::LABEL);
        ctx.fullscreen("forward sky", &self.sky, &[(3, &self.read_bind_group)], &[&targets.hdr.view], timestamps);
        let timestamps = ctx.span_end(Self::LABEL);
        let mut pass = crate::frame::over_read_only_depth(
            ctx.encoder,
            "forward lighting",
            &[color_attachment(&targets.hdr.view, None)],
            &targets.depth.view,
            timestamps,
        );
        pass.set_bind_group(0, ctx.frame, &[]);
        pass.set_bind_group(3, &self.read_bind_group, &[]);
        let pipelines: Vec<&wgpu::RenderPipeline> = self.pipelines.iter().collect();
        let list = scene.opaque_front_to_back(ctx.input.camera.eye);
        let cull = ctx.cull_back_faces;
        scene.draw_visible_with(&mut pass, &list, ctx.frustum.as_ref(), &pipelines, |d| {
            super::gbuffer::variant(d, cull)
        });
    }
}
