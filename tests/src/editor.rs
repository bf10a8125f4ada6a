//! Helpers for the editor's UI tests (egui_kittest): the editor opened on a scene, the
//! viewport's pixels and their mean, the mean of what the window shows over the viewport,
//! and a side-bar panel's span, its labels and its GPU-cost figures.

use std::path::Path;

use egui::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{AccessKitNode, NodeT, Queryable};
use lookdev::editor::EditorApp;
use lookdev::state::EditorState;

/// A harness builder for the editor: egui_kittest's own accessibility check is off because
/// egui_dock 0.22 gives its splitters no accessible name (an upstream gap); the tests call
/// [`assert_named`] instead, which checks every other widget.
pub fn editor_harness() -> egui_kittest::HarnessBuilder<EditorApp> {
    Harness::builder().with_accessibility_check(false).wgpu_setup(lookdev::editor::wgpu_setup())
}

/// The editor on `state` in a `size` window (points), after its first frame: it keeps its
/// recovery file, recent list and layout in `state_dir` ([`state_dir`]) and asks for paths
/// with its own modal, never the system's dialogs. A missing graphics adapter fails here
/// with what to install ([`crate::gpu`]).
pub fn editor_on(state: EditorState, size: egui::Vec2, state_dir: &Path) -> Harness<'static, EditorApp> {
    drop(crate::gpu());
    let dir = state_dir.to_path_buf();
    let mut harness = editor_harness().with_size(size).build_eframe(move |cc| {
        let mut app = EditorApp::with_state_dir(cc, state, dir).expect("the editor opens");
        app.files.native_dialogs = false;
        app
    });
    harness.run();
    harness
}

/// The story scene's editor state, as most UI tests start.
pub fn story() -> EditorState {
    EditorState::new(Some("story")).expect("the story scene loads")
}

/// [`editor_on`] the story scene.
pub fn story_editor(size: egui::Vec2, state_dir: &Path) -> Harness<'static, EditorApp> {
    editor_on(story(), size, state_dir)
}

/// Every visible input widget has an accessible name, egui_dock's splitters aside.
pub fn assert_named(harness: &Harness<'_, EditorApp>) {
    let unnamed: Vec<String> = harness.unnamed_widgets().into_iter().filter(|w| !w.starts_with("Splitter")).collect();
    assert!(unnamed.is_empty(), "{} widget(s) lack an accessible name:\n{}", unnamed.len(), unnamed.join("\n"));
}

/// A fresh folder for an editor's state (recovery file, recent list, layout), so that a
/// test never reads or writes the user's.
pub fn state_dir(name: &str) -> std::path::PathBuf {
    crate::temp_dir(&format!("ui-state-{name}"))
}

/// Mean of the R, G and B bytes of RGBA8 pixels.
pub fn mean_rgb(rgba: &[u8]) -> f64 {
    let sum: u64 = rgba.chunks_exact(4).map(|p| u64::from(p[0]) + u64::from(p[1]) + u64::from(p[2])).sum();
    sum as f64 / (rgba.len() / 4 * 3).max(1) as f64
}

/// The renderer's last output in the viewport, RGBA8.
pub fn pixels(harness: &Harness<'_, EditorApp>) -> Vec<u8> {
    harness.state().viewport_pixels().expect("the viewport has rendered a frame and it reads back")
}

/// Mean brightness of the viewport's area in the frame egui drew (what the user sees),
/// below the overlay text along its top edge, with the crop's corners in window pixels.
/// `LOOKDEV_UI_DUMP=DIR` also saves the window and the output there.
pub fn screen_mean_and_crop(harness: &mut Harness<'_, EditorApp>) -> (f64, (u32, u32, u32, u32)) {
    let rect = harness.state().viewport_rect().expect("the viewport was painted");
    let image = harness.render().expect("the harness renders the egui frame with wgpu");
    if let Ok(dir) = std::env::var("LOOKDEV_UI_DUMP") {
        let n = std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0);
        image.save(format!("{dir}/screen-{n}.png")).unwrap();
        let (w, h) = harness.state().viewport_size();
        let out = image::RgbaImage::from_raw(w, h, pixels(harness)).unwrap();
        out.save(format!("{dir}/output-{n}.png")).unwrap();
    }
    let (x0, y0) = (rect.left().ceil() as u32, rect.top().ceil() as u32 + 30);
    let (x1, y1) = (rect.right().floor() as u32, rect.bottom().floor() as u32);
    assert!(x1 > x0 + 64 && y1 > y0 + 64, "the viewport is too small: {rect:?}");
    let crop = image::imageops::crop_imm(&image, x0, y0, x1 - x0, y1 - y0).to_image();
    (mean_rgb(crop.as_raw()), (x0, y0, x1, y1))
}

