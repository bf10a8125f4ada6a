//! `lookdev turntable` end to end: the real binary writes the shot (its camera keys on a
//! circle round the asset's bounds, or the environment's rotation keyed under a fixed
//! camera, lit by `--environment`'s HDRI), renders its frames and writes the contact sheet;
//! and what it refuses, in one sentence.

mod common;
use std::path::{Path, PathBuf};

use common::*;
use glam::Vec3;
use lookdev::timeline::shot::Shot;
use lookdev::timeline::turntable::ENVIRONMENT_ROTATION;

/// A 2 x 2 m quad facing +Z, off the origin (bounds (1, 0, -1) to (3, 2, -1)), as
/// `dir/asset.gltf` and its buffer.
fn write_asset(dir: &Path) -> PathBuf {
    let positions: [[f32; 3]; 4] = [[1.0, 0.0, -1.0], [3.0, 0.0, -1.0], [3.0, 2.0, -1.0], [1.0, 2.0, -1.0]];
    let mut bin: Vec<u8> = positions.as_flattened().iter().flat_map(|v| v.to_le_bytes()).collect();
    bin.extend([[0.0f32, 0.0, 1.0]; 4].as_flattened().iter().flat_map(|v| v.to_le_bytes()));
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("asset.bin"), &bin).unwrap();
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "indices": 2, "material": 0}}]}}],
  "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.5, 0.3, 1.0], "metallicFactor": 0.0}}, "doubleSided": true}}],
  "buffers": [{{"uri": "asset.bin", "byteLength": {}}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 96, "byteLength": 12}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [1, 0, -1], "max": [3, 2, -1]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}]}}"#,
        bin.len()
    );
    let path = dir.join("asset.gltf");
    std::fs::write(&path, gltf).unwrap();
    path
}

#[test]
fn a_turntable_is_a_shot_on_a_circle_its_frames_and_a_contact_sheet() {
    let dir = out_dir("turntable");
    let asset = write_asset(&dir);
    let out = dir.join("turntable");
    run_ok(
        lookdev()
            .args(["turntable", "--frames", "8", "--size", "128x72", "--scene"])
            .arg(&asset)
            .arg("--out")
            .arg(&out),
    );

    let shot = Shot::read(&out.join("turntable.shot.ron")).expect("the shot reads").value;
    let (lo, hi) = lookdev::scene_loading::load_scene(asset.to_str().unwrap()).unwrap().bounds();
    let center = (lo + hi) * 0.5;
    assert!((center - Vec3::new(2.0, 1.0, -1.0)).length() < 1e-6, "{center}");
    assert_eq!(shot.camera.keys.len(), 8);
    let offsets: Vec<Vec3> = shot.camera.keys.iter().map(|k| Vec3::from(k.position) - center).collect();
    let radius = offsets[0].length();
    for (i, offset) in offsets.iter().enumerate() {
        assert!(
            (offset.length() - radius).abs() < 1e-3,
            "key {i}: {} m from the centre, key 0 {radius} m",
            offset.length()
        );
        assert!((offset.y - offsets[0].y).abs() < 1e-3, "key {i} leaves the circle's plane");
        let turn = offset.x.atan2(offset.z).to_degrees().rem_euclid(360.0);
        assert!((turn - 45.0 * i as f32).abs() < 1e-2, "key {i} at {turn}°, not {}°", 45 * i);
        let looks = k_forward(&shot, i);
        assert!(looks.dot(-offset.normalize()) > 0.99999, "key {i} looks at the centre");
    }
    // The distance frames the bounding sphere at the keys' field of view.
    let fov = shot.camera.keys[0].fov_y_deg.to_radians();
    assert!((radius - (hi - lo).length() * 0.5 / (fov * 0.5).sin()).abs() < 1e-3);

    let frames = out.join("frames");
    let pictures: Vec<image::RgbaImage> =
        (0..8).map(|n| image::open(frames.join(format!("frame-{n:05}.png"))).expect("frame").to_rgba8()).collect();
    assert!(pictures.iter().all(|p| p.dimensions() == (128, 72)));
    assert!(!frames.join("frame-00008.png").exists(), "8 frames, not 9");
    assert_ne!(pictures[0].as_raw(), pictures[2].as_raw(), "the camera moved between frames");
    // 8 tiles of 128 x 72 in 3 columns and 3 rows, 4 pixels apart and round the edge.
    let sheet = image::open(out.join("contact-sheet.png")).expect("the contact sheet").to_rgba8();
    assert_eq!(sheet.dimensions(), (3 * 128 + 4 * 4, 3 * 72 + 4 * 4));
}

