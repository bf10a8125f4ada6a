//! Camera animations in glTF 2.0 files, read as camera moves a story-mode shot can hold
//! (`lookdev import-shot`).
//!
//! What is read: every `animations[]` entry whose translation, rotation or scale channels
//! target a perspective camera's node or any of its ancestors (Blender and Maya exports often
//! animate a parent "rig" node). `weights` channels are irrelevant to a camera and ignored,
//! as are channels on other nodes. Cameras are numbered and named as the scene importer and
//! `lookdev cameras` number and name them (depth first in document order over the default
//! scene; the camera's name, else its node's, else `camera N`), so `--camera` means the same
//! everywhere. The field of view is the camera's `yfov` (glTF 2.0 core cannot animate it;
//! KHR_animation_pointer is not read), near and far are its `znear`/`zfar` (an infinite far
//! plane becomes 1000 m, as in the importer).
//!
//! The camera's world pose is composed, for each sampled time, down its whole parent chain:
//! every node's local TRS is its animated channel sampled at that time (LINEAR, with slerp on
//! the shorter arc for rotations; STEP; CUBICSPLINE: in-tangent, value, out-tangent triplets,
//! a Hermite segment whose tangents are scaled by the key interval, rotations normalised), or
//! its rest transform when it is not animated. Eye = the world origin of the camera node;
//! orientation = the unit quaternion of its world -Z (forward) and +Y (up) axes,
//! orthonormalised, so any scale in the chain is removed (the importer's convention).
//!
//! Keys (see [`CameraAnimation::interpolation`] and [`CameraAnimation::baked`]):
//! - all channels STEP: one key per key time of any channel in the chain (their union), held
//!   until the next: a product of piecewise-constant transforms is piecewise constant, so this
//!   is exact;
//! - all channels LINEAR: one key per time of the union, interpolated linearly (position lerp,
//!   orientation slerp), *if* that reproduces the world motion: it is checked at seven points
//!   inside every interval against the composed glTF pose, within
//!   [`LINEAR_POSITION_TOLERANCE_M`] (plus 1e-6 of the distance from the origin, float
//!   precision) and [`LINEAR_ANGLE_TOLERANCE_RAD`]. A camera animated on its own node, or key
//!   times that differ between channels of one rigid motion, pass; a rotating parent that
//!   swings an offset camera on an arc does not, and is baked;
//! - anything else (any CUBICSPLINE channel; STEP mixed with LINEAR; LINEAR that fails the
//!   check) is baked: a key at every frame of the shot's frame rate (times `n / fps`, the
//!   times `lookdev render --frames` renders) inside the animation, plus every key time of the
//!   chain's channels, interpolated linearly. The shot's own smooth kind is a clamped Hermite
//!   with automatic tangents, not glTF's explicit ones, so the glTF tangents cannot be carried
//!   over as they are. A baked shot equals the glTF motion at every key (to float precision,
//!   ~1e-6 relative); between keys it is a chord of the curve, off by at most
//!   h²/8 · max|acceleration| (h = one frame), which is measured for each import (at the
//!   quarter points of every interval) and reported as [`CameraAnimation::max_error_m`] and
//!   [`CameraAnimation::max_error_rad`]. A STEP jump in a baked chain becomes a ramp from the
//!   key before it.
//!
//! Times are kept as they are in the file (the shot's timeline is the glTF's): an animation
//! whose first key is at 2 s holds its first pose from 0 to 2 s, as glTF does.
//!
//! Bad input never panics. File-level problems (missing file, invalid glTF, a node in the
//! hierarchy twice) are a [`SceneError`]; an animation that cannot be read for a camera
//! (sampler input and output counts that disagree, non-finite, negative or non-increasing
//! key times, non-finite values, a zero quaternion, a target used twice) is skipped and kept
//! in [`CameraAnimations::skipped`] with its one-sentence error naming the file, so the other
//! animations still import.

use std::path::Path;

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};
use gltf::animation::{Interpolation as GltfInterpolation, Property};

use super::CameraId;
use super::gltf_import::{SceneError, parse_document, read_file, read_floats};

/// A linear key sequence is kept (not baked) when it follows the glTF pose this closely
/// inside every interval, metres (plus 1e-6 of the distance from the origin).
pub const LINEAR_POSITION_TOLERANCE_M: f32 = 1e-4;
/// ... and this closely in orientation, radians.
pub const LINEAR_ANGLE_TOLERANCE_RAD: f32 = 1e-4;
/// The most keys one baked animation may have (an hour at 240 fps is 864 000).
pub const MAX_BAKED_KEYS: usize = 1 << 20;
/// The frame rate used when a caller gives one that is not a positive finite number.
pub const DEFAULT_FRAME_RATE: f32 = 30.0;
/// Key times closer than this (seconds) are one key.
const SAME_TIME_S: f32 = 1e-6;

/// The camera at one moment, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSample {
    pub time_s: f32,
    /// Eye position, metres.
    pub eye: Vec3,
    /// Unit quaternion: the camera looks along its -Z, up along its +Y.
    pub orientation: Quat,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
}

/// How the keys of a [`CameraAnimation`] go from one to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyInterpolation {
    /// Hold until the next key.
    Step,
    /// Position lerp, orientation slerp (shorter arc).
    Linear,
}

/// Why an animation's keys were resampled at the frame rate rather than kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BakeReason {
    /// A channel in the chain is CUBICSPLINE.
    CubicSpline,
    /// The chain mixes STEP and LINEAR channels.
    MixedInterpolation,
    /// LINEAR channels whose composed world motion linear keys do not follow (e.g. a
    /// rotating parent swinging an offset camera on an arc).
    NotLinearInWorld,
}

impl BakeReason {
    pub fn describe(self) -> &'static str {
        match self {
            BakeReason::CubicSpline => "CUBICSPLINE curves",
            BakeReason::MixedInterpolation => "STEP and LINEAR channels mixed",
            BakeReason::NotLinearInWorld => "a world motion that linear keys at the glTF key times do not follow",
        }
    }
}

