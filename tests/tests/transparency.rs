//! Transparencies and translucent shadows, checked with values read back from the GPU: the
//! sun through a red pane tints the floor red while the open floor stays white and an opaque
//! box still casts a dark shadow; overlapping panes multiply their filters; two transparent
//! layers composite in the right order from either side; a transparency that writes the depth
//! map is blurred by depth of field at its own depth; a local light lights the part of a pane
//! inside its range.

use glam::{Mat4, Vec3};
use lookdev_renderer::reference::dof::coc;
use lookdev_renderer::scene::{AlphaMode, Camera, Material, Scene, Sun, shapes};
use lookdev_renderer::settings::LookSettings;
use lookdev_renderer::{DebugView, FrameInput, ViewData};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 192;

fn camera(eye: Vec3, target: Vec3) -> Camera {
    Camera { eye, target, up: Vec3::Y, fov_y_rad: 50f32.to_radians(), near_m: 0.05, far_m: 100.0 }
}

fn render(scene: &Scene, camera: &Camera, look: &LookSettings, view: DebugView) -> ViewData {
    let gpu = gpu();
    let mut r = renderer(&gpu, scene, W, H);
    r.render_view_data(&FrameInput { camera, look, view }).expect("render")
}

fn glass(name: &str, rgb: [f32; 3], alpha: f32) -> Material {
    Material {
        name: name.into(),
        base_color: [rgb[0], rgb[1], rgb[2], alpha],
        specular_color: [0.0; 3],
        gloss: 0.0,
        alpha_mode: AlphaMode::Blend,
        double_sided: true,
        ..Default::default()
    }
}

fn sun_dir() -> Vec3 {
    vec3(0.6, 1.0, 0.2).normalize()
}

/// A white floor lit only by a sun, with a horizontal pane (quad, `size` m) at each given
/// centre and material, and optionally an opaque box.
fn pane_scene(panes: &[(Vec3, f32, Material)], box_at: Option<Vec3>) -> Scene {
    let mut scene = floor_scene(30.0);
    scene.sun = Some(Sun { direction_to_sun: sun_dir(), color: Vec3::ONE, illuminance_lux: 3.0 });
    for (centre, size, material) in panes {
        scene.meshes.push(quad_mesh(*size));
        scene.materials.push(material.clone());
        scene.objects.push(object_at(
            scene.meshes.len() - 1,
            scene.materials.len() - 1,
            Mat4::from_translation(*centre),
        ));
    }
    if let Some(p) = box_at {
        scene.meshes.push(shapes::cuboid(vec3(0.4, 1.5, 0.4)));
        scene.materials.push(Material { base_color: [0.8, 0.8, 0.8, 1.0], ..Default::default() });
        scene.objects.push(object_at(scene.meshes.len() - 1, scene.materials.len() - 1, Mat4::from_translation(p)));
    }
    scene
}

/// Whether the ray from floor point `p` towards the sun passes through the horizontal square
/// of side `size` centred at `centre`, at least `margin` inside its edges.
fn under_pane(p: Vec3, centre: Vec3, size: f32, margin: f32) -> Option<bool> {
    let d = sun_dir();
    let t = (centre.y - p.y) / d.y;
    let q = p + d * t;
    let h = size * 0.5;
    let (dx, dz) = ((q.x - centre.x).abs(), (q.z - centre.z).abs());
    if dx < h - margin && dz < h - margin {
        Some(true)
    } else if dx > h + margin || dz > h + margin {
        Some(false)
    } else {
        None
    }
}

fn no_ambient() -> LookSettings {
    let mut look = LookSettings::default();
    look.lighting.ambient_intensity = 0.0;
    look.ssao.enabled = false;
    look.dof.enabled = false;
    look
}

