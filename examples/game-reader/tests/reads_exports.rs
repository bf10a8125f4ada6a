//! The reader reads every committed export (`presets/exports/*.game.ron`, looks, shots and
//! sequences), version-1 to version-4 files and a version-5 environment, and refuses what it must refuse; played back at
//! a sequence time it picks the cut there and never blends across a cut.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn reader(file: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader")).arg(file).output().expect("the reader runs")
}

/// The reader's output playing `file` back at `time_s` (`--at`), which must succeed.
fn played_at(file: &Path, time_s: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
        .arg(file)
        .args(["--at", time_s])
        .output()
        .expect("the reader runs");
    assert!(out.status.success(), "{}: {}", file.display(), String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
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
    assert!(files.len() >= 9, "expected the shipped presets', story shot's and sequence's exports, found {files:?}");
    for file in files {
        let out = reader(&file);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{}: {}\n{stderr}", file.display(), out.status);
        let name = file.file_name().unwrap().to_string_lossy().trim_end_matches(".game.ron").to_string();
        let first = stdout.lines().next().unwrap_or_default();
        let shot_export = first.starts_with("lookdev.game version 5: shot export \"");
        let sequence_export = first.starts_with("lookdev.game version 5: sequence export \"");
        if sequence_export {
            assert!(name.starts_with(first.split('"').nth(1).unwrap()), "{}: {first}", file.display());
            assert!(stdout.contains("\nsequence \"") && stdout.contains("\n  cut 0: 0 to "), "{stdout}");
        } else if shot_export {
            // The source is the shot's name; the file may add `.baked-24`.
            let source = first.split('"').nth(1).unwrap();
            assert!(name.starts_with(source), "{}: {first}", file.display());
            assert!(stdout.contains("\nshot \"") && stdout.contains("  camera path: ("), "{stdout}");
        } else if stdout.contains("\nlook volumes: ") {
            // A look with the volumes it blends by: the source is the look's name.
            assert!(first.starts_with("lookdev.game version 5: look \""), "{stdout}");
            assert!(stdout.contains("\n  warm corner: weight 1.00"), "{stdout}");
        } else {
            assert_eq!(first, format!("lookdev.game version 5: look \"{name}\""), "{stdout}");
            assert!(!stdout.contains("\nshot \""), "{stdout}");
        }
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
fn the_summary_shows_the_story_shot() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    for (file, contents) in [
        ("story-dolly-rack-focus.game.ron", "  keys: 3 camera keys, 3 tracks with 8 keys (dof.focal_depth_m, "),
        (
            "story-dolly-rack-focus.baked-24.game.ron",
            "  baked at 24 samples/s: 145 samples of the camera and 3 values (",
        ),
    ] {
        let out = reader(&dir.join(file));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{file}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(
            stdout.starts_with("lookdev.game version 5: shot export \"story-dolly-rack-focus\" (1 shot, "),
            "{stdout}"
        );
        // The look it starts from: story-closeup's.
        assert!(stdout.contains("tone mapping: "), "{stdout}");
        assert!(stdout.contains("shot \"story dolly with a rack focus\": 6 s at 24 fps on scene story"), "{stdout}");
        assert!(stdout.contains(contents), "{file}: {stdout}");
        assert!(stdout.contains("  camera path: (2.800, 2.300, 2.800) -> (1.700, 1.550, 1.500)"), "{stdout}");
    }
}

/// The look's environment block of an export's text, from its `environment:` line to its
/// closing one.
fn environment_block(text: &str) -> &str {
    let start = text.find("        environment: Some((\n").expect("a version-5 look has its environment");
    let end = start + text[start..].find("\n        )),\n").unwrap() + "\n        )),\n".len();
    &text[start..end]
}

#[test]
fn reads_version_1_to_4_files() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let text = std::fs::read_to_string(dir.join("default.game.ron")).unwrap();
    assert!(text.contains("format_version: 5,") && text.contains("    shots: [],\n    sequences: [],\n"));
    // A version-4 file is one without the look's `environment`; a look export without
    // volumes is a version-3 one as well; a version-2 file is one without `sequences`, a
    // version-1 file one without `shots` either.
    let v4 = text.replace("format_version: 5,", "format_version: 4,").replace(environment_block(&text), "");
    assert!(!v4.contains("environment"), "{v4}");
    let v3 = v4.replace("format_version: 4,", "format_version: 3,");
    let v2 = v3.replace("format_version: 3,", "format_version: 2,").replace("    sequences: [],\n", "");
    let v1 = v2.replace("format_version: 2,", "format_version: 1,").replace("    shots: [],\n", "");
    for (version, text) in [(4, v4), (3, v3), (2, v2), (1, v1)] {
        let out = reader(&scratch(&format!("v{version}.game.ron"), &text));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(stdout.starts_with(&format!("lookdev.game version {version}: look \"default\"\n")), "{stdout}");
        assert!(stdout.contains("far blur from 40.00 m (full at 76.00 m)"), "{stdout}");
        assert!(!stdout.contains("environment:"), "{stdout}");
    }
}

/// A version-5 look lit by an HDRI whose coefficients are a uniform radiance of 1 (only
/// `c_0 = pi / Y_0`), at +1 EV: the irradiance is 2 pi at every normal, and a white
/// Lambertian surface reflects 2.
#[test]
fn reads_a_version_5_environment_and_evaluates_its_irradiance() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let text = std::fs::read_to_string(dir.join("default.game.ron")).unwrap();
    let flat = reader(&dir.join("default.game.ron"));
    let stdout = String::from_utf8_lossy(&flat.stdout);
    assert!(stdout.contains("\nenvironment: Flat\n"), "{stdout}");
    let c0 = std::f32::consts::PI / 0.282095;
    let mut coefficients = vec![format!("({c0}, {c0}, {c0})")];
    coefficients.extend(std::iter::repeat_n("(0.0, 0.0, 0.0)".to_string(), 8));
    let hdri = format!(
        "        environment: Some((
            source: \"Hdri\",
            file: Some(\"../hdri/white.hdr\"),
            rotation_deg: 90.0,
            intensity_ev: 1.0,
            intensity_multiplier: 2.0,
            background: \"Blurred\",
            background_blur: 0.25,
            sky_sun_direction: None,
            irradiance_sh: Some(({})),
        )),\n",
        coefficients.join(", ")
    );
    let file = scratch("hdri.game.ron", &text.replace(environment_block(&text), &hdri));
    let out = reader(&file);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        stdout.contains(
            "\nenvironment: Hdri \"../hdri/white.hdr\", rotation 90 deg, intensity +1 EV (x2.0000), background Blurred at roughness 0.25, irradiance up (6.283, 6.283, 6.283) down (6.283, 6.283, 6.283)\n"
        ),
        "{stdout}"
    );
    for normal in ["0,1,0", "1,-2,0.5"] {
        let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
            .arg(&file)
            .args(["--irradiance", normal])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(
            stdout.contains(
                ": (6.283, 6.283, 6.283) (linear RGB); a white Lambertian surface reflects (2.000, 2.000, 2.000)"
            ),
            "{stdout}"
        );
    }
    // A flat look has no coefficients: one sentence.
    let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
        .arg(dir.join("default.game.ron"))
        .args(["--irradiance", "0,1,0"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("the environment is Flat: no irradiance"), "{stderr}");
    // A typo in the environment is refused as any other field.
    let typo = scratch("env-typo.game.ron", &text.replace("irradiance_sh:", "irradiance_hs:"));
    assert!(!reader(&typo).status.success());
}

