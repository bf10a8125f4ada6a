//! Shader switches (renderer/src/switches.rs): the pipelines specialised for a look, with
//! what it switches off compiled out, draw exactly the pixels of the general pipelines,
//! which test every switch at run time. Each look below turns one switch (or several) the
//! other way from the default, so a switch whose value disagreed with the shader's own test
//! of the uniform would change the picture.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::settings::{EnvironmentBackground, EnvironmentSource, ToneOperator};
use lookdev_renderer::switches::ShaderSwitches;
use lookdev_renderer::uniforms::FrameUniforms;
use lookdev_renderer::{DebugView, FrameInput, LookSettings, VolumeShape};
use lookdev_tests::{differing_bytes, gpu, renderer};

type Edit = fn(&mut LookSettings);

/// The looks compared: the default, then one or more switches turned over.
const LOOKS: &[(&str, Edit)] = &[
    ("default", |_| {}),
    ("hard shadows (single PCF tap)", |l| l.lighting.shadow_pcf_radius_texels = 0.0),
    ("no translucent shadows", |l| l.lighting.translucent_shadows = false),
    ("no shadows", |l| l.lighting.shadows_enabled = false),
    ("no SSAO", |l| l.ssao.enabled = false),
    ("no ambient specular", |l| l.lighting.ambient_specular = 0.0),
    ("SSAO falloff power 2", |l| l.ssao.falloff_exponent = 2.0),
    ("Reinhard, contrast and gamma", |l| {
        l.tonemap.operator = ToneOperator::Reinhard;
        l.grading.contrast = 1.3;
        l.grading.gamma = [1.1, 0.9, 1.0];
    }),
    ("Filmic", |l| l.tonemap.operator = ToneOperator::Filmic),
    ("white balance", |l| l.grading.temperature = 30.0),
    ("tint, lift and gain", |l| {
        l.grading.tint = -20.0;
        l.grading.lift = [0.02, 0.0, 0.01];
        l.grading.gain = [1.1, 1.0, 0.95];
    }),
    ("gain alone", |l| l.grading.gain = [1.0, 1.0, 0.9]),
    ("Linear", |l| l.tonemap.operator = ToneOperator::Linear),
    ("procedural sky environment", |l| l.environment.source = EnvironmentSource::Sky),
    ("sky, blurred background, no ambient specular", |l| {
        l.environment.source = EnvironmentSource::Sky;
        l.environment.background = EnvironmentBackground::Blurred;
        l.lighting.ambient_specular = 0.0;
    }),
];

#[test]
fn specialised_pipelines_draw_the_general_pipelines_pixels() {
    let gpu = gpu();
    // The story scene has transparencies that cast translucent shadows and a shadowed spot
    // light; DoF on, so the fused composite + tone map runs.
    let scene = builtin::story();
    let camera = scene.default_camera();
    let mut seen = std::collections::HashSet::new();
    for &(name, edit) in LOOKS {
        let mut look = LookSettings::default();
        look.dof.enabled = true;
        edit(&mut look);
        // The default look also in the views that show the SSAO sets, whose blur is switched.
        let views: &[DebugView] = if name == "default" {
            &[DebugView::Final, DebugView::Lighting, DebugView::SsaoWide, DebugView::SsaoTight]
        } else {
            &[DebugView::Final, DebugView::Lighting]
        };
        for &view in views {
            let input = FrameInput { camera: &camera, look: &look, view };
            let mut general = renderer(&gpu, &scene, 256, 128);
            general.set_specialised(false);
            let expected = general.render_rgba8(&input).unwrap();
            let mut specialised = renderer(&gpu, &scene, 256, 128);
            let got = specialised.render_rgba8(&input).unwrap();
            let differing = differing_bytes(&expected, &got);
            assert_eq!(differing, 0, "{name} ({view:?}): {differing} bytes differ from the general pipelines'");
            seen.insert(specialised.shader_switches().expect("a specialised frame"));
        }
    }
    // Every look specialised differently (the looks do turn the switches over).
    assert!(seen.len() >= LOOKS.len(), "each look gives its own switches: {seen:?}");
}

