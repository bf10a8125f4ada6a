//! Depth of field, checked with numbers read back from the GPU (lavapipe in CI) against the
//! CPU reference in `lookdev_renderer::reference::dof`:
//!
//! - the `coc` view equals the formula computed on the CPU from the `depth` view, at every
//!   pixel, within 1/255 (far-only and with the near field);
//! - pixels that are sharp, in a sharp neighbourhood, equal the image without DoF;
//! - a sharp object over a blurred background keeps its edge (no background inside it, no
//!   transition wider than without DoF, no sharp halo leaking out of it);
//! - a blurred near object spreads a halo over the sharp region behind it (depth ordering),
//!   and the halo fades monotonically;
//! - the DoF image never leaves the local range of the source (no dark seams);
//! - the look is the same at two output sizes;
//! - the curve's parameters move it as documented, and raising DofAmount never lowers a
//!   pixel's CoC;
//! - bad DoF values in a look file are errors naming the field, with file:line:column;
//! - the focus-tool read-backs (`depth_at_pixel`, `depth_histogram`) and the bench labels.
//!
//! Test scenes are emissive quads facing a camera at the origin that looks down -Z, with no
//! sun, lights or ambient, so the HDR image is exactly the quads' colours: a red/green
//! checkerboard (no blue) and a blue quad (no red or green), so blue measures the quad and
//! red + green the background. Figures are printed (`cargo test -- --nocapture`).

use glam::{Mat4, Vec3};
use lookdev_renderer::passes::{debug_view::DebugViewPass, dof::DofPass, lights::LightsPass, tonemap::TonemapPass};
use lookdev_renderer::reference::dof as reference;
use lookdev_renderer::scene::{Camera, Material, Mesh, Texture, TextureSlot, Vertex};
use lookdev_renderer::settings::{DofSettings, LookSettings, SettingsError};
use lookdev_renderer::{DebugView, FrameInput, Gpu, Renderer, Scene, ViewData};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 192;

fn camera() -> Camera {
    Camera {
        eye: Vec3::ZERO,
        target: vec3(0.0, 0.0, -1.0),
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.05,
        far_m: 200.0,
    }
}

