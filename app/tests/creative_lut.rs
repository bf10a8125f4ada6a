//! The look's files on the command line (issue 31): a look naming a creative LUT beside it
//! (`grading.lut_file`) renders graded by it, its mix of 0 renders as if it named none, and
//! a broken `.cube` is one sentence with its line; a sequence whose cuts' looks name other
//! HDRIs and LUTs renders each frame with its own cut's files; the game export names the
//! LUT relative to itself and refuses a broken one.

mod common;
use common::*;
use lookdev_renderer::LookSettings;
use lookdev_renderer::environment::{Panorama, hdri, studio_panorama};
use lookdev_renderer::settings::EnvironmentSource;

/// A `.cube` that swaps red and blue, at 5 points.
fn swap_cube() -> String {
    let mut text = String::from("TITLE \"swap\"\nLUT_3D_SIZE 5\n");
    for i in 0..125 {
        let axis = |k: usize| k as f32 / 4.0;
        let (r, g, b) = (axis(i % 5), axis(i / 5 % 5), axis(i / 25));
        text.push_str(&format!("{b} {g} {r}\n"));
    }
    text
}

fn render(dir: &std::path::Path, name: &str, look: &std::path::Path) -> Vec<u8> {
    let png = dir.join(format!("{name}.png"));
    run_ok(
        lookdev().args(["render", "--scene", "story", "--size", "128x64", "--look"]).arg(look).arg("--out").arg(&png),
    );
    image::open(&png).expect("a PNG was written").to_rgba8().into_raw()
}

fn write_look(path: &std::path::Path, look: &LookSettings) {
    std::fs::write(path, look.to_ron_string()).unwrap();
}

