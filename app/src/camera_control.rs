//! How the editor's camera moves: the free camera's controller (orbit and fly modes, pan,
//! dolly, clip planes that follow the scene) and the game mode's overhead RTS camera. UI
//! state: the camera itself is part of the document, the way it is driven is not.

use glam::{Quat, Vec2, Vec3};
use lookdev_renderer::{Camera, Scene};

/// How the mouse and keyboard move the camera.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CameraMode {
    /// Turn around a target point: left drag orbits, right/middle drag pans, wheel dollies.
    #[default]
    Orbit,
    /// First-person: hold the right mouse button to look around and move with WASD + QE.
    Fly,
}

impl CameraMode {
    pub fn label(self) -> &'static str {
        match self {
            CameraMode::Orbit => "Orbit",
            CameraMode::Fly => "Fly",
        }
    }

    /// The one-line hint the viewport shows for this mode.
    pub fn hint(self) -> &'static str {
        match self {
            CameraMode::Orbit => {
                "LMB/MMB orbit · RMB pan · wheel dolly · F fly mode · Home frame scene · F1 all bindings"
            }
            CameraMode::Fly => {
                "hold RMB: mouse look + WASD move, Q/E down/up, Shift fast · MMB orbit · wheel forward · F orbit mode · F1 all bindings"
            }
        }
    }

    pub fn toggled(self) -> CameraMode {
        match self {
            CameraMode::Orbit => CameraMode::Fly,
            CameraMode::Fly => CameraMode::Orbit,
        }
    }
}

/// One frame's fly-mode input: movement axes in [-1, 1] and the elapsed time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlyInput {
    /// +1 forward (W), -1 back (S).
    pub forward: f32,
    /// +1 right (D), -1 left (A).
    pub right: f32,
    /// +1 up (E), -1 down (Q), along the world up axis.
    pub up: f32,
    /// Move faster (Shift).
    pub fast: bool,
    /// Seconds since the last frame.
    pub dt: f32,
}

/// Turns mouse and keyboard gestures into camera moves. It holds no pose of its own: every
/// move reads the camera it is given, so a camera set from elsewhere (scene load, reset,
/// later a timeline) is picked up without any syncing.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraController {
    pub mode: CameraMode,
    /// Radians of orbit (or mouse look) per point of mouse movement.
    pub rotate_speed: f32,
    /// Radius of the scene's bounding sphere, metres: scales fly speed and clip planes.
    pub scene_radius: f32,
    /// Centre of the scene's bounds (where the clip planes are measured from).
    pub scene_center: Vec3,
    /// The talk's angle mode: the plain camera drag turns the view around the eye.
    pub angle_mode: bool,
}

impl CameraController {
    /// Smallest orbit distance, as a fraction of the scene radius.
    const MIN_DISTANCE_FRACTION: f32 = 0.01;
    /// Closest the view direction may come to straight up or down, radians.
    const POLE_MARGIN_RAD: f32 = 0.02;

    pub fn new(scene: &Scene) -> CameraController {
        let (lo, hi) = scene.bounds();
        CameraController {
            mode: CameraMode::Orbit,
            rotate_speed: 0.008,
            scene_radius: ((hi - lo).length() * 0.5).max(0.01),
            scene_center: (lo + hi) * 0.5,
            angle_mode: false,
        }
    }

    /// Orbit the eye around the target by a mouse movement of `delta` points (x right, y down):
    /// the scene turns with the mouse, dragging down raises the eye.
    pub fn orbit(&self, camera: &mut Camera, delta: Vec2) {
        let offset = camera.eye - camera.target;
        let distance = offset.length().max(1e-4);
        let up = camera.up.normalize_or(Vec3::Y);
        let offset = Quat::from_axis_angle(up, -delta.x * self.rotate_speed) * offset;
        let offset = self.tilt_towards_up(offset, up, delta.y * self.rotate_speed);
        camera.eye = camera.target + offset.normalize_or(Vec3::Z) * distance;
        self.update_clip_planes(camera);
    }

    /// Mouse look: turn the view direction around the eye (the target moves, the eye stays).
    /// Moving the mouse down looks down.
    pub fn look(&self, camera: &mut Camera, delta: Vec2) {
        let forward = camera.target - camera.eye;
        let distance = forward.length().max(1e-4);
        let up = camera.up.normalize_or(Vec3::Y);
        let forward = Quat::from_axis_angle(up, -delta.x * self.rotate_speed) * forward;
        // Looking down is raising the backward vector.
        let forward = -self.tilt_towards_up(-forward, up, delta.y * self.rotate_speed);
        camera.target = camera.eye + forward.normalize_or(-Vec3::Z) * distance;
        self.update_clip_planes(camera);
    }