/// A quad of `width` x `height` metres facing +Z at depth `depth` (centre at x, y), UVs
/// repeating `repeats` times across it.
fn facing_quad(width: f32, height: f32, repeats: f32) -> Mesh {
    let (w, h) = (width * 0.5, height * 0.5);
    let v = |x: f32, y: f32, u: f32, t: f32| Vertex::new([x, y, 0.0], [0.0, 0.0, 1.0], [u * repeats, t * repeats]);
    Mesh {
        name: "facing quad".into(),
        vertices: vec![v(-w, -h, 0.0, 1.0), v(w, -h, 1.0, 1.0), v(w, h, 1.0, 0.0), v(-w, h, 0.0, 0.0)],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

fn emissive(name: &str, color: [f32; 3], texture: Option<usize>) -> Material {
    Material {
        name: name.into(),
        base_color: [color[0], color[1], color[2], 1.0],
        base_color_texture: texture.map(TextureSlot::new),
        specular_color: [0.0; 3],
        gloss: 0.0,
        emissive: color,
        emissive_texture: texture.map(TextureSlot::new),
        ..Default::default()
    }
}

/// A 32 x 32 texture of 2 x 2 red and green checks (sRGB bytes; blue is 0 everywhere).
fn checker_texture() -> Texture {
    let mut rgba8 = Vec::new();
    for y in 0..32 {
        for x in 0..32 {
            let red = ((x / 16) + (y / 16)) % 2 == 0;
            rgba8.extend_from_slice(if red { &[230, 40, 0, 255] } else { &[40, 200, 0, 255] });
        }
    }
    Texture { name: "checker".into(), width: 32, height: 32, rgba8, source: None }
}

/// A checkerboard wall at `wall_depth` (1 m checks) and, when `quad_depth` is set, a blue
/// quad at that depth covering the middle of the view (its left edge at screen x ~ 0.3 W).
fn edge_scene(wall_depth: f32, quad_depth: Option<f32>) -> Scene {
    let mut scene = Scene { name: "dof edge".into(), textures: vec![checker_texture()], ..Default::default() };
    scene.meshes.push(facing_quad(60.0, 60.0, 30.0));
    scene.materials.push(emissive("checker", [1.0, 1.0, 1.0], Some(0)));
    scene.objects.push(object_at(0, 0, Mat4::from_translation(vec3(0.0, 0.0, -wall_depth))));
    if let Some(d) = quad_depth {
        // Screen half-width at depth d is d * tan(20 deg) * aspect; the quad spans -0.4..+1.0 of it.
        let half_w = d * 20f32.to_radians().tan() * W as f32 / H as f32;
        let half_h = d * 20f32.to_radians().tan();
        scene.meshes.push(facing_quad(1.4 * half_w, 1.0 * half_h, 1.0));
        scene.materials.push(emissive("blue", [0.0, 0.0, 1.0], None));
        scene.objects.push(object_at(1, 1, Mat4::from_translation(vec3(0.3 * half_w, 0.0, -d))));
    }
    scene
}

/// Only emissive light: the HDR image is the materials' colours.
fn dark_look(dof: DofSettings) -> LookSettings {
    let mut look = LookSettings::default();
    look.lighting.ambient_intensity = 0.0;
    look.ssao.enabled = false;
    look.dof = dof;
    look
}

fn render(r: &mut Renderer, look: &LookSettings, view: DebugView) -> ViewData {
    let cam = camera();
    r.render_view_data(&FrameInput { camera: &cam, look, view }).expect("render")
}

/// Focus on `focal` with a short ramp: the far side is fully blurred 5 m behind it.
fn focus(focal: f32) -> DofSettings {
    DofSettings {
        enabled: true,
        dof_amount: 1.0,
        focal_depth_m: focal,
        no_blur_range_m: 1.0,
        max_blur_range_m: 5.0,
        near_enabled: false,
        max_blur_radius_px: 48.0,
        ..Default::default()
    }
}

fn off() -> DofSettings {
    DofSettings { enabled: false, ..Default::default() }
}

/// A renderer over `scene` and its image with DoF off (scene-linear HDR).
fn setup(gpu: &Gpu, scene: &Scene) -> (Renderer, ViewData) {
    let mut r = renderer(gpu, scene, W, H);
    let sharp = render(&mut r, &dark_look(off()), DebugView::Final);
    (r, sharp)
}

#[test]
fn gpu_coc_equals_the_formula_from_the_depth_map_at_every_pixel() {
    let gpu = gpu();
    // A floor seen at a grazing angle covers depths from ~1 m to the 200 m far plane (sky).
    let scene = floor_scene(400.0);
    let cam = Camera { eye: vec3(0.0, 1.5, 0.0), target: vec3(0.0, 0.6, -10.0), ..camera() };
    let mut r = renderer(&gpu, &scene, W, H);
    let far_only = DofSettings {
        focal_depth_m: 6.0,
        no_blur_range_m: 2.0,
        max_blur_range_m: 20.0,
        dof_amount: 0.8,
        ..Default::default()
    };
    let with_near = DofSettings {
        near_enabled: true,
        near_no_blur_range_m: 1.0,
        near_max_blur_range_m: 3.5,
        near_amount: 1.5,
        ..far_only.clone()
    };
    let steep = DofSettings {
        focal_depth_m: 30.0,
        no_blur_range_m: 0.0,
        max_blur_range_m: 0.5,
        dof_amount: 4.0,
        ..far_only.clone()
    };
    for (name, dof) in [("far only", far_only), ("near + far", with_near), ("steep", steep)] {
        let look = dark_look(dof.clone());
        let input = |view| FrameInput { camera: &cam, look: &look, view };
        let depth = r.render_view_data(&input(DebugView::Depth)).unwrap();
        let coc = r.render_view_data(&input(DebugView::Coc)).unwrap();
        let (mut worst, mut near_pixels, mut far_pixels, mut sharp_pixels) = (0.0f32, 0, 0, 0);
        for y in 0..H {
            for x in 0..W {
                let d = depth.at(x, y)[0];
                let expected = reference::coc(d, &dof);
                let got = coc.at(x, y);
                let error = (got[0] - expected).abs();
                assert!(
                    error <= 1.0 / 255.0,
                    "{name}: pixel {x},{y} at depth {d}: GPU CoC {} vs formula {expected}",
                    got[0]
                );
                worst = worst.max(error);
                let near = reference::near_coc(d, &dof) > reference::far_coc(d, &dof);
                assert_eq!(got[3] < 0.0, near && expected > 0.0, "{name}: pixel {x},{y}: near-field flag");
                match (expected > 0.0, near) {
                    (false, _) => sharp_pixels += 1,
                    (true, true) => near_pixels += 1,
                    (true, false) => far_pixels += 1,
                }
            }
        }
        println!(
            "{name}: max |GPU CoC - formula| = {worst:.2e} over {} pixels ({sharp_pixels} sharp, {far_pixels} far, {near_pixels} near)",
            W * H
        );
        assert!(far_pixels > 1000 && sharp_pixels > 1000, "{name}: the frame should hold sharp and blurred pixels");
    }
}

#[test]
fn sharp_pixels_in_a_sharp_neighbourhood_equal_the_image_without_dof() {
    let gpu = gpu();
    // The wall at 20 m is blurred, the quad at 5 m is in focus.
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, sharp) = setup(&gpu, &scene);
    let look = dark_look(focus(5.0));
    let dof = render(&mut r, &look, DebugView::Final);
    let levels = render(&mut r, &look, DebugView::DofLevels);
    let blurred = render(&mut r, &look, DebugView::CocBlurred);
    let coc = render(&mut r, &look, DebugView::Coc);
    let (mut checked, mut worst) = (0, 0.0f32);
    for y in 0..H {
        for x in 0..W {
            if coc.at(x, y)[0] != 0.0 || blurred.at(x, y)[0] != 0.0 {
                continue;
            }
            assert_eq!(
                levels.at(x, y)[0],
                0.0,
                "pixel {x},{y} is sharp in a sharp neighbourhood but blends a blur level"
            );
            for c in 0..3 {
                let diff = (dof.at(x, y)[c] - sharp.at(x, y)[c]).abs();
                worst = worst.max(diff);
                assert!(
                    diff <= 1e-6,
                    "pixel {x},{y} channel {c}: {} with DoF, {} without",
                    dof.at(x, y)[c],
                    sharp.at(x, y)[c]
                );
            }
            checked += 1;
        }
    }
    println!("{checked} sharp pixels in sharp neighbourhoods; max difference from the no-DoF image {worst:e}");
    assert!(checked > (W * H / 10) as usize, "only {checked} pixels were sharp with a sharp neighbourhood");
}

/// The quad's left edge on row `y`: the first x whose blue exceeds half in the no-DoF image.
fn left_edge(img: &ViewData, y: u32) -> u32 {
    (0..W).find(|&x| img.at(x, y)[2] > 0.5).expect("the quad crosses the row")
}

/// Red + green (the checker's signal).
fn rg(p: [f32; 4]) -> f32 {
    p[0] + p[1]
}

#[test]
fn a_sharp_object_over_a_blurred_background_keeps_a_sharp_edge() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, sharp) = setup(&gpu, &scene);
    let look = dark_look(focus(5.0));
    let dof = render(&mut r, &look, DebugView::Final);
    let coc = render(&mut r, &look, DebugView::Coc);
    // The wall is fully blurred, the quad sharp.
    assert_eq!(coc.at(4, H / 2)[0], 1.0);
    assert_eq!(coc.at(W / 2, H / 2)[0], 0.0);
    let (mut bleed_inside, mut worst_leak, mut widest_edge) = (0.0f32, 0.0f32, 0u32);
    for y in (H / 4 + 4)..(3 * H / 4 - 4) {
        let edge = left_edge(&sharp, y);
        // Inside the quad: exactly the sharp image (no background over it).
        for x in edge..edge + 20 {
            for c in 0..3 {
                bleed_inside = bleed_inside.max((dof.at(x, y)[c] - sharp.at(x, y)[c]).abs());
            }
        }
        // Edge width: pixels whose blue is between 10 % and 90 % of the quad's.
        let width =
            (edge.saturating_sub(20)..edge + 20).filter(|&x| (0.1..0.9).contains(&dof.at(x, y)[2])).count() as u32;
        widest_edge = widest_edge.max(width);
        // Sharp halo: the quad's blue leaking into the blurred wall next to it.
        for x in edge.saturating_sub(30)..edge {
            worst_leak = worst_leak.max(dof.at(x, y)[2]);
        }
    }
    // The wall is really blurred: the checker's contrast away from the quad drops.
    let contrast = |img: &ViewData| {
        let v: Vec<f32> =
            (2..40).flat_map(|x| (10..H - 10).map(move |y| (x, y))).map(|(x, y)| img.at(x, y)[0]).collect();
        let mean = v.iter().sum::<f32>() / v.len() as f32;
        (v.iter().map(|a| (a - mean) * (a - mean)).sum::<f32>() / v.len() as f32).sqrt()
    };
    let (c_sharp, c_dof) = (contrast(&sharp), contrast(&dof));
    println!(
        "sharp quad over blurred wall: background inside the quad {bleed_inside:e}, edge width (10-90 %) {widest_edge} px, \
         quad blue leaking onto the wall <= {:.3} % of the quad, wall checker std dev {c_sharp:.3} -> {c_dof:.3}",
        worst_leak * 100.0
    );
    assert!(bleed_inside <= 1e-6, "the blurred background bleeds {bleed_inside} over the sharp quad");
    assert_eq!(widest_edge, 0, "the sharp edge spreads over {widest_edge} px");
    assert!(
        worst_leak < 0.01,
        "the sharp quad leaks {:.2} % of its colour onto the blurred wall (a sharp halo)",
        worst_leak * 100.0
    );
    assert!(c_dof < 0.5 * c_sharp, "the wall should be blurred: checker std dev {c_sharp} -> {c_dof}");
}

