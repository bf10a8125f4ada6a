//! Tests of the camera animation import: channel sampling, the chain's pose, the LINEAR
//! check and the bake.

use super::chain::orientation_of;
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
        let expected =
            (-2.0 * u.powi(3) + 3.0 * u * u) + h * (u.powi(3) - 2.0 * u * u + u) * out0 + h * (u.powi(3) - u * u) * in1;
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
    assert_eq!((a.camera_name.as_str(), a.node_name.as_str(), a.animation_name.as_str()), ("shotcam", "cam", "orbit"));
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