/// One glTF animation's motion of one camera.
#[derive(Clone, Debug)]
pub struct CameraAnimation {
    /// The camera's position in the list `lookdev cameras` prints (the importer's order;
    /// its glTF camera index is in [`CameraAnimations::cameras`]).
    pub camera_index: usize,
    pub camera_name: String,
    /// The camera's node: its name, else `node N`.
    pub node_name: String,
    /// The index of the animation in the file's `animations`.
    pub animation_index: usize,
    /// The animation's name, else `animation N`.
    pub animation_name: String,
    /// The keys, sorted by time, orientations sign-continuous.
    pub keys: Vec<CameraSample>,
    pub interpolation: KeyInterpolation,
    /// Some: the keys were resampled at `baked_fps` (see the module docs), and why.
    pub baked: Option<BakeReason>,
    pub baked_fps: Option<f32>,
    /// The largest distance between the keys (interpolated as [`Self::interpolation`] says)
    /// and the glTF pose, measured inside every interval, metres (0 for STEP: exact).
    pub max_error_m: f32,
    /// The same for the orientation, radians.
    pub max_error_rad: f32,
    pub fov_y_rad: f32,
    pub near_m: f32,
    pub far_m: f32,
    /// The camera's `aspectRatio`, when the file gives one.
    pub aspect_ratio: Option<f32>,
    /// The first and last key time of the channels that move the camera.
    pub start_s: f32,
    pub end_s: f32,
    eval: ChainEval,
}

impl CameraAnimation {
    /// The glTF pose at `t` (composed down the parent chain, channels clamped outside their
    /// keys), or None where the world transform is not finite.
    pub fn pose_at(&self, t: f32) -> Option<CameraSample> {
        let (eye, orientation) = self.eval.pose(t).ok()?;
        Some(CameraSample { time_s: t, eye, orientation, fov_y_rad: self.fov_y_rad })
    }

    /// The keys' pose at `t`, interpolated as [`Self::interpolation`] says (what a shot made
    /// of these keys gives; the ends hold).
    pub fn keys_at(&self, t: f32) -> Option<CameraSample> {
        interpolate_keys(&self.keys, self.interpolation, t)
    }
}

/// An animation that moves a camera but could not be read.
#[derive(Debug)]
pub struct SkippedAnimation {
    pub animation_index: usize,
    pub animation_name: String,
    pub camera_index: usize,
    pub camera_name: String,
    /// One sentence naming the file.
    pub error: SceneError,
}

/// What [`camera_animations`] found in a file.
#[derive(Debug, Default)]
pub struct CameraAnimations {
    /// One entry per (animation, camera) pair where the animation moves the camera, in
    /// animation order, then camera order.
    pub animations: Vec<CameraAnimation>,
    /// Pairs that could not be read, with why.
    pub skipped: Vec<SkippedAnimation>,
    /// Non-fatal problems, one sentence each naming the file.
    pub warnings: Vec<String>,
    /// Every perspective camera of the file, in the order `lookdev cameras` lists them,
    /// with its glTF camera index and node (what `--camera` picks it by).
    pub cameras: Vec<CameraId>,
}

/// Reads the camera animations of a .gltf/.glb file; `frame_rate` is the rate curves are
/// baked at where they must be (the shot's; 1 to 1000, else [`DEFAULT_FRAME_RATE`]).
pub fn camera_animations(path: &Path, frame_rate: f32) -> Result<CameraAnimations, SceneError> {
    let bytes = read_file(path)?;
    camera_animations_from_slice(&bytes, &path.display().to_string(), path.parent(), frame_rate)
}

/// [`camera_animations`] over glTF JSON or GLB bytes; `label` names the source in messages,
/// external buffers are looked up in `base_dir` (refused without it).
pub fn camera_animations_from_slice(
    bytes: &[u8],
    label: &str,
    base_dir: Option<&Path>,
    frame_rate: f32,
) -> Result<CameraAnimations, SceneError> {
    let fps =
        if frame_rate.is_finite() && (1.0..=1000.0).contains(&frame_rate) { frame_rate } else { DEFAULT_FRAME_RATE };
    let (document, buffers) = parse_document(bytes, label, base_dir)?;
    let invalid = |message: String| SceneError::Invalid { file: label.to_string(), message };
    let hierarchy = Hierarchy::of(&document).map_err(invalid)?;
    let mut found =
        CameraAnimations { cameras: hierarchy.cameras.iter().map(|c| c.id.clone()).collect(), ..Default::default() };
    for animation in document.animations() {
        let animation_name = animation_name(&animation);
        let animation_label = match animation.name() {
            Some(name) => format!("animation \"{name}\""),
            None => format!("animation {}", animation.index()),
        };
        let moves = |node: usize| {
            animation
                .channels()
                .any(|c| c.target().node().index() == node && c.target().property() != Property::MorphTargetWeights)
        };
        for &node in &hierarchy.orthographic {
            if hierarchy.chain(node).into_iter().any(moves) {
                found.warnings.push(format!(
                    "{label}: {animation_label} moves the orthographic camera on {}, which is not imported",
                    hierarchy.node_label(&document, node)
                ));
            }
        }
        for camera in &hierarchy.cameras {
            let chain = hierarchy.chain(camera.id.node);
            if !chain.iter().copied().any(moves) {
                continue;
            }
            let mut warnings = Vec::new();
            match import_pair(&document, &buffers, &animation, camera, &chain, fps, &mut warnings) {
                Ok(imported) => found.animations.push(imported),
                Err(message) => found.skipped.push(SkippedAnimation {
                    animation_index: animation.index(),
                    animation_name: animation_name.clone(),
                    camera_index: camera.index,
                    camera_name: camera.id.name.clone(),
                    error: invalid(format!(
                        "{animation_label} cannot be imported for camera \"{}\": {message}",
                        camera.id.name
                    )),
                }),
            }
            found.warnings.extend(warnings.into_iter().map(|w| format!("{label}: {animation_label}: {w}")));
        }
    }
    for camera in &hierarchy.cameras {
        let animated = found.animations.iter().any(|a| a.camera_index == camera.index)
            || found.skipped.iter().any(|s| s.camera_index == camera.index);
        if let (true, Some(w)) = (animated, &camera.fov_warning) {
            found.warnings.push(format!("{label}: {w}"));
        }
    }
    Ok(found)
}