#[test]
fn a_blurred_near_object_spreads_a_halo_over_the_sharp_region_behind_it() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, sharp) = setup(&gpu, &scene);
    // Focus on the wall; the quad 15 m in front is fully blurred by the near field.
    let dof = DofSettings {
        near_enabled: true,
        near_no_blur_range_m: 2.0,
        near_max_blur_range_m: 8.0,
        near_amount: 1.0,
        ..focus(20.0)
    };
    let look = dark_look(dof);
    let image = render(&mut r, &look, DebugView::Final);
    let coc = render(&mut r, &look, DebugView::Coc);
    let levels = render(&mut r, &look, DebugView::DofLevels);
    assert_eq!(coc.at(W / 2, H / 2)[0], 1.0, "the quad is fully blurred");
    assert_eq!(coc.at(4, H / 2)[0], 0.0, "the wall is sharp");
    let sigma3 = reference::level_sigmas_px(&look.dof, H)[2];
    let mut widths = Vec::new();
    for y in (H / 4 + 8)..(3 * H / 4 - 8) {
        let edge = left_edge(&sharp, y);
        // Halo: wall pixels (sharp, behind) that took on the quad's blue, walking outwards.
        let mut width = 0;
        let mut previous = f32::INFINITY;
        for x in (0..edge).rev() {
            let blue = image.at(x, y)[2];
            assert!(blue <= previous + 1e-3, "row {y}: the halo is not monotonic at x = {x} ({blue} after {previous})");
            previous = blue;
            if blue > 0.05 {
                width += 1;
                assert_eq!(levels.at(x, y)[2], 1.0, "halo pixel {x},{y} should be behind its neighbourhood");
            }
        }
        widths.push(width);
    }
    let (min, max) = (*widths.iter().min().unwrap(), *widths.iter().max().unwrap());
    println!(
        "blurred near quad over a sharp wall: halo (blue > 5 %) {min}..{max} px wide outside the silhouette (widest level sigma {sigma3:.1} px)"
    );
    assert!(min as f32 >= sigma3, "the halo is only {min} px wide");

    // The same wall behind the same quad, but the quad sharp and the wall blurred: the wall
    // does not spread over the quad (no halo from the region behind).
    let look = dark_look(focus(5.0));
    let image = render(&mut r, &look, DebugView::Final);
    let mut over_quad = 0.0f32;
    for y in (H / 4 + 8)..(3 * H / 4 - 8) {
        let edge = left_edge(&sharp, y);
        for x in edge..W - 1 {
            if sharp.at(x, y)[2] > 0.5 {
                over_quad = over_quad.max(rg(image.at(x, y)));
            }
        }
    }
    println!("blurred wall behind a sharp quad: wall colour over the quad {over_quad:e}");
    assert_eq!(over_quad, 0.0, "the blurred wall behind spreads over the sharp quad");
}

