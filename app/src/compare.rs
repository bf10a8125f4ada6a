//! The A/B comparison's state: the look compared with (B, "theirs"), the parameters the
//! user chose to keep as they are, and the viewport's wipe. Not saved with the document;
//! the compare panel (`ui::compare_panel`) draws and edits it, the viewport draws the wipe.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use lookdev_renderer::LookSettings;

/// What `lookdev diff` says of two looks (`a` read from `a_path`, `b` from `b_path`): one
/// line per difference in path order, "path: mine unit -> theirs unit", the parameters and
/// the files a look names (`environment.file`), each file resolved against its own look's
/// folder, so the same HDRI named from two folders is no difference.
pub fn look_diff_lines(
    a: &LookSettings,
    a_path: Option<&Path>,
    b: &LookSettings,
    b_path: Option<&Path>,
) -> Vec<String> {
    let mut lines: Vec<(&str, String)> = a
        .diff(b)
        .iter()
        .map(|d| {
            let unit = if d.param.unit.is_empty() { String::new() } else { format!(" {}", d.param.unit) };
            (d.param.path, format!("{}: {}{unit} -> {}{unit}", d.param.path, d.mine, d.theirs))
        })
        .collect();
    lines.extend(a.file_diffs(a_path, b, b_path).into_iter().map(|d| (d.path, d.to_string())));
    lines.sort_by(|x, y| x.0.cmp(y.0));
    lines.into_iter().map(|(_, line)| line).collect()
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diff_reports_a_different_hdri_file_in_path_order() {
        let a = LookSettings::default();
        let mut b = a.clone();
        b.environment.file = "hdri/studio.hdr".into();
        b.tonemap.exposure_ev = 1.0;
        b.dof.focal_depth_m = 3.0;
        let (pa, pb) = (Path::new("/p/looks/a.look.ron"), Path::new("/p/looks/b.look.ron"));
        assert_eq!(
            look_diff_lines(&a, Some(pa), &b, Some(pb)),
            [
                "dof.focal_depth_m: 36 m -> 3 m",
                "environment.file: (none) -> \"hdri/studio.hdr\"",
                "tonemap.exposure_ev: 0 EV -> 1 EV"
            ]
        );
        // Only the file differs: still a difference.
        let mut c = a.clone();
        c.environment.file = "hdri/night.hdr".into();
        let lines = look_diff_lines(&c, Some(pa), &b, Some(pb));
        assert!(
            lines.contains(&"environment.file: \"hdri/night.hdr\" -> \"hdri/studio.hdr\"".to_string()),
            "{lines:?}"
        );
        // The same HDRI named from another folder is no difference.
        let mut moved = b.clone();
        moved.environment.file = "../looks/hdri/studio.hdr".into();
        let lines = look_diff_lines(&b, Some(pa), &moved, Some(Path::new("/p/shots/b.look.ron")));
        assert!(lines.is_empty(), "{lines:?}");
        assert!(look_diff_lines(&b, Some(pa), &b, Some(pa)).is_empty());
    }
}
