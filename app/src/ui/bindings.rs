//! The talk's camera bindings ("Real-time editing in-game": Camera = middle mouse button,
//! duck depth, alt target, alt camera, fly depth, field of view, target depth, lock once,
//! lock live, set roll, set camera, angle mode), what each means in the editor, their
//! keyboard alternatives, and the F1 cheat sheet that lists every shortcut.
//!
//! The talk names the bindings but not what they do; lookdev's meanings:
//! - camera (MMB drag): orbit the target; in angle mode, turn the view around the eye;
//! - duck depth (Shift+MMB, vertical): move the eye towards or away from the target;
//! - alt target (Alt+MMB): aim: move the target across the view, the eye stays;
//! - alt camera (Ctrl+MMB): move eye and target together across the view (truck/pedestal);
//! - fly depth (Ctrl+Alt+MMB, vertical): move eye and target together along the view axis;
//! - field of view (Alt+Shift+MMB, vertical): the vertical FOV, 5° to 120°;
//! - set roll (Ctrl+X2, horizontal; a click levels the horizon);
//! - set camera (Ctrl+Alt+X2, or Ctrl+Alt+Home): the free camera back to the game camera;
//! - angle mode (Ctrl+Alt+A): toggles what the plain camera drag does.

use egui::Modifiers;
use glam::{Quat, Vec2, Vec3};
use lookdev_renderer::Camera;

use crate::camera_control::CameraController;

/// A middle-button camera gesture, by the modifiers held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gesture {
    Orbit,
    LookAround,
    DuckDepth,
    AltTarget,
    AltCamera,
    FlyDepth,
    FieldOfView,
}

impl Gesture {
    /// The gesture a middle-button drag makes with `modifiers` held.
    pub fn for_middle_button(modifiers: Modifiers, angle_mode: bool) -> Gesture {
        let (ctrl, alt, shift) = (modifiers.ctrl || modifiers.command, modifiers.alt, modifiers.shift);
        match (ctrl, alt, shift) {
            (true, true, _) => Gesture::FlyDepth,
            (true, false, _) => Gesture::AltCamera,
            (false, true, true) => Gesture::FieldOfView,
            (false, true, false) => Gesture::AltTarget,
            (false, false, true) => Gesture::DuckDepth,
            (false, false, false) if angle_mode => Gesture::LookAround,
            (false, false, false) => Gesture::Orbit,
        }
    }

    /// The undo step's name.
    pub fn step_name(self) -> &'static str {
        match self {
            Gesture::Orbit => "Orbit camera",
            Gesture::LookAround => "Look around",
            Gesture::DuckDepth => "Duck depth",
            Gesture::AltTarget => "Alt target",
            Gesture::AltCamera => "Alt camera",
            Gesture::FlyDepth => "Fly depth",
            Gesture::FieldOfView => "Field of view",
        }
    }

    /// Move `camera` by a drag of `delta` points in a view `height` points tall.
    pub fn apply(self, controller: &CameraController, camera: &mut Camera, delta: Vec2, height: f32) {
        match self {
            Gesture::Orbit => controller.orbit(camera, delta),
            Gesture::LookAround => controller.look(camera, delta),
            Gesture::AltCamera => controller.pan(camera, delta, height),
            Gesture::DuckDepth => controller.dolly(camera, -delta.y / 40.0),
            Gesture::FlyDepth => controller.push(camera, -delta.y / 20.0),
            Gesture::AltTarget => {
                // Aim: the target slides across the view plane, the eye stays put.
                let forward = camera.target - camera.eye;
                let distance = forward.length().max(1e-4);
                let right = forward.cross(camera.up).normalize_or(Vec3::X);
                let up = right.cross(forward).normalize_or(Vec3::Y);
                let metres_per_point = 2.0 * distance * (camera.fov_y_rad * 0.5).tan() / height.max(1.0);
                camera.target += (right * delta.x - up * delta.y) * metres_per_point;
                controller.update_clip_planes(camera);
            }
            Gesture::FieldOfView => {
                let deg = (camera.fov_y_rad.to_degrees() + delta.y * 0.2).clamp(5.0, 120.0);
                camera.fov_y_rad = deg.to_radians();
            }
        }
    }
}

/// Roll the camera around its view axis by `degrees` (set roll).
pub fn roll(camera: &mut Camera, degrees: f32) {
    let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
    camera.up = (Quat::from_axis_angle(forward, degrees.to_radians()) * camera.up).normalize_or(Vec3::Y);
}

/// Level the horizon (roll 0): up is the world's up, or as close as the view allows.
pub fn level(camera: &mut Camera) {
    let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
    camera.up = if forward.y.abs() > 0.999 { Vec3::Z } else { Vec3::Y };
}

