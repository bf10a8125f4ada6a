#![allow(clippy::field_reassign_with_default)]

use glam::Quat;
use lookdev_renderer::Camera;
use lookdev_renderer::reference::{ssao, tonemap};

use super::*;
use crate::timeline::curve::{self, Interpolation, ScalarKey};
use crate::timeline::shot::{CameraKey, ParamTrack, Shot, orientation_of};
use lookdev_renderer::settings::{DofSettings, ToneOperator};

pub(super) fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn presets() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(workspace().join("presets"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".look.ron"))
        .collect();
    out.sort();
    assert!(!out.is_empty());
    out
}

fn depths() -> impl Iterator<Item = f32> {
    // Dense near the camera, then out to 10 km.
    (0..=4000).map(|i| i as f32 * 0.025).chain((1..=1000).map(|i| 100.0 + i as f32 * 9.9))
}

fn assert_curve_matches(d: &DofSettings) {
    let look = LookSettings { dof: d.clone(), ..Default::default() };
    let exported = look_export(&look, "t").look.dof;
    // f32 rounding of the linear form grows with |bias| (a far focus over a short ramp).
    let tolerance = 2e-6 * (1.0 + exported.far.bias.abs() + exported.near.map_or(0.0, |n| n.bias.abs()));
    for depth in depths() {
        let expected = lookdev_renderer::reference::dof::coc(depth, d);
        let got = exported.coc(depth);
        assert!((got - expected).abs() <= tolerance, "{d:?} at {depth} m: {got} != {expected}");
        let by_hand = (depth * exported.far.scale + exported.far.bias).clamp(0.0, 1.0);
        if d.enabled && !d.near_enabled {
            assert!((by_hand - expected).abs() <= tolerance, "{d:?} at {depth} m");
        }
    }
}

#[test]
fn coc_curve_equals_the_renderers_at_many_depths() {
    for preset in presets() {
        assert_curve_matches(&LookSettings::load(&preset).unwrap().dof);
    }
    let base = DofSettings::default();
    assert_curve_matches(&base);
    assert_curve_matches(&DofSettings { enabled: false, ..base.clone() });
    assert_curve_matches(&DofSettings { near_enabled: true, ..base.clone() });
    assert_curve_matches(&DofSettings { dof_amount: 0.0, near_amount: 0.0, near_enabled: true, ..base.clone() });
    for focal in [0.0, 0.3, 2.0, 10.0, 36.0, 250.0] {
        for (no_blur, max_blur) in [(0.0, 0.5), (1.0, 7.0), (4.0, 40.0), (20.0, 300.0)] {
            for amount in [0.25, 1.0, 3.5] {
                assert_curve_matches(&DofSettings {
                    focal_depth_m: focal,
                    no_blur_range_m: no_blur,
                    max_blur_range_m: max_blur,
                    dof_amount: amount,
                    near_enabled: true,
                    near_amount: amount * 0.5,
                    near_no_blur_range_m: no_blur * 0.5,
                    near_max_blur_range_m: max_blur * 0.5,
                    ..base.clone()
                });
            }
        }
    }
}

#[test]
fn coc_curve_matches_the_brief_formula() {
    let d = lookdev_renderer::reference::dof::worked_example();
    let e = look_export(&LookSettings { dof: d, ..Default::default() }, "t").look.dof;
    // far: scale = amount / (max - no), bias = -amount * (focal + no) / (max - no)
    assert_eq!(e.far, GameCocCurve { scale: 0.25, bias: -3.0 });
    // near: scale = -amount / (max - no), bias = amount * (focal - no) / (max - no)
    assert_eq!(e.near, Some(GameCocCurve { scale: -0.125, bias: 1.125 }));
    assert!((e.coc(13.0) - 0.25).abs() < 1e-6);
    assert!((e.coc(7.0) - 0.25).abs() < 1e-6);
    assert_eq!(e.coc(10.0), 0.0);
    assert_eq!(e.level_sigmas_px_at_720, [20.0 / 6.0, 20.0 / 3.0, 10.0]);
}

