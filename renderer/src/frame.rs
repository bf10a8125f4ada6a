//! One frame, as a list of passes in the talk's order. [`FramePasses::record`] below is the
//! frame: each step is one pass's `record(&self, &mut FrameCtx)`, guarded by whether its
//! stage runs this frame ([`Plan`]). ARCHITECTURE.md's frame list is written from it.
//!
//! Every pass has the same shape: `new(device, ...)` builds its pipelines (and the targets
//! and bind groups it owns), `resize` rebuilds what depends on the screen size, `prepare`
//! uploads its uniform from its own settings, and `record` adds its commands through the
//! [`FrameCtx`], which holds the encoder, the shared targets and their bind groups, the
//! frame's inputs and the timer. Timed passes name themselves with label constants they
//! own (`SsaoPass::BLUR`); [`FrameCtx::scope`] reserves the timestamps under that label.
//!
//! A frame can resume at a stage ([`crate::settings::Stage`]): the targets written by the
//! stages before it are kept from the last frame, and only the passes from that stage on
//! run again (an exposure edit runs the tone map alone).

use crate::gpu_scene::GpuScene;
use crate::passes::forward::RenderPath;
use crate::passes::{self, color_attachment};
use crate::settings::Stage;
use crate::targets::ScreenTargets;
use crate::timing::GpuTimer;
use crate::{DebugView, FrameInput};

/// Every pass of the frame, in frame order.
pub(crate) struct FramePasses {
    pub shadow: passes::shadow::ShadowPass,
    pub gbuffer: passes::gbuffer::GbufferPass,
    pub ssao: passes::ssao::SsaoPass,
    pub sun: passes::deferred_sun::DeferredSunPass,
    pub lights: passes::lights::LightsPass,
    pub forward: passes::forward::ForwardPass,
    pub transparent: passes::transparent::TransparentPass,
    pub dof: passes::dof::DofPass,
    pub tonemap: passes::tonemap::TonemapPass,
    pub debug: passes::debug_view::DebugViewPass,
}

/// Bind groups over the shared screen targets, rebuilt with them.
pub(crate) struct ScreenBindGroups {
    /// The G-buffer, read by the lighting passes and the debug view.
    pub gbuffer: wgpu::BindGroup,
    /// The HDR lighting target, the tone map's input when DoF does not run.
    pub hdr: wgpu::BindGroup,
    /// The kept DoF composite, for a frame that resumes after DoF (tone mapping only).
    pub dof_output: wgpu::BindGroup,
    /// Everything a debug view can show.
    pub debug: wgpu::BindGroup,
}

/// What one frame records: the stage it resumes at, the shadow maps to redraw, where the
/// last pass writes.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Plan {
    /// The stage the frame resumes at (the targets of earlier stages are kept from the last
    /// frame); None for a whole frame.
    pub resume: Option<Stage>,
    /// The shadow maps to redraw (they are out of date): the sun's, from its direction
    /// towards the sun, and the shadowed spot light's, from its direction towards the light.
    pub sun_shadow: Option<glam::Vec3>,
    pub spot_shadow: Option<glam::Vec3>,
    /// Write the debug view's raw values into the view-data target instead of the picture
    /// into the output.
    pub raw_view_data: bool,
    /// Deferred lighting, or the forward reference.
    pub path: RenderPath,
}

impl Plan {
    /// Whether the passes of `stage` run this frame.
    pub fn runs(&self, stage: Stage) -> bool {
        self.resume.is_none_or(|r| r <= stage)
    }
}

/// What a pass records with: the encoder, the shared targets and bind groups, the frame's
/// inputs, and the timer (when the frame is profiled).
pub struct FrameCtx<'a> {
    pub encoder: &'a mut wgpu::CommandEncoder,
    /// Group 0 of every pass: the frame uniforms.
    pub frame: &'a wgpu::BindGroup,
    pub scene: &'a GpuScene,
    pub targets: &'a ScreenTargets,
    pub(crate) screen: &'a ScreenBindGroups,
    /// Group 3 of the lighting passes: the shadow maps.
    pub shadow_read: &'a wgpu::BindGroup,
    pub input: FrameInput<'a>,
    /// The light whose reach the heatmap marks ([`crate::Renderer::set_light_focus`]).
    pub light_focus: Option<crate::gpu_scene::LightVolume>,
    /// The camera's view frustum: the G-buffer and forward passes leave out the objects
    /// wholly outside it (None: culling is off, [`crate::Renderer::set_culling`]).
    pub frustum: Option<crate::gpu_scene::Frustum>,
    /// The draws of closed meshes cull their back faces in the G-buffer, the forward path
    /// and the sun's shadow map ([`crate::Renderer::set_back_face_culling`]).
    pub cull_back_faces: bool,
    pub(crate) timer: Option<&'a GpuTimer>,
}

impl<'a> FrameCtx<'a> {
    /// Time one whole render pass as `label` (None when the frame is not profiled).
    pub fn scope(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'a>> {
        self.timer.and_then(|t| t.scope(label))
    }

    /// The first pass of a span timed together as `label`.
    pub fn span_begin(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'a>> {
        self.timer.and_then(|t| t.span_begin(label))
    }

    /// The last pass of the span `label`.
    pub fn span_end(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'a>> {
        self.timer.and_then(|t| t.span_end(label))
    }