#[test]
fn the_sun_through_red_glass_tints_the_floor_and_opaque_shadows_stay_dark() {
    let red = glass("red glass", [1.0, 0.1, 0.1], 0.7);
    let expected = red.filter_color();
    let pane = vec3(0.0, 1.5, 0.0);
    let box_at = vec3(2.5, 0.75, 0.0);
    let scene = pane_scene(&[(pane, 2.0, red)], Some(box_at));
    // Looking from below the pane's height, so the floor under it is seen directly.
    let cam = camera(vec3(0.0, 1.2, 5.0), vec3(0.5, 0.0, 0.0));
    let look = no_ambient();
    let filter = render(&scene, &cam, &look, DebugView::TranslucentShadow);
    let shadow = render(&scene, &cam, &look, DebugView::Shadow);
    let hdr = render(&scene, &cam, &look, DebugView::Final);
    let pos = render(&scene, &cam, &look, DebugView::Position);
    let (mut tinted, mut open, mut boxed) = (vec![], vec![], vec![]);
    for y in 0..H {
        for x in 0..W {
            let p = pos.at(x, y);
            if p[3] == 0.0 || p[1].abs() > 1e-3 {
                continue;
            }
            let p = Vec3::new(p[0], p[1], p[2]);
            // The box's shadow: the ray towards the sun passes well inside the box.
            let in_box_shadow = (0..200).any(|i| {
                let d = (p + sun_dir() * (i as f32 * 0.01)) - box_at;
                d.x.abs() < 0.15 && d.z.abs() < 0.15 && d.y.abs() < 0.7
            });
            match under_pane(p, pane, 2.0, 0.1) {
                Some(true) => tinted.push((x, y)),
                Some(false) if in_box_shadow => boxed.push((x, y)),
                Some(false) if (p - box_at).length() > 1.5 => open.push((x, y)),
                _ => {}
            }
        }
    }
    assert!(
        tinted.len() > 300 && open.len() > 300 && boxed.len() > 30,
        "{} / {} / {}",
        tinted.len(),
        open.len(),
        boxed.len()
    );
    let mean = |set: &[(u32, u32)], data: &ViewData| -> [f32; 3] {
        let mut s = [0.0f32; 3];
        for &(x, y) in set {
            let v = data.at(x, y);
            for c in 0..3 {
                s[c] += v[c];
            }
        }
        s.map(|v| v / set.len() as f32)
    };
    let f = mean(&tinted, &filter);
    for c in 0..3 {
        assert!((f[c] - expected[c]).abs() < 3.0 / 255.0, "filter under the pane {f:?}, expected {expected:?}");
    }
    let lit = mean(&tinted, &hdr);
    let white = mean(&open, &hdr);
    let ratio = lit[1] / lit[0];
    println!(
        "under red glass: filter {f:?}, HDR {lit:?} (G/R {ratio:.3}, expected {:.3}); open floor {white:?}",
        expected[1]
    );
    assert!((ratio - expected[1]).abs() < 0.02, "G/R under the glass {ratio}, expected {}", expected[1]);
    assert!((lit[0] - white[0]).abs() < 0.02 * white[0], "red passes the red glass unchanged");
    assert!(
        (white[0] - white[1]).abs() < 1e-3 && (white[1] - white[2]).abs() < 1e-3,
        "open floor stays white: {white:?}"
    );
    assert!(mean(&open, &filter).iter().all(|&c| c > 0.999), "no filter on the open floor");
    // With translucent shadows off the pane casts no shadow at all.
    let mut off = look.clone();
    off.lighting.translucent_shadows = false;
    let plain = mean(&tinted, &render(&scene, &cam, &off, DebugView::Final));
    assert!((plain[1] - white[1]).abs() < 0.01 * white[1], "translucent shadows off: {plain:?} vs open {white:?}");
    let dark = mean(&boxed, &hdr);
    println!("box shadow: {dark:?}, opaque visibility {:?}", mean(&boxed, &shadow));
    assert!(dark[0] < 0.05 * white[0], "the opaque box still casts a dark shadow: {dark:?}");
}

