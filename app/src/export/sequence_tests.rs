//! The sequence export: each cut's samples and keys give, at every frame, what
//! `render --sequence` renders ([`Sequence::at`], then the cut's [`Shot::sample`]); a frame
//! on a cut gets the new cut's camera and the frame before it the old one's; bakes follow
//! the sequence's grid inside each cut; keys are trimmed to those that shape the cut.

use std::path::PathBuf;

use super::tests::{args, assert_keys_give, baked, keyed, same_rotation, workspace};
use super::*;
use crate::timeline::sequence::Sequence;
use crate::timeline::shot::{Shot, ShotSample, orientation_of};

fn story_sequence() -> PathBuf {
    workspace().join("presets/story-sequence.sequence.ron")
}

/// What `render --sequence` shows at sequence time `time_s`: the cut (by [`Sequence::at`])
/// and its shot sampled with the cut's look, as `FrameSource::frame_at` renders it.
fn rendered_at(time_s: f32) -> (usize, f32, ShotSample) {
    let path = story_sequence();
    let sequence = Sequence::read(&path).unwrap().value;
    let shots: Vec<Shot> =
        (0..sequence.cuts.len()).map(|i| Shot::read(&sequence.shot_path(i, &path)).unwrap().value).collect();
    let durations_s: Vec<f32> = shots.iter().map(|s| s.duration_s).collect();
    let at = sequence.at(time_s, &durations_s).expect("inside the sequence");
    let shot = &shots[at.cut];
    let look_path = sequence.look_path(at.cut, &path).or_else(|| shot.look_path(&sequence.shot_path(at.cut, &path)));
    let look = LookSettings::load(&look_path.unwrap()).unwrap();
    let fallback = lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera();
    (at.cut, at.shot_time_s, shot.sample(at.shot_time_s, &look, &fallback))
}

/// The export's cut at sequence time `time_s` (`start_s <= t < end_s`) and the shot time it
/// shows there, as docs/game-export.md tells a runtime to find them.
fn cut_at(sequence: &GameSequence, time_s: f32) -> (usize, f32) {
    let i = sequence.cuts.iter().position(|c| c.start_s <= time_s && time_s < c.end_s).expect("inside a cut");
    let cut = &sequence.cuts[i];
    (i, cut.in_s + (time_s - cut.start_s))
}

#[test]
fn every_frame_of_the_export_is_what_render_sequence_shows() {
    let (export, warnings) = read_sequence_export(&story_sequence(), Some(24.0)).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let [sequence] = export.sequences.as_slice() else { panic!("one sequence: {:?}", export.sequences) };
    assert_eq!(sequence.duration_s, 7.0);
    assert_eq!(
        sequence.cuts.iter().map(|c| (c.start_s, c.end_s)).collect::<Vec<_>>(),
        [(0.0, 2.0), (2.0, 5.0), (5.0, 7.0)]
    );
    let keys = read_sequence_export(&story_sequence(), None).unwrap().0;
    for n in 0..168u32 {
        let time_s = n as f32 / 24.0;
        let (cut, shot_time_s, expected) = rendered_at(time_s);
        assert_eq!(cut_at(sequence, time_s), (cut, shot_time_s), "frame {n}: the same cut and shot time");
        let (_, paths, samples) = baked(&sequence.cuts[cut].shot);
        let sample = samples.iter().find(|s| s.time_s == shot_time_s).unwrap_or_else(|| panic!("frame {n}: a sample"));
        assert_eq!(sample.position, expected.camera.eye.to_array(), "frame {n}");
        assert_eq!(sample.fov_y_deg.to_radians(), expected.camera.fov_y_rad, "frame {n}");
        assert!(same_rotation(sample.orientation, orientation_of(&expected.camera).to_array(), 1e-5), "frame {n}");
        for path in paths {
            assert_eq!(Some(sample.values[path]), expected.look.get(path).and_then(|v| v.as_f32()), "frame {n} {path}");
        }
        let cut_keys = &keys.sequences[0].cuts[cut];
        assert_keys_give(keyed(&cut_keys.shot), shot_time_s, &expected, &format!("frame {n}"));
    }
}

#[test]
fn a_frame_on_a_cut_gets_the_new_cuts_camera_and_look() {
    let (export, _) = read_sequence_export(&story_sequence(), Some(24.0)).unwrap();
    let sequence = &export.sequences[0];
    let side_push = Shot::read(&workspace().join("presets/story-side-push.shot.ron")).unwrap().value;
    let warm_dusk = look_export(&LookSettings::load(&workspace().join("presets/warm-dusk.look.ron")).unwrap(), "").look;
    // Frame 47 is the dolly's at 47/24 s; frame 48 (2 s) the side push's first, in warm-dusk.
    let (before, before_time) = cut_at(sequence, 47.0 / 24.0);
    let (after, after_time) = cut_at(sequence, 48.0 / 24.0);
    assert_eq!((before, after, after_time), (0, 1, 0.0));
    assert_eq!(before_time, 47.0 / 24.0);
    let sample = |cut: usize, t: f32| baked(&sequence.cuts[cut].shot).2.iter().find(|s| s.time_s == t).unwrap().clone();
    assert_eq!(sample(1, 0.0).position, side_push.camera.keys[0].position, "the new cut's camera at once");
    assert_eq!(sample(0, before_time).position, rendered_at(47.0 / 24.0).2.camera.eye.to_array());
    assert_ne!(sample(0, before_time).position, sample(1, 0.0).position);
    assert_eq!(sequence.cuts[1].look, warm_dusk, "the cut's own look");
    assert_eq!(export.look, sequence.cuts[0].look, "the export's look is the first cut's");
    assert_ne!(sequence.cuts[0].look, warm_dusk);
    // Each cut's samples stay inside it: none is shared across a cut.
    for cut in &sequence.cuts {
        let samples = baked(&cut.shot).2;
        assert_eq!((samples[0].time_s, samples.last().unwrap().time_s), (cut.in_s, cut.out_s));
    }
}

