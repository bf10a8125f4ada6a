use glam::Vec3;

use super::data::{decode_base64, percent_decode};
use super::*;
use crate::scene::{AlphaMode, CameraId, LocalLight, LocalLightKind, Material, MetallicRoughness};

fn encode_base64(data: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in data.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A triangle in the XY plane (CCW seen from +Z) with u16 indices `indices`, a point
/// light at (0, 5, 0) and a camera at (0, 1, 10); `buffer` is the buffer JSON object.
fn triangle_gltf(indices: [u16; 3], buffer: &str) -> String {
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"type": "point", "color": [1, 0.5, 0.25], "intensity": 20, "name": "bulb"}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"nodes": [0, 1, 2]}}],
  "nodes": [
    {{"name": "tri", "mesh": 0, "translation": [1, 2, 3]}},
    {{"name": "lamp", "translation": [0, 5, 0],
      "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "cam", "camera": 0, "translation": [0, 1, 10]}}
  ],
  "cameras": [{{"type": "perspective",
    "perspective": {{"yfov": 0.8, "znear": 0.1, "aspectRatio": 1.5}}}}],
  "meshes": [{{"name": "Tri", "primitives": [
    {{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0}}]}}],
  "materials": [{{"name": "gold", "pbrMetallicRoughness": {{
    "baseColorFactor": [1, 0.5, 0, 1], "metallicFactor": 1, "roughnessFactor": 0.25}}}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
      "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}
  ],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}
  ],
  "buffers": [{buffer}]
}}"#,
        buffer = buffer.replace("INDICES", &format!("{indices:?}"))
    )
}

fn triangle_bytes(indices: [u16; 3]) -> Vec<u8> {
    let mut data = Vec::new();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p {
            data.extend(c.to_le_bytes());
        }
    }
    for i in indices {
        data.extend(i.to_le_bytes());
    }
    data.extend([0, 0]);
    data
}

