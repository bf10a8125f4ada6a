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
//!
//! Input handling is in `input.rs`, the focus tools' read-backs in `focus.rs`, what is
//! painted over the picture in `overlays.rs`, the look's HDRI and creative LUT read for the
//! renderer in `look_files.rs`.

mod focus;
mod input;
mod look_files;
mod overlays;
pub mod volume_gizmo;

use egui::{Align2, Color32, Pos2, Rect, Sense, Vec2};
use lookdev_renderer::{DebugView, FrameInput, GpuError, LookSettings, Renderer};

use crate::state::{EditorState, Measured};
use overlays::{camera_path_gizmo, light_volume_outline, overlay_text};

/// Smallest render size, pixels per side.
pub const MIN_SIZE_PX: u32 = 64;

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
    /// A drag on the selected look volume's handle, while it lasts.
    volume_drag: Option<volume_gizmo::VolumeDrag>,
    /// The HDRI the rendered look names, read when its path changes.
    look_files: look_files::LookFileSync,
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
            volume_drag: None,
            look_files: look_files::LookFileSync::default(),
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

    /// The overlay's lines about the look's files (look_files.rs).
    pub fn file_messages(&self) -> Vec<String> {
        self.look_files.messages().map(str::to_string).collect()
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
        if !gesture && state.profiling.auto_wants(state.rendered_look(), state.view, size) {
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
        volume_gizmo::draw_selected_volume(&painter, rect, state);
        if state.view == DebugView::Heatmap {
            self.heatmap_legend(&painter, rect, state.rendered_look().heatmap.budget);
        }
        overlay_text(&painter, rect.left_top() + Vec2::new(8.0, 6.0), Align2::LEFT_TOP, state.controller.mode.hint());
        let focus_hint = if state.focus.wheel_sets_focus {
            format!("{} · focus {:.2} m", state.focus.hint(), state.look().dof.focal_depth_m)
        } else {
            state.focus.hint().to_string()
        };
        overlay_text(&painter, rect.left_top() + Vec2::new(8.0, 22.0), Align2::LEFT_TOP, &focus_hint);
        for (i, message) in self.look_files.messages().enumerate() {
            let at = rect.left_top() + Vec2::new(8.0, 38.0 + 16.0 * i as f32);
            overlay_text(&painter, at, Align2::LEFT_TOP, message);
        }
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
        // The volumes view's shapes (the renderer uploads them only when they change).
        self.renderer.set_volume_shapes(&crate::volumes::render_shapes(&state.session.document().volumes.volumes));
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
                self.renderer.warm_views(&FrameInput {
                    camera: state.camera(),
                    look: state.rendered_look(),
                    view: state.view,
                });
                let _ = self.renderer.device().poll(wgpu::PollType::wait_indefinitely());
            }
            return false;
        }
        let started = std::time::Instant::now();
        self.look_files.sync(&mut self.renderer, state);
        self.renderer.resize(size.0, size.1);
        // Look B of an A/B wipe: only the passes from the earliest stage the two looks differ
        // in run again for B (Renderer::resume_stage; A's earlier targets are reused);
        // otherwise (shadow-map settings, SSAO on in one only) B gets a frame of its own. Either way A is rendered last, so the output
        // (and every read-back) is the document's look.
        let wipe_look = wipe_look.filter(|_| wipe_stale);
        let resume = wipe_look.as_ref().and_then(|b| Renderer::resume_stage(state.rendered_look(), b));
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
            self.renderer.render(&FrameInput { camera: state.camera(), look: state.rendered_look(), view: state.view });
        }
        if measure {
            self.renderer.set_profiling(false);
            state.profiling.last = self.renderer.last_timings().to_vec();
            state.profiling.last_frame = Some(state.frames_rendered);
            state.profiling.measured = Some(Measured { look: state.rendered_look().clone(), view: state.view, size });
        }
        if let Some(theirs) = &wipe_look
            && resumed
        {
            let stage = resume.expect("resumed means a resume stage");
            self.renderer.render_from(stage, &FrameInput { camera: state.camera(), look: theirs, view: state.view });
            self.copy_output_to_wipe(render_state, size);
            self.renderer.render_from(
                stage,
                &FrameInput { camera: state.camera(), look: state.rendered_look(), view: state.view },
            );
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
