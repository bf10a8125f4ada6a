//! The editor keeps the artist's work, driven through egui_kittest on the real
//! `EditorApp`: Save As and Open through the File menu with a typed path, the dirty marker
//! in the title, undo of a camera drag by name, a failed Save As that keeps the document,
//! the recovery offer after a crash, and the compare panel (take theirs as one undo step,
//! the A/B wipe showing A left and B right of the line), a look saved to another folder
//! that still names its HDRI from there, and File > Export Grading LUT….
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use std::path::{Path, PathBuf};

use egui::{Key, Modifiers, Role, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::editor::EditorApp;
use lookdev::ui::file_ui::PATH_FIELD_LABEL;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::ParamValue;

/// The editor on the story scene, keeping its recovery file and recent list in `state_dir`,
/// asking for paths with its own modal.
fn editor(state_dir: &Path) -> Harness<'static, EditorApp> {
    lookdev_tests::editor::story_editor(Vec2::new(1280.0, 800.0), state_dir)
}

fn click_menu(harness: &mut Harness<'_, EditorApp>, menu: &str, item: &str) {
    harness.get_by_label(menu).click();
    harness.run();
    // Menu items carry their shortcut in their label ("Save As… Ctrl+Shift+S").
    harness.get_all_by_label_contains(item).next().unwrap_or_else(|| panic!("no menu item {item}")).click();
    harness.run();
}

/// Replace the path field's text with `path` and confirm with Enter.
fn type_path(harness: &mut Harness<'_, EditorApp>, path: &Path) {
    harness.get_by_role_and_label(Role::TextInput, PATH_FIELD_LABEL).focus();
    harness.run();
    harness.key_press_modifiers(Modifiers::COMMAND, Key::A);
    harness.get_by_role_and_label(Role::TextInput, PATH_FIELD_LABEL).type_text(&path.display().to_string());
    harness.run();
    harness.key_press(Key::Enter);
    harness.run();
    harness.run();
}

fn title(harness: &Harness<'_, EditorApp>) -> String {
    harness.state().state.session.title()
}

fn set_exposure(harness: &mut Harness<'_, EditorApp>, ev: f32) {
    let state = &mut harness.state_mut().state;
    state.session.set_param("tonemap.exposure_ev", ParamValue::Float(ev));
    state.session.end_gesture();
    harness.run();
}

