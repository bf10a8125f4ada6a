//! The files a look names (`environment.file`, …): paths relative to the look file as
//! saved, or absolute. [`LookSettings::file_fields_mut`] is the one list of them; saving a
//! look to another folder rebases them over it ([`LookSettings::rebase_files`]) and
//! `lookdev diff` compares them over it ([`LookSettings::file_diffs`]), so a new file field
//! is one more line there.

use std::path::{Component, Path, PathBuf};

use super::LookSettings;

/// One file field whose file differs between two looks (each resolved against its own look
/// file): the field's path and both values as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileDiff {
    /// `environment.file`.
    pub path: &'static str,
    pub mine: String,
    pub theirs: String,
}

impl std::fmt::Display for FileDiff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shown = |s: &str| if s.trim().is_empty() { "(none)".to_string() } else { format!("\"{}\"", s.trim()) };
        write!(f, "{}: {} -> {}", self.path, shown(&self.mine), shown(&self.theirs))
    }
}

impl LookSettings {
    /// Every field of a look that names a file relative to the look file (or absolute;
    /// empty for none), by its path. THE one list: a new file field (`grading.lut_file`) is
    /// added here, and Save As rebases it and `lookdev diff` reports it.
    pub fn file_fields_mut(&mut self) -> Vec<(&'static str, &mut String)> {
        vec![("environment.file", &mut self.environment.file), ("grading.lut_file", &mut self.grading.lut_file)]
    }

    /// [`LookSettings::file_fields_mut`], read only: each field's path and value.
    pub fn file_fields(&self) -> Vec<(&'static str, String)> {
        let mut look = self.clone();
        look.file_fields_mut().into_iter().map(|(path, value)| (path, value.clone())).collect()
    }

    /// The look saved at `from_look` (None: a look from no file, its files relative to the
    /// working folder) is being written to `to_look`: rewrite each relative file so it
    /// names the same file from `to_look`'s folder, relative where a relative path exists
    /// (else absolute). Absolute and empty files stay as they are. Returns whether any
    /// changed.
    pub fn rebase_files(&mut self, from_look: Option<&Path>, to_look: &Path) -> bool {
        let from = folder_of(from_look);
        let to = folder_of(Some(to_look));
        if from == to {
            return false;
        }
        let mut changed = false;
        for (_, file) in self.file_fields_mut() {
            let trimmed = file.trim();
            if trimmed.is_empty() || Path::new(trimmed).is_absolute() {
                continue;
            }
            let target = normalize(&from.join(trimmed));
            let rebased = relative_path(&target, &to).unwrap_or(target);
            let rebased = rebased.to_string_lossy().replace('\\', "/");
            if *file != rebased {
                *file = rebased;
                changed = true;
            }
        }
        changed
    }

    /// The file fields naming different files in `self` (read from `self_look`) and `other`
    /// (read from `other_look`): each resolved against its own look's folder (None: the
    /// working folder), so two looks in different folders naming one HDRI agree.
    pub fn file_diffs(
        &self,
        self_look: Option<&Path>,
        other: &LookSettings,
        other_look: Option<&Path>,
    ) -> Vec<FileDiff> {
        let resolve = |file: &str, look: Option<&Path>| {
            let file = file.trim();
            (!file.is_empty()).then(|| normalize(&folder_of(look).join(file)))
        };
        self.file_fields()
            .into_iter()
            .zip(other.file_fields())
            .filter(|((_, mine), (_, theirs))| resolve(mine, self_look) != resolve(theirs, other_look))
            .map(|((path, mine), (_, theirs))| FileDiff { path, mine, theirs })
            .collect()
    }
}

/// The absolute, normalised folder of the look file `look` (None: the working folder).
fn folder_of(look: Option<&Path>) -> PathBuf {
    let folder = look.and_then(Path::parent).unwrap_or(Path::new(""));
    let folder = if folder.as_os_str().is_empty() { Path::new(".") } else { folder };
    normalize(&std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf()))
}