#[test]
fn overlapping_panes_multiply_their_filters() {
    let red = glass("red", [1.0, 0.2, 0.1], 0.6);
    let blue = glass("blue", [0.1, 0.3, 1.0], 0.5);
    let (fr, fb) = (red.filter_color(), blue.filter_color());
    let (a, b) = (vec3(-0.5, 1.5, 0.0), vec3(0.5, 2.2, 0.0));
    let scene = pane_scene(&[(a, 2.0, red), (b, 2.0, blue)], None);
    let cam = camera(vec3(0.0, 1.2, 5.0), vec3(0.0, 0.0, 0.0));
    let look = no_ambient();
    let filter = render(&scene, &cam, &look, DebugView::TranslucentShadow);
    let pos = render(&scene, &cam, &look, DebugView::Position);
    let (mut both, mut only_a, mut only_b) = (0, 0, 0);
    for y in 0..H {
        for x in 0..W {
            let p = pos.at(x, y);
            if p[3] == 0.0 || p[1].abs() > 1e-3 {
                continue;
            }
            let p = Vec3::new(p[0], p[1], p[2]);
            let f = filter.at(x, y);
            let expected = match (under_pane(p, a, 2.0, 0.1), under_pane(p, b, 2.0, 0.1)) {
                (Some(true), Some(true)) => {
                    both += 1;
                    [fr[0] * fb[0], fr[1] * fb[1], fr[2] * fb[2]]
                }
                (Some(true), Some(false)) => {
                    only_a += 1;
                    fr
                }
                (Some(false), Some(true)) => {
                    only_b += 1;
                    fb
                }
                _ => continue,
            };
            for c in 0..3 {
                assert!((f[c] - expected[c]).abs() < 3.0 / 255.0, "pixel {x},{y}: filter {f:?}, expected {expected:?}");
            }
        }
    }
    println!("overlap {both}, red only {only_a}, blue only {only_b} pixels");
    assert!(both > 200 && only_a > 100 && only_b > 100);
}

/// Two vertical panes facing the z axis, red at z = 0 and blue at z = -1, lit by ambient only,
/// over a white wall at z = -4.
fn layered_scene() -> (Scene, [f32; 3], [f32; 3], f32) {
    let mut scene = Scene::default();
    let upright = Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2);
    scene.meshes.push(quad_mesh(2.0));
    scene.meshes.push(quad_mesh(40.0));
    let (red, blue, alpha) = ([0.9, 0.1, 0.1], [0.1, 0.2, 0.9], 0.6);
    scene.materials.push(glass("red", red, alpha));
    scene.materials.push(glass("blue", blue, alpha));
    scene.materials.push(Material {
        base_color: [1.0, 1.0, 1.0, 1.0],
        specular_color: [0.0; 3],
        double_sided: true,
        ..Default::default()
    });
    scene.objects.push(object_at(0, 0, Mat4::from_translation(vec3(0.0, 0.0, 0.0)) * upright));
    scene.objects.push(object_at(0, 1, Mat4::from_translation(vec3(0.0, 0.0, -1.0)) * upright));
    scene.objects.push(object_at(1, 2, Mat4::from_translation(vec3(0.0, 0.0, -4.0)) * upright));
    (scene, red, blue, alpha)
}