fn embedded_triangle(indices: [u16; 3]) -> String {
    let data = triangle_bytes(indices);
    let buffer = format!(
        r#"{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}"#,
        data.len(),
        encode_base64(&data)
    );
    triangle_gltf(indices, &buffer)
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut json = json.as_bytes().to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

fn check_triangle_scene(scene: &Scene) {
    assert_eq!(scene.objects.len(), 1);
    assert_eq!(scene.meshes.len(), 1);
    let object = &scene.objects[0];
    assert_eq!(object.name, "tri");
    assert_eq!(object.world_from_object.transform_point3(Vec3::ZERO), Vec3::new(1.0, 2.0, 3.0));
    let mesh = &scene.meshes[object.mesh];
    assert_eq!(mesh.indices, vec![0, 1, 2]);
    // Normals were missing: generated from the counter-clockwise winding, +Z.
    for v in &mesh.vertices {
        assert_eq!(v.normal, [0.0, 0.0, 1.0]);
    }
    assert_eq!(scene.lights.len(), 1);
    let light = &scene.lights[0];
    assert_eq!(light.name, "bulb");
    assert_eq!(light.kind, LocalLightKind::Point);
    assert_eq!(light.position, Vec3::new(0.0, 5.0, 0.0));
    assert_eq!(light.intensity_cd, 20.0);
    assert_eq!(light.color, Vec3::new(1.0, 0.5, 0.25));
    assert_eq!(light.range_m, LocalLight::default_range_m(20.0));
    let camera = scene.camera.expect("camera");
    assert_eq!(camera.eye, Vec3::new(0.0, 1.0, 10.0));
    assert_eq!(camera.target, Vec3::new(0.0, 1.0, 9.0));
    assert_eq!(camera.up, Vec3::Y);
    assert_eq!(camera.fov_y_rad, 0.8);
    assert_eq!(camera.near_m, 0.1);
    assert_eq!(camera.far_m, 1000.0);
    // Metallic/roughness -> specular/gloss.
    let m = &scene.materials[object.material];
    assert_eq!(m.name, "gold");
    assert_eq!(m.specular_color, [1.0, 0.5, 0.0]);
    assert_eq!(&m.base_color[..3], &[1.0, 0.5, 0.0], "glTF's base colour, split per pixel on the GPU");
    assert_eq!(m.gloss, 0.75);
    assert_eq!(m.metallic_roughness, Some(MetallicRoughness { metallic: 1.0, roughness: 0.25, texture: None }));
}

#[test]
fn lookdev_material_options_come_from_extras() {
    let json = embedded_triangle([0, 1, 2]).replacen(
        r#""name": "gold","#,
        r#""name": "gold", "alphaMode": "BLEND", "extras": {"lookdev_writes_depth_map": true, "lookdev_casts_shadow": false},"#,
        1,
    );
    let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
    let m = &scene.materials[0];
    assert_eq!(m.alpha_mode, AlphaMode::Blend);
    assert!(m.writes_depth_map && !m.casts_shadow);
    let plain = load_from_slice(embedded_triangle([0, 1, 2]).as_bytes(), "mem/tri.gltf", None).unwrap();
    assert!(!plain.materials[0].writes_depth_map && plain.materials[0].casts_shadow);
}

#[test]
fn unsupported_optional_extensions_are_one_warning_each() {
    let json = embedded_triangle([0, 1, 2]).replacen(
        r#""extensionsUsed": ["KHR_lights_punctual"]"#,
        r#""extensionsUsed": ["KHR_lights_punctual", "KHR_materials_clearcoat", "KHR_materials_sheen"]"#,
        1,
    );
    let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
    let about: Vec<&String> = scene.warnings.iter().filter(|w| w.contains("is not supported")).collect();
    assert_eq!(about.len(), 2, "{:?}", scene.warnings);
    assert!(about[0].starts_with("mem/tri.gltf: the glTF extension KHR_materials_clearcoat is not supported"));
}

#[test]
fn every_camera_is_listed_by_name() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes.gltf");
    let scene = load(&path).unwrap();
    assert_eq!(scene.cameras.len(), 1);
    assert_eq!(scene.cameras[0].id.name, "main");
    assert_eq!(Some(scene.cameras[0].camera), scene.camera, "the first camera is the scene's own");
    assert_eq!(scene.find_camera("0").unwrap().id.name, "main");
    let err = scene.find_camera("side").unwrap_err();
    assert_eq!(err, "no camera \"side\": the cameras are 0 \"main\" (glTF camera #0, node 6 \"camera\")");
}

/// Cameras listed in traversal order keep the file's own camera and node indices: the
/// first camera the importer meets here is the file's camera 2, on node 4.
#[test]
fn cameras_keep_their_gltf_index_and_node() {
    let perspective = r#""type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}"#;
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [4, 0, 1]}}],
  "nodes": [
    {{"name": "rig", "children": [3]}},
    {{"name": "far node", "camera": 0, "translation": [0, 0, 9]}},
    {{"name": "unused", "camera": 1}},
    {{"camera": 1, "translation": [0, 2, 0]}},
    {{"name": "close", "camera": 2}}
  ],
  "cameras": [{{"name": "wide", {perspective}}}, {{{perspective}}}, {{{perspective}}}]
}}"#
    );
    let scene = load_from_slice(json.as_bytes(), "mem/cams.gltf", None).unwrap();
    let ids: Vec<&CameraId> = scene.cameras.iter().map(|c| &c.id).collect();
    let id = |name: &str, gltf_camera, node, node_name: Option<&str>| CameraId {
        name: name.into(),
        gltf_camera,
        node,
        node_name: node_name.map(str::to_string),
    };
    // Node 4 (camera 2, named after its node), node 0's child 3 (camera 1, no names at all:
    // `camera N` by its position), node 1 (camera 0, its own name); node 2 is in no scene.
    assert_eq!(
        ids,
        [&id("close", 2, 4, Some("close")), &id("camera 1", 1, 3, None), &id("wide", 0, 1, Some("far node"))]
    );
    assert_eq!(scene.cameras[2].camera.eye, Vec3::new(0.0, 0.0, 9.0));
    assert_eq!(scene.camera, Some(scene.cameras[0].camera), "the first listed camera is the scene's own");
    let picked = |selector: &str| scene.find_camera(selector).map(|c| c.id.name.as_str());
    assert_eq!(picked("#0"), Ok("wide"));
    assert_eq!(picked("#2"), Ok("close"));
    assert_eq!(picked("node:3"), Ok("camera 1"));
    assert_eq!(picked("0"), Ok("close"), "a bare number is the position in the list");
    assert_eq!(picked("camera 1"), Ok("camera 1"));
    assert_eq!(
        picked("node:2").unwrap_err(),
        "no camera \"node:2\": the cameras are 0 \"close\" (glTF camera #2, node 4), \
         1 \"camera 1\" (glTF camera #1, node 3), 2 \"wide\" (glTF camera #0, node 1 \"far node\")"
    );
}

