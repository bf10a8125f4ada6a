//! Golden images of both built-in scenes: the final image and debug views each (the default
//! look for both, and a story shot with depth of field focused on its subject), at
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
    golden_scene_with(name, name, &LookSettings::default(), views);
}

/// Goldens `{prefix}-{view}` of scene `name` under `look`.
fn golden_scene_with(name: &str, prefix: &str, look: &LookSettings, views: &[DebugView]) {
    let gpu = gpu();
    let scene = builtin::by_name(name).unwrap();
    let camera = scene.default_camera();
    let mut r = renderer(&gpu, &scene, SIZE, SIZE);
    for &view in views {
        let rgba = r.render_rgba8(&FrameInput { camera: &camera, look, view }).unwrap();
        check_golden(&format!("{prefix}-{view}"), SIZE, SIZE, &rgba, PIXEL_TOLERANCE, MAX_FRACTION);
    }
}

#[test]
fn game_scene_matches_its_goldens() {
    golden_scene(
        "game",
        &[
            DebugView::Final,
            DebugView::Heatmap,
            DebugView::Normals,
            DebugView::Ssao,
            DebugView::Coc,
            DebugView::TranslucentShadow,
        ],
    );
}

#[test]
fn story_scene_matches_its_goldens() {
    golden_scene(
        "story",
        &[DebugView::Final, DebugView::Heatmap, DebugView::Depth, DebugView::Ssao, DebugView::TranslucentShadow],
    );
}

/// The default look keeps the story room sharp (its focus suits the game scene), so its
/// depth-of-field goldens use a story-shot look: focus on the camera target (the pillar),
/// the back of the room blurred, and the near field on for the torus and box in front.
#[test]
fn story_scene_with_a_focused_shot_matches_its_dof_goldens() {
    let scene = builtin::story();
    let camera = scene.default_camera();
    let dof = lookdev_renderer::settings::DofSettings {
        focal_depth_m: camera.eye.distance(camera.target),
        no_blur_range_m: 0.3,
        max_blur_range_m: 4.0,
        near_enabled: true,
        near_no_blur_range_m: 0.6,
        near_max_blur_range_m: 2.5,
        max_blur_radius_px: 24.0,
        ..Default::default()
    };
    let look = LookSettings { dof, ..Default::default() };
    golden_scene_with("story", "story-dof", &look, &[DebugView::Final, DebugView::Coc, DebugView::DofLevels]);
}
