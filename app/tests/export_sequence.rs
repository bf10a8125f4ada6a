//! `lookdev export --sequence` end to end: the real binary exports the shipped story
//! sequence baked at its frame rate, and the export's sample at each frame around a cut is
//! the camera `lookdev render --sequence` rendered that frame with (its frames.jsonl): the
//! last frame before the cut the old cut's, the frame on it the new cut's.

mod common;
use common::*;

use lookdev::export::{GameAnimation, from_ron_str};

#[test]
fn the_exports_samples_are_the_cameras_render_sequence_renders() {
    let dir = out_dir("export-sequence");
    let sequence = repo("presets/story-sequence.sequence.ron");
    let out = dir.join("story.baked-24.game.ron");
    run_ok(lookdev().args(["export", "--sequence"]).arg(&sequence).args(["--bake", "24", "--out"]).arg(&out));
    let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "story").unwrap();
    let cuts = &export.sequences[0].cuts;
    let frames = dir.join("frames");
    run_ok(
        lookdev()
            .args(["render", "--sequence"])
            .arg(&sequence)
            .args(["--frames", "47..48", "--size", "16x10", "--out"])
            .arg(&frames),
    );
    let record = std::fs::read_to_string(frames.join("frames.jsonl")).unwrap();
    for (line, (n, cut)) in record.lines().zip([(47u32, 0usize), (48, 1)]) {
        let rendered: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(rendered["frame"], n);
        let time_s = n as f32 / 24.0;
        let c = &cuts[cut];
        assert!(c.start_s <= time_s && time_s < c.end_s, "frame {n} is in cut {cut}");
        let shot_time_s = c.in_s + (time_s - c.start_s);
        assert_eq!(rendered["shot_time_s"].as_f64().unwrap() as f32, shot_time_s, "frame {n}");
        assert_eq!(rendered["shot"].as_str().unwrap(), c.shot_file, "frame {n}");
        let GameAnimation::Baked { samples, .. } = &c.shot.animation else { panic!("baked") };
        let sample = samples.iter().find(|s| s.time_s == shot_time_s).expect("a sample at the frame");
        let f32s = |v: &serde_json::Value| -> Vec<f32> {
            v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect()
        };
        assert_eq!(f32s(&rendered["camera"]["position"]), sample.position, "frame {n}: the camera it rendered");
        let q = f32s(&rendered["camera"]["orientation"]);
        let dot: f32 = q.iter().zip(sample.orientation).map(|(a, b)| a * b).sum();
        assert!(dot.abs() > 1.0 - 1e-5, "frame {n}: {q:?} vs {:?}", sample.orientation);
        let fov = rendered["camera"]["fov_y_deg"].as_f64().unwrap() as f32;
        assert!((fov - sample.fov_y_deg).abs() < 1e-4, "frame {n}: {fov} vs {}", sample.fov_y_deg);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