#[test]
fn two_transparent_layers_composite_in_order_from_either_side() {
    let (scene, red, blue, alpha) = layered_scene();
    let mut look = LookSettings::default();
    look.ssao.enabled = false;
    look.dof.enabled = false;
    // Ambient only: the scene has no lights, so the look's default sun would light it.
    look.lighting.default_sun_illuminance = 0.0;
    let ambient = Vec3::from(look.lighting.ambient_color) * look.lighting.ambient_intensity;
    let over = |front: [f32; 3], back: [f32; 3], behind: Vec3| -> Vec3 {
        let lit = |c: [f32; 3]| Vec3::from(c) * ambient;
        lit(front) * alpha + (1.0 - alpha) * (lit(back) * alpha + (1.0 - alpha) * behind)
    };
    for (eye, front, back) in [(vec3(0.0, 0.0, 5.0), red, blue), (vec3(0.0, 0.0, -2.5), blue, red)] {
        let cam = camera(eye, vec3(0.0, 0.0, -0.5));
        let hdr = render(&scene, &cam, &look, DebugView::Final);
        let (x, y) = (W / 2, H / 2);
        let got = Vec3::from_slice(&hdr.at(x, y)[..3]);
        // What lies behind both panes at the centre pixel: the wall from the front, nothing
        // (sky) from behind — read it from a render without the panes.
        let mut bare = scene.clone();
        bare.objects.retain(|o| o.material == 2);
        let behind = Vec3::from_slice(&render(&bare, &cam, &look, DebugView::Final).at(x, y)[..3]);
        let expected = over(front, back, behind);
        println!("eye {eye}: got {got}, expected {expected}");
        assert!(
            (got - expected).abs().max_element() < 0.01 * expected.max_element() + 2e-3,
            "eye {eye}: {got} vs {expected}"
        );
        let wrong = over(back, front, behind);
        assert!((got - wrong).length() > 5.0 * (got - expected).length(), "order must matter and be right");
    }
}

#[test]
fn a_transparency_that_writes_the_depth_map_gets_its_own_depth_of_field() {
    let (mut scene, ..) = layered_scene();
    scene.objects.truncate(1);
    scene.objects.push(object_at(
        1,
        2,
        Mat4::from_translation(vec3(0.0, 0.0, -6.0)) * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
    ));
    let cam = camera(vec3(0.0, 0.0, 4.0), vec3(0.0, 0.0, 0.0));
    let mut look = LookSettings::default();
    look.ssao.enabled = false;
    look.dof.enabled = true;
    look.dof.focal_depth_m = 4.0;
    look.dof.no_blur_range_m = 0.5;
    look.dof.max_blur_range_m = 6.0;
    look.dof.dof_amount = 1.0;
    let (x, y) = (W / 2, H / 2);
    for writes in [false, true] {
        scene.materials[0].writes_depth_map = writes;
        let depth = render(&scene, &cam, &look, DebugView::Depth).at(x, y)[0];
        let c = render(&scene, &cam, &look, DebugView::Coc).at(x, y)[0];
        let expected_depth = if writes { 4.0 } else { 10.0 };
        println!("writes depth map {writes}: depth {depth} m, CoC {c}");
        assert!((depth - expected_depth).abs() < 0.01, "depth map holds {depth}, expected {expected_depth}");
        assert!(
            (c - coc(expected_depth, &look.dof)).abs() < 1.0 / 255.0,
            "CoC {c} is not the CoC of depth {expected_depth}"
        );
    }
}