#[test]
fn a_blurred_near_object_over_a_blurred_background_has_a_soft_edge() {
    // The trap of near objects keeping hard edges over a blurry background: focus at 10 m,
    // the quad at 5 m (near field) and the wall at 20 m (far field) both fully blurred.
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, sharp) = setup(&gpu, &scene);
    let dof = DofSettings { near_enabled: true, near_no_blur_range_m: 1.0, near_max_blur_range_m: 4.0, ..focus(10.0) };
    let look = dark_look(dof.clone());
    let image = render(&mut r, &look, DebugView::Final);
    let coc = render(&mut r, &look, DebugView::Coc);
    assert_eq!(coc.at(W / 2, H / 2)[0], 1.0);
    assert_eq!(coc.at(4, H / 2)[0], 1.0);
    let sigma3 = reference::level_sigmas_px(&dof, H)[2];
    let mut widths = Vec::new();
    for y in (H / 4 + 8)..(3 * H / 4 - 8) {
        let edge = left_edge(&sharp, y);
        // Transition width: pixels whose blue is between 10 % and 90 % of the quad's.
        let width =
            (edge.saturating_sub(40)..edge + 40).filter(|&x| (0.1..0.9).contains(&image.at(x, y)[2])).count() as u32;
        widths.push(width);
    }
    let (min, max) = (*widths.iter().min().unwrap(), *widths.iter().max().unwrap());
    println!(
        "blurred near quad over a blurred wall: edge width (10-90 %) {min}..{max} px (0 without DoF; widest level sigma {sigma3:.1} px)"
    );
    assert!(min as f32 >= 1.5 * sigma3, "the near quad keeps a hard edge ({min} px) over the blurred wall");
}

/// Separable min and max of each channel over a (2r+1)^2 window.
fn local_range(img: &ViewData, r: i32) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
    let (w, h) = (img.width as i32, img.height as i32);
    let pass = |src: &[[f32; 3]], dx: i32, dy: i32, f: fn(f32, f32) -> f32| -> Vec<[f32; 3]> {
        let mut out = vec![[0.0; 3]; src.len()];
        for y in 0..h {
            for x in 0..w {
                let mut v = src[(y * w + x) as usize];
                for i in -r..=r {
                    let (sx, sy) = ((x + dx * i).clamp(0, w - 1), (y + dy * i).clamp(0, h - 1));
                    let s = src[(sy * w + sx) as usize];
                    for c in 0..3 {
                        v[c] = f(v[c], s[c]);
                    }
                }
                out[(y * w + x) as usize] = v;
            }
        }
        out
    };
    let rgb: Vec<[f32; 3]> = img.rgba.chunks(4).map(|p| [p[0], p[1], p[2]]).collect();
    let lo = pass(&pass(&rgb, 1, 0, f32::min), 0, 1, f32::min);
    let hi = pass(&pass(&rgb, 1, 0, f32::max), 0, 1, f32::max);
    (lo, hi)
}

