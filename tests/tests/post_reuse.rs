//! Resuming a frame at a later stage over the last frame's targets
//! (`Renderer::render_from`, which the A/B wipe uses) gives exactly the pixels of a whole
//! frame of that look, at every stage it allows; `resume_stage` refuses what would differ.
//! `Renderer::render` does the same by itself after every edit (issue 10): each kind of
//! edit re-runs only from its stage, and the picture equals a whole frame's.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::settings::Stage;
use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer};
use lookdev_tests::{differing_bytes, gpu, renderer};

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
    assert_eq!(
        Renderer::resume_stage(&a, &no_ssao),
        Some(Stage::GBuffer),
        "SSAO on in one look and off in the other: its term lives in the G-buffer"
    );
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
                let differing = differing_bytes(&whole, &got);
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

/// The default look with DoF on, focused at 12 m (the game scene's middle distance), so the
/// fused composite runs and blurs.
fn dof_look() -> LookSettings {
    let mut look = LookSettings::default();
    look.dof.enabled = true;
    look.dof.focal_depth_m = 12.0;
    look
}

#[test]
fn each_edit_re_runs_only_from_its_stage_and_gives_a_whole_frames_pixels() {
    let gpu = gpu();
    let scene = builtin::game();
    let camera = scene.default_camera();
    let a = dof_look();
    type Edit = fn(&mut LookSettings, &mut lookdev_renderer::Camera, &mut DebugView);
    let cases: &[(&str, DebugView, Edit, Option<Stage>)] = &[
        ("exposure", DebugView::Final, |l, _, _| l.tonemap.exposure_ev = 1.0, Some(Stage::ToneMap)),
        ("grading", DebugView::Final, |l, _, _| l.grading.saturation = 0.5, Some(Stage::ToneMap)),
        ("dof", DebugView::Final, |l, _, _| l.dof.focal_depth_m = 4.0, Some(Stage::Dof)),
        ("ssao", DebugView::Final, |l, _, _| l.ssao.strength = 0.4, Some(Stage::Ssao)),
        ("light", DebugView::Final, |l, _, _| l.lighting.sun_intensity = 2.5, Some(Stage::Lighting)),
        ("camera", DebugView::Final, |_, c, _| c.eye += glam::Vec3::new(1.0, 0.5, 0.0), Some(Stage::GBuffer)),
        ("ssao off", DebugView::Final, |l, _, _| l.ssao.enabled = false, Some(Stage::GBuffer)),
        // Only the `ssao` view needs the term upsampled into albedo alpha (the deferred
        // ambient + sun pass upsamples in place), so switching to it re-runs SSAO.
        ("final to ssao view", DebugView::Final, |_, _, v| *v = DebugView::Ssao, Some(Stage::Ssao)),
        ("ssao view to final", DebugView::Ssao, |_, _, v| *v = DebugView::Final, Some(Stage::Dof)),
        ("final to heatmap", DebugView::Final, |_, _, v| *v = DebugView::Heatmap, Some(Stage::Lighting)),
        ("heatmap to final", DebugView::Heatmap, |_, _, v| *v = DebugView::Final, Some(Stage::Dof)),
        ("heatmap budget", DebugView::Heatmap, |l, _, _| l.heatmap.budget = 2, Some(Stage::View)),
        // The lighting-only view lights white albedo: entering and leaving it relight.
        ("final to lighting", DebugView::Final, |_, _, v| *v = DebugView::Lighting, Some(Stage::Lighting)),
        ("lighting to final", DebugView::Lighting, |_, _, v| *v = DebugView::Final, Some(Stage::Lighting)),
        // Only the sets' views have the blur carry the wide and tight terms.
        ("final to ssao-wide", DebugView::Final, |_, _, v| *v = DebugView::SsaoWide, Some(Stage::Ssao)),
        ("ssao-tight to final", DebugView::SsaoTight, |_, _, v| *v = DebugView::Final, Some(Stage::Dof)),
        // The CoC view runs the composite too (kept in the half-float target) and the
        // final view tone-maps it alone.
        ("coc view to final", DebugView::Coc, |_, _, v| *v = DebugView::Final, Some(Stage::View)),
        ("nothing", DebugView::Final, |_, _, _| {}, Some(Stage::View)),
        ("shadow map size", DebugView::Final, |l, _, _| l.lighting.shadow_map_size = 1024, None),
    ];
    for &(name, view_a, edit, expected) in cases {
        let (mut b, mut camera_b, mut view_b) = (a.clone(), camera, view_a);
        edit(&mut b, &mut camera_b, &mut view_b);
        let mut reused = renderer(&gpu, &scene, 256, 128);
        reused.render(&FrameInput { camera: &camera, look: &a, view: view_a });
        assert_eq!(reused.last_resumed(), None, "{name}: the first frame is whole");
        let input_b = FrameInput { camera: &camera_b, look: &b, view: view_b };
        let got = reused.render_rgba8(&input_b).unwrap();
        assert_eq!(reused.last_resumed(), expected, "{name}: resumed at the edit's stage");
        let whole = renderer(&gpu, &scene, 256, 128).render_rgba8(&input_b).unwrap();
        let differing = differing_bytes(&whole, &got);
        assert_eq!(differing, 0, "{name}: {differing} bytes differ from a whole frame");
    }
    // With reuse off (the bench), every frame is whole.
    let mut whole_frames = renderer(&gpu, &scene, 256, 128);
    whole_frames.set_reuse(false);
    whole_frames.render(&FrameInput { camera: &camera, look: &a, view: DebugView::Final });
    whole_frames.render(&FrameInput { camera: &camera, look: &a, view: DebugView::Final });
    assert_eq!(whole_frames.last_resumed(), None);
}

