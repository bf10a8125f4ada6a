//! The editor's docked layout (egui_dock): the viewport and every panel are tabs that can be
//! dragged, split, closed and reopened from the Window menu. The layout is kept in
//! `layout.ron` in the editor's state folder (beside the recovery file) whenever it
//! changes, and read back at start; "Reset layout" restores [`default_layout`].
//!
//! Tabs know nothing of the state they draw: [`Tab`] is only a name, and the editor's
//! [`TabViewer`](egui_dock::TabViewer) (in editor.rs) draws each one.

use std::path::{Path, PathBuf};

use egui_dock::{DockState, NodeIndex};
use lookdev_renderer::settings::ron_scan::{check_nesting, ron_options};
use serde::{Deserialize, Serialize};

use crate::document::files;

/// One tab of the layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Tab {
    /// The renderer's picture.
    Viewport,
    /// The look: compare (A/B), tone mapping & grading, lighting & shadows, SSAO, depth of
    /// field, as sections ([`crate::ui::LOOK_SECTIONS`]).
    Look,
    /// The scene's objects and lights.
    Scene,
    /// The debug view and the heatmap budget.
    View,
    /// Frame times, each pass's share, render-target memory, rendered and idle frames.
    Stats,
    /// Per-pass GPU timestamps on demand.
    Timing,
    /// Story mode's keys and shots.
    Timeline,
    /// Every message the editor gave (saves, loads, warnings, errors).
    Log,
}

impl Tab {
    /// Every tab, in the Window menu's order.
    pub const ALL: [Tab; 8] =
        [Tab::Viewport, Tab::Look, Tab::Scene, Tab::View, Tab::Stats, Tab::Timing, Tab::Timeline, Tab::Log];

    pub fn title(self) -> &'static str {
        match self {
            Tab::Viewport => "Viewport",
            Tab::Look => "Look",
            Tab::Scene => "Scene",
            Tab::View => "View",
            Tab::Stats => "Stats",
            Tab::Timing => "GPU timing",
            Tab::Timeline => "Timeline",
            Tab::Log => "Log",
        }
    }

    /// What the Window menu says of it.
    pub fn help(self) -> &'static str {
        match self {
            Tab::Viewport => "The rendered picture (always open)",
            Tab::Look => "Compare, tone mapping & grading, lighting & shadows, SSAO and depth of field",
            Tab::Scene => "The scene's objects and lights",
            Tab::View => "The debug view, render scale and heatmap budget",
            Tab::Stats => "Frame times, each pass's share, render-target memory, rendered and idle frames",
            Tab::Timing => "Every pass's GPU time, measured on demand",
            Tab::Timeline => "Story mode: the shot's keys, the playhead and the curves",
            Tab::Log => "Every message: saves, loads, warnings and errors",
        }
    }

    /// The viewport stays: closing it would leave nothing to look at.
    pub fn closeable(self) -> bool {
        self != Tab::Viewport
    }
}

/// The default arrangement: the timeline along the bottom; above it the look down the left
/// with the view and scene below it, the viewport in the middle, and stats, timing and log
/// on the right.
pub fn default_layout() -> DockState<Tab> {
    let mut dock = DockState::new(vec![Tab::Viewport]);
    let surface = dock.main_surface_mut();
    // Each fraction is the share of the first (left or top) of the two.
    let [top, _timeline] = surface.split_below(NodeIndex::root(), 0.68, vec![Tab::Timeline]);
    let [viewport, look] = surface.split_left(top, 0.34, vec![Tab::Look]);
    let [_look, _view] = surface.split_below(look, 0.70, vec![Tab::View, Tab::Scene]);
    let [_viewport, _stats] = surface.split_right(viewport, 0.76, vec![Tab::Stats, Tab::Timing, Tab::Log]);
    dock
}

/// How deep a layout file's brackets nest, down to a corner of a node's rectangle, however
/// the tabs are arranged (egui_dock keeps each tree as a list of its nodes).
pub const LAYOUT_NESTING: usize = 9;

/// The layout file in `state_dir`.
pub fn layout_path(state_dir: &Path) -> PathBuf {
    state_dir.join("layout.ron")
}

/// The layout saved in `state_dir`, or the default one when there is none or it cannot be
/// read (then the second value says why, one sentence). A layout without the viewport
/// gets it back.
pub fn load_layout(state_dir: &Path) -> (DockState<Tab>, Option<String>) {
    let path = layout_path(state_dir);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return (default_layout(), None),
        Err(e) => return (default_layout(), Some(format!("{}: {e}; the default layout is used.", path.display()))),
    };
    if let Err(e) = check_nesting(&text, &path.display().to_string(), "a layout file", LAYOUT_NESTING) {
        return (default_layout(), Some(format!("{e}; the default layout is used.")));
    }
    match ron_options().from_str::<DockState<Tab>>(&text) {
        Ok(mut dock) => {
            if dock.find_tab(&Tab::Viewport).is_none() {
                dock.push_to_first_leaf(Tab::Viewport);
            }
            (dock, None)
        }
        Err(e) => (default_layout(), Some(format!("{}: {e}; the default layout is used.", path.display()))),
    }
}