    /// One fullscreen-triangle pass: `pipeline` with the frame uniforms as group 0 and
    /// `groups` at their indices, into `attachments`. The triangle covers every pixel, so
    /// the attachments load rather than clear.
    pub fn fullscreen(
        &mut self,
        label: &str,
        pipeline: &wgpu::RenderPipeline,
        groups: &[(u32, &wgpu::BindGroup)],
        attachments: &[&wgpu::TextureView],
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let attachments: Vec<_> = attachments.iter().map(|view| color_attachment(view, None)).collect();
        let mut pass = self.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &attachments,
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, self.frame, &[]);
        for (index, group) in groups {
            pass.set_bind_group(*index, *group, &[]);
        }
        pass.draw(0..3, 0..1);
    }

    /// Copy the whole linear-depth target from `from` to `to` (the opaque depth kept before
    /// the transparencies write theirs, and put back for a frame that resumes after it).
    fn copy_linear_depth(&mut self, from: &wgpu::Texture, to: &wgpu::Texture) {
        self.encoder.copy_texture_to_texture(from.as_image_copy(), to.as_image_copy(), from.size());
    }
}

/// Whether a frame of `input` runs the depth-of-field passes: DoF is on and the view shows them.
pub(crate) fn runs_dof(input: &FrameInput) -> bool {
    input.look.dof.enabled && input.view.uses_dof()
}

impl FramePasses {
    /// Record one frame: the talk's passes in order, each only when its stage runs.
    pub fn record(&self, ctx: &mut FrameCtx, plan: &Plan) {
        if let Some(timer) = ctx.timer {
            timer.begin_frame();
        }
        let (input, scene, targets, screen) = (ctx.input, ctx.scene, ctx.targets, ctx.screen);
        let view = input.view;
        // Transparencies that write the depth map change the linear depth after lighting;
        // the opaque depth is kept for a frame that resumes between the two.
        let depth_writing = scene.transparent.iter().any(|&i| scene.draws[i].writes_depth_map);
        let has_transparent = !scene.transparent.is_empty();

        // 1. Shadow maps of the sun and the shadowed spot: opaque depth, translucent depth
        //    and translucent colour (cached: only when out of date).
        if plan.runs(Stage::Shadows) {
            self.shadow.record(ctx, plan.sun_shadow, plan.spot_shadow);
        }
        // 2. The G-buffer MRT: linear depth, normal, albedo, specular, emissive.
        if plan.runs(Stage::GBuffer) {
            self.gbuffer.record(ctx);
        } else if depth_writing && plan.runs(Stage::Transparent) {
            ctx.copy_linear_depth(&targets.gbuf_depth_opaque.texture, &targets.gbuf_depth.texture);
        }
        // 3. SSAO at AO size (and its brute-force reference view). The deferred ambient +
        //    sun pass upsamples the term itself; the forward path and the `ssao` view read
        //    it upsampled into the G-buffer's albedo alpha.
        if input.look.ssao.enabled && plan.runs(Stage::Ssao) {
            self.ssao.record(ctx, plan.path == RenderPath::Forward || view == DebugView::Ssao);
        }
        if view == DebugView::SsaoReference && plan.runs(Stage::GBuffer) {
            self.ssao.record_reference(ctx);
        }
        // 4. Lighting into HDR: ambient + sun fullscreen, then the local lights' volumes; on
        //    the forward path instead, each object lit by all of its lights.
        if plan.runs(Stage::Lighting) {
            match plan.path {
                RenderPath::Deferred => {
                    let (_, _, blur_passes) = input.look.ssao.effective();
                    self.sun.record(ctx, self.ssao.lighting_bind_group(blur_passes));
                    self.lights.record(ctx);
                }
                RenderPath::Forward => self.forward.record(ctx),
            }
        }
        // 5. Transparent objects, back to front, lit in a forward pass.
        if has_transparent && depth_writing && plan.runs(Stage::GBuffer) {
            ctx.copy_linear_depth(&targets.gbuf_depth.texture, &targets.gbuf_depth_opaque.texture);
        }
        if has_transparent && plan.runs(Stage::Transparent) {
            self.transparent.record(ctx);
        }
        // 6. Depth of field on the HDR image; for the final image its composite also tone-maps
        //    into the output (one full-size pass fewer) and keeps its HDR composite.
        let dof = runs_dof(&input);
        let fused = dof && view.is_tonemapped() && !plan.raw_view_data;
        if dof && plan.runs(Stage::Dof) {
            self.dof.record(ctx, fused.then_some(&targets.output.view));
        }
        // 7. The output: tone map + grade, or a debug view, or a debug view's raw values.
        if plan.raw_view_data {
            self.debug.record(ctx, &targets.view_data.view, true);
        } else if fused && plan.runs(Stage::Dof) {
            // Already written by the DoF composite.
        } else if view.is_tonemapped() {
            // Resumed after a fused DoF composite, the composite the last frame kept.
            let hdr = if fused { &screen.dof_output } else { &screen.hdr };
            self.tonemap.record(ctx, hdr);
        } else {
            self.debug.record(ctx, &targets.output.view, false);
        }
        if let Some(timer) = ctx.timer {
            timer.resolve(ctx.encoder);
        }
    }
}
