//! The deferred core, checked with numbers read back from GPU targets: position rebuilt from
//! depth, additive light volumes, the light-overlap count (camera outside and inside volumes),
//! and the tone curves against the CPU reference.

use glam::{Mat4, Vec3, vec3};
use lookdev_renderer::reference::tonemap::{srgb_encode, tonemap_pixel};
use lookdev_renderer::scene::{Camera, LocalLight, LocalLightKind, Scene};
use lookdev_renderer::settings::{LookSettings, ToneOperator};
use lookdev_renderer::{DebugView, FrameInput, Renderer, ViewData};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 192;

fn camera(eye: Vec3, target: Vec3) -> Camera {
    Camera { eye, target, up: Vec3::Y, fov_y_rad: 50f32.to_radians(), near_m: 0.05, far_m: 200.0 }
}

fn data(scene: &Scene, camera: &Camera, look: &LookSettings, view: DebugView) -> ViewData {
    let gpu = gpu();
    let mut r = renderer(&gpu, scene, W, H);
    r.render_view_data(&FrameInput { camera, look, view }).expect("render")
}

fn point_light(position: Vec3, range_m: f32, intensity_cd: f32) -> LocalLight {
    LocalLight {
        name: String::new(),
        kind: LocalLightKind::Point,
        position,
        direction: Vec3::NEG_Y,
        color: Vec3::ONE,
        intensity_cd,
        range_m,
        casts_shadows: false,
    }
}

fn no_ambient() -> LookSettings {
    let mut look = LookSettings::default();
    look.lighting.ambient_intensity = 0.0;
    look
}

#[test]
fn position_rebuilt_from_depth_lies_on_the_known_plane() {
    // A 40 m floor at y = 0 seen from several angles, plus a tilted plane through a known point.
    let mut scene = floor_scene(40.0);
    let tilt = Mat4::from_translation(vec3(0.0, 1.0, -3.0)) * Mat4::from_rotation_x(0.6);
    scene.meshes.push(quad_mesh(3.0));
    scene.objects.push(object_at(1, 0, tilt));
    let tilted_normal = tilt.transform_vector3(Vec3::Y).normalize();
    let tilted_point = tilt.transform_point3(Vec3::ZERO);
    let mut worst: f32 = 0.0;
    for eye in [vec3(3.0, 4.0, 6.0), vec3(-8.0, 1.5, 2.0), vec3(0.5, 12.0, 0.5)] {
        let cam = camera(eye, vec3(0.0, 0.0, -1.0));
        let positions = data(&scene, &cam, &LookSettings::default(), DebugView::Position);
        let depth = data(&scene, &cam, &LookSettings::default(), DebugView::Depth);
        let mut covered = 0;
        for y in 0..H {
            for x in 0..W {
                let p = positions.at(x, y);
                if p[3] == 0.0 {
                    continue;
                }
                covered += 1;
                let p = Vec3::new(p[0], p[1], p[2]);
                let d = depth.at(x, y)[0];
                let on_floor = p.y.abs();
                let on_tilted = (p - tilted_point).dot(tilted_normal).abs();
                // Distance to the nearer of the two planes, relative to depth.
                let error = on_floor.min(on_tilted);
                assert!(error < 2e-4 * d.max(1.0), "pixel {x},{y}: {p} is {error} m off both planes at depth {d}");
                worst = worst.max(error / d.max(1.0));
            }
        }
        assert!(covered > (W * H / 3) as usize, "the floor covers only {covered} pixels");
    }
    println!("worst position error relative to depth: {worst:e}");
}

#[test]
fn position_error_view_agrees_with_the_z_buffer() {
    let scene = floor_scene(40.0);
    let cam = camera(vec3(3.0, 4.0, 6.0), Vec3::ZERO);
    let errors = data(&scene, &cam, &LookSettings::default(), DebugView::PositionError);
    let worst = errors.rgba.chunks(4).map(|p| p[1]).fold(0.0f32, f32::max);
    // Relative error of the fast path vs the full inverse projection of the 32-bit z-buffer.
    assert!(worst < 1e-3, "relative position error {worst}");
}

