//! Pointer and keyboard input in the viewport: drags, rolls and the wheel as camera moves
//! (one gesture = one undo step), the view's shortcuts, fly and game-camera movement, and
//! the focus tools' keys and buttons.

use egui::{Key, PointerButton, Pos2};
use lookdev_renderer::Camera;

use super::Viewport;
use crate::camera_control::{CameraMode, FlyInput};
use crate::state::EditorState;
use crate::ui::bindings::{self, Gesture};

impl Viewport {
    /// Mouse and keyboard to camera moves. The camera is edited on a copy and handed to the
    /// document's funnel once per frame, named after the gesture (one drag = one undo step);
    /// when several gestures act in one frame, the last one names the step.
    pub(super) fn handle_input(&mut self, ui: &egui::Ui, response: &egui::Response, state: &mut EditorState) {
        if response.drag_started() || response.clicked() {
            // Take keyboard focus from the panels, so WASD and F reach the camera.
            response.request_focus();
        }
        if state.game_mode {
            Self::game_input(ui, response, state);
            return;
        }
        if self.volume_gizmo_input(ui, response, state) {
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
