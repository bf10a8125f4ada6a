//! The SSAO panel end to end through egui_kittest: its widgets drive the look, the look
//! drives the viewport's pixels, and the panel shows the GPU cost of the SSAO passes.
//!
//! Opens the real `EditorApp` on the story scene (lavapipe where there is no GPU) with
//! automatic re-measuring off, so the cost readout shows "—" until "Measure SSAO" is pressed; then
//! turns SSAO off with its checkbox (the occluded corners and contacts brighten, nothing
//! darkens), takes that back with Ctrl+Z, drags "Wide strength" to 0 through accessibility
//! (brighter again), checks that the quality tier's custom widgets are disabled until Custom
//! is chosen, and that the view buttons switch the viewport to the AO views.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.
//! With `LOOKDEV_UI_DUMP=DIR` the test writes each window frame it measures to DIR.

use egui::{Key, Modifiers, Role, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use lookdev::editor::EditorApp;
use lookdev::ui::ssao_panel::{NOT_MEASURED, PASS_LABELS};
use lookdev_renderer::DebugView;
use lookdev_renderer::settings::SsaoQuality;
use lookdev_tests::editor::{
    cost_bars, cost_figures, in_span, mean_rgb, panel_labels, panel_span, pixels, screen_mean_and_crop,
};

/// Mean brightness of the viewport's area in the frame egui drew, below the overlay text.
/// Also checks that this area shows the renderer's output bytes as they are: the same region
/// of the output has the same mean (a second sRGB decode would make the window far darker).
fn screen_mean(harness: &mut Harness<'_, EditorApp>) -> f64 {
    let (screen, (x0, y0, x1, y1)) = screen_mean_and_crop(harness);
    let rect = harness.state().viewport_rect().expect("the viewport was painted");
    // The harness draws at one pixel per point, so output pixels map 1:1 onto the rect.
    let (w, h) = harness.state().viewport_size();
    assert_eq!(
        (w, h),
        (rect.width().round() as u32, rect.height().round() as u32),
        "the renderer is sized to the viewport in pixels"
    );
    let output = image::RgbaImage::from_raw(w, h, pixels(harness)).unwrap();
    let (ox, oy) = (x0 - rect.left().floor() as u32, y0 - rect.top().floor() as u32);
    let same = image::imageops::crop_imm(&output, ox, oy, (x1 - x0).min(w - ox), (y1 - y0).min(h - oy)).to_image();
    let output_mean = mean_rgb(same.as_raw());
    assert!(
        (screen - output_mean).abs() < 1.5,
        "the window shows the renderer's sRGB bytes unchanged: window mean {screen:.2}, output mean {output_mean:.2}"
    );
    screen
}

/// (fraction of pixels at least 3/255 brighter in `after`, fraction at least 3/255 darker).
fn brighter_darker(before: &[u8], after: &[u8]) -> (f64, f64) {
    let (mut up, mut down) = (0usize, 0usize);
    for (b, a) in before.chunks_exact(4).zip(after.chunks_exact(4)) {
        let luma = |p: &[u8]| i32::from(p[0]) + i32::from(p[1]) + i32::from(p[2]);
        let d = luma(a) - luma(b);
        if d >= 9 {
            up += 1;
        } else if d <= -9 {
            down += 1;
        }
    }
    let n = (before.len() / 4) as f64;
    (up as f64 / n, down as f64 / n)
}

/// The SSAO panel's widget with `role` and `label`.
fn widget<'h>(harness: &'h Harness<'_, EditorApp>, role: Role, label: &'h str) -> egui_kittest::Node<'h> {
    let span = panel_span(harness, "SSAO");
    let mut found = harness.query_all_by_role_and_label(role, label).filter(|n| in_span(&n.accesskit_node(), span));
    let node = found.next().unwrap_or_else(|| panic!("the SSAO panel has a {role:?} {label:?}"));
    assert!(found.next().is_none(), "one {role:?} {label:?} in the SSAO panel");
    node
}

/// Bring an SSAO-panel widget into view and click it with the mouse.
fn click(harness: &mut Harness<'_, EditorApp>, role: Role, label: &str) {
    widget(harness, role, label).scroll_to_me();
    harness.run();
    widget(harness, role, label).click();
    harness.run();
}

