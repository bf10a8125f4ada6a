//! Image-based lighting (issue 31) on lavapipe, measured in the scene-linear HDR (the
//! `final` view's raw values: before exposure and tone mapping), with no tolerance widened
//! for the GPU:
//! - The white furnace: under a uniform environment of radiance 1 a white Lambertian sphere
//!   reflects 1 (within 1 %), a rough and a smooth white metal 1 (within 3 %; the split sum
//!   with multiple-scattering compensation). The background is the environment, 1.
//! - Rotation: turning the HDRI by 90° turns a bright patch's reflection in a mirror
//!   sphere by 90° about the vertical (within 1°), its elevation unchanged.
//! - The prefilter against the CPU: every specular level at 36 texels against a quadrature
//!   of the GGX lobe over the panorama (`reference::environment::prefiltered_radiance`):
//!   mean error within 1.5 %, worst within 4 %; the irradiance SH9 against the CPU
//!   projection (`environment::sh`) within 1 %.
//! - Reuse: an intensity edit re-runs the lighting only and prefilters nothing, with a
//!   whole frame's pixels; the default look allocates no maps.
//! - The forward path lights as the deferred one does (within 2/255).
//! - Goldens of two glTF models the test writes (no sample models ship with lookdev)
//!   under a studio HDRI file and the procedural sky.

use std::sync::Arc;

use glam::{Mat4, Vec3};
use lookdev_renderer::environment::{Panorama, cube_direction, sh, studio_panorama};
use lookdev_renderer::reference::environment::prefiltered_radiance;
use lookdev_renderer::scene::{Camera, Material, Scene, shapes};
use lookdev_renderer::settings::{EnvironmentSource, Stage};
use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer, ViewData};
use lookdev_tests::{gpu, object_at, renderer};

const W: u32 = 256;
const H: u32 = 128;

/// Three unit spheres in a row at x = -2.2, 0, 2.2 with `materials`, nothing else.
fn spheres(materials: [Material; 3]) -> Scene {
    let sphere = shapes::uv_sphere(1.0, 64, 32);
    Scene {
        name: "spheres".into(),
        meshes: vec![sphere],
        objects: (0..3)
            .map(|i| object_at(0, i, Mat4::from_translation(Vec3::new(-2.2 + 2.2 * i as f32, 0.0, 0.0))))
            .collect(),
        materials: materials.to_vec(),
        ..Default::default()
    }
}

fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, 7.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.1,
        far_m: 50.0,
    }
}

/// A look lit by nothing but the HDRI environment: no sun, SSAO, DoF or shadows.
fn environment_look() -> LookSettings {
    let mut look = LookSettings::default();
    look.environment.source = EnvironmentSource::Hdri;
    look.lighting.sun_intensity = 0.0;
    look.lighting.default_sun_illuminance = 0.0;
    look.lighting.shadows_enabled = false;
    look.ssao.enabled = false;
    look.dof.enabled = false;
    look
}

fn material(albedo: f32, specular: f32, gloss: f32) -> Material {
    Material { base_color: [albedo, albedo, albedo, 1.0], specular_color: [specular; 3], gloss, ..Default::default() }
}

/// The HDR radiance of the pixels whose centre sees sphere `i` within 80 % of its radius:
/// (mean, most different from 1) over them, all three channels.
fn sphere_radiance(data: &ViewData, camera: &Camera, i: usize) -> (f32, f32) {
    let centre = Vec3::new(-2.2 + 2.2 * i as f32, 0.0, 0.0);
    let clip = camera.clip_from_view(W as f32 / H as f32) * camera.view_from_world();
    let project = |p: Vec3| {
        let c = clip * p.extend(1.0);
        ((c.x / c.w * 0.5 + 0.5) * W as f32, (0.5 - c.y / c.w * 0.5) * H as f32)
    };
    let (cx, cy) = project(centre);
    let (ex, _) = project(centre + Vec3::X * 0.8);
    let radius_px = ex - cx;
    let (mut sum, mut count, mut worst) = (0.0f64, 0usize, 1.0f32);
    for y in 0..H {
        for x in 0..W {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            if dx * dx + dy * dy > radius_px * radius_px {
                continue;
            }
            for c in &data.at(x, y)[..3] {
                sum += *c as f64;
                count += 1;
                if (c - 1.0).abs() > (worst - 1.0).abs() {
                    worst = *c;
                }
            }
        }
    }
    assert!(count > 300, "sphere {i}: {count} samples");
    ((sum / count as f64) as f32, worst)
}

