//! The forward reference path (`RenderPath::Forward`, `--path forward`) gives the deferred
//! path's picture: same scenes, same looks, compared pixel by pixel in sRGB. The deferred
//! path stores the surface in the G-buffer's 8-bit albedo/specular and 16-bit normal
//! targets, the forward path evaluates it at full precision, so they differ by quantisation
//! only: a mean difference under 1 sRGB level and under 0.2 % of pixels off by more than 6
//! levels (measured: 0.35, 0.18 and 0.51 levels; 0 to 0.002 % over 6). It also checks that the forward
//! path really lights with the local lights (not the sun alone) and times its own pass, and
//! that SSAO applied to the lights ("ambient and lights") darkens the local lights the same
//! way on both paths (the deferred light volumes take it from HDR alpha through their blend).

use lookdev_renderer::passes::forward::ForwardPass;
use lookdev_renderer::scene::builtin;
use lookdev_renderer::settings::AoApply;
use lookdev_renderer::{DebugView, FrameInput, LookSettings, RenderPath, Renderer, Scene};
use lookdev_tests::{gpu, renderer};

const W: u32 = 256;
const H: u32 = 256;

/// Mean absolute difference per channel (sRGB levels) and the fraction of pixels whose
/// largest channel difference exceeds `levels`.
fn difference(a: &[u8], b: &[u8], levels: u8) -> (f64, f64) {
    let mut sum = 0u64;
    let mut over = 0usize;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3).map(|c| pa[c].abs_diff(pb[c])).max().unwrap();
        sum += (0..3).map(|c| pa[c].abs_diff(pb[c]) as u64).sum::<u64>();
        over += usize::from(d > levels);
    }
    let pixels = a.len() / 4;
    (sum as f64 / (pixels * 3) as f64, over as f64 / pixels as f64)
}

/// The deferred and forward pictures agree to quantisation: a mean difference under 1 sRGB
/// level and under 0.2 % of pixels off by more than 6.
fn assert_same_picture(name: &str, deferred: &[u8], forward: &[u8]) {
    let (mean, over) = difference(deferred, forward, 6);
    println!("{name}: mean {mean:.3} levels, {:.3} % of pixels over 6 levels", over * 100.0);
    assert!(mean < 1.0, "{name}: forward differs from deferred by {mean:.3} sRGB levels on average");
    assert!(over < 0.002, "{name}: {:.3} % of pixels differ by more than 6 sRGB levels", over * 100.0);
}

fn render(r: &mut Renderer, scene: &Scene, look: &LookSettings, path: RenderPath) -> Vec<u8> {
    r.set_path(path);
    let camera = scene.camera.unwrap();
    r.render_rgba8(&FrameInput { camera: &camera, look, view: DebugView::Final }).expect("read back")
}

#[test]
fn forward_and_deferred_give_the_same_picture() {
    let gpu = gpu();
    let mut no_effects = LookSettings::default();
    no_effects.ssao.enabled = false;
    no_effects.dof.enabled = false;
    let cases = [
        ("game", builtin::game(), LookSettings::default()),
        ("story", builtin::story(), LookSettings::default()),
        ("arena 60 props, 64 lights", builtin::game_arena(60, 64), no_effects),
    ];
    for (name, scene, look) in cases {
        let mut r = renderer(&gpu, &scene, W, H);
        let deferred = render(&mut r, &scene, &look, RenderPath::Deferred);
        let forward = render(&mut r, &scene, &look, RenderPath::Forward);
        assert_same_picture(name, &deferred, &forward);
        // Back to deferred: the path switch leaves nothing behind.
        assert_eq!(render(&mut r, &scene, &look, RenderPath::Deferred), deferred, "{name}: deferred again");
    }
}

/// Sum over the picture of the sRGB levels of `a` above `b`, and the largest level by which
/// any channel of `b` exceeds `a`.
fn brighter_by(a: &[u8], b: &[u8]) -> (u64, u8) {
    let above = a.iter().zip(b).map(|(x, y)| x.saturating_sub(*y) as u64).sum();
    let below = a.iter().zip(b).map(|(x, y)| y.saturating_sub(*x)).max().unwrap_or(0);
    (above, below)
}

#[test]
fn ssao_on_the_local_lights_darkens_them_the_same_on_both_paths() {
    let gpu = gpu();
    let scene = builtin::game_arena(60, 64);
    // The local lights alone (no sun, no ambient light, so AO on the ambient term changes
    // nothing), bright, with a strong AO term.
    let mut ambient_only = LookSettings::default();
    ambient_only.dof.enabled = false;
    ambient_only.lighting.sun_intensity = 0.0;
    ambient_only.lighting.ambient_intensity = 0.0;
    ambient_only.lighting.local_light_intensity = 4.0;
    ambient_only.ssao.strength = 1.0;
    let mut on_lights = ambient_only.clone();
    on_lights.ssao.apply = AoApply::AmbientAndLights;
    let mut r = renderer(&gpu, &scene, W, H);
    let deferred = render(&mut r, &scene, &on_lights, RenderPath::Deferred);
    let forward = render(&mut r, &scene, &on_lights, RenderPath::Forward);
    assert_same_picture("AO on the lights", &deferred, &forward);
    for path in [RenderPath::Deferred, RenderPath::Forward] {
        let with_ao = if path == RenderPath::Deferred { deferred.clone() } else { forward.clone() };
        let without = render(&mut r, &scene, &ambient_only, path);
        let (darkened, brightened) = brighter_by(&without, &with_ao);
        let pixels = (W * H) as u64;
        println!(
            "{path:?}: AO on the lights takes {darkened} levels off the picture ({} per pixel)",
            darkened as f64 / pixels as f64
        );
        assert!(brightened <= 1, "{path:?}: AO on the lights never brightens a pixel (found +{brightened} levels)");
        // Measured: 2769 levels on the deferred path; 0 when the light volumes ignore the term.
        assert!(
            darkened > 1000,
            "{path:?}: AO on the lights darkens the lit surfaces near occluders ({darkened} levels in all)"
        );
    }
}

#[test]
fn the_forward_path_lights_with_the_local_lights_and_is_timed() {
    let gpu = gpu();
    let mut look = LookSettings::default();
    look.ssao.enabled = false;
    look.dof.enabled = false;
    look.lighting.sun_intensity = 0.0;
    let lit = builtin::game_arena(10, 64);
    let mut dark = lit.clone();
    dark.lights.clear();
    let mut r = renderer(&gpu, &lit, W, H);
    let with_lights = render(&mut r, &lit, &look, RenderPath::Forward);
    r.set_scene(&dark);
    let without = render(&mut r, &dark, &look, RenderPath::Forward);
    let (mean, _) = difference(&with_lights, &without, 6);
    assert!(mean > 1.0, "64 point lights brighten the forward frame (mean difference {mean:.3} levels)");

    r.set_scene(&lit);
    r.set_profiling(true);
    assert!(r.can_profile(), "the test adapter has timestamp queries");
    render(&mut r, &lit, &look, RenderPath::Forward);
    let labels: Vec<&str> = r.last_timings().iter().map(|t| t.label).collect();
    assert!(labels.contains(&ForwardPass::LABEL), "the forward pass is timed: {labels:?}");
    assert!(!labels.contains(&"light volumes"), "no light volumes on the forward path: {labels:?}");
}
