//! Screen-space ambient occlusion, checked with the AO terms read back from the GPU: a flat
//! plane is unoccluded, an inside corner darkens monotonically towards the crease, the
//! limiter caps the screen extent in close-ups, the blur keeps a depth step sharp and removes
//! the rotation noise (at every quality tier), the wide and tight sets do what they're for,
//! and the fast result agrees with the brute-force reference.

use glam::{Mat4, Vec3};
use lookdev_renderer::scene::{Camera, Material, Scene, builtin};
use lookdev_renderer::settings::{LookSettings, SsaoQuality};
use lookdev_renderer::{DebugView, FrameInput, ViewData};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 192;

fn camera(eye: Vec3, target: Vec3) -> Camera {
    Camera { eye, target, up: Vec3::Y, fov_y_rad: 50f32.to_radians(), near_m: 0.05, far_m: 200.0 }
}

fn render(scene: &Scene, camera: &Camera, look: &LookSettings, view: DebugView) -> ViewData {
    let gpu = gpu();
    let mut r = renderer(&gpu, scene, W, H);
    r.render_view_data(&FrameInput { camera, look, view }).expect("render")
}

/// A 12 m floor at y = 0 and a wall standing on it at z = -2 (facing +z): an inside corner
/// with the crease along the x axis at z = -2.
fn corner_scene() -> Scene {
    let mut scene = floor_scene(12.0);
    scene.meshes.push(quad_mesh(12.0));
    let wall = Mat4::from_translation(vec3(0.0, 0.0, -2.0)) * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2);
    scene.objects.push(object_at(1, 0, wall));
    scene
}

/// The AO term of a view (the red channel) at each pixel, with the world positions.
fn ao_and_positions(scene: &Scene, cam: &Camera, look: &LookSettings, view: DebugView) -> (ViewData, ViewData) {
    (render(scene, cam, look, view), render(scene, cam, look, DebugView::Position))
}

#[test]
fn a_flat_plane_is_unoccluded_up_to_the_screen_edges() {
    let scene = floor_scene(400.0);
    let look = LookSettings::default();
    let mut worst: f32 = 1.0;
    for (eye, target) in [
        (vec3(0.0, 2.0, 4.0), vec3(0.0, 0.0, 0.0)),
        (vec3(0.0, 0.6, 6.0), vec3(0.0, 0.0, -10.0)), // grazing
        (vec3(0.0, 8.0, 0.01), vec3(0.0, 0.0, 0.0)),  // straight down
        (vec3(3.0, 0.3, 3.0), vec3(-5.0, 0.0, -5.0)), // very grazing
    ] {
        let cam = camera(eye, target);
        for view in [DebugView::Ssao, DebugView::SsaoRaw] {
            let ao = render(&scene, &cam, &look, view);
            let depth = render(&scene, &cam, &look, DebugView::Depth);
            for y in 0..H {
                for x in 0..W {
                    if depth.at(x, y)[0] >= cam.far_m {
                        continue; // sky
                    }
                    let a = ao.at(x, y)[0];
                    worst = worst.min(a);
                    assert!(
                        a >= 0.97,
                        "{view} at pixel {x},{y} from eye {eye}: AO {a}, a flat plane must stay unoccluded"
                    );
                }
            }
        }
    }
    println!("flat plane: lowest AO {worst}");
}

/// Mean of `values` where `keep` holds, over bins of distance to the crease.
fn profile_towards_crease(ao: &ViewData, pos: &ViewData, bins: &[(f32, f32)]) -> Vec<f32> {
    bins.iter()
        .map(|&(lo, hi)| {
            let (mut sum, mut n) = (0.0, 0);
            for y in 0..H {
                for x in 0..W {
                    let p = pos.at(x, y);
                    // Floor points in the middle strip, by distance from the wall.
                    if p[3] == 0.0 || p[1].abs() > 1e-3 || p[0].abs() > 1.5 {
                        continue;
                    }
                    let d = p[2] + 2.0;
                    if d >= lo && d < hi {
                        sum += ao.at(x, y)[0];
                        n += 1;
                    }
                }
            }
            assert!(n > 10, "bin {lo}..{hi} has only {n} pixels");
            sum / n as f32
        })
        .collect()
}