/// A perspective camera of the file.
#[derive(Clone, Debug)]
struct CameraNode {
    index: usize,
    /// Its name, glTF camera index and node.
    id: CameraId,
    fov_y_rad: f32,
    near_m: f32,
    far_m: f32,
    aspect_ratio: Option<f32>,
    fov_warning: Option<String>,
}

/// The default scene's node tree: each visited node's parent, and the cameras in the
/// importer's order.
struct Hierarchy {
    parent: Vec<Option<usize>>,
    cameras: Vec<CameraNode>,
    orthographic: Vec<usize>,
}

impl Hierarchy {
    /// The same traversal as the scene importer: the default scene (else the first, else
    /// every node nobody's child), depth first in document order, a node twice an error.
    fn of(document: &gltf::Document) -> Result<Hierarchy, String> {
        let node_count = document.nodes().count();
        let roots = super::gltf_import::root_nodes(document);
        let mut visited = vec![false; node_count];
        let mut parent = vec![None; node_count];
        let mut cameras = Vec::new();
        let mut orthographic = Vec::new();
        let mut stack: Vec<(gltf::Node, Option<usize>)> = roots.into_iter().rev().map(|n| (n, None)).collect();
        while let Some((node, up)) = stack.pop() {
            if std::mem::replace(&mut visited[node.index()], true) {
                return Err(format!("{} appears more than once in the node hierarchy", node_label(&node)));
            }
            parent[node.index()] = up;
            if let Some(camera) = node.camera() {
                match camera.projection() {
                    gltf::camera::Projection::Perspective(p) => {
                        let index = cameras.len();
                        let name = camera
                            .name()
                            .or(node.name())
                            .map(str::to_string)
                            .unwrap_or_else(|| format!("camera {index}"));
                        let fov = p.yfov();
                        let (fov, fov_warning) = if fov.is_finite() && fov > 1e-3 && fov < std::f32::consts::PI - 1e-3 {
                            (fov, None)
                        } else {
                            (
                                std::f32::consts::FRAC_PI_4,
                                Some(format!("camera \"{name}\" has an invalid yfov {fov}; using 45 degrees")),
                            )
                        };
                        let near = p.znear();
                        let near = if near.is_finite() && near > 0.0 { near } else { 0.01 };
                        let far = match p.zfar() {
                            Some(f) if f.is_finite() && f > near => f,
                            _ => 1000f32.max(near * 10.0),
                        };
                        let aspect_ratio = p.aspect_ratio().filter(|a| a.is_finite() && *a > 0.0);
                        cameras.push(CameraNode {
                            index,
                            id: CameraId {
                                name,
                                gltf_camera: camera.index(),
                                node: node.index(),
                                node_name: node.name().map(str::to_string),
                            },
                            fov_y_rad: fov,
                            near_m: near,
                            far_m: far,
                            aspect_ratio,
                            fov_warning,
                        });
                    }
                    gltf::camera::Projection::Orthographic(_) => orthographic.push(node.index()),
                }
            }
            let children: Vec<gltf::Node> = node.children().collect();
            for child in children.into_iter().rev() {
                stack.push((child, Some(node.index())));
            }
        }
        Ok(Hierarchy { parent, cameras, orthographic })
    }

    /// The nodes from the root down to `node`.
    fn chain(&self, node: usize) -> Vec<usize> {
        let mut chain = vec![node];
        let mut at = node;
        // The traversal made a forest, so this ends; the bound is a second guard.
        while let Some(up) = self.parent.get(at).copied().flatten() {
            if chain.len() > self.parent.len() {
                break;
            }
            chain.push(up);
            at = up;
        }
        chain.reverse();
        chain
    }

    fn node_label(&self, document: &gltf::Document, node: usize) -> String {
        document.nodes().nth(node).map(|n| node_label(&n)).unwrap_or_else(|| format!("node {node}"))
    }
}

fn node_label(node: &gltf::Node) -> String {
    match node.name() {
        Some(name) => format!("node \"{name}\""),
        None => format!("node {}", node.index()),
    }
}

/// How a channel goes from key to key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Interp {
    Step,
    Linear,
    Cubic,
}

/// One animated property of one node: key times and values (VEC3 values have w = 0; for
/// CUBICSPLINE three per key: in-tangent, value, out-tangent).
#[derive(Clone, Debug)]
struct Channel {
    rotation: bool,
    interp: Interp,
    times: Vec<f32>,
    values: Vec<Vec4>,
}

impl Channel {
    fn value(&self, k: usize) -> Vec4 {
        match self.interp {
            Interp::Cubic => self.values[3 * k + 1],
            _ => self.values[k],
        }
    }

    /// The value at `t`, clamped to the first and last keys outside them (rotations as
    /// unit quaternions in xyzw).
    fn sample(&self, t: f32) -> Vec4 {
        let n = self.times.len();
        let v = if n == 1 || t <= self.times[0] {
            self.value(0)
        } else if t >= self.times[n - 1] {
            self.value(n - 1)
        } else {
            let k = self.times.partition_point(|&x| x <= t).saturating_sub(1).min(n - 2);
            let (t0, t1) = (self.times[k], self.times[k + 1]);
            let h = t1 - t0;
            let u = if h > 0.0 { ((t - t0) / h).clamp(0.0, 1.0) } else { 1.0 };
            match self.interp {
                Interp::Step => self.value(k),
                Interp::Linear if self.rotation => {
                    let (a, b) = (quat(self.value(k)), quat(self.value(k + 1)));
                    Vec4::from(a.slerp(b, u).normalize())
                }
                Interp::Linear => self.value(k).lerp(self.value(k + 1), u),
                Interp::Cubic => {
                    let (v0, out0) = (self.values[3 * k + 1], self.values[3 * k + 2]);
                    let (in1, v1) = (self.values[3 * (k + 1)], self.values[3 * (k + 1) + 1]);
                    cubic_hermite(v0, out0, in1, v1, h, u)
                }
            }
        };
        if self.rotation { Vec4::from(quat(v)) } else { v }
    }
}