#[test]
fn values_are_resolved_as_the_renderer_resolves_them() {
    let mut look = LookSettings::default();
    look.lighting.ambient_color = [0.5, 0.25, 1.0];
    look.lighting.ambient_intensity = 2.0;
    look.tonemap.operator = ToneOperator::Filmic;
    look.tonemap.exposure_ev = -1.5;
    look.grading.temperature = 40.0;
    look.grading.tint = -10.0;
    look.grading.gamma = [2.0, 0.5, 1.0];
    look.ssao.full_resolution = true;
    look.ssao.sample_count = 12;
    look.ssao.wide_fraction = 0.25;
    let e = look_export(&look, "t").look;
    assert_eq!(e.lighting.ambient_rgb, [1.0, 0.5, 2.0]);
    assert_eq!(e.tonemap.operator, "Filmic");
    assert_eq!(e.tonemap.exposure_multiplier, 2f32.powf(-1.5));
    assert_eq!(e.grading.white_balance_matrix, tonemap::white_balance_matrix(40.0, -10.0));
    assert_eq!(e.grading.inv_gamma, [0.5, 2.0, 1.0]);
    assert_eq!(e.ssao.resolution_scale, 1.0);
    assert_eq!((e.ssao.sample_count, e.ssao.wide_count, e.ssao.tight_count), (12, 3, 9));
    // The kernel is the one the SSAO pass uploads, split into its two sets.
    let kernel = ssao::kernel(12, look.ssao.wide_count(12));
    let flat: Vec<[f32; 3]> = e.ssao.wide_kernel.iter().chain(&e.ssao.tight_kernel).copied().collect();
    assert_eq!(flat, kernel.iter().map(|k| [k[0], k[1], k[2]]).collect::<Vec<_>>());
    assert_eq!(e.ssao.reflection_vectors.len(), 16);
    for v in &e.ssao.reflection_vectors {
        assert!(((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() - 1.0).abs() < 1e-5);
    }
    assert_eq!(e.ssao.apply, "AmbientOnly");
    assert_eq!(e.ssao.wide_falloff_m, look.ssao.falloff_scale * look.ssao.wide_radius_m);
    let d = look_export(&LookSettings::default(), "t").look;
    assert_eq!(d.ssao.resolution_scale, 0.5);
    assert_eq!(d.ssao.wide_count + d.ssao.tight_count, 16);
    assert!(d.dof.near.is_none());
}

#[test]
fn ron_round_trips_with_stable_bytes() {
    let mut look = LookSettings::default();
    look.dof.near_enabled = true;
    let export = look_export(&look, "default");
    let text = to_ron_string(&export);
    assert_eq!(text, to_ron_string(&look_export(&look, "default")));
    assert!(text.starts_with("// lookdev game export"));
    assert!(text.contains("format: \"lookdev.game\""), "{text}");
    assert!(text.contains(&format!("format_version: {GAME_FORMAT_VERSION},")), "{text}");
    assert!(text.contains("    shots: [],\n    sequences: [],\n"), "{text}");
    assert_eq!(from_ron_str(&text, "x.game.ron").unwrap(), export);
}

/// The look's environment block of an export's text, from its `environment:` line to its
/// closing one.
pub(super) fn environment_block(text: &str) -> &str {
    let start = text.find("        environment: Some((\n").expect("a version-5 look has its environment");
    let end = start + text[start..].find("\n        )),\n").unwrap() + "\n        )),\n".len();
    &text[start..end]
}

#[test]
fn version_1_to_4_files_still_read() {
    let export = look_export(&LookSettings::default(), "d");
    let v5 = to_ron_string(&export);
    // Version 4 had no look `environment`, version 3 no `volumes` (a look export without
    // them writes none either), version 2 no `sequences`, version 1 no `shots` either.
    let v4 = v5
        .replace(&format!("format_version: {GAME_FORMAT_VERSION},"), "format_version: 4,")
        .replace(environment_block(&v5), "");
    assert!(!v4.contains("environment") && !v4.contains("irradiance_sh"), "{v4}");
    let v3 = v4.replace("format_version: 4,", "format_version: 3,");
    assert!(!v3.contains("volumes"), "{v3}");
    let v2 = v3.replace("format_version: 3,", "format_version: 2,").replace("    sequences: [],\n", "");
    let v1 = v2.replace("format_version: 2,", "format_version: 1,").replace("    shots: [],\n", "");
    assert!(!v2.contains("sequences") && !v1.contains("shots"), "{v1}");
    let mut old = export.clone();
    old.look.environment = None;
    for (version, text) in [(4, v4), (3, v3), (2, v2), (1, v1)] {
        let read = from_ron_str(&text, "old.game.ron").unwrap();
        assert_eq!(read, GameExport { format_version: version, ..old.clone() });
    }
}

#[test]
fn reading_refuses_newer_versions_other_formats_and_unknown_fields() {
    let text = to_ron_string(&look_export(&LookSettings::default(), "d"));
    let v = GAME_FORMAT_VERSION;
    let newer = text.replace(&format!("format_version: {v},"), &format!("format_version: {},", v + 1));
    let err = from_ron_str(&newer, "x.game.ron").unwrap_err().to_string();
    assert_eq!(err, format!("x.game.ron is lookdev.game version {}, and this build reads versions 1 to {v}", v + 1));
    let other = text.replace("\"lookdev.game\"", "\"other\"");
    assert!(from_ron_str(&other, "x").unwrap_err().to_string().contains("not \"lookdev.game\""));
    let typo = text.replace("sun_multiplier", "sun_multiplyer");
    assert!(from_ron_str(&typo, "x").is_err());
}

#[test]
fn shipped_exports_are_up_to_date() {
    let dir = workspace().join("presets").join("exports");
    let bless = std::env::var_os("LOOKDEV_BLESS").is_some_and(|v| v == "1");
    if bless {
        std::fs::create_dir_all(&dir).unwrap();
    }
    let mut expected_names = Vec::new();
    let mut stale = Vec::new();
    for preset in presets() {
        let name = look_name(&preset);
        let loaded = LookSettings::read(&preset).unwrap();
        assert!(loaded.warnings.is_empty(), "{}: {:?}", preset.display(), loaded.warnings);
        let text = to_ron_string(&look_export(&loaded.value, &name));
        let path = dir.join(format!("{name}{GAME_EXTENSION}"));
        expected_names.push(format!("{name}{GAME_EXTENSION}"));
        if bless {
            // Not write_atomic: no .bak files beside the committed exports.
            std::fs::write(&path, &text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.display().to_string());
        }
    }
    // The shipped story shot and sequence, as keys and baked at 24 samples per second.
    let shot = workspace().join("presets/story-dolly-rack-focus.shot.ron");
    let sequence = workspace().join("presets/story-sequence.sequence.ron");
    let timed: [(&Path, ReadTimed, Option<f32>, &str); 4] = [
        (&shot, read_shot_export, None, "story-dolly-rack-focus.game.ron"),
        (&shot, read_shot_export, Some(24.0), "story-dolly-rack-focus.baked-24.game.ron"),
        (&sequence, read_sequence_export, None, "story-sequence.game.ron"),
        (&sequence, read_sequence_export, Some(24.0), "story-sequence.baked-24.game.ron"),
    ];
    // The story room's look volumes over the default look (format version 4).
    let volumes = crate::volumes::VolumeSet::read(&workspace().join("presets/story.volumes.ron")).unwrap().value;
    let mut with_volumes = look_export(&LookSettings::default(), "default");
    with_volumes.volumes = Some(super::volumes::volumes_export(&volumes, &LookSettings::default()));
    let text = to_ron_string(&with_volumes);
    let path = dir.join("story-volumes.game.ron");
    expected_names.push("story-volumes.game.ron".to_string());
    if bless {
        std::fs::write(&path, &text).unwrap();
    } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
        stale.push(path.display().to_string());
    }
    for (source, read, bake, file) in timed {
        let (export, warnings) = read(source, bake).unwrap();
        assert!(warnings.is_empty(), "{}: {warnings:?}", source.display());
        let text = to_ron_string(&export);
        let path = dir.join(file);
        expected_names.push(file.to_string());
        if bless {
            std::fs::write(&path, &text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.display().to_string());
        }
    }
    assert!(stale.is_empty(), "stale game exports (re-bless with LOOKDEV_BLESS=1): {stale:?}");
    // And no export without its preset or shot.
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(GAME_EXTENSION))
        .collect();
    found.sort();
    expected_names.sort();
    assert_eq!(found, expected_names, "presets/exports/ holds an export without a preset or shot");
}