#[test]
fn an_inside_corner_darkens_monotonically_towards_the_crease() {
    let scene = corner_scene();
    let cam = camera(vec3(0.0, 2.5, 3.0), vec3(0.0, 0.3, -2.0));
    let look = LookSettings::default();
    let (ao, pos) = ao_and_positions(&scene, &cam, &look, DebugView::Ssao);
    let bins: Vec<(f32, f32)> = (0..10).map(|i| (0.05 + i as f32 * 0.2, 0.25 + i as f32 * 0.2)).collect();
    let profile = profile_towards_crease(&ao, &pos, &bins);
    println!("AO from the crease outwards: {profile:?}");
    for pair in profile.windows(2) {
        assert!(pair[0] <= pair[1] + 0.01, "AO must grow (or stay) moving away from the crease: {profile:?}");
    }
    assert!(profile[0] < 0.85, "the crease itself should be clearly occluded: {profile:?}");
    assert!(profile[9] > 0.97, "2 m from the wall is open floor: {profile:?}");
}

#[test]
fn the_wide_and_tight_sets_do_what_they_are_for() {
    let scene = corner_scene();
    let cam = camera(vec3(0.0, 2.5, 3.0), vec3(0.0, 0.3, -2.0));
    let look = LookSettings::default();
    let pos = render(&scene, &cam, &look, DebugView::Position);
    let wide = render(&scene, &cam, &look, DebugView::SsaoWide);
    let tight = render(&scene, &cam, &look, DebugView::SsaoTight);
    // 0.45-0.6 m from the crease: past the tight set's reach (0.25 m radius with a 1.5x
    // falloff: 0.375 m), well inside the wide set's (1.2 m).
    let band = [(0.45, 0.6)];
    let wide_band = profile_towards_crease(&wide, &pos, &band)[0];
    let tight_band = profile_towards_crease(&tight, &pos, &band)[0];
    let near = [(0.02, 0.1)];
    let tight_near = profile_towards_crease(&tight, &pos, &near)[0];
    let open = [(2.6, 3.2)];
    let wide_open = profile_towards_crease(&wide, &pos, &open)[0];
    let tight_open = profile_towards_crease(&tight, &pos, &open)[0];
    println!(
        "wide at 0.5 m: {wide_band}, tight at 0.5 m: {tight_band}, tight at the crease: {tight_near}, open: {wide_open} / {tight_open}"
    );
    assert!(tight_band > 0.98, "the tight set alone must leave the open area 0.5 m out unoccluded ({tight_band})");
    assert!(tight_band > wide_band + 0.05, "at 0.5 m the wide set must be clearly darker than the tight set");
    assert!(wide_band < 0.95, "the wide set must darken the broad concavity 0.5 m out ({wide_band})");
    assert!(tight_near < 0.95, "the tight set must darken the contact crease ({tight_near})");
    assert!(wide_open > 0.98 && tight_open > 0.98, "open floor stays unoccluded ({wide_open}, {tight_open})");
}