/// glTF's CUBICSPLINE segment: value `v0` with out-tangent `b0` to value `v1` with
/// in-tangent `a1`, tangents per second scaled by the interval `h`, at the fraction `u`.
fn cubic_hermite(v0: Vec4, b0: Vec4, a1: Vec4, v1: Vec4, h: f32, u: f32) -> Vec4 {
    let (u2, u3) = (u * u, u * u * u);
    v0 * (2.0 * u3 - 3.0 * u2 + 1.0)
        + b0 * (h * (u3 - 2.0 * u2 + u))
        + v1 * (-2.0 * u3 + 3.0 * u2)
        + a1 * (h * (u3 - u2))
}

/// A unit quaternion from xyzw (identity for a zero vector).
fn quat(v: Vec4) -> Quat {
    let len = v.length();
    if len.is_finite() && len > 1e-12 { Quat::from_vec4(v / len) } else { Quat::IDENTITY }
}

/// One node of a camera's chain: its rest transform and which channels animate it.
#[derive(Clone, Debug)]
struct ChainNode {
    rest: Mat4,
    rest_trs: (Vec3, Quat, Vec3),
    translation: Option<usize>,
    rotation: Option<usize>,
    scale: Option<usize>,
}

/// Everything needed to compose a camera's world pose at any time.
#[derive(Clone, Debug)]
struct ChainEval {
    nodes: Vec<ChainNode>,
    channels: Vec<Channel>,
}

impl ChainEval {
    fn local(&self, node: &ChainNode, t: f32) -> Mat4 {
        if node.translation.is_none() && node.rotation.is_none() && node.scale.is_none() {
            return node.rest;
        }
        let (mut tr, mut r, mut s) = node.rest_trs;
        if let Some(c) = node.translation {
            tr = self.channels[c].sample(t).truncate();
        }
        if let Some(c) = node.rotation {
            r = quat(self.channels[c].sample(t));
        }
        if let Some(c) = node.scale {
            s = self.channels[c].sample(t).truncate();
        }
        Mat4::from_scale_rotation_translation(s, r, tr)
    }

    /// The camera's world eye and orientation at `t`.
    fn pose(&self, t: f32) -> Result<(Vec3, Quat), String> {
        let world = self.nodes.iter().fold(Mat4::IDENTITY, |world, node| world * self.local(node, t));
        if !world.is_finite() {
            return Err(format!("the camera's world transform is not finite at {t} s"));
        }
        Ok((world.transform_point3(Vec3::ZERO), orientation_of(&world)))
    }
}

/// The unit quaternion of a world matrix's -Z (forward) and +Y (up) axes, orthonormalised
/// (scale and shear removed), with the importer's fallbacks for degenerate axes.
fn orientation_of(world: &Mat4) -> Quat {
    let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let mut up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    if up.cross(forward).length_squared() < 1e-8 {
        up = forward.any_orthonormal_vector();
    }
    let right = forward.cross(up).normalize_or(Vec3::X);
    let up = right.cross(forward);
    Quat::from_mat3(&Mat3::from_cols(right, up, -forward)).normalize()
}

fn property_name(p: Property) -> &'static str {
    match p {
        Property::Translation => "translation",
        Property::Rotation => "rotation",
        Property::Scale => "scale",
        Property::MorphTargetWeights => "weights",
    }
}

/// Reads and checks one channel's sampler.
fn read_channel(buffers: &[Vec<u8>], channel: &gltf::animation::Channel, target: &str) -> Result<Channel, String> {
    let sampler = channel.sampler();
    let s = sampler.index();
    let property = channel.target().property();
    let rotation = property == Property::Rotation;
    let dims = if rotation { 4 } else { 3 };
    let (interp, interp_name) = match sampler.interpolation() {
        GltfInterpolation::Step => (Interp::Step, "STEP"),
        GltfInterpolation::Linear => (Interp::Linear, "LINEAR"),
        GltfInterpolation::CubicSpline => (Interp::Cubic, "CUBICSPLINE"),
    };
    let (input, output) = (sampler.input(), sampler.output());
    let n = input.count();
    if n == 0 {
        return Err(format!("sampler {s} ({target}) has no key times"));
    }
    let per_key = if interp == Interp::Cubic { 3 } else { 1 };
    if n.checked_mul(per_key) != Some(output.count()) {
        return Err(format!(
            "sampler {s} ({target}) has {} output values for {n} key times, and {interp_name} needs {}",
            output.count(),
            n.saturating_mul(per_key)
        ));
    }
    let times = read_floats(buffers, &input, 1).map_err(|e| {
        format!("the key times of sampler {s} ({target}, accessor {}) cannot be read: {e}", input.index())
    })?;
    for (k, &t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(format!("sampler {s} ({target}) has a non-finite key time at key {k}"));
        }
        if t < 0.0 {
            return Err(format!("sampler {s} ({target}) has a negative key time ({t} s at key {k})"));
        }
        if k > 0 && t <= times[k - 1] {
            return Err(format!(
                "the key times of sampler {s} ({target}) do not increase ({t} s at key {k} after {} s)",
                times[k - 1]
            ));
        }
    }
    let raw = read_floats(buffers, &output, dims).map_err(|e| {
        format!("the values of sampler {s} ({target}, accessor {}) cannot be read: {e}", output.index())
    })?;
    let values: Vec<Vec4> = raw
        .chunks_exact(dims)
        .map(|c| if dims == 4 { Vec4::new(c[0], c[1], c[2], c[3]) } else { Vec4::new(c[0], c[1], c[2], 0.0) })
        .collect();
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(format!("sampler {s} ({target}) has a non-finite value at key {}", i / per_key));
    }
    let result = Channel { rotation, interp, times, values };
    if rotation && let Some(k) = (0..n).find(|&k| result.value(k).length() < 1e-6) {
        return Err(format!("sampler {s} ({target}) has a zero rotation quaternion at key {k}"));
    }
    Ok(result)
}

/// Sorted, deduplicated times (closer than [`SAME_TIME_S`]: one).
fn merge_times(mut times: Vec<f32>) -> Vec<f32> {
    times.sort_by(f32::total_cmp);
    let mut out: Vec<f32> = Vec::with_capacity(times.len());
    for t in times {
        if out.last().is_none_or(|&last| t - last > SAME_TIME_S) {
            out.push(t);
        }
    }
    out
}

