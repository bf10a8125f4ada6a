//! One frame, as a list of passes in the talk's order. `FramePasses::prepare` sets the
//! frame up and `FramePasses::record` records it, both in the same numbered steps: step N
//! of `prepare` readies what step N of `record` draws with. ARCHITECTURE.md's frame list is
//! written from them.
//!
//! Every pass has the same shape: `new(device, ...)` builds its pipelines (and the targets
//! and bind groups it owns), `resize` rebuilds what depends on a size (the screen's, the AO
//! resolution, the shadow maps') or on the targets it binds, `prepare` uploads its uniform
//! from its own settings, and `record` adds its commands through the [`FrameCtx`], which
//! holds the encoder, the shared targets and their bind groups, the frame's inputs and the
//! timer. Passes drawn with pipelines specialised on the frame's uniforms choose them with
//! `specialise` in `prepare`. Timed passes name themselves with label constants they own
//! (`SsaoPass::BLUR`); [`FrameCtx::scope`] reserves the timestamps under that label.
//!
//! A frame can resume at a stage ([`crate::settings::Stage`]): the targets written by the
//! stages before it are kept from the last frame, and only the passes from that stage on
//! run again (an exposure edit runs the tone map alone).

use glam::Mat4;

use crate::gpu::GpuError;
use crate::gpu_scene::GpuScene;
use crate::layouts::Layouts;
use crate::passes;
use crate::scene::{Camera, Scene, Sun};
use crate::settings::{LookSettings, Stage};
use crate::switches::ShaderSwitches;
use crate::targets::{self, ScreenTargets};
use crate::timing::GpuTimer;
use crate::uniforms::{self, FrameParams, FrameUniforms};
use crate::views::DebugView;

/// What one frame needs besides the scene.
#[derive(Clone, Copy, Debug)]
pub struct FrameInput<'a> {
    pub camera: &'a Camera,
    pub look: &'a LookSettings,
    pub view: DebugView,
}

/// Which lighting path a frame takes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RenderPath {
    /// The talk's deferred lighting: the G-buffer, then a fullscreen sun pass and one
    /// volume per local light.
    #[default]
    Deferred,
    /// The forward reference: each object lit by every light that reaches it.
    Forward,
}

impl RenderPath {
    pub const ALL: [RenderPath; 2] = [RenderPath::Deferred, RenderPath::Forward];

    /// The command-line name (`--path`).
    pub fn name(self) -> &'static str {
        match self {
            RenderPath::Deferred => "deferred",
            RenderPath::Forward => "forward",
        }
    }
}

/// Every pass of the frame, in frame order, with the bind groups they share.
pub(crate) struct FramePasses {
    /// The environment's prefiltered maps (run when what they hold changes, not per frame).
    pub environment: passes::environment::EnvironmentPass,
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
    /// The frame uniforms ([`FrameUniforms`]), written by [`FramePasses::prepare`], and
    /// group 0 of every pass over them.
    frame_uniforms: wgpu::Buffer,
    pub frame_bind_group: wgpu::BindGroup,
    /// Bind groups over the screen targets and the SSAO and DoF passes' own.
    pub screen: ScreenBindGroups,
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

impl ScreenBindGroups {
    fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        targets: &ScreenTargets,
        ssao: &passes::ssao::SsaoPass,
        dof: &passes::dof::DofPass,
        debug: &passes::debug_view::DebugViewPass,
    ) -> ScreenBindGroups {
        fn entries<'a>(views: &[&'a wgpu::TextureView]) -> Vec<wgpu::BindGroupEntry<'a>> {
            views
                .iter()
                .enumerate()
                .map(|(i, v)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: wgpu::BindingResource::TextureView(v),
                })
                .collect()
        }
        let gbuffer_entries = entries(&[
            &targets.gbuf_depth.view,
            &targets.gbuf_normal.view,
            &targets.gbuf_albedo.view,
            &targets.gbuf_specular.view,
            &targets.gbuf_emissive.view,
        ]);
        let mut debug_entries = entries(&[
            &targets.light_count.view,
            &targets.hdr.view,
            &targets.depth.view,
            &ssao.targets.raw.view,
            &ssao.targets.pong.view,
            &ssao.targets.reference.view,
        ]);
        debug_entries.push(wgpu::BindGroupEntry { binding: 6, resource: dof.uniforms.as_entire_binding() });
        for (binding, view) in [(7, &dof.targets.blurred_coc_depth.view), (8, &dof.targets.output.view)] {
            debug_entries.push(wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(view) });
        }
        debug_entries
            .push(wgpu::BindGroupEntry { binding: 9, resource: debug.volume_shapes_buffer().as_entire_binding() });
        let group = |label: &str, layout: &wgpu::BindGroupLayout, entries: &[wgpu::BindGroupEntry]| {
            device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries })
        };
        ScreenBindGroups {
            gbuffer: group("gbuffer read", &layouts.gbuffer_read, &gbuffer_entries),
            hdr: group("hdr input", &layouts.hdr_input, &entries(&[&targets.hdr.view])),
            dof_output: group(
                "dof output as tone-mapping input",
                &layouts.hdr_input,
                &entries(&[&dof.targets.output.view]),
            ),
            debug: group("debug inputs", &layouts.debug, &debug_entries),
        }
    }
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