/// `path` with `.` removed and `dir/..` folded, without reading the disk.
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                let folds = matches!(out.components().next_back(), Some(Component::Normal(_)));
                if folds {
                    out.pop();
                } else if !out.has_root() {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// `target` relative to the folder `from` (both absolute and normalised); None when they
/// share no root (another drive).
fn relative_path(target: &Path, from: &Path) -> Option<PathBuf> {
    let (mut t, mut f) = (target.components().peekable(), from.components().peekable());
    match (t.peek(), f.peek()) {
        (Some(Component::Prefix(a)), Some(Component::Prefix(b))) if a != b => return None,
        _ => {}
    }
    while let (Some(a), Some(b)) = (t.peek(), f.peek()) {
        if a != b {
            break;
        }
        t.next();
        f.next();
    }
    let mut out: PathBuf = f.map(|_| Component::ParentDir).collect();
    out.extend(t);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn look_naming(file: &str) -> LookSettings {
        let mut look = LookSettings::default();
        look.environment.file = file.into();
        look
    }

    #[test]
    fn a_relative_file_is_rebased_to_the_new_folder() {
        let mut look = look_naming("hdri/studio.hdr");
        assert!(look.rebase_files(Some(Path::new("/p/looks/a.look.ron")), Path::new("/p/shots/b.look.ron")));
        assert_eq!(look.environment.file, "../looks/hdri/studio.hdr");
        // Into a folder below: down, with `..` folded.
        let mut look = look_naming("../hdri/./studio.hdr");
        assert!(look.rebase_files(Some(Path::new("/p/looks/a.look.ron")), Path::new("/p/b.look.ron")));
        assert_eq!(look.environment.file, "hdri/studio.hdr");
        // Into the file's own folder.
        let mut look = look_naming("hdri/studio.hdr");
        look.rebase_files(Some(Path::new("/p/a.look.ron")), Path::new("/p/hdri/b.look.ron"));
        assert_eq!(look.environment.file, "studio.hdr");
        // Same folder: nothing changes, not even the spelling.
        let mut look = look_naming("./hdri/studio.hdr");
        assert!(!look.rebase_files(Some(Path::new("/p/a.look.ron")), Path::new("/p/./b.look.ron")));
        assert_eq!(look.environment.file, "./hdri/studio.hdr");
    }

    #[test]
    fn absolute_and_empty_files_stay() {
        let mut look = look_naming("/abs/studio.exr");
        assert!(!look.rebase_files(Some(Path::new("/p/a.look.ron")), Path::new("/q/b.look.ron")));
        assert_eq!(look.environment.file, "/abs/studio.exr");
        let mut look = look_naming("");
        assert!(!look.rebase_files(Some(Path::new("/p/a.look.ron")), Path::new("/q/b.look.ron")));
        assert_eq!(look.environment.file, "");
        let mut look = look_naming("  ");
        look.rebase_files(None, Path::new("/q/b.look.ron"));
        assert_eq!(look.environment.file, "  ");
    }

    #[test]
    fn a_look_from_no_file_is_relative_to_the_working_folder() {
        let here = std::env::current_dir().unwrap();
        let to = here.join("saved/looks/b.look.ron");
        let mut look = look_naming("hdri/studio.hdr");
        assert!(look.rebase_files(None, &to));
        assert_eq!(look.environment.file, "../../hdri/studio.hdr");
        // It resolves from the new look file to the file the working folder named.
        look.environment.source = super::super::EnvironmentSource::Hdri;
        let resolved = look.environment.resolved_file(Some(&to)).unwrap();
        assert_eq!(normalize(&resolved), here.join("hdri/studio.hdr"));
        // A relative look path: relative to the working folder too.
        let mut look = look_naming("studio.hdr");
        look.rebase_files(Some(Path::new("a.look.ron")), Path::new("sub/b.look.ron"));
        assert_eq!(look.environment.file, "../studio.hdr");
    }

    #[test]
    fn rebased_files_resolve_to_the_same_file() {
        let from = Path::new("/p/looks/a/x.look.ron");
        for (file, to) in [
            ("studio.hdr", "/p/y.look.ron"),
            ("../../h/studio.hdr", "/p/looks/a/b/c/y.look.ron"),
            ("sub/studio.hdr", "/q/r/y.look.ron"),
            ("sub/studio.hdr", "/y.look.ron"),
        ] {
            let mut look = look_naming(file);
            look.environment.source = super::super::EnvironmentSource::Hdri;
            let before = normalize(&look.environment.resolved_file(Some(from)).unwrap());
            look.rebase_files(Some(from), Path::new(to));
            let after = normalize(&look.environment.resolved_file(Some(Path::new(to))).unwrap());
            assert_eq!(after, before, "{file} to {to}: {}", look.environment.file);
            assert!(Path::new(&look.environment.file).is_relative());
        }
    }

    #[test]
    fn file_diffs_compare_the_files_named_not_the_spelling() {
        let a = look_naming("hdri/studio.hdr");
        let b = look_naming("../looks/hdri/studio.hdr");
        let (pa, pb) = (Path::new("/p/looks/a.look.ron"), Path::new("/p/shots/b.look.ron"));
        assert!(a.file_diffs(Some(pa), &b, Some(pb)).is_empty(), "the same file from two folders");
        let diffs = a.file_diffs(Some(pb), &b, Some(pa));
        assert_eq!(
            diffs,
            [FileDiff {
                path: "environment.file",
                mine: "hdri/studio.hdr".into(),
                theirs: "../looks/hdri/studio.hdr".into()
            }]
        );
        assert_eq!(diffs[0].to_string(), "environment.file: \"hdri/studio.hdr\" -> \"../looks/hdri/studio.hdr\"");
        let none = LookSettings::default();
        let diffs = none.file_diffs(Some(pa), &a, Some(pa));
        assert_eq!(diffs[0].to_string(), "environment.file: (none) -> \"hdri/studio.hdr\"");
        assert!(none.file_diffs(Some(pa), &none, Some(pb)).is_empty(), "none in both");
        // Every file field has a path that names a look section.
        for (path, _) in none.file_fields() {
            let section = path.split_once('.').unwrap().0;
            assert!(LookSettings::section_keys().contains(&section), "{path}");
        }
    }
}