#[test]
fn the_summary_shows_the_sequences_cuts() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let out = reader(&dir.join("story-sequence.game.ron"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.starts_with("lookdev.game version 5: sequence export \"story-sequence\" (3 cuts, "), "{stdout}");
    for cut in [
        "  cut 0: 0 to 2 s, story-dolly-rack-focus.shot.ron from 0 to 2 s, tone mapping AcesFitted at +0 EV\n",
        "  cut 1: 2 to 5 s, story-side-push.shot.ron from 0 to 3 s, tone mapping Filmic at +0.5 EV\n",
        "  cut 2: 5 to 7 s, story-dolly-rack-focus.shot.ron from 4 to 6 s, tone mapping AcesFitted at +0 EV\n",
    ] {
        assert!(stdout.contains(cut), "{cut:?} in\n{stdout}");
    }
}

#[test]
fn a_sequence_played_back_switches_at_the_cut_and_never_blends_across_it() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    for file in ["story-sequence.game.ron", "story-sequence.baked-24.game.ron"] {
        let file = dir.join(file);
        // Frame 47 at 24 fps: the dolly's last frame of the first cut.
        let before = played_at(&file, &(47.0f32 / 24.0).to_string());
        assert!(before.contains(": cut 0 (story-dolly-rack-focus.shot.ron) at shot time 1.9583"), "{before}");
        assert!(before.contains("camera: position (2.448, 2.067, 2.391)") && before.contains("AcesFitted"), "{before}");
        // Just before the cut: still the dolly, near its 2 s position, nothing of the next cut's.
        let just_before = played_at(&file, "1.9999");
        assert!(
            just_before.contains(": cut 0 ") && just_before.contains("position (2.437, 2.059, 2.378)"),
            "{just_before}"
        );
        // On the cut (frame 48): the side push's first key and the warm-dusk look, at once.
        let on = played_at(&file, "2");
        assert!(on.contains(": cut 1 (story-side-push.shot.ron) at shot time 0 s"), "{on}");
        assert!(on.contains("camera: position (2.600, 1.200, 0.400)") && on.contains("fov 38.000 deg"), "{on}");
        assert!(on.contains("look: tone mapping Filmic at +0.5 EV"), "{on}");
        assert!(on.contains("values: dof.focal_depth_m = 3.6000\n"), "{on}");
        // The third cut starts 4 s into the dolly.
        let third = played_at(&file, "5");
        assert!(third.contains(": cut 2 (story-dolly-rack-focus.shot.ron) at shot time 4 s"), "{third}");
        assert!(third.contains("dof.focal_depth_m = 3.1120"), "{third}");
    }
    // Keys and samples agree at another frame (78).
    let keys = played_at(&dir.join("story-sequence.game.ron"), "3.25");
    let baked = played_at(&dir.join("story-sequence.baked-24.game.ron"), "3.25");
    let camera = |text: &str| text.lines().nth(1).unwrap().split(", orientation").next().unwrap().to_string();
    assert_eq!(camera(&keys), camera(&baked));
    // Past the end, one sentence.
    let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
        .arg(dir.join("story-sequence.game.ron"))
        .args(["--at", "7"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("7 s is outside the sequence"), "{stderr}");
}