#[test]
fn cut_bakes_follow_the_sequence_grid_inside_the_cut() {
    // On the grid: 2 s to 5 s of sequence time at 24/s showing 0 to 3 s of the shot.
    let times = cut_bake_times((2.0, 5.0), (0.0, 3.0), 24.0);
    assert_eq!(times.len(), 73);
    assert_eq!((times[0], times[1], times[72]), (0.0, 49.0 / 24.0 - 2.0, 3.0));
    // Off the grid: the cut's ends are added, every grid time inside is kept.
    let times = cut_bake_times((0.01, 0.3), (1.0, 1.29), 10.0);
    assert_eq!(times, [1.0, 1.0 + (0.1 - 0.01), 1.0 + (0.2 - 0.01), 1.29]);
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    // A cut shorter than a grid step still has both ends.
    assert_eq!(cut_bake_times((0.31, 0.35), (2.0, 2.04), 10.0), [2.0, 2.04]);
}

#[test]
fn keys_are_trimmed_to_those_that_shape_the_cut() {
    let (export, _) = read_sequence_export(&story_sequence(), None).unwrap();
    let cuts = &export.sequences[0].cuts;
    let times = |cut: &GameCut| {
        let (camera, tracks) = keyed(&cut.shot);
        let focal = tracks.iter().find(|t| t.path == "dof.focal_depth_m").unwrap();
        (camera.iter().map(|k| k.time_s).collect::<Vec<_>>(), focal.keys.iter().map(|k| k.time_s).collect::<Vec<_>>())
    };
    // The dolly (camera keys at 0, 3, 6 s; focal depth at 0, 2.5, 4, 6 s), 0 to 2 s: the
    // camera keeps one more key either side for the Smooth orientation's control points.
    assert_eq!(times(&cuts[0]), (vec![0.0, 3.0, 6.0], vec![0.0, 2.5]));
    // The dolly, 4 to 6 s.
    assert_eq!(times(&cuts[2]), (vec![0.0, 3.0, 6.0], vec![4.0, 6.0]));
    assert_eq!(
        (cuts[2].in_s, cuts[2].out_s, cuts[2].shot_file.as_str()),
        (4.0, 6.0, "story-dolly-rack-focus.shot.ron")
    );
}

#[test]
fn sequence_exports_round_trip_and_the_command_writes_them() {
    let dir = crate::temp_dir("export-sequence-command");
    let out = dir.join("story.game.ron");
    let sequence_args =
        |bake: Option<f32>| ExportArgs { sequence: Some(story_sequence()), ..args(None, None, bake, &out) };
    export_command(&sequence_args(Some(24.0))).unwrap();
    let read = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "story.game.ron").unwrap();
    assert_eq!(read, read_sequence_export(&story_sequence(), Some(24.0)).unwrap().0);
    assert_eq!(
        (read.source.as_str(), read.format_version, read.shots.len()),
        ("story-sequence", crate::export::GAME_FORMAT_VERSION, 0)
    );
    assert_eq!(read.sequences[0].name, "story: three cuts");
    let msg = |a: ExportArgs| export_command(&a).unwrap_err().to_string();
    let shot = workspace().join("presets/story-side-push.shot.ron");
    assert_eq!(
        msg(ExportArgs { shot: Some(shot), ..sequence_args(None) }),
        "give only one of --look, --shot and --sequence to export"
    );
    assert!(msg(sequence_args(Some(-1.0))).starts_with("--bake -1 must be more than 0"));
    // A trim past its shot's end is one sentence naming the sequence.
    let bad = dir.join("bad.sequence.ron");
    let text = std::fs::read_to_string(story_sequence()).unwrap().replace("out_s: Some(3.0)", "out_s: Some(9.0)");
    let absolute = workspace().join("presets");
    let text = text.replace("shot: \"", &format!("shot: \"{}/", absolute.display()));
    std::fs::write(&bad, text.replace("look: Some(\"", &format!("look: Some(\"{}/", absolute.display()))).unwrap();
    let err = msg(ExportArgs { sequence: Some(bad), ..sequence_args(None) });
    assert!(err.contains("bad.sequence.ron: cuts[1]") && err.contains("outside the shot's 0 to 4 s"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