/// What [`FramePasses::prepare`] sets a frame up from.
pub(crate) struct FrameSetup<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    pub layouts: &'a Layouts,
    pub input: FrameInput<'a>,
    pub scene: &'a Scene,
    pub gpu_scene: &'a GpuScene,
    pub targets: &'a ScreenTargets,
    /// The sun that lights the frame ([`crate::Renderer::frame_sun`]).
    pub sun: Option<&'a Sun>,
    /// The shadowed spot light: its index, clip_from_world and texel size at 1 m
    /// ([`passes::shadow::shadowed_spot`]).
    pub spot: Option<(usize, Mat4, f32)>,
    /// A light is focused: the heatmap marks where it reaches.
    pub light_focus: bool,
    /// Draw with pipelines specialised on the frame's uniforms ([`crate::Renderer::set_specialised`]).
    pub specialise: bool,
    /// The frame writes the debug view's raw values ([`Plan::raw_view_data`]).
    pub raw_view_data: bool,
}

/// What [`FramePasses::prepare`] changed that the renderer keeps track of.
pub(crate) struct Prepared {
    /// The sun's shadow maps were reallocated for a new size: they hold nothing.
    pub shadow_maps_reallocated: bool,
    /// The switches the frame's pipelines are specialised for (None: the general ones).
    pub switches: Option<ShaderSwitches>,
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

/// A colour attachment that clears to `clear`, or loads (None).
pub fn color_attachment(
    view: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
            store: wgpu::StoreOp::Store,
        },
    })
}

