//! lookdev-renderer: a deferred renderer built on "StarCraft II: Effects & Techniques"
//! (Filion & McNaughton, SIGGRAPH 2008). It knows nothing of the UI: a game, a test or a
//! batch job drives it with a [`scene::Scene`], a [`scene::Camera`] and a
//! [`settings::LookSettings`].
//!
//! One frame ([`Renderer::render`]) is the list of passes in [`frame`]: shadow maps (cached
//! while nothing changes) -> G-buffer MRT -> SSAO -> ambient + sun (fullscreen) -> light
//! volumes -> transparencies -> depth of field -> tone map + grade into the sRGB output, or
//! a debug view instead. Only the passes from the earliest stage an edit affects run again.

pub mod cube_lut;
pub mod environment;
pub mod frame;
pub mod gpu;
pub mod gpu_scene;
pub mod gpu_textures;
pub mod layouts;
pub mod passes;
pub mod reference;
pub mod scene;
pub mod settings;
pub mod shader;
pub mod switches;
pub mod targets;
pub mod timing;
pub mod uniforms;
pub mod views;
pub mod volume_shapes;

pub use frame::RenderPath;
pub use gpu::{Gpu, GpuError};
pub use scene::{Camera, Scene};
pub use settings::LookSettings;
pub use timing::PassTime;
pub use views::DebugView;
pub use volume_shapes::{VolumeShape, VolumeShapeKind};

pub use frame::FrameInput;

use frame::{FrameCtx, FramePasses, FrameSetup, Plan};
use gpu_scene::GpuScene;
use layouts::Layouts;
use settings::Stage;
use targets::ScreenTargets;

/// A debug view's raw float values: `width * height` RGBA texels, top row first.
#[derive(Clone, Debug)]
pub struct ViewData {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<f32>,
}

impl ViewData {
    pub fn at(&self, x: u32, y: u32) -> [f32; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }
}

pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    layouts: Layouts,
    passes: FramePasses,
    targets: ScreenTargets,
    /// The shadow maps hold the current scene's sun and spot-light depths.
    shadow_valid: bool,
    scene: Scene,
    gpu_scene: GpuScene,
    timer: Option<timing::GpuTimer>,
    profiling: bool,
    /// The direction of the sun the shadow map was rendered for.
    shadow_sun_direction: Option<glam::Vec3>,
    /// Set for the one frame being recorded when it resumes at a stage (the targets of the
    /// stages before it are kept from the last frame): by [`Renderer::render_from`], or by
    /// [`Renderer::render`] from [`Renderer::reuse_stage`].
    resume_from: Option<settings::Stage>,
    /// What the targets hold: the inputs of the last frame rendered into them; None when
    /// they hold nothing reusable (a new scene, a new size, a data read-back).
    held: Option<HeldFrame>,
    /// The scene light whose reach the heatmap marks ([`Renderer::set_light_focus`]).
    light_focus: Option<usize>,
    /// Whether [`Renderer::render`] re-runs only what changed since the last frame.
    reuse: bool,
    /// Leave out the objects outside the camera's frustum ([`Renderer::set_culling`]).
    culling: bool,
    /// Cull the back faces of closed meshes ([`Renderer::set_back_face_culling`]).
    back_face_culling: bool,
    /// Draw with specialised pipelines ([`Renderer::set_specialised`]).
    specialise: bool,
    /// The switches the last frame's pipelines were specialised for.
    last_switches: Option<switches::ShaderSwitches>,
    /// Deferred lighting (the talk's) or the forward reference.
    path: RenderPath,
    /// The stage the last frame resumed at; None for a whole frame.
    last_resumed: Option<settings::Stage>,
    last_timings: Vec<PassTime>,
    /// The far plane of the last rendered frame (the G-buffer's sky depth); infinite before
    /// the first frame.
    last_far_m: f32,
}