/// Where camera key `i` of `shot` looks.
fn k_forward(shot: &Shot, i: usize) -> Vec3 {
    shot.camera.keys[i].quat() * -Vec3::Z
}

#[test]
fn what_a_turntable_refuses_is_one_sentence() {
    let dir = out_dir("turntable-refused");
    let few = run_err(lookdev().args(["turntable", "--scene", "story", "--frames", "1", "--out"]).arg(dir.join("a")));
    assert_eq!(few, "lookdev: a turntable has 2 to 3600 frames, not 1");
    let file = dir.join("taken");
    std::fs::write(&file, "").unwrap();
    let taken = run_err(lookdev().args(["turntable", "--scene", "story", "--out"]).arg(&file));
    assert!(taken.contains("is a file, and the turntable writes a folder"), "{taken}");
    let missing = run_err(lookdev().args(["turntable", "--scene", "missing.gltf", "--out"]).arg(dir.join("b")));
    assert!(missing.starts_with("lookdev: ") && missing.contains("missing.gltf"), "{missing}");
}

#[test]
fn environment_mode_turns_the_environment_under_a_fixed_camera() {
    let dir = out_dir("turntable-environment");
    let out = dir.join("turntable");
    let studio = dir.join("studio.hdr");
    run_ok(lookdev().args(["hdri", "studio", "--size", "256x128", "--out"]).arg(&studio));
    run_ok(
        lookdev()
            .args([
                "turntable",
                "--scene",
                "story",
                "--mode",
                "environment",
                "--frames",
                "4",
                "--size",
                "64x36",
                "--environment",
            ])
            .arg(&studio)
            .arg("--out")
            .arg(&out),
    );
    let shot = Shot::read(&out.join("turntable.shot.ron")).unwrap().value;
    assert_eq!(shot.camera.keys.len(), 1, "the camera stays");
    let values: Vec<f32> = shot.track(ENVIRONMENT_ROTATION).unwrap().keys.iter().map(|k| k.value).collect();
    assert_eq!(values, [0.0, 90.0, 180.0, -90.0]);
    // Each frame's record holds its angle, and the camera of frame 0.
    let record = std::fs::read_to_string(out.join("frames/frames.jsonl")).unwrap();
    let lines: Vec<&str> = record.lines().collect();
    assert_eq!(lines.len(), 4);
    for (line, value) in lines.iter().zip(values) {
        assert!(line.contains(&format!("\"{ENVIRONMENT_ROTATION}\":{value:?}")), "{line}");
    }
    let sheet = image::open(out.join("contact-sheet.png")).unwrap();
    assert_eq!((sheet.width(), sheet.height()), (2 * 64 + 3 * 4, 2 * 36 + 3 * 4));
    // --environment lit the frames with the studio HDRI, and it turned between them.
    let frame = |n: u32| std::fs::read(out.join(format!("frames/frame-{n:05}.png"))).unwrap();
    assert_ne!(frame(0), frame(1), "the HDRI turned between frames 0 and 1");
    let refused = run_err(
        lookdev()
            .args(["turntable", "--scene", "story", "--mode", "environment", "--env-rotation", "30", "--out"])
            .arg(dir.join("refused")),
    );
    assert!(refused.contains("--env-rotation goes with --mode camera"), "{refused}");
}