#[test]
fn two_overlapping_lights_add_up() {
    let mut scene = floor_scene(20.0);
    let a = point_light(vec3(-0.7, 1.0, 0.0), 4.0, 3.0);
    let b = point_light(vec3(0.8, 1.2, 0.3), 4.0, 2.0);
    let cam = camera(vec3(0.0, 5.0, 5.0), Vec3::ZERO);
    let look = no_ambient();
    let mut render = |lights: Vec<LocalLight>| {
        scene.lights = lights;
        data(&scene, &cam, &look, DebugView::Final)
    };
    let only_a = render(vec![a.clone()]);
    let only_b = render(vec![b.clone()]);
    let both = render(vec![a, b]);
    let mut overlap_pixels = 0;
    for i in (0..both.rgba.len()).step_by(4) {
        for c in 0..3 {
            let sum = only_a.rgba[i + c] + only_b.rgba[i + c];
            let got = both.rgba[i + c];
            // FP16 accumulation: relative 2^-10 per add.
            assert!((got - sum).abs() <= 2e-3 * sum + 1e-5, "texel {}: both = {got}, a + b = {sum}", i / 4);
        }
        if only_a.rgba[i] > 1e-3 && only_b.rgba[i] > 1e-3 {
            overlap_pixels += 1;
        }
    }
    assert!(overlap_pixels > 1000, "the lights overlap on only {overlap_pixels} pixels");
}

/// The exact number of light volumes containing `p`.
fn analytic_count(lights: &[LocalLight], p: Vec3, margin: f32) -> Option<u32> {
    let mut count = 0;
    for light in lights {
        let to_p = p - light.position;
        let d = to_p.length();
        if (d - light.range_m).abs() < margin {
            return None; // too close to the boundary to call
        }
        let mut inside = d < light.range_m;
        if let LocalLightKind::Spot { outer_cone_rad, .. } = light.kind {
            let angle = to_p.normalize().dot(light.direction).clamp(-1.0, 1.0).acos();
            if (angle - outer_cone_rad).abs() < 0.01 {
                return None;
            }
            inside &= angle < outer_cone_rad;
        }
        count += inside as u32;
    }
    Some(count)
}

fn check_heatmap(scene: &Scene, cam: &Camera) -> (usize, u32) {
    let look = LookSettings::default();
    let counts = data(scene, cam, &look, DebugView::Heatmap);
    let positions = data(scene, cam, &look, DebugView::Position);
    let (mut checked, mut max_count) = (0, 0);
    for y in 0..H {
        for x in 0..W {
            let p = positions.at(x, y);
            if p[3] == 0.0 {
                continue;
            }
            let Some(expected) = analytic_count(&scene.lights, Vec3::new(p[0], p[1], p[2]), 0.02) else { continue };
            let got = counts.at(x, y)[0];
            assert_eq!(got, expected as f32, "pixel {x},{y} at {:?}: heatmap {got}, analytic {expected}", p);
            checked += 1;
            max_count = max_count.max(expected);
        }
    }
    (checked, max_count)
}

fn overlap_scene() -> Scene {
    let mut scene = floor_scene(30.0);
    let mut rng = 12345u32;
    let mut next = || {
        rng = rng.wrapping_mul(1664525).wrapping_add(1013904223);
        (rng >> 8) as f32 / (1 << 24) as f32
    };
    for _ in 0..14 {
        let p = vec3(next() * 8.0 - 4.0, next() * 1.5 + 0.2, next() * 8.0 - 4.0);
        scene.lights.push(point_light(p, 1.5 + next() * 3.0, 2.0));
    }
    scene.lights.push(LocalLight {
        name: "spot".into(),
        kind: LocalLightKind::Spot { inner_cone_rad: 0.3, outer_cone_rad: 0.5 },
        position: vec3(1.0, 4.0, 0.0),
        direction: vec3(0.2, -1.0, 0.1).normalize(),
        color: Vec3::ONE,
        intensity_cd: 10.0,
        range_m: 7.0,
        casts_shadows: false,
    });
    scene
}

#[test]
fn heatmap_counts_equal_the_analytic_overlap() {
    let scene = overlap_scene();
    let (checked, max_count) = check_heatmap(&scene, &camera(vec3(0.0, 9.0, 9.0), Vec3::ZERO));
    assert!(checked > 20000, "only {checked} pixels checked");
    assert!(max_count >= 4, "the test scene should overlap at least 4 lights somewhere (max {max_count})");
}

