//! The bridge between the editor and the renderer: owns the [`Renderer`] and the egui texture
//! its output is shown through. Each frame [`Viewport::show`] takes the space left in the
//! central panel, sizes the renderer to it in physical pixels, turns pointer and keyboard
//! input into camera moves, renders a new frame only when the state's revision, the scene or
//! the size changed, and paints the picture with the overlays (heatmap legend labels, the
//! camera and focus-tool hint lines, the LOCK LIVE badge).
//!
//! The depth-of-field focus tools of the talk's "Real-time editing in-game" live here too:
//! "target depth" on the mouse wheel (in focus-tool mode, T) or [ / ]; "lock once" (mouse
//! button X1, or L) sets the focal depth to the depth under the cursor, read back from the
//! last rendered frame one texel at a time; "lock live" (X1 + middle button, or Shift+L)
//! does that again on every rendered frame at the pinned point. The sky leaves the focus
//! unchanged. For the DoF panel's plot the viewport also reads the depth histogram, only
//! when the depth map can have changed.
//!
//! egui-wgpu samples native textures as gamma-encoded `Rgba8Unorm`, while the renderer's
//! output is `Rgba8UnormSrgb` (sampling it through its own view would decode to linear and
//! the picture would show too dark). The output texture allows an `Rgba8Unorm` view of the
//! same bytes, so egui is given that view: nothing is copied. The renderer rebuilds its
//! output on resize; the viewport then registers the new texture's view under the same id.

use egui::{Align2, Color32, FontId, Key, PointerButton, Pos2, Rect, Sense, Vec2};
use lookdev_renderer::{Camera, DebugView, FrameInput, GpuError, LookSettings, Renderer};

use crate::camera_control::{CameraMode, FlyInput};
use crate::state::{DEPTH_HISTOGRAM_BINS, DepthHistogram, EditorState, Measured};
use crate::ui::bindings::{self, Gesture};

/// Smallest render size, pixels per side.
pub const MIN_SIZE_PX: u32 = 64;

/// The heatmap legend's geometry in output pixels (debug_view.wgsl draws it: `budget + 1`
/// cells of this size, this far from the left and bottom edges).
const LEGEND_CELL_PX: f32 = 18.0;
const LEGEND_MARGIN_PX: f32 = 8.0;

/// What the picture on screen was rendered from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Rendered {
    revision: u64,
    scene_revision: u64,
    size: (u32, u32),
    /// The Scene tab's selected light, while the heatmap marks its reach.
    heatmap_focus: Option<usize>,
}

