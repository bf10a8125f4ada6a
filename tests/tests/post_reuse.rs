//! Re-running only depth of field and tone mapping over the last frame's targets
//! (`Renderer::render_post`, which the A/B wipe uses) gives exactly the pixels of a full
//! frame of that look, and `post_reusable` allows it only when nothing earlier changed.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer};
use lookdev_tests::{gpu, renderer};

#[test]
fn post_only_frames_equal_full_frames() {
    let gpu = gpu();
    let scene = builtin::by_name("story").unwrap();
    let camera = scene.default_camera();
    let a = LookSettings::default();
    let mut b = a.clone();
    b.tonemap.exposure_ev = 1.5;
    b.grading.saturation = 0.6;
    b.dof.focal_depth_m = 2.0;
    b.dof.max_blur_range_m = 8.0;
    assert!(Renderer::post_reusable(&a, &b));
    let mut lit = b.clone();
    lit.lighting.sun_intensity = 2.0;
    assert!(!Renderer::post_reusable(&a, &lit), "a lighting change needs the scene passes");

    for view in [DebugView::Final, DebugView::Coc] {
        let mut full = renderer(&gpu, &scene, 256, 128);
        let expected = full.render_rgba8(&FrameInput { camera: &camera, look: &b, view }).unwrap();
        let mut reused = renderer(&gpu, &scene, 256, 128);
        reused.render(&FrameInput { camera: &camera, look: &a, view });
        reused.render_post(&FrameInput { camera: &camera, look: &b, view });
        let got = lookdev_renderer::gpu::read_texture(&gpu.device, &gpu.queue, reused.output_texture()).unwrap();
        let differing = expected.iter().zip(&got).filter(|(x, y)| x != y).count();
        assert_eq!(differing, 0, "{view:?}: {differing} bytes differ between the post-only and the full frame");
        // And back to A: the same as a full frame of A.
        reused.render_post(&FrameInput { camera: &camera, look: &a, view });
        let back = lookdev_renderer::gpu::read_texture(&gpu.device, &gpu.queue, reused.output_texture()).unwrap();
        let a_full =
            renderer(&gpu, &scene, 256, 128).render_rgba8(&FrameInput { camera: &camera, look: &a, view }).unwrap();
        assert!(back == a_full, "{view:?}: post-only back to A differs from a full frame of A");
    }
}
