//! The bridge between the editor and the renderer: owns the [`Renderer`] and the egui texture
//! its output is shown through. Each frame [`Viewport::show`] takes the space left in the
//! central panel, sizes the renderer to it in physical pixels, turns pointer and keyboard
//! input into camera moves, renders a new frame only when the state's revision, the scene or
//! the size changed, and paints the picture with the overlays (heatmap legend labels, the
//! camera hint line).
//!
//! egui-wgpu samples native textures as gamma-encoded `Rgba8Unorm`, while the renderer's
//! output is `Rgba8UnormSrgb` (sampling it through its own view would decode to linear and
//! the picture would show too dark). The output texture allows an `Rgba8Unorm` view of the
//! same bytes, so egui is given that view: nothing is copied. The renderer rebuilds its
//! output on resize; the viewport then registers the new texture's view under the same id.

use egui::{Align2, Color32, FontId, Key, PointerButton, Pos2, Rect, Sense, Vec2};
use lookdev_renderer::{DebugView, FrameInput, GpuError, Renderer};

use crate::state::{CameraMode, EditorState, FlyInput, Measured};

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
        Display {
            texture: output.clone(),
            view,
        }
    }
}

pub struct Viewport {
    renderer: Renderer,
    display: Display,
    texture_id: egui::TextureId,
    scene_revision: u64,
    rendered: Option<Rendered>,
    /// The rectangle the picture was last painted in, points.
    rect: Option<Rect>,
}

impl Viewport {
    /// A renderer on egui's device with `state`'s scene, its output registered with egui.
    pub fn new(
        render_state: &egui_wgpu::RenderState,
        state: &mut EditorState,
    ) -> Result<Viewport, GpuError> {
        let device = &render_state.device;
        let mut renderer = Renderer::new(device, &render_state.queue, MIN_SIZE_PX, MIN_SIZE_PX)?;
        renderer.set_scene(&state.scene);
        state.profiling.available = renderer.can_profile();
        state.profiling.software_adapter =
            render_state.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let display = Display::new(renderer.output_texture());
        let texture_id = render_state.renderer.write().register_native_texture(
            device,
            &display.view,
            wgpu::FilterMode::Linear,
        );
        Ok(Viewport {
            renderer,
            display,
            texture_id,
            scene_revision: state.scene_revision(),
            rendered: None,
            rect: None,
        })
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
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
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        render_state: &egui_wgpu::RenderState,
    ) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Viewport"));
        self.rect = Some(rect);

        self.handle_input(ui, &response, state);