#[test]
fn an_export_nests_as_deep_as_it_says_and_deeper_is_refused() {
    use lookdev_renderer::settings::ron_scan::{MAX_NESTING, nesting_depth};
    // The deepest an export goes: a key of a track of a keyed shot of a sequence's cut.
    let (export, _) = read_sequence_export(&workspace().join("presets/story-sequence.sequence.ron"), None).unwrap();
    let text = to_ron_string(&export);
    assert_eq!(nesting_depth(&text, MAX_NESTING), Ok(GAME_NESTING));
    let (export, _) = read_shot_export(&workspace().join("presets/story-dolly-rack-focus.shot.ron"), None).unwrap();
    assert_eq!(nesting_depth(&to_ron_string(&export), MAX_NESTING), Ok(GAME_NESTING - 3), "a shot export: 3 less");
    let deep = text
        .replace(&format!("format_version: {GAME_FORMAT_VERSION}"), &format!("format_version: {}", "(".repeat(200)));
    let err = from_ron_str(&deep, "d.game.ron").unwrap_err().to_string();
    assert_eq!(err, "d.game.ron:4:148: nesting deeper than 128 levels; a game export needs at most 11");
}

#[test]
fn write_look_export_needs_the_extension_and_writes_a_readable_file() {
    let dir = crate::temp_dir("export-write");
    let bad = dir.join("look.ron");
    let err = write_look_export(&LookSettings::default(), &bad).unwrap_err().to_string();
    assert!(err.ends_with("a game export's file name must end in .game.ron"), "{err}");
    assert!(!bad.exists());
    let good = dir.join("night.game.ron");
    write_look_export(&LookSettings::default(), &good).unwrap();
    let text = std::fs::read_to_string(&good).unwrap();
    let export = from_ron_str(&text, "night.game.ron").unwrap();
    assert_eq!(export.source, "night");
    assert_eq!(export, look_export(&LookSettings::default(), "night"));
    let _ = std::fs::remove_dir_all(&dir);
}