/// A render pass drawing into `colors` (each loaded or cleared as its attachment says) over
/// `depth` as a read-only z-buffer: the depth test without writes, as the light volumes,
/// the forward path, the transparencies and the translucent shadow colour draw.
pub fn over_read_only_depth<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    label: &str,
    colors: &[Option<wgpu::RenderPassColorAttachment<'_>>],
    depth: &wgpu::TextureView,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: colors,
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: None,
            stencil_ops: None,
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Whether a frame of `input` runs the depth-of-field passes: DoF is on and the view shows them.
pub(crate) fn runs_dof(input: &FrameInput) -> bool {
    input.look.dof.enabled && input.view.uses_dof()
}

impl FramePasses {
    /// Every pass's pipelines, for `targets` and an uploaded (empty) `scene`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        targets: &ScreenTargets,
        scene: &GpuScene,
    ) -> Result<FramePasses, GpuError> {
        let depth_clamp = device.features().contains(wgpu::Features::DEPTH_CLIP_CONTROL);
        let environment = passes::environment::EnvironmentPass::new(device);
        let shadow_map_size = LookSettings::default().lighting.shadow_map_size;
        let shadow = passes::shadow::ShadowPass::new(device, layouts, shadow_map_size, environment.bindings().clone())?;
        let shadow_read = shadow.read_layout();
        let ssao = passes::ssao::SsaoPass::new(device, queue, layouts, targets)?;
        let dof = passes::dof::DofPass::new(device, queue, layouts, targets)?;
        let frame_uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layouts.frame,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: frame_uniforms.as_entire_binding() }],
        });
        let debug = passes::debug_view::DebugViewPass::new(device, layouts, shadow_read)?;
        Ok(FramePasses {
            gbuffer: passes::gbuffer::GbufferPass::new(device, layouts)?,
            sun: passes::deferred_sun::DeferredSunPass::new(device, layouts, &ssao.lighting_layout, shadow_read)?,
            lights: passes::lights::LightsPass::new(device, layouts, shadow_read, depth_clamp)?,
            forward: passes::forward::ForwardPass::new(device, layouts, &shadow, targets)?,
            transparent: passes::transparent::TransparentPass::new(device, layouts, &shadow, scene)?,
            tonemap: passes::tonemap::TonemapPass::new(device, queue, layouts, targets::OUTPUT_FORMAT)?,
            screen: ScreenBindGroups::new(device, layouts, targets, &ssao, &dof, &debug),
            debug,
            frame_uniforms,
            frame_bind_group,
            environment,
            shadow,
            ssao,
            dof,
        })
    }

    /// Rebuild what depends on the screen targets, which were rebuilt at a new size.
    pub fn resize(&mut self, device: &wgpu::Device, layouts: &Layouts, targets: &ScreenTargets) {
        // At a new size the AO targets are always rebuilt (and rebound to the new targets).
        let full_resolution = self.ssao.targets.ratio == 1;
        self.ssao.resize(device, targets, full_resolution);
        self.forward.resize(device, &self.shadow, targets);
        self.dof.resize(device, targets);
        self.screen = ScreenBindGroups::new(device, layouts, targets, &self.ssao, &self.dof, &self.debug);
    }

    /// Set up one frame before [`FramePasses::record`]: the frame uniforms, then, step by
    /// step in the same order, what each pass draws with (sizes, its own uniforms, the
    /// pipelines specialised for this frame's switches).
    pub fn prepare(&mut self, s: &FrameSetup) -> Prepared {
        let (device, queue, input, scene) = (s.device, s.queue, s.input, s.gpu_scene);
        let look = input.look;
        let shadow_map_size = look.lighting.shadow_map_size.clamp(256, 8192);
        let environment = self.environment.wanted(&look.environment, s.sun.map(|sun| sun.direction_to_sun));

        // 0. The frame uniforms every pass reads (the view and the Shadows, Ao, Tone blocks),
        //    and the switches they compile out of the specialised pipelines (switches.rs).
        let mut uniforms = FrameUniforms::new(&FrameParams {
            camera: input.camera,
            width: s.targets.width,
            height: s.targets.height,
            scene: s.scene,
            sun: s.sun,
            scene_bounds: scene.bounds,
            look,
            view: input.view,
            shadow_map_size,
            spot_shadow: s.spot.map(|(_, clip, texel_at_1m)| (clip, texel_at_1m)),
            light_focus: s.light_focus,
            translucent_shadows: scene.draws_translucent_shadows(&look.lighting),
            emissive_target: scene.emissive_target,
            environment: environment.is_some(),
        });
        uniforms.tone.set_creative_lut(self.tonemap.creative_lut.lut().map(|lut| &**lut), look.grading.lut_mix);
        queue.write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&uniforms));
        let switches = s.specialise.then(|| ShaderSwitches::of(&uniforms, &look.ssao));
        let switches = switches.as_ref();

        // 1. Shadow maps: the sun's at the look's size (the lighting passes that read them
        //    rebind), and both lights' projections.
        let shadow_maps_reallocated = self.shadow.resize(device, shadow_map_size);
        // The environment's maps, allocated when first asked for, sit in the same group 3.
        let environment_allocated = match self.environment.prepare(device, queue, environment) {
            Ok(allocated) => allocated,
            Err(e) => {
                log::error!("{e}");
                false
            }
        };
        if environment_allocated {
            self.shadow.set_environment(device, self.environment.bindings().clone());
        }
        if shadow_maps_reallocated || environment_allocated {
            self.forward.resize(device, &self.shadow, s.targets);
            self.transparent.resize(device, &self.shadow, scene);
        }
        let sun_clip = s
            .sun
            .map_or(Mat4::IDENTITY, |sun| uniforms::sun_shadow_clip_from_world(scene.bounds, sun.direction_to_sun));
        self.shadow.prepare(queue, sun_clip, s.spot.map(|spot| spot.1));
        // 2. The G-buffer: its pipelines follow the scene (`GbufferPass::prepare`).
        // 3. SSAO at the look's AO resolution, with its parameters.
        let (_, full_resolution, _) = look.ssao.effective();
        if self.ssao.resize(device, s.targets, full_resolution) {
            self.screen = ScreenBindGroups::new(device, s.layouts, s.targets, &self.ssao, &self.dof, &self.debug);
        }
        self.ssao.prepare(queue, &look.ssao, input.camera.fov_y_rad);
        self.ssao.specialise(switches);
        // 4. Lighting: the environment's prefilter (when what it holds changed), the ambient +
        //    sun pass's pipeline.
        self.sun.specialise(switches);
        // 5. Transparencies: their local lights in view space.
        scene.write_transparent_lights(queue, input.camera.view_from_world());
        // 6. Depth of field: its parameters at the output's height.
        self.dof.prepare(queue, &look.dof, s.targets.height);
        self.dof.specialise(switches);
        // 7. The output: the tone map's pipeline, or the debug view's.
        self.tonemap.specialise(switches);
        if s.raw_view_data || !input.view.is_tonemapped() {
            self.debug.select(s.specialise.then_some(input.view), s.raw_view_data);
        }
        Prepared { shadow_maps_reallocated, switches: switches.copied() }
    }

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
        // 4. Lighting into HDR: the environment prefiltered when what it holds changed, then
        //    ambient + sun fullscreen, then the local lights' volumes; on the forward path
        //    instead, each object lit by all of its lights.
        if plan.runs(Stage::Lighting) {
            self.environment.record(ctx.encoder, ctx.timer);
            match plan.path {
                RenderPath::Deferred => {
                    let (_, _, blur_passes) = input.look.ssao.effective();
                    self.sun.record(ctx, self.ssao.lighting_bind_group(blur_passes), self.environment.active());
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
            self.dof.record(ctx, fused.then_some((&targets.output.view, self.tonemap.creative_lut.bind_group())));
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