    /// `v` turned towards `up` by `angle` radians (away from it when negative), stopping
    /// short of the poles.
    fn tilt_towards_up(&self, v: Vec3, up: Vec3, angle: f32) -> Vec3 {
        let from_up = v.normalize_or(Vec3::Z).dot(up).clamp(-1.0, 1.0).acos();
        let lo = Self::POLE_MARGIN_RAD;
        let hi = std::f32::consts::PI - Self::POLE_MARGIN_RAD;
        let angle = from_up - (from_up - angle).clamp(lo, hi.max(lo));
        let axis = v.cross(up);
        if axis.length_squared() < 1e-12 {
            return v;
        }
        Quat::from_axis_angle(axis.normalize(), angle) * v
    }

    /// Move eye and target together across the view plane by `delta` points, so the point
    /// under the cursor at the target's depth follows the cursor. `viewport_height` is in
    /// points.
    pub fn pan(&self, camera: &mut Camera, delta: Vec2, viewport_height: f32) {
        let forward = camera.target - camera.eye;
        let distance = forward.length().max(1e-4);
        let up = camera.up.normalize_or(Vec3::Y);
        let right = forward.cross(up).normalize_or(Vec3::X);
        let screen_up = right.cross(forward).normalize_or(up);
        let metres_per_point = 2.0 * distance * (camera.fov_y_rad * 0.5).tan() / viewport_height.max(1.0);
        let shift = (-right * delta.x + screen_up * delta.y) * metres_per_point;
        camera.eye += shift;
        camera.target += shift;
        self.update_clip_planes(camera);
    }

    /// Move the eye towards (`steps` > 0) or away from the target; one step is about 10%.
    pub fn dolly(&self, camera: &mut Camera, steps: f32) {
        let offset = camera.eye - camera.target;
        let distance = offset.length().max(1e-4);
        let min = self.scene_radius * Self::MIN_DISTANCE_FRACTION;
        let max = self.scene_radius * 100.0;
        let new_distance = (distance * (-steps * 0.1).exp()).clamp(min, max.max(min));
        camera.eye = camera.target + offset / distance * new_distance;
        self.update_clip_planes(camera);
    }

    /// Move forward along the view direction by `steps` wheel steps (fly mode's wheel).
    pub fn push(&self, camera: &mut Camera, steps: f32) {
        let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
        let shift = forward * steps * self.scene_radius * 0.05;
        camera.eye += shift;
        camera.target += shift;
        self.update_clip_planes(camera);
    }

    /// Fly: move eye and target together. Returns whether the camera moved.
    pub fn fly(&self, camera: &mut Camera, input: FlyInput) -> bool {
        let axes = Vec3::new(input.right, input.up, input.forward);
        if axes == Vec3::ZERO || input.dt <= 0.0 {
            return false;
        }
        let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
        let up = camera.up.normalize_or(Vec3::Y);
        let right = forward.cross(up).normalize_or(Vec3::X);
        // Cross the scene in about four seconds; Shift is four times faster.
        let speed = self.scene_radius * 0.5 * if input.fast { 4.0 } else { 1.0 };
        let dir = forward * axes.z + right * axes.x + up * axes.y;
        let shift = dir.normalize_or_zero() * speed * input.dt.min(0.1);
        camera.eye += shift;
        camera.target += shift;
        self.update_clip_planes(camera);
        true
    }

    /// Near and far planes that enclose the scene from where the eye is now.
    pub fn update_clip_planes(&self, camera: &mut Camera) {
        let r = self.scene_radius;
        let d = (camera.eye - self.scene_center).length();
        let far = (d + r) * 1.5;
        let near_floor = (r * 0.001).max(0.01);
        camera.near_m = ((d - r) * 0.5).max(near_floor).min(far * 0.5);
        camera.far_m = far.max(camera.near_m * 2.0);
    }
}

/// The game's overhead camera (the talk's game mode): a fixed pitch above a point on the
/// ground, panned and zoomed like an RTS camera. UI state: it is not part of the document.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GameCamera {
    /// The ground point looked at, metres.
    pub target: Vec3,
    /// Eye distance from the target along the pitched view, metres.
    pub distance_m: f32,
    pub pitch_deg: f32,
    pub fov_y_deg: f32,
}

impl GameCamera {
    pub const PITCH_DEG: f32 = 55.0;
    pub const MIN_DISTANCE_M: f32 = 4.0;
    pub const MAX_DISTANCE_M: f32 = 200.0;