#[test]
fn a_look_names_its_lut_beside_it_and_a_broken_one_is_one_sentence() {
    let dir = out_dir("creative-lut");
    std::fs::create_dir_all(dir.join("luts")).unwrap();
    std::fs::write(dir.join("luts/swap.cube"), swap_cube()).unwrap();
    let plain = render(&dir, "plain", &{
        let path = dir.join("plain.look.ron");
        write_look(&path, &LookSettings::default());
        path
    });
    let mut look = LookSettings::default();
    look.grading.lut_file = "luts/swap.cube".into();
    let graded_path = dir.join("graded.look.ron");
    write_look(&graded_path, &look);
    assert!(look.to_ron_string().contains("lut_file: \"luts/swap.cube\""), "saved relative to the look");
    let graded = render(&dir, "graded", &graded_path);
    // Red and blue swapped, within the LUT's interpolation and 8-bit rounding.
    let swapped = plain
        .chunks(4)
        .zip(graded.chunks(4))
        .all(|(p, g)| p[0].abs_diff(g[2]) <= 3 && p[2].abs_diff(g[0]) <= 3 && p[1].abs_diff(g[1]) <= 3);
    assert!(swapped && plain != graded, "the LUT swaps red and blue");
    look.grading.lut_mix = 0.0;
    write_look(&graded_path, &look);
    assert_eq!(render(&dir, "mix0", &graded_path), plain, "a mix of 0 is no LUT");

    std::fs::write(dir.join("luts/swap.cube"), "LUT_3D_SIZE 2\n0 0\n").unwrap();
    look.grading.lut_mix = 1.0;
    write_look(&graded_path, &look);
    let png = dir.join("broken.png");
    let err = run_err(
        lookdev()
            .args(["render", "--scene", "story", "--size", "64x64", "--look"])
            .arg(&graded_path)
            .arg("--out")
            .arg(&png),
    );
    assert!(err.contains("swap.cube:2: an entry needs 3 finite numbers, not \"0 0\""), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!png.exists(), "nothing was written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_cut_of_a_sequence_renders_with_its_own_looks_hdri_and_lut() {
    let dir = out_dir("sequence-look-files");
    std::fs::write(dir.join("studio.hdr"), hdri::encode_hdr(&studio_panorama(128, 64))).unwrap();
    std::fs::write(dir.join("bright.hdr"), hdri::encode_hdr(&Panorama::uniform(64, 32, [3.0, 2.0, 1.0]))).unwrap();
    std::fs::write(dir.join("swap.cube"), swap_cube()).unwrap();
    let mut first = LookSettings::default();
    first.environment.source = EnvironmentSource::Hdri;
    first.environment.file = "studio.hdr".into();
    let mut second = first.clone();
    second.environment.file = "bright.hdr".into();
    second.grading.lut_file = "swap.cube".into();
    write_look(&dir.join("first.look.ron"), &first);
    write_look(&dir.join("second.look.ron"), &second);
    let shot = |name: &str| repo(&format!("presets/{name}.shot.ron")).display().to_string();
    let sequence = format!(
        "(version: 1, name: \"two looks\", frame_rate: 24.0, cuts: [\n\
         (shot: \"{}\", in_s: 0.0, out_s: Some(2.0), look: Some(\"first.look.ron\")),\n\
         (shot: \"{}\", in_s: 0.0, out_s: Some(1.0), look: Some(\"second.look.ron\")),\n])\n",
        shot("story-dolly-rack-focus"),
        shot("story-side-push")
    );
    let sequence_path = dir.join("two.sequence.ron");
    std::fs::write(&sequence_path, sequence).unwrap();
    let frames = dir.join("frames");
    run_ok(
        lookdev()
            .args(["render", "--sequence"])
            .arg(&sequence_path)
            .args(["--frames", "47..48", "--size", "64x36", "--out"])
            .arg(&frames),
    );
    let single = |shot_name: &str, look: &str, time: &str, out: &str| {
        let out = dir.join(out);
        run_ok(
            lookdev()
                .args(["render", "--shot", &shot(shot_name), "--look"])
                .arg(dir.join(look))
                .args(["--time", time, "--size", "64x36", "--out"])
                .arg(&out),
        );
        std::fs::read(out).unwrap()
    };
    let frame = |n: u32| std::fs::read(frames.join(format!("frame-{n:05}.png"))).unwrap();
    let t47 = (47.0f32 / 24.0).to_string();
    let first_cut = single("story-dolly-rack-focus", "first.look.ron", &t47, "a.png");
    let second_cut = single("story-side-push", "second.look.ron", "0", "b.png");
    assert_eq!(frame(47), first_cut, "frame 47: the first cut's HDRI, no LUT");
    assert_eq!(frame(48), second_cut, "frame 48: the second cut's HDRI and LUT");
    let other_hdri = single("story-side-push", "first.look.ron", "0", "c.png");
    assert_ne!(second_cut, other_hdri, "the two cuts' files differ in the picture");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_game_export_names_the_creative_lut_relative_to_itself_and_refuses_a_broken_one() {
    let dir = out_dir("creative-lut-export");
    std::fs::create_dir_all(dir.join("luts")).unwrap();
    std::fs::create_dir_all(dir.join("game")).unwrap();
    std::fs::write(dir.join("luts/swap.cube"), swap_cube()).unwrap();
    let mut look = LookSettings::default();
    look.grading.lut_file = "luts/swap.cube".into();
    look.grading.lut_mix = 0.5;
    let look_path = dir.join("graded.look.ron");
    write_look(&look_path, &look);
    let out = dir.join("game/graded.game.ron");
    run_ok(lookdev().args(["export", "--look"]).arg(&look_path).arg("--out").arg(&out));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("file: \"../luts/swap.cube\"") && text.contains("mix: 0.5"), "{text}");
    std::fs::write(dir.join("luts/swap.cube"), "LUT_3D_SIZE 3\n").unwrap();
    let err =
        run_err(lookdev().args(["export", "--look"]).arg(&look_path).arg("--out").arg(dir.join("game/x.game.ron")));
    assert!(err.contains("swap.cube:1: the file ends after 0 entries, and LUT_3D_SIZE 3 needs 27"), "{err}");
    assert!(!dir.join("game/x.game.ron").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