/// What egui shows: an `Rgba8Unorm` view of the renderer's output texture (the sRGB bytes
/// read as they are, which is what egui-wgpu expects of a native texture).
struct Display {
    /// The output texture the view belongs to (a handle; compared to notice a rebuild).
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl Display {
    const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

    fn new(output: &wgpu::Texture) -> Display {
        let view = output.create_view(&wgpu::TextureViewDescriptor {
            label: Some("viewport display (output as Rgba8Unorm)"),
            format: Some(Self::FORMAT),
            ..Default::default()
        });
        Display { texture: output.clone(), view }
    }
}

/// Look B of an A/B wipe: a copy of the output rendered with B's look, shown right of the
/// line.
struct WipeTexture {
    texture: wgpu::Texture,
    /// The view egui samples (kept with the texture it views).
    _display: Display,
    texture_id: egui::TextureId,
    /// The look it was rendered with, at the revision of the picture beside it.
    rendered: Option<(LookSettings, Rendered)>,
}

pub struct Viewport {
    renderer: Renderer,
    display: Display,
    texture_id: egui::TextureId,
    wipe: Option<WipeTexture>,
    scene_revision: u64,
    rendered: Option<Rendered>,
    /// The rectangle the picture was last painted in, points.
    rect: Option<Rect>,
    /// What lock live last read: (render count, output pixel), so a pixel is read once per
    /// rendered frame.
    live_read: Option<(u64, (u32, u32))>,
    /// When (egui time, s) the depth histogram was last read back.
    histogram_time: f64,
    /// Whether the last wipe re-ran only the passes the two looks differ in for B.
    pub wipe_resumed: bool,
    /// Set roll (Ctrl+X2) is held, and whether the pointer moved since it was pressed.
    rolling: bool,
    roll_moved: bool,
    /// Draw every debug view once at the first idle moment after the first picture
    /// ([`Viewport::warm_views_after_start`]).
    warm_views_pending: bool,
}

/// Where a world point lands in `rect` through `camera` (None behind the camera).
fn screen_projector(rect: Rect, camera: &Camera) -> impl Fn(glam::Vec3) -> Option<Pos2> {
    let clip_from_world = camera.clip_from_view(rect.width() / rect.height().max(1.0)) * camera.view_from_world();
    move |p: glam::Vec3| {
        let c = clip_from_world * p.extend(1.0);
        (c.w > 1e-4).then(|| {
            let ndc = c.truncate() / c.w;
            Pos2::new(
                rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
            )
        })
    }
}

/// The selected light's volume (the Scene tab's selection) drawn over the picture: the
/// sphere of a point light as three great circles, the cone of a spot light as its base
/// circle and four edges from the apex, out to its range.
fn light_volume_outline(painter: &egui::Painter, rect: Rect, state: &EditorState) {
    let Some(light) = state.selected_light.and_then(|i| state.scene.lights.get(i)) else { return };
    let project = screen_projector(rect, state.camera());
    let stroke = egui::Stroke::new(1.5, Color32::from_rgb(255, 220, 90));
    let polyline = |points: &[glam::Vec3]| {
        for pair in points.windows(2) {
            if let (Some(a), Some(b)) = (project(pair[0]), project(pair[1])) {
                painter.line_segment([a, b], stroke);
            }
        }
    };
    let circle = |center: glam::Vec3, u: glam::Vec3, v: glam::Vec3, radius: f32| -> Vec<glam::Vec3> {
        (0..=48)
            .map(|i| {
                let a = i as f32 / 48.0 * std::f32::consts::TAU;
                center + (u * a.cos() + v * a.sin()) * radius
            })
            .collect()
    };
    let range = light.range_m;
    match light.kind {
        lookdev_renderer::scene::LocalLightKind::Point => {
            for (u, v) in
                [(glam::Vec3::X, glam::Vec3::Y), (glam::Vec3::Y, glam::Vec3::Z), (glam::Vec3::Z, glam::Vec3::X)]
            {
                polyline(&circle(light.position, u, v, range));
            }
        }
        lookdev_renderer::scene::LocalLightKind::Spot { outer_cone_rad, .. } => {
            let dir = light.direction.normalize_or(glam::Vec3::NEG_Y);
            let helper = if dir.y.abs() > 0.9 { glam::Vec3::X } else { glam::Vec3::Y };
            let u = helper.cross(dir).normalize();
            let v = dir.cross(u);
            let base = light.position + dir * range * outer_cone_rad.cos();
            let radius = range * outer_cone_rad.sin();
            let rim = circle(base, u, v, radius);
            polyline(&rim);
            for i in [0, 12, 24, 36] {
                polyline(&[light.position, rim[i]]);
            }
        }
    }
    if let Some(at) = project(light.position) {
        painter.circle_filled(at, 3.0, stroke.color);
        painter.text(
            at + Vec2::new(6.0, -6.0),
            Align2::LEFT_BOTTOM,
            &light.name,
            egui::FontId::proportional(12.0),
            stroke.color,
        );
    }
}

/// The shot's camera path drawn over the viewport while looking through the free camera:
/// the path as a line, each key as a ring, the playhead's position as a dot.
fn camera_path_gizmo(painter: &egui::Painter, rect: Rect, state: &EditorState) {
    let shot = state.session.shot();
    if shot.camera.keys.is_empty() {
        return;
    }
    let project = screen_projector(rect, state.camera());
    let path_color = Color32::from_rgb(120, 200, 255);
    let samples = 96;
    let mut previous: Option<Pos2> = None;
    for i in 0..=samples {
        let t = shot.duration_s * i as f32 / samples as f32;
        let point = shot.camera_at(t).and_then(|c| project(c.eye));
        if let (Some(a), Some(b)) = (previous, point) {
            painter.line_segment([a, b], egui::Stroke::new(2.0, path_color));
        }
        previous = point;
    }
    for key in &shot.camera.keys {
        if let Some(p) = project(glam::Vec3::from(key.position)) {
            painter.circle_stroke(p, 5.0, egui::Stroke::new(2.0, Color32::from_rgb(255, 200, 60)));
        }
    }
    if let Some(p) = shot.camera_at(state.playback.time_s).and_then(|c| project(c.eye)) {
        painter.circle_filled(p, 4.0, Color32::from_rgb(255, 90, 70));
    }
}

/// The output pixel under `pos` (points) of a picture `size` pixels large stretched over
/// `rect` (points): the picture is rendered at `pixels_per_point`, so this is where the
/// pointer is in the renderer's pixels. None outside the picture.
pub fn pixel_at(rect: Rect, size: (u32, u32), pos: Pos2) -> Option<(u32, u32)> {
    if !rect.contains(pos) || rect.width() <= 0.0 || rect.height() <= 0.0 {
        return None;
    }
    let uv = (pos - rect.min) / rect.size();
    Some(pixel_of_uv([uv.x, uv.y], size))
}

/// The output pixel at a fraction `uv` (0..1, top left first) of a picture of `size` pixels.
pub fn pixel_of_uv(uv: [f32; 2], size: (u32, u32)) -> (u32, u32) {
    let px = |u: f32, n: u32| ((u * n as f32).floor().max(0.0) as u32).min(n.saturating_sub(1));
    (px(uv[0], size.0), px(uv[1], size.1))
}

impl Viewport {
    /// A renderer on egui's device with `state`'s scene, its output registered with egui.
    pub fn new(render_state: &egui_wgpu::RenderState, state: &mut EditorState) -> Result<Viewport, GpuError> {
        let device = &render_state.device;
        let mut renderer = Renderer::new(device, &render_state.queue, MIN_SIZE_PX, MIN_SIZE_PX)?;
        renderer.set_scene(&state.scene);
        state.scene_texture_bytes = renderer.texture_bytes();
        state.profiling.available = renderer.can_profile();
        state.profiling.software_adapter = render_state.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let display = Display::new(renderer.output_texture());
        let texture_id =
            render_state.renderer.write().register_native_texture(device, &display.view, wgpu::FilterMode::Linear);
        Ok(Viewport {
            renderer,
            display,
            texture_id,
            wipe: None,
            scene_revision: state.scene_revision(),
            rendered: None,
            rect: None,
            live_read: None,
            histogram_time: f64::NEG_INFINITY,
            wipe_resumed: false,
            rolling: false,
            roll_moved: false,
            warm_views_pending: false,
        })
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Make switching views never wait for a compile: every debug view's pipeline built on
    /// a thread of its own now ([`Renderer::build_view_pipelines_in_background`]), and each
    /// drawn once at the first idle moment after the first picture
    /// ([`Renderer::warm_views`]: lavapipe compiles at a pipeline's first draw).
    pub fn warm_views_after_start(&mut self) {
        self.renderer.build_view_pipelines_in_background();
        self.warm_views_pending = true;
    }

    /// Unregister the textures egui shows this viewport through (before it is replaced).
    pub fn release(&self, render_state: &egui_wgpu::RenderState) {
        let mut egui_renderer = render_state.renderer.write();
        egui_renderer.free_texture(&self.texture_id);
        if let Some(wipe) = &self.wipe {
            egui_renderer.free_texture(&wipe.texture_id);
        }
    }

    /// Where the picture was painted last frame, in points.
    pub fn rect(&self) -> Option<Rect> {
        self.rect
    }

    /// The output of the last render as sRGB RGBA8 bytes (top row first), or None before the
    /// first render or when reading back fails.
    pub fn pixels(&self) -> Option<Vec<u8>> {
        self.rendered?;
        lookdev_renderer::gpu::read_texture(
            self.renderer.device(),
            self.renderer.queue(),
            self.renderer.output_texture(),
        )
        .ok()
    }

    /// The render size for a `rect` (points) at `pixels_per_point`.
    pub fn size_px(rect: Rect, pixels_per_point: f32) -> (u32, u32) {
        let px = |v: f32| ((v * pixels_per_point).round().max(0.0) as u32).max(MIN_SIZE_PX);
        (px(rect.width()), px(rect.height()))
    }

    /// Fill the rest of `ui` with the rendered view.
    pub fn show(&mut self, ui: &mut egui::Ui, state: &mut EditorState, render_state: &egui_wgpu::RenderState) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Viewport"));
        self.rect = Some(rect);

        self.handle_input(ui, &response, state);

        // A lower scale while something is dragged (a slider, the camera), full when it ends.
        let dragging = ui.ctx().dragged_id().is_some();
        let scale = state.scale.current(dragging);
        let size = Self::size_px(rect, ui.ctx().pixels_per_point() * scale);
        // One measurement per finished gesture: not while a mouse button is held.
        let gesture = ui.input(|i| i.pointer.any_down());
        if !gesture && state.profiling.auto_wants(state.look(), state.view, size) {
            state.profiling.measure_now = true;
        }
        if self.render_if_needed(state, size, scale, render_state) {
            self.update_display(render_state);
        }
        if self.warm_views_pending {
            // An idle frame to warm the views in, once the first picture is shown.
            ui.ctx().request_repaint();
        }
        self.lock_live(ui, state);
        self.update_histogram(ui, state);

        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_gray(20));
        if self.rendered.is_some() && !self.paint_wipe(ui, &painter, rect, state) {
            let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
            painter.image(self.texture_id, rect, uv, Color32::WHITE);
        }
        if state.playback.story_mode && !state.through_shot_camera() {
            camera_path_gizmo(&painter, rect, state);
        }
        light_volume_outline(&painter, rect, state);
        if state.view == DebugView::Heatmap {
            self.heatmap_legend(&painter, rect, state.look().heatmap.budget);
        }
        overlay_text(&painter, rect.left_top() + Vec2::new(8.0, 6.0), Align2::LEFT_TOP, state.controller.mode.hint());
        let focus_hint = if state.focus.wheel_sets_focus {
            format!("{} · focus {:.2} m", state.focus.hint(), state.look().dof.focal_depth_m)
        } else {
            state.focus.hint().to_string()
        };
        overlay_text(&painter, rect.left_top() + Vec2::new(8.0, 22.0), Align2::LEFT_TOP, &focus_hint);
        if state.focus.lock_live {
            self.lock_live_badge(&painter, rect, state);
        }
        let mode = format!("{} · {}", state.controller.mode.label(), state.view.name());
        overlay_text(&painter, rect.right_top() + Vec2::new(-8.0, 6.0), Align2::RIGHT_TOP, &mode);
    }

