//! Turntable shots: the camera orbiting an asset's bounds, or the environment turning under
//! a fixed camera, made as a plain [`Shot`] that `lookdev turntable` renders and the Scene
//! tab's "Turntable shot" makes the document's shot (one function for both, so the editor
//! and the command line make the same shot).
//!
//! 1. Framing: the bounding sphere of the bounds (their centre, half their diagonal) seen
//!    with a vertical field of view of [`FOV_Y_DEG`] from the distance that just holds it,
//!    `radius / sin(fov / 2)` ([`Camera::framing`]'s rule, its clip planes too), from
//!    [`ELEVATION_DEG`] above the centre's horizontal plane.
//! 2. Frames: `n` frames at [`FRAME_RATE`]; frame `i` is at `i / FRAME_RATE` seconds and has
//!    turned `360° i / n`, so the last frame stops one step short of the first and a loop
//!    never shows a frame twice. The shot lasts `(n - 1) / FRAME_RATE` seconds.
//! 3. Camera mode: one camera key per frame on the circle, each looking at the centre
//!    (azimuth 0 looks at the asset's front from +Z; the camera then moves towards +X,
//!    clockwise seen from above, so the asset seems to turn anticlockwise). Every frame sits
//!    on a key, so every rendered camera lies on the circle to f32 precision; between frames
//!    the smooth keys (per-axis clamped Hermite, squad for the orientation) stay near it.
//! 4. Environment mode: one camera key (the azimuth-0 pose) and the environment's rotation
//!    ([`ENVIRONMENT_ROTATION`]) keyed linearly, one key per frame, `360° i / n` written into
//!    the parameter's range (an angle past its maximum goes round once, `a - 360°`; the key
//!    before that holds, so that between those two frames it does not turn back through 0).

use glam::Vec3;
use lookdev_renderer::settings::{ParamKind, ParamValue};
use lookdev_renderer::{Camera, LookSettings};

use super::curve::{Interpolation, ScalarKey};
use super::shot::{CameraKey, ParamTrack, Shot};

/// Frames per second of a turntable shot.
pub const FRAME_RATE: f32 = 24.0;

/// Vertical field of view of the orbiting camera, degrees.
pub const FOV_Y_DEG: f32 = 40.0;

/// How far above the centre's horizontal plane the camera looks down from, degrees.
pub const ELEVATION_DEG: f32 = 15.0;

/// The most frames a turntable has (two and a half minutes at 24 fps).
pub const MAX_FRAMES: u32 = 3600;

/// The look parameter environment mode keys: the environment's rotation about +Y, degrees.
pub const ENVIRONMENT_ROTATION: &str = "environment.rotation_deg";

/// What turns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum TurntableMode {
    /// The camera orbits the asset.
    #[default]
    Camera,
    /// The environment rotates under a fixed camera.
    Environment,
}

/// The circle a turntable's camera lies on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// The centre of the bounds, which every key looks at.
    pub center: Vec3,
    /// The camera's distance from `center`, metres.
    pub distance_m: f32,
    /// The framing camera's clip planes.
    pub near_m: f32,
    pub far_m: f32,
}

impl Orbit {
    /// The orbit that frames `bounds` (min, max) at [`FOV_Y_DEG`].
    pub fn framing(bounds: (Vec3, Vec3)) -> Orbit {
        let framing = Camera::framing(bounds, FOV_Y_DEG.to_radians());
        Orbit {
            center: framing.target,
            distance_m: (framing.eye - framing.target).length(),
            near_m: framing.near_m,
            far_m: framing.far_m,
        }
    }

    /// The camera at `azimuth_deg` round the vertical axis (0: on +Z, 90: on +X).
    pub fn camera(&self, azimuth_deg: f32) -> Camera {
        let (azimuth, elevation) = (azimuth_deg.to_radians(), ELEVATION_DEG.to_radians());
        let direction = Vec3::new(elevation.cos() * azimuth.sin(), elevation.sin(), elevation.cos() * azimuth.cos());
        Camera {
            eye: self.center + direction * self.distance_m,
            target: self.center,
            up: Vec3::Y,
            fov_y_rad: FOV_Y_DEG.to_radians(),
            near_m: self.near_m,
            far_m: self.far_m,
        }
    }
}