#[test]
fn a_shadowed_spot_light_projects_through_a_blend_mesh() {
    // The talk's hologram projector: a spot light straight down through a green pane onto a
    // white floor, with an opaque block in the other half of the cone.
    let green = glass("green", [0.1, 1.0, 0.2], 0.8);
    let expected = green.filter_color();
    let mut scene = floor_scene(20.0);
    scene.meshes.push(quad_mesh(1.0));
    scene.materials.push(green);
    scene.objects.push(object_at(1, 1, Mat4::from_translation(vec3(-0.6, 2.0, 0.0))));
    scene.meshes.push(shapes::cuboid(vec3(0.8, 0.1, 0.8)));
    scene.materials.push(Material { base_color: [0.8, 0.8, 0.8, 1.0], ..Default::default() });
    scene.objects.push(object_at(2, 2, Mat4::from_translation(vec3(0.7, 2.0, 0.0))));
    scene.lights.push(lookdev_renderer::scene::LocalLight {
        name: "projector".into(),
        kind: lookdev_renderer::scene::LocalLightKind::Spot { inner_cone_rad: 0.6, outer_cone_rad: 0.75 },
        position: vec3(0.0, 4.0, 0.0),
        direction: Vec3::NEG_Y,
        color: Vec3::ONE,
        intensity_cd: 20.0,
        range_m: 8.0,
        casts_shadows: true,
    });
    let cam = camera(vec3(0.0, 1.5, 4.0), vec3(0.0, 0.0, 0.0));
    let look = no_ambient();
    let hdr = render(&scene, &cam, &look, DebugView::Final);
    let pos = render(&scene, &cam, &look, DebugView::Position);
    let (mut tinted, mut blocked, mut open) = (vec![], vec![], vec![]);
    for y in 0..H {
        for x in 0..W {
            let p = pos.at(x, y);
            if p[3] == 0.0 || p[1].abs() > 1e-3 {
                continue;
            }
            // Where the ray to the light crosses y = 2 (the pane and block height).
            let q = Vec3::new(p[0], 0.0, p[2]) * 0.5;
            let v = hdr.at(x, y);
            if (q.x + 0.6).abs() < 0.4 && q.z.abs() < 0.4 {
                tinted.push(v);
            } else if (q.x - 0.7).abs() < 0.3 && q.z.abs() < 0.3 {
                blocked.push(v);
            } else if q.x.abs() < 0.05 && (q.z.abs() > 0.6 && q.z.abs() < 0.9) {
                open.push(v);
            }
        }
    }
    assert!(
        tinted.len() > 100 && blocked.len() > 50 && open.len() > 20,
        "{} {} {}",
        tinted.len(),
        blocked.len(),
        open.len()
    );
    let mean = |set: &[[f32; 4]], c: usize| set.iter().map(|v| v[c]).sum::<f32>() / set.len() as f32;
    let (r, g) = (mean(&tinted, 0), mean(&tinted, 1));
    println!(
        "spot through green pane: R/G {:.3} (expected {:.3}); blocked {:.4}; open {:.4}/{:.4}",
        r / g,
        expected[0] / expected[1],
        mean(&blocked, 1),
        mean(&open, 0),
        mean(&open, 1)
    );
    assert!(((r / g) - expected[0] / expected[1]).abs() < 0.03, "the floor under the pane takes its filter colour");
    assert!(mean(&blocked, 1) < 0.02 * g, "the opaque block shadows the spot light");
    assert!(
        (mean(&open, 0) - mean(&open, 1)).abs() < 1e-3 * mean(&open, 1) + 1e-4,
        "open floor in the cone stays white"
    );
}

#[test]
fn a_transparency_that_writes_the_depth_map_takes_part_in_ssao() {
    // A slightly transparent slab hovering 3 cm over the floor: with the depth-map write, the
    // floor around its edges is occluded as it would be by a solid slab; without, SSAO does
    // not see it at all.
    let mut scene = floor_scene(20.0);
    scene.meshes.push(shapes::cuboid(vec3(1.5, 0.3, 1.5)));
    scene.materials.push(glass("frosted", [0.9, 0.9, 0.95], 0.85));
    scene.objects.push(object_at(1, 1, Mat4::from_translation(vec3(0.0, 0.18, 0.0))));
    let cam = camera(vec3(0.0, 2.5, 3.0), vec3(0.0, 0.0, 0.0));
    let mut look = LookSettings::default();
    look.dof.enabled = false;
    let ring_mean = |writes: bool, opaque: bool| -> f32 {
        let mut scene = scene.clone();
        scene.materials[1].writes_depth_map = writes;
        if opaque {
            scene.materials[1].alpha_mode = AlphaMode::Opaque;
        }
        let ao = render(&scene, &cam, &look, DebugView::Ssao);
        let pos = render(&scene, &cam, &look, DebugView::Position);
        let (mut sum, mut n) = (0.0, 0);
        for y in 0..H {
            for x in 0..W {
                let p = pos.at(x, y);
                // Opaque floor pixels within 0.25 m outside the slab's footprint.
                let outside = p[0].abs().max(p[2].abs());
                if p[3] == 0.0 || p[1].abs() > 1e-3 || !(0.78..1.0).contains(&outside) {
                    continue;
                }
                sum += ao.at(x, y)[0];
                n += 1;
            }
        }
        assert!(n > 100, "{n} ring pixels");
        sum / n as f32
    };
    let (without, with, solid) = (ring_mean(false, false), ring_mean(true, false), ring_mean(false, true));
    println!("AO around the slab: without depth-map write {without:.4}, with {with:.4}, as an opaque slab {solid:.4}");
    assert!(without > 0.995, "without the depth-map write SSAO ignores the transparency ({without})");
    assert!(with < without - 0.01, "with it the slab occludes the floor around it ({with} vs {without})");
    assert!((with - solid).abs() < 0.01, "and as much as a solid slab would ({with} vs {solid})");
}