    /// Render when the picture is out of date; returns whether it rendered.
    fn render_if_needed(
        &mut self,
        state: &mut EditorState,
        size: (u32, u32),
        scale: f32,
        render_state: &egui_wgpu::RenderState,
    ) -> bool {
        if state.scene_revision() != self.scene_revision {
            self.renderer.set_scene(&state.scene);
            self.scene_revision = state.scene_revision();
            state.scene_texture_bytes = self.renderer.texture_bytes();
        }
        let heatmap_focus = state.selected_light.filter(|_| state.view == DebugView::Heatmap);
        self.renderer.set_light_focus(heatmap_focus);
        let want = Rendered { revision: state.revision(), scene_revision: self.scene_revision, size, heatmap_focus };
        let measure = state.profiling.wants(state.frames_rendered);
        let wipe_look = state.compare.active.as_ref().filter(|c| c.wipe).map(|c| c.theirs.clone());
        let wipe_stale = wipe_look
            .as_ref()
            .is_some_and(|look| self.wipe.as_ref().and_then(|w| w.rendered.as_ref()) != Some(&(look.clone(), want)));
        if self.rendered == Some(want) && !state.profiling.measure_now && !wipe_stale {
            if std::mem::take(&mut self.warm_views_pending) {
                // Idle, with the picture up to date: the output shows the same view after.
                self.renderer.warm_views(&FrameInput { camera: state.camera(), look: state.look(), view: state.view });
                let _ = self.renderer.device().poll(wgpu::PollType::wait_indefinitely());
            }
            return false;
        }
        let started = std::time::Instant::now();
        self.renderer.resize(size.0, size.1);
        // Look B of an A/B wipe: only the passes from the earliest stage the two looks differ
        // in run again for B (Renderer::resume_stage; A's earlier targets are reused);
        // otherwise (shadow-map settings, SSAO on in one only) B gets a frame of its own. Either way A is rendered last, so the output
        // (and every read-back) is the document's look.
        let wipe_look = wipe_look.filter(|_| wipe_stale);
        let resume = wipe_look.as_ref().and_then(|b| Renderer::resume_stage(state.look(), b));
        let resumed = resume.is_some();
        if let Some(theirs) = &wipe_look
            && !resumed
        {
            self.renderer.render(&FrameInput { camera: state.camera(), look: theirs, view: state.view });
            self.copy_output_to_wipe(render_state, size);
        }
        // A's targets are still the last frame's when only B changed.
        let a_fresh = self.rendered == Some(want) && resumed && !measure && !state.profiling.measure_now;
        self.renderer.set_profiling(measure);
        if !a_fresh {
            self.renderer.render(&FrameInput { camera: state.camera(), look: state.look(), view: state.view });
        }
        if measure {
            self.renderer.set_profiling(false);
            state.profiling.last = self.renderer.last_timings().to_vec();
            state.profiling.last_frame = Some(state.frames_rendered);
            state.profiling.measured = Some(Measured { look: state.look().clone(), view: state.view, size });
        }
        if let Some(theirs) = &wipe_look
            && resumed
        {
            let stage = resume.expect("resumed means a resume stage");
            self.renderer.render_from(stage, &FrameInput { camera: state.camera(), look: theirs, view: state.view });
            self.copy_output_to_wipe(render_state, size);
            self.renderer
                .render_from(stage, &FrameInput { camera: state.camera(), look: state.look(), view: state.view });
        }
        if let Some(theirs) = wipe_look
            && let Some(w) = self.wipe.as_mut()
        {
            w.rendered = Some((theirs, want));
            self.wipe_resumed = resumed;
        }
        state.profiling.measure_now = false;
        // The time from the start of rendering to new pixels (the GPU done), for the Stats tab.
        let _ = self.renderer.device().poll(wgpu::PollType::wait_indefinitely());
        let stage = self.renderer.last_resumed().map_or("whole frame", |s| s.name());
        state.stats.push(state.frames_rendered, started.elapsed().as_secs_f64() * 1e3, stage, scale);
        state.frames_rendered += 1;
        self.rendered = Some(want);
        true
    }