#[test]
fn save_as_and_open_through_the_file_menu() {
    let dir = lookdev_tests::temp_dir("doc-ui-save-open");
    let mut harness = editor(&dir.join("state"));
    assert!(!title(&harness).contains('*'), "a fresh look is clean: {}", title(&harness));
    assert_eq!(harness.state().files.title(), title(&harness), "the window title follows the document");

    set_exposure(&mut harness, 1.5);
    assert!(title(&harness).starts_with("untitled.look.ron*"), "an edit marks it dirty: {}", title(&harness));

    let path = dir.join("mine.look.ron");
    click_menu(&mut harness, "File", "Save As…");
    assert!(harness.state().files.dialog.is_some(), "Save As asks for a path");
    type_path(&mut harness, &path);
    assert!(harness.state().files.dialog.is_none(), "the dialog closed: {:?}", harness.state().files.status);
    let saved = LookSettings::load(&path).expect("the file was written and reads back");
    assert_eq!(saved.tonemap.exposure_ev, 1.5);
    assert_eq!(title(&harness), "mine.look.ron — lookdev", "saved: no dirty marker");

    // Change it, then open the saved file again (answering Discard to the question).
    set_exposure(&mut harness, -2.0);
    assert!(title(&harness).contains('*'));
    click_menu(&mut harness, "File", "Open…");
    assert!(harness.state().files.confirm.is_some(), "unsaved changes are asked about first");
    harness.get_by_label("Discard").click();
    harness.run();
    type_path(&mut harness, &path);
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 1.5, "the saved look is back");
    assert!(!title(&harness).contains('*'));
    assert_eq!(
        harness.state().files.recent.paths.first().map(|p| p.file_name().unwrap().to_owned()),
        Some("mine.look.ron".into())
    );

    // Ctrl+S saves over it, keeping the previous version as .bak.
    set_exposure(&mut harness, 0.5);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::S);
    harness.run();
    assert_eq!(LookSettings::load(&path).unwrap().tonemap.exposure_ev, 0.5);
    assert_eq!(LookSettings::load(&dir.join("mine.look.ron.bak")).unwrap().tonemap.exposure_ev, 1.5);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_save_as_keeps_the_document_and_says_why() {
    let dir = lookdev_tests::temp_dir("doc-ui-read-only");
    let mut harness = editor(&dir.join("state"));
    set_exposure(&mut harness, 2.0);
    // A folder no one can write to, root included (sysfs refuses new files).
    let target = if cfg!(target_os = "linux") {
        PathBuf::from("/sys/lookdev-test.look.ron")
    } else {
        dir.join("missing/x.look.ron")
    };
    click_menu(&mut harness, "File", "Save As…");
    type_path(&mut harness, &target);
    let files = &harness.state().files;
    let dialog = files.dialog.as_ref().expect("the dialog stays open with the error");
    let error = dialog.error.clone().unwrap_or_default();
    println!("save error: {error}");
    assert!(error.contains("cannot write") && error.contains("lookdev-test.look.ron"), "{error}");
    assert!(!error.contains('\n'), "one sentence: {error}");
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 2.0, "the document is kept");
    assert!(title(&harness).contains('*'), "still unsaved");
    assert!(harness.query_all_by_label(&error).count() >= 1, "the error is shown in the dialog");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_camera_drag_is_one_named_undo_step() {
    let dir = lookdev_tests::temp_dir("doc-ui-camera-undo");
    let mut harness = editor(&dir.join("state"));
    let before = *harness.state().state.camera();
    let rect = harness.state().viewport_rect().expect("the viewport was painted");
    let start = rect.center();
    harness.drag_at(start);
    harness.run();
    for dx in [5.0, 20.0, 40.0, 60.0] {
        harness.hover_at(start + Vec2::new(dx, 10.0));
        harness.run();
    }
    harness.drop_at(start + Vec2::new(60.0, 10.0));
    harness.run();
    let after = *harness.state().state.camera();
    assert_ne!(after.eye, before.eye, "the drag orbited the camera");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Orbit camera"));
    click_menu(&mut harness, "Edit", "Undo Orbit camera");
    assert_eq!(*harness.state().state.camera(), before, "one undo takes the whole drag back");
    assert!(!harness.state().state.can_undo());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn recovery_is_offered_after_a_crash() {
    let dir = lookdev_tests::temp_dir("doc-ui-recovery");
    let state_dir = dir.join("state");
    {
        let mut harness = editor(&state_dir);
        set_exposure(&mut harness, 3.0);
        let app = harness.state_mut();
        app.files.autosave_now(&mut app.state);
        // The process "crashes": the harness goes away without a clean exit.
    }
    assert!(state_dir.join("recovery.look-session.ron").exists(), "the autosave wrote the recovery file");
    let mut harness = editor(&state_dir);
    assert!(harness.state().files.recovery_offer.is_some());
    assert!(harness.query_by_label("Recover unsaved work?").is_some(), "the offer is shown");
    assert!(harness.query_by_label("tonemap.exposure_ev: 0 EV → 3 EV").is_some(), "it shows what differs");
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 0.0);
    harness.get_by_label("Recover").click();
    harness.run();
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 3.0, "the work is back");
    assert!(title(&harness).contains('*'), "recovered work is unsaved until saved");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The delay until the next frame the editor asked egui for (Duration::MAX: none).
fn repaint_delay(harness: &Harness<'_, EditorApp>) -> std::time::Duration {
    harness.output().viewport_output.get(&egui::ViewportId::ROOT).map_or(std::time::Duration::MAX, |v| v.repaint_delay)
}

#[test]
fn an_idle_editor_writes_the_recovery_file_at_the_deadline() {
    // An idle window runs frames only when one is asked for; the test plays the window's
    // event loop: it lets time pass on the editor's clock only as far as the editor asked
    // to be woken, with no input at all.
    let dir = lookdev_tests::temp_dir("doc-ui-idle-autosave");
    let state_dir = dir.join("state");
    let recovery = state_dir.join("recovery.look-session.ron");
    let mut harness = editor(&state_dir);
    let clock = lookdev::clock::Clock::manual();
    harness.state_mut().files.clock = clock.clone();
    set_exposure(&mut harness, 2.0);
    harness.run();
    assert!(!recovery.exists(), "not yet: the edit is new");
    let mut waited = std::time::Duration::ZERO;
    for _ in 0..4 {
        let delay = repaint_delay(&harness);
        assert!(
            delay <= std::time::Duration::from_secs(30) - waited,
            "an idle editor with an unsaved edit must ask to be woken by the autosave deadline \
             ({:?} after the edit), asked for {delay:?}",
            std::time::Duration::from_secs(30) - waited
        );
        clock.advance(delay);
        waited += delay;
        harness.step();
        if recovery.exists() {
            break;
        }
    }
    assert!(recovery.exists(), "the recovery file was written {waited:?} after the edit, with no input");
    assert!(waited <= std::time::Duration::from_secs(30), "at the deadline, not later: {waited:?}");
    let text = std::fs::read_to_string(&recovery).unwrap();
    assert!(text.contains("exposure_ev: 2.0"), "the recovery holds the edit:\n{text}");
    assert_eq!(repaint_delay(&harness), std::time::Duration::MAX, "nothing left to wait for once it is written");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Mean of the RGB channels over the columns `x0..x1` of a screen image, rows `y0..y1`.
fn mean_rgb(image: &image::RgbaImage, x0: u32, x1: u32, y0: u32, y1: u32) -> f64 {
    let mut sum = 0u64;
    let mut n = 0u64;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = image.get_pixel(x, y);
            sum += u64::from(p[0]) + u64::from(p[1]) + u64::from(p[2]);
            n += 3;
        }
    }
    sum as f64 / n as f64
}

