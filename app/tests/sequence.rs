//! Sequences (issue 29): `render --sequence FILE --frames A..B` renders frame N as the cut
//! and shot time the cut list gives for N / fps, bit-identical to a single render of that
//! shot at that time with the cut's look; frames.jsonl names the cut's shot and shot time;
//! bad ranges and mixed scenes are one sentence.

mod common;

use common::{lookdev, out_dir, repo, run_err, run_ok};

const SEQUENCE: &str = "presets/story-sequence.sequence.ron";

#[test]
fn sequence_frames_are_their_cuts_shots_at_the_cut_times() {
    let dir = out_dir("sequence-frames");
    let sequence = repo(SEQUENCE);
    // At 24 fps: frame 47 is the first cut's last (1.958 s of the dolly), 48 the second
    // cut's first (the side push at 0 s, with the warm-dusk look), 120 the third's first
    // (the dolly at 4 s).
    run_ok(
        lookdev()
            .args(["render", "--sequence"])
            .arg(&sequence)
            .args(["--frames", "47..48", "--size", "64x36", "--out"])
            .arg(&dir),
    );
    run_ok(
        lookdev()
            .args(["render", "--sequence"])
            .arg(&sequence)
            .args(["--frames", "120..120", "--size", "64x36", "--out"])
            .arg(dir.join("third")),
    );
    let single = |shot: &str, look: Option<&str>, time: &str, out: &str| {
        let out = dir.join(out);
        let mut cmd = lookdev();
        cmd.args(["render", "--shot"]).arg(repo(shot)).args(["--time", time, "--size", "64x36", "--out"]).arg(&out);
        if let Some(look) = look {
            cmd.arg("--look").arg(repo(look));
        }
        run_ok(&mut cmd);
        std::fs::read(out).unwrap()
    };
    let frame = |path: &std::path::Path| std::fs::read(path).unwrap();
    let t47 = (47.0f32 / 24.0).to_string();
    assert_eq!(
        frame(&dir.join("frame-00047.png")),
        single("presets/story-dolly-rack-focus.shot.ron", None, &t47, "a.png")
    );
    assert_eq!(
        frame(&dir.join("frame-00048.png")),
        single("presets/story-side-push.shot.ron", Some("presets/warm-dusk.look.ron"), "0", "b.png"),
        "the cut switches camera and look at once"
    );
    assert_eq!(
        frame(&dir.join("third/frame-00120.png")),
        single("presets/story-dolly-rack-focus.shot.ron", None, "4", "c.png")
    );
    let record = std::fs::read_to_string(dir.join("frames.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = record.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines[0]["shot"], "story-dolly-rack-focus.shot.ron");
    assert_eq!(lines[1]["shot"], "story-side-push.shot.ron");
    assert_eq!(lines[1]["shot_time_s"], 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sequence_errors_are_one_sentence() {
    let dir = out_dir("sequence-errors");
    let sequence = repo(SEQUENCE);
    let err = run_err(
        lookdev().args(["render", "--sequence"]).arg(&sequence).args(["--frames", "0..168", "--out"]).arg(&dir),
    );
    assert!(err.contains("frame 168") && err.contains("past the end") && err.contains("167"), "{err}");
    let err = run_err(lookdev().args(["render", "--sequence"]).arg(&sequence).args(["--out"]).arg(dir.join("x.png")));
    assert!(err.contains("--frames"), "{err}");
    // A cut of another scene.
    // (Its shots by absolute path, since the copy lives in another folder.)
    let absolute = |name: &str| format!("{:?}", repo(&format!("presets/{name}")).display().to_string());
    let text = std::fs::read_to_string(&sequence)
        .unwrap()
        .replace("\"story-dolly-rack-focus.shot.ron\"", &absolute("story-dolly-rack-focus.shot.ron"))
        .replace("\"warm-dusk.look.ron\"", &absolute("warm-dusk.look.ron"));
    let mixed = dir.join("mixed.sequence.ron");
    std::fs::write(&mixed, text.replacen("\"story-side-push.shot.ron\"", &absolute("game-flyover.shot.ron"), 1))
        .unwrap();
    let err = run_err(
        lookdev().args(["render", "--sequence"]).arg(&mixed).args(["--frames", "0..0", "--out"]).arg(dir.join("m")),
    );
    assert!(err.contains("cuts[1]") && err.contains("one scene"), "{err}");
    // A typo, located.
    let typo = dir.join("typo.sequence.ron");
    std::fs::write(&typo, text.replacen("out_s", "outs", 1)).unwrap();
    let err = run_err(
        lookdev().args(["render", "--sequence"]).arg(&typo).args(["--frames", "0..0", "--out"]).arg(dir.join("t")),
    );
    assert!(err.contains("typo.sequence.ron:") && err.contains("out_s"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