    /// Copy the renderer's output (look B) into the wipe texture, (re)creating it at `size`.
    fn copy_output_to_wipe(&mut self, render_state: &egui_wgpu::RenderState, size: (u32, u32)) {
        let device = self.renderer.device();
        let output = self.renderer.output_texture();
        let fits = self.wipe.as_ref().is_some_and(|w| (w.texture.width(), w.texture.height()) == size);
        if !fits {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("viewport wipe (look B)"),
                size: output.size(),
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: output.format(),
                usage: wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_DST
                    | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[Display::FORMAT],
            });
            let display = Display::new(&texture);
            let mut egui_renderer = render_state.renderer.write();
            let texture_id = match &self.wipe {
                Some(old) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        device,
                        &display.view,
                        wgpu::FilterMode::Linear,
                        old.texture_id,
                    );
                    old.texture_id
                }
                None => egui_renderer.register_native_texture(device, &display.view, wgpu::FilterMode::Linear),
            };
            self.wipe = Some(WipeTexture { texture, _display: display, texture_id, rendered: None });
        }
        let Some(wipe) = &self.wipe else { return };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("wipe copy") });
        encoder.copy_texture_to_texture(output.as_image_copy(), wipe.texture.as_image_copy(), output.size());
        self.renderer.queue().submit([encoder.finish()]);
    }

    /// Look B's picture as sRGB RGBA8 bytes while an A/B wipe is shown.
    pub fn wipe_pixels(&self) -> Option<Vec<u8>> {
        let wipe = self.wipe.as_ref()?;
        wipe.rendered.as_ref()?;
        lookdev_renderer::gpu::read_texture(self.renderer.device(), self.renderer.queue(), &wipe.texture).ok()
    }

    /// Paint A left and B right of the wipe line, and let the line be dragged.
    fn paint_wipe(&self, ui: &egui::Ui, painter: &egui::Painter, rect: Rect, state: &mut EditorState) -> bool {
        let (Some(wipe), Some(compare)) = (&self.wipe, state.compare.active.as_mut()) else { return false };
        if !compare.wipe || wipe.rendered.is_none() {
            return false;
        }
        let split = compare.split.clamp(0.0, 1.0);
        let x = rect.left() + rect.width() * split;
        let uv = |a: f32, b: f32| Rect::from_min_max(Pos2::new(a, 0.0), Pos2::new(b, 1.0));
        painter.image(
            self.texture_id,
            Rect::from_min_max(rect.min, Pos2::new(x, rect.bottom())),
            uv(0.0, split),
            Color32::WHITE,
        );
        painter.image(
            wipe.texture_id,
            Rect::from_min_max(Pos2::new(x, rect.top()), rect.max),
            uv(split, 1.0),
            Color32::WHITE,
        );
        let handle = Rect::from_min_max(Pos2::new(x - 6.0, rect.top()), Pos2::new(x + 6.0, rect.bottom()));
        let response = ui
            .interact(handle, ui.scope_id().with("wipe line"), Sense::drag())
            .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
        if response.dragged()
            && let Some(pos) = response.interact_pointer_pos()
        {
            compare.split = ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0);
        }
        painter.line_segment([Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())], (2.0, Color32::WHITE));
        painter.circle_filled(Pos2::new(x, rect.center().y), 7.0, Color32::WHITE);
        let bottom = rect.bottom() - 8.0;
        overlay_text(painter, Pos2::new(x - 8.0, bottom), Align2::RIGHT_BOTTOM, "A: this look");
        overlay_text(painter, Pos2::new(x + 8.0, bottom), Align2::LEFT_BOTTOM, &format!("B: {}", compare.name()));
        true
    }

    /// Point egui at the renderer's output again when the renderer rebuilt it (on resize).
    fn update_display(&mut self, render_state: &egui_wgpu::RenderState) {
        let output = self.renderer.output_texture();
        if self.display.texture == *output {
            return;
        }
        self.display = Display::new(output);
        render_state.renderer.write().update_egui_texture_from_wgpu_texture(
            &render_state.device,
            &self.display.view,
            wgpu::FilterMode::Linear,
            self.texture_id,
        );
    }

    /// Mouse and keyboard to camera moves. The camera is edited on a copy and handed to the
    /// document's funnel once per frame, named after the gesture (one drag = one undo step);
    /// when several gestures act in one frame, the last one names the step.
    fn handle_input(&mut self, ui: &egui::Ui, response: &egui::Response, state: &mut EditorState) {
        if response.drag_started() || response.clicked() {
            // Take keyboard focus from the panels, so WASD and F reach the camera.
            response.request_focus();
        }
        if state.game_mode {
            Self::game_input(ui, response, state);
            return;
        }
        let mode = state.controller.mode;
        let mut camera = *state.camera();
        let mut step = Self::drag_gesture(ui, response, state, &mut camera);
        step = self.roll_gesture(ui, response, state, &mut camera).or(step);
        if response.hovered() {
            step = self.wheel_and_lock(ui, state, &mut camera).or(step);
        }
        if let Some(name) = step {
            state.set_camera(camera, name);
        }

        // Keys reach the camera while the pointer is over the view or the view has focus,
        // and no other widget (a text field, a slider) holds the keyboard.
        let focus = ui.memory(|m| m.focused());
        let keyboard_ours = focus.is_none_or(|id| id == response.id) && (response.hovered() || response.has_focus());
        if !keyboard_ours {
            return;
        }
        if self.keyboard_shortcuts(ui, state) == Shortcut::CameraReset {
            return;
        }
        Self::fly(ui, response, state, mode);
    }

    /// A drag on the view: the talk's middle-button gestures (with modifiers), or the
    /// mode's own (orbit and pan, or look around). Returns the undo step's name.
    fn drag_gesture(
        ui: &egui::Ui,
        response: &egui::Response,
        state: &EditorState,
        camera: &mut Camera,
    ) -> Option<&'static str> {
        let controller = &state.controller;
        let delta = response.drag_delta();
        let drag = glam::Vec2::new(delta.x, delta.y);
        let height = response.rect.height();
        if response.dragged_by(PointerButton::Middle) {
            // The talk's bindings: the middle button with modifiers (ui/bindings.rs).
            let gesture = Gesture::for_middle_button(ui.input(|i| i.modifiers), controller.angle_mode);
            gesture.apply(controller, camera, drag, height);
            return Some(gesture.step_name());
        }
        match controller.mode {
            CameraMode::Orbit if response.dragged_by(PointerButton::Primary) => {
                controller.orbit(camera, drag);
                Some("Orbit camera")
            }
            CameraMode::Orbit if response.dragged_by(PointerButton::Secondary) => {
                controller.pan(camera, drag, height);
                Some("Pan camera")
            }
            CameraMode::Fly
                if response.dragged_by(PointerButton::Secondary) || response.dragged_by(PointerButton::Primary) =>
            {
                controller.look(camera, drag);
                Some("Look around")
            }
            _ => None,
        }
    }

    /// The talk's X2 bindings: Ctrl+Alt+X2 sets the camera to the game's; while Ctrl+X2 is
    /// held, sideways motion rolls, and a click without motion levels the roll.
    fn roll_gesture(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        state: &EditorState,
        camera: &mut Camera,
    ) -> Option<&'static str> {
        let (x2_pressed, x2_down, x2_released, pointer_delta, modifiers) = ui.input(|i| {
            (
                i.pointer.button_pressed(PointerButton::Extra2),
                i.pointer.button_down(PointerButton::Extra2),
                i.pointer.button_released(PointerButton::Extra2),
                i.pointer.delta(),
                i.modifiers,
            )
        });
        let mut step = None;
        if response.hovered() && x2_pressed && modifiers.ctrl && modifiers.alt {
            *camera = state.game_camera.camera();
            step = Some("Set camera");
        } else if response.hovered() && x2_pressed && modifiers.ctrl {
            self.roll_moved = false;
            self.rolling = true;
        }
        if self.rolling && x2_down && pointer_delta.x != 0.0 {
            bindings::roll(camera, pointer_delta.x * 0.3);
            self.roll_moved = true;
            step = Some("Set roll");
        }
        if self.rolling && x2_released {
            if !self.roll_moved {
                bindings::level(camera);
                step = Some("Set roll");
            }
            self.rolling = false;
        }
        step
    }

    /// With the pointer over the view: the wheel dollies (or, in the focus tool's wheel
    /// mode, moves the target depth), and X1 locks the focus once; X1 with the middle
    /// button held (either pressed second) toggles lock live.
    fn wheel_and_lock(&mut self, ui: &egui::Ui, state: &mut EditorState, camera: &mut Camera) -> Option<&'static str> {
        let mut step = None;
        let scroll = ui.input(|i| i.smooth_scroll_delta.y + (i.zoom_delta() - 1.0) * 200.0);
        if scroll != 0.0 {
            let steps = scroll / 50.0;
            if state.focus.wheel_sets_focus {
                // The talk's "target depth" on the wheel: up pushes the focus away.
                state.nudge_focal_depth(steps);
            } else {
                match state.controller.mode {
                    CameraMode::Orbit => state.controller.dolly(camera, steps),
                    CameraMode::Fly => state.controller.push(camera, steps),
                }
                step = Some("Dolly camera");
            }
        }
        let (x1_pressed, x1_down, middle_pressed, middle_down, pos) = ui.input(|i| {
            (
                i.pointer.button_pressed(PointerButton::Extra1),
                i.pointer.button_down(PointerButton::Extra1),
                i.pointer.button_pressed(PointerButton::Middle),
                i.pointer.button_down(PointerButton::Middle),
                i.pointer.interact_pos().or(i.pointer.hover_pos()),
            )
        });
        if (x1_pressed && middle_down) || (middle_pressed && x1_down) {
            self.toggle_lock_live(state, pos);
        } else if x1_pressed {
            self.lock_once(state, pos);
        }
        step
    }

    /// The view's keys: F orbit/fly, Ctrl+Alt+A angle mode, Ctrl+R level the roll, the
    /// focus tools' keyboard alternatives (T wheel mode, L lock once, Shift+L lock live,
    /// [ / ] target depth nearer / farther), Home reset the camera (Ctrl+Alt+Home: to the
    /// game camera).
    fn keyboard_shortcuts(&mut self, ui: &egui::Ui, state: &mut EditorState) -> Shortcut {
        // L's own event says whether Shift was down: in a slow frame the key can be pressed
        // and Shift released again before the frame reads the modifiers.
        let keys = ui.input(|i| {
            let ctrl_alt = i.modifiers.ctrl && i.modifiers.alt;
            let l_presses = |shift: bool| {
                i.events.iter().any(|e| {
                    matches!(e, egui::Event::Key { key: Key::L, pressed: true, repeat: false, modifiers, .. }
                        if modifiers.shift == shift)
                })
            };
            ViewKeys {
                toggle_mode: i.key_pressed(Key::F),
                home: i.key_pressed(Key::Home),
                ctrl_alt,
                angle_mode: ctrl_alt && i.key_pressed(Key::A),
                level_roll: i.modifiers.ctrl && !i.modifiers.alt && i.key_pressed(Key::R),
                wheel_tool: i.key_pressed(Key::T),
                lock_once: l_presses(false),
                lock_live: l_presses(true),
                focus_steps: i.num_presses(Key::CloseBracket) as f32 - i.num_presses(Key::OpenBracket) as f32,
                pointer: i.pointer.hover_pos(),
            }
        });
        if keys.toggle_mode {
            state.controller.mode = state.controller.mode.toggled();
        }
        if keys.angle_mode {
            state.controller.angle_mode = !state.controller.angle_mode;
        }
        if keys.level_roll {
            let mut camera = *state.camera();
            bindings::level(&mut camera);
            state.set_camera(camera, "Set roll");
        }
        if keys.wheel_tool {
            state.focus.wheel_sets_focus = !state.focus.wheel_sets_focus;
        }
        if keys.lock_live {
            self.toggle_lock_live(state, keys.pointer);
        } else if keys.lock_once {
            self.lock_once(state, keys.pointer);
        }
        if keys.focus_steps != 0.0 {
            state.nudge_focal_depth(keys.focus_steps);
        }
        if !keys.home {
            return Shortcut::None;
        }
        if keys.ctrl_alt {
            // The keyboard alternative of the talk's set camera (Ctrl+Alt+X2).
            state.set_free_camera_to_game_camera();
        } else {
            state.reset_camera();
        }
        Shortcut::CameraReset
    }

    /// Fly mode with the right button held on the view (it need not have moved yet): WASD
    /// along the view, E / Q up and down, Shift faster. `mode` is the mode the frame began
    /// in.
    fn fly(ui: &egui::Ui, response: &egui::Response, state: &mut EditorState, mode: CameraMode) {
        let flying = mode == CameraMode::Fly
            && response.is_pointer_button_down_on()
            && ui.input(|i| i.pointer.button_down(PointerButton::Secondary));
        if !flying {
            return;
        }
        let input = ui.input(|i| {
            let axis = |pos: Key, neg: Key| f32::from(u8::from(i.key_down(pos))) - f32::from(u8::from(i.key_down(neg)));
            FlyInput {
                forward: axis(Key::W, Key::S),
                right: axis(Key::D, Key::A),
                up: axis(Key::E, Key::Q),
                fast: i.modifiers.shift,
                dt: i.stable_dt,
            }
        });
        let mut camera = *state.camera();
        if state.controller.fly(&mut camera, input) {
            state.set_camera(camera, "Fly camera");
            // Keep moving while the keys are held.
            ui.ctx().request_repaint();
        }
    }

    /// Game mode: any drag pans the ground under the pointer, the wheel zooms, WASD or
    /// the arrows pan; the pitch stays the game's.
    fn game_input(ui: &egui::Ui, response: &egui::Response, state: &mut EditorState) {
        let height = response.rect.height();
        let before = state.game_camera;
        if response.dragged() {
            let d = response.drag_delta();
            state.game_camera.pan(glam::Vec2::new(d.x, d.y), height);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                state.game_camera.zoom(scroll / 50.0);
            }
        }
        if response.hovered() || response.has_focus() {
            let (x, y, dt) = ui.input(|i| {
                let axis = |a: Key, b: Key, c: Key, d: Key| {
                    f32::from(u8::from(i.key_down(a) || i.key_down(b)))
                        - f32::from(u8::from(i.key_down(c) || i.key_down(d)))
                };
                (
                    axis(Key::D, Key::ArrowRight, Key::A, Key::ArrowLeft),
                    axis(Key::S, Key::ArrowDown, Key::W, Key::ArrowUp),
                    i.stable_dt,
                )
            });
            if x != 0.0 || y != 0.0 {
                // Across the view in about two seconds.
                let points_per_s = height * 0.5;
                state.game_camera.pan(glam::Vec2::new(-x, -y) * points_per_s * dt.min(0.1), height);
                ui.ctx().request_repaint();
            }
        }
        if state.game_camera != before {
            state.sync_shown();
            state.mark_changed();
        }
    }

    /// Where `pos` (points) is on the picture, as a fraction of it; None off the picture or
    /// before the first frame.
    fn uv_at(&self, pos: Option<Pos2>) -> Option<[f32; 2]> {
        let rect = self.rect?;
        let pos = pos.filter(|p| rect.contains(*p))?;
        let uv = (pos - rect.min) / rect.size();
        Some([uv.x, uv.y])
    }

    /// Focal depth := the depth under `uv` of the last rendered frame (sky: unchanged).
    /// Returns the depth read.
    fn lock_at(&self, state: &mut EditorState, uv: [f32; 2]) -> Option<f32> {
        let rendered = self.rendered?;
        let (x, y) = pixel_of_uv(uv, rendered.size);
        match self.renderer.depth_at_pixel(x, y) {
            Ok(Some(depth)) => {
                state.set_focal_depth(depth);
                state.focus.last_lock = Some(format!("Locked focus at {depth:.2} m (pixel {x}, {y})."));
                Some(depth)
            }
            Ok(None) => {
                state.focus.last_lock = Some("Sky under the cursor: focus unchanged.".to_string());
                None
            }
            Err(e) => {
                log::warn!("cannot read the depth under the cursor: {e}");
                None
            }
        }
    }

    /// Lock once at `pos` (the cursor; the view's centre when it is off the picture). While
    /// lock live is on this also moves its pin there.
    fn lock_once(&self, state: &mut EditorState, pos: Option<Pos2>) {
        let uv = self.uv_at(pos).unwrap_or([0.5, 0.5]);
        if state.focus.lock_live {
            state.focus.pin = Some(uv);
        }
        self.lock_at(state, uv);
    }

    /// Lock live on (pinned at `pos`, or the view's centre) or off.
    fn toggle_lock_live(&mut self, state: &mut EditorState, pos: Option<Pos2>) {
        let focus = &mut state.focus;
        focus.lock_live = !focus.lock_live;
        if focus.lock_live {
            focus.pin = Some(self.uv_at(pos).unwrap_or([0.5, 0.5]));
            self.live_read = None;
        }
    }

    /// Lock live: once per rendered frame (or when the pin moved), focus on the depth under
    /// the pin. One texel is read back; the look changes only when the depth differs.
    fn lock_live(&mut self, ui: &egui::Ui, state: &mut EditorState) {
        if !state.focus.lock_live {
            self.live_read = None;
            return;
        }
        let (Some(rendered), Some(pin)) = (self.rendered, state.focus.pin) else {
            return;
        };
        let pixel = pixel_of_uv(pin, rendered.size);
        let key = (state.frames_rendered, pixel);
        if self.live_read == Some(key) {
            return;
        }
        self.live_read = Some(key);
        let before = state.look().dof.focal_depth_m;
        self.lock_at(state, pin);
        if state.look().dof.focal_depth_m != before {
            // Render the new focus.
            ui.ctx().request_repaint();
        }
    }

    /// Read the depth histogram the DoF panel asked for, when the depth map or the range
    /// changed since the last one (a full read-back: never on frames that render nothing
    /// new, and at most four a second while a mouse button is held).
    fn update_histogram(&mut self, ui: &egui::Ui, state: &mut EditorState) {
        let Some(range_m) = state.dof_plot.wanted_range_m.take() else {
            return;
        };
        let Some(rendered) = self.rendered else {
            return;
        };
        let current = state.dof_plot.histogram.as_ref().is_some_and(|h| {
            h.range_m == range_m
                && h.camera == *state.camera()
                && h.scene_revision == self.scene_revision
                && h.size == rendered.size
        });
        if current {
            return;
        }
        let (now, held) = ui.input(|i| (i.time, i.pointer.any_down()));
        if held && now - self.histogram_time < 0.25 {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(250));
            return;
        }
        self.histogram_time = now;
        match self.renderer.depth_histogram(DEPTH_HISTOGRAM_BINS, range_m) {
            Ok(counts) => {
                state.dof_plot.histogram = Some(DepthHistogram {
                    range_m,
                    counts,
                    camera: *state.camera(),
                    scene_revision: self.scene_revision,
                    size: rendered.size,
                });
                // The panel was drawn before this frame's histogram: show it.
                ui.ctx().request_repaint();
            }
            Err(e) => log::warn!("cannot read the depth histogram: {e}"),
        }
    }

    /// The LOCK LIVE badge at the top centre and a marker on the pinned point.
    fn lock_live_badge(&self, painter: &egui::Painter, rect: Rect, state: &EditorState) {
        let text = format!("LOCK LIVE · focus {:.2} m · X1+MMB or Shift+L to stop", state.look().dof.focal_depth_m);
        let font = FontId::proportional(13.0);
        let galley = painter.layout_no_wrap(text, font, Color32::BLACK);
        let center = Pos2::new(rect.center().x, rect.top() + 46.0);
        let badge = Rect::from_center_size(center, galley.size() + Vec2::new(16.0, 6.0));
        painter.rect_filled(badge, 4.0, Color32::from_rgb(255, 170, 40));
        painter.galley(badge.min + Vec2::new(8.0, 3.0), galley, Color32::BLACK);
        if let Some(pin) = state.focus.pin {
            let p = rect.min + Vec2::new(pin[0], pin[1]) * rect.size();
            let stroke = egui::Stroke::new(1.5, Color32::from_rgb(255, 170, 40));
            painter.circle_stroke(p, 7.0, stroke);
            painter.line_segment([p - Vec2::X * 11.0, p - Vec2::X * 4.0], stroke);
            painter.line_segment([p + Vec2::X * 4.0, p + Vec2::X * 11.0], stroke);
            painter.line_segment([p - Vec2::Y * 11.0, p - Vec2::Y * 4.0], stroke);
            painter.line_segment([p + Vec2::Y * 4.0, p + Vec2::Y * 11.0], stroke);
        }
    }

    /// Numbers under the legend the renderer draws in the heatmap view: one per light count,
    /// the last cell meaning "budget or more". Labels thin out when cells are too narrow.
    fn heatmap_legend(&self, painter: &egui::Painter, rect: Rect, budget: u32) {
        let Some(rendered) = self.rendered else {
            return;
        };
        // The picture is stretched over `rect`: output pixels to points.
        let scale = Vec2::new(rect.width() / rendered.size.0 as f32, rect.height() / rendered.size.1 as f32);
        let cell = LEGEND_CELL_PX * scale.x;
        let text_w = 7.0 * (budget.to_string().len() as f32 + 1.0);
        let every = ((text_w / cell.max(1e-3)).ceil() as u32).max(1);
        let top = rect.bottom() - (LEGEND_MARGIN_PX + LEGEND_CELL_PX) * scale.y - 2.0;
        for i in 0..=budget {
            let last = i == budget;
            // Every `every`-th count, and never one crowding the last label.
            if !last && (i % every != 0 || budget - i < every) {
                continue;
            }
            let text = if last { format!("{budget}+") } else { i.to_string() };
            let x = rect.left() + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (i as f32 + 0.5)) * scale.x;
            overlay_text(painter, Pos2::new(x, top), Align2::CENTER_BOTTOM, &text);
        }
        let caption_x = rect.left() + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (budget as f32 + 1.0)) * scale.x + 8.0;
        overlay_text(
            painter,
            Pos2::new(caption_x, rect.bottom() - (LEGEND_MARGIN_PX + LEGEND_CELL_PX * 0.5) * scale.y),
            Align2::LEFT_CENTER,
            "lights per pixel",
        );
    }
}

