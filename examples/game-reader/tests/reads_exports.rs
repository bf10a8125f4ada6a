//! The reader reads every committed export (`presets/exports/*.game.ron`) and refuses what
//! it must refuse.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn reader(file: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader")).arg(file).output().expect("the reader runs")
}

fn exports() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".game.ron"))
        .collect();
    out.sort();
    out
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lookdev-game-reader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn reads_every_committed_export() {
    let files = exports();
    assert!(files.len() >= 4, "expected the shipped presets' exports, found {files:?}");
    for file in files {
        let out = reader(&file);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{}: {}\n{stderr}", file.display(), out.status);
        let name = file.file_name().unwrap().to_string_lossy().trim_end_matches(".game.ron").to_string();
        assert!(stdout.starts_with(&format!("lookdev.game version 1: look \"{name}\"\n")), "{stdout}");
        for expected in
            ["lighting: ambient (", "shadows: ", "tone mapping: ", "grading: white balance", "ssao: ", "dof: "]
        {
            assert!(stdout.contains(expected), "{}: no {expected:?} in\n{stdout}", file.display());
        }
        assert!(stderr.is_empty(), "{stderr}");
    }
}

#[test]
fn the_summary_shows_the_presets_values() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let out = reader(&dir.join("warm-dusk.game.ron"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(stdout.contains("tone mapping: Filmic at +0.5 EV"), "{stdout}");
    let out = reader(&dir.join("default.game.ron"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("tone mapping: AcesFitted at +0 EV (x1.0000)"), "{stdout}");
    assert!(stdout.contains("ssao: on at 0.5x size, 16 samples (8 wide"), "{stdout}");
    // The default look focuses at 36 m and stays sharp 4 m behind it.
    assert!(stdout.contains("far blur from 40.00 m (full at 76.00 m)"), "{stdout}");
}

#[test]
fn refuses_a_newer_version_and_another_format() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let text = std::fs::read_to_string(dir.join("default.game.ron")).unwrap();

    let newer = scratch("newer.game.ron", &text.replace("format_version: 1,", "format_version: 7,"));
    let out = reader(&newer);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("is lookdev.game version 7, newer than the version 1 this reader knows"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");

    // A newer file may have fields this reader does not know: still the version message.
    let newer_fields = scratch(
        "newer-fields.game.ron",
        &text.replace("format_version: 1,", "format_version: 2,").replace("    look: (", "    shots: [],\n    look: ("),
    );
    let stderr = String::from_utf8_lossy(&reader(&newer_fields).stderr).into_owned();
    assert!(stderr.contains("version 2, newer than"), "{stderr}");

    let other = scratch("other.game.ron", &text.replace("\"lookdev.game\"", "\"something.else\""));
    let out = reader(&other);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("has format \"something.else\""));

    let typo = scratch("typo.game.ron", &text.replace("sun_multiplier", "sun_multiplyer"));
    assert!(!reader(&typo).status.success());
}