/// The transparent pass's local lights (transparent.wgsl `transparent_lights_fs`, each
/// light's position given in view space per frame by `GpuScene::write_transparent_lights`):
/// a point light just above a horizontal pane lights exactly the part of the pane inside its
/// range, seen from two cameras (a light placed in the wrong space would light the wrong
/// part, or none, from at least one of them).
#[test]
fn a_local_light_lights_a_transparent_pane_within_its_range_from_any_camera() {
    use lookdev_renderer::scene::{LocalLight, LocalLightKind};
    let pane_y = 1.0;
    let mut scene = pane_scene(&[(vec3(0.0, pane_y, 0.0), 4.0, glass("white glass", [1.0, 1.0, 1.0], 0.6))], None);
    scene.sun = None;
    let light_at = vec3(-0.8, pane_y + 0.4, 0.3);
    let range = 1.2;
    scene.lights.push(LocalLight {
        name: "over the pane".into(),
        kind: LocalLightKind::Point,
        position: light_at,
        direction: Vec3::NEG_Y,
        color: Vec3::ONE,
        intensity_cd: 6.0,
        range_m: range,
        casts_shadows: false,
    });
    let mut look = no_ambient();
    look.lighting.sun_intensity = 0.0;
    for (eye, target) in
        [(vec3(0.0, 5.0, 4.0), vec3(0.0, pane_y, 0.0)), (vec3(-4.0, 3.5, -2.5), vec3(0.3, pane_y, 0.2))]
    {
        let cam = camera(eye, target);
        let picture = render(&scene, &cam, &look, DebugView::Final);
        let world_from_clip = (cam.clip_from_view(W as f32 / H as f32) * cam.view_from_world()).inverse();
        let (mut lit_inside, mut inside, mut lit_outside, mut outside) = (0, 0, 0, 0);
        for y in 0..H {
            for x in 0..W {
                // The pixel's ray meets the pane's plane at q.
                let ndc =
                    glam::Vec2::new((x as f32 + 0.5) / W as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / H as f32 * 2.0);
                let far = world_from_clip.project_point3(ndc.extend(0.5));
                let dir = (far - eye).normalize();
                let q = eye + dir * ((pane_y - eye.y) / dir.y);
                if q.x.abs() > 1.9 || q.z.abs() > 1.9 {
                    continue;
                }
                let lit = picture.at(x, y)[..3].iter().any(|&c| c > 0.02);
                let d = (q - light_at).length();
                if d < 0.8 * range {
                    inside += 1;
                    lit_inside += usize::from(lit);
                } else if d > 1.1 * range {
                    outside += 1;
                    lit_outside += usize::from(lit);
                }
            }
        }
        assert!(inside > 200 && outside > 200, "camera at {eye}: {inside} pixels inside the range, {outside} outside");
        assert_eq!(lit_inside, inside, "camera at {eye}: every pane pixel within the light's range is lit");
        assert_eq!(lit_outside, 0, "camera at {eye}: no pane pixel beyond the light's range is lit");
    }
}