pub(super) fn args(look: Option<&Path>, shot: Option<&Path>, bake: Option<f32>, out: &Path) -> ExportArgs {
    ExportArgs {
        look: look.map(Path::to_path_buf),
        shot: shot.map(Path::to_path_buf),
        sequence: None,
        volumes: None,
        bake,
        out: Some(out.to_path_buf()),
        lut: None,
        lut_size: None,
    }
}

#[test]
fn export_command_checks_its_arguments() {
    let dir = crate::temp_dir("export-command");
    let preset = workspace().join("presets/warm-dusk.look.ron");
    let out = dir.join("warm-dusk.game.ron");
    let shot = dir.join("a.shot.ron");
    let msg = |a: ExportArgs| export_command(&a).unwrap_err().to_string();

    assert!(msg(args(None, Some(&shot), None, &out)).contains("a.shot.ron"));
    assert!(msg(args(Some(&preset), Some(&shot), None, &out)).contains("only one of"));
    assert!(msg(args(None, None, None, &out)).contains("--look"));
    assert!(msg(args(Some(&preset), None, Some(24.0), &out)).contains("--bake"));
    assert!(msg(args(Some(&preset), None, None, &dir.join("x.ron"))).contains("must end in .game.ron"));
    // The output folder is checked before the look is read.
    let nowhere = dir.join("missing").join("x.game.ron");
    let missing_look = dir.join("missing.look.ron");
    assert!(msg(args(Some(&missing_look), None, None, &nowhere)).contains("does not exist"));
    assert!(!msg(args(Some(&missing_look), None, None, &out)).is_empty());
    assert!(!out.exists());

    export_command(&args(Some(&preset), None, None, &out)).unwrap();
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
    assert_eq!(export, look_export(&LookSettings::load(&preset).unwrap(), "warm-dusk"));
    assert_eq!(export.source, "warm-dusk");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn look_names() {
    assert_eq!(look_name(Path::new("presets/warm-dusk.look.ron")), "warm-dusk");
    assert_eq!(look_name(Path::new("a.ron")), "a");
    assert_eq!(look_name(Path::new("weird")), "weird");
}

// ---- shots ----

pub(super) fn story_camera() -> Camera {
    lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera()
}

fn q(axis: glam::Vec3, deg: f32) -> [f32; 4] {
    Quat::from_axis_angle(axis.normalize(), deg.to_radians()).to_array()
}

/// A shot whose key times lie on a 24 (and 4) samples-per-second grid, with every
/// interpolation, a key stored with the opposite quaternion sign, and explicit tangents.
fn grid_shot() -> Shot {
    use glam::Vec3;
    let mut shot = Shot::new("grid", "story", 2.0, 24.0);
    let key = |time_s, position, orientation, fov_y_deg, interpolation| CameraKey {
        time_s,
        position,
        orientation,
        fov_y_deg,
        interpolation,
    };
    let flipped = q(Vec3::new(0.2, 1.0, 0.1), 70.0).map(|c| -c);
    shot.camera.keys = vec![
        key(0.0, [2.8, 2.3, 2.8], q(Vec3::new(-0.3, 1.0, 0.0), 35.0), 35.0, Interpolation::Smooth),
        key(0.5, [2.2, 1.9, 2.1], q(Vec3::new(-0.2, 1.0, 0.05), 50.0), 33.0, Interpolation::Linear),
        key(1.25, [1.0, 1.6, 1.5], flipped, 28.0, Interpolation::Smooth),
        key(1.5, [0.4, 1.5, 1.2], q(Vec3::new(0.1, 1.0, 0.3), 95.0), 24.0, Interpolation::EaseInOut),
        key(1.75, [0.0, 1.2, 1.0], q(Vec3::new(0.0, 1.0, 0.2), 100.0), 30.0, Interpolation::Constant),
        key(2.0, [-0.5, 1.1, 0.8], q(Vec3::Y, 110.0), 40.0, Interpolation::Smooth),
    ];
    let k = ScalarKey::new;
    shot.tracks = vec![
        ParamTrack {
            path: "dof.focal_depth_m".into(),
            keys: vec![
                k(0.0, 5.5, Interpolation::Smooth),
                k(0.5, 4.6, Interpolation::EaseInOut),
                ScalarKey { tangents: Some((-2.0, 1.5)), ..k(1.25, 3.1, Interpolation::Smooth) },
                k(2.0, 3.3, Interpolation::Smooth),
            ],
        },
        ParamTrack {
            path: "tonemap.exposure_ev".into(),
            keys: vec![
                k(0.25, 0.0, Interpolation::Linear),
                k(1.0, -1.0, Interpolation::Smooth),
                k(1.5, 0.5, Interpolation::Smooth),
            ],
        },
        ParamTrack {
            path: "grading.saturation".into(),
            keys: vec![k(0.0, 1.0, Interpolation::Constant), k(1.0, 0.6, Interpolation::Constant)],
        },
    ];
    shot
}

/// `q` and `-q` are the same rotation.
pub(super) fn same_rotation(a: [f32; 4], b: [f32; 4], tolerance: f32) -> bool {
    let close = |s: f32| (0..4).all(|i| (a[i] - s * b[i]).abs() <= tolerance);
    close(1.0) || close(-1.0)
}

pub(super) fn baked(export: &GameShot) -> (f32, &[String], &[GameSample]) {
    match &export.animation {
        GameAnimation::Baked { fps, paths, samples } => (*fps, paths, samples),
        other => panic!("not baked: {other:?}"),
    }
}

pub(super) fn keyed(export: &GameShot) -> (&[GameCameraKey], &[GameTrack]) {
    match &export.animation {
        GameAnimation::Keys { camera, tracks } => (camera, tracks),
        other => panic!("not keys: {other:?}"),
    }
}

#[test]
fn bake_times_cover_the_shot_on_the_grid_and_its_end() {
    assert_eq!(bake_times(1.0, 4.0), [0.0, 0.25, 0.5, 0.75, 1.0]);
    assert_eq!(bake_times(1.1, 2.0), [0.0, 0.5, 1.0, 1.1]);
    assert_eq!(bake_times(6.0, 24.0).len(), 145);
    assert_eq!(bake_times(6.0, 24.0)[60], 2.5);
    assert_eq!(bake_times(0.1, 30.0), [0.0, 1.0 / 30.0, 2.0 / 30.0, 0.1]);
    for (duration, fps) in [(6.0, 24.0), (0.7, 10.0), (8.0, 29.97), (1.0, 1000.0), (0.01, 0.5)] {
        let times = bake_times(duration, fps);
        assert_eq!(times[0], 0.0);
        assert_eq!(*times.last().unwrap(), duration);
        assert!(times.windows(2).all(|w| w[0] < w[1]), "{duration} at {fps}: {times:?}");
    }
}

#[test]
fn bake_rates_are_checked_in_one_sentence() {
    for bad in [0.0, -24.0, f32::NAN, 1000.5, f32::INFINITY] {
        let msg = check_bake_fps(bad).unwrap_err().to_string();
        assert!(msg.starts_with(&format!("--bake {bad} must be more than 0")), "{msg}");
        assert!(!msg.contains('\n'));
    }
    check_bake_fps(1000.0).unwrap();
    check_bake_fps(0.5).unwrap();
}

#[test]
fn baked_on_the_key_grid_gives_exactly_the_keys() {
    let shot = grid_shot();
    let base = LookSettings::default();
    for fps in [4.0, 24.0] {
        let export = game_shot(&shot, &base, &story_camera(), Some(fps));
        let (rate, paths, samples) = baked(&export);
        assert_eq!(rate, fps);
        assert_eq!(paths, ["dof.focal_depth_m", "tonemap.exposure_ev", "grading.saturation"]);
        assert_eq!(samples.len(), 2 * fps as usize + 1);
        let at = |t: f32| samples.iter().find(|s| s.time_s == t).unwrap_or_else(|| panic!("no sample at {t}"));
        for k in &shot.camera.keys {
            let s = at(k.time_s);
            assert_eq!(s.position, k.position, "position at {}", k.time_s);
            assert_eq!(s.fov_y_deg, k.fov_y_deg, "fov at {}", k.time_s);
            assert!(same_rotation(s.orientation, k.orientation, 1e-5), "{:?} vs {:?}", s.orientation, k.orientation);
        }
        for track in &shot.tracks {
            for k in &track.keys {
                assert_eq!(at(k.time_s).values[&track.path], k.value, "{} at {}", track.path, k.time_s);
            }
        }
        // Unit and sign-continuous.
        for w in samples.windows(2) {
            let (a, b) = (Quat::from_array(w[0].orientation), Quat::from_array(w[1].orientation));
            assert!((b.length() - 1.0).abs() < 1e-5 && a.dot(b) >= 0.0, "{a:?} {b:?}");
        }
    }
}

#[test]
fn baked_samples_are_what_render_shot_renders() {
    let check = |shot: &Shot, base: &LookSettings, fps: f32| {
        let export = game_shot(shot, base, &story_camera(), Some(fps));
        let (_, paths, samples) = baked(&export);
        for s in samples {
            let expected = shot.sample(s.time_s, base, &story_camera());
            assert_eq!(s.position, expected.camera.eye.to_array());
            assert_eq!(s.fov_y_deg.to_radians(), expected.camera.fov_y_rad);
            let q = orientation_of(&expected.camera).to_array();
            assert!(same_rotation(s.orientation, q, 1e-5), "at {}: {:?} vs {q:?}", s.time_s, s.orientation);
            assert_eq!(s.values.len(), paths.len());
            for (path, value) in &s.values {
                assert_eq!(Some(*value), expected.look.get(path).and_then(|v| v.as_f32()), "{path}");
            }
        }
    };
    check(&grid_shot(), &LookSettings::default(), 30.0);
    let presets = workspace().join("presets");
    for name in ["story-dolly-rack-focus", "game-flyover"] {
        let path = presets.join(format!("{name}.shot.ron"));
        let shot = Shot::read(&path).unwrap().value;
        let base = shot.look_path(&path).map_or_else(LookSettings::default, |p| LookSettings::load(&p).unwrap());
        check(&shot, &base, 24.0);
        check(&shot, &base, 7.0);
    }
}

#[test]
fn exported_slopes_are_the_keys_tangents() {
    let shot = grid_shot();
    let export = game_shot(&shot, &LookSettings::default(), &story_camera(), None);
    let (camera, tracks) = keyed(&export);
    let keys = &shot.camera.keys;
    assert_eq!(camera.len(), keys.len());
    for axis in 0..3 {
        let curve: Vec<ScalarKey> =
            keys.iter().map(|k| ScalarKey::new(k.time_s, k.position[axis], k.interpolation)).collect();
        for (i, k) in camera.iter().enumerate() {
            let (inn, out) = curve::key_tangents(&curve, i);
            assert_eq!((k.position_in_slope[axis], k.position_out_slope[axis]), (inn, out));
        }
    }
    let fov: Vec<ScalarKey> = keys.iter().map(|k| ScalarKey::new(k.time_s, k.fov_y_deg, k.interpolation)).collect();
    for (i, k) in camera.iter().enumerate() {
        assert_eq!((k.fov_in_slope, k.fov_out_slope), curve::key_tangents(&fov, i));
        assert_eq!(k.position, keys[i].position);
        assert_eq!(k.interpolation, format!("{:?}", keys[i].interpolation));
    }
    // Some slopes are not zero: the middle Smooth keys of the dolly.
    assert!(camera[2].position_out_slope.iter().any(|s| *s != 0.0), "{:?}", camera[2]);
    assert_eq!(tracks.len(), shot.tracks.len());
    for (got, track) in tracks.iter().zip(&shot.tracks) {
        assert_eq!(got.path, track.path);
        for (i, k) in got.keys.iter().enumerate() {
            assert_eq!((k.in_slope, k.out_slope), curve::key_tangents(&track.keys, i));
            assert_eq!((k.time_s, k.value), (track.keys[i].time_s, track.keys[i].value));
        }
    }
    // Explicit tangents come through as they are.
    assert_eq!((tracks[0].keys[2].in_slope, tracks[0].keys[2].out_slope), (-2.0, 1.5));
    assert_eq!((tracks[0].unit.as_str(), tracks[0].min, tracks[0].max), ("m", 0.0, 10000.0));
    // Orientations are unit and sign-continuous (the third key was stored flipped).
    for w in camera.windows(2) {
        let (a, b) = (Quat::from_array(w[0].orientation), Quat::from_array(w[1].orientation));
        assert!((a.length() - 1.0).abs() < 1e-6 && a.dot(b) >= 0.0);
    }
    assert!(same_rotation(camera[2].orientation, keys[2].orientation, 1e-6));
    assert_ne!(camera[2].orientation, keys[2].orientation);
}

#[test]
fn shot_exports_round_trip_through_ron() {
    let shot = grid_shot();
    for bake in [None, Some(24.0)] {
        let export = shot_export(&shot, &LookSettings::default(), &story_camera(), "grid", bake);
        let text = to_ron_string(&export);
        assert_eq!(text, to_ron_string(&shot_export(&shot, &LookSettings::default(), &story_camera(), "grid", bake)));
        assert!(text.contains(if bake.is_some() { "animation: Baked(" } else { "animation: Keys(" }), "{text}");
        let back = from_ron_str(&text, "grid.game.ron").unwrap();
        assert_eq!(back, export);
        assert_eq!(back.look, look_export(&LookSettings::default(), "grid").look);
        let typo = text.replace("fov_y_deg", "fov_deg");
        assert!(from_ron_str(&typo, "x").is_err());
    }
}

#[test]
fn a_shot_without_camera_keys_holds_the_scenes_camera() {
    let mut shot = grid_shot();
    shot.camera.keys.clear();
    let fallback = story_camera();
    let export = game_shot(&shot, &LookSettings::default(), &fallback, None);
    let (camera, _) = keyed(&export);
    assert_eq!(camera.len(), 1);
    assert_eq!((camera[0].time_s, camera[0].interpolation.as_str()), (0.0, "Constant"));
    assert_eq!(camera[0].position, fallback.eye.to_array());
    assert_eq!((export.near_m, export.far_m), (fallback.near_m, fallback.far_m));
    let export = game_shot(&shot, &LookSettings::default(), &fallback, Some(4.0));
    for s in baked(&export).2 {
        assert_eq!(s.position, fallback.eye.to_array());
        assert!(same_rotation(s.orientation, orientation_of(&fallback).to_array(), 1e-6));
        assert_eq!(s.fov_y_deg, fallback.fov_y_rad.to_degrees());
    }
}

#[test]
fn base_values_are_the_starting_looks_keyable_values() {
    let mut look = LookSettings::default();
    look.dof.no_blur_range_m = 0.3;
    let export = game_shot(&grid_shot(), &look, &story_camera(), None);
    assert_eq!(export.base_values["dof.no_blur_range_m"], 0.3);
    assert_eq!(export.base_values["tonemap.exposure_ev"], 0.0);
    let keyable = LookSettings::params().iter().filter(|p| p.keyable).count();
    assert_eq!(export.base_values.len(), keyable);
    assert!(!export.base_values.contains_key("lighting.shadow_map_size"));
}

// A runtime's evaluation of the keys exactly as docs/game-export.md specifies it, with
// nothing from lookdev but the exported numbers.

fn smoothstep(u: f32) -> f32 {
    u * u * (3.0 - 2.0 * u)
}

/// The segment containing `t`: Err(index to hold) outside the keys.
fn doc_segment(times: &[f32], t: f32) -> Result<(usize, f32), usize> {
    let n = times.len();
    if n == 1 || t <= times[0] {
        return Err(0);
    }
    if t >= times[n - 1] {
        return Err(n - 1);
    }
    let i = (0..n - 1).rev().find(|&i| times[i] <= t).unwrap();
    Ok((i, (t - times[i]) / (times[i + 1] - times[i])))
}

fn doc_scalar(keys: &[(f32, f32, &str, f32, f32)], t: f32) -> f32 {
    let times: Vec<f32> = keys.iter().map(|k| k.0).collect();
    let (i, u) = match doc_segment(&times, t) {
        Err(i) => return keys[i].1,
        Ok(s) => s,
    };
    let ((t0, v0, interp, _, m0), (t1, v1, _, m1, _)) = (keys[i], keys[i + 1]);
    let h = t1 - t0;
    match interp {
        "Constant" => v0,
        "Linear" => v0 + (v1 - v0) * u,
        "EaseInOut" => v0 + (v1 - v0) * smoothstep(u),
        "Smooth" => {
            let (u2, u3) = (u * u, u * u * u);
            (2.0 * u3 - 3.0 * u2 + 1.0) * v0
                + (u3 - 2.0 * u2 + u) * h * m0
                + (-2.0 * u3 + 3.0 * u2) * v1
                + (u3 - u2) * h * m1
        }
        other => panic!("{other}"),
    }
}

fn doc_slerp(a: Quat, b: Quat, u: f32) -> Quat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    a.slerp(b, u).normalize()
}

