//! Look volumes on the command line, the real `lookdev` binary: `look-at` reports each
//! volume's influence and the blended look (text and JSON); `render --volumes` renders the
//! look blended at the camera (byte for byte the render of that blended look given as
//! `--look`); a shot naming its volumes renders through them; hostile volume files get one
//! sentence each.

mod common;
use common::*;

use glam::Vec3;
use lookdev::volumes::{VolumeSet, blend};
use lookdev_renderer::LookSettings;

fn story_volumes() -> std::path::PathBuf {
    repo("presets/story.volumes.ron")
}

#[test]
fn look_at_reports_the_influences_and_the_blended_look() {
    let text = run_ok(
        lookdev().args(["look-at", "--scene", "story", "--eye", "2.8,2.3,2.8", "--volumes"]).arg(story_volumes()),
    );
    assert!(text.contains("cold doorway") && text.contains("influence 0.900"), "{text}");
    assert!(text.contains("grading.temperature = -31.5"), "{text}");
    let json = run_ok(
        lookdev()
            .args(["look-at", "--scene", "story", "--eye", "-2,1.2,-2", "--json", "--volumes"])
            .arg(story_volumes()),
    );
    let report: serde_json::Value = serde_json::from_str(&json).expect("one JSON object");
    let warm = &report["volumes"][0];
    assert_eq!((warm["name"].as_str(), warm["influence"].as_f64()), (Some("warm corner"), Some(1.0)));
    assert_eq!(warm["shape"]["kind"], "box");
    assert_eq!(report["look"]["grading.temperature"].as_f64(), Some(40.0));
    assert_eq!(report["look"].as_object().unwrap().len(), LookSettings::params().len());
    let err =
        run_err(lookdev().args(["look-at", "--scene", "game", "--eye", "0,0,0", "--volumes"]).arg(story_volumes()));
    assert!(err.contains("places its volumes in the scene \"story\", not \"game\""), "{err}");
}

#[test]
fn render_blends_the_volumes_at_the_camera() {
    let dir = out_dir("volumes-render");
    let eye = Vec3::new(1.6, 1.4, 2.9);
    let view = ["render", "--scene", "story", "--size", "128x72", "--eye", "1.6,1.4,2.9", "--target", "0,0.6,-1"];
    let with_volumes = dir.join("volumes.png");
    run_ok(lookdev().args(view).arg("--volumes").arg(story_volumes()).arg("--out").arg(&with_volumes));
    // The same look, blended here by the library and given as a look file.
    let set = VolumeSet::read(&story_volumes()).unwrap().value;
    let blended = blend(&LookSettings::default(), &set.volumes, eye);
    assert_ne!(blended, LookSettings::default(), "the camera is in the doorway's blend band");
    let look = dir.join("blended.look.ron");
    std::fs::write(&look, blended.to_ron_string()).unwrap();
    let with_look = dir.join("look.png");
    run_ok(lookdev().args(view).arg("--look").arg(&look).arg("--out").arg(&with_look));
    let plain = dir.join("plain.png");
    run_ok(lookdev().args(view).arg("--out").arg(&plain));
    let bytes = |p: &std::path::Path| image::open(p).unwrap().to_rgba8().into_raw();
    assert!(bytes(&with_volumes) == bytes(&with_look), "render --volumes renders the look blended at the camera");
    assert!(bytes(&with_volumes) != bytes(&plain), "and that is not the global look");
}

#[test]
fn a_shot_renders_through_the_volumes_it_names() {
    let dir = out_dir("volumes-shot");
    for file in ["story-dolly-rack-focus.shot.ron", "story-closeup.look.ron", "story.volumes.ron"] {
        std::fs::copy(repo(&format!("presets/{file}")), dir.join(file)).unwrap();
    }
    let shot = dir.join("story-dolly-rack-focus.shot.ron");
    let text = std::fs::read_to_string(&shot).unwrap();
    let named = dir.join("named.shot.ron");
    std::fs::write(&named, text.replacen("look: Some(", "volumes: Some(\"story.volumes.ron\"),\n    look: Some(", 1))
        .unwrap();
    let render = |shot: &std::path::Path, extra: &[&str], out: &str| {
        let out = dir.join(out);
        run_ok(
            lookdev()
                .args(["render", "--size", "128x72", "--time", "0", "--shot"])
                .arg(shot)
                .args(extra)
                .arg("--out")
                .arg(&out),
        );
        image::open(&out).unwrap().to_rgba8().into_raw()
    };
    let named_png = render(&named, &[], "named.png");
    let given_png = render(&shot, &["--volumes", dir.join("story.volumes.ron").to_str().unwrap()], "given.png");
    let plain_png = render(&shot, &[], "plain.png");
    assert!(named_png == given_png, "the shot's own volumes are those --volumes gives");
    assert!(named_png != plain_png, "the dolly starts in the cold doorway's band");
}

#[test]
fn hostile_volume_files_get_one_sentence_each() {
    let dir = out_dir("volumes-hostile");
    let cases: [(&str, String, &str); 4] = [
        (
            "typo",
            std::fs::read_to_string(story_volumes()).unwrap().replace("blend_distance_m: 1.2", "blend_distanse_m: 1.2"),
            "did you mean",
        ),
        (
            "range",
            std::fs::read_to_string(story_volumes())
                .unwrap()
                .replace("\"ssao.strength\": 0.6", "\"ssao.strength\": 7.0"),
            "ssao.strength = 7 is out of its range",
        ),
        ("deep", format!("({}", "[".repeat(50_000)), "nesting deeper than"),
        ("binary", "\u{0}\u{1}\u{2}garbage".to_string(), "hostile-binary.volumes.ron"),
    ];
    for (name, text, want) in cases {
        let path = dir.join(format!("hostile-{name}.volumes.ron"));
        std::fs::write(&path, text).unwrap();
        let err = run_err(lookdev().args(["look-at", "--scene", "story", "--eye", "0,1,0", "--volumes"]).arg(&path));
        assert!(err.contains(want) && err.lines().count() == 1, "{name}: {err}");
        assert!(err.contains(&path.display().to_string()), "{name}: names the file: {err}");
    }
}
