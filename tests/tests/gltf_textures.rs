//! The glTF material model, texture by texture: each test writes a small glTF file (a 2 m
//! quad facing a camera 3 m away, tests/src/gltf_quad.rs), renders it at 128x128 and reads
//! the G-buffer back as raw floats, comparing with what glTF specifies.
//!
//! Pixel x of the frame sees world x = (x + 0.5 - 64) / 58.6 m (40° vertical field of view
//! at 3 m), so the quad spans pixels 6..122 and its u = (x_world + 1) / 2.

use glam::{Vec3, Vec4};
use lookdev_renderer::scene::{Camera, gltf_import};
use lookdev_renderer::{DebugView, FrameInput, LookSettings, ViewData};
use lookdev_tests::gltf_quad::{GltfQuad, uniform};
use lookdev_tests::{gpu, renderer};

const SIZE: u32 = 128;
/// glTF sampler filters.
const NEAREST: u32 = 9728;

fn camera(eye_z: f32) -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, eye_z),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.1,
        far_m: 20.0,
    }
}

/// Writes `quad` into a fresh folder and renders `view` (raw data) from +Z with `look`.
fn render(name: &str, quad: &GltfQuad, view: DebugView, look: &LookSettings) -> ViewData {
    render_from(name, quad, view, look, 3.0)
}

fn render_from(name: &str, quad: &GltfQuad, view: DebugView, look: &LookSettings, eye_z: f32) -> ViewData {
    render_with(name, quad, view, look, &camera(eye_z))
}

fn render_with(name: &str, quad: &GltfQuad, view: DebugView, look: &LookSettings, camera: &Camera) -> ViewData {
    let dir = lookdev_tests::temp_dir(&format!("gltf-textures-{name}"));
    let path = quad.write(&dir);
    let scene = gltf_import::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let gpu = gpu();
    let mut r = renderer(&gpu, &scene, SIZE, SIZE);
    let data = r.render_view_data(&FrameInput { camera, look, view }).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    data
}

fn texel(data: &ViewData, x: u32, y: u32) -> Vec4 {
    let i = ((y * SIZE + x) * 4) as usize;
    Vec4::from_slice(&data.rgba[i..i + 4])
}

/// Mean RGB over the frame's middle 32x32 pixels.
fn centre(data: &ViewData) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for y in 48..80 {
        for x in 48..80 {
            sum += texel(data, x, y).truncate();
        }
    }
    sum / 1024.0
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

const MATTE: &str =
    r#""pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 1}"#;

/// The tangent-space normal a normal-map texel encodes, times glTF's scale on x and y.
fn decoded(texel: [u8; 3], scale: f32) -> Vec3 {
    let d = |c: u8| c as f32 / 255.0 * 2.0 - 1.0;
    Vec3::new(d(texel[0]) * scale, d(texel[1]) * scale, d(texel[2])).normalize()
}