fn doc_log(q: Quat) -> glam::Vec3 {
    let v = glam::Vec3::new(q.x, q.y, q.z);
    if v.length() < 1e-7 { glam::Vec3::ZERO } else { v / v.length() * v.length().atan2(q.w) }
}

fn doc_exp(v: glam::Vec3) -> Quat {
    let a = v.length();
    if a < 1e-7 {
        return Quat::IDENTITY;
    }
    let s = a.sin() / a;
    Quat::from_xyzw(v.x * s, v.y * s, v.z * s, a.cos()).normalize()
}

fn doc_control(qs: &[Quat], i: usize) -> Quat {
    if i == 0 || i + 1 == qs.len() {
        return qs[i];
    }
    let inv = qs[i].inverse();
    let (a, b) = (doc_log(inv * qs[i + 1]), doc_log(inv * qs[i - 1]));
    (qs[i] * doc_exp(-(a + b) / 4.0)).normalize()
}

fn doc_orientation(keys: &[GameCameraKey], t: f32) -> Quat {
    let times: Vec<f32> = keys.iter().map(|k| k.time_s).collect();
    let qs: Vec<Quat> = keys.iter().map(|k| Quat::from_array(k.orientation)).collect();
    let (i, u) = match doc_segment(&times, t) {
        Err(i) => return qs[i],
        Ok(s) => s,
    };
    match keys[i].interpolation.as_str() {
        "Constant" => qs[i],
        "Linear" => doc_slerp(qs[i], qs[i + 1], u),
        "EaseInOut" => doc_slerp(qs[i], qs[i + 1], smoothstep(u)),
        "Smooth" => {
            let outer = doc_slerp(qs[i], qs[i + 1], u);
            let inner = doc_slerp(doc_control(&qs, i), doc_control(&qs, i + 1), u);
            doc_slerp(outer, inner, 2.0 * u * (1.0 - u))
        }
        other => panic!("{other}"),
    }
}

