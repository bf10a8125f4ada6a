//! Live reload through egui_kittest on the real `EditorApp`: another program rewrites the
//! open look (by a rename, as editors save) and the editor has it within a second as an undo
//! step, the camera kept; a rewrite that does not parse keeps the last good look and says
//! why; lookdev's own save is no reload; a glTF scene's texture rewritten reloads the scene
//! with the camera kept; the look's creative LUT rewritten regrades the viewport.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use std::path::Path;
use std::time::{Duration, Instant};

use egui::Vec2;
use egui_kittest::Harness;
use lookdev::editor::EditorApp;
use lookdev_renderer::LookSettings;
use lookdev_tests::gltf_quad::{GltfQuad, uniform};

/// Write `text` to `path` as editors do: a temporary file renamed over it.
fn rewrite(path: &Path, text: &[u8]) {
    let tmp = path.with_extension("tmp-write");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Step the editor until `done` holds (at most `limit`); returns how long it took.
fn step_until(h: &mut Harness<'_, EditorApp>, limit: Duration, done: impl Fn(&EditorApp) -> bool) -> Option<Duration> {
    let start = Instant::now();
    while start.elapsed() < limit {
        h.step();
        if done(h.state()) {
            return Some(start.elapsed());
        }
        std::thread::sleep(Duration::from_millis(25));
    }
    None
}

#[test]
fn a_look_rewritten_by_another_program_comes_back_within_a_second_and_a_broken_one_does_not() {
    let dir = lookdev_tests::temp_dir("reload-look");
    let path = dir.join("mine.look.ron");
    std::fs::write(&path, LookSettings::default().to_ron_string()).unwrap();
    let mut state = lookdev_tests::editor::story();
    state.session.open(&path).unwrap();
    let mut harness =
        lookdev_tests::editor::editor_on(state, Vec2::new(1200.0, 800.0), &lookdev_tests::editor::state_dir("reload"));
    let camera = *harness.state().state.camera();

    let mut theirs = LookSettings::default();
    theirs.tonemap.exposure_ev = 1.5;
    rewrite(&path, theirs.to_ron_string().as_bytes());
    let took = step_until(&mut harness, Duration::from_secs(3), |app| {
        app.state.session.document().look.tonemap.exposure_ev == 1.5
    })
    .expect("the rewritten look was reloaded");
    println!("reloaded the rewritten look after {took:?}");
    assert!(took < Duration::from_secs(1), "within a second: {took:?}");
    let state = &harness.state().state;
    assert_eq!(state.session.history().undo_name(), Some("Reload look"));
    assert_eq!(state.camera().eye, camera.eye, "the camera stays");
    assert!(!state.session.is_dirty(), "the document matches its file again");

    // A rewrite that does not parse: the last good look stays, and the status says why.
    rewrite(&path, b"(tonemap: (exposure_ev: ");
    let said = step_until(&mut harness, Duration::from_secs(3), |app| {
        app.files.status.as_ref().is_some_and(|(_, m)| m.contains("does not read"))
    });
    assert!(said.is_some(), "{:?}", harness.state().files.status);
    assert_eq!(harness.state().state.session.document().look.tonemap.exposure_ev, 1.5, "the last good look stays");

    // Undo takes the reload back.
    harness.state_mut().state.undo();
    assert_eq!(harness.state().state.session.document().look.tonemap.exposure_ev, 0.0);

    // lookdev's own save is no reload.
    let reloads = harness.state().files.live.reloads;
    let step = harness.state().state.session.history().undo_name().map(str::to_string);
    let app = harness.state_mut();
    app.state.session.save_to(&path).unwrap();
    step_until(&mut harness, Duration::from_millis(800), |_| false);
    assert_eq!(harness.state().files.live.reloads, reloads, "saving did not reload");
    assert_eq!(harness.state().state.session.history().undo_name().map(str::to_string), step, "no new step");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_gltf_texture_rewritten_reloads_the_scene_and_keeps_the_camera() {
    let dir = lookdev_tests::temp_dir("reload-gltf");
    let material = r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}"#;
    let gltf = GltfQuad::new(material).image("albedo.png", uniform(4, 4, [200, 40, 40, 255])).write(&dir);
    let state = lookdev::state::EditorState::new(Some(&gltf.display().to_string())).unwrap();
    let mut harness = lookdev_tests::editor::editor_on(
        state,
        Vec2::new(1200.0, 800.0),
        &lookdev_tests::editor::state_dir("reload-gltf"),
    );
    let (revision, camera) = (harness.state().state.scene_revision(), *harness.state().state.camera());
    let red = lookdev_tests::editor::mean_rgb(&lookdev_tests::editor::pixels(&harness));
    let mut png = Vec::new();
    uniform(4, 4, [40, 200, 40, 255]).write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    rewrite(&dir.join("albedo.png"), &png);
    let took = step_until(&mut harness, Duration::from_secs(3), |app| app.state.scene_revision() != revision)
        .expect("the scene was reloaded");
    println!("reloaded the scene {took:?} after its texture changed");
    harness.run();
    assert_eq!(harness.state().state.camera().eye, camera.eye, "the camera stays");
    let green = harness.state().state.scene.textures.len();
    assert!(green > 0);
    let after = lookdev_tests::editor::pixels(&harness);
    let (r, g) = after.chunks_exact(4).fold((0u64, 0u64), |(r, g), p| (r + u64::from(p[0]), g + u64::from(p[1])));
    assert!(g > r, "the quad is green now (mean before {red:.1}; r {r} g {g})");
    std::fs::remove_dir_all(&dir).ok();
}

/// A `.cube` at 2 points: the identity, or (`invert`) every colour's negative.
fn two_point_cube(invert: bool) -> String {
    let mut text = String::from("LUT_3D_SIZE 2\n");
    for i in 0..8 {
        let bits = [i & 1, (i >> 1) & 1, (i >> 2) & 1].map(|b| if invert { 1 - b } else { b });
        text.push_str(&format!("{} {} {}\n", bits[0], bits[1], bits[2]));
    }
    text
}

#[test]
fn a_creative_lut_rewritten_by_another_program_regrades_the_viewport() {
    let dir = lookdev_tests::editor::state_dir("reload-lut");
    let cube = dir.join("grade.cube");
    std::fs::write(&cube, two_point_cube(true)).unwrap();
    let mut h = lookdev_tests::editor::story_editor(Vec2::new(1100.0, 800.0), &dir);
    let plain = h.state().viewport_pixels().unwrap();
    let mut look = h.state().state.look().clone();
    look.grading.lut_file = cube.display().to_string();
    h.state_mut().state.set_look(look);
    h.run();
    let inverted = h.state().viewport_pixels().unwrap();
    let near = |a: &[u8], b: &[u8], negative: bool| {
        a.chunks(4).zip(b.chunks(4)).all(|(p, q)| {
            (0..3).all(|c| {
                let expected = if negative { 255 - p[c] } else { p[c] };
                expected.abs_diff(q[c]) <= 2
            })
        })
    };
    assert!(near(&plain, &inverted, true), "the inverting LUT grades the viewport");
    assert_eq!(h.state().state.session.history().undo_name(), Some("Set creative LUT"));

    rewrite(&cube, two_point_cube(false).as_bytes());
    let took = step_until(&mut h, Duration::from_secs(5), |app| {
        app.viewport_pixels().is_some_and(|now| near(&plain, &now, false))
    });
    let took = took.expect("the rewritten (identity) LUT regrades the viewport within 5 s");
    println!("the rewritten LUT was in the viewport after {:.2} s", took.as_secs_f64());
    assert_eq!(
        h.state().state.session.history().undo_name(),
        Some("Set creative LUT"),
        "no undo step: the look is the same"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