/// Text with a dark shadow, readable over any picture.
fn overlay_text(painter: &egui::Painter, pos: Pos2, align: Align2, text: &str) {
    let font = FontId::proportional(12.0);
    painter.text(pos + Vec2::new(1.0, 1.0), align, text, font.clone(), Color32::from_black_alpha(200));
    painter.text(pos, align, text, font, Color32::from_gray(235));
}

/// What the view's keys asked for in one frame (`Viewport::keyboard_shortcuts`).
struct ViewKeys {
    toggle_mode: bool,
    home: bool,
    ctrl_alt: bool,
    angle_mode: bool,
    level_roll: bool,
    wheel_tool: bool,
    lock_once: bool,
    lock_live: bool,
    /// `]` presses less `[` presses: target depth steps farther.
    focus_steps: f32,
    pointer: Option<Pos2>,
}

/// Whether a shortcut reset the camera, which ends the frame's camera input.
#[derive(PartialEq, Eq)]
enum Shortcut {
    None,
    CameraReset,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pointer_maps_to_output_pixels_at_any_pixels_per_point() {
        // A 400 x 300 point rect rendered at 2 pixels per point: 800 x 600 pixels.
        let rect = Rect::from_min_size(Pos2::new(100.0, 50.0), Vec2::new(400.0, 300.0));
        let size = Viewport::size_px(rect, 2.0);
        assert_eq!(size, (800, 600));
        assert_eq!(pixel_at(rect, size, Pos2::new(100.0, 50.0)), Some((0, 0)));
        assert_eq!(pixel_at(rect, size, Pos2::new(300.25, 200.0)), Some((400, 300)));
        assert_eq!(pixel_at(rect, size, Pos2::new(500.0, 350.0)), Some((799, 599)));
        assert_eq!(pixel_at(rect, size, Pos2::new(99.0, 60.0)), None);
        // At one pixel per point a point is a pixel.
        let size = Viewport::size_px(rect, 1.0);
        assert_eq!(pixel_at(rect, size, Pos2::new(110.5, 60.5)), Some((10, 10)));
    }
}