#[test]
fn compare_take_theirs_and_the_wipe() {
    let dir = lookdev_tests::temp_dir("doc-ui-compare");
    let mut harness = editor(&dir.join("state"));
    let mut theirs = LookSettings::default();
    theirs.tonemap.exposure_ev = 2.5;
    theirs.dof.focal_depth_m = 3.0;
    let b = dir.join("bright.look.ron");
    std::fs::write(&b, theirs.to_ron_string()).unwrap();

    // The compare panel's button (the File menu has the same item).
    harness.get_by_label("Compare with…").click();
    harness.run();
    type_path(&mut harness, &b);
    harness.run();
    harness.run();
    assert!(harness.state().state.compare.active.is_some(), "{:?}", harness.state().files.status);
    assert!(harness.query_by_label("tonemap.exposure_ev").is_some(), "the differing parameter is listed");
    assert!(harness.query_by_label("dof.focal_depth_m").is_some());

    // The wipe: A (0 EV) left of the line, B (+2.5 EV) right of it.
    let rect = harness.state().viewport_rect().unwrap();
    let screen = harness.render().expect("the frame renders");
    let (y0, y1) = (rect.top() as u32 + 40, rect.bottom() as u32 - 30);
    let mid = rect.center().x as u32;
    let left = mean_rgb(&screen, rect.left() as u32 + 4, mid - 12, y0, y1);
    let right = mean_rgb(&screen, mid + 12, rect.right() as u32 - 4, y0, y1);
    let a_pixels = harness.state().viewport_pixels().unwrap();
    let b_pixels = harness.state().wipe_pixels().expect("look B was rendered for the wipe");
    let mean = |p: &[u8]| {
        p.chunks_exact(4).map(|c| f64::from(c[0]) + f64::from(c[1]) + f64::from(c[2])).sum::<f64>()
            / (p.len() / 4 * 3) as f64
    };
    println!("wipe: screen left {left:.1} right {right:.1}; output A {:.1} B {:.1}", mean(&a_pixels), mean(&b_pixels));
    assert!(mean(&b_pixels) > mean(&a_pixels) + 20.0, "B is brighter than A");
    assert!(
        harness.state().wipe_resumed(),
        "B differs in exposure and focus only: only DoF and tone mapping ran again for it"
    );
    assert!(right > left + 20.0, "the right of the line shows the brighter B ({left:.1} vs {right:.1})");

    // Take theirs for the exposure: the look changes, as one undo step.
    let rows = harness.query_all_by_label("take theirs").count();
    assert_eq!(rows, 2);
    harness.query_all_by_label("take theirs").last().unwrap().click();
    harness.run();
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 2.5);
    assert_eq!(harness.state().state.look().dof.focal_depth_m, 36.0, "only that row was taken");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Take theirs: Tone mapping exposure"));
    assert!(harness.state_mut().state.undo().is_some());
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 0.0, "one undo step");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Opening a look and looking at it is not an edit: every panel draws it (the colour
/// swatches included, whose picker converts through its own colour type each frame) and
/// the document stays clean.
#[test]
fn an_opened_look_is_not_dirtied_by_drawing_it() {
    let dir = lookdev_tests::temp_dir("doc-ui-clean-open");
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../presets/asset-review.look.ron");
    let look = LookSettings::read(&path).unwrap().value;
    let state = lookdev_tests::editor::story().with_look(look, Some(&path));
    let mut harness = lookdev_tests::editor::editor_on(state, Vec2::new(1280.0, 800.0), &dir);
    for _ in 0..4 {
        harness.run();
    }
    assert!(!harness.state().state.session.is_dirty(), "{}", title(&harness));
    assert!(!title(&harness).contains('*'), "{}", title(&harness));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Save As into another folder rewrites the look's relative HDRI path so that it names the
/// same file from there: the saved file, the editor after saving, and an editor opening the
/// saved file from its new folder all light the scene with it.
#[test]
fn save_as_to_another_folder_keeps_the_looks_hdri() {
    use lookdev_renderer::environment::{Panorama, hdri};
    use lookdev_renderer::settings::EnvironmentSource;
    let dir = lookdev_tests::temp_dir("doc-ui-save-as-hdri");
    let (looks, other) = (dir.join("looks"), dir.join("other"));
    std::fs::create_dir_all(looks.join("hdri")).unwrap();
    std::fs::create_dir_all(&other).unwrap();
    let bright = looks.join("hdri/bright.hdr");
    std::fs::write(&bright, hdri::encode_hdr(&Panorama::uniform(64, 32, [6.0; 3]))).unwrap();
    let mut look = LookSettings::default();
    look.environment.source = EnvironmentSource::Hdri;
    look.environment.file = "hdri/bright.hdr".into();
    let from = looks.join("lit.look.ron");
    std::fs::write(&from, look.to_ron_string()).unwrap();
    let mean = |h: &Harness<'_, EditorApp>| lookdev_tests::editor::mean_rgb(&h.state().viewport_pixels().unwrap());

    let mut harness = editor(&dir.join("state"));
    let flat = mean(&harness);
    click_menu(&mut harness, "File", "Open…");
    type_path(&mut harness, &from);
    let lit = mean(&harness);
    assert!(lit > flat + 10.0, "the look's HDRI lights the room: {flat:.1} -> {lit:.1}");

    let to = other.join("moved.look.ron");
    click_menu(&mut harness, "File", "Save As…");
    type_path(&mut harness, &to);
    assert!(harness.state().files.dialog.is_none(), "saved: {:?}", harness.state().files.status);
    let saved = LookSettings::load(&to).unwrap();
    assert_eq!(saved.environment.file, "../looks/hdri/bright.hdr", "relative to the new folder");
    assert_eq!(
        saved.environment.resolved_file(Some(&to)).unwrap().canonicalize().unwrap(),
        bright.canonicalize().unwrap()
    );
    assert_eq!(LookSettings::load(&from).unwrap().environment.file, "hdri/bright.hdr", "the old file is kept");
    harness.run();
    assert!((mean(&harness) - lit).abs() < 1.0, "still lit by it after saving: {lit:.1} vs {:.1}", mean(&harness));
    assert!(!title(&harness).contains('*'), "{}", title(&harness));
    drop(harness);

    // Opened from its new folder, the look finds the same HDRI.
    let mut reopened = editor(&dir.join("state-2"));
    click_menu(&mut reopened, "File", "Open…");
    type_path(&mut reopened, &to);
    assert_eq!(reopened.state().state.session.file.path.as_deref(), Some(to.as_path()));
    let relit = mean(&reopened);
    assert!((relit - lit).abs() < 1.0, "reopened from the new folder, lit as before: {lit:.1} vs {relit:.1}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn export_grading_lut_through_the_file_menu_writes_the_looks_cube() {
    use lookdev::export::lut::{CubeLut, cube_text};
    let dir = lookdev_tests::temp_dir("doc-ui-export-lut");
    let mut harness = editor(&dir.join("state"));
    let state = &mut harness.state_mut().state;
    state.session.set_param("grading.temperature", ParamValue::Float(-30.0));
    state.session.end_gesture();
    harness.run();

    let cube = dir.join("cool.cube");
    click_menu(&mut harness, "File", "Export Grading LUT…");
    type_path(&mut harness, &cube);
    let status = harness.state().files.status.clone().map(|(_, m)| m).unwrap_or_default();
    let said =
        format!("Exported the grading LUT {}: 33³ entries; between the lattice points 99 % within", cube.display());
    assert!(status.starts_with(&said), "{status}");
    // The unsaved look as it is in the editor, the table `lookdev export --lut` writes.
    let look = harness.state().state.session.look().clone();
    assert_eq!(look.grading.temperature, -30.0);
    let written = CubeLut::read(&cube).unwrap();
    assert_eq!(written.table, CubeLut::parse(&cube_text(&look, None, 33, "t"), "t.cube").unwrap().table);

    // Not a .cube: one sentence, nothing written.
    let png = dir.join("cool.png");
    click_menu(&mut harness, "File", "Export Grading LUT…");
    type_path(&mut harness, &png);
    let status = harness.state().files.status.clone().map(|(_, m)| m).unwrap_or_default();
    assert_eq!(status, format!("the LUT {} must end in .cube", png.display()));
    assert!(!png.exists());
}