#[test]
fn embedded_triangle_loads() {
    let json = embedded_triangle([0, 1, 2]);
    let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
    assert_eq!(scene.name, "tri");
    check_triangle_scene(&scene);
    assert!(scene.sun.is_none());
}

#[test]
fn glb_loads() {
    let data = triangle_bytes([0, 1, 2]);
    let json = triangle_gltf([0, 1, 2], &format!(r#"{{"byteLength": {}}}"#, data.len()));
    let bytes = glb(&json, &data);
    let scene = load_from_slice(&bytes, "tri.glb", None).unwrap();
    check_triangle_scene(&scene);
    // Every truncation is an error, never a panic.
    for len in (0..bytes.len()).step_by(7) {
        assert!(load_from_slice(&bytes[..len], "cut.glb", None).is_err(), "{len}");
    }
    let mut tiny = bytes.clone();
    tiny[8..12].copy_from_slice(&3u32.to_le_bytes());
    assert!(load_from_slice(&tiny, "tiny.glb", None).is_err());
}

#[test]
fn malformed_json_is_an_error_naming_the_file() {
    let e = load_from_slice(b"{ not json", "assets/broken.gltf", None).unwrap_err();
    let message = e.to_string();
    assert!(message.starts_with("assets/broken.gltf: not a valid glTF file: "), "{message}");
    assert!(!message.contains('\n'));
    let e = load_from_slice(b"", "empty.gltf", None).unwrap_err();
    assert!(e.to_string().starts_with("empty.gltf: "), "{e}");
    let e = load_from_slice(br#"{"asset": {"version": "2.0"}, "nodes": [{"mesh": 4}]}"#, "idx.gltf", None).unwrap_err();
    assert!(e.to_string().starts_with("idx.gltf: not a valid glTF file: "), "{e}");
    let e = load_from_slice(
        br#"{"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_draco_mesh_compression"]}"#,
        "draco.gltf",
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("KHR_draco_mesh_compression"), "{e}");
}

#[test]
fn index_out_of_range_is_an_error() {
    let json = embedded_triangle([0, 1, 7]);
    let e = load_from_slice(json.as_bytes(), "x.gltf", None).unwrap_err();
    assert_eq!(e.to_string(), "x.gltf: mesh \"Tri\" primitive 0 has index 7, out of range for its 3 vertices");
}

#[test]
fn missing_position_and_short_buffers_are_errors() {
    let json = embedded_triangle([0, 1, 2]).replace(r#""POSITION": 0"#, r#""TEXCOORD_0": 0"#);
    let e = load_from_slice(json.as_bytes(), "x.glb", None).unwrap_err();
    assert!(e.to_string().contains("x.glb: mesh \"Tri\" primitive 0"), "{e}");
    let json = embedded_triangle([0, 1, 2]).replace(r#""POSITION": 0"#, r#""POSITION": 0, "NORMAL": 1"#);
    assert!(load_from_slice(json.as_bytes(), "x.gltf", None).is_err());
    let json = embedded_triangle([0, 1, 2]).replace(r#""attributes": {"POSITION": 0}"#, r#""attributes": {}"#);
    let e = load_from_slice(json.as_bytes(), "x.glb", None).unwrap_err();
    assert_eq!(e.to_string(), "x.glb: mesh \"Tri\" primitive 0 has no POSITION attribute");
    let json = embedded_triangle([0, 1, 2]).replace(r#""count": 3, "type": "VEC3""#, r#""count": 30, "type": "VEC3""#);
    let e = load_from_slice(json.as_bytes(), "x.gltf", None).unwrap_err();
    assert!(e.to_string().contains("run past the end"), "{e}");
    let json = embedded_triangle([0, 1, 2]).replace(r#""count": 3, "type": "VEC3""#, r#""count": 0, "type": "VEC3""#);
    assert!(load_from_slice(json.as_bytes(), "x.gltf", None).is_err());
}

#[test]
fn external_buffers() {
    let dir = std::env::temp_dir().join(format!("lookdev-gltf-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = triangle_bytes([0, 1, 2]);
    let json = triangle_gltf([0, 1, 2], &format!(r#"{{"byteLength": {}, "uri": "tri%20data.bin"}}"#, data.len()));
    let path = dir.join("tri.gltf");
    std::fs::write(&path, &json).unwrap();
    let e = load(&path).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: cannot read buffer \"tri%20data.bin\": {} does not exist",
            path.display(),
            dir.join("tri data.bin").display()
        )
    );
    std::fs::write(dir.join("tri data.bin"), &data).unwrap();
    check_triangle_scene(&load(&path).unwrap());
    // From memory there is no folder to look in.
    let e = load_from_slice(json.as_bytes(), "tri.gltf", None).unwrap_err();
    assert!(e.to_string().starts_with("tri.gltf: cannot read buffer"), "{e}");
    std::fs::write(dir.join("tri data.bin"), &data[..20]).unwrap();
    assert!(load(&path).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn nonexistent_path_is_an_error_naming_it() {
    let path = Path::new("no/such/dir/missing.gltf");
    let e = load(path).unwrap_err();
    assert_eq!(e.to_string(), "no/such/dir/missing.gltf: the file does not exist");
    assert_eq!(e.file(), "no/such/dir/missing.gltf");
}

#[test]
fn base64_round_trip() {
    for len in 0..20 {
        let data: Vec<u8> = (0..len).map(|i| (i * 37 + 11) as u8).collect();
        assert_eq!(decode_base64(&encode_base64(&data)).unwrap(), data);
    }
    assert!(decode_base64("ab*c").is_err());
    assert_eq!(percent_decode("a%20b%2"), b"a b%2");
}

#[test]
fn embedded_png_texture() {
    let mut png = Vec::new();
    let pixels: Vec<u8> = (0..16).map(|i| i as u8 * 16).collect();
    image::RgbaImage::from_raw(2, 2, pixels.clone())
        .unwrap()
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let json = embedded_triangle([0, 1, 2])
        .replace(r#""metallicFactor": 1,"#, r#""metallicFactor": 0, "baseColorTexture": {"index": 0},"#)
        .replace(
            r#""accessors""#,
            &format!(
                r#""textures": [{{"source": 0}}],
  "images": [{{"name": "checker", "uri": "data:image/png;base64,{}"}}],
  "accessors""#,
                encode_base64(&png)
            ),
        );
    let scene = load_from_slice(json.as_bytes(), "tex.gltf", None).unwrap();
    assert_eq!(scene.textures.len(), 1);
    let t = &scene.textures[0];
    assert_eq!((t.width, t.height), (2, 2));
    assert_eq!(t.rgba8, pixels);
    let m = &scene.materials[0];
    assert_eq!(m.base_color_texture.map(|t| t.texture), Some(0));
    assert_eq!(m.base_color, [1.0, 0.5, 0.0, 1.0]);
    assert!((m.specular_color[0] - 0.04).abs() < 1e-6);
    // A broken image is an error naming it.
    let broken = json.replace("data:image/png;base64,", "data:image/png;base64,AAAA");
    let e = load_from_slice(broken.as_bytes(), "tex.gltf", None).unwrap_err();
    assert!(e.to_string().starts_with("tex.gltf: cannot decode image \"checker\""), "{e}");
}

#[test]
fn hierarchy_cycles_are_errors() {
    let json = embedded_triangle([0, 1, 2]).replace(
        r#"{"name": "tri", "mesh": 0, "translation": [1, 2, 3]}"#,
        r#"{"name": "tri", "mesh": 0, "translation": [1, 2, 3], "children": [0]}"#,
    );
    let e = load_from_slice(json.as_bytes(), "cycle.gltf", None).unwrap_err();
    assert!(e.to_string().contains("more than once"), "{e}");
}

const SHAPES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/shapes.gltf");

#[test]
fn shapes_asset_loads() {
    let scene = load(Path::new(SHAPES)).unwrap();
    assert_eq!(scene.name, "shapes");
    assert!(scene.objects.len() >= 3, "{} objects", scene.objects.len());
    assert!(scene.meshes.len() >= 3);
    for o in &scene.objects {
        assert!(o.mesh < scene.meshes.len() && o.material < scene.materials.len());
    }
    for mesh in &scene.meshes {
        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
        for v in &mesh.vertices {
            assert!((Vec3::from(v.normal).length() - 1.0).abs() < 1e-3);
        }
    }
    assert!(scene.materials.iter().any(|m| m.base_color != Material::default().base_color));
    let points = scene.lights.iter().filter(|l| l.kind == LocalLightKind::Point).count();
    let spots: Vec<_> = scene.lights.iter().filter(|l| matches!(l.kind, LocalLightKind::Spot { .. })).collect();
    assert_eq!((points, spots.len()), (1, 1));
    // The spot light is aimed at the box at the origin.
    let spot = spots[0];
    let to_box = (Vec3::new(0.0, 0.5, 0.0) - spot.position).normalize();
    assert!(spot.direction.dot(to_box) > 0.99, "{}", spot.direction);
    let sun = scene.sun.as_ref().expect("sun");
    assert!(sun.direction_to_sun.y > 0.5, "the sun is above: {}", sun.direction_to_sun);
    let camera = scene.camera.expect("camera");
    let forward = (camera.target - camera.eye).normalize();
    assert!(forward.dot(-camera.eye.normalize()) > 0.98, "the camera looks at the origin");
    let (lo, hi) = scene.bounds();
    assert!(lo.is_finite() && hi.is_finite());
}

/// Deterministic mutations of the asset (digits changed, bytes dropped): errors or
/// scenes, never panics.
#[test]
fn mutated_files_do_not_panic() {
    let original = std::fs::read(SHAPES).unwrap();
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let digits: Vec<usize> = original.iter().enumerate().filter(|(_, b)| b.is_ascii_digit()).map(|(i, _)| i).collect();
    for _ in 0..300 {
        let mut bytes = original.clone();
        for _ in 0..1 + next() % 3 {
            let at = digits[(next() % digits.len() as u64) as usize];
            bytes[at] = b'0' + (next() % 10) as u8;
        }
        let _ = load_from_slice(&bytes, "mutated.gltf", None);
    }
    for _ in 0..50 {
        let cut = (next() % original.len() as u64) as usize;
        assert!(load_from_slice(&original[..cut], "cut.gltf", None).is_err());
    }
}
