//! Golden images of both built-in scenes: the final image and two debug views each, at
//! 256x256 on lavapipe. Tolerance: a pixel passes when every channel is within 6/255 of the
//! golden; at most 0.5% of pixels may fail (rasterisation and float differences between
//! drivers). On failure `-actual` and `-diff` PNGs are written next to the goldens in
//! tests/golden/; `LOOKDEV_BLESS=1 cargo test -p lookdev-tests --test golden` re-blesses.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::{DebugView, FrameInput, LookSettings};
use lookdev_tests::{check_golden, gpu, renderer};

const SIZE: u32 = 256;
const PIXEL_TOLERANCE: u8 = 6;
const MAX_FRACTION: f64 = 0.005;

fn golden_scene(name: &str, views: &[DebugView]) {
    let gpu = gpu();
    let scene = builtin::by_name(name).unwrap();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let mut r = renderer(&gpu, &scene, SIZE, SIZE);
    for &view in views {
        let rgba = r.render_rgba8(&FrameInput { camera: &camera, look: &look, view }).unwrap();
        check_golden(&format!("{name}-{view}"), SIZE, SIZE, &rgba, PIXEL_TOLERANCE, MAX_FRACTION);
    }
}

#[test]
fn game_scene_matches_its_goldens() {
    golden_scene("game", &[DebugView::Final, DebugView::Heatmap, DebugView::Normals, DebugView::Ssao]);
}

#[test]
fn story_scene_matches_its_goldens() {
    golden_scene("story", &[DebugView::Final, DebugView::Heatmap, DebugView::Depth, DebugView::Ssao]);
}
