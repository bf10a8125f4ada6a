//! Real glTF materials: a metallic-roughness texture is read per pixel in the G-buffer.
//! Small glTF files are written by the test (a quad facing the camera, its textures as PNG
//! files beside it) and rendered; the G-buffer's albedo and specular are read back as raw
//! floats and compared with glTF's conversion (diffuse = base * (1 - metal),
//! F0 = lerp(0.04, base, metal), gloss = 1 - rough).

use std::path::{Path, PathBuf};

use glam::Vec3;
use lookdev_renderer::scene::{Camera, gltf_import};
use lookdev_renderer::{DebugView, FrameInput, LookSettings};
use lookdev_tests::{gpu, renderer};

/// A 2 m quad in the XY plane facing +Z, with `material` (glTF JSON) and the PNG files
/// `images` (name, RGBA of a uniform 4x4 image) beside it.
fn write_quad(dir: &Path, material: &str, images: &[(&str, [u8; 4])]) -> PathBuf {
    let positions: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
    let normals = [[0.0f32, 0.0, 1.0]; 4];
    let uvs: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin: Vec<u8> = Vec::new();
    for p in positions {
        p.iter().for_each(|v| bin.extend(v.to_le_bytes()));
    }
    for n in normals {
        n.iter().for_each(|v| bin.extend(v.to_le_bytes()));
    }
    for t in uvs {
        t.iter().for_each(|v| bin.extend(v.to_le_bytes()));
    }
    for i in indices {
        bin.extend(i.to_le_bytes());
    }
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    for (name, rgba) in images {
        let img = image::RgbaImage::from_pixel(4, 4, image::Rgba(*rgba));
        img.save(dir.join(name)).unwrap();
    }
    let image_list: Vec<String> = images.iter().map(|(n, _)| format!(r#"{{"uri": "{n}"}}"#)).collect();
    let textures: Vec<String> = (0..images.len()).map(|i| format!(r#"{{"source": {i}}}"#)).collect();
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}, "indices": 3, "material": 0}}]}}],
  "materials": [{material}],
  "textures": [{}],
  "images": [{}],
  "buffers": [{{"byteLength": {}, "uri": "quad.bin"}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 48, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 96, "byteLength": 32}},
    {{"buffer": 0, "byteOffset": 128, "byteLength": 12}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"}},
    {{"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}}
  ]
}}"#,
        textures.join(", "),
        image_list.join(", "),
        bin.len()
    );
    let path = dir.join("quad.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// A camera 3 m in front of the quad, looking at its centre.
fn quad_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.1,
        far_m: 20.0,
    }
}

/// The mean RGB of a debug view's raw data over the middle of a 128x128 frame of the quad.
fn centre_mean(path: &Path, view: DebugView) -> Vec3 {
    let gpu = gpu();
    let scene = gltf_import::load(path).unwrap_or_else(|e| panic!("{e}"));
    let camera = quad_camera();
    let mut r = renderer(&gpu, &scene, 128, 128);
    let data = r.render_view_data(&FrameInput { camera: &camera, look: &LookSettings::default(), view }).unwrap();
    let mut sum = Vec3::ZERO;
    let mut n = 0.0;
    for y in 48..80 {
        for x in 48..80 {
            let i = (y * 128 + x) * 4;
            sum += Vec3::new(data.rgba[i], data.rgba[i + 1], data.rgba[i + 2]);
            n += 1.0;
        }
    }
    sum / n
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

#[test]
fn a_metalness_of_zero_in_the_texture_gives_the_base_colour_as_albedo() {
    let dir = lookdev_tests::temp_dir("gltf-materials-dielectric");
    let base = [200u8, 120, 40, 255];
    // glTF's default metallic factor is 1: the texture's B = 0 makes it a dielectric. (The
    // asset that rendered black before: its metalness lived in the texture.)
    let material = r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicRoughnessTexture": {"index": 1}, "roughnessFactor": 1.0}}"#;
    let path = write_quad(&dir, material, &[("base.png", base), ("mr.png", [0, 128, 0, 255])]);
    let albedo = centre_mean(&path, DebugView::Albedo);
    let expected = Vec3::new(srgb_to_linear(base[0]), srgb_to_linear(base[1]), srgb_to_linear(base[2]));
    println!("albedo {albedo} expected {expected}");
    assert!((albedo - expected).abs().max_element() < 0.01, "albedo {albedo} is the base colour {expected}");
    let specular = centre_mean(&path, DebugView::Specular);
    println!("specular {specular}");
    assert!((specular - Vec3::splat(0.04)).abs().max_element() < 0.01, "a dielectric's F0 is 0.04: {specular}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_metalness_of_one_in_the_texture_makes_a_metal() {
    let dir = lookdev_tests::temp_dir("gltf-materials-metal");
    let base = [230u8, 180, 60, 255];
    let material =
        r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicRoughnessTexture": {"index": 1}}}"#;
    let path = write_quad(&dir, material, &[("base.png", base), ("mr.png", [0, 64, 255, 255])]);
    let albedo = centre_mean(&path, DebugView::Albedo);
    assert!(albedo.max_element() < 0.01, "a metal has no diffuse albedo: {albedo}");
    let specular = centre_mean(&path, DebugView::Specular);
    let expected = Vec3::new(srgb_to_linear(base[0]), srgb_to_linear(base[1]), srgb_to_linear(base[2]));
    println!("metal specular {specular} expected {expected}");
    assert!((specular - expected).abs().max_element() < 0.02, "a metal's F0 is its base colour: {specular}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scene_without_lights_is_lit_by_the_looks_default_sun() {
    let dir = lookdev_tests::temp_dir("gltf-materials-default-sun");
    let material = r#"{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 0.8}}"#;
    let path = write_quad(&dir, material, &[]);
    let gpu = gpu();
    let scene = gltf_import::load(&path).unwrap();
    assert!(scene.sun.is_none() && scene.lights.is_empty(), "the asset has no lights of its own");
    let camera = quad_camera();
    let mean = |look: &LookSettings| {
        let mut r = renderer(&gpu, &scene, 128, 128);
        assert!(r.frame_sun(look).is_some());
        let rgba = r.render_rgba8(&FrameInput { camera: &camera, look, view: DebugView::Final }).unwrap();
        rgba.chunks_exact(4).map(|p| f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])).sum::<f64>()
            / (rgba.len() / 4 * 3) as f64
    };
    let mut no_sun = LookSettings::default();
    no_sun.lighting.default_sun_illuminance = 0.0;
    let mut facing = LookSettings::default();
    // The sun straight behind the camera: the quad faces it.
    facing.lighting.default_sun_elevation_deg = 1.0;
    facing.lighting.default_sun_azimuth_deg = 0.0;
    let (dark, lit, front) = (mean(&no_sun), mean(&LookSettings::default()), mean(&facing));
    println!("quad without lights: ambient only {dark:.1}, default sun {lit:.1}, sun behind the camera {front:.1}");
    assert!(lit > dark + 5.0, "the default sun lights the asset ({dark:.1} -> {lit:.1})");
    assert!(front > lit, "its direction is a look parameter ({lit:.1} -> {front:.1})");
    std::fs::remove_dir_all(&dir).unwrap();
}