/// The editor's selected light: the heatmap's second channel is exactly that light's reach
/// (point light, unshadowed spot, shadowed spot), the overlap count is unchanged, and the
/// heatmap picture dims only the pixels it does not reach.
#[test]
fn heatmap_marks_exactly_the_focused_lights_reach() {
    let gpu = gpu();
    let cam = camera(vec3(0.0, 9.0, 9.0), Vec3::ZERO);
    let look = LookSettings::default();
    for (focus, shadowed) in [(3, false), (14, false), (14, true)] {
        let mut scene = overlap_scene();
        scene.lights[14].casts_shadows = shadowed;
        let mut r = renderer(&gpu, &scene, W, H);
        let input = |view| FrameInput { camera: &cam, look: &look, view };
        let positions = r.render_view_data(&input(DebugView::Position)).unwrap();
        let unfocused = r.render_view_data(&input(DebugView::Heatmap)).unwrap();
        let plain_picture = r.render_rgba8(&input(DebugView::Heatmap)).unwrap();
        r.set_light_focus(Some(focus));
        let focused = r.render_view_data(&input(DebugView::Heatmap)).unwrap();
        let picture = r.render_rgba8(&input(DebugView::Heatmap)).unwrap();
        let (mut reached, mut checked, mut dimmed) = (0, 0, 0);
        for y in 0..H {
            for x in 0..W {
                let p = positions.at(x, y);
                let [count, reach, ..] = focused.at(x, y);
                assert_eq!(count, unfocused.at(x, y)[0], "pixel {x},{y}: the overlap count changed with the focus");
                if p[3] == 0.0 || y > H - 30 {
                    continue; // sky, and the legend along the bottom
                }
                let light = &scene.lights[focus..focus + 1];
                let Some(expected) = analytic_count(light, Vec3::new(p[0], p[1], p[2]), 0.02) else { continue };
                assert_eq!(reach, expected as f32, "light {focus} (shadowed: {shadowed}), pixel {x},{y}");
                checked += 1;
                reached += expected as usize;
                let i = ((y * W + x) * 4) as usize;
                let (shown, plain) = (&picture[i..i + 3], &plain_picture[i..i + 3]);
                let brightest = |rgb: &[u8]| *rgb.iter().max().unwrap() as u32;
                if expected == 1 {
                    assert_eq!(shown, plain, "pixel {x},{y}: its reach is shown as it was");
                } else if brightest(plain) > 60 {
                    assert!(
                        brightest(shown) * 2 < brightest(plain),
                        "pixel {x},{y}: {shown:?} is not dimmed from {plain:?}"
                    );
                    dimmed += 1;
                }
            }
        }
        assert!(checked > 20000, "only {checked} pixels checked");
        assert!(reached > 300, "light {focus} reaches only {reached} pixels in view");
        assert!(dimmed > 300, "only {dimmed} lit pixels outside its reach were dimmed");
    }
}

/// Point lights are drawn as a polygon bounding their sphere's projection (lights.wgsl
/// `point_light_vs`): under a wide lens, where perspective stretches the silhouettes most
/// (lights over the floor at the screen's corners and edges), close to the eye, crossing the
/// near plane and far away, every pixel within range must still get exactly its count.
#[test]
fn point_light_polygons_cover_their_spheres_under_a_wide_lens() {
    let mut scene = floor_scene(60.0);
    let eye = vec3(0.0, 2.5, 6.0);
    let mut cam = camera(eye, vec3(0.0, 0.0, 0.0));
    cam.fov_y_rad = 100f32.to_radians();
    let forward = (cam.target - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let (tan_y, aspect) = ((cam.fov_y_rad * 0.5).tan(), W as f32 / H as f32);
    let mut edge_lights = 0;
    for (x, y) in [(-0.95, -0.95), (0.95, -0.95), (-0.95, 0.2), (0.95, 0.2), (0.0, -0.97), (-0.6, 0.6), (0.6, 0.6)] {
        let ray = forward + right * (x * tan_y * aspect) + up * (y * tan_y);
        if ray.y >= -0.05 {
            continue;
        }
        let floor = eye + ray * (-eye.y / ray.y);
        if floor.x.abs() > 28.0 || floor.z.abs() > 28.0 {
            continue;
        }
        scene.lights.push(point_light(floor + vec3(0.0, 0.05, 0.0), 1.2, 2.0));
        edge_lights += 1;
    }
    assert!(edge_lights >= 5, "only {edge_lights} lights placed over the floor at the screen's edges");
    // Close to the eye (its sphere's polygon spans a good part of the screen), crossing the
    // near plane, and far away.
    scene.lights.push(point_light(vec3(0.3, 0.8, 4.2), 1.1, 2.0));
    scene.lights.push(point_light(eye + forward * 0.6 + vec3(0.0, -1.9, 0.0), 2.2, 2.0));
    scene.lights.push(point_light(vec3(-6.0, 1.0, -25.0), 4.0, 8.0));
    let (checked, max_count) = check_heatmap(&scene, &cam);
    assert!(checked > 20000, "only {checked} pixels checked");
    assert!(max_count >= 1);
    // Each light reaches pixels in view (the test checks the polygons, not empty space).
    let look = LookSettings::default();
    let positions = data(&scene, &cam, &look, DebugView::Position);
    for light in &scene.lights {
        let reached = (0..H)
            .flat_map(|y| (0..W).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let p = positions.at(x, y);
                p[3] != 0.0 && Vec3::new(p[0], p[1], p[2]).distance(light.position) < light.range_m
            })
            .count();
        assert!(reached > 10, "the light at {:?} reaches only {reached} pixels in view", light.position);
    }
}