/// The keys' pose at `t` with `interpolation` between them; the ends hold.
fn interpolate_keys(keys: &[CameraSample], interpolation: KeyInterpolation, t: f32) -> Option<CameraSample> {
    let first = keys.first()?;
    let last = keys.last()?;
    if t <= first.time_s {
        return Some(CameraSample { time_s: t, ..*first });
    }
    if t >= last.time_s {
        return Some(CameraSample { time_s: t, ..*last });
    }
    let k = keys.partition_point(|s| s.time_s <= t).saturating_sub(1).min(keys.len() - 2);
    let (a, b) = (&keys[k], &keys[k + 1]);
    Some(match interpolation {
        KeyInterpolation::Step => CameraSample { time_s: t, ..*a },
        KeyInterpolation::Linear => {
            let h = b.time_s - a.time_s;
            let u = if h > 0.0 { ((t - a.time_s) / h).clamp(0.0, 1.0) } else { 1.0 };
            CameraSample {
                time_s: t,
                eye: a.eye.lerp(b.eye, u),
                orientation: a.orientation.slerp(b.orientation, u).normalize(),
                fov_y_rad: a.fov_y_rad + (b.fov_y_rad - a.fov_y_rad) * u,
            }
        }
    })
}

/// The angle between two orientations (q and -q are the same), radians.
fn angle_between(a: Quat, b: Quat) -> f32 {
    2.0 * a.dot(b).abs().min(1.0).acos()
}

/// The largest position and angle error of linear keys against the pose, at `points`
/// evenly spaced points inside every interval.
fn linear_error(keys: &[CameraSample], eval: &ChainEval, points: u32) -> Result<(f32, f32), String> {
    let (mut pos, mut ang) = (0.0f32, 0.0f32);
    for w in keys.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        for i in 1..points {
            let u = i as f32 / points as f32;
            let t = a.time_s + (b.time_s - a.time_s) * u;
            let (eye, q) = eval.pose(t)?;
            let lerp_eye = a.eye.lerp(b.eye, u);
            let slerp_q = a.orientation.slerp(b.orientation, u).normalize();
            pos = pos.max((eye - lerp_eye).length());
            ang = ang.max(angle_between(q, slerp_q));
        }
    }
    Ok((pos, ang))
}

/// The animation's name, else `animation N`.
fn animation_name(animation: &gltf::Animation) -> String {
    animation.name().map(str::to_string).unwrap_or_else(|| format!("animation {}", animation.index()))
}

/// Imports one animation's motion of one camera (`chain`: the camera's node and its
/// ancestors, as [`Hierarchy::chain`] lists them).
fn import_pair(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
    animation: &gltf::Animation,
    camera: &CameraNode,
    chain: &[usize],
    fps: f32,
    warnings: &mut Vec<String>,
) -> Result<CameraAnimation, String> {
    let eval = chain_eval(document, buffers, animation, chain, warnings)?;
    let motion = camera_motion(&eval, camera.fov_y_rad, fps)?;
    Ok(CameraAnimation {
        camera_index: camera.index,
        camera_name: camera.id.name.clone(),
        node_name: camera.id.node_name.clone().unwrap_or_else(|| format!("node {}", camera.id.node)),
        animation_index: animation.index(),
        animation_name: animation_name(animation),
        keys: motion.keys,
        interpolation: motion.interpolation,
        baked: motion.baked,
        baked_fps: motion.baked.map(|_| fps),
        max_error_m: motion.max_error_m,
        max_error_rad: motion.max_error_rad,
        fov_y_rad: camera.fov_y_rad,
        near_m: camera.near_m,
        far_m: camera.far_m,
        aspect_ratio: camera.aspect_ratio,
        start_s: motion.start_s,
        end_s: motion.end_s,
        eval,
    })
}

/// The chain's nodes at rest and the animation's channels that move them (at most one per
/// node and property); warns of animated nodes that have a matrix.
fn chain_eval(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
    animation: &gltf::Animation,
    chain: &[usize],
    warnings: &mut Vec<String>,
) -> Result<ChainEval, String> {
    let gltf_nodes: Vec<gltf::Node> = document.nodes().collect();
    let mut nodes: Vec<ChainNode> = chain
        .iter()
        .map(|&i| {
            let transform = gltf_nodes[i].transform();
            let (t, r, s) = transform.clone().decomposed();
            ChainNode {
                rest: Mat4::from_cols_array_2d(&transform.matrix()),
                rest_trs: (Vec3::from(t), quat(Vec4::from(r)), Vec3::from(s)),
                translation: None,
                rotation: None,
                scale: None,
            }
        })
        .collect();
    let mut channels: Vec<Channel> = Vec::new();
    let mut warned_matrix: Vec<usize> = Vec::new();
    for channel in animation.channels() {
        let target = channel.target();
        let property = target.property();
        let node = target.node();
        let Some(at) = chain.iter().position(|&i| i == node.index()) else { continue };
        if property == Property::MorphTargetWeights {
            continue;
        }
        let what = format!("the {} of {}", property_name(property), node_label(&node));
        let slot = match property {
            Property::Translation => &mut nodes[at].translation,
            Property::Rotation => &mut nodes[at].rotation,
            _ => &mut nodes[at].scale,
        };
        if slot.is_some() {
            return Err(format!("{what} is animated by two channels"));
        }
        *slot = Some(channels.len());
        channels.push(read_channel(buffers, &channel, &what)?);
        if matches!(node.transform(), gltf::scene::Transform::Matrix { .. }) && !warned_matrix.contains(&node.index()) {
            warned_matrix.push(node.index());
            warnings.push(format!(
                "{} has a matrix and is animated, which glTF does not allow; its matrix is split into translation, rotation and scale",
                node_label(&node)
            ));
        }
    }
    Ok(ChainEval { nodes, channels })
}

