//! Two Khronos glTF sample models (assets/models/, see its README for their authors and
//! licences) under the flat ambient, the synthetic studio HDRI and the procedural sky, against
//! goldens (issue 31's "goldens on glTF sample models"; the two generated models of
//! tests/tests/environment.rs are others): the DamagedHelmet's metal and visor and the
//! WaterBottle's painted metal reflect the environment.
//!
//! Tolerance: at most 0.5 % of the pixels may differ by more than 6/255 in a channel, the
//! goldens' rule elsewhere (lavapipe's rasteriser and its texture filtering are exact
//! between runs; the slack covers another Mesa's rounding). Each golden differs from the
//! flat ambient's picture of the same model, so an environment that lit nothing fails.

use std::sync::Arc;

use glam::Vec3;
use lookdev_renderer::environment::studio_panorama;
use lookdev_renderer::settings::{EnvironmentSource, LookSettings};
use lookdev_renderer::{Camera, DebugView, FrameInput};
use lookdev_tests::*;

const SIZE: u32 = 256;

fn model(name: &str) -> lookdev_renderer::Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models").join(name);
    lookdev::scene_loading::load_scene(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}"))
}

fn camera(eye: Vec3) -> Camera {
    Camera { eye, target: Vec3::ZERO, up: Vec3::Y, fov_y_rad: 40f32.to_radians(), near_m: 0.05, far_m: 50.0 }
}

/// Renders `scene` under each environment, checks each golden `{name}-{environment}`, and
/// that each environment changes the flat ambient's picture.
fn check_under_environments(name: &str, scene: &lookdev_renderer::Scene, camera: &Camera) {
    let gpu = gpu();
    let mut r = renderer(&gpu, scene, SIZE, SIZE);
    r.set_environment_image(Some(Arc::new(studio_panorama(512, 256))));
    let mut flat = None;
    for (environment, source) in
        [("flat", EnvironmentSource::Flat), ("studio", EnvironmentSource::Hdri), ("sky", EnvironmentSource::Sky)]
    {
        let mut look = LookSettings::default();
        look.environment.source = source;
        look.dof.enabled = false;
        let rgba = r.render_rgba8(&FrameInput { camera, look: &look, view: DebugView::Final }).unwrap();
        check_golden(&format!("{name}-{environment}"), SIZE, SIZE, &rgba, 6, 0.005);
        match &flat {
            None => flat = Some(rgba),
            Some(flat) => {
                let changed = differing_bytes(flat, &rgba);
                assert!(changed > (SIZE * SIZE) as usize, "{name}: the {environment} lights it ({changed} bytes)");
            }
        }
    }
}

#[test]
fn the_damaged_helmet_under_the_flat_ambient_an_hdri_and_the_sky() {
    let scene = model("DamagedHelmet.glb");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    check_under_environments("damaged-helmet", &scene, &camera(Vec3::new(0.6, 0.3, 3.0)));
}

#[test]
fn the_water_bottle_under_the_flat_ambient_an_hdri_and_the_sky() {
    // 0.11 m wide and 0.26 m tall: the camera 0.43 m away frames it.
    let scene = model("WaterBottle.glb");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    check_under_environments("water-bottle", &scene, &camera(Vec3::new(0.1, 0.04, 0.42)));
}