#[test]
fn refuses_a_newer_version_and_another_format() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let text = std::fs::read_to_string(dir.join("default.game.ron")).unwrap();

    let newer = scratch("newer.game.ron", &text.replace("format_version: 5,", "format_version: 7,"));
    let out = reader(&newer);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("is lookdev.game version 7, newer than the version 5 this reader knows"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");

    // A newer file may have fields this reader does not know: still the version message.
    let newer_fields = scratch(
        "newer-fields.game.ron",
        &text
            .replace("format_version: 5,", "format_version: 6,")
            .replace("    look: (", "    lights: [],\n    look: ("),
    );
    let stderr = String::from_utf8_lossy(&reader(&newer_fields).stderr).into_owned();
    assert!(stderr.contains("version 6, newer than"), "{stderr}");

    let other = scratch("other.game.ron", &text.replace("\"lookdev.game\"", "\"something.else\""));
    let out = reader(&other);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("has format \"something.else\""));

    let typo = scratch("typo.game.ron", &text.replace("sun_multiplier", "sun_multiplyer"));
    assert!(!reader(&typo).status.success());

    // A shot export with a typo in a key is refused too.
    let shot = std::fs::read_to_string(dir.join("story-dolly-rack-focus.game.ron")).unwrap();
    let typo = scratch("shot-typo.game.ron", &shot.replace("fov_in_slope", "fov_inslope"));
    let out = reader(&typo);
    assert!(!out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn refuses_deep_nesting_in_one_sentence() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let text = std::fs::read_to_string(dir.join("default.game.ron")).unwrap();
    let deep = "[".repeat(100_000);
    for (name, text, says) in [
        ("deep.game.ron", deep.clone(), "is not a lookdev game export"),
        ("deep-look.game.ron", text.replace("    look: (", &format!("    look: {deep}")), "nested too deep"),
        (
            "deep-field.game.ron",
            text.replace("    look: (", &format!("    lights: {deep}\n    look: (")),
            "nested too deep",
        ),
    ] {
        let path = scratch(name, &text);
        let out = reader(&path);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name}");
        assert!(stderr.contains(&path.display().to_string()) && stderr.contains(says), "{name}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{name}: {stderr}");
    }
}

#[test]
fn the_volumes_blend_as_lookdevs_at_a_thousand_positions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/exports");
    let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
        .arg(dir.join("story-volumes.game.ron"))
        .arg("--check-blend")
        .arg(dir.join("story-volumes.blend-check.ron"))
        .output()
        .expect("the reader runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.starts_with("1000 positions agree with lookdev's blend"), "{stdout}");
    // An export without volumes says so in one sentence.
    let out = Command::new(env!("CARGO_BIN_EXE_lookdev-game-reader"))
        .arg(dir.join("default.game.ron"))
        .arg("--check-blend")
        .arg(dir.join("story-volumes.blend-check.ron"))
        .output()
        .expect("the reader runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("has no look volumes"));
}