#[test]
fn heatmap_counts_stay_exact_with_the_camera_inside_volumes() {
    let mut scene = overlap_scene();
    // A big light around the camera, and the camera inside a spot cone.
    let eye = vec3(0.5, 1.2, 2.0);
    scene.lights.push(point_light(eye + vec3(0.3, 0.2, 0.0), 6.0, 2.0));
    scene.lights.push(LocalLight {
        name: "spot around camera".into(),
        kind: LocalLightKind::Spot { inner_cone_rad: 0.5, outer_cone_rad: 0.8 },
        position: eye + vec3(0.0, 1.0, 1.0),
        direction: vec3(0.0, -0.6, -1.0).normalize(),
        color: Vec3::ONE,
        intensity_cd: 5.0,
        range_m: 9.0,
        casts_shadows: false,
    });
    let cam = camera(eye, vec3(0.0, 0.0, -2.0));
    for light in &scene.lights[scene.lights.len() - 2..] {
        assert!(
            analytic_count(std::slice::from_ref(light), eye, 0.0) == Some(1),
            "camera must be inside {}",
            light.name
        );
    }
    let (checked, max_count) = check_heatmap(&scene, &cam);
    assert!(checked > 20000, "only {checked} pixels checked");
    assert!(max_count >= 3);
}

#[test]
fn gpu_tone_curves_match_the_cpu_reference_within_one_step() {
    let gpu = gpu();
    let scene = lookdev_renderer::scene::builtin::story();
    let cam = scene.default_camera();
    let mut r = renderer(&gpu, &scene, 128, 128);
    let mut looks = Vec::new();
    for operator in [ToneOperator::AcesFitted, ToneOperator::Reinhard, ToneOperator::Filmic, ToneOperator::Linear] {
        let mut look = LookSettings::default();
        look.tonemap.operator = operator;
        look.tonemap.exposure_ev = 1.5;
        looks.push(look);
    }
    let mut graded = LookSettings::default();
    graded.tonemap.exposure_ev = 2.0;
    graded.grading.temperature = 30.0;
    graded.grading.tint = -15.0;
    graded.grading.saturation = 1.4;
    graded.grading.contrast = 1.2;
    graded.grading.lift = [0.02, 0.0, -0.02];
    graded.grading.gamma = [1.1, 1.0, 0.9];
    graded.grading.gain = [1.0, 0.95, 1.1];
    looks.push(graded);
    for look in &looks {
        let input = FrameInput { camera: &cam, look, view: DebugView::Final };
        let hdr = r.render_view_data(&input).unwrap();
        let rgba = r.render_rgba8(&input).unwrap();
        let mut worst = 0.0f32;
        let mut brightest = 0.0f32;
        for (i, px) in rgba.chunks(4).enumerate() {
            let h = [hdr.rgba[i * 4], hdr.rgba[i * 4 + 1], hdr.rgba[i * 4 + 2]];
            brightest = brightest.max(h[0].max(h[1]).max(h[2]));
            let expected = tonemap_pixel(h, &look.tonemap, &look.grading);
            for c in 0..3 {
                let e = srgb_encode(expected[c]) * 255.0;
                worst = worst.max((px[c] as f32 - e).abs());
            }
        }
        assert!(worst <= 1.0, "{:?}: GPU differs from the CPU reference by {worst}/255", look.tonemap.operator);
        assert!(brightest * 2f32.powf(look.tonemap.exposure_ev) > 1.0, "the test frame should reach highlights");
    }
}