/// The turn of frame `i` of `frames`, degrees: `360 i / frames`.
pub fn frame_angle_deg(i: u32, frames: u32) -> f32 {
    (f64::from(i) * 360.0 / f64::from(frames)) as f32
}

/// A turntable of `frames` frames (2 to [`MAX_FRAMES`]) of the asset whose bounds are
/// `bounds`, on the scene `scene` (a shot's scene reference), turning as `mode` says (see the
/// module doc). Err, one sentence: too few or too many frames, or environment mode in a build
/// whose look has no environment rotation to key.
pub fn turntable_shot(bounds: (Vec3, Vec3), scene: &str, frames: u32, mode: TurntableMode) -> Result<Shot, String> {
    if !(2..=MAX_FRAMES).contains(&frames) {
        return Err(format!("a turntable has 2 to {MAX_FRAMES} frames, not {frames}"));
    }
    let mut shot = Shot::new("turntable", scene, (frames - 1) as f32 / FRAME_RATE, FRAME_RATE);
    let orbit = Orbit::framing(bounds);
    shot.camera.near_m = orbit.near_m;
    shot.camera.far_m = orbit.far_m;
    let key = |i: u32, azimuth_deg: f32| {
        CameraKey::from_camera(shot.frame_time(i), &orbit.camera(azimuth_deg), Interpolation::Smooth)
    };
    match mode {
        TurntableMode::Camera => {
            shot.camera.keys = (0..frames).map(|i| key(i, frame_angle_deg(i, frames))).collect();
        }
        TurntableMode::Environment => {
            shot.camera.keys = vec![key(0, 0.0)];
            shot.tracks.push(environment_track(&shot, frames)?);
        }
    }
    shot.normalize();
    Ok(shot)
}

