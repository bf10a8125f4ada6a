//! Resuming a frame at a later stage over the last frame's targets
//! (`Renderer::render_from`, which the A/B wipe uses) gives exactly the pixels of a whole
//! frame of that look, at every stage it allows; `resume_stage` refuses what would differ.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::settings::Stage;
use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer};
use lookdev_tests::{gpu, renderer};

#[test]
fn resumed_frames_equal_whole_frames() {
    let gpu = gpu();
    let a = LookSettings::default();
    let post = {
        let mut b = a.clone();
        b.tonemap.exposure_ev = 1.5;
        b.grading.saturation = 0.6;
        b.dof.focal_depth_m = 2.0;
        b.dof.max_blur_range_m = 8.0;
        b
    };
    let lighting = {
        let mut b = post.clone();
        b.lighting.sun_intensity = 2.0;
        b.lighting.ambient_intensity = 0.8;
        b
    };
    let ssao = {
        let mut b = lighting.clone();
        b.ssao.wide_radius_m = 2.5;
        b.ssao.strength = 0.6;
        b
    };
    assert_eq!(Renderer::resume_stage(&a, &post), Some(Stage::Dof));
    assert_eq!(Renderer::resume_stage(&a, &lighting), Some(Stage::Lighting));
    assert_eq!(Renderer::resume_stage(&a, &ssao), Some(Stage::Ssao));
    let mut no_ssao = a.clone();
    no_ssao.ssao.enabled = false;
    assert_eq!(Renderer::resume_stage(&a, &no_ssao), None, "SSAO on in one look and off in the other");
    let mut shadows = a.clone();
    shadows.lighting.shadow_map_size = 1024;
    assert_eq!(Renderer::resume_stage(&a, &shadows), None, "shadow maps are before the resumable stages");

    // The story and game scenes as built, and the game scene with every transparency
    // writing the depth map (the resume must restore the opaque depth they overwrite).
    for scene_name in ["story", "game", "game with depth-writing transparencies"] {
        let mut scene = builtin::by_name(scene_name.split(' ').next().unwrap()).unwrap();
        if scene_name.contains("depth-writing") {
            let mut n = 0;
            for m in &mut scene.materials {
                if m.alpha_mode == lookdev_renderer::scene::AlphaMode::Blend {
                    m.writes_depth_map = true;
                    n += 1;
                }
            }
            assert!(n > 0, "the game scene has transparencies");
        }
        let camera = scene.default_camera();
        for (b, name) in [(&post, "post"), (&lighting, "lighting"), (&ssao, "ssao")] {
            let stage = Renderer::resume_stage(&a, b).unwrap();
            for view in [DebugView::Final, DebugView::Ssao] {
                let whole = renderer(&gpu, &scene, 256, 128)
                    .render_rgba8(&FrameInput { camera: &camera, look: b, view })
                    .unwrap();
                let mut resumed = renderer(&gpu, &scene, 256, 128);
                resumed.render(&FrameInput { camera: &camera, look: &a, view });
                resumed.render_from(stage, &FrameInput { camera: &camera, look: b, view });
                let got =
                    lookdev_renderer::gpu::read_texture(&gpu.device, &gpu.queue, resumed.output_texture()).unwrap();
                let differing = whole.iter().zip(&got).filter(|(x, y)| x != y).count();
                assert_eq!(differing, 0, "{scene_name} {name} {view:?}: {differing} bytes differ from a whole frame");
                // And back to A.
                resumed.render_from(stage, &FrameInput { camera: &camera, look: &a, view });
                let back =
                    lookdev_renderer::gpu::read_texture(&gpu.device, &gpu.queue, resumed.output_texture()).unwrap();
                let a_whole = renderer(&gpu, &scene, 256, 128)
                    .render_rgba8(&FrameInput { camera: &camera, look: &a, view })
                    .unwrap();
                assert!(
                    back == a_whole,
                    "{scene_name} {name} {view:?}: resuming back to A differs from a whole frame of A"
                );
            }
        }
    }
}
