//! The A/B comparison's state: the look compared with (B, "theirs"), the parameters the
//! user chose to keep as they are, and the viewport's wipe. Not saved with the document;
//! the compare panel (`ui::compare_panel`) draws and edits it, the viewport draws the wipe.

use std::collections::BTreeSet;
use std::path::PathBuf;

use lookdev_renderer::LookSettings;

/// The look being compared with, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareState {
    /// Where look B came from.
    pub path: PathBuf,
    pub theirs: LookSettings,
    /// Paths the user chose to keep as they are ("keep mine"): not listed any more.
    pub kept: BTreeSet<&'static str>,
    /// Show the A/B wipe in the viewport.
    pub wipe: bool,
    /// Where the wipe's line is, as a fraction of the viewport's width (A left of it).
    pub split: f32,
}

impl CompareState {
    pub fn new(path: PathBuf, theirs: LookSettings) -> CompareState {
        CompareState { path, theirs, kept: BTreeSet::new(), wipe: true, split: 0.5 }
    }

    /// B's name for labels: the file name.
    pub fn name(&self) -> String {
        self.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "B".into())
    }
}

/// The comparison in the editor state: the active one, if any, and whether the user asked
/// for a look to compare with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Compare {
    pub active: Option<CompareState>,
    /// "Compare with…" was clicked: the File UI asks for the path.
    pub wants_path: bool,
}
