//! `lookdev export --shot` end to end: the real binary exports the shipped story shot baked
//! at 24 samples per second and as keys, and refuses bad arguments with one sentence.

mod common;
use common::*;

use std::path::{Path, PathBuf};

use lookdev::export::{GameAnimation, from_ron_str};
use lookdev::timeline::shot::Shot;

fn story_shot() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story-dolly-rack-focus.shot.ron")
}

#[test]
fn baked_at_24_the_sample_at_2_5_s_is_the_focal_depth_key() {
    let dir = out_dir("baked");
    let out = dir.join("dolly.baked-24.game.ron");
    run_ok(lookdev().args(["export", "--shot"]).arg(story_shot()).args(["--bake", "24", "--out"]).arg(&out));
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "dolly").unwrap();
    assert_eq!(export.format_version, lookdev::export::GAME_FORMAT_VERSION);
    assert_eq!(export.source, "story-dolly-rack-focus");
    let [shot] = export.shots.as_slice() else { panic!("one shot expected: {:?}", export.shots) };
    let GameAnimation::Baked { fps, samples, .. } = &shot.animation else { panic!("not baked: {:?}", shot.animation) };
    assert_eq!(*fps, 24.0);
    assert_eq!(samples.len(), 6 * 24 + 1);

    // The shot keys dof.focal_depth_m at 2.5 s, which is on the 24/s grid (sample 60).
    let source = Shot::read(&story_shot()).unwrap().value;
    let track = source.track("dof.focal_depth_m").expect("the shot keys the focal depth");
    let key = track.keys.iter().find(|k| k.time_s == 2.5).expect("a focal depth key at 2.5 s");
    let sample = samples.iter().find(|s| s.time_s == 2.5).expect("a sample at 2.5 s");
    assert_eq!(sample.values["dof.focal_depth_m"], key.value);
    assert_eq!(samples[60].time_s, 2.5);
    // And it is the camera lookdev renders at that time.
    let eye = source.camera_at(2.5).unwrap().eye;
    assert_eq!(sample.position, eye.to_array());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn keys_export_writes_the_shots_keys() {
    let dir = out_dir("keys");
    let out = dir.join("dolly.game.ron");
    run_ok(lookdev().args(["export", "--shot"]).arg(story_shot()).arg("--out").arg(&out));
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "dolly").unwrap();
    let GameAnimation::Keys { camera, tracks } = &export.shots[0].animation else { panic!("not keys") };
    assert_eq!(camera.len(), 3);
    assert_eq!(
        tracks.iter().map(|t| t.path.as_str()).collect::<Vec<_>>(),
        ["dof.focal_depth_m", "dof.no_blur_range_m", "dof.max_blur_range_m"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_are_one_sentence() {
    let dir = out_dir("errors");
    let out = dir.join("x.game.ron");
    let line = run_err(lookdev().args(["export", "--shot"]).arg(story_shot()).args(["--bake", "0", "--out"]).arg(&out));
    assert_eq!(line, "lookdev: --bake 0 must be more than 0 and at most 1000 samples per second");
    let line =
        run_err(lookdev().args(["export", "--shot"]).arg(story_shot()).args(["--bake", "5000", "--out"]).arg(&out));
    assert!(line.contains("at most 1000"), "{line}");

    let look = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/warm-dusk.look.ron");
    let line =
        run_err(lookdev().args(["export", "--shot"]).arg(story_shot()).arg("--look").arg(&look).arg("--out").arg(&out));
    assert_eq!(line, "lookdev: give only one of --look, --shot and --sequence to export");

    let line = run_err(lookdev().args(["export", "--shot"]).arg(dir.join("missing.shot.ron")).arg("--out").arg(&out));
    assert!(line.contains("missing.shot.ron"), "{line}");
    let line = run_err(
        lookdev().args(["export", "--shot"]).arg(story_shot()).arg("--out").arg(dir.join("nowhere").join("x.game.ron")),
    );
    assert!(line.contains("does not exist"), "{line}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shots_look_is_read_beside_it_and_its_warnings_go_to_stderr() {
    let dir = out_dir("warnings");
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets");
    let look = std::fs::read_to_string(presets.join("story-closeup.look.ron")).unwrap();
    let partial: String = look.lines().filter(|l| !l.contains("focal_depth_m")).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("story-closeup.look.ron"), partial).unwrap();
    let shot = dir.join("dolly.shot.ron");
    std::fs::copy(story_shot(), &shot).unwrap();
    let out_file = dir.join("dolly.game.ron");
    let out = lookdev().args(["export", "--shot"]).arg(&shot).arg("--out").arg(&out_file).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.lines().any(|l| l.starts_with("lookdev: warning: ") && l.contains("`dof.focal_depth_m` is missing")),
        "{stderr}"
    );
    let export = from_ron_str(&std::fs::read_to_string(&out_file).unwrap(), "dolly").unwrap();
    // The look without its focal depth: the default 36 m.
    assert_eq!(export.shots[0].base_values["dof.focal_depth_m"], 36.0);
    let _ = std::fs::remove_dir_all(&dir);
}
