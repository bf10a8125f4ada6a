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
//!
//! The channels and the node chain they compose are in `chain.rs`.

mod chain;
#[cfg(test)]
mod tests;

use std::path::Path;

use glam::{Mat4, Quat, Vec3, Vec4};
use gltf::animation::Property;

use super::CameraId;
use super::gltf_import::{SceneError, parse_document, read_file, read_floats};
use chain::{ChainEval, ChainNode, Channel, Interp, property_name, quat, read_channel};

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