/// A camera's keys as imported: the glTF keys themselves where lookdev's interpolation
/// reproduces the motion, else the motion baked at frame times.
struct CameraMotion {
    keys: Vec<CameraSample>,
    interpolation: KeyInterpolation,
    baked: Option<BakeReason>,
    max_error_m: f32,
    max_error_rad: f32,
    start_s: f32,
    end_s: f32,
}

/// The pose at each of `times`, orientations kept sign-continuous.
fn sample_poses(eval: &ChainEval, times: &[f32], fov_y_rad: f32) -> Result<Vec<CameraSample>, String> {
    let mut out: Vec<CameraSample> = Vec::with_capacity(times.len());
    for &t in times {
        let (eye, mut orientation) = eval.pose(t)?;
        if let Some(prev) = out.last().map(|s| s.orientation)
            && orientation.dot(prev) < 0.0
        {
            orientation = -orientation;
        }
        out.push(CameraSample { time_s: t, eye, orientation, fov_y_rad });
    }
    Ok(out)
}

/// The keys for the chain's motion. STEP keys at the union of the key times are exact;
/// LINEAR ones are kept when they follow the world-space motion within the tolerances;
/// anything else (cubic splines, STEP mixed with LINEAR, LINEAR channels whose composition
/// is not linear in the world) is baked at `fps`.
fn camera_motion(eval: &ChainEval, fov_y_rad: f32, fps: f32) -> Result<CameraMotion, String> {
    let key_times = merge_times(eval.channels.iter().flat_map(|c| c.times.iter().copied()).collect());
    let (start_s, end_s) = match (key_times.first(), key_times.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return Err("it has no keys".to_string()),
    };
    let kinds = |k: Interp| eval.channels.iter().any(|c| c.interp == k);
    let (has_step, has_linear, has_cubic) = (kinds(Interp::Step), kinds(Interp::Linear), kinds(Interp::Cubic));
    let mut baked = if has_cubic {
        Some(BakeReason::CubicSpline)
    } else if has_step && has_linear {
        Some(BakeReason::MixedInterpolation)
    } else {
        None
    };
    let interpolation = if has_step && baked.is_none() { KeyInterpolation::Step } else { KeyInterpolation::Linear };
    let mut keys = Vec::new();
    let (mut max_error_m, mut max_error_rad) = (0.0f32, 0.0f32);
    if baked.is_none() {
        keys = sample_poses(eval, &key_times, fov_y_rad)?;
        if interpolation == KeyInterpolation::Linear {
            let (pos, ang) = linear_error(&keys, eval, 8)?;
            let reach = keys.iter().map(|k| k.eye.length()).fold(0.0f32, f32::max);
            if pos <= LINEAR_POSITION_TOLERANCE_M + 1e-6 * reach && ang <= LINEAR_ANGLE_TOLERANCE_RAD {
                (max_error_m, max_error_rad) = (pos, ang);
            } else {
                baked = Some(BakeReason::NotLinearInWorld);
            }
        }
    }
    if baked.is_some() {
        keys = sample_poses(eval, &bake_times(&key_times, fps)?, fov_y_rad)?;
        (max_error_m, max_error_rad) = linear_error(&keys, eval, 4)?;
    }
    Ok(CameraMotion { keys, interpolation, baked, max_error_m, max_error_rad, start_s, end_s })
}