/// The inputs a frame's targets were rendered from (what a later frame compares against to
/// re-run only what changed).
#[derive(Clone, Debug, PartialEq)]
struct HeldFrame {
    camera: Camera,
    look: LookSettings,
    view: DebugView,
    light_focus: Option<usize>,
}

impl Renderer {
    /// Pipelines and targets for a `width` x `height` output, with an empty scene.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, width: u32, height: u32) -> Result<Renderer, GpuError> {
        if !gpu::device_works(device) {
            return Err(GpuError::Lost);
        }
        targets::check_frame_size(device, width.max(1), height.max(1))?;
        let layouts = Layouts::new(device);
        let targets = ScreenTargets::new(device, width.max(1), height.max(1));
        let scene = Scene::default();
        let gpu_scene = GpuScene::new(device, queue, &layouts, &scene);
        let passes = FramePasses::new(device, queue, &layouts, &targets, &gpu_scene)?;
        Ok(Renderer {
            device: device.clone(),
            queue: queue.clone(),
            timer: timing::GpuTimer::new(device, queue),
            layouts,
            passes,
            targets,
            shadow_valid: false,
            scene,
            gpu_scene,
            profiling: false,
            resume_from: None,
            held: None,
            light_focus: None,
            reuse: true,
            culling: true,
            back_face_culling: true,
            specialise: true,
            last_switches: None,
            path: RenderPath::Deferred,
            last_resumed: None,
            shadow_sun_direction: None,
            last_timings: Vec::new(),
            last_far_m: f32::INFINITY,
        })
    }

    /// The sun that lights a frame: the scene's own, or, for a scene with no lights of its
    /// own (no sun, point or spot light), the look's default sun.
    pub fn frame_sun(&self, look: &LookSettings) -> Option<scene::Sun> {
        match &self.scene.sun {
            Some(sun) => Some(sun.clone()),
            None if self.scene.lights.is_empty() => Some(look.lighting.default_sun()),
            None => None,
        }
    }

    /// Upload a new scene (meshes, materials, textures, lights).
    pub fn set_scene(&mut self, scene: &Scene) {
        if let Err(e) = self.try_set_scene(scene) {
            log::error!("{e}");
        }
    }

    /// Upload a new scene, or say in one sentence why the device cannot hold it (then the
    /// renderer keeps the scene it had).
    pub fn try_set_scene(&mut self, scene: &Scene) -> Result<(), GpuError> {
        gpu_scene::check_fits(scene, targets::budget_mib())?;
        if !gpu::device_works(&self.device) {
            return Err(GpuError::Lost);
        }
        let uploaded = gpu::capture_errors(&self.device, "uploading the scene", || {
            GpuScene::new(&self.device, &self.queue, &self.layouts, scene)
        })?;
        self.passes.gbuffer.prepare(uploaded.emissive_target)?;
        self.gpu_scene = uploaded;
        self.passes.transparent.resize(&self.device, &self.passes.shadow, &self.gpu_scene);
        self.scene = scene.clone();
        self.shadow_valid = false;
        self.held = None;
        Ok(())
    }

    /// The uploaded scene's draw calls and the object instances they draw (opaque objects
    /// sharing a mesh part and a material are one instanced call).
    pub fn draw_calls(&self) -> (usize, u32) {
        (self.gpu_scene.draws.len(), self.gpu_scene.draws.iter().map(|d| d.instances).sum())
    }

    /// GPU memory of every render target, bytes, by name: the screen targets, SSAO's and
    /// DoF's, the shadow maps, and the environment's maps once an environment was used (what
    /// the editor's Stats tab lists).
    pub fn target_memory(&self) -> Vec<(&'static str, u64)> {
        let p = &self.passes;
        self.targets
            .named()
            .into_iter()
            .chain(p.ssao.targets.named())
            .chain(p.dof.targets.named())
            .chain(p.shadow.named_targets())
            .map(|(name, target)| (name, target.bytes()))
            .chain((p.environment.bytes() > 0).then(|| ("environment maps", p.environment.bytes())))
            .collect()
    }

    /// GPU memory of the scene's textures with their mip chains, bytes.
    pub fn texture_bytes(&self) -> u64 {
        self.gpu_scene.texture_bytes
    }

    /// Rebuild the screen-sized targets (no-op when the size is unchanged).
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) == self.size() {
            return;
        }
        self.targets = ScreenTargets::new(&self.device, width, height);
        self.held = None;
        self.passes.resize(&self.device, &self.layouts, &self.targets);
    }

    /// Mark where one of the scene's lights (by index) reaches in the heatmap view: the
    /// light count target's second channel holds 1 where it lights a pixel, and the heatmap
    /// dims every pixel it does not reach (the editor's Scene tab selection). None: no light.
    pub fn set_light_focus(&mut self, light: Option<usize>) {
        self.light_focus = light;
    }

    pub fn light_focus(&self) -> Option<usize> {
        self.light_focus
    }

    /// The look volumes' shapes the `volumes` debug view draws ([`DebugView::Volumes`]),
    /// kept until set again (none at first). At most
    /// [`volume_shapes::MAX_VOLUME_SHAPES`] are drawn: the first ones; the rest are left out
    /// with a warning (once per renderer). Uploaded here, only when they differ from those
    /// held: nothing per frame. No kept target depends on them, so the next frame reuses
    /// everything it would have (only the view pass, which re-runs anyway, reads them).
    pub fn set_volume_shapes(&mut self, shapes: &[VolumeShape]) {
        self.passes.debug.set_volume_shapes(&self.queue, shapes);
    }

    /// The shapes last set ([`Renderer::set_volume_shapes`]), the ones past the cap too.
    pub fn volume_shapes(&self) -> &[VolumeShape] {
        self.passes.debug.volume_shapes()
    }

    /// The panorama a look with an HDRI environment (`environment.source = Hdri`) lights
    /// with, read by [`environment::hdri::load`] from the file the look names (resolved with
    /// [`settings::EnvironmentSettings::resolved_file`]); None: such a look falls back to
    /// the flat ambient. Kept until set again. A new image is prefiltered by the next frame
    /// that asks for it, which is a whole frame (the shadow maps stay cached).
    pub fn set_environment_image(&mut self, image: Option<std::sync::Arc<environment::Panorama>>) {
        let before = self.passes.environment.image().cloned();
        self.passes.environment.set_image(image);
        let same = match (&before, self.passes.environment.image()) {
            (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b),
            (a, b) => a.is_none() && b.is_none(),
        };
        if !same {
            self.held = None;
        }
    }

    /// The creative LUT a look with `grading.lut_file` grades with, read by
    /// [`cube_lut::CubeLut::read`] from the file the look names (resolved with
    /// [`settings::GradingSettings::resolved_lut_file`]); None: no LUT step (a look naming
    /// one that could not be read renders without it). Kept until set again, and uploaded
    /// only when it differs from the table held; a new one re-runs the tone map alone.
    pub fn set_creative_lut(&mut self, lut: Option<std::sync::Arc<cube_lut::CubeLut>>) {
        if self.passes.tonemap.creative_lut.set(&self.device, &self.queue, lut) {
            self.held = None;
        }
    }

    /// The creative LUT set by [`Renderer::set_creative_lut`].
    pub fn creative_lut(&self) -> Option<&std::sync::Arc<cube_lut::CubeLut>> {
        self.passes.tonemap.creative_lut.lut()
    }

    /// How many creative LUTs were uploaded (each new table once).
    pub fn creative_lut_uploads(&self) -> u64 {
        self.passes.tonemap.creative_lut.uploads()
    }

    /// The panorama set by [`Renderer::set_environment_image`].
    pub fn environment_image(&self) -> Option<&std::sync::Arc<environment::Panorama>> {
        self.passes.environment.image()
    }

    /// Prefilter the environment again at the next frame with one (the bench measures it).
    pub fn invalidate_environment(&mut self) {
        self.passes.environment.invalidate();
        self.held = None;
    }

    /// How many times the environment was prefiltered (it runs when what the maps hold
    /// changes: another image or kind, the sky's sun; never for a rotation or intensity edit).
    pub fn environment_prefilters(&self) -> u64 {
        self.passes.environment.prefilters()
    }

    /// Level `level` of the last prefiltered specular cube (level 0 mirror-like, the last
    /// of roughness 1); None before a frame lit by an environment.
    pub fn read_environment_specular(&self, level: u32) -> Result<Option<passes::environment::CubeLevel>, GpuError> {
        self.passes.environment.read_specular(&self.device, &self.queue, level)
    }

    /// The last prefiltered irradiance SH9 (band factors folded in: `environment::sh::eval`
    /// gives the irradiance).
    pub fn read_environment_sh(&self) -> Result<environment::sh::Sh9, GpuError> {
        self.passes.environment.read_sh(&self.device, &self.queue)
    }

    /// Light the frame with the talk's deferred passes (the default) or the forward
    /// reference path ([`passes::forward`]).
    pub fn set_path(&mut self, path: RenderPath) {
        if path != self.path {
            self.path = path;
            self.held = None;
        }
    }

    pub fn path(&self) -> RenderPath {
        self.path
    }

    pub fn size(&self) -> (u32, u32) {
        (self.targets.width, self.targets.height)
    }

    /// The sRGB output the last [`Renderer::render`] wrote.
    pub fn output_texture(&self) -> &wgpu::Texture {
        &self.targets.output.texture
    }

    /// Measure every pass with GPU timestamps (when the adapter can).
    pub fn set_profiling(&mut self, on: bool) {
        self.profiling = on && self.timer.is_some();
    }

    /// Whether frames are timed per pass ([`Renderer::set_profiling`]).
    pub fn is_profiling(&self) -> bool {
        self.profiling
    }

    pub fn can_profile(&self) -> bool {
        self.timer.is_some()
    }

    /// Pass times of the last rendered frame (with profiling on).
    pub fn last_timings(&self) -> &[PassTime] {
        &self.last_timings
    }

    /// Force the shadow map to be redrawn next frame (the bench measures it every frame).
    pub fn invalidate_shadows(&mut self) {
        self.shadow_valid = false;
    }

    /// Set up a frame of `input` ([`FramePasses::prepare`]) and say what it records: the
    /// shadow maps are out of date when they were reallocated or the sun moved.
    fn prepare(&mut self, input: &FrameInput, raw_view_data: bool) -> Plan {
        let sun = self.frame_sun(input.look);
        let prepared = self.passes.prepare(&FrameSetup {
            device: &self.device,
            queue: &self.queue,
            layouts: &self.layouts,
            input: *input,
            scene: &self.scene,
            gpu_scene: &self.gpu_scene,
            targets: &self.targets,
            sun: sun.as_ref(),
            spot: passes::shadow::shadowed_spot(&self.scene),
            light_focus: self.focused_volume().is_some(),
            specialise: self.specialise,
            raw_view_data,
        });
        let sun_direction = sun.as_ref().map(|s| s.direction_to_sun);
        if prepared.shadow_maps_reallocated || sun_direction != self.shadow_sun_direction {
            // New maps hold nothing; a moved default sun (a look edit) needs new ones.
            self.shadow_sun_direction = sun_direction;
            self.shadow_valid = false;
        }
        self.last_switches = prepared.switches;
        self.last_far_m = input.camera.far_m;
        self.plan(input, raw_view_data)
    }

    /// Render one frame into the output texture and submit it. Only the passes from the
    /// earliest stage that the differences from the last frame affect run again
    /// ([`Renderer::reuse_stage`]; the same pixels as a whole frame), unless reuse is off or
    /// the frame is profiled.
    pub fn render(&mut self, input: &FrameInput) {
        if self.resume_from.is_none() && self.reuse && !self.profiling {
            self.resume_from = self.reuse_stage(input);
        }
        self.last_resumed = self.resume_from;
        self.render_recorded(input);
        self.resume_from = None;
        self.held = Some(HeldFrame {
            camera: *input.camera,
            look: input.look.clone(),
            view: input.view,
            light_focus: self.light_focus,
        });
    }

    /// Whether the G-buffer (and the forward path) leave out the objects whose bounding
    /// sphere lies wholly outside the camera's frustum (on by default: the same pixels, less
    /// vertex and triangle work; a test compares both).
    pub fn set_culling(&mut self, on: bool) {
        if on != self.culling {
            self.culling = on;
            self.held = None;
        }
    }

    /// Whether the G-buffer, the forward path and the sun's shadow map cull the back faces
    /// of the opaque, single-sided draws of closed meshes ([`gpu_scene::Draw::cull_back`];
    /// on by default: the same surfaces from half the triangles; off draws both sides of
    /// every mesh, for measuring what it saves; a test compares both).
    pub fn set_back_face_culling(&mut self, on: bool) {
        if on != self.back_face_culling {
            self.back_face_culling = on;
            self.held = None;
            self.shadow_valid = false;
        }
    }

    /// How many of the scene's opaque draws cull their back faces, and how many opaque
    /// draws there are.
    pub fn back_face_culled_draws(&self) -> (usize, usize) {
        let opaque: Vec<&gpu_scene::Draw> = self.gpu_scene.draws.iter().filter(|d| !d.transparent).collect();
        (opaque.iter().filter(|d| d.cull_back).count(), opaque.len())
    }

    /// The camera's view frustum at this renderer's aspect ratio.
    fn camera_frustum(&self, camera: &Camera) -> gpu_scene::Frustum {
        let aspect = self.targets.width as f32 / self.targets.height.max(1) as f32;
        gpu_scene::Frustum::new(camera.clip_from_view(aspect) * camera.view_from_world())
    }

    /// How many of the scene's objects the camera's frustum may see (what the culled passes
    /// draw), and how many objects there are.
    pub fn visible_objects(&self, camera: &Camera) -> (usize, usize) {
        let frustum = self.camera_frustum(camera);
        let bounds = &self.gpu_scene.object_bounds;
        (bounds.iter().filter(|(c, r)| frustum.may_see(*c, *r)).count(), bounds.len())
    }

    /// Whether the uploaded scene's G-buffer writes its emissive target (some opaque
    /// material emits or has baked occlusion); otherwise the target keeps its clear value
    /// and the lighting does not fetch it ([`gpu_scene::GpuScene::emissive_target`]).
    pub fn writes_emissive_target(&self) -> bool {
        self.gpu_scene.emissive_target
    }

    /// How many of the scene's light volumes the camera's frustum may see (what the light
    /// volume pass draws, culling on), and how many there are.
    pub fn visible_lights(&self, camera: &Camera) -> (usize, usize) {
        self.passes.lights.visible_lights(&self.gpu_scene, &self.camera_frustum(camera))
    }

    /// Build every debug view's own pipeline now, so that switching views never waits for a
    /// compile (a view is otherwise built when first shown).
    pub fn build_view_pipelines(&mut self) {
        self.passes.debug.build_all();
    }

    /// [`Renderer::build_view_pipelines`] on a thread of its own: each view's pipeline is
    /// used from the first frame after it is done (the editor, as it starts).
    pub fn build_view_pipelines_in_background(&mut self) {
        self.passes.debug.build_all_in_background();
    }

    /// Draw a frame of every debug view once (the brute-force SSAO reference aside), then
    /// `input` again, so that the output shows `input` as before. lavapipe compiles a
    /// pipeline's fragment code at its first draw, not when the pipeline is built; after
    /// this no view switch waits for that (the editor calls it once, after its first
    /// picture). Not timed.
    pub fn warm_views(&mut self, input: &FrameInput) {
        let profiling = std::mem::replace(&mut self.profiling, false);
        for view in DebugView::ALL {
            if view != input.view && view != DebugView::SsaoReference {
                self.render(&FrameInput { view, ..*input });
            }
        }
        self.render(input);
        self.profiling = profiling;
    }

    /// Whether the passes draw with pipelines specialised for the frame's uniforms (on by
    /// default; see [`switches`]) or with the general ones, which give the same pixels at
    /// more cost (the bench and the tests compare both).
    pub fn set_specialised(&mut self, on: bool) {
        self.specialise = on;
    }

    /// The switches the last frame's pipelines were specialised for (None: the general
    /// pipelines, or no frame yet).
    pub fn shader_switches(&self) -> Option<switches::ShaderSwitches> {
        self.last_switches
    }

    /// Whether [`Renderer::render`] re-runs only what changed (on by default; the bench
    /// turns it off to measure whole frames).
    pub fn set_reuse(&mut self, on: bool) {
        self.reuse = on;
    }

    /// Whether frames reuse the kept targets ([`Renderer::set_reuse`]).
    pub fn reuses(&self) -> bool {
        self.reuse
    }

    /// The stage the last frame resumed at; None when it was a whole frame.
    pub fn last_resumed(&self) -> Option<settings::Stage> {
        self.last_resumed
    }

    /// The earliest stage a frame of `input` must run from, given what the targets hold
    /// from the last frame; None when it needs a whole frame (nothing held, shadow maps to
    /// redraw, the SSAO reference view). A camera move runs everything but the cached
    /// shadow maps; a look edit runs from its parameters' earliest stage; a debug-view
    /// switch runs only the view pass, or DoF on when the new view shows it and the old one
    /// did not run it, or lighting on into the heatmap (only its frames count overlaps).
    pub fn reuse_stage(&self, input: &FrameInput) -> Option<settings::Stage> {
        let held = self.held.as_ref()?;
        let needs_shadows = input.look.lighting.shadows_enabled && !self.shadow_valid;
        if needs_shadows || input.view == DebugView::SsaoReference || held.view == DebugView::SsaoReference {
            return None;
        }
        let look = Self::resume_stage(&held.look, input.look)?;
        let camera = if held.camera == *input.camera { Stage::View } else { Stage::GBuffer };
        let focus_moved = held.light_focus != self.light_focus && input.view == DebugView::Heatmap;
        let view = if held.view == input.view && !focus_moved {
            Stage::View
        } else if input.view == DebugView::Heatmap
            || input.view == DebugView::Lighting
            || held.view == DebugView::Lighting
        {
            // The light volumes count overlaps only for the heatmap; the lighting-only view
            // lights white albedo (`lighting_only`), so entering or leaving it relights.
            Stage::Lighting
        } else if input.view == DebugView::Ssao && input.look.ssao.enabled && self.path == RenderPath::Deferred {
            // Only this view (on the deferred path) upsamples the term into albedo alpha.
            Stage::Ssao
        } else if matches!(input.view, DebugView::SsaoWide | DebugView::SsaoTight) && input.look.ssao.enabled {
            // Only these views have the blur carry the sets' own terms (`SSAO_SET_TERMS`).
            Stage::Ssao
        } else if frame::runs_dof(input) && !(held.look.dof.enabled && held.view.uses_dof()) {
            // DoF for a view that shows it after one that did not run it. After a DoF debug
            // view the kept composite is tone-mapped alone: both composite pipelines round
            // it to a half float themselves (dof.wgsl `round_to_half`), so the target holds
            // exactly the value the fused composite tone-maps.
            Stage::Dof
        } else {
            Stage::View
        };
        Some(look.min(camera).min(view))
    }

    fn render_recorded(&mut self, input: &FrameInput) {
        self.submit(input, false);
        let timer = self.timer.as_ref().filter(|_| self.profiling);
        self.last_timings = match timer {
            Some(timer) => timer.read(&self.device).unwrap_or_default(),
            None => Vec::new(),
        };
    }

    /// Set up, record and submit one frame of `input`; `raw_view_data` for a data read-back
    /// instead of the picture.
    fn submit(&mut self, input: &FrameInput, raw_view_data: bool) {
        let plan = self.prepare(input, raw_view_data);
        let label = if raw_view_data { "view data" } else { "frame" };
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
        self.record(&mut encoder, input, &plan);
        self.queue.submit([encoder.finish()]);
    }

    /// What this frame records: from the stage it resumes at, with the shadow maps that are
    /// out of date; `raw_view_data` for a data read-back instead of the picture.
    fn plan(&self, input: &FrameInput, raw_view_data: bool) -> Plan {
        let redraw_shadows = input.look.lighting.shadows_enabled && !self.shadow_valid;
        let towards_spot = |(index, _, _): (usize, glam::Mat4, f32)| -self.scene.lights[index].direction;
        Plan {
            resume: self.resume_from,
            sun_shadow: self.frame_sun(input.look).filter(|_| redraw_shadows).map(|sun| sun.direction_to_sun),
            spot_shadow: passes::shadow::shadowed_spot(&self.scene).filter(|_| redraw_shadows).map(towards_spot),
            raw_view_data,
            path: self.path,
        }
    }

    /// Record `plan`'s passes of a frame of `input` into `encoder` ([`FramePasses::record`]).
    fn record(&mut self, encoder: &mut wgpu::CommandEncoder, input: &FrameInput, plan: &Plan) {
        let mut ctx = FrameCtx {
            encoder,
            frame: &self.passes.frame_bind_group,
            scene: &self.gpu_scene,
            targets: &self.targets,
            screen: &self.passes.screen,
            shadow_read: &self.passes.shadow.read_bind_group,
            input: *input,
            light_focus: self.focused_volume(),
            frustum: self.culling.then(|| self.camera_frustum(input.camera)),
            cull_back_faces: self.back_face_culling,
            timer: self.timer.as_ref().filter(|_| self.profiling),
        };
        self.passes.record(&mut ctx, plan);
        if plan.runs(Stage::Shadows) && input.look.lighting.shadows_enabled {
            self.shadow_valid = true;
        }
    }

    /// The focused light's volume in the light volume pass, if it is one of the scene's.
    fn focused_volume(&self) -> Option<gpu_scene::LightVolume> {
        self.light_focus.and_then(|i| self.gpu_scene.light_volumes.get(i).copied())
    }

    /// The stage a frame of look `b` can resume at over a frame of look `a` (same camera,
    /// scene, size and view): the earliest stage any differing parameter affects, and the
    /// G-buffer when only one of them runs SSAO (its term lives in the G-buffer's albedo
    /// alpha). None: `b` needs a whole frame, shadow maps included.
    pub fn resume_stage(a: &LookSettings, b: &LookSettings) -> Option<settings::Stage> {
        let diff = a.diff(b);
        let earliest = diff.iter().map(|d| d.param.stage).min().unwrap_or(settings::Stage::View);
        let earliest = if a.ssao.enabled == b.ssao.enabled { earliest } else { earliest.min(Stage::GBuffer) };
        (earliest >= settings::Stage::GBuffer).then_some(earliest)
    }

    /// Re-run the frame from `stage` on with `input`'s look, keeping the targets of the
    /// earlier stages from the last [`Renderer::render`], which must have had the same
    /// camera, scene, size and view, and a look that [`Renderer::resume_stage`] says this
    /// one can resume at `stage` from. Gives the same pixels as a whole frame. Not timed.
    pub fn render_from(&mut self, stage: settings::Stage, input: &FrameInput) {
        let profiling = std::mem::replace(&mut self.profiling, false);
        self.resume_from = Some(stage.max(settings::Stage::GBuffer));
        self.render(input);
        self.profiling = profiling;
    }

    /// Render and read back the output as sRGB RGBA8 bytes.
    pub fn render_rgba8(&mut self, input: &FrameInput) -> Result<Vec<u8>, GpuError> {
        self.render(input);
        gpu::read_texture(&self.device, &self.queue, &self.targets.output.texture)
    }

    /// Render the frame and read back the view's raw values (see [`DebugView::data_description`]).
    pub fn render_view_data(&mut self, input: &FrameInput) -> Result<ViewData, GpuError> {
        // The output is not written: nothing the next frame could reuse.
        self.held = None;
        self.submit(input, true);
        let rgba = gpu::read_texture_f32(&self.device, &self.queue, &self.targets.view_data.texture)?;
        Ok(ViewData { width: self.targets.width, height: self.targets.height, rgba })
    }

    /// Render the frame as [`Renderer::render`] does (timed when profiling) and read back its
    /// scene-linear HDR image: for the `final` and `lighting` views, the values
    /// [`Renderer::render_view_data`] gives (RGB radiance after depth of field, before
    /// exposure and tone mapping; alpha 1), in the half floats the renderer holds them in
    /// (the HDR and DoF output targets are RGBA16F, so nothing is rounded): half the bytes,
    /// and no data pass. Each half's bits, RGBA, top row first; None for another view.
    pub fn render_hdr_half(&mut self, input: &FrameInput) -> Result<Option<Vec<u16>>, GpuError> {
        if !input.view.is_tonemapped() {
            return Ok(None);
        }
        self.render(input);
        // The fused DoF composite keeps its HDR image; without DoF the tone map reads the HDR target.
        let hdr = if frame::runs_dof(input) { &self.passes.dof.targets.output } else { &self.targets.hdr };
        let mut rgba: Vec<u16> = gpu::read_texture_as(&self.device, &self.queue, &hdr.texture)?;
        const HALF_ONE: u16 = 0x3c00;
        for texel in rgba.chunks_exact_mut(4) {
            texel[3] = HALF_ONE;
        }
        Ok(Some(rgba))
    }

    /// The linear depth (metres along the view axis) of the last rendered frame at output
    /// pixel (`x`, `y`), read back from the G-buffer: one texel, only when asked (the
    /// editor's focus tools). None outside the image, where no geometry was drawn (sky), or
    /// before the first frame.
    pub fn depth_at_pixel(&self, x: u32, y: u32) -> Result<Option<f32>, GpuError> {
        if x >= self.targets.width || y >= self.targets.height || !self.last_far_m.is_finite() {
            return Ok(None);
        }
        let depth = gpu::read_texel_f32(&self.device, &self.queue, &self.targets.gbuf_depth.texture, x, y)?;
        Ok((depth < self.last_far_m).then_some(depth))
    }

    /// The last frame's whole linear depth map (metres, `width * height`, top row first;
    /// sky pixels hold the camera's far distance). A full read-back: call it when needed,
    /// not every frame.
    pub fn read_depth(&self) -> Result<Vec<f32>, GpuError> {
        let bytes = gpu::read_texture(&self.device, &self.queue, &self.targets.gbuf_depth.texture)?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// How many of the last frame's pixels fall in each of `bins` equal depth bins over
    /// [0, `max_depth_m`) (what the editor draws the CoC curve over); sky pixels and depths
    /// at or beyond `max_depth_m` are not counted.
    pub fn depth_histogram(&self, bins: usize, max_depth_m: f32) -> Result<Vec<u32>, GpuError> {
        Ok(histogram(&self.read_depth()?, bins, max_depth_m, self.last_far_m))
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }
}

/// Counts of `depths` in `bins` equal bins over [0, `max_depth_m`); sky (`>= far_m`) is not counted.
fn histogram(depths: &[f32], bins: usize, max_depth_m: f32, far_m: f32) -> Vec<u32> {
    let mut counts = vec![0u32; bins];
    if bins == 0 || max_depth_m.is_nan() || max_depth_m <= 0.0 {
        return counts;
    }
    for &d in depths {
        if d.is_nan() || d < 0.0 || d >= far_m || d >= max_depth_m {
            continue;
        }
        let bin = ((d / max_depth_m) * bins as f32) as usize;
        counts[bin.min(bins - 1)] += 1;
    }
    counts
}
