//! The editor as a desktop tool, driven through egui_kittest on the real `EditorApp`: the
//! docked layout (a tab closed and reopened from the Window menu, a tab moved, the layout
//! back after a restart, Reset layout), a selected light's outline and its reach in the
//! heatmap, a parameter's reset button and its
//! changed-since-saved marker, every parameter's row, the parameter search, F12 (the PNG equals the viewport's
//! pixels, the look beside it), the notification and the Log entry of a failed load, and the
//! Stats tab's figures.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use std::path::Path;

use egui::{Key, Role, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::dock::{self, Tab};
use lookdev::editor::EditorApp;
use lookdev::ui::file_ui::StatusKind;
use lookdev::ui::scene_panel::SHOW_REACH_LABEL;
use lookdev::ui::{changed_marker_label, reset_button_label};
use lookdev_renderer::DebugView;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::{ParamDesc, ParamKind, ParamValue};
use lookdev_tests::editor::{assert_named, mean_rgb, pixels, state_dir};

fn editor(state_dir: &Path) -> Harness<'static, EditorApp> {
    lookdev_tests::editor::story_editor(Vec2::new(1280.0, 820.0), state_dir)
}

fn open_window_menu(harness: &mut Harness<'_, EditorApp>) {
    harness.get_by_label("Window").click();
    harness.run();
}

/// The layout's structure: every tab with where it is (not the rects, which follow the window).
fn layout_text(harness: &Harness<'_, EditorApp>) -> String {
    structure(harness.state().dock())
}

fn structure(dock: &egui_dock::DockState<Tab>) -> String {
    format!("{:?}", dock.iter_all_tabs().map(|(path, tab)| (path, *tab)).collect::<Vec<_>>())
}

