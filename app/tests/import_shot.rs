//! `lookdev import-shot`: glTF camera animations become story-mode shots. Each test writes a
//! small glTF file (embedded base64 buffer) and runs the real binary.

mod common;

use std::f32::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use common::{lookdev, out_dir, run_err, run_ok};
use glam::{Quat, Vec3};
use lookdev::timeline::curve::Interpolation;
use lookdev::timeline::shot::Shot;

/// A glTF file under construction: f32 accessors in one buffer.
#[derive(Default)]
struct Gltf {
    bytes: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Gltf {
    /// An accessor of `ty` (SCALAR, VEC3, VEC4) over `data`; SCALAR and VEC3 get min/max.
    fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let dims = match ty {
            "SCALAR" => 1,
            "VEC3" => 3,
            _ => 4,
        };
        let offset = self.bytes.len();
        for v in data {
            self.bytes.extend_from_slice(&v.to_le_bytes());
        }
        self.views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#, data.len() * 4));
        let bounds = if dims < 4 {
            let (mut lo, mut hi) = (vec![f32::INFINITY; dims], vec![f32::NEG_INFINITY; dims]);
            for c in data.chunks(dims) {
                for d in 0..dims {
                    lo[d] = lo[d].min(c[d]);
                    hi[d] = hi[d].max(c[d]);
                }
            }
            format!(r#", "min": {lo:?}, "max": {hi:?}"#)
        } else {
            String::new()
        };
        self.accessors.push(format!(
            r#"{{"bufferView": {}, "componentType": 5126, "count": {}, "type": "{ty}"{bounds}}}"#,
            self.views.len() - 1,
            data.len() / dims
        ));
        self.accessors.len() - 1
    }

    /// A sampler JSON object over new accessors: `times` and `values` (VEC3 or VEC4).
    fn sampler(&mut self, times: &[f32], values: &[f32], ty: &str, interpolation: &str) -> String {
        let input = self.floats(times, "SCALAR");
        let output = self.floats(values, ty);
        format!(r#"{{"input": {input}, "output": {output}, "interpolation": "{interpolation}"}}"#)
    }

    /// The file's text: the nodes (node 0 is the scene's root), a camera `shotcam` (and a
    /// second, `othercam`), a triangle mesh, and `animations`.
    fn text(mut self, nodes: &str, animations: &str) -> String {
        let positions = self.floats(&[-1.0, 0.0, -5.0, 1.0, 0.0, -5.0, 0.0, 2.0, -5.0], "VEC3");
        format!(
            r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": {nodes},
  "cameras": [
    {{"type": "perspective", "name": "shotcam", "perspective": {{"yfov": 0.7, "znear": 0.2, "zfar": 150, "aspectRatio": 1.5}}}},
    {{"type": "perspective", "name": "othercam", "perspective": {{"yfov": 0.9, "znear": 0.1}}}}
  ],
  "meshes": [{{"name": "tri", "primitives": [{{"attributes": {{"POSITION": {positions}}}}}]}}],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}],
  "bufferViews": [{}],
  "accessors": [{}],
  "animations": {animations}}}"#,
            self.bytes.len(),
            base64(&self.bytes),
            self.views.join(",\n    "),
            self.accessors.join(",\n    ")
        )
    }
}

fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (i, &b)| n | (b as u32) << (16 - 8 * i));
        for i in 0..4 {
            out.push(if i <= chunk.len() { ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char } else { '=' });
        }
    }
    out
}

