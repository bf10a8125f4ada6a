//! The environment on the command line (issue 31): a look naming an HDRI beside it renders
//! lit by it; `--environment FILE|sky|none`, `--env-rotation` and `--env-intensity`
//! override the look's; a broken HDRI or an out-of-range value is one sentence.

mod common;
use common::*;
use lookdev_renderer::LookSettings;
use lookdev_renderer::environment::{hdri, studio_panorama};
use lookdev_renderer::settings::EnvironmentSource;

fn render(dir: &std::path::Path, name: &str, extra: &[&str]) -> Vec<u8> {
    let png = dir.join(format!("{name}.png"));
    let mut cmd = lookdev();
    cmd.args(["render", "--scene", "story", "--size", "128x64", "--out"]).arg(&png).args(extra);
    run_ok(&mut cmd);
    image::open(&png).expect("a PNG was written").to_rgba8().into_raw()
}

#[test]
fn a_look_names_its_hdri_beside_it_and_the_options_override_it() {
    let dir = out_dir("environment");
    std::fs::create_dir_all(dir.join("hdri")).unwrap();
    std::fs::write(dir.join("hdri/studio.hdr"), hdri::encode_hdr(&studio_panorama(256, 128))).unwrap();
    let mut look = LookSettings::default();
    look.environment.source = EnvironmentSource::Hdri;
    look.environment.file = "hdri/studio.hdr".into();
    let look_path = dir.join("lit.look.ron");
    std::fs::write(&look_path, look.to_ron_string()).unwrap();
    assert!(look.to_ron_string().contains("file: \"hdri/studio.hdr\""), "saved relative to the look");
    let look_arg = look_path.to_str().unwrap();

    let lit = render(&dir, "lit", &["--look", look_arg]);
    let flat = render(&dir, "flat", &["--look", look_arg, "--environment", "none"]);
    let sky = render(&dir, "sky", &["--environment", "sky"]);
    let turned = render(&dir, "turned", &["--look", look_arg, "--env-rotation", "90"]);
    let brighter = render(&dir, "brighter", &["--look", look_arg, "--env-intensity", "1"]);
    assert_ne!(lit, flat, "the HDRI lights the frame");
    assert_ne!(sky, flat);
    assert_ne!(lit, turned, "--env-rotation turns it");
    let mean = |rgba: &[u8]| rgba.iter().map(|&c| c as f64).sum::<f64>() / rgba.len() as f64;
    assert!(mean(&brighter) > mean(&lit) + 5.0, "+1 EV is brighter: {} vs {}", mean(&brighter), mean(&lit));
    // The file on the command line is relative to the working folder.
    let cli_file = render(&dir, "cli", &["--environment", dir.join("hdri/studio.hdr").to_str().unwrap()]);
    assert_eq!(cli_file, lit, "the same HDRI named either way");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_broken_hdri_and_out_of_range_options_are_one_sentence() {
    let dir = out_dir("environment-errors");
    let broken = dir.join("broken.hdr");
    std::fs::write(&broken, b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n\x80\x80").unwrap();
    let png = dir.join("x.png");
    let render = |extra: &[&str]| {
        let mut cmd = lookdev();
        cmd.args(["render", "--scene", "story", "--size", "64x64", "--out"]).arg(&png).args(extra);
        run_err(&mut cmd)
    };
    let err = render(&["--environment", broken.to_str().unwrap()]);
    assert!(err.contains("broken.hdr: could not be decoded, truncated or corrupt"), "{err}");
    let err = render(&["--environment", "sky", "--env-rotation", "500"]);
    assert!(err.contains("--env-rotation 500 is outside -180 to 180"), "{err}");
    let err = render(&["--environment", dir.join("missing.exr").to_str().unwrap()]);
    assert!(err.contains("missing.exr: could not read the environment"), "{err}");
    assert!(!png.exists(), "nothing was written");
    let _ = std::fs::remove_dir_all(&dir);
}