#[test]
fn the_white_furnace_reflects_what_it_receives() {
    let gpu = gpu();
    let scene = spheres([material(1.0, 0.0, 0.0), material(0.0, 1.0, 0.0), material(0.0, 1.0, 0.95)]);
    let mut r = renderer(&gpu, &scene, W, H);
    r.set_environment_image(Some(Arc::new(Panorama::uniform(64, 32, [1.0; 3]))));
    let camera = camera();
    // The Lambertian sphere with the ambient specular off (the talk's diffuse-only ambient);
    // the metals with it on.
    let mut look = environment_look();
    look.lighting.ambient_specular = 0.0;
    let diffuse = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Final }).unwrap();
    look.lighting.ambient_specular = 1.0;
    let metals = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Final }).unwrap();
    let (lambert, lambert_worst) = sphere_radiance(&diffuse, &camera, 0);
    let (rough, rough_worst) = sphere_radiance(&metals, &camera, 1);
    let (smooth, smooth_worst) = sphere_radiance(&metals, &camera, 2);
    println!(
        "white furnace: Lambertian {lambert:.4} (worst {lambert_worst:.4}), rough metal {rough:.4} (worst {rough_worst:.4}), smooth metal {smooth:.4} (worst {smooth_worst:.4})"
    );
    assert!((lambert_worst - 1.0).abs() <= 0.01, "Lambertian: {lambert_worst}");
    assert!((rough_worst - 1.0).abs() <= 0.03, "rough metal: {rough_worst}");
    assert!((smooth_worst - 1.0).abs() <= 0.03, "smooth metal: {smooth_worst}");
    // The background is the environment itself, sharp.
    let sky = metals.at(2, 2);
    assert!((sky[0] - 1.0).abs() < 1e-3, "background {sky:?}");
    assert!(lookdev_renderer::gpu::take_uncaptured_errors().is_empty());
}

/// The world direction each pixel of `normals` (the `normals` view's data) reflects the
/// camera's ray into, None where no geometry is.
fn reflection_directions(normals: &ViewData, camera: &Camera) -> Vec<Option<Vec3>> {
    let world_from_view = camera.view_from_world().inverse();
    let tan = (camera.fov_y_rad * 0.5).tan();
    let aspect = W as f32 / H as f32;
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| {
            let n = Vec3::from_slice(&normals.at(x, y)[..3]);
            if n.length() < 0.5 {
                return None;
            }
            let ndc = ((x as f32 + 0.5) / W as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / H as f32 * 2.0);
            let ray = Vec3::new(ndc.0 * tan * aspect, ndc.1 * tan, -1.0).normalize();
            let r = ray - 2.0 * ray.dot(n) * n;
            Some(world_from_view.transform_vector3(r).normalize())
        })
        .collect()
}

/// A dim panorama with one bright patch (radiance 40 within 12° of `towards`).
fn patch_panorama(towards: Vec3) -> Panorama {
    let towards = towards.normalize();
    Panorama::from_fn(256, 128, |d| if d.dot(towards) > 12f32.to_radians().cos() { [40.0; 3] } else { [0.05; 3] })
}

/// The radiance-weighted mean direction of the middle sphere's bright reflections.
fn patch_reflection(r: &mut Renderer, look: &LookSettings, camera: &Camera) -> Vec3 {
    let normals = r.render_view_data(&FrameInput { camera, look, view: DebugView::Normals }).unwrap();
    let hdr = r.render_view_data(&FrameInput { camera, look, view: DebugView::Final }).unwrap();
    let directions = reflection_directions(&normals, camera);
    let mut sum = Vec3::ZERO;
    for (i, d) in directions.iter().enumerate() {
        let (x, y) = (i as u32 % W, i as u32 / W);
        let radiance = hdr.at(x, y)[0];
        if let (Some(d), true) = (d, radiance > 4.0 && (x as f32 - W as f32 / 2.0).abs() < H as f32 * 0.3) {
            sum += *d * radiance;
        }
    }
    assert!(sum.length() > 0.0, "the patch is reflected");
    sum.normalize()
}

fn azimuth_deg(d: Vec3) -> f32 {
    d.x.atan2(d.z).to_degrees()
}

