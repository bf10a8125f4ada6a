//! The channels that animate a camera's node chain, read from a glTF sampler and sampled
//! at any time (STEP, LINEAR with slerp, CUBICSPLINE), and the chain itself: each node's rest
//! transform and channels, composed into the camera's world eye and orientation.

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};
use gltf::animation::{Interpolation as GltfInterpolation, Property};

use super::read_floats;

/// How a channel goes from key to key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Interp {
    Step,
    Linear,
    Cubic,
}

/// One animated property of one node: key times and values (VEC3 values have w = 0; for
/// CUBICSPLINE three per key: in-tangent, value, out-tangent).
#[derive(Clone, Debug)]
pub(super) struct Channel {
    pub(super) rotation: bool,
    pub(super) interp: Interp,
    pub(super) times: Vec<f32>,
    pub(super) values: Vec<Vec4>,
}

impl Channel {
    pub(super) fn value(&self, k: usize) -> Vec4 {
        match self.interp {
            Interp::Cubic => self.values[3 * k + 1],
            _ => self.values[k],
        }
    }

    /// The value at `t`, clamped to the first and last keys outside them (rotations as
    /// unit quaternions in xyzw).
    pub(super) fn sample(&self, t: f32) -> Vec4 {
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
pub(super) fn quat(v: Vec4) -> Quat {
    let len = v.length();
    if len.is_finite() && len > 1e-12 { Quat::from_vec4(v / len) } else { Quat::IDENTITY }
}

/// One node of a camera's chain: its rest transform and which channels animate it.
#[derive(Clone, Debug)]
pub(super) struct ChainNode {
    pub(super) rest: Mat4,
    pub(super) rest_trs: (Vec3, Quat, Vec3),
    pub(super) translation: Option<usize>,
    pub(super) rotation: Option<usize>,
    pub(super) scale: Option<usize>,
}

/// Everything needed to compose a camera's world pose at any time.
#[derive(Clone, Debug)]
pub(super) struct ChainEval {
    pub(super) nodes: Vec<ChainNode>,
    pub(super) channels: Vec<Channel>,
}

impl ChainEval {
    pub(super) fn local(&self, node: &ChainNode, t: f32) -> Mat4 {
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
    pub(super) fn pose(&self, t: f32) -> Result<(Vec3, Quat), String> {
        let world = self.nodes.iter().fold(Mat4::IDENTITY, |world, node| world * self.local(node, t));
        if !world.is_finite() {
            return Err(format!("the camera's world transform is not finite at {t} s"));
        }
        Ok((world.transform_point3(Vec3::ZERO), orientation_of(&world)))
    }
}

/// The unit quaternion of a world matrix's -Z (forward) and +Y (up) axes, orthonormalised
/// (scale and shear removed), with the importer's fallbacks for degenerate axes.
pub(super) fn orientation_of(world: &Mat4) -> Quat {
    let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let mut up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    if up.cross(forward).length_squared() < 1e-8 {
        up = forward.any_orthonormal_vector();
    }
    let right = forward.cross(up).normalize_or(Vec3::X);
    let up = right.cross(forward);
    Quat::from_mat3(&Mat3::from_cols(right, up, -forward)).normalize()
}

pub(super) fn property_name(p: Property) -> &'static str {
    match p {
        Property::Translation => "translation",
        Property::Rotation => "rotation",
        Property::Scale => "scale",
        Property::MorphTargetWeights => "weights",
    }
}

/// Reads and checks one channel's sampler.
pub(super) fn read_channel(
    buffers: &[Vec<u8>],
    channel: &gltf::animation::Channel,
    target: &str,
) -> Result<Channel, String> {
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