#[test]
fn the_dock_closes_reopens_moves_and_keeps_its_layout() {
    let dir = state_dir("shell-dock");
    let mut harness = editor(&dir);
    for tab in Tab::ALL {
        assert!(dock::is_open(harness.state().dock(), tab), "{tab:?} is open by default");
    }
    assert_named(&harness);
    // The tabs' titles are on screen.
    for title in ["Viewport", "Look", "Stats", "Timeline"] {
        assert!(harness.query_all_by_label(title).next().is_some(), "the {title} tab is shown");
    }

    // Close the Stats tab from the Window menu, then reopen it.
    open_window_menu(&mut harness);
    harness.get_by_role_and_label(Role::CheckBox, "Stats").click();
    harness.run();
    assert!(!dock::is_open(harness.state().dock(), Tab::Stats), "unticking Stats closes its tab");
    harness.key_press(Key::Escape);
    harness.run();
    open_window_menu(&mut harness);
    harness.get_by_role_and_label(Role::CheckBox, "Stats").click();
    harness.run();
    assert!(dock::is_open(harness.state().dock(), Tab::Stats), "ticking it again reopens it");
    harness.key_press(Key::Escape);
    harness.run();

    // Drag the Log tab by its title with the pointer and drop it on the Look tab's tab bar,
    // beside the Look title; close the timeline.
    let title_rect = |harness: &Harness<'_, EditorApp>, title: &str| {
        let node = harness.get_all_by_label(title).min_by(|a, b| a.rect().top().total_cmp(&b.rect().top())).unwrap();
        node.rect()
    };
    let from = title_rect(&harness, "Log").center();
    let look_title = title_rect(&harness, "Look");
    let to = look_title.right_center() + Vec2::new(40.0, 0.0);
    harness.hover_at(from);
    harness.run();
    harness.drag_at(from);
    harness.step();
    // While a tab is dragged the dock repaints every frame: step, don't wait to settle.
    for step in 1..=12 {
        harness.hover_at(from + (to - from) * (step as f32 / 12.0));
        harness.step();
    }
    for _ in 0..4 {
        harness.hover_at(to);
        harness.step();
    }
    harness.drop_at(to);
    harness.step();
    harness.run();
    dock::set_open(harness.state_mut().dock_mut(), Tab::Timeline, false);
    harness.run();
    harness.run();
    let moved = layout_text(&harness);
    let (look, log) =
        (harness.state().dock().find_tab(&Tab::Look).unwrap(), harness.state().dock().find_tab(&Tab::Log).unwrap());
    assert_eq!(look.node_path(), log.node_path(), "the Log tab now shares the Look tab's leaf");
    assert!(dock::layout_path(&dir).exists(), "the layout is kept in the state folder");

    // A restart on the same state folder has the same layout.
    drop(harness);
    let mut harness = editor(&dir);
    assert_eq!(layout_text(&harness), moved, "the layout is back after a restart");
    assert!(!dock::is_open(harness.state().dock(), Tab::Timeline), "the closed timeline stays closed");

    // The Scene tab lists the lights; selecting one outlines its volume in the viewport.
    dock::set_open(harness.state_mut().dock_mut(), Tab::Scene, true);
    harness.run();
    let first = harness.state().state.scene.lights[0].name.clone();
    let before = harness.render().expect("the window renders");
    // The list sits below the scene's other sections: scroll the tab to it first.
    harness.get_all_by_label_contains(&format!("{first} ·")).next().expect("the first light is listed").scroll_to_me();
    harness.run();
    harness.get_all_by_label_contains(&format!("{first} ·")).next().expect("the first light is listed").click();
    harness.run();
    assert_eq!(harness.state().state.selected_light, Some(0), "clicking a light selects it");
    let after = harness.render().expect("the window renders");
    let rect = harness.state().viewport_rect().unwrap();
    let inside = |x: u32, y: u32| rect.contains(egui::pos2(x as f32, y as f32));
    let outlined = before
        .enumerate_pixels()
        .filter(|(x, y, p)| inside(*x, *y) && after.get_pixel(*x, *y) != *p && after.get_pixel(*x, *y)[0] > 200)
        .count();
    assert!(outlined > 50, "the light's volume is outlined in the viewport ({outlined} pixels changed)");

    // "Show its reach in the heatmap": the Heatmap view, everything the light does not reach
    // dimmed; deselecting it brings the whole heatmap back. The smallest light reaches only
    // part of the view (the first one reaches all of it).
    let lights = &harness.state().state.scene.lights;
    let small = (0..lights.len()).min_by(|&a, &b| lights[a].range_m.total_cmp(&lights[b].range_m)).unwrap();
    let first = lights[small].name.clone();
    let click_light = |harness: &mut Harness<'static, EditorApp>| {
        harness.get_all_by_label_contains(&format!("{first} ·")).next().unwrap().scroll_to_me();
        harness.run();
        harness.get_all_by_label_contains(&format!("{first} ·")).next().unwrap().click();
        harness.run();
    };
    click_light(&mut harness);
    assert_eq!(harness.state().state.selected_light, Some(small));
    harness.get_by_label(SHOW_REACH_LABEL).scroll_to_me();
    harness.run();
    harness.get_by_label(SHOW_REACH_LABEL).click();
    harness.run();
    harness.run();
    assert_eq!(harness.state().state.view, DebugView::Heatmap, "the button switches to the heatmap");
    let focused = mean_rgb(&pixels(&harness));
    click_light(&mut harness);
    harness.run();
    assert_eq!(harness.state().state.selected_light, None, "clicking it again deselects it");
    let whole = mean_rgb(&pixels(&harness));
    assert!(
        focused < whole * 0.9,
        "the heatmap dims what the selected light does not reach ({focused:.1} vs {whole:.1})"
    );
    harness.state_mut().state.view = DebugView::Final;

    // Reset layout: the default arrangement again.
    open_window_menu(&mut harness);
    harness.get_by_label("Reset layout").click();
    harness.run();
    assert_eq!(layout_text(&harness), structure(&dock::default_layout()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reset_buttons_changed_markers_and_the_search() {
    let dir = state_dir("shell-params");
    let mut harness = editor(&dir);
    let path = "tonemap.exposure_ev";
    assert!(harness.query_by_label(&reset_button_label(path)).is_none(), "no reset button at the default");
    assert!(harness.query_by_label(&changed_marker_label(path)).is_none(), "no marker before a change");

    harness.get_by_role_and_label(Role::Slider, "Exposure").set_value_accesskit(1.5);
    harness.run();
    harness.run();
    assert_eq!(harness.state().state.look().tonemap.exposure_ev, 1.5);
    assert!(harness.query_by_label(&changed_marker_label(path)).is_some(), "the row says it changed since saved");
    harness.get_by_label(&reset_button_label(path)).click();
    harness.run();
    harness.run();
    assert_eq!(
        harness.state().state.look().tonemap.exposure_ev,
        LookSettings::default().tonemap.exposure_ev,
        "reset puts the default back"
    );
    assert!(harness.query_by_label(&reset_button_label(path)).is_none(), "the button goes with the difference");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Reset Exposure"), "one named undo step");

    // Search: "radius" finds both SSAO radii, and hides the rest.
    harness.get_by_role_and_label(Role::TextInput, lookdev::ui::SEARCH_LABEL).focus();
    harness.run();
    harness.get_by_role_and_label(Role::TextInput, lookdev::ui::SEARCH_LABEL).type_text("radius");
    harness.run();
    harness.run();
    assert_named(&harness);
    for label in ["Wide radius", "Tight radius"] {
        assert!(harness.query_by_role_and_label(Role::Slider, label).is_some(), "the search shows {label}");
    }
    assert!(harness.query_by_role_and_label(Role::Slider, "Exposure").is_none(), "Exposure is hidden by the search");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A value of `param` other than its default (its minimum where it can, the cheaper end for
/// sample counts and map sizes; otherwise its maximum, or another allowed value or variant).
fn not_default(param: &ParamDesc) -> ParamValue {
    match param.kind {
        ParamKind::Float { min, max, default, .. } => ParamValue::Float(if min < default { min } else { max }),
        ParamKind::Float3 { min, max, default } => ParamValue::Float3(default.map(|c| if min < c { min } else { max })),
        ParamKind::UInt { min, max, default, allowed } => ParamValue::UInt(match allowed {
            [] if min < default => min,
            [] => max,
            _ => *allowed.iter().find(|a| **a != default).unwrap(),
        }),
        ParamKind::Bool { default } => ParamValue::Bool(!default),
        ParamKind::Choice { variants, default } => {
            ParamValue::Choice(variants.iter().find(|v| v.name != default).unwrap().name)
        }
    }
}

/// Every parameter of the look has a row in the editor (the Look tab, or the View tab for
/// the heatmap's budget): with every value away from its default, each shows its reset
/// button, which names the parameter's path.
#[test]
fn every_parameter_has_a_row() {
    let dir = state_dir("shell-rows");
    let mut harness = editor(&dir);
    let mut look = LookSettings::default();
    for param in LookSettings::params() {
        assert!(look.set(param.path, &not_default(param)), "{} takes a value of its type", param.path);
    }
    assert!(look.diff(&LookSettings::default()).len() == LookSettings::params().len(), "every value moved");
    harness.state_mut().state.set_look(look);
    harness.run();
    harness.run();
    let missing: Vec<&str> = LookSettings::params()
        .iter()
        .map(|p| p.path)
        .filter(|path| harness.query_by_label(&reset_button_label(path)).is_none())
        .collect();
    assert!(missing.is_empty(), "parameters without a row in the editor: {missing:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn f12_saves_the_viewport_and_its_look_and_a_failed_load_is_reported() {
    let dir = state_dir("shell-f12");
    let captures = dir.join("captures");
    // SAFETY: this test binary's tests set the variable to the same kind of value and read it
    // only through `captures_dir`.
    unsafe { std::env::set_var("LOOKDEV_CAPTURE_DIR", &captures) };
    let mut harness = editor(&dir.join("state"));
    harness.key_press(Key::F12);
    harness.run();
    let pngs: Vec<_> = std::fs::read_dir(&captures)
        .expect("F12 made the captures folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    assert_eq!(pngs.len(), 1, "one PNG: {pngs:?}");
    let png = &pngs[0];
    let name = png.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with("story-"), "named by scene and time: {name}");
    let look = png.with_file_name(name.replace(".png", ".look.ron"));
    assert!(look.exists(), "the look is saved beside it");
    assert_eq!(LookSettings::read(&look).unwrap().value, *harness.state().state.look(), "the look on screen");
    let image = image::open(png).unwrap().to_rgba8();
    let (w, h) = harness.state().viewport_size();
    assert_eq!(image.dimensions(), (w, h), "at the render resolution");
    assert_eq!(image.as_raw(), &pixels(&harness), "the PNG holds the viewport's pixels");
    let said = harness.state().files.status.clone().unwrap();
    assert!(said.1.contains(&png.display().to_string()), "it says where: {}", said.1);

    // A failed load: a notification, and the Log keeps it.
    let toasts = harness.state().files.toasts.len();
    let missing = dir.join("missing.look.ron");
    let opened = {
        let app = harness.state_mut();
        app.files.open_path(&mut app.state, &missing)
    };
    harness.run();
    assert!(!opened);
    assert!(harness.state().files.toasts.len() > toasts, "a notification for the failed load");
    let log = &harness.state().files.log;
    let last = log.last().unwrap();
    assert_eq!(last.kind, StatusKind::Error);
    assert!(last.message.contains("missing.look.ron"), "{}", last.message);
    // The Log tab shows it.
    dock::set_open(harness.state_mut().dock_mut(), Tab::Log, true);
    harness.run();
    assert!(
        harness.query_all_by(|n| n.value().is_some_and(|v| v.contains("missing.look.ron"))).next().is_some(),
        "the Log tab lists the failed load"
    );

    // The Stats tab: rendered and idle frames, the target memory, the plot.
    dock::set_open(harness.state_mut().dock_mut(), Tab::Stats, true);
    harness.run();
    harness.run();
    assert_named(&harness);
    let stats = &harness.state().state.stats;
    assert!(stats.ui_frames > stats.idle_frames && stats.idle_frames > 0, "idle frames redraw nothing");
    assert!(!stats.recent.is_empty() && stats.recent.iter().all(|r| r.1 > 0.0), "frame times are recorded");
    assert!(harness.query_by_label(lookdev::ui::stats_panel::PLOT_LABEL).is_some(), "the frame-time plot is shown");
    assert!(
        harness
            .query_all_by(|n| n.value().is_some_and(|v| v.contains("MiB in") && v.contains("targets")))
            .next()
            .is_some()
            || harness.query_all_by_label_contains("MiB in").next().is_some(),
        "the render-target memory is shown"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