    /// Over the scene's own camera target (the `game` scene's is the game camera), else
    /// over the middle of its bounds.
    pub fn for_scene(scene: &Scene) -> GameCamera {
        let camera = scene.default_camera();
        let (lo, hi) = scene.bounds();
        let radius = ((hi - lo).length() * 0.5).max(1.0);
        let target = if scene.camera.is_some() {
            camera.target
        } else {
            Vec3::new((lo.x + hi.x) * 0.5, lo.y, (lo.z + hi.z) * 0.5)
        };
        let distance_m = if scene.camera.is_some() { (camera.eye - camera.target).length() } else { radius * 1.5 };
        GameCamera {
            target,
            distance_m: distance_m.clamp(Self::MIN_DISTANCE_M, Self::MAX_DISTANCE_M),
            pitch_deg: Self::PITCH_DEG,
            fov_y_deg: 40.0,
        }
    }

    pub fn camera(&self) -> Camera {
        let pitch = self.pitch_deg.to_radians();
        let eye = self.target + Vec3::new(0.0, pitch.sin(), pitch.cos()) * self.distance_m;
        Camera {
            eye,
            target: self.target,
            up: Vec3::Y,
            fov_y_rad: self.fov_y_deg.to_radians(),
            near_m: (self.distance_m * 0.02).max(0.05),
            far_m: self.distance_m * 10.0 + 100.0,
        }
    }

    /// Pan by a drag of `delta` points in a view `height` points tall: the ground follows
    /// the pointer.
    pub fn pan(&mut self, delta: Vec2, height: f32) {
        let metres_per_point = 2.0 * self.distance_m * (self.fov_y_deg.to_radians() * 0.5).tan() / height.max(1.0);
        self.target += Vec3::new(-delta.x, 0.0, -delta.y) * metres_per_point;
    }

    /// Zoom by `steps` wheel notches (positive: closer).
    pub fn zoom(&mut self, steps: f32) {
        self.distance_m = (self.distance_m * (-steps * 0.1).exp()).clamp(Self::MIN_DISTANCE_M, Self::MAX_DISTANCE_M);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::scene::builtin;

    /// The story scene's controller and its default camera.
    fn story() -> (CameraController, Camera) {
        let scene = builtin::by_name("story").unwrap();
        (CameraController::new(&scene), scene.default_camera())
    }

    #[test]
    fn orbit_keeps_distance_and_avoids_poles() {
        let (controller, start) = story();
        let mut camera = start;
        let d0 = (camera.eye - camera.target).length();
        controller.orbit(&mut camera, Vec2::new(40.0, 10000.0));
        let offset = camera.eye - camera.target;
        assert!((offset.length() - d0).abs() < d0 * 1e-4);
        assert!(offset.normalize().dot(Vec3::Y).abs() < 0.9999, "never exactly over the pole");
        assert!(camera.near_m > 0.0 && camera.far_m > camera.near_m);
        // Dragging down raises the eye; dragging right moves it to the camera's left.
        let mut camera = start;
        let before = camera;
        controller.orbit(&mut camera, Vec2::new(0.0, 20.0));
        assert!(camera.eye.y > before.eye.y);
        let mut camera = before;
        let right = (before.target - before.eye).cross(Vec3::Y);
        controller.orbit(&mut camera, Vec2::new(20.0, 0.0));
        assert!((camera.eye - before.eye).dot(right) < 0.0);
    }

    #[test]
    fn dolly_and_pan() {
        let (controller, start) = story();
        let mut camera = start;
        let d0 = (camera.eye - camera.target).length();
        controller.dolly(&mut camera, 1.0);
        assert!((camera.eye - camera.target).length() < d0);
        let before = camera;
        controller.pan(&mut camera, Vec2::new(10.0, 0.0), 500.0);
        assert!(((camera.eye - camera.target) - (before.eye - before.target)).length() < 1e-4);
        assert!((camera.eye - before.eye).length() > 0.0);
    }

    #[test]
    fn fly_moves_forward() {
        let (controller, start) = story();
        let mut camera = start;
        let forward = (camera.target - camera.eye).normalize();
        let eye0 = camera.eye;
        assert!(controller.fly(&mut camera, FlyInput { forward: 1.0, dt: 0.05, ..Default::default() }));
        assert!((camera.eye - eye0).dot(forward) > 0.0);
        let mut looked = camera;
        controller.look(&mut looked, Vec2::new(30.0, 0.0));
        assert_eq!(looked.eye, camera.eye, "mouse look keeps the eye");
        assert_ne!(looked.target, camera.target);
    }
}