/// The camera at `t` from exported keys evaluated as docs/game-export.md says: the eye,
/// the vertical FOV in degrees and the orientation.
pub(super) fn doc_camera(camera: &[GameCameraKey], t: f32) -> (glam::Vec3, f32, Quat) {
    let axis = |a: usize| {
        let keys: Vec<_> = camera
            .iter()
            .map(|k| {
                (k.time_s, k.position[a], k.interpolation.as_str(), k.position_in_slope[a], k.position_out_slope[a])
            })
            .collect();
        doc_scalar(&keys, t)
    };
    let fov: Vec<_> = camera
        .iter()
        .map(|k| (k.time_s, k.fov_y_deg, k.interpolation.as_str(), k.fov_in_slope, k.fov_out_slope))
        .collect();
    (glam::Vec3::new(axis(0), axis(1), axis(2)), doc_scalar(&fov, t), doc_orientation(camera, t))
}

/// A track's value at `t` evaluated as docs/game-export.md says.
pub(super) fn doc_track(track: &GameTrack, t: f32) -> f32 {
    let keys: Vec<_> =
        track.keys.iter().map(|k| (k.time_s, k.value, k.interpolation.as_str(), k.in_slope, k.out_slope)).collect();
    doc_scalar(&keys, t).clamp(track.min, track.max)
}

