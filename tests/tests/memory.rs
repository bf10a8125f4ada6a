//! Memory over long runs (issue 12): a renderer that draws the same frame again and again,
//! or is resized again and again, must not grow. Resident memory is read from
//! /proc/self/statm after a warm-up, after N frames and after 2N; the second half may add at
//! most 8 MB (the allocator's and the driver's noise; the leak this caught was ~1.9 MB a
//! frame, in Mesa 22's lavapipe, with the one-shader transparent pass). The editor gets the
//! same through egui_kittest: 1,000 re-rendered frames and 200 window resizes. One test
//! function, so nothing else runs in this process while it measures.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::{DebugView, FrameInput, LookSettings};

fn rss_mb() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: f64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096.0 / (1024.0 * 1024.0)
}

#[test]
fn rendering_and_resizing_for_long_keep_memory_flat() {
    let gpu = lookdev_tests::gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let mut r = lookdev_tests::renderer(&gpu, &scene, 64, 64);
    // Whole frames, every pass each time (the renderer would otherwise re-run only the view).
    r.set_reuse(false);
    let frames = |r: &mut lookdev_renderer::Renderer, n: usize| {
        for _ in 0..n {
            // As the editor re-renders: the shadow maps stay cached (the leak was not there).
            r.render(&input);
        }
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    };
    const N: usize = 300;
    frames(&mut r, 100);
    let warm = rss_mb();
    frames(&mut r, N);
    let at_n = rss_mb();
    frames(&mut r, N);
    let at_2n = rss_mb();
    println!("re-rendering: {warm:.1} MB warm, {at_n:.1} MB after {N} frames, {at_2n:.1} MB after {}", 2 * N);
    assert!(at_2n - at_n < 8.0, "{N} more frames grew memory by {:.1} MB", at_2n - at_n);
    // 200 resizes, each followed by a frame (what dragging the editor's window does).
    let resize = |r: &mut lookdev_renderer::Renderer, n: usize| {
        for k in 0..n {
            r.resize(64 + 64 * (k % 3) as u32, 64 + 16 * (k % 5) as u32);
            r.render(&input);
        }
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    };
    resize(&mut r, 100);
    let at_100 = rss_mb();
    resize(&mut r, 100);
    let at_200 = rss_mb();
    println!("resizing: {at_100:.1} MB after 100 resizes, {at_200:.1} MB after 200");
    assert!(at_200 - at_100 < 8.0, "100 more resizes grew memory by {:.1} MB", at_200 - at_100);
    assert!(lookdev_renderer::gpu::take_uncaptured_errors().is_empty(), "no GPU error on the way");
    drop(r);
    editor_runs_long(&gpu);
}

/// The editor on the story scene, re-rendering every frame (the sun's intensity changes
/// each time), then with its window resized every frame.
fn editor_runs_long(gpu: &lookdev_renderer::Gpu) {
    use egui::Vec2;
    use lookdev::editor::EditorApp;
    use lookdev_renderer::settings::ParamValue;
    let _ = gpu;
    let state_dir = lookdev_tests::editor::state_dir("memory");
    let mut harness = lookdev_tests::editor::story_editor(Vec2::new(768.0, 640.0), &state_dir);
    let mut edits = 0usize;
    let mut frames = |harness: &mut egui_kittest::Harness<'_, EditorApp>, n: usize| {
        for _ in 0..n {
            edits += 1;
            let state = &mut harness.state_mut().state;
            // A lighting edit: lighting, transparencies, DoF and tone mapping re-run.
            let sun = if edits.is_multiple_of(2) { 3.0 } else { 2.5 };
            state.session.set_param("lighting.sun_intensity", ParamValue::Float(sun));
            state.session.end_gesture();
            harness.step();
        }
    };
    let rendered_at_start = harness.state().state.frames_rendered;
    frames(&mut harness, 100);
    let warm = rss_mb();
    frames(&mut harness, 450);
    let at_n = rss_mb();
    frames(&mut harness, 450);
    let at_2n = rss_mb();
    let rendered = harness.state().state.frames_rendered - rendered_at_start;
    println!(
        "editor: {warm:.1} MB warm, {at_n:.1} MB after 450 frames, {at_2n:.1} MB after 450 more ({rendered} rendered)"
    );
    assert!(rendered >= 1000, "every frame re-rendered: {rendered}");
    assert!(at_2n - at_n < 8.0, "450 more editor frames grew memory by {:.1} MB", at_2n - at_n);
    let resize = |harness: &mut egui_kittest::Harness<'_, EditorApp>, n: usize| {
        for k in 0..n {
            harness.set_size(Vec2::new(704.0 + 64.0 * (k % 3) as f32, 600.0 + 16.0 * (k % 5) as f32));
            harness.step();
        }
    };
    resize(&mut harness, 100);
    let at_100 = rss_mb();
    resize(&mut harness, 100);
    let at_200 = rss_mb();
    println!("editor resizing: {at_100:.1} MB after 100 resizes, {at_200:.1} MB after 200");
    assert!(at_200 - at_100 < 8.0, "100 more window resizes grew memory by {:.1} MB", at_200 - at_100);
    let errors = lookdev_renderer::gpu::take_uncaptured_errors();
    assert!(errors.is_empty(), "no GPU error in the editor: {errors:?}");
    assert!(
        harness.state().files.status.as_ref().is_none_or(|(kind, _)| *kind != lookdev::ui::file_ui::StatusKind::Error)
    );
    let _ = std::fs::remove_dir_all(&state_dir);
}