/// The times to bake at: the key times (sorted, merged, not empty) and the frame times
/// n / fps strictly between the first and the last, away from the key times (a key time
/// wins over a frame time less than a hundredth of a frame from it).
fn bake_times(key_times: &[f32], fps: f32) -> Result<Vec<f32>, String> {
    let (start_s, end_s) = (key_times[0], key_times[key_times.len() - 1]);
    let frames = ((end_s - start_s) as f64 * fps as f64).ceil();
    if !(frames.is_finite() && (frames as usize).saturating_add(key_times.len()) <= MAX_BAKED_KEYS) {
        return Err(format!(
            "it runs from {start_s} s to {end_s} s, too long to bake at {fps} frames per second (more than {MAX_BAKED_KEYS} keys)"
        ));
    }
    let min_gap = 0.01 / fps;
    let first = (start_s as f64 * fps as f64).floor() as i64;
    let last = (end_s as f64 * fps as f64).ceil() as i64;
    let mut times = key_times.to_vec();
    for n in first..=last {
        let t = (n as f64 / fps as f64) as f32;
        if t <= start_s || t >= end_s {
            continue;
        }
        let near = key_times.partition_point(|&k| k < t);
        let close = |i: usize| key_times.get(i).is_some_and(|&k| (k - t).abs() < min_gap);
        let near_a_key = close(near) || (near > 0 && close(near - 1));
        if !near_a_key {
            times.push(t);
        }
    }
    Ok(merge_times(times))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(rotation: bool, interp: Interp, times: &[f32], values: &[[f32; 4]]) -> Channel {
        Channel { rotation, interp, times: times.to_vec(), values: values.iter().map(|v| Vec4::from(*v)).collect() }
    }

    #[test]
    fn linear_step_and_clamped_ends() {
        let c = channel(false, Interp::Linear, &[1.0, 3.0], &[[0.0, 2.0, 4.0, 0.0], [2.0, 0.0, 8.0, 0.0]]);
        assert_eq!(c.sample(2.0), Vec4::new(1.0, 1.0, 6.0, 0.0));
        assert_eq!(c.sample(0.0), Vec4::new(0.0, 2.0, 4.0, 0.0), "before the first key it holds");
        assert_eq!(c.sample(9.0), Vec4::new(2.0, 0.0, 8.0, 0.0), "after the last key it holds");
        let s = Channel { interp: Interp::Step, ..c.clone() };
        assert_eq!(s.sample(2.9), Vec4::new(0.0, 2.0, 4.0, 0.0));
        assert_eq!(s.sample(3.0), Vec4::new(2.0, 0.0, 8.0, 0.0));
        let one = channel(false, Interp::Linear, &[0.5], &[[1.0, 1.0, 1.0, 0.0]]);
        assert_eq!(one.sample(0.0), one.sample(7.0));
    }

    #[test]
    fn linear_rotation_slerps_the_short_way() {
        let a = Quat::from_rotation_y(0.0);
        let b = -Quat::from_rotation_y(1.0);
        let c = channel(true, Interp::Linear, &[0.0, 1.0], &[a.to_array(), b.to_array()]);
        let mid = quat(c.sample(0.5));
        assert!(angle_between(mid, Quat::from_rotation_y(0.5)) < 1e-5, "{mid:?}");
        assert!((mid.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cubic_spline_is_gltf_hermite_with_tangents_scaled_by_the_interval() {
        // Keys at 0 and 2 s: value 0 -> 1, out-tangent 3 /s, in-tangent -1 /s.
        let c = channel(
            false,
            Interp::Cubic,
            &[0.0, 2.0],
            &[
                [9.0, 9.0, 9.0, 0.0],
                [0.0, 0.0, 0.0, 0.0],
                [3.0, 0.0, 0.0, 0.0],
                [-1.0, 0.0, 0.0, 0.0],
                [1.0, 1.0, 1.0, 0.0],
                [9.0, 9.0, 9.0, 0.0],
            ],
        );
        let h = 2.0f32;
        for u in [0.0f32, 0.25, 0.5, 0.75, 1.0] {
            let p = c.sample(u * h).x;
            let (out0, in1) = (3.0, -1.0);
            let expected = (-2.0 * u.powi(3) + 3.0 * u * u)
                + h * (u.powi(3) - 2.0 * u * u + u) * out0
                + h * (u.powi(3) - u * u) * in1;
            assert!((p - expected).abs() < 1e-6, "{p} vs {expected} at u = {u}");
        }
        // The ends are the values, not the tangents.
        assert_eq!(c.sample(-1.0).y, 0.0);
        assert_eq!(c.sample(5.0).y, 1.0);
        // Slope at the start is the out-tangent.
        let e = 1e-3;
        assert!(((c.sample(e).x - c.sample(0.0).x) / e - 3.0).abs() < 0.02);
    }

    #[test]
    fn cubic_rotations_come_out_unit() {
        let q0 = Quat::from_rotation_x(0.3);
        let q1 = Quat::from_rotation_x(1.2);
        let z = [0.0; 4];
        let c = channel(true, Interp::Cubic, &[0.0, 1.0], &[z, q0.to_array(), z, z, q1.to_array(), z]);
        let mid = quat(c.sample(0.5));
        assert!((mid.length() - 1.0).abs() < 1e-6);
        assert!(angle_between(mid, Quat::from_rotation_x(0.75)) < 0.05);
    }

    #[test]
    fn merged_times_are_sorted_and_unique() {
        assert_eq!(merge_times(vec![2.0, 0.0, 1.0, 2.0, 1.0 + 1e-8]), vec![0.0, 1.0, 2.0]);
    }

    #[test]
    fn orientation_ignores_scale() {
        let m = Mat4::from_scale_rotation_translation(Vec3::new(2.0, 0.5, 3.0), Quat::from_rotation_y(0.7), Vec3::ONE);
        assert!(angle_between(orientation_of(&m), Quat::from_rotation_y(0.7)) < 1e-5);
    }

    /// A tiny glTF builder: f32 accessors in one embedded base64 buffer.
    struct Builder {
        bytes: Vec<u8>,
        accessors: Vec<String>,
        views: Vec<String>,
    }

    impl Builder {
        fn new() -> Builder {
            Builder { bytes: Vec::new(), accessors: Vec::new(), views: Vec::new() }
        }

        fn floats(&mut self, data: &[f32], ty: &str, count: usize) -> usize {
            let offset = self.bytes.len();
            for v in data {
                self.bytes.extend_from_slice(&v.to_le_bytes());
            }
            self.views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#, data.len() * 4));
            let minmax = if ty == "SCALAR" {
                let lo = data.iter().copied().fold(f32::INFINITY, f32::min);
                let hi = data.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                format!(r#", "min": [{lo}], "max": [{hi}]"#)
            } else {
                String::new()
            };
            self.accessors.push(format!(
                r#"{{"bufferView": {}, "componentType": 5126, "count": {count}, "type": "{ty}"{minmax}}}"#,
                self.views.len() - 1
            ));
            self.accessors.len() - 1
        }

        fn finish(self, nodes: &str, animations: &str) -> String {
            const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
            let mut b64 = String::new();
            for chunk in self.bytes.chunks(3) {
                let n = chunk.iter().enumerate().fold(0u32, |n, (i, &b)| n | (b as u32) << (16 - 8 * i));
                for i in 0..4 {
                    if i <= chunk.len() {
                        b64.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
                    } else {
                        b64.push('=');
                    }
                }
            }
            format!(
                r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
                "nodes": {nodes},
                "cameras": [{{"type": "perspective", "name": "shotcam", "perspective": {{"yfov": 0.6, "znear": 0.1, "zfar": 200}}}}],
                "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{b64}"}}],
                "bufferViews": [{}], "accessors": [{}], "animations": {animations}}}"#,
                self.bytes.len(),
                self.views.join(","),
                self.accessors.join(",")
            )
        }
    }

    #[test]
    fn a_rotating_parent_swings_the_offset_camera_and_is_baked() {
        let mut b = Builder::new();
        let times = b.floats(&[0.0, 1.0], "SCALAR", 2);
        let q1 = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let rot = b.floats(&[0.0, 0.0, 0.0, 1.0, q1.x, q1.y, q1.z, q1.w], "VEC4", 2);
        let json = b.finish(
            r#"[{"name": "rig", "children": [1], "translation": [0, 1, 0]}, {"name": "cam", "camera": 0, "translation": [0, 0, 2]}]"#,
            &format!(
                r#"[{{"name": "orbit", "channels": [{{"sampler": 0, "target": {{"node": 0, "path": "rotation"}}}}],
                "samplers": [{{"input": {times}, "output": {rot}, "interpolation": "LINEAR"}}]}}]"#
            ),
        );
        let found = camera_animations_from_slice(json.as_bytes(), "orbit.gltf", None, 30.0).unwrap();
        assert!(found.skipped.is_empty() && found.warnings.is_empty(), "{found:?}");
        let a = &found.animations[0];
        assert_eq!(
            (a.camera_name.as_str(), a.node_name.as_str(), a.animation_name.as_str()),
            ("shotcam", "cam", "orbit")
        );
        assert_eq!(a.baked, Some(BakeReason::NotLinearInWorld));
        assert_eq!(a.keys.len(), 31);
        for t in [0.0f32, 0.3, 0.5, 1.0] {
            let angle = std::f32::consts::FRAC_PI_2 * t;
            let expected = Vec3::new(2.0 * angle.sin(), 1.0, 2.0 * angle.cos());
            let pose = a.pose_at(t).unwrap();
            assert!((pose.eye - expected).length() < 1e-5, "{t}: {:?} vs {expected:?}", pose.eye);
            assert!(angle_between(pose.orientation, Quat::from_rotation_y(angle)) < 1e-5);
        }
        // The chord error of the baked keys: r (1 - cos(w h / 2)) for w = pi/2 rad/s, h = 1/30 s.
        let bound = 2.0 * (1.0 - (std::f32::consts::FRAC_PI_2 / 60.0).cos());
        assert!(a.max_error_m <= bound * 1.01 + 1e-6 && a.max_error_m > bound * 0.5, "{} vs {bound}", a.max_error_m);
    }

    #[test]
    fn linear_channels_with_different_key_times_keep_their_union_when_linear_keys_follow() {
        let mut b = Builder::new();
        let t3 = b.floats(&[0.0, 1.0, 2.0], "SCALAR", 3);
        let tr = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 2.0], "VEC3", 3);
        let t2 = b.floats(&[0.5, 2.0], "SCALAR", 2);
        let q = Quat::from_rotation_y(0.9);
        let rot = b.floats(&[0.0, 0.0, 0.0, 1.0, q.x, q.y, q.z, q.w], "VEC4", 2);
        let step = b.floats(&[1.0, 1.0, 1.0, 2.0, 2.0, 2.0], "VEC3", 2);
        let json = b.finish(
            r#"[{"name": "cam", "camera": 0}]"#,
            &format!(
                r#"[{{"name": "a", "channels": [{{"sampler": 0, "target": {{"node": 0, "path": "translation"}}}},
                                                {{"sampler": 1, "target": {{"node": 0, "path": "rotation"}}}}],
                    "samplers": [{{"input": {t3}, "output": {tr}}}, {{"input": {t2}, "output": {rot}}}]}},
                   {{"name": "b", "channels": [{{"sampler": 0, "target": {{"node": 0, "path": "translation"}}}},
                                                {{"sampler": 1, "target": {{"node": 0, "path": "scale"}}}}],
                    "samplers": [{{"input": {t3}, "output": {tr}}}, {{"input": {t2}, "output": {step}, "interpolation": "STEP"}}]}}]"#
            ),
        );
        let found = camera_animations_from_slice(json.as_bytes(), "two.gltf", None, 25.0).unwrap();
        assert!(found.skipped.is_empty(), "{:?}", found.skipped);
        let a = &found.animations[0];
        assert_eq!(a.baked, None);
        assert_eq!(a.interpolation, KeyInterpolation::Linear);
        assert_eq!(a.keys.iter().map(|k| k.time_s).collect::<Vec<_>>(), [0.0, 0.5, 1.0, 2.0]);
        assert!(a.max_error_m < 1e-5 && a.max_error_rad < 1e-5, "{} {}", a.max_error_m, a.max_error_rad);
        for t in [0.2f32, 0.7, 1.6] {
            let (k, p) = (a.keys_at(t).unwrap(), a.pose_at(t).unwrap());
            assert!((k.eye - p.eye).length() < 1e-5 && angle_between(k.orientation, p.orientation) < 1e-5, "{t}");
        }
        let b = &found.animations[1];
        // 51 frames over 2 s at 25 fps, and the scale's key at 0.5 s (half-way between frames).
        assert_eq!((b.baked, b.baked_fps, b.keys.len()), (Some(BakeReason::MixedInterpolation), Some(25.0), 52));
        assert!(b.keys.iter().any(|k| k.time_s == 0.5));
        assert_eq!((b.start_s, b.end_s), (0.0, 2.0));
    }

    #[test]
    fn a_malformed_sampler_skips_that_animation_with_one_sentence() {
        let mut b = Builder::new();
        let times = b.floats(&[0.0, 1.0, 2.0], "SCALAR", 3);
        let tr = b.floats(&[0.0; 6], "VEC3", 2);
        let json = b.finish(
            r#"[{"name": "cam", "camera": 0}]"#,
            &format!(
                r#"[{{"channels": [{{"sampler": 0, "target": {{"node": 0, "path": "translation"}}}}],
                "samplers": [{{"input": {times}, "output": {tr}}}]}}]"#
            ),
        );
        let found = camera_animations_from_slice(json.as_bytes(), "bad.gltf", None, 30.0).unwrap();
        assert!(found.animations.is_empty());
        let msg = found.skipped[0].error.to_string();
        assert_eq!(
            msg,
            "bad.gltf: animation 0 cannot be imported for camera \"shotcam\": sampler 0 (the translation of node \"cam\") has 2 output values for 3 key times, and LINEAR needs 3"
        );
    }

    #[test]
    fn non_increasing_and_non_finite_times_are_errors() {
        for (data, expect) in [
            ([0.0f32, 1.0, 1.0], "do not increase"),
            ([0.0, f32::NAN, 2.0], "non-finite key time"),
            ([-1.0, 0.0, 1.0], "negative key time"),
        ] {
            let mut b = Builder::new();
            let times = b.floats(&data, "SCALAR", 3);
            let tr = b.floats(&[0.0; 9], "VEC3", 3);
            let json = b.finish(
                r#"[{"name": "cam", "camera": 0}]"#,
                &format!(
                    r#"[{{"channels": [{{"sampler": 0, "target": {{"node": 0, "path": "translation"}}}}],
                    "samplers": [{{"input": {times}, "output": {tr}, "interpolation": "STEP"}}]}}]"#
                ),
            );
            let found = camera_animations_from_slice(json.as_bytes(), "t.gltf", None, 30.0).unwrap();
            let msg = found.skipped.first().map(|s| s.error.to_string()).unwrap_or_default();
            assert!(msg.contains(expect), "{msg}");
        }
    }
}