/// The exported keys evaluated at `t` as documented give `expected`'s camera and keyed
/// values (`what` names the case in messages).
pub(super) fn assert_keys_give(
    (camera, tracks): (&[GameCameraKey], &[GameTrack]),
    t: f32,
    expected: &crate::timeline::shot::ShotSample,
    what: &str,
) {
    let (eye, fov_deg, q) = doc_camera(camera, t);
    let want_eye = expected.camera.eye;
    for a in 0..3 {
        assert!(
            (eye[a] - want_eye[a]).abs() <= 1e-4 * (1.0 + want_eye[a].abs()),
            "{what} axis {a} at {t}: {eye} vs {want_eye}"
        );
    }
    let want_fov = expected.camera.fov_y_rad.to_degrees();
    assert!((fov_deg - want_fov).abs() < 1e-3, "{what} fov at {t}: {fov_deg} vs {want_fov}");
    let want = orientation_of(&expected.camera);
    assert!(q.dot(want).abs() > 1.0 - 1e-6, "{what} orientation at {t}: {q:?} vs {want:?}");
    for track in tracks {
        let (v, e) = (doc_track(track, t), expected.look.get(&track.path).unwrap().as_f32().unwrap());
        assert!((v - e).abs() <= 1e-5 * (1.0 + e.abs()), "{what} {} at {t}: {v} vs {e}", track.path);
    }
}