#[test]
fn opaque_objects_sharing_a_mesh_and_material_are_one_instanced_draw() {
    let gpu = lookdev_tests::gpu();
    let scene = lookdev_renderer::scene::builtin::game();
    let renderer = lookdev_tests::renderer(&gpu, &scene, 64, 64);
    let (calls, instances) = renderer.draw_calls();
    println!("game: {} objects in {calls} draw calls", scene.objects.len());
    assert_eq!(instances as usize, scene.objects.len(), "every object is drawn once");
    assert!(calls * 4 < scene.objects.len(), "{calls} calls for {} objects", scene.objects.len());
}

/// The final image of `camera` with one of the renderer's switches on, then off.
fn frames_on_and_off(
    r: &mut Renderer,
    camera: &Camera,
    look: &LookSettings,
    set: impl Fn(&mut Renderer, bool),
) -> (Vec<u8>, Vec<u8>) {
    let mut frame = |on| {
        set(r, on);
        r.render_rgba8(&FrameInput { camera, look, view: DebugView::Final }).unwrap()
    };
    (frame(true), frame(false))
}

/// Which draws cull their back faces: only opaque, single-sided materials on closed meshes
/// wound outwards under a transform that does not mirror them. Five boxes and a plane: the
/// plain box is culled; a double-sided, an alpha-masked and a mirrored box and the (open)
/// plane are drawn from both sides.
#[test]
fn only_closed_single_sided_opaque_draws_cull_back_faces() {
    use lookdev_renderer::scene::{AlphaMode, Material, Object, shapes};
    let matte = |name: &str| Material { name: name.into(), ..Default::default() };
    let scene = Scene {
        name: "culling".into(),
        meshes: vec![shapes::cuboid(Vec3::ONE), quad_mesh(4.0)],
        materials: vec![
            matte("single-sided"),
            Material { double_sided: true, ..matte("double-sided") },
            Material { alpha_mode: AlphaMode::Mask, ..matte("masked") },
            matte("floor"),
        ],
        objects: vec![
            object_at(0, 0, Mat4::from_translation(vec3(-2.0, 0.5, 0.0))),
            object_at(0, 1, Mat4::from_translation(vec3(0.0, 0.5, 0.0))),
            object_at(0, 2, Mat4::from_translation(vec3(2.0, 0.5, 0.0))),
            Object {
                name: "mirrored".into(),
                ..object_at(
                    0,
                    0,
                    Mat4::from_scale_rotation_translation(
                        vec3(-1.0, 1.0, 1.0),
                        Default::default(),
                        vec3(0.0, 0.5, 2.0),
                    ),
                )
            },
            object_at(1, 3, Mat4::IDENTITY),
        ],
        ..Default::default()
    };
    let gpu = gpu();
    let mut r = renderer(&gpu, &scene, W, H);
    assert_eq!(r.back_face_culled_draws(), (1, 5), "(culled, opaque) draws");
    // From inside the culled box only its back faces face the camera: culled, they leave
    // the view to the floor and the sky; drawn, they fill it.
    let inside = camera(vec3(-2.0, 0.5, 0.0), vec3(0.0, 0.5, 0.0));
    let look = LookSettings::default();
    let (culled, two_sided) = frames_on_and_off(&mut r, &inside, &look, Renderer::set_back_face_culling);
    let differing = culled.chunks_exact(4).zip(two_sided.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(differing * 2 > (W * H) as usize, "from inside the box, culling changed only {differing} pixels");
}

/// Culling the back faces of closed meshes draws the same surfaces from half the
/// triangles: the game, story and arena scenes, deferred and forward, with it on and off
/// (`set_back_face_culling`). Drawn two-sided, a single-sided back face can win a
/// silhouette pixel that the front face's edge leaves out (the rasteriser's tie rule
/// between two triangles of opposite winding along their shared edge), showing its
/// away-facing normal as a dark speck; those pixels are all that may differ: at most
/// 0.05 % of pixels more than 3/255 apart (at 1280x720 the arena had 7 such of 921 600),
/// and 1 % at all. The arena's props (boxes, spheres, cylinders) are all culled; its
/// ground plane is open and is not.
#[test]
fn back_face_culling_draws_the_same_surfaces() {
    use lookdev_renderer::RenderPath;
    use lookdev_renderer::scene::builtin;
    let gpu = lookdev_tests::gpu();
    let look = LookSettings::default();
    let arena = builtin::game_arena(120, 16);
    let cases = [("game", builtin::game()), ("story", builtin::story()), ("arena", arena)];
    for (name, scene) in &cases {
        let cam = scene.camera.unwrap();
        let mut r = lookdev_tests::renderer(&gpu, scene, W, H);
        let (culled, opaque) = r.back_face_culled_draws();
        assert!(culled > 0, "{name}: no draw culls its back faces ({opaque} opaque draws)");
        if *name == "arena" {
            assert_eq!(culled, opaque - 1, "{name}: every prop culled, the ground plane not");
        }
        for path in [RenderPath::Deferred, RenderPath::Forward] {
            r.set_path(path);
            let (culled_frame, two_sided) = frames_on_and_off(&mut r, &cam, &look, Renderer::set_back_face_culling);
            let pixels = culled_frame.chunks_exact(4).zip(two_sided.chunks_exact(4));
            let apart = |a: &[u8], b: &[u8]| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
            let (differing, far) = pixels.fold((0, 0), |(d, f), (a, b)| {
                let m = apart(a, b);
                (d + usize::from(m > 0), f + usize::from(m > 3))
            });
            let n = (W * H) as usize;
            println!(
                "{name}, {path:?}: {culled} of {opaque} opaque draws culled; {differing} pixels differ, {far} by more than 3/255"
            );
            assert!(far * 2000 <= n, "{name}, {path:?}: {far} pixels more than 3/255 apart");
            assert!(differing * 100 <= n, "{name}, {path:?}: {differing} pixels differ");
        }
    }
}

/// Frustum culling leaves out objects without changing a pixel: the game, story and arena
/// scenes from their cameras and from a low camera that sees a corner of the map, deferred
/// and forward, with culling on and off; on the game map's low camera most objects are
/// outside the view. The light volume pass culls its lights the same way (the arena's 16
/// lights over its 100 m ground are mostly off screen from the corner camera).
#[test]
fn frustum_culling_changes_no_pixel() {
    use lookdev_renderer::RenderPath;
    use lookdev_renderer::scene::builtin;
    let gpu = lookdev_tests::gpu();
    let look = LookSettings::default();
    let game = builtin::game();
    // Near the map's edge, looking out over it: most of the map is behind the camera.
    let corner = camera(vec3(-30.0, 4.0, -30.0), vec3(-40.0, 0.0, -40.0));
    let cases = [
        ("game", &game, game.camera.unwrap()),
        ("game, low corner camera", &game, corner),
        ("story", &builtin::story(), builtin::story().camera.unwrap()),
        ("arena", &builtin::game_arena(120, 16), builtin::game_arena(120, 16).camera.unwrap()),
        ("arena, low corner camera", &builtin::game_arena(120, 16), corner),
    ];
    for (name, scene, cam) in cases {
        let mut r = lookdev_tests::renderer(&gpu, scene, W, H);
        let (visible, total) = r.visible_objects(&cam);
        assert!(visible > 0 && visible <= total, "{name}: {visible} of {total} visible");
        let (visible_lights, lights) = r.visible_lights(&cam);
        assert!(visible_lights > 0 && visible_lights <= lights, "{name}: {visible_lights} of {lights} lights visible");
        for path in [RenderPath::Deferred, RenderPath::Forward] {
            r.set_path(path);
            let (culled, all) = frames_on_and_off(&mut r, &cam, &look, Renderer::set_culling);
            let differing = culled.chunks_exact(4).zip(all.chunks_exact(4)).filter(|(a, b)| a != b).count();
            assert_eq!(differing, 0, "{name}, {path:?}: {differing} pixels differ with culling");
        }
        println!("{name}: {visible} of {total} objects and {visible_lights} of {lights} lights in the frustum");
        if name == "game, low corner camera" {
            assert!(visible * 3 < total, "{name}: {visible} of {total} objects kept");
        }
        if name == "arena, low corner camera" {
            assert!(visible_lights * 2 < lights, "{name}: {visible_lights} of {lights} lights kept");
        }
    }
}