#[test]
fn the_limiter_caps_the_screen_extent_in_close_ups() {
    // A thin pole on the floor; the camera comes close. Occlusion on the floor may reach at
    // most the limiter's extent (plus the blur's reach) from the pole's silhouette.
    let mut scene = floor_scene(50.0);
    scene.meshes.push(lookdev_renderer::scene::shapes::cuboid(vec3(0.05, 2.0, 0.05)));
    scene.objects.push(object_at(1, 0, Mat4::from_translation(vec3(0.0, 1.0, 0.0))));
    let extent = |look: &LookSettings, distance: f32| -> f32 {
        let cam = camera(vec3(0.0, distance * 0.6, distance), vec3(0.0, 0.0, 0.0));
        let ao = render(&scene, &cam, look, DebugView::SsaoRaw);
        let pos = render(&scene, &cam, look, DebugView::Position);
        // Pole pixels: above the floor.
        let pole: Vec<(f32, f32)> = (0..H)
            .flat_map(|y| (0..W).map(move |x| (x, y)))
            .filter(|&(x, y)| pos.at(x, y)[1] > 0.01)
            .map(|(x, y)| (x as f32, y as f32))
            .collect();
        assert!(!pole.is_empty());
        let mut reach: f32 = 0.0;
        for y in 0..H {
            for x in 0..W {
                let p = pos.at(x, y);
                if p[3] == 0.0 || p[1] > 0.01 || ao.at(x, y)[0] > 0.99 {
                    continue;
                }
                let d = pole
                    .iter()
                    .map(|&(px, py)| ((px - x as f32).powi(2) + (py - y as f32).powi(2)).sqrt())
                    .fold(f32::INFINITY, f32::min);
                reach = reach.max(d);
            }
        }
        reach
    };
    let mut look = LookSettings::default();
    look.ssao.quality = SsaoQuality::Custom;
    look.ssao.blur_passes = 0;
    look.ssao.max_screen_radius_px = 12.0;
    let mut unlimited = look.clone();
    unlimited.ssao.max_screen_radius_px = 512.0;
    let far = extent(&look, 8.0);
    let close = extent(&look, 1.5);
    let close_unlimited = extent(&unlimited, 1.5);
    println!("occlusion reach: far {far} px, close {close} px, close without limiter {close_unlimited} px (cap 12 px)");
    // The raw term is at half size, shown with nearest upsampling: allow 2 output pixels.
    assert!(close <= 12.0 + 2.0, "close-up reach {close} px exceeds the 12 px cap");
    assert!(close_unlimited > 30.0, "without the limiter the close-up reach should grow ({close_unlimited} px)");
}

fn mean_var(values: &[f32]) -> (f32, f32) {
    let n = values.len() as f32;
    let mean = values.iter().sum::<f32>() / n;
    (mean, values.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / n)
}

#[test]
fn the_blur_keeps_a_depth_step_sharp_and_removes_noise_at_every_tier() {
    // A raised slab (0.5 m step) on the floor in front of the wall corner.
    let mut scene = corner_scene();
    scene.meshes.push(lookdev_renderer::scene::shapes::cuboid(vec3(3.0, 0.5, 1.5)));
    scene.materials.push(Material { base_color: [0.7, 0.7, 0.7, 1.0], ..Default::default() });
    scene.objects.push(object_at(2, 1, Mat4::from_translation(vec3(-1.5, 0.25, -0.5))));
    let cam = camera(vec3(0.5, 3.0, 3.5), vec3(0.0, 0.0, -1.0));
    for quality in [SsaoQuality::Low, SsaoQuality::Medium, SsaoQuality::High, SsaoQuality::Ultra] {
        let mut look = LookSettings::default();
        look.ssao.quality = quality;
        let raw = render(&scene, &cam, &look, DebugView::SsaoRaw);
        let blurred = render(&scene, &cam, &look, DebugView::Ssao);
        let depth = render(&scene, &cam, &look, DebugView::Depth);
        let pos = render(&scene, &cam, &look, DebugView::Position);
        // Pixels 3+ px from any depth discontinuity, split by which surface they are on.
        let is_edge = |x: u32, y: u32| {
            let d = depth.at(x, y)[0];
            (x.saturating_sub(3)..(x + 4).min(W))
                .any(|xx| (y.saturating_sub(3)..(y + 4).min(H)).any(|yy| (depth.at(xx, yy)[0] - d).abs() > 0.05 * d))
        };
        let (mut top_raw, mut top_blur, mut floor_raw, mut floor_blur) = (vec![], vec![], vec![], vec![]);
        // Noise: differences between texels one AO texel apart along the crease (x), where
        // the expected AO is constant.
        let (mut noise_raw, mut noise_blur) = (vec![], vec![]);
        for y in 0..H {
            for x in 0..W {
                let p = pos.at(x, y);
                if p[3] == 0.0 || is_edge(x, y) {
                    continue;
                }
                // Slab top (y = 0.5) and the floor strip beside it, near the wall (partial AO).
                if (p[1] - 0.5).abs() < 1e-3 && p[2] < -0.6 {
                    top_raw.push(raw.at(x, y)[0]);
                    top_blur.push(blurred.at(x, y)[0]);
                } else if p[1].abs() < 1e-3 && p[0] > 0.2 && p[2] < -1.2 {
                    floor_raw.push(raw.at(x, y)[0]);
                    floor_blur.push(blurred.at(x, y)[0]);
                    if x + 2 < W && !is_edge(x + 2, y) && pos.at(x + 2, y)[1].abs() < 1e-3 {
                        noise_raw.push(raw.at(x, y)[0] - raw.at(x + 2, y)[0]);
                        noise_blur.push(blurred.at(x, y)[0] - blurred.at(x + 2, y)[0]);
                    }
                }
            }
        }
        assert!(
            top_raw.len() > 200 && floor_raw.len() > 200,
            "{quality:?}: {} / {} pixels",
            top_raw.len(),
            floor_raw.len()
        );
        let (tr, trv) = mean_var(&top_raw);
        let (tb, tbv) = mean_var(&top_blur);
        let (fr, frv) = mean_var(&floor_raw);
        let (fb, fbv) = mean_var(&floor_blur);
        let (_, nr) = mean_var(&noise_raw);
        let (_, nb) = mean_var(&noise_blur);
        println!(
            "{quality:?}: slab top raw {tr:.4}±{:.4} blurred {tb:.4}±{:.4}; floor raw {fr:.4}±{:.4} blurred {fb:.4}±{:.4}; neighbour noise raw {:.4} blurred {:.4}",
            trv.sqrt(),
            tbv.sqrt(),
            frv.sqrt(),
            fbv.sqrt(),
            nr.sqrt(),
            nb.sqrt()
        );
        assert!((tb - tr).abs() < 0.02, "{quality:?}: the slab top's blurred mean {tb} left its own raw mean {tr}");
        assert!((fb - fr).abs() < 0.02, "{quality:?}: the floor's blurred mean {fb} left its own raw mean {fr}");
        assert!(nr > 1e-4, "{quality:?}: the floor strip should carry rotation noise before blurring ({nr})");
        assert!(nb < nr * 0.25, "{quality:?}: blurring must cut the noise variance ({nr} -> {nb})");
        assert!(nb.sqrt() < 0.02, "{quality:?}: blurred noise {} is too high", nb.sqrt());
    }
}