#[test]
fn ssao_panel_drives_viewport_and_shows_gpu_cost() {
    // The harness acquires the adapter; no adapter fails there with install steps.
    let mut state = lookdev_tests::editor::story();
    // Measure only when asked, so the readout starts empty.
    state.profiling.auto = false;
    let dir = lookdev_tests::editor::state_dir("ssao");
    let mut harness = lookdev_tests::editor::editor_on(state, Vec2::new(1100.0, 800.0), &dir);
    assert!(harness.state().state.profiling.available, "the adapter has GPU timestamp queries (lavapipe does)");
    assert!(harness.state().state.look().ssao.enabled, "SSAO is on by default");

    // Nothing measured yet: every figure is a dash.
    assert!(harness.state().state.profiling.last.is_empty());
    assert!(cost_figures(&harness, "SSAO").is_empty(), "no ms figure before a measurement");
    let dashes = cost_bars(&harness, "SSAO").iter().filter(|v| v.trim() == NOT_MEASURED).count();
    assert!(
        dashes > PASS_LABELS.len(),
        "the cost grid shows {NOT_MEASURED} for each pass and the total, found {dashes}"
    );

    // Measure: the panel shows each pass's time and their total.
    let rendered = harness.state().state.frames_rendered;
    click(&mut harness, Role::Button, "Measure SSAO");
    assert!(harness.state().state.frames_rendered > rendered, "Measure renders a frame");
    let timings = harness.state().state.profiling.last.clone();
    for label in PASS_LABELS {
        assert!(timings.iter().any(|t| t.label == label), "the measured frame has the {label:?} pass: {timings:?}");
    }
    let figures = cost_figures(&harness, "SSAO");
    assert!(figures.len() > PASS_LABELS.len(), "a figure per pass and the total: {figures:?}");
    let (passes, total) = figures.split_at(figures.len() - 1);
    let sum: f64 = passes.iter().sum();
    assert!(total[0] > 0.0, "the SSAO passes take GPU time: {figures:?}");
    assert!((sum - total[0]).abs() < 0.01, "the total is the passes' sum: {figures:?}");
    println!("SSAO GPU cost (ms): {figures:?}");

    // Turn SSAO off with its checkbox: occluded areas brighten, nothing gets darker.
    let on = pixels(&harness);
    let on_screen = screen_mean(&mut harness);
    click(&mut harness, Role::CheckBox, "SSAO");
    assert!(!harness.state().state.look().ssao.enabled, "the checkbox turned SSAO off");
    let off = pixels(&harness);
    let (mean_on, mean_off) = (mean_rgb(&on), mean_rgb(&off));
    let (up, down) = brighter_darker(&on, &off);
    println!(
        "SSAO on -> off: mean {mean_on:.2} -> {mean_off:.2}; {:.1}% of pixels brighter, {:.2}% darker",
        up * 100.0,
        down * 100.0
    );
    assert!(mean_off > mean_on + 0.5, "turning SSAO off brightens the viewport: mean {mean_on:.2} -> {mean_off:.2}");
    assert!(up > 0.05, "the occluded areas brighten ({:.1}% of pixels)", up * 100.0);
    assert!(down < 0.002, "AO only darkens, so no pixel may get darker without it ({:.2}%)", down * 100.0);
    let off_screen = screen_mean(&mut harness);
    assert!(off_screen > on_screen + 0.5, "...and the window shows it: {on_screen:.2} -> {off_screen:.2}");

    // Undo covers the panel's edits: Ctrl+Z turns SSAO back on, the same picture returns.
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run();
    assert!(harness.state().state.look().ssao.enabled, "Ctrl+Z undid the checkbox");
    let undone = mean_rgb(&pixels(&harness));
    assert!((undone - mean_on).abs() < 0.05, "the undone look renders as before: {mean_on:.2} vs {undone:.2}");

    // "Wide strength" to 0: the broad darkening goes, the picture brightens.
    widget(&harness, Role::Slider, "Wide strength").set_value_accesskit(0.0);
    harness.run();
    assert_eq!(harness.state().state.look().ssao.wide_strength, 0.0);
    let no_wide = mean_rgb(&pixels(&harness));
    assert!(
        no_wide > mean_on + 0.2 && no_wide < mean_off + 0.05,
        "without the wide set the picture is between full AO and none: {mean_on:.2} < {no_wide:.2} <= {mean_off:.2}"
    );
    assert_eq!(
        panel_labels(&harness, "SSAO", |v| v.starts_with("Measured before the last")).len(),
        1,
        "the readout says its figures predate the change"
    );

    // Under a quality tier the custom widgets are read-only; Custom starts from the tier.
    assert!(
        widget(&harness, Role::Slider, "Samples").accesskit_node().is_disabled(),
        "Samples is disabled under the Medium tier"
    );
    click(&mut harness, Role::ComboBox, "Quality");
    harness.get_by_label("Custom").click();
    harness.run();
    let ssao = harness.state().state.look().ssao.clone();
    assert_eq!(ssao.quality, SsaoQuality::Custom);
    assert_eq!(
        (ssao.sample_count, ssao.full_resolution, ssao.blur_passes),
        SsaoQuality::Medium.preset().unwrap(),
        "Custom starts from the tier that was active"
    );
    assert!(
        !widget(&harness, Role::Slider, "Samples").accesskit_node().is_disabled(),
        "Samples is editable under Custom"
    );

    // The view buttons switch the viewport to the AO views.
    click(&mut harness, Role::Button, "wide");
    assert_eq!(harness.state().state.view, DebugView::SsaoWide);
    click(&mut harness, Role::Button, "final");
    assert_eq!(harness.state().state.view, DebugView::Final);
}