        let size = Self::size_px(rect, ui.ctx().pixels_per_point());
        // One measurement per finished gesture: not while a mouse button is held.
        let gesture = ui.input(|i| i.pointer.any_down());
        if !gesture && state.profiling.auto_wants(&state.look, state.view, size) {
            state.profiling.measure_now = true;
        }
        if self.render_if_needed(state, size) {
            self.update_display(render_state);
        }

        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_gray(20));
        if self.rendered.is_some() {
            let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
            painter.image(self.texture_id, rect, uv, Color32::WHITE);
        }
        if state.view == DebugView::Heatmap {
            self.heatmap_legend(&painter, rect, state.look.heatmap.budget);
        }
        overlay_text(
            &painter,
            rect.left_top() + Vec2::new(8.0, 6.0),
            Align2::LEFT_TOP,
            state.controller.mode.hint(),
        );
        let mode = format!("{} · {}", state.controller.mode.label(), state.view.name());
        overlay_text(
            &painter,
            rect.right_top() + Vec2::new(-8.0, 6.0),
            Align2::RIGHT_TOP,
            &mode,
        );
    }

    /// Render when the picture is out of date; returns whether it rendered.
    fn render_if_needed(&mut self, state: &mut EditorState, size: (u32, u32)) -> bool {
        if state.scene_revision() != self.scene_revision {
            self.renderer.set_scene(&state.scene);
            self.scene_revision = state.scene_revision();
        }
        let want = Rendered {
            revision: state.revision(),
            scene_revision: self.scene_revision,
            size,
        };
        let measure = state.profiling.wants(state.frames_rendered);
        if self.rendered == Some(want) && !state.profiling.measure_now {
            return false;
        }
        self.renderer.resize(size.0, size.1);
        self.renderer.set_profiling(measure);
        self.renderer.render(&FrameInput {
            camera: &state.camera,
            look: &state.look,
            view: state.view,
        });
        if measure {
            self.renderer.set_profiling(false);
            state.profiling.last = self.renderer.last_timings().to_vec();
            state.profiling.last_frame = Some(state.frames_rendered);
            state.profiling.measured = Some(Measured {
                look: state.look.clone(),
                view: state.view,
                size,
            });
        }
        state.profiling.measure_now = false;
        state.frames_rendered += 1;
        self.rendered = Some(want);
        true
    }

    /// Point egui at the renderer's output again when the renderer rebuilt it (on resize).
    fn update_display(&mut self, render_state: &egui_wgpu::RenderState) {
        let output = self.renderer.output_texture();
        if self.display.texture == *output {
            return;
        }
        self.display = Display::new(output);
        render_state
            .renderer
            .write()
            .update_egui_texture_from_wgpu_texture(
                &render_state.device,
                &self.display.view,
                wgpu::FilterMode::Linear,
                self.texture_id,
            );
    }

    /// Mouse and keyboard to camera moves.
    fn handle_input(&self, ui: &egui::Ui, response: &egui::Response, state: &mut EditorState) {
        let height = response.rect.height();
        let controller = state.controller.clone();
        let camera = &mut state.camera;
        let mode = controller.mode;
        let delta = response.drag_delta();
        if response.drag_started() || response.clicked() {
            // Take keyboard focus from the panels, so WASD and F reach the camera.
            response.request_focus();
        }
        match mode {
            CameraMode::Orbit => {
                if response.dragged_by(PointerButton::Primary) {
                    controller.orbit(camera, glam::Vec2::new(delta.x, delta.y));
                } else if response.dragged_by(PointerButton::Secondary)
                    || response.dragged_by(PointerButton::Middle)
                {
                    controller.pan(camera, glam::Vec2::new(delta.x, delta.y), height);
                }
            }
            CameraMode::Fly => {
                if response.dragged_by(PointerButton::Secondary)
                    || response.dragged_by(PointerButton::Primary)
                {
                    controller.look(camera, glam::Vec2::new(delta.x, delta.y));
                } else if response.dragged_by(PointerButton::Middle) {
                    controller.pan(camera, glam::Vec2::new(delta.x, delta.y), height);
                }
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y + (i.zoom_delta() - 1.0) * 200.0);
            if scroll != 0.0 {
                let steps = scroll / 50.0;
                match mode {
                    CameraMode::Orbit => controller.dolly(camera, steps),
                    CameraMode::Fly => controller.push(camera, steps),
                }
            }
        }

        // Keys reach the camera while the pointer is over the view or the view has focus,
        // and no other widget (a text field, a slider) holds the keyboard.
        let focus = ui.memory(|m| m.focused());
        let keyboard_ours = focus.is_none_or(|id| id == response.id)
            && (response.hovered() || response.has_focus());
        if !keyboard_ours {
            return;
        }
        let (toggle, home) = ui.input(|i| (i.key_pressed(Key::F), i.key_pressed(Key::Home)));
        if toggle {
            state.controller.mode = mode.toggled();
        }
        if home {
            state.reset_camera();
            return;
        }
        // Holding the right button on the view is enough; it need not have moved yet.
        let flying = mode == CameraMode::Fly
            && response.is_pointer_button_down_on()
            && ui.input(|i| i.pointer.button_down(PointerButton::Secondary));
        if flying {
            let input = ui.input(|i| {
                let axis = |pos: Key, neg: Key| {
                    f32::from(u8::from(i.key_down(pos))) - f32::from(u8::from(i.key_down(neg)))
                };
                FlyInput {
                    forward: axis(Key::W, Key::S),
                    right: axis(Key::D, Key::A),
                    up: axis(Key::E, Key::Q),
                    fast: i.modifiers.shift,
                    dt: i.stable_dt,
                }
            });
            if controller.fly(&mut state.camera, input) {
                // Keep moving while the keys are held.
                ui.ctx().request_repaint();
            }
        }
    }

    /// Numbers under the legend the renderer draws in the heatmap view: one per light count,
    /// the last cell meaning "budget or more". Labels thin out when cells are too narrow.
    fn heatmap_legend(&self, painter: &egui::Painter, rect: Rect, budget: u32) {
        let Some(rendered) = self.rendered else {
            return;
        };
        // The picture is stretched over `rect`: output pixels to points.
        let scale = Vec2::new(
            rect.width() / rendered.size.0 as f32,
            rect.height() / rendered.size.1 as f32,
        );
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
            let text = if last {
                format!("{budget}+")
            } else {
                i.to_string()
            };
            let x = rect.left() + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (i as f32 + 0.5)) * scale.x;
            overlay_text(painter, Pos2::new(x, top), Align2::CENTER_BOTTOM, &text);
        }
        let caption_x = rect.left()
            + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (budget as f32 + 1.0)) * scale.x
            + 8.0;
        overlay_text(
            painter,
            Pos2::new(
                caption_x,
                rect.bottom() - (LEGEND_MARGIN_PX + LEGEND_CELL_PX * 0.5) * scale.y,
            ),
            Align2::LEFT_CENTER,
            "lights per pixel",
        );
    }
}

/// Text with a dark shadow, readable over any picture.
fn overlay_text(painter: &egui::Painter, pos: Pos2, align: Align2, text: &str) {
    let font = FontId::proportional(12.0);
    painter.text(
        pos + Vec2::new(1.0, 1.0),
        align,
        text,
        font.clone(),
        Color32::from_black_alpha(200),
    );
    painter.text(pos, align, text, font, Color32::from_gray(235));
}