/// The environment's rotation keyed linearly over `frames` frames of `shot`.
fn environment_track(shot: &Shot, frames: u32) -> Result<ParamTrack, String> {
    let param = LookSettings::param(ENVIRONMENT_ROTATION).filter(|p| p.keyable);
    let Some(ParamKind::Float { min, max, .. }) = param.map(|p| p.kind) else {
        return Err(format!(
            "environment mode needs the environment section of the look (the parameter {ENVIRONMENT_ROTATION}), which this build does not have"
        ));
    };
    if max - min < 360.0 - 1e-3 {
        return Err(format!("{ENVIRONMENT_ROTATION}'s range {min}–{max} cannot hold a whole turn"));
    }
    let param = param.expect("matched above");
    let mut keys: Vec<ScalarKey> = (0..frames)
        .map(|i| {
            let angle = frame_angle_deg(i, frames);
            let angle = if param.contains(&ParamValue::Float(angle)) { angle } else { angle - 360.0 };
            ScalarKey::new(shot.frame_time(i), angle, Interpolation::Linear)
        })
        .collect();
    // Where the angle goes round, hold until the next frame rather than turn back through 0.
    for i in 1..keys.len() {
        if keys[i].value < keys[i - 1].value {
            keys[i - 1].interpolation = Interpolation::Constant;
        }
    }
    Ok(ParamTrack { path: ENVIRONMENT_ROTATION.to_string(), keys })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An asset off the origin: a 2 x 1 x 4 m box.
    const BOUNDS: (Vec3, Vec3) = (Vec3::new(1.0, 0.0, -3.0), Vec3::new(3.0, 1.0, 1.0));

    #[test]
    fn the_camera_orbits_the_bounds_centre_on_a_circle_that_frames_them() {
        let shot = turntable_shot(BOUNDS, "asset.gltf", 8, TurntableMode::Camera).unwrap();
        assert!(shot.validate().is_empty(), "{:?}", shot.validate());
        assert_eq!((shot.frame_count(), shot.camera.keys.len()), (8, 8));
        assert_eq!(shot.duration_s, 7.0 / FRAME_RATE);
        let center = Vec3::new(2.0, 0.5, -1.0);
        let radius = (BOUNDS.1 - BOUNDS.0).length() * 0.5;
        let framing = radius / (FOV_Y_DEG.to_radians() * 0.5).sin();
        for (i, key) in shot.camera.keys.iter().enumerate() {
            assert!((key.time_s - shot.frame_time(i as u32)).abs() < 1e-6);
            let offset = Vec3::from(key.position) - center;
            assert!((offset.length() - framing).abs() < 1e-3, "key {i} is {} m away, not {framing}", offset.length());
            let elevation = (offset.y / offset.length()).asin().to_degrees();
            assert!((elevation - ELEVATION_DEG).abs() < 1e-2, "key {i} is {elevation}° up");
            let azimuth = offset.x.atan2(offset.z).to_degrees().rem_euclid(360.0);
            assert!((azimuth - 45.0 * i as f32).abs() < 1e-2, "key {i} is at {azimuth}°");
            let looks = key.quat() * -Vec3::Z;
            assert!(looks.dot(-offset.normalize()) > 0.99999, "key {i} looks at the centre");
        }
        // A loop never repeats a frame: the last key is one step short of the first.
        let fallback = Orbit::framing(BOUNDS).camera(90.0);
        let sampled = |t: f32| shot.sample(t, &LookSettings::default(), &fallback).camera;
        assert!((sampled(shot.duration_s).eye - sampled(0.0).eye).length() > 0.5 * framing);
        // Each frame renders exactly a key's pose.
        for i in 0..8 {
            let eye = sampled(shot.frame_time(i)).eye;
            assert!((eye - Vec3::from(shot.camera.keys[i as usize].position)).length() < 1e-4);
        }
        // The shot round-trips through its file.
        assert_eq!(Shot::parse(&shot.to_ron_string(), "t.shot.ron").unwrap().value, shot);
    }

    #[test]
    fn between_frames_the_path_stays_near_the_circle() {
        let shot = turntable_shot(BOUNDS, "asset.gltf", 36, TurntableMode::Camera).unwrap();
        let orbit = Orbit::framing(BOUNDS);
        let worst = (0..35 * 8)
            .map(|j| {
                let t = (j as f32 + 0.5) / 8.0 / FRAME_RATE;
                let eye = shot.camera_at(t).unwrap().eye;
                ((eye - orbit.center).length() - orbit.distance_m).abs()
            })
            .fold(0.0f32, f32::max);
        // Measured: 10.5 mm off a 6.7 m circle halfway between frames (0.16 %); the
        // per-axis Hermite segments are not arcs.
        assert!(worst < 0.0025 * orbit.distance_m, "{worst} m off the {} m circle", orbit.distance_m);
    }

    #[test]
    fn environment_mode_keys_a_whole_turn_under_a_fixed_camera() {
        let shot = turntable_shot(BOUNDS, "story", 8, TurntableMode::Environment).unwrap();
        assert!(shot.validate().is_empty(), "{:?}", shot.validate());
        assert_eq!(shot.camera.keys.len(), 1);
        assert_eq!(shot.camera.keys[0].position, <[f32; 3]>::from(Orbit::framing(BOUNDS).camera(0.0).eye));
        let track = shot.track(ENVIRONMENT_ROTATION).unwrap();
        let values: Vec<f32> = track.keys.iter().map(|k| k.value).collect();
        assert_eq!(values, [0.0, 45.0, 90.0, 135.0, 180.0, -135.0, -90.0, -45.0]);
        let holds: Vec<bool> = track.keys.iter().map(|k| k.interpolation == Interpolation::Constant).collect();
        assert_eq!(holds, [false, false, false, false, true, false, false, false], "the turn goes on");
        // Each frame renders its angle.
        let base = LookSettings::default();
        for (i, value) in values.iter().enumerate() {
            let look = shot.sample(shot.frame_time(i as u32), &base, &shot.camera_at(0.0).unwrap()).look;
            assert_eq!(look.environment.rotation_deg, *value);
        }
    }

    #[test]
    fn too_few_or_too_many_frames_are_one_sentence() {
        for frames in [0, 1, MAX_FRAMES + 1] {
            let message = turntable_shot(BOUNDS, "story", frames, TurntableMode::Camera).unwrap_err();
            assert_eq!(message, format!("a turntable has 2 to {MAX_FRAMES} frames, not {frames}"));
        }
    }
}