#[test]
fn the_fast_ao_agrees_with_the_brute_force_reference_on_the_story_scene() {
    let scene = builtin::story();
    let cam = scene.default_camera();
    let look = LookSettings::default();
    let fast = render(&scene, &cam, &look, DebugView::Ssao);
    let reference = render(&scene, &cam, &look, DebugView::SsaoReference);
    let depth = render(&scene, &cam, &look, DebugView::Depth);
    let (mut sum_abs, mut n, mut fast_mean, mut ref_mean) = (0.0f64, 0usize, 0.0f64, 0.0f64);
    for y in 0..H {
        for x in 0..W {
            if depth.at(x, y)[0] >= cam.far_m {
                continue;
            }
            let (f, r) = (fast.at(x, y)[0] as f64, reference.at(x, y)[0] as f64);
            sum_abs += (f - r).abs();
            fast_mean += f;
            ref_mean += r;
            n += 1;
        }
    }
    let mae = sum_abs / n as f64;
    println!(
        "story: mean |fast - reference| = {mae:.4} over {n} pixels; means {:.4} vs {:.4}",
        fast_mean / n as f64,
        ref_mean / n as f64
    );
    assert!(mae < 0.035, "fast SSAO differs from the reference by {mae} on average");
    assert!((fast_mean - ref_mean).abs() / (n as f64) < 0.03, "overall darkening differs");
}

#[test]
fn out_of_range_ssao_settings_name_the_field() {
    let mut text = LookSettings::default().to_ron_string();
    text = text.replacen("wide_radius_m: 1.2", "wide_radius_m: 50.0", 1);
    let err = LookSettings::from_ron_str(&text, "presets/bad.look.ron").unwrap_err().to_string();
    assert!(err.contains("ssao.wide_radius_m") && err.contains("presets/bad.look.ron:"), "{err}");
    let text = LookSettings::default().to_ron_string().replacen("sample_count: 16", "sample_count: 64", 1);
    let err = LookSettings::from_ron_str(&text, "x.look.ron").unwrap_err().to_string();
    assert!(err.contains("ssao.sample_count"), "{err}");
}