/// Write `dock` to `state_dir` (atomically).
pub fn save_layout(state_dir: &Path, dock: &DockState<Tab>) -> anyhow::Result<()> {
    std::fs::create_dir_all(state_dir)?;
    let text = ron::ser::to_string_pretty(dock, ron::ser::PrettyConfig::default())?;
    files::write_atomic(&layout_path(state_dir), text.as_bytes())
}

/// Whether `tab` is somewhere in the layout.
pub fn is_open(dock: &DockState<Tab>, tab: Tab) -> bool {
    dock.find_tab(&tab).is_some()
}

/// Open `tab` (into the leaf it belongs with by default when that still exists, else the
/// focused one) and make it the active tab; close it when `open` is false.
pub fn set_open(dock: &mut DockState<Tab>, tab: Tab, open: bool) {
    match (dock.find_tab(&tab), open) {
        (Some(path), true) => {
            let _ = dock.set_active_tab(path);
        }
        (Some(path), false) if tab.closeable() => {
            dock.remove_tab(path);
        }
        (None, true) => {
            // Beside a tab it is shown with by default, when one is open; else in a new
            // strip beside the viewport (the timeline below it, the others to its right).
            let neighbours: &[Tab] = match tab {
                Tab::Scene | Tab::View => &[Tab::View, Tab::Scene, Tab::Look],
                Tab::Stats | Tab::Timing | Tab::Log => &[Tab::Stats, Tab::Timing, Tab::Log],
                Tab::Look => &[Tab::View, Tab::Scene],
                Tab::Timeline | Tab::Viewport => &[],
            };
            match neighbours.iter().find_map(|n| dock.find_tab(n)) {
                Some(path) => {
                    if let Ok(leaf) = dock.leaf_mut(path.node_path()) {
                        leaf.append_tab(tab);
                    }
                }
                None => match dock.find_main_surface_tab(&Tab::Viewport) {
                    Some((node, _)) if tab == Tab::Timeline => {
                        dock.main_surface_mut().split_below(node, 0.66, vec![tab]);
                    }
                    Some((node, _)) => {
                        dock.main_surface_mut().split_right(node, 0.78, vec![tab]);
                    }
                    None => dock.push_to_first_leaf(tab),
                },
            }
            if let Some(path) = dock.find_tab(&tab) {
                let _ = dock.set_active_tab(path);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_layout_has_every_tab_once() {
        let dock = default_layout();
        for tab in Tab::ALL {
            assert_eq!(dock.iter_all_tabs().filter(|(_, t)| **t == tab).count(), 1, "{tab:?}");
        }
    }

    #[test]
    fn closing_and_reopening_a_tab_and_saving_the_layout() {
        let dir = crate::temp_dir("dock");
        let mut dock = default_layout();
        set_open(&mut dock, Tab::Stats, false);
        assert!(!is_open(&dock, Tab::Stats));
        set_open(&mut dock, Tab::Viewport, false);
        assert!(is_open(&dock, Tab::Viewport), "the viewport cannot be closed");
        save_layout(&dir, &dock).unwrap();
        let (loaded, problem) = load_layout(&dir);
        assert!(problem.is_none());
        assert!(!is_open(&loaded, Tab::Stats), "the closed tab stays closed after a restart");
        let mut loaded = loaded;
        set_open(&mut loaded, Tab::Stats, true);
        assert!(is_open(&loaded, Tab::Stats));
        set_open(&mut loaded, Tab::Timeline, false);
        set_open(&mut loaded, Tab::Timeline, true);
        assert!(is_open(&loaded, Tab::Timeline));
        std::fs::write(layout_path(&dir), "(not a layout").unwrap();
        let (fallback, problem) = load_layout(&dir);
        assert!(problem.unwrap().contains("layout.ron"));
        assert_eq!(fallback.iter_all_tabs().count(), Tab::ALL.len());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_layout_nests_as_deep_as_it_says_and_deeper_is_refused() {
        use lookdev_renderer::settings::ron_scan::{MAX_NESTING, nesting_depth};
        let mut floating = default_layout();
        floating.add_window(vec![Tab::Log]);
        for dock in [default_layout(), floating] {
            let text = ron::ser::to_string_pretty(&dock, ron::ser::PrettyConfig::default()).unwrap();
            let depth = nesting_depth(&text, MAX_NESTING).unwrap();
            assert_eq!(depth, LAYOUT_NESTING);
        }
        let dir = crate::temp_dir("dock-deep");
        std::fs::write(layout_path(&dir), "[".repeat(100_000)).unwrap();
        let (fallback, problem) = load_layout(&dir);
        let path = layout_path(&dir).display().to_string();
        assert_eq!(
            problem.unwrap(),
            format!(
                "{path}:1:129: nesting deeper than 128 levels; a layout file needs at most {LAYOUT_NESTING}; the \
                 default layout is used."
            )
        );
        assert_eq!(fallback.iter_all_tabs().count(), Tab::ALL.len());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