#[test]
fn a_normal_map_tilts_the_normal_by_its_slope() {
    let look = LookSettings::default();
    // u runs along +X and the image's up along +Y: tangent +X, bitangent +Y (MikkTSpace
    // tangents, generated because the file has none).
    for (name, texel, scale, expected_axes) in [
        ("x", [218u8, 128, 218], 1.0, (Vec3::X, Vec3::Y)),
        ("y", [128, 218, 218], 1.0, (Vec3::X, Vec3::Y)),
        ("scaled", [218, 90, 230], 0.5, (Vec3::X, Vec3::Y)),
    ] {
        let material = format!(r#"{{{MATTE}, "normalTexture": {{"index": 0, "scale": {scale}}}}}"#);
        let quad = GltfQuad::new(&material).image("n.png", uniform(4, 4, [texel[0], texel[1], texel[2], 255]));
        let normal = centre(&render(&format!("normal-{name}"), &quad, DebugView::Normals, &look));
        let m = decoded(texel, scale);
        let (t, b) = expected_axes;
        let expected = (t * m.x + b * m.y + Vec3::Z * m.z).normalize();
        println!("normal map {name}: texel {texel:?} scale {scale}: normal {normal}, expected {expected}");
        assert!((normal - expected).abs().max_element() < 0.01, "{name}: {normal} vs {expected}");
    }
    // The file's own TANGENT is used as it is: a flipped bitangent sign flips the y slope.
    let material = format!(r#"{{{MATTE}, "normalTexture": {{"index": 0}}}}"#);
    let mut quad = GltfQuad::new(&material).image("n.png", uniform(4, 4, [128, 218, 218, 255]));
    quad.attributes.push(("TANGENT", "VEC4", [1.0, 0.0, 0.0, -1.0].repeat(4)));
    let normal = centre(&render("normal-tangent", &quad, DebugView::Normals, &look));
    let m = decoded([128, 218, 218], 1.0);
    let expected = Vec3::new(0.0, -m.y, m.z).normalize();
    println!("TANGENT w = -1: normal {normal}, expected {expected}");
    assert!((normal - expected).abs().max_element() < 0.01);
}

#[test]
fn a_double_sided_back_face_is_lit_with_the_flipped_normal() {
    let look = LookSettings::default();
    let material = format!(r#"{{{MATTE}, "doubleSided": true, "normalTexture": {{"index": 0}}}}"#);
    let quad = GltfQuad::new(&material).image("n.png", uniform(4, 4, [218, 128, 218, 255]));
    // Seen from -Z: view space is the world turned half way round Y, so the front's +X tilt
    // is the view's -X, and the flipped face normal points at the camera (+Z in view).
    let normal = centre(&render_from("back", &quad, DebugView::Normals, &look, -3.0));
    let m = decoded([218, 128, 218], 1.0);
    let expected = Vec3::new(m.x, 0.0, m.z).normalize();
    println!("back face: normal {normal}, expected {expected}");
    assert!((normal - expected).abs().max_element() < 0.01, "{normal}");
}

/// A look lit by ambient light only (no sun, no SSAO), so the HDR value is ambient x occlusion.
fn ambient_only() -> LookSettings {
    let mut look = LookSettings::default();
    look.lighting.default_sun_illuminance = 0.0;
    look.ssao.enabled = false;
    look.dof.enabled = false;
    look
}

#[test]
fn occlusion_multiplies_the_ambient_light() {
    let look = ambient_only();
    let plain = centre(&render("occlusion-none", &GltfQuad::new(&format!("{{{MATTE}}}")), DebugView::Final, &look));
    for (strength, expected) in [(1.0f32, 128.0 / 255.0), (0.5, 1.0 - 0.5 * (1.0 - 128.0 / 255.0))] {
        let material = format!(r#"{{{MATTE}, "occlusionTexture": {{"index": 0, "strength": {strength}}}}}"#);
        let quad = GltfQuad::new(&material).image("o.png", uniform(4, 4, [128, 255, 255, 255]));
        let lit = centre(&render("occlusion", &quad, DebugView::Final, &look));
        let ratio = lit / plain;
        println!("occlusion R = 128, strength {strength}: ambient ratio {ratio} (expected {expected:.4})");
        assert!((ratio - Vec3::splat(expected)).abs().max_element() < 0.01, "{ratio}");
        let occlusion = centre(&render("occlusion-view", &quad, DebugView::Occlusion, &look));
        assert!((occlusion.x - expected).abs() < 0.01, "the occlusion view shows it: {occlusion}");
    }
}

#[test]
fn alpha_mask_cuts_at_the_cutoff_texel() {
    let look = LookSettings::default();
    // Four columns of alpha 0.25, 0.45, 0.55, 0.9, sampled nearest.
    let mut image = image::RgbaImage::new(4, 1);
    for (x, a) in [64u8, 115, 140, 230].into_iter().enumerate() {
        image.put_pixel(x as u32, 0, image::Rgba([255, 255, 255, a]));
    }
    for (cutoff, first_kept_u) in [(0.5f32, 0.5f32), (0.4, 0.25)] {
        let material = format!(
            r#"{{"alphaMode": "MASK", "alphaCutoff": {cutoff}, "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "metallicFactor": 0}}}}"#
        );
        let mut quad = GltfQuad::new(&material).image("a.png", image.clone());
        quad.samplers.push(format!(r#"{{"magFilter": {NEAREST}, "minFilter": {NEAREST}}}"#));
        let depth = render("mask", &quad, DebugView::Depth, &look);
        let row: Vec<String> = (0..SIZE).step_by(4).map(|x| format!("{:.0}", texel(&depth, x, 64).x)).collect();
        println!("cutoff {cutoff}: depth along the middle row {}", row.join(" "));
        let edge_px = (first_kept_u * 2.0 - 1.0) * 58.6 + 64.0;
        for x in (8..120).step_by(2) {
            if (x as f32 + 0.5 - edge_px).abs() < 2.0 {
                continue;
            }
            let d = texel(&depth, x, 64).x;
            let kept = x as f32 + 0.5 > edge_px;
            assert_eq!(d < 10.0, kept, "cutoff {cutoff}: pixel {x} depth {d} (edge at pixel {edge_px:.1})");
        }
        println!("alpha cutoff {cutoff}: cut left of pixel {edge_px:.1}, as the texels say");
    }
}

/// A 2x1 image: red left, green right, sampled nearest (with `wrap_s`).
fn red_green(transform: &str, wrap_s: u32) -> GltfQuad {
    let mut image = image::RgbaImage::new(2, 1);
    image.put_pixel(0, 0, image::Rgba([255, 0, 0, 255]));
    image.put_pixel(1, 0, image::Rgba([0, 255, 0, 255]));
    let material = format!(
        r#"{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0{transform}}}, "metallicFactor": 0}}}}"#
    );
    let mut quad = GltfQuad::new(&material).image("rg.png", image);
    quad.samplers.push(format!(r#"{{"magFilter": {NEAREST}, "minFilter": {NEAREST}, "wrapS": {wrap_s}}}"#));
    quad.extensions_used.push("KHR_texture_transform");
    quad
}

fn is_red(c: Vec4) -> bool {
    c.x > 0.9 && c.y < 0.05
}
fn is_green(c: Vec4) -> bool {
    c.y > 0.9 && c.x < 0.05
}

#[test]
fn texture_transform_and_wrap_modes_move_the_texel() {
    let look = LookSettings::default();
    const REPEAT: u32 = 10497;
    const CLAMP: u32 = 33071;
    let plain = render("rg", &red_green("", REPEAT), DebugView::Albedo, &look);
    assert!(is_red(texel(&plain, 30, 64)) && is_green(texel(&plain, 98, 64)));
    // Offset by half the image: the halves swap (the right half wraps round).
    let offset = r#", "extensions": {"KHR_texture_transform": {"offset": [0.5, 0]}}"#;
    let moved = render("rg-offset", &red_green(offset, REPEAT), DebugView::Albedo, &look);
    assert!(is_green(texel(&moved, 30, 64)) && is_red(texel(&moved, 98, 64)), "the offset moves the texel");
    // Scale 2 along u: pixel 80 (u = 0.64) reads u' = 1.28, red when repeating, the edge's
    // green when clamped; pixel 20 (u = 0.13) reads u' = 0.26, red either way.
    let scale = r#", "extensions": {"KHR_texture_transform": {"scale": [2, 1]}}"#;
    let repeat = render("rg-repeat", &red_green(scale, REPEAT), DebugView::Albedo, &look);
    let clamp = render("rg-clamp", &red_green(scale, CLAMP), DebugView::Albedo, &look);
    assert!(is_red(texel(&repeat, 20, 64)) && is_red(texel(&clamp, 20, 64)));
    assert!(is_red(texel(&repeat, 80, 64)), "repeat wraps u' = 1.28 to 0.28");
    assert!(is_green(texel(&clamp, 80, 64)), "clamp-to-edge keeps the last texel");
    // A rotation of 90°: the extension's matrix gives u' = -v, so the colour now varies
    // down the quad instead of across it: near the top (v = 0.21) u' wraps to 0.79, green;
    // near the bottom (v = 0.79) to 0.21, red.
    let rotated = r#", "extensions": {"KHR_texture_transform": {"rotation": 1.5707964}}"#;
    let turned = render("rg-rotated", &red_green(rotated, REPEAT), DebugView::Albedo, &look);
    let (top, bottom) = (texel(&turned, 64, 30), texel(&turned, 64, 98));
    println!("rotated 90°: top {top}, bottom {bottom}");
    assert!(is_green(top) && is_red(bottom), "rotation turns the texture: {top} {bottom}");
}

#[test]
fn mip_levels_average_a_distant_checker_to_grey() {
    let look = LookSettings::default();
    // 1-texel black and white checks, repeated 16 times across the quad: ~9 texels per pixel.
    let mut image = image::RgbaImage::new(64, 64);
    for (x, y, p) in image.enumerate_pixels_mut() {
        let v = if (x + y) % 2 == 0 { 255 } else { 0 };
        *p = image::Rgba([v, v, v, 255]);
    }
    let quad_with = |sampler: &str| {
        let material = r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"scale": [16, 16]}}}, "metallicFactor": 0}}"#;
        let mut quad = GltfQuad::new(material).image("checker.png", image.clone());
        quad.samplers.push(sampler.to_string());
        quad.extensions_used.push("KHR_texture_transform");
        quad
    };
    let spread = |data: &ViewData| {
        let mut values = Vec::new();
        for y in 40..88 {
            for x in 40..88 {
                values.push(texel(data, x, y).x);
            }
        }
        let mean = values.iter().sum::<f32>() / values.len() as f32;
        let worst = values.iter().map(|v| (v - mean).abs()).fold(0.0, f32::max);
        (mean, worst)
    };
    // Default filtering: trilinear over the generated mips, averaged in linear light (0.5).
    let (mean, worst) = spread(&render("mips", &quad_with("{}"), DebugView::Albedo, &look));
    println!("checker at a distance with mips: mean {mean:.3}, worst pixel {worst:.3} from it");
    assert!((mean - 0.5).abs() < 0.03, "the checker averages to linear grey 0.5: {mean}");
    assert!(worst < 0.06, "no shimmer: every pixel is near the mean ({worst})");
    // Nearest without mips (what the file asks for) aliases: the control that shows the
    // test can fail.
    let nearest = format!(r#"{{"magFilter": {NEAREST}, "minFilter": {NEAREST}}}"#);
    let (_, aliased) = spread(&render("no-mips", &quad_with(&nearest), DebugView::Albedo, &look));
    println!("nearest, no mips: worst pixel {aliased:.3} from the mean");
    assert!(aliased > 0.3, "{aliased}");
}

#[test]
fn a_texture_reads_the_uv_set_its_texcoord_names() {
    let look = LookSettings::default();
    let mut image = image::RgbaImage::new(2, 1);
    image.put_pixel(0, 0, image::Rgba([255, 255, 255, 255]));
    image.put_pixel(1, 0, image::Rgba([0, 0, 0, 255]));
    let quad_for = |tex_coord: u32| {
        let material = format!(r#"{{{MATTE}, "occlusionTexture": {{"index": 0, "texCoord": {tex_coord}}}}}"#);
        let mut quad = GltfQuad::new(&material).image("o.png", image.clone());
        quad.samplers.push(format!(r#"{{"magFilter": {NEAREST}, "minFilter": {NEAREST}}}"#));
        // TEXCOORD_1 points every corner at the black texel.
        quad.attributes.push(("TEXCOORD_1", "VEC2", [0.75, 0.5].repeat(4)));
        quad
    };
    let set0 = render("uv0", &quad_for(0), DebugView::Occlusion, &look);
    let set1 = render("uv1", &quad_for(1), DebugView::Occlusion, &look);
    assert!(texel(&set0, 30, 64).x > 0.99 && texel(&set0, 98, 64).x < 0.01, "TEXCOORD_0 spans the image");
    assert!(texel(&set1, 30, 64).x < 0.01 && texel(&set1, 98, 64).x < 0.01, "TEXCOORD_1 reads the black texel");
}

#[test]
fn vertex_colours_multiply_the_base_colour() {
    let look = LookSettings::default();
    for (ty, colour) in [("VEC4", vec![0.5f32, 0.25, 1.0, 1.0]), ("VEC3", vec![0.5, 0.25, 1.0])] {
        let mut quad = GltfQuad::new(&format!("{{{MATTE}}}"));
        quad.attributes.push(("COLOR_0", ty, colour.repeat(4)));
        let albedo = centre(&render("colour", &quad, DebugView::Albedo, &look));
        let expected = Vec3::new(0.4, 0.2, 0.8);
        println!("COLOR_0 {ty}: albedo {albedo}, expected {expected}");
        assert!((albedo - expected).abs().max_element() < 0.01, "{albedo}");
    }
}

#[test]
fn emissive_is_factor_times_texture_times_strength() {
    let look = LookSettings::default();
    let material = r#"{"emissiveFactor": [1, 0.5, 0.25], "emissiveTexture": {"index": 0}, "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}}"#;
    let mut quad = GltfQuad::new(material).image("e.png", uniform(4, 4, [128, 255, 255, 255]));
    quad.extensions_used.push("KHR_materials_emissive_strength");
    let emitted = centre(&render("emissive", &quad, DebugView::Emissive, &look));
    let expected = Vec3::new(4.0 * srgb_to_linear(128), 2.0, 1.0);
    println!("emissive: {emitted}, expected {expected}");
    // 8-bit colour over a float intensity: within 1% of the brightest channel.
    assert!((emitted - expected).abs().max_element() < 0.02 * expected.max_element(), "{emitted}");
    // And it reaches the picture: the HDR image holds at least the emitted light.
    let hdr = centre(&render("emissive-hdr", &quad, DebugView::Final, &ambient_only()));
    assert!((hdr - expected).min_element() > -0.05, "{hdr}");
}

#[test]
fn alpha_mask_cuts_the_shadow_too() {
    use glam::Mat4;
    use lookdev_renderer::scene::{AlphaMode, Material, Sampler, Scene, Sun, Texture, TextureSlot};
    use lookdev_tests::{floor_scene, object_at, quad_mesh};
    // A 2 m quad 1 m above a white floor, opaque on its -X half and cut away on its +X
    // half (alpha 0, nearest), under a sun straight overhead.
    let mut scene: Scene = floor_scene(6.0);
    scene.textures.push(Texture {
        name: "half".into(),
        width: 2,
        height: 1,
        rgba8: vec![200, 80, 40, 255, 200, 80, 40, 0],
        source: None,
    });
    let nearest = Sampler { mag_linear: false, min_linear: false, ..Default::default() };
    scene.materials.push(Material {
        name: "masked".into(),
        alpha_mode: AlphaMode::Mask,
        alpha_cutoff: 0.5,
        double_sided: true,
        base_color_texture: Some(TextureSlot { sampler: nearest, ..TextureSlot::new(0) }),
        ..Default::default()
    });
    scene.meshes.push(quad_mesh(2.0));
    scene.objects.push(object_at(1, 1, Mat4::from_translation(Vec3::Y)));
    scene.sun = Some(Sun { direction_to_sun: Vec3::Y, color: Vec3::ONE, illuminance_lux: 3.0 });
    // A low camera that sees the floor under the quad.
    let camera = Camera {
        eye: Vec3::new(0.0, 0.5, 4.0),
        target: Vec3::new(0.0, 0.0, 0.0),
        up: Vec3::Y,
        fov_y_rad: 50f32.to_radians(),
        near_m: 0.1,
        far_m: 30.0,
    };
    let gpu = gpu();
    let mut r = renderer(&gpu, &scene, SIZE, SIZE);
    let look = LookSettings::default();
    let shadow = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Shadow }).unwrap();
    let position = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Position }).unwrap();
    let (mut under_opaque, mut under_cut) = (Vec::new(), Vec::new());
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = texel(&position, x, y);
            if p.w < 0.5 || p.y.abs() > 0.01 || p.z.abs() > 0.7 {
                continue;
            }
            let lit = texel(&shadow, x, y).x;
            if (-0.8..-0.2).contains(&p.x) {
                under_opaque.push(lit);
            } else if (0.2..0.8).contains(&p.x) {
                under_cut.push(lit);
            }
        }
    }
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
    println!(
        "floor under the masked quad: opaque half lit {:.3} ({} px), cut half lit {:.3} ({} px)",
        mean(&under_opaque),
        under_opaque.len(),
        mean(&under_cut),
        under_cut.len()
    );
    assert!(under_opaque.len() > 50 && under_cut.len() > 50, "the camera sees the floor under the quad");
    assert!(mean(&under_opaque) < 0.05, "the opaque half casts a shadow");
    assert!(mean(&under_cut) > 0.95, "the cut-away half casts none: the shadow map is alpha-tested");
}

#[test]
fn one_image_file_is_decoded_and_uploaded_once() {
    // Three glTF images naming one PNG file, used as base colour, occlusion and emissive.
    let dir = lookdev_tests::temp_dir("gltf-textures-shared-image");
    let material = r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "occlusionTexture": {"index": 1}, "emissiveTexture": {"index": 2}, "emissiveFactor": [1, 1, 1]}"#;
    let path = GltfQuad::new(material).image("a.png", uniform(4, 4, [90, 120, 200, 255])).write(&dir);
    let json = std::fs::read_to_string(&path)
        .unwrap()
        .replace(r#""textures": [{"source": 0}]"#, r#""textures": [{"source": 0}, {"source": 1}, {"source": 2}]"#);
    let json = json.replace(
        r#""images": [{"uri": "a.png"}]"#,
        r#""images": [{"uri": "a.png"}, {"uri": "./a.png"}, {"uri": "a.png"}]"#,
    );
    std::fs::write(&path, json).unwrap();
    let mut scene = gltf_import::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.textures.len(), 1, "one file, one texture");
    let m = &scene.materials[0];
    let slots = [m.base_color_texture, m.occlusion_texture, m.emissive_texture];
    assert!(slots.iter().all(|s| s.map(|s| s.texture) == Some(0)), "{slots:?}");
    // The same file loaded again into the scene (a multi-part scene) shares it too.
    scene.merge(gltf_import::load(&path).unwrap());
    assert_eq!(scene.textures.len(), 1);
    assert_eq!(scene.materials[1].base_color_texture.map(|s| s.texture), Some(0));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A texture repeated 4096 times across the quad, so that a pixel's footprint covers dozens
/// of copies of it: every pixel reads the texture's last mip level (its mean, averaged in
/// linear light), face-on and at a grazing angle. Such footprints are where scene_data.wgsl's
/// `bounded_uv` shortens them to the samplers' anisotropy times the texture: lavapipe's
/// anisotropic filter visits every texel of a footprint, which cost an imported VirtualCity
/// camera 500 ms of G-buffer at 32x18 and 14 s at 48x27 (a benchmark's figures, README's
/// "Tiny frames"). This checks that the shortened footprint samples what the long one does.
#[test]
fn a_texture_repeated_thousands_of_times_in_a_pixel_reads_its_last_mip_level() {
    let (a, b) = ([230u8, 40, 20, 255], [20, 60, 200, 255]);
    let checker = image::RgbaImage::from_fn(64, 64, |x, y| image::Rgba(if (x / 8 + y / 8) % 2 == 0 { a } else { b }));
    let chain = lookdev_renderer::gpu_textures::mip_chain(checker.as_raw(), 64, 64, true);
    let last = &chain[chain.len() - 4..];
    let mean = Vec3::new(srgb_to_linear(last[0]), srgb_to_linear(last[1]), srgb_to_linear(last[2]));
    let material = r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}"#;
    let mut quad = GltfQuad::new(material).image("checker.png", checker);
    let n = 4096.0;
    quad.uvs = Some([[0.0, n], [n, n], [n, 0.0], [0.0, 0.0]]);
    let look = LookSettings::default();
    let grazing = Camera { eye: Vec3::new(0.0, -2.6, 1.2), ..camera(3.0) };
    for (name, camera, half) in [("face-on", camera(3.0), 16), ("grazing", grazing, 8)] {
        let data = render_with(&format!("repeated-{name}"), &quad, DebugView::Albedo, &look, &camera);
        let mut worst = 0.0f32;
        for y in 64 - half..64 + half {
            for x in 64 - half..64 + half {
                worst = worst.max((texel(&data, x, y).truncate() - mean).abs().max_element());
            }
        }
        println!("{name}: albedo within {worst:.5} of the last mip level {mean:?}");
        assert!(worst < 1.0 / 255.0, "{name}: {worst} from the last mip level {mean:?}");
    }
}