#[test]
fn rotating_the_hdri_by_90_degrees_turns_a_patchs_reflection_by_90_degrees() {
    let gpu = gpu();
    let mirror = material(0.0, 1.0, 1.0);
    let mut r = renderer(&gpu, &spheres([mirror.clone(), mirror.clone(), mirror]), W, H);
    // The patch front-left of the sphere (towards the camera, which looks along -Z).
    let towards = Vec3::new(-1.0, 0.3, 1.0).normalize();
    r.set_environment_image(Some(Arc::new(patch_panorama(towards))));
    let camera = camera();
    let mut look = environment_look();
    let before = patch_reflection(&mut r, &look, &camera);
    look.environment.rotation_deg = 90.0;
    let after = patch_reflection(&mut r, &look, &camera);
    let (a0, a1) = (azimuth_deg(before), azimuth_deg(after));
    println!(
        "rotation: the patch's reflection at azimuth {a0:.2}° (file {:.2}°), after +90° at {a1:.2}°: turned {:.2}°; elevation {:.2}° -> {:.2}°",
        azimuth_deg(towards),
        a1 - a0,
        before.y.asin().to_degrees(),
        after.y.asin().to_degrees()
    );
    assert!((a0 - azimuth_deg(towards)).abs() < 2.0, "before: {a0}");
    assert!((a1 - a0 - 90.0).abs() < 1.0, "turned by {}", a1 - a0);
    assert!((before.y - after.y).abs() < 0.02, "the elevation stays: {before} {after}");
    assert_eq!(r.environment_prefilters(), 1, "a rotation is applied as the maps are read");
}

#[test]
fn the_prefiltered_maps_match_the_cpu_reference() {
    let gpu = gpu();
    let scene = spheres([material(0.8, 0.04, 0.5), material(0.8, 0.04, 0.5), material(0.8, 0.04, 0.5)]);
    let mut r = renderer(&gpu, &scene, 64, 64);
    let panorama = Arc::new(studio_panorama(256, 128));
    r.set_environment_image(Some(panorama.clone()));
    let camera = camera();
    r.render(&FrameInput { camera: &camera, look: &environment_look(), view: DebugView::Final });
    let levels = lookdev_renderer::passes::environment::SPECULAR_LEVELS;
    let mut report = Vec::new();
    for level in 0..levels {
        let cube = r.read_environment_specular(level).unwrap().expect("prefiltered");
        let roughness = level as f32 / (levels - 1) as f32;
        let (mut sum, mut worst, mut n) = (0.0f32, 0.0f32, 0);
        for k in 0..36u32 {
            let face = k % 6;
            let (x, y) = ((k * 7 + 3) % cube.size, (k * 13 + 1) % cube.size);
            let d = cube_direction(face, (x as f32 + 0.5) / cube.size as f32, (y as f32 + 0.5) / cube.size as f32);
            let cpu = prefiltered_radiance(&panorama, d, roughness);
            let gpu_value = cube.at(face, x, y);
            for c in 0..3 {
                let error = (gpu_value[c] - cpu[c]).abs() / cpu[c];
                sum += error;
                worst = worst.max(error);
                n += 1;
            }
        }
        report.push(format!(
            "level {level} (roughness {roughness:.1}): mean {:.2} %, max {:.2} %",
            100.0 * sum / n as f32,
            100.0 * worst
        ));
        assert!(sum / n as f32 <= 0.015 && worst <= 0.04, "level {level}: mean {} max {worst}", sum / n as f32);
    }
    // The irradiance SH9 against the CPU projection of the panorama.
    let gpu_sh = r.read_environment_sh().unwrap();
    let cpu_sh = sh::irradiance_of(&panorama, 0.0);
    let mut worst_sh = 0.0f32;
    for k in 0..26 {
        let dir = lookdev_renderer::environment::texel_direction(13, 2, k % 13, k / 13);
        let (g, c) = (sh::eval(&gpu_sh, dir), sh::eval(&cpu_sh, dir));
        worst_sh = worst_sh.max(((g - c) / c).abs().max_element());
    }
    println!("prefilter vs CPU: {}; irradiance SH9: max {:.2} %", report.join("; "), 100.0 * worst_sh);
    assert!(worst_sh <= 0.01, "SH9: {worst_sh}");
}