/// Switching between any two of the views that depend on different stages gives the pixels
/// of a whole frame of the new view (the reuse rule decides per pair what to re-run).
#[test]
fn every_view_switch_gives_a_whole_frames_pixels() {
    let gpu = gpu();
    let scene = builtin::game();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let views = [
        DebugView::Final,
        DebugView::Lighting,
        DebugView::Heatmap,
        DebugView::Ssao,
        DebugView::SsaoWide,
        DebugView::SsaoTight,
        DebugView::Coc,
        DebugView::Normals,
    ];
    let mut whole = renderer(&gpu, &scene, 128, 64);
    whole.set_reuse(false);
    let expected: Vec<Vec<u8>> = views
        .iter()
        .map(|&view| whole.render_rgba8(&FrameInput { camera: &camera, look: &look, view }).unwrap())
        .collect();
    let mut reused = renderer(&gpu, &scene, 128, 64);
    for (i, &from) in views.iter().enumerate() {
        for (j, &to) in views.iter().enumerate() {
            if i == j {
                continue;
            }
            reused.render(&FrameInput { camera: &camera, look: &look, view: from });
            let got = reused.render_rgba8(&FrameInput { camera: &camera, look: &look, view: to }).unwrap();
            let differing = differing_bytes(&expected[j], &got);
            assert_eq!(differing, 0, "{from:?} to {to:?}: {differing} bytes differ from a whole frame");
        }
    }
    assert!(expected[0] != expected[1], "the final and lighting views differ");
}

/// Both DoF composite pipelines round the composite to a half float themselves
/// (`round_to_half`, half-float subnormals below 6.1e-5 included), so the half-float target
/// stores it exactly and tone-mapping the kept composite again (an exposure edit, a switch
/// from a DoF debug view) gives the fused composite's pixels, whatever the driver's own
/// rounding (lavapipe's is towards zero). A look lit only by a faint ambient light puts the
/// HDR image in the subnormal range; +10 EV makes it visible. (`round_to_half` without its
/// subnormal branch fails this by 835 bytes; the debug-view composite left to the target's
/// own rounding failed the view switches by 219 bytes.)
#[test]
fn kept_composite_rounds_like_the_fused_composite_down_to_half_subnormals() {
    let gpu = gpu();
    let scene = builtin::game();
    let camera = scene.default_camera();
    let mut dim = dof_look();
    dim.lighting.ambient_intensity = 1e-4;
    dim.lighting.sun_intensity = 0.0;
    dim.lighting.local_light_intensity = 0.0;
    dim.tonemap.exposure_ev = 10.0;
    let mut whole = renderer(&gpu, &scene, 256, 128);
    whole.set_reuse(false);
    let final_input = FrameInput { camera: &camera, look: &dim, view: DebugView::Final };
    let expected = whole.render_rgba8(&final_input).unwrap();
    let lit = expected.chunks(4).filter(|p| (1..200).contains(&p[0].max(p[1]).max(p[2]))).count();
    assert!(lit > 256 * 128 / 4, "the faint ambient light shows at +10 EV ({lit} pixels)");

    let mut after_coc = renderer(&gpu, &scene, 256, 128);
    after_coc.render(&FrameInput { camera: &camera, look: &dim, view: DebugView::Coc });
    let got = after_coc.render_rgba8(&final_input).unwrap();
    assert_eq!(after_coc.last_resumed(), Some(Stage::View), "the kept composite is tone-mapped alone");
    let differing = differing_bytes(&expected, &got);
    assert_eq!(differing, 0, "CoC view to final: {differing} bytes differ from a whole frame");

    let mut brighter = dim.clone();
    brighter.tonemap.exposure_ev = 9.0;
    let mut after_exposure = renderer(&gpu, &scene, 256, 128);
    after_exposure.render(&FrameInput { camera: &camera, look: &brighter, view: DebugView::Final });
    let got = after_exposure.render_rgba8(&final_input).unwrap();
    assert_eq!(after_exposure.last_resumed(), Some(Stage::ToneMap));
    let differing = differing_bytes(&expected, &got);
    assert_eq!(differing, 0, "exposure edit: {differing} bytes differ from a whole frame");
}