#[test]
fn switches_follow_the_uniforms() {
    let mut frame: FrameUniforms = bytemuck::Zeroable::zeroed();
    let ssao = LookSettings::default().ssao;
    // Zeroed uniforms: shadows, SSAO and ambient specular off, the ACES curve (0), contrast 0
    // (not 1, so the contrast curve runs), gamma 0.
    let off = ShaderSwitches::of(&frame, &ssao);
    assert!(!off.sun_shadows && !off.translucent_shadows && !off.ssao && !off.ambient_specular);
    assert!(!off.sun_pcf_kernel && !off.spot_pcf_kernel, "a 0-texel radius is one tap");
    assert!(off.tone_contrast && off.tone_gamma);
    assert!(off.tone_white_balance && off.tone_lift_gain, "a zero matrix and a zero gain change values");
    assert!(!off.ssao_falloff_power, "the default falloff is linear");
    assert!(!off.emissive_target, "no material writes the emissive target");
    assert!(!off.ssao_set_terms, "the final view shows no SSAO set alone");
    assert!(!off.environment, "the flat ambient");
    frame.shadows.sun_on = 1.0;
    frame.shadows.translucent = 1.0;
    frame.shadows.sun_pcf_texels = 1.5;
    frame.ao.enabled = 1.0;
    frame.ambient_specular = 0.5;
    frame.tone.contrast = 1.0;
    frame.tone.inv_gamma = glam::Vec4::ONE;
    frame.tone.curve = 2;
    frame.tone.white_balance_row0 = glam::Vec4::X;
    frame.tone.white_balance_row1 = glam::Vec4::Y;
    frame.tone.white_balance_row2 = glam::Vec4::Z;
    frame.tone.gain = glam::Vec4::ONE;
    frame.emissive_target = 1.0;
    frame.debug_view = DebugView::SsaoTight.shader_id();
    frame.environment.on = 1.0;
    let on = ShaderSwitches::of(&frame, &ssao);
    assert!(on.emissive_target && on.ssao_set_terms && on.environment);
    assert!(on.sun_shadows && on.translucent_shadows && on.sun_pcf_kernel && on.ssao && on.ambient_specular);
    assert!(!on.tone_contrast && !on.tone_gamma);
    assert!(!on.tone_white_balance && !on.tone_lift_gain, "the identity and a neutral lift and gain");
    // The default look's grade is neutral: both compiled out.
    let look = LookSettings::default();
    frame.tone = lookdev_renderer::uniforms::ToneUniform::new(&look.tonemap, &look.grading);
    let default = ShaderSwitches::of(&frame, &ssao);
    assert!(!default.tone_white_balance && !default.tone_lift_gain, "{default:?}");
    assert_eq!(on.tone_curve, 2);
    // Every switch is an override some module declares.
    for name in ShaderSwitches::NAMES {
        let declared =
            lookdev_renderer::shader::ALL.iter().any(|source| source.text().contains(&format!("override {name}:")));
        assert!(declared, "no module declares `override {name}`");
    }
}

/// A scene whose materials neither emit nor carry baked occlusion leaves the G-buffer's
/// emissive target at its clear value: the G-buffer does not store it and the lighting
/// does not fetch it. The pixels are those of the same scene with every material given a
/// white occlusion texture, which occludes nothing but makes the G-buffer write the target
/// and the lighting read it.
#[test]
fn a_scene_without_emission_leaves_the_emissive_target_out_with_the_same_pixels() {
    use lookdev_renderer::scene::{Texture, TextureSlot};
    let gpu = gpu();
    let plain = builtin::game_arena(40, 8);
    let mut written = plain.clone();
    written.textures.push(Texture { name: "white".into(), width: 1, height: 1, rgba8: vec![255; 4], source: None });
    let white = written.textures.len() - 1;
    for material in &mut written.materials {
        material.occlusion_texture = Some(TextureSlot::new(white));
        material.occlusion_strength = 1.0;
    }
    let camera = plain.default_camera();
    let look = LookSettings::default();
    let mut left_out = renderer(&gpu, &plain, 256, 128);
    let mut kept = renderer(&gpu, &written, 256, 128);
    assert!(!left_out.writes_emissive_target(), "the arena has no emission and no baked occlusion");
    assert!(kept.writes_emissive_target(), "an occlusion texture is written to the emissive target");
    for view in [DebugView::Final, DebugView::Lighting] {
        let input = FrameInput { camera: &camera, look: &look, view };
        let expected = kept.render_rgba8(&input).unwrap();
        let got = left_out.render_rgba8(&input).unwrap();
        let differing = differing_bytes(&expected, &got);
        assert_eq!(differing, 0, "{view:?}: {differing} bytes differ with the emissive target left out");
        assert!(left_out.shader_switches().is_some_and(|s| !s.emissive_target));
    }
}

#[test]
fn every_view_drawn_by_its_own_pipeline_gives_the_general_pipelines_pixels_and_values() {
    // passes/debug_view.rs: each view's pipeline has only its case of the shader's switch
    // compiled in (`DEBUG_VIEW`); the general pipeline switches on the uniform. Both must
    // give the same picture and the same raw values, the heatmap with a focused light too.
    let gpu = gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let mut look = LookSettings::default();
    look.dof.enabled = true;
    let mut general = renderer(&gpu, &scene, 128, 64);
    general.set_specialised(false);
    let mut specialised = renderer(&gpu, &scene, 128, 64);
    // Look volumes for the `volumes` view: a turned box and a sphere with blend bands.
    let volumes = [
        VolumeShape::oriented_box(
            glam::Vec3::new(-1.9, 0.6, -2.0),
            glam::Vec3::new(1.0, 0.7, 0.8),
            glam::Quat::from_rotation_y(0.4),
            0.4,
        ),
        VolumeShape::sphere(glam::Vec3::new(1.0, 0.2, 0.2), 0.7, 0.5),
    ];
    general.set_volume_shapes(&volumes);
    specialised.set_volume_shapes(&volumes);
    for focus in [None, Some(0)] {
        general.set_light_focus(focus);
        specialised.set_light_focus(focus);
        for view in DebugView::ALL {
            if focus.is_some() && view != DebugView::Heatmap {
                continue;
            }
            let input = FrameInput { camera: &camera, look: &look, view };
            let expected = general.render_rgba8(&input).unwrap();
            let got = specialised.render_rgba8(&input).unwrap();
            let differing = differing_bytes(&expected, &got);
            assert_eq!(differing, 0, "{view} (focus {focus:?}): {differing} bytes differ from the general pipeline's");
            let expected = general.render_view_data(&input).unwrap();
            let got = specialised.render_view_data(&input).unwrap();
            let differing = expected.rgba.iter().zip(&got.rgba).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            assert_eq!(differing, 0, "{view}: {differing} raw values differ from the general pipeline's");
        }
    }
}