/// [`screen_mean_and_crop`]'s mean.
pub fn screen_mean(harness: &mut Harness<'_, EditorApp>) -> f64 {
    screen_mean_and_crop(harness).0
}

/// The vertical span of the Look tab's section whose title contains `title`: from its
/// header to the next section's (window points).
pub fn panel_span(harness: &Harness<'_, EditorApp>, title: &str) -> (f64, f64) {
    let panels = lookdev::ui::LOOK_SECTIONS;
    let i = panels.iter().position(|p| p.title.contains(title)).unwrap_or_else(|| panic!("no {title} panel"));
    let top_of = |title: &str| {
        harness
            .query_all_by_label(title)
            .filter_map(|n| n.accesskit_node().bounding_box())
            .map(|r| r.y0)
            .fold(f64::INFINITY, f64::min)
    };
    let top = top_of(panels[i].title);
    assert!(top.is_finite(), "the {title} panel's header is shown");
    let bottom = panels.get(i + 1).map_or(f64::INFINITY, |p| top_of(p.title));
    (top, bottom)
}

/// Whether `node`'s centre lies in `span`.
pub fn in_span(node: &AccessKitNode<'_>, (top, bottom): (f64, f64)) -> bool {
    node.bounding_box().is_some_and(|r| (r.y0 + r.y1) * 0.5 > top && (r.y0 + r.y1) * 0.5 < bottom)
}

/// The labels of the panel `title` whose text satisfies `keep`, top to bottom.
pub fn panel_labels(harness: &Harness<'_, EditorApp>, title: &str, keep: impl Fn(&str) -> bool) -> Vec<String> {
    let span = panel_span(harness, title);
    harness
        .query_all_by(|node| node.role() == Role::Label && in_span(node, span))
        .filter_map(|node| node.value())
        .filter(|v| keep(v))
        .collect()
}

/// The GPU-cost bars' texts of the panel `title` (`ui::pass_costs`), top to bottom: each
/// pass's "1.234 ms" or "—", then the total.
pub fn cost_bars(harness: &Harness<'_, EditorApp>, title: &str) -> Vec<String> {
    let span = panel_span(harness, title);
    harness
        .query_all_by(|node| node.role() == Role::ProgressIndicator && in_span(node, span))
        .filter_map(|node| node.accesskit_node().label())
        .filter(|l| l.ends_with(" ms") || l.trim() == lookdev::ui::pass_costs::NOT_MEASURED)
        .collect()
}

/// [`cost_bars`]' measured figures in milliseconds.
pub fn cost_figures(harness: &Harness<'_, EditorApp>, title: &str) -> Vec<f64> {
    cost_bars(harness, title).iter().filter_map(|v| v.strip_suffix(" ms")?.trim().parse().ok()).collect()
}

/// The shipped sequence's files: the sequence first, then its shots and looks.
pub const SEQUENCE_FILES: [&str; 5] = [
    "story-sequence.sequence.ron",
    "story-dolly-rack-focus.shot.ron",
    "story-side-push.shot.ron",
    "story-closeup.look.ron",
    "warm-dusk.look.ron",
];

/// The shipped sequence and its files, copied into a fresh folder (saving writes them).
pub fn sequence_folder(name: &str) -> std::path::PathBuf {
    let dir = crate::temp_dir(name);
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets");
    for file in SEQUENCE_FILES {
        std::fs::copy(presets.join(file), dir.join(file)).unwrap();
    }
    dir
}

/// The editor on the story scene with the copied sequence in `dir` open (its state in
/// [`state_dir`]`(state)`).
pub fn sequence_editor(dir: &Path, state: &str) -> Harness<'static, EditorApp> {
    let mut editor_state = story();
    lookdev::ui::sequence_menu::open_sequence(&mut editor_state, &dir.join(SEQUENCE_FILES[0]))
        .expect("the sequence opens");
    editor_on(editor_state, egui::Vec2::new(1400.0, 1000.0), &state_dir(state))
}