#[test]
fn dof_never_leaves_the_local_range_of_the_source_so_no_dark_seams() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, sharp) = setup(&gpu, &scene);
    let near = DofSettings { near_enabled: true, near_no_blur_range_m: 2.0, near_max_blur_range_m: 8.0, ..focus(20.0) };
    let partly = DofSettings { max_blur_range_m: 40.0, ..focus(5.0) };
    // Focus between the two: both blurred, the quad by the near field.
    let both = DofSettings { near_enabled: true, near_no_blur_range_m: 1.0, near_max_blur_range_m: 4.0, ..focus(10.0) };
    for (name, dof) in [("far", focus(5.0)), ("near", near), ("gentle far", partly), ("near over far", both)] {
        let look = dark_look(dof.clone());
        let image = render(&mut r, &look, DebugView::Final);
        let sigma3 = reference::level_sigmas_px(&dof, H)[2];
        // Every tap of every level lies within 3 sigma (+ the 4x4 downsample and bilinear
        // upsample) of the pixel: the output is a convex combination of those pixels.
        let (lo, hi) = local_range(&sharp, (3.0 * sigma3).ceil() as i32 + 8);
        let mut worst = 0.0f32;
        for i in 0..(W * H) as usize {
            for c in 0..3 {
                let v = image.rgba[i * 4 + c];
                let below = lo[i][c] - v;
                let above = v - hi[i][c];
                worst = worst.max(below).max(above);
            }
        }
        println!("{name}: the DoF image leaves the local source range by at most {worst:e}");
        // FP16 rounding of the premultiplied levels.
        assert!(worst <= 2e-3, "{name}: a pixel leaves its neighbourhood's range by {worst} (a dark or bright seam)");
    }
}

