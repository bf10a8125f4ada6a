//! Saved files: the shipped look presets load and validate, a look round-trips through an
//! atomic save, and the shipped glTF asset imports.

use std::path::Path;

use lookdev_renderer::LookSettings;
use lookdev_renderer::scene::gltf_import;

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

#[test]
fn shipped_presets_load_and_validate() {
    let mut count = 0;
    for entry in std::fs::read_dir(repo("presets")).unwrap() {
        let path = entry.unwrap().path();
        if path.to_string_lossy().ends_with(".look.ron") {
            let look = LookSettings::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(look.validate().is_empty(), "{}: {:?}", path.display(), look.validate());
            count += 1;
        }
    }
    assert!(count >= 2, "presets/ should ship at least two looks");
}

#[test]
fn the_default_preset_is_the_default_look() {
    let look = LookSettings::load(&repo("presets/default.look.ron")).unwrap();
    assert_eq!(look, LookSettings::default());
}

#[test]
fn a_look_survives_an_atomic_save() {
    let dir = std::env::temp_dir().join(format!("lookdev-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("x.look.ron");
    let mut look = LookSettings::default();
    look.tonemap.exposure_ev = 1.25;
    look.heatmap.budget = 12;
    look.save_atomic(&path).unwrap();
    assert_eq!(LookSettings::load(&path).unwrap(), look);
    let names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, vec!["x.look.ron".to_string()], "no temporary files are left");
}

#[test]
fn the_shipped_gltf_asset_imports() {
    let scene = gltf_import::load(&repo("assets/shapes.gltf")).unwrap();
    assert!(!scene.objects.is_empty());
    assert!(scene.camera.is_some());
    assert!(!scene.lights.is_empty());
}