#[test]
fn keys_evaluated_as_documented_match_the_shot() {
    let presets = workspace().join("presets");
    let shipped = ["story-dolly-rack-focus", "game-flyover"].map(|n| {
        let path = presets.join(format!("{n}.shot.ron"));
        Shot::read(&path).unwrap().value
    });
    for shot in [grid_shot()].iter().chain(&shipped) {
        let base = LookSettings::default();
        let export = game_shot(shot, &base, &story_camera(), None);
        for n in 0..=400 {
            let t = shot.duration_s * n as f32 / 400.0;
            assert_keys_give(keyed(&export), t, &shot.sample(t, &base, &story_camera()), &shot.name);
        }
    }
}

#[test]
fn export_command_writes_shot_exports() {
    let dir = crate::temp_dir("export-shot-command");
    let shot = workspace().join("presets/story-dolly-rack-focus.shot.ron");
    let out = dir.join("dolly.game.ron");
    let msg = |a: ExportArgs| export_command(&a).unwrap_err().to_string();
    assert!(msg(args(None, Some(&shot), Some(0.0), &out)).starts_with("--bake 0 must be more than 0"));
    assert!(msg(args(None, Some(&shot), None, &dir.join("x.ron"))).contains("must end in .game.ron"));
    assert!(msg(args(None, Some(&shot), None, &dir.join("no").join("x.game.ron"))).contains("does not exist"));
    assert!(!out.exists());
    export_command(&args(None, Some(&shot), None, &out)).unwrap();
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
    assert_eq!(export.source, "story-dolly-rack-focus");
    assert_eq!(
        export.look,
        look_export(&LookSettings::load(&workspace().join("presets/story-closeup.look.ron")).unwrap(), "x").look
    );
    assert_eq!(export.shots.len(), 1);
    assert_eq!(export.shots[0].name, "story dolly with a rack focus");
    assert_eq!(export.shots[0].scene, "story");
    export_command(&args(None, Some(&shot), Some(24.0), &out)).unwrap();
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
    assert_eq!(baked(&export.shots[0]).2.len(), 145);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shot_names() {
    assert_eq!(shot_name(Path::new("presets/game-flyover.shot.ron")), "game-flyover");
    assert_eq!(shot_name(Path::new("a.ron")), "a");
}
