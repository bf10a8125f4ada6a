//! Saved files: the shipped look presets load, save and reload equal with stable bytes;
//! version-1 fixtures (never rewritten) migrate; the parameter reference is not stale; the
//! shipped glTF asset imports.

use std::path::{Path, PathBuf};

use lookdev::document::files;
use lookdev_renderer::LookSettings;
use lookdev_renderer::scene::gltf_import;
use lookdev_renderer::settings::{LOOK_VERSION, SsaoQuality, parameters_markdown};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

fn looks_in(dir: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(repo(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".look.ron"))
        .collect();
    out.sort();
    out
}

#[test]
fn shipped_presets_round_trip_with_stable_bytes() {
    let presets = looks_in("presets");
    assert!(presets.len() >= 2, "presets/ should ship at least two looks");
    let dir = lookdev_tests::temp_dir("formats-round-trip");
    for path in presets {
        let loaded = LookSettings::read(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(loaded.warnings.is_empty(), "{}: {:?}", path.display(), loaded.warnings);
        assert_eq!(loaded.migrated_from, None, "{} is not at version {LOOK_VERSION}", path.display());
        let out = dir.join(path.file_name().unwrap());
        files::write_atomic(&out, loaded.value.to_ron_string().as_bytes()).unwrap();
        let first = std::fs::read(&out).unwrap();
        assert_eq!(LookSettings::load(&out).unwrap(), loaded.value, "{}", path.display());
        files::write_atomic(&out, LookSettings::load(&out).unwrap().to_ron_string().as_bytes()).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), first, "{}: save twice, same bytes", path.display());
        assert_eq!(first, std::fs::read(&path).unwrap(), "{}: the shipped file is what lookdev writes", path.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_default_preset_is_the_default_look() {
    let look = LookSettings::load(&repo("presets/default.look.ron")).unwrap();
    assert_eq!(look, LookSettings::default());
}

#[test]
fn version_1_fixtures_migrate() {
    let fixtures = looks_in("tests/fixtures/look-v1");
    assert!(fixtures.len() >= 5);
    for path in &fixtures {
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains("version: 1,"), "{} must stay a version-1 file", path.display());
        let loaded = LookSettings::read(path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded.migrated_from, Some(1), "{}", path.display());
        assert_eq!(loaded.value.version, LOOK_VERSION);
        assert!(loaded.value.validate().is_empty());
        // A migrated preset equals the shipped version-2 preset of the same name.
        let shipped = repo("presets").join(path.file_name().unwrap());
        if shipped.exists() {
            assert_eq!(loaded.value, LookSettings::load(&shipped).unwrap(), "{}", path.display());
            assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        }
    }
    // Version 1 let the High tier override the fields; the migration keeps what rendered.
    let loaded = LookSettings::read(&repo("tests/fixtures/look-v1/tier-overrides-fields.look.ron")).unwrap();
    assert_eq!(loaded.value.ssao.quality, SsaoQuality::High);
    assert_eq!(loaded.value.ssao.effective(), (32, false, 2));
    assert_eq!(loaded.warnings.len(), 2, "{:?}", loaded.warnings);
    assert!(loaded.warnings.iter().any(|w| w.contains("ssao.sample_count = 8 was overridden by quality High")));
}

#[test]
fn the_parameter_reference_is_not_stale() {
    let committed = std::fs::read_to_string(repo("docs/parameters.md")).unwrap_or_default();
    let generated = parameters_markdown();
    if std::env::var_os("LOOKDEV_BLESS").is_some() {
        std::fs::create_dir_all(repo("docs")).unwrap();
        std::fs::write(repo("docs/parameters.md"), &generated).unwrap();
        return;
    }
    assert!(
        committed == generated,
        "docs/parameters.md is stale: run `cargo run -- params --markdown > docs/parameters.md` (or LOOKDEV_BLESS=1 cargo test)"
    );
}

#[test]
fn the_shipped_gltf_asset_imports() {
    let scene = gltf_import::load(&repo("assets/shapes.gltf")).unwrap();
    assert!(!scene.objects.is_empty());
    assert!(scene.camera.is_some());
    assert!(!scene.lights.is_empty());
}

#[test]
fn shipped_shots_and_version_1_shot_fixtures_load() {
    use lookdev::timeline::shot::{SHOT_VERSION, Shot};
    let mut n = 0;
    for dir in ["presets", "tests/fixtures/shot-v1"] {
        for entry in std::fs::read_dir(repo(dir)).unwrap() {
            let path = entry.unwrap().path();
            if !path.to_string_lossy().ends_with(".shot.ron") {
                continue;
            }
            let loaded = Shot::read(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(loaded.warnings.is_empty(), "{}: {:?}", path.display(), loaded.warnings);
            let shot = loaded.value;
            assert_eq!(shot.version, SHOT_VERSION);
            assert!(shot.validate().is_empty());
            assert!(!shot.camera.keys.is_empty(), "{} keys its camera", path.display());
            if let Some(look) = shot.look_path(&path) {
                LookSettings::load(&look).unwrap_or_else(|e| panic!("{}: its look: {e}", path.display()));
            }
            // A shot saved again reads back equal.
            assert_eq!(Shot::parse(&shot.to_ron_string(), "again").unwrap().value, shot);
            n += 1;
        }
    }
    assert!(n >= 4, "two shipped shots and two fixtures");
    // The shipped story shot racks focus from the pedestal (5.5 m) to the hologram (3.1 m).
    let shot = Shot::read(&repo("presets/story-dolly-rack-focus.shot.ron")).unwrap().value;
    let base = LookSettings::load(&repo("presets/story-closeup.look.ron")).unwrap();
    let camera = lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera();
    let start = shot.sample(0.0, &base, &camera).look.dof.focal_depth_m;
    let end = shot.sample(shot.duration_s, &base, &camera).look.dof.focal_depth_m;
    assert!(start > 5.0 && end < 3.5, "{start} -> {end}");
}