#[test]
fn an_intensity_edit_relights_without_prefiltering_and_the_default_look_allocates_nothing() {
    let gpu = gpu();
    let scene = spheres([material(0.8, 0.04, 0.5), material(0.2, 0.9, 0.8), material(0.5, 0.04, 0.2)]);
    let mut r = renderer(&gpu, &scene, 64, 64);
    let camera = camera();
    let flat = LookSettings::default();
    r.render(&FrameInput { camera: &camera, look: &flat, view: DebugView::Final });
    assert!(r.target_memory().iter().all(|(name, _)| *name != "environment maps"), "no maps for the flat ambient");
    let mut sky = flat.clone();
    sky.environment.source = EnvironmentSource::Sky;
    assert_eq!(Renderer::resume_stage(&flat, &sky), Some(Stage::Lighting));
    r.render(&FrameInput { camera: &camera, look: &sky, view: DebugView::Final });
    assert_eq!(r.environment_prefilters(), 1);
    let mut brighter = sky.clone();
    brighter.environment.intensity_ev = 1.0;
    r.render(&FrameInput { camera: &camera, look: &brighter, view: DebugView::Final });
    assert_eq!(r.last_resumed(), Some(Stage::Lighting), "an intensity edit re-runs the lighting on");
    assert_eq!(r.environment_prefilters(), 1, "and prefilters nothing");
    // The same pixels as a whole frame.
    let resumed = lookdev_renderer::gpu::read_texture(r.device(), r.queue(), r.output_texture()).unwrap();
    let mut whole = renderer(&gpu, &scene, 64, 64);
    let expected =
        whole.render_rgba8(&FrameInput { camera: &camera, look: &brighter, view: DebugView::Final }).unwrap();
    assert_eq!(lookdev_tests::differing_bytes(&resumed, &expected), 0);
    assert!(r.target_memory().iter().any(|(name, bytes)| *name == "environment maps" && *bytes > 0));
}

/// A glTF material with a base colour, metallic and roughness.
fn pbr(name: &str, color: [f32; 3], metallic: f32, roughness: f32) -> String {
    let [r, g, b] = color;
    format!(
        r#"{{"name": "{name}", "pbrMetallicRoughness": {{"baseColorFactor": [{r}, {g}, {b}, 1], "metallicFactor": {metallic}, "roughnessFactor": {roughness}}}}}"#
    )
}

/// Model 1: six spheres, dielectric in front and metal behind, rough to smooth left to
/// right, on a grey floor.
fn spheres_model(dir: &std::path::Path) -> std::path::PathBuf {
    let mut parts = vec![(shapes::plane(8.0, 6.0, 1), 0, [0.0, 0.0, 0.0])];
    let mut materials = vec![pbr("floor", [0.45, 0.45, 0.45], 0.0, 0.8)];
    for (row, metallic) in [(0, 0.0), (1, 1.0)] {
        for (col, roughness) in [0.9, 0.5, 0.15].into_iter().enumerate() {
            let color = if metallic > 0.5 { [0.95, 0.75, 0.45] } else { [0.8, 0.2, 0.15] };
            materials.push(pbr(&format!("m{row}{col}"), color, metallic, roughness));
            let at = [-2.2 + 2.2 * col as f32, 0.8, 1.0 - 2.0 * row as f32];
            parts.push((shapes::uv_sphere(0.8, 48, 24), materials.len() - 1, at));
        }
    }
    lookdev_tests::gltf_quad::GltfScene { parts, materials, images: Vec::new(), samplers: Vec::new() }
        .write(dir, "ibl-spheres")
}

/// Model 2: a gold torus, a red rounded box and a polished steel cylinder on a floor.
fn shapes_model(dir: &std::path::Path) -> std::path::PathBuf {
    let parts = vec![
        (shapes::plane(8.0, 8.0, 1), 0, [0.0, 0.0, 0.0]),
        (shapes::torus(0.7, 0.25, 48, 24), 1, [-1.8, 0.25, 0.0]),
        (shapes::rounded_box(Vec3::new(1.2, 1.2, 1.2), 0.15, 4), 2, [0.0, 0.6, -0.5]),
        (shapes::cylinder(0.5, 1.6, 48), 3, [1.8, 0.0, 0.3]),
    ];
    let materials = vec![
        pbr("floor", [0.5, 0.5, 0.5], 0.0, 0.7),
        pbr("gold", [1.0, 0.77, 0.34], 1.0, 0.3),
        pbr("red", [0.7, 0.08, 0.06], 0.0, 0.45),
        pbr("steel", [0.8, 0.8, 0.82], 1.0, 0.08),
    ];
    lookdev_tests::gltf_quad::GltfScene { parts, materials, images: Vec::new(), samplers: Vec::new() }
        .write(dir, "ibl-shapes")
}