/// Every shortcut of the editor: (binding, keyboard alternative, what it does).
pub const CHEAT_SHEET: &[(&str, &str, &str)] = &[
    ("MMB drag (camera)", "LMB drag", "orbit the target (angle mode: turn the view around the eye)"),
    ("Shift+MMB (duck depth)", "wheel", "move the eye towards / away from the target"),
    ("Alt+MMB (alt target)", "", "aim: move the target across the view"),
    ("Ctrl+MMB (alt camera)", "RMB drag", "move eye and target across the view"),
    ("Ctrl+Alt+MMB (fly depth)", "W / S in fly mode", "move eye and target along the view axis"),
    ("Alt+Shift+MMB (field of view)", "", "vertical field of view, 5° to 120°"),
    ("wheel (target depth)", "[ / ]", "in focus-tool mode (T): the focal depth nearer / farther"),
    ("X1 (lock once)", "L", "focus on the depth under the cursor (story mode: a focal-depth key)"),
    ("X1+MMB (lock live)", "Shift+L", "keep focusing on the depth under the pin while the camera moves"),
    ("Ctrl+X2 (set roll)", "Ctrl+R levels", "drag sideways to roll; a click levels the horizon"),
    ("Ctrl+Alt+X2 (set camera)", "Ctrl+Alt+Home", "the free camera back to the game camera"),
    ("Ctrl+Alt+A (angle mode)", "", "toggle what the plain camera drag does"),
    ("F", "", "orbit / fly camera"),
    ("Home", "", "frame the scene (the scene's own camera); over the timeline: the whole shot"),
    ("K", "", "key the camera at the playhead (story mode)"),
    ("Space, Left/Right, Up/Down", "", "play/pause, step a frame, next/previous key"),
    ("Delete, Ctrl+C, Ctrl+V", "", "delete, copy, paste keys at the playhead"),
    ("Ctrl+Z, Ctrl+Shift+Z", "Ctrl+Y", "undo, redo (Edit menu names the step)"),
    ("Ctrl+N, Ctrl+O, Ctrl+S, Ctrl+Shift+S", "", "new, open, save, save as"),
    ("Ctrl+Q", "", "quit (asks about unsaved changes)"),
    ("F1", "", "this cheat sheet"),
    ("F12", "", "save the viewport (PNG, render resolution) and its look to lookdev-captures/"),
];

/// The F1 window listing [`CHEAT_SHEET`].
pub fn cheat_sheet_ui(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Shortcuts and camera bindings").open(open).resizable(true).default_width(620.0).show(ctx, |ui| {
        ui.label("The camera bindings are the talk's (StarCraft II: Effects & Techniques, \"Real-time editing in-game\").");
        egui::Grid::new("lookdev cheat sheet").striped(true).num_columns(3).show(ui, |ui| {
            ui.strong("binding");
            ui.strong("keyboard");
            ui.strong("does");
            ui.end_row();
            for (binding, keys, does) in CHEAT_SHEET {
                ui.label(*binding);
                ui.label(*keys);
                ui.label(*does);
                ui.end_row();
            }
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::scene::builtin;

    #[test]
    fn modifiers_pick_the_talks_gestures() {
        let m = |ctrl, alt, shift| Modifiers { ctrl, alt, shift, ..Default::default() };
        assert_eq!(Gesture::for_middle_button(m(false, false, false), false), Gesture::Orbit);
        assert_eq!(Gesture::for_middle_button(m(false, false, false), true), Gesture::LookAround);
        assert_eq!(Gesture::for_middle_button(m(false, false, true), false), Gesture::DuckDepth);
        assert_eq!(Gesture::for_middle_button(m(false, true, false), false), Gesture::AltTarget);
        assert_eq!(Gesture::for_middle_button(m(true, false, false), false), Gesture::AltCamera);
        assert_eq!(Gesture::for_middle_button(m(true, true, false), false), Gesture::FlyDepth);
        assert_eq!(Gesture::for_middle_button(m(false, true, true), false), Gesture::FieldOfView);
    }

    #[test]
    fn gestures_move_what_they_say() {
        let scene = builtin::by_name("story").unwrap();
        let c = CameraController::new(&scene);
        let start = scene.default_camera();
        let dist = |cam: &Camera| (cam.eye - cam.target).length();
        let mut cam = start;
        Gesture::DuckDepth.apply(&c, &mut cam, Vec2::new(0.0, -40.0), 500.0);
        assert!(dist(&cam) < dist(&start) && cam.target == start.target, "duck depth moves the eye in");
        let mut cam = start;
        Gesture::FlyDepth.apply(&c, &mut cam, Vec2::new(0.0, -20.0), 500.0);
        assert!((dist(&cam) - dist(&start)).abs() < 1e-4 && cam.target != start.target, "fly depth moves both");
        let mut cam = start;
        Gesture::AltTarget.apply(&c, &mut cam, Vec2::new(30.0, 0.0), 500.0);
        assert!(cam.eye == start.eye && cam.target != start.target, "alt target aims");
        let mut cam = start;
        Gesture::FieldOfView.apply(&c, &mut cam, Vec2::new(0.0, 50.0), 500.0);
        assert!(cam.fov_y_rad > start.fov_y_rad);
        let mut cam = start;
        roll(&mut cam, 20.0);
        let shot_roll = crate::timeline::shot::roll_deg(crate::timeline::shot::orientation_of(&cam));
        assert!((shot_roll.abs() - 20.0).abs() < 0.5, "{shot_roll}");
        level(&mut cam);
        assert!(crate::timeline::shot::roll_deg(crate::timeline::shot::orientation_of(&cam)).abs() < 1e-3);
    }
}