#[test]
fn the_look_is_the_same_at_two_output_sizes() {
    let gpu = gpu();
    let scene = lookdev_renderer::scene::builtin::story();
    let cam = scene.default_camera();
    let focal = cam.eye.distance(cam.target);
    let look = LookSettings {
        dof: DofSettings {
            focal_depth_m: focal,
            no_blur_range_m: 0.3,
            max_blur_range_m: 4.0,
            near_enabled: true,
            near_no_blur_range_m: 0.5,
            near_max_blur_range_m: 2.5,
            max_blur_radius_px: 32.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut no_dof = look.clone();
    no_dof.dof.enabled = false;
    let frame = |w: u32, h: u32, look: &LookSettings| {
        let mut r = renderer(&gpu, &scene, w, h);
        r.render_view_data(&FrameInput { camera: &cam, look, view: DebugView::Final }).unwrap()
    };
    // The DoF's effect (image with DoF minus image without) at both sizes, the large one
    // box-filtered down; their mean absolute difference relative to the effect's size.
    let small_off = frame(W, H, &no_dof);
    let large_off = frame(W * 2, H * 2, &no_dof);
    let effect_difference = |small_look: &LookSettings, large_look: &LookSettings| {
        let small = frame(W, H, small_look);
        let large = frame(W * 2, H * 2, large_look);
        let (mut diff, mut size) = (0.0f64, 0.0f64);
        for y in 0..H {
            for x in 0..W {
                for c in 0..3 {
                    let mut down = 0.0;
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (lx, ly) = (2 * x + dx, 2 * y + dy);
                        down += (large.at(lx, ly)[c] - large_off.at(lx, ly)[c]) as f64 * 0.25;
                    }
                    let effect = (small.at(x, y)[c] - small_off.at(x, y)[c]) as f64;
                    diff += (effect - down).abs();
                    size += effect.abs();
                }
            }
        }
        diff / size
    };
    let same = effect_difference(&look, &look);
    // Control: what a blur fixed in pixels (not scaled with the height) would give.
    let mut fixed_px = look.clone();
    fixed_px.dof.max_blur_radius_px = look.dof.max_blur_radius_px * 0.5;
    let control = effect_difference(&look, &fixed_px);
    println!(
        "DoF effect at 256x192 vs 512x384 (box-filtered): differs by {:.1} % of its size; a blur fixed in pixels would differ by {:.1} %",
        same * 100.0,
        control * 100.0
    );
    assert!(same < 0.5 * control, "DoF looks different at another size: {same} (control {control})");
}

#[test]
fn each_parameter_moves_the_curve_as_documented() {
    let base = DofSettings {
        focal_depth_m: 10.0,
        no_blur_range_m: 2.0,
        max_blur_range_m: 8.0,
        dof_amount: 0.75,
        near_enabled: true,
        near_no_blur_range_m: 1.0,
        near_max_blur_range_m: 4.0,
        near_amount: 0.5,
        ..Default::default()
    };
    let depths: Vec<f32> = (0..4000).map(|i| i as f32 * 0.01).collect();
    // (what changes, the settings after, the sign the CoC may change by at every depth)
    let up = |f: fn(&mut DofSettings)| {
        let mut s = base.clone();
        f(&mut s);
        s
    };
    // (what changes, the settings after, the sign the CoC may change by, at depths in range).
    // A no-blur range pivots its ramp about the max-blur point (focal +- max-blur range,
    // amount): raising it lowers the CoC before that point and, unsaturated, raises it beyond.
    let all = 0.0..=f32::INFINITY;
    let cases: [(&str, DofSettings, f32, std::ops::RangeInclusive<f32>); 8] = [
        ("dof_amount up", up(|s| s.dof_amount = 1.5), 1.0, all.clone()),
        ("near_amount up", up(|s| s.near_amount = 1.0), 1.0, all.clone()),
        ("max_blur_range_m up", up(|s| s.max_blur_range_m = 12.0), -1.0, all.clone()),
        ("near_max_blur_range_m up", up(|s| s.near_max_blur_range_m = 6.0), -1.0, all.clone()),
        ("no_blur_range_m up, before max-blur", up(|s| s.no_blur_range_m = 3.0), -1.0, 0.0..=18.0),
        ("no_blur_range_m up, beyond max-blur", up(|s| s.no_blur_range_m = 3.0), 1.0, 18.0..=f32::INFINITY),
        (
            "near_no_blur_range_m up, behind near max-blur",
            up(|s| s.near_no_blur_range_m = 2.0),
            -1.0,
            6.0..=f32::INFINITY,
        ),
        ("near_no_blur_range_m up, in front of it", up(|s| s.near_no_blur_range_m = 2.0), 1.0, 0.0..=6.0),
    ];
    for (name, after, sign, range) in &cases {
        let mut moved = 0;
        for &d in depths.iter().filter(|d| range.contains(d)) {
            let delta = reference::coc(d, after) - reference::coc(d, &base);
            assert!(delta * sign >= -1e-6, "{name}: CoC at {d} m changed by {delta}");
            moved += (delta.abs() > 1e-6) as u32;
        }
        assert!(moved > 0, "{name}: the curve did not move");
    }
    // The pivots stay put.
    let s = up(|s| s.no_blur_range_m = 3.0);
    assert!((reference::coc(18.0, &s) - reference::coc(18.0, &base)).abs() < 1e-6);
    let s = up(|s| s.near_no_blur_range_m = 2.0);
    assert!((reference::coc(6.0, &s) - reference::coc(6.0, &base)).abs() < 1e-6);
    let farther = DofSettings { focal_depth_m: 12.0, ..base.clone() };
    // A farther focus moves both curves away from the camera: the far curve gives less blur
    // at every depth, the near curve more.
    for &d in &depths {
        let (far_before, far_after) = (reference::far_coc(d, &base), reference::far_coc(d, &farther));
        let (near_before, near_after) = (reference::near_coc(d, &base), reference::near_coc(d, &farther));
        assert!(far_after <= far_before + 1e-6, "a farther focus blurs more behind at {d} m");
        assert!(near_after >= near_before - 1e-6, "a farther focus blurs less in front at {d} m");
        assert_eq!(reference::coc(d, &farther), far_after.max(near_after));
    }
    // Documented points: sharp up to focal + no-blur, DofAmount at focal + max-blur, 1 beyond
    // max-blur / amount; the near side mirrored.
    let s = &base;
    assert_eq!(reference::coc(s.focal_depth_m + s.no_blur_range_m, s), 0.0);
    assert!((reference::coc(s.focal_depth_m + s.max_blur_range_m, s) - s.dof_amount).abs() < 1e-6);
    assert_eq!(reference::coc(s.focal_depth_m - s.near_no_blur_range_m, s), 0.0);
    assert!((reference::coc(s.focal_depth_m - s.near_max_blur_range_m, s) - s.near_amount).abs() < 1e-6);
    assert_eq!(reference::coc(s.focal_depth_m, s), 0.0);
    assert_eq!(
        reference::coc(1.0, &DofSettings { near_enabled: false, ..base.clone() }),
        0.0,
        "the talk's formula never blurs in front"
    );
}

#[test]
fn raising_dof_amount_never_lowers_any_pixels_coc() {
    let gpu = gpu();
    let scene = floor_scene(400.0);
    let cam = Camera { eye: vec3(0.0, 1.5, 0.0), target: vec3(0.0, 0.6, -10.0), ..camera() };
    let mut r = renderer(&gpu, &scene, W, H);
    let mut previous: Option<ViewData> = None;
    let mut raised = 0;
    for amount in [0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0] {
        let dof = DofSettings {
            focal_depth_m: 5.0,
            no_blur_range_m: 1.0,
            max_blur_range_m: 30.0,
            dof_amount: amount,
            near_enabled: true,
            near_amount: amount,
            near_no_blur_range_m: 0.5,
            near_max_blur_range_m: 3.0,
            ..Default::default()
        };
        let look = dark_look(dof);
        let coc = r.render_view_data(&FrameInput { camera: &cam, look: &look, view: DebugView::Coc }).unwrap();
        if let Some(prev) = &previous {
            for (i, (a, b)) in prev.rgba.chunks(4).zip(coc.rgba.chunks(4)).enumerate() {
                assert!(b[0] >= a[0], "pixel {i}: CoC fell from {} to {} when DofAmount rose to {amount}", a[0], b[0]);
                raised += (b[0] > a[0]) as usize;
            }
        } else {
            assert!(coc.rgba.chunks(4).all(|p| p[0] == 0.0), "DofAmount 0 blurs nothing");
        }
        previous = Some(coc);
    }
    println!("{raised} pixel steps raised their CoC; none lowered it");
    assert!(raised > 10000);
}

#[test]
fn bad_dof_values_in_a_preset_file_name_the_field() {
    let dir = std::env::temp_dir().join(format!("lookdev-dof-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.look.ron");
    let mut look = LookSettings::default();
    look.dof.no_blur_range_m = 3.0;
    look.dof.max_blur_range_m = 2.0;
    let text = look.to_ron_string();
    std::fs::write(&path, &text).unwrap();
    let err = LookSettings::load(&path).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    let line = text.lines().position(|l| l.contains("max_blur_range_m: 2.0") && !l.contains("near")).unwrap() + 1;
    let col = text.lines().nth(line - 1).unwrap().find("2.0").unwrap() + 1;
    assert_eq!(
        msg,
        format!(
            "{}:{line}:{col}: dof.max_blur_range_m = 2 must be greater than dof.no_blur_range_m = 3 (the blur ramps up between the two, from sharp to full)",
            path.display()
        )
    );
    // Out of range, NaN, unknown and missing fields.
    let cases = [
        (
            text.replace("max_blur_range_m: 2.0", "max_blur_range_m: 9.0")
                .replace("focal_depth_m: 36.0", "focal_depth_m: -1.0"),
            "dof.focal_depth_m = -1 is outside its range 0 to 10000 (m)",
        ),
        (
            text.replace("max_blur_range_m: 2.0", "max_blur_range_m: 9.0")
                .replace("dof_amount: 1.0", "dof_amount: NaN"),
            "dof.dof_amount = NaN is outside its range",
        ),
        (
            text.replace("near_enabled:", "near_enable:"),
            "unknown field `near_enable` in `dof`; did you mean `near_enabled`?",
        ),
    ];
    for (text, expected) in cases {
        let err = LookSettings::from_ron_str(&text, "bad.look.ron").unwrap_err();
        let msg = err.to_string();
        println!("{msg}");
        assert!(msg.starts_with("bad.look.ron:"), "{msg}");
        assert!(err.location().and_then(|l| l.pos).is_some(), "{msg}");
        assert!(msg.contains(expected), "{msg}");
        if let SettingsError::Invalid { issues } = &err {
            assert!(issues[0].issue.path.starts_with("dof."), "{msg}");
        }
    }
    // A missing field takes its default, with a warning naming it.
    let fixed = text.replace("max_blur_range_m: 2.0", "max_blur_range_m: 9.0");
    let missing: String =
        fixed.lines().filter(|l| !l.contains("max_blur_radius_px")).map(|l| format!("{l}\n")).collect();
    let loaded = LookSettings::parse(&missing, "bad.look.ron").unwrap();
    assert_eq!(loaded.value.dof.max_blur_radius_px, DofSettings::MAX_BLUR_RADIUS_PX.default);
    assert!(
        loaded.warnings[0].contains("`dof.max_blur_radius_px` is missing; it takes its default 20"),
        "{:?}",
        loaded.warnings
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn debug_views_hold_the_documented_data() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, _) = setup(&gpu, &scene);
    let look = dark_look(focus(5.0));
    let depth = render(&mut r, &look, DebugView::Depth);
    let coc = render(&mut r, &look, DebugView::Coc);
    let coc_blurred = render(&mut r, &look, DebugView::CocBlurred);
    let depth_blurred = render(&mut r, &look, DebugView::DepthBlurred);
    let levels = render(&mut r, &look, DebugView::DofLevels);
    let mut followed = 0;
    for y in 0..H {
        for x in 0..W {
            let d = depth.at(x, y)[0];
            let (c, bc, bd, l) = (coc.at(x, y)[0], coc_blurred.at(x, y)[0], depth_blurred.at(x, y)[0], levels.at(x, y));
            assert!((0.0..=1.0).contains(&bc), "coc-blurred {bc} at {x},{y}");
            assert!((4.9..=20.1).contains(&bd), "depth-blurred {bd} m at {x},{y} lies between the two surfaces");
            // dof-levels = the reference depth-ordering rule over the other views' data.
            let behind = reference::is_behind(d, bd);
            let expected = reference::effective_coc(c, d, bc, bd);
            assert_eq!(l[2], if behind { 1.0 } else { 0.0 }, "behind flag at {x},{y}");
            assert!((l[1] - expected).abs() < 1e-6, "effective CoC at {x},{y}: {} vs {expected}", l[1]);
            assert!((l[0] - 3.0 * expected).abs() < 1e-5, "blend position at {x},{y}");
            followed += (l[0] > 0.0) as u32;
        }
    }
    assert!(followed > 1000);
    // Off: the DoF views are 0, and `final` is the plain HDR image.
    let look = dark_look(off());
    for view in [DebugView::Coc, DebugView::CocBlurred, DebugView::DepthBlurred, DebugView::DofLevels] {
        assert!(render(&mut r, &look, view).rgba.chunks(4).all(|p| p[0] == 0.0), "{view} with DoF off");
    }
}

#[test]
fn focus_tools_read_back_the_depth_under_a_pixel_and_a_histogram() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let (mut r, _) = setup(&gpu, &scene);
    let depth = render(&mut r, &dark_look(off()), DebugView::Depth);
    for (x, y) in [(W / 2, H / 2), (4, 4), (W - 1, H - 1), (0, H / 2)] {
        assert_eq!(r.depth_at_pixel(x, y).unwrap(), Some(depth.at(x, y)[0]), "pixel {x},{y}");
    }
    assert_eq!(r.depth_at_pixel(W, 0).unwrap(), None);
    let quad = r.depth_at_pixel(W / 2, H / 2).unwrap().unwrap();
    assert!((quad - 5.0).abs() < 1e-3, "{quad}");
    let histogram = r.depth_histogram(40, 40.0).unwrap();
    assert_eq!(histogram.iter().sum::<u32>(), W * H, "every pixel is the quad or the wall");
    let mut expected = vec![0u32; 40];
    for p in depth.rgba.chunks(4) {
        expected[((p[0] / 40.0 * 40.0) as usize).min(39)] += 1;
    }
    assert_eq!(histogram, expected);
    assert_eq!(histogram.iter().filter(|&&n| n > 0).count(), 2, "two surfaces: {histogram:?}");
    // Sky does not count.
    let mut sky = renderer(&gpu, &edge_scene(20.0, None), W, H);
    assert_eq!(sky.depth_at_pixel(0, 0).unwrap(), None, "no frame yet");
    let up = Camera { target: vec3(0.0, 10.0, 0.0), up: Vec3::Z, ..camera() };
    let look = dark_look(off());
    sky.render_view_data(&FrameInput { camera: &up, look: &look, view: DebugView::Depth }).unwrap();
    assert_eq!(sky.depth_at_pixel(W / 2, H / 2).unwrap(), None);
    assert_eq!(sky.depth_histogram(8, 1000.0).unwrap().iter().sum::<u32>(), 0);
    assert_eq!(sky.read_depth().unwrap().len(), (W * H) as usize);
}

#[test]
fn the_bench_times_the_dof_passes_separately() {
    let gpu = gpu();
    let scene = edge_scene(20.0, Some(5.0));
    let mut r = renderer(&gpu, &scene, W, H);
    assert!(r.can_profile(), "the test adapter ({}) has no timestamp queries", gpu.adapter_description());
    r.set_profiling(true);
    let cam = camera();
    let look = dark_look(focus(5.0));
    r.render(&FrameInput { camera: &cam, look: &look, view: DebugView::Final });
    let labels: Vec<&str> = r.last_timings().iter().map(|t| t.label).collect();
    println!("{:?}", r.last_timings());
    for label in DofPass::LABELS {
        assert!(labels.contains(&label), "{label} missing from {labels:?}");
    }
    let lights = labels.iter().position(|l| *l == LightsPass::LABEL).unwrap();
    let composite = labels.iter().position(|l| *l == DofPass::COMPOSITE).unwrap();
    assert!(lights < composite, "DoF runs after the light volumes: {labels:?}");
    // For the final image the composite tone-maps into the output itself: no separate pass.
    assert!(!labels.contains(&TonemapPass::LABEL), "the tone mapping is folded into the DoF composite: {labels:?}");
    r.render(&FrameInput { camera: &cam, look: &look, view: DebugView::Coc });
    let labels: Vec<&str> = r.last_timings().iter().map(|t| t.label).collect();
    let composite = labels.iter().position(|l| *l == DofPass::COMPOSITE).unwrap();
    let debug = labels.iter().position(|l| *l == DebugViewPass::LABEL).unwrap();
    assert!(composite < debug, "debug views read the DoF result: {labels:?}");
    let look = dark_look(off());
    r.render(&FrameInput { camera: &cam, look: &look, view: DebugView::Final });
    assert!(r.last_timings().iter().all(|t| !t.label.starts_with("dof")), "DoF off runs no DoF pass");
}