/// One animation named `name` with `channels` over `samplers` (JSON arrays' contents).
fn animation(name: &str, channels: &[(usize, usize, &str)], samplers: &[String]) -> String {
    let channels: Vec<String> = channels
        .iter()
        .map(|(s, node, path)| format!(r#"{{"sampler": {s}, "target": {{"node": {node}, "path": "{path}"}}}}"#))
        .collect();
    format!(r#"{{"name": "{name}", "channels": [{}], "samplers": [{}]}}"#, channels.join(", "), samplers.join(", "))
}

/// Writes `text` as `dir/name` and returns the path.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `lookdev import-shot FILE --out OUT extra...` and reads the shot back.
fn import(file: &Path, out: &Path, extra: &[&str]) -> (String, Shot) {
    let line = run_ok(lookdev().arg("import-shot").arg(file).arg("--out").arg(out).args(extra));
    eprintln!("{line}");
    let loaded = Shot::read(out).unwrap_or_else(|e| panic!("the written shot reads back: {e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    (line, loaded.value)
}

fn flat(v: &[[f32; 3]]) -> Vec<f32> {
    v.iter().flatten().copied().collect()
}

fn flat4(v: &[Quat]) -> Vec<f32> {
    v.iter().flat_map(|q| q.to_array()).collect()
}

/// Orientations as cameras see them: the same up to sign.
fn same_orientation(a: Quat, b: Quat, tol: f32) -> bool {
    a.normalize().dot(b.normalize()).abs() >= 1.0 - tol
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn linear_keys_on_the_camera_node_keep_their_times_and_values() {
    let dir = out_dir("import-linear");
    let mut g = Gltf::default();
    let times = [0.0, 0.5, 1.25, 2.0];
    let positions = [[0.0, 1.5, 6.0], [1.0, 1.6, 5.0], [2.5, 2.0, 4.0], [3.0, 1.0, 2.0]];
    let rotations = [
        Quat::IDENTITY,
        Quat::from_rotation_y(0.3),
        Quat::from_euler(glam::EulerRot::YXZ, 0.6, -0.2, 0.05),
        Quat::from_euler(glam::EulerRot::YXZ, 0.9, -0.3, 0.0),
    ];
    let samplers = [
        g.sampler(&times, &flat(&positions), "VEC3", "LINEAR"),
        g.sampler(&times, &flat4(&rotations), "VEC4", "LINEAR"),
    ];
    let text = g.text(
        r#"[{"name": "camnode", "camera": 0, "translation": [9, 9, 9]}]"#,
        &format!("[{}]", animation("dolly", &[(0, 0, "translation"), (1, 0, "rotation")], &samplers)),
    );
    let file = write(&dir, "dolly.gltf", &text);
    let out = dir.join("dolly.shot.ron");
    let (line, shot) = import(&file, &out, &[]);
    assert_eq!(line.lines().count(), 1, "{line}");
    assert!(
        line.contains("4 camera keys")
            && line.contains("over 2 s")
            && line.contains("linear keys")
            && line.contains("camera 0 \"shotcam\"")
            && line.contains("animation 0 \"dolly\""),
        "{line}"
    );
    assert_eq!((shot.name.as_str(), shot.scene.as_str()), ("dolly", "dolly.gltf"));
    assert_eq!((shot.duration_s, shot.frame_rate), (2.0, 30.0));
    assert_eq!((shot.camera.near_m, shot.camera.far_m), (0.2, 150.0));
    assert!(shot.tracks.is_empty() && shot.look.is_none());
    assert_eq!(shot.camera.keys.len(), 4);
    for (i, k) in shot.camera.keys.iter().enumerate() {
        assert!((k.time_s - times[i]).abs() <= 1e-5, "key {i} at {}", k.time_s);
        assert!(close(Vec3::from(k.position), Vec3::from(positions[i]), 1e-5), "key {i}: {:?}", k.position);
        assert!(same_orientation(k.quat(), rotations[i], 1e-5), "key {i}: {:?} vs {:?}", k.orientation, rotations[i]);
        assert!((k.fov_y_deg - 0.7f32.to_degrees()).abs() < 1e-4);
        assert_eq!(k.interpolation, Interpolation::Linear);
    }
    // Between keys the shot follows the glTF's lerp and slerp.
    let cam = shot.camera_at(0.25).unwrap();
    assert!(close(cam.eye, Vec3::new(0.5, 1.55, 5.5), 1e-5), "{:?}", cam.eye);
    let expected = Quat::IDENTITY.slerp(Quat::from_rotation_y(0.3), 0.5);
    assert!((cam.target - cam.eye).normalize().dot(expected * -Vec3::Z) > 1.0 - 1e-6);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_animated_parent_is_composed_with_the_cameras_own_offset() {
    let dir = out_dir("import-parent");
    let mut g = Gltf::default();
    // The rig slides 4 m along +X and turns a quarter turn about +Y in 2 s; the camera sits
    // 1 m up and 3 m back on it, tilted 10 degrees down.
    let times = [0.0, 2.0];
    let turn = Quat::from_rotation_y(FRAC_PI_2);
    let samplers = [
        g.sampler(&times, &[0.0, 0.0, 0.0, 4.0, 0.0, 0.0], "VEC3", "LINEAR"),
        g.sampler(&times, &flat4(&[Quat::IDENTITY, turn]), "VEC4", "LINEAR"),
    ];
    let tilt = Quat::from_rotation_x(-10f32.to_radians());
    let nodes = format!(
        r#"[{{"name": "rig", "children": [1]}},
            {{"name": "camnode", "camera": 0, "translation": [0, 1, 3], "rotation": {:?}}}]"#,
        tilt.to_array()
    );
    let text = g
        .text(&nodes, &format!("[{}]", animation("rig move", &[(0, 0, "translation"), (1, 0, "rotation")], &samplers)));
    let file = write(&dir, "rig.gltf", &text);
    let (line, shot) = import(&file, &dir.join("rig.shot.ron"), &[]);
    assert!(line.contains("baked at 30 fps"), "an arc is not linear between the two keys: {line}");
    assert_eq!(shot.camera.keys.len(), 61, "a key per frame over 2 s at 30 fps");
    // The hand-computed world pose: rig translation + rig rotation * camera offset.
    let world = |t: f32| {
        let rig_r = Quat::from_rotation_y(FRAC_PI_2 * t / 2.0);
        let eye = Vec3::new(2.0 * t, 0.0, 0.0) + rig_r * Vec3::new(0.0, 1.0, 3.0);
        (eye, rig_r * tilt)
    };
    // The chord error between frames: r w^2 h^2 / 8 with r = 3 m, w = pi/4 rad/s, h = 1/30 s.
    let h = 1.0 / 30.0;
    let chord = 3.0 * (FRAC_PI_2 / 2.0).powi(2) * h * h / 8.0;
    for (t, tol) in [(0.0, 1e-4), (0.5, 1e-4), (1.0, 1e-4), (1.5, 1e-4), (2.0, 1e-4), (0.25, chord * 1.05 + 1e-5)] {
        let cam = shot.camera_at(t).unwrap();
        let (eye, q) = world(t);
        assert!(close(cam.eye, eye, tol), "at {t} s: {:?} vs {eye:?} (tolerance {tol})", cam.eye);
        let forward = (cam.target - cam.eye).normalize();
        assert!(forward.dot(q * -Vec3::Z) > 1.0 - 1e-6, "at {t} s the camera looks along {forward:?}");
        assert!(cam.up.normalize().dot(q * Vec3::Y) > 1.0 - 1e-6, "at {t} s its up is {:?}", cam.up);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn step_keys_become_hold_keys() {
    let dir = out_dir("import-step");
    let mut g = Gltf::default();
    let positions = [[0.0, 1.0, 5.0], [2.0, 1.0, 5.0], [2.0, 3.0, 1.0]];
    let samplers = [g.sampler(&[0.0, 1.0, 2.0], &flat(&positions), "VEC3", "STEP")];
    let text = g.text(
        r#"[{"name": "camnode", "camera": 0}]"#,
        &format!("[{}]", animation("cuts", &[(0, 0, "translation")], &samplers)),
    );
    let file = write(&dir, "cuts.gltf", &text);
    let (line, shot) = import(&file, &dir.join("cuts.shot.ron"), &[]);
    assert!(line.contains("3 camera keys") && line.contains("hold keys"), "{line}");
    assert!(shot.camera.keys.iter().all(|k| k.interpolation == Interpolation::Constant));
    for (t, expected) in [(0.0, 0), (0.99, 0), (1.0, 1), (1.5, 1), (2.0, 2)] {
        let eye = shot.camera_at(t).unwrap().eye;
        assert!(close(eye, Vec3::from(positions[expected]), 1e-6), "at {t} s: {eye:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// glTF's CUBICSPLINE segment on one component.
fn hermite(v0: f32, out0: f32, in1: f32, v1: f32, h: f32, u: f32) -> f32 {
    let (u2, u3) = (u * u, u * u * u);
    (2.0 * u3 - 3.0 * u2 + 1.0) * v0
        + h * (u3 - 2.0 * u2 + u) * out0
        + (-2.0 * u3 + 3.0 * u2) * v1
        + h * (u3 - u2) * in1
}

#[test]
fn cubic_splines_are_baked_within_the_stated_tolerance() {
    let dir = out_dir("import-cubic");
    let mut g = Gltf::default();
    // Keys at 0, 1 and 2.5 s on x (y, z constant); in-tangent, value, out-tangent per key.
    let times = [0.0f32, 1.0, 2.5];
    let x = [(0.0f32, 0.0f32, 4.0f32), (-1.0, 2.0, 3.0), (0.5, 1.0, 0.0)];
    let values: Vec<f32> = x.iter().flat_map(|&(a, v, b)| [a, 0.0, 0.0, v, 1.5, 6.0, b, 0.0, 0.0]).collect();
    let q = [Quat::IDENTITY, Quat::from_rotation_y(0.8), Quat::from_rotation_y(0.2)];
    let zero = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    let rot: Vec<f32> = q.iter().flat_map(|&q| [zero, q, zero]).flat_map(|q| q.to_array()).collect();
    let samplers = [g.sampler(&times, &values, "VEC3", "CUBICSPLINE"), g.sampler(&times, &rot, "VEC4", "CUBICSPLINE")];
    let text = g.text(
        r#"[{"name": "camnode", "camera": 0}]"#,
        &format!("[{}]", animation("crane", &[(0, 0, "translation"), (1, 0, "rotation")], &samplers)),
    );
    let file = write(&dir, "crane.gltf", &text);
    let (line, shot) = import(&file, &dir.join("crane.shot.ron"), &["--fps", "24"]);
    assert!(line.contains("baked at 24 fps because of CUBICSPLINE curves"), "{line}");
    assert_eq!(shot.frame_rate, 24.0);
    assert_eq!(shot.camera.keys.len(), 61, "a key per frame over 2.5 s at 24 fps");
    let gltf_at = |t: f32| {
        let k = if t < 1.0 { 0 } else { 1 };
        let h = times[k + 1] - times[k];
        let u = (t - times[k]) / h;
        let x = hermite(x[k].1, x[k].2, x[k + 1].0, x[k + 1].1, h, u);
        let c = |i: usize| hermite(q[k].to_array()[i], 0.0, 0.0, q[k + 1].to_array()[i], h, u);
        (Vec3::new(x, 1.5, 6.0), Quat::from_xyzw(c(0), c(1), c(2), c(3)).normalize())
    };
    // The stated tolerance: at frame times the baked shot is the glTF curve (1e-4 m, 1e-4
    // rad); between frames a chord of it, off by at most h^2/8 * max|x''| (h = 1/24 s).
    let h = 1.0f32 / 24.0;
    // (Inside each segment: the tangents differ at 1 s, where the curve has a corner.)
    let max_accel = (0..=2500)
        .map(|i| i as f32 / 1000.0)
        .filter(|t| (0.01..=2.49).contains(t) && (t - 1.0).abs() > 0.02)
        .map(|t| {
            let e = 1e-2;
            ((gltf_at(t + e).0.x - 2.0 * gltf_at(t).0.x + gltf_at(t - e).0.x) / (e * e)).abs()
        })
        .fold(0.0f32, f32::max);
    let between = h * h / 8.0 * max_accel * 1.1 + 1e-4;
    assert!(between < 5e-3, "the test curve is gentle: {between}");
    // Mid-interval of each glTF segment (frame times at 24 fps), then mid-frame times.
    for (t, tol) in
        [(0.5, 1e-4), (1.75, 1e-4), (0.5 + h / 2.0, between), (1.75 + h / 2.0, between), (2.2 + h / 3.0, between)]
    {
        let cam = shot.camera_at(t).unwrap();
        let (eye, q) = gltf_at(t);
        assert!(close(cam.eye, eye, tol), "at {t} s: {:?} vs the glTF's {eye:?} (tolerance {tol})", cam.eye);
        let forward = (cam.target - cam.eye).normalize();
        assert!(forward.angle_between(q * -Vec3::Z) < 2e-3, "at {t} s");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_malformed_sampler_is_one_sentence_naming_the_file() {
    let dir = out_dir("import-malformed");
    let mut g = Gltf::default();
    // Three key times, two values.
    let samplers = [g.sampler(&[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], "VEC3", "LINEAR")];
    let text = g.text(
        r#"[{"name": "camnode", "camera": 0}]"#,
        &format!("[{}]", animation("broken", &[(0, 0, "translation")], &samplers)),
    );
    let file = write(&dir, "broken.gltf", &text);
    let out = dir.join("broken.shot.ron");
    let output = lookdev().arg("import-shot").arg(&file).arg("--out").arg(&out).output().unwrap();
    assert_eq!(output.status.code(), Some(1), "an error, not a panic: {}", String::from_utf8_lossy(&output.stderr));
    let line = run_err(lookdev().arg("import-shot").arg(&file).arg("--out").arg(&out));
    assert_eq!(
        line,
        format!(
            "lookdev: {}: animation \"broken\" cannot be imported for camera \"shotcam\": sampler 0 (the translation of node \"camnode\") has 2 output values for 3 key times, and LINEAR needs 3",
            file.display()
        )
    );
    assert!(!out.exists(), "nothing is written");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn no_animated_camera_or_several_are_clear_errors() {
    let dir = out_dir("import-choice");
    let mut g = Gltf::default();
    let samplers = [g.sampler(&[0.0, 1.0], &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3", "LINEAR")];
    // The animation moves the mesh, not a camera.
    let text = g.text(
        r#"[{"name": "root", "children": [1, 2]}, {"name": "camnode", "camera": 0}, {"name": "prop", "mesh": 0}]"#,
        &format!("[{}]", animation("bob", &[(0, 2, "translation")], &samplers)),
    );
    let file = write(&dir, "static.gltf", &text);
    let out = dir.join("x.shot.ron");
    let line = run_err(lookdev().arg("import-shot").arg(&file).arg("--out").arg(&out));
    assert!(
        line.contains(&format!("{}: no animated camera", file.display())) && line.contains("0 \"shotcam\""),
        "{line}"
    );

    // Two animated cameras: pick one by name or index.
    let mut g = Gltf::default();
    let samplers = [
        g.sampler(&[0.0, 1.0], &[0.0, 1.0, 5.0, 1.0, 1.0, 5.0], "VEC3", "LINEAR"),
        g.sampler(&[0.0, 2.0], &[0.0, 1.0, 9.0, 0.0, 3.0, 9.0], "VEC3", "LINEAR"),
    ];
    let text = g.text(
        r#"[{"name": "root", "children": [1, 2]}, {"name": "a", "camera": 0}, {"name": "b", "camera": 1}]"#,
        &format!("[{}]", animation("both", &[(0, 1, "translation"), (1, 2, "translation")], &samplers)),
    );
    let file = write(&dir, "two.gltf", &text);
    let line = run_err(lookdev().arg("import-shot").arg(&file).arg("--out").arg(&out));
    assert!(line.contains("has 2 animated cameras") && line.contains("0 \"shotcam\", 1 \"othercam\""), "{line}");
    let (_, by_name) = import(&file, &out, &["--camera", "othercam"]);
    assert_eq!(by_name.duration_s, 2.0);
    let (_, by_index) = import(&file, &out, &["--camera", "1"]);
    assert_eq!(by_index, by_name);
    // ...or by the file's camera index, or by its node, as `render --camera` takes them.
    for selector in ["#1", "node:2"] {
        assert_eq!(import(&file, &out, &["--camera", selector]).1, by_name, "--camera {selector}");
    }
    let line = run_err(lookdev().arg("import-shot").arg(&file).arg("--out").arg(&out).args(["--camera", "nope"]));
    assert!(
        line.contains(
            "no camera \"nope\": the cameras are 0 \"shotcam\" (glTF camera #0, node 1 \"a\"), \
             1 \"othercam\" (glTF camera #1, node 2 \"b\")"
        ),
        "{line}"
    );
    let line = run_err(lookdev().arg("import-shot").arg(&file).args(["--out", "x.ron"]));
    assert!(line.contains("must end in .shot.ron"), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_written_shot_round_trips_and_renders() {
    let dir = out_dir("import-render");
    std::fs::create_dir_all(dir.join("shots")).unwrap();
    let mut g = Gltf::default();
    let samplers = [g.sampler(&[0.0, 1.0], &[0.0, 1.0, 2.0, 0.5, 1.0, 1.0], "VEC3", "LINEAR")];
    let text = g.text(
        r#"[{"name": "root", "children": [1, 2]}, {"name": "camnode", "camera": 0}, {"name": "tri", "mesh": 0}]"#,
        &format!("[{}]", animation("push in", &[(0, 1, "translation")], &samplers)),
    );
    let file = write(&dir, "push.gltf", &text);
    let out = dir.join("shots/push.shot.ron");
    let (_, shot) = import(&file, &out, &[]);
    assert_eq!(shot.scene, "../push.gltf", "the scene is relative to the shot's folder");
    // The reader gives back exactly what was written.
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(Shot::parse(&text, "push.shot.ron").unwrap().value.to_ron_string(), text);
    let png = dir.join("x.png");
    run_ok(
        lookdev().args(["render", "--shot"]).arg(&out).args(["--time", "0.5", "--size", "64x64", "--out"]).arg(&png),
    );
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (64, 64));
    std::fs::remove_dir_all(&dir).unwrap();
}