/// Goldens of two glTF models this test writes (no sample models ship with lookdev): lit
/// by a studio HDRI read from a `.hdr` file (turned 30°) and by the procedural sky (blurred
/// background), 256x256 on lavapipe, the default look otherwise (the default sun, SSAO).
/// Tolerance as in golden.rs: every channel within 6/255, at most 0.5 % of pixels may
/// fail. `LOOKDEV_BLESS=1 cargo test -p lookdev-tests --test environment` re-blesses.
#[test]
fn two_generated_gltf_models_under_an_hdri_and_the_sky_match_their_goldens() {
    let dir = lookdev_tests::temp_dir("environment-goldens");
    let hdr = dir.join("studio.hdr");
    std::fs::write(&hdr, lookdev_renderer::environment::hdri::encode_hdr(&studio_panorama(512, 256))).unwrap();
    let gpu = gpu();
    let camera = Camera {
        eye: Vec3::new(0.0, 3.0, 7.5),
        target: Vec3::new(0.0, 0.6, 0.0),
        up: Vec3::Y,
        fov_y_rad: 45f32.to_radians(),
        near_m: 0.1,
        far_m: 60.0,
    };
    let mut hdri = LookSettings::default();
    hdri.environment.source = EnvironmentSource::Hdri;
    hdri.environment.file = "studio.hdr".into();
    hdri.environment.rotation_deg = 30.0;
    let mut sky = LookSettings::default();
    sky.environment.source = EnvironmentSource::Sky;
    sky.environment.background = lookdev_renderer::settings::EnvironmentBackground::Blurred;
    sky.environment.background_blur = 0.3;
    let look_file = dir.join("studio.look.ron");
    for (model, name) in [(spheres_model(&dir), "ibl-spheres"), (shapes_model(&dir), "ibl-shapes")] {
        let scene = lookdev_renderer::scene::gltf_import::load(&model).unwrap_or_else(|e| panic!("{e}"));
        let mut r = renderer(&gpu, &scene, 256, 256);
        let loaded = lookdev_renderer::environment::load_for_look(&hdri.environment, Some(&look_file)).unwrap();
        r.set_environment_image(loaded.map(|l| Arc::new(l.panorama)));
        for (look, lit) in [(&hdri, "hdri"), (&sky, "sky")] {
            let rgba = r.render_rgba8(&FrameInput { camera: &camera, look, view: DebugView::Final }).unwrap();
            lookdev_tests::check_golden(&format!("{name}-{lit}-final"), 256, 256, &rgba, 6, 0.005);
        }
    }
    assert!(lookdev_renderer::gpu::take_uncaptured_errors().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The forward path lights with the environment as the deferred one does: the same
/// picture within what the G-buffer's 8-bit material quantises (as tests/forward.rs).
#[test]
fn the_forward_path_lights_with_the_environment_as_the_deferred_path_does() {
    let gpu = gpu();
    let scene = spheres([material(0.8, 0.04, 0.4), material(0.1, 0.9, 0.85), material(0.5, 0.2, 0.1)]);
    let camera = camera();
    let mut look = LookSettings::default();
    look.environment.source = EnvironmentSource::Sky;
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let mut deferred = renderer(&gpu, &scene, W, H);
    let a = deferred.render_rgba8(&input).unwrap();
    let mut forward = renderer(&gpu, &scene, W, H);
    forward.set_path(lookdev_renderer::RenderPath::Forward);
    let b = forward.render_rgba8(&input).unwrap();
    let worst = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
    let over = a.chunks(4).zip(b.chunks(4)).filter(|(x, y)| x.iter().zip(*y).any(|(p, q)| p.abs_diff(*q) > 2)).count();
    println!("forward vs deferred under the sky: largest difference {worst}/255, {over} pixels over 2/255");
    assert!(worst <= 2, "{over} pixels differ by more than 2/255 (largest {worst})");
}
