//! The command line end to end: the real `lookdev` binary renders PNG and EXR files, lists
//! views, and fails with one sentence on stderr for a missing file or a malformed glTF.

use std::path::PathBuf;
use std::process::Command;

fn lookdev() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lookdev"));
    cmd.env("XDG_RUNTIME_DIR", runtime_dir());
    cmd
}

fn runtime_dir() -> PathBuf {
    let dir = std::env::temp_dir().join("lookdev-xdg");
    std::fs::create_dir_all(&dir).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    }
    dir
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lookdev-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().expect("run lookdev");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "lookdev failed ({}): {stderr}", out.status);
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The one error line lookdev printed (driver noise from Mesa filtered out).
fn run_err(cmd: &mut Command) -> String {
    let out = cmd.output().expect("run lookdev");
    assert!(!out.status.success(), "lookdev should have failed");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| l.starts_with("lookdev:") || l.starts_with("error")).collect();
    assert_eq!(lines.len(), 1, "expected one error sentence, got: {stderr}");
    lines[0].to_string()
}

#[test]
fn render_png_and_exr() {
    let dir = out_dir("render");
    let png = dir.join("story.png");
    run_ok(lookdev().args(["render", "--scene", "story", "--size", "128x96", "--view", "final", "--out"]).arg(&png));
    let img = image::open(&png).expect("a PNG was written").to_rgba8();
    assert_eq!(img.dimensions(), (128, 96));
    let mean: f64 = img.pixels().map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64).sum::<f64>() / (128.0 * 96.0 * 3.0);
    assert!(mean > 10.0 && mean < 245.0, "the picture should be neither black nor white (mean {mean})");

    let exr = dir.join("depth.exr");
    run_ok(
        lookdev()
            .args([
                "render", "--scene", "story", "--size", "128x96", "--view", "depth", "--eye", "0,2,5", "--target",
                "0,0,0", "--fov", "40", "--out",
            ])
            .arg(&exr),
    );
    let depth = image::open(&exr).expect("an EXR was written").to_rgba32f();
    assert_eq!(depth.dimensions(), (128, 96));
    // Raw metres: depth is the distance along the view axis to the world position that the
    // `position` view holds for the same pixel.
    let pos = dir.join("position.exr");
    run_ok(
        lookdev()
            .args([
                "render", "--scene", "story", "--size", "128x96", "--view", "position", "--eye", "0,2,5", "--target",
                "0,0,0", "--fov", "40", "--out",
            ])
            .arg(&pos),
    );
    let pos = image::open(&pos).unwrap().to_rgba32f();
    let eye = [0.0f32, 2.0, 5.0];
    let len = 29f32.sqrt();
    let forward = [0.0, -2.0 / len, -5.0 / len];
    let mut checked = 0;
    for (d, p) in depth.pixels().zip(pos.pixels()) {
        if p[3] == 0.0 {
            continue;
        }
        let along: f32 = (0..3).map(|i| (p[i] - eye[i]) * forward[i]).sum();
        assert!((d[0] - along).abs() < 1e-3 * along, "depth {} m, position gives {along} m", d[0]);
        checked += 1;
    }
    assert!(checked > 128 * 96 / 2, "only {checked} pixels have geometry");

    let heat = dir.join("heat.exr");
    run_ok(lookdev().args(["render", "--scene", "game", "--size", "128x64", "--view", "heatmap", "--out"]).arg(&heat));
    let heat = image::open(&heat).unwrap().to_rgba32f();
    let max = heat.pixels().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(max >= 2.0 && max.fract() == 0.0, "heatmap EXR holds whole counts (max {max})");
    // No partial files left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn views_lists_every_view() {
    let text = run_ok(lookdev().arg("views"));
    for name in [
        "final",
        "depth",
        "normals",
        "albedo",
        "specular",
        "lighting",
        "position-error",
        "heatmap",
        "shadow",
        "shadow-map",
    ] {
        assert!(text.lines().any(|l| l.starts_with(name)), "`lookdev views` is missing {name}");
    }
}

#[test]
fn a_missing_scene_file_is_one_sentence() {
    let dir = out_dir("missing");
    let line = run_err(lookdev().args(["render", "--scene", "no/such/file.gltf", "--out"]).arg(dir.join("x.png")));
    assert!(line.contains("no/such/file.gltf"), "{line}");
    assert!(!dir.join("x.png").exists());
}

#[test]
fn a_malformed_gltf_is_one_sentence() {
    let dir = out_dir("malformed");
    let bad = dir.join("broken.gltf");
    std::fs::write(&bad, "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ { \"primitives\": [ { \"attributes\": { \"POSITION\": 7 } } ] } ] ").unwrap();
    let line = run_err(lookdev().args(["render", "--scene"]).arg(&bad).arg("--out").arg(dir.join("x.png")));
    assert!(line.contains("broken.gltf"), "{line}");
}

#[test]
fn a_malformed_look_names_file_line_and_column() {
    let dir = out_dir("look");
    let look = dir.join("bad.look.ron");
    let mut text = lookdev_renderer::LookSettings::default().to_ron_string();
    text = text.replacen("exposure_ev: 0.0", "exposure_ev: 14.0", 1);
    assert!(text.contains("14.0"), "{text}");
    std::fs::write(&look, text).unwrap();
    let line = run_err(
        lookdev()
            .args(["render", "--scene", "story", "--size", "64x64", "--look"])
            .arg(&look)
            .arg("--out")
            .arg(dir.join("x.png")),
    );
    assert!(line.contains("bad.look.ron:") && line.contains("exposure_ev"), "{line}");
}

#[test]
fn bad_arguments_are_reported() {
    let dir = out_dir("args");
    let line =
        run_err(lookdev().args(["render", "--scene", "story", "--view", "nope", "--out"]).arg(dir.join("x.png")));
    assert!(line.contains("unknown view"), "{line}");
    let line = run_err(lookdev().args(["render", "--scene", "story", "--out"]).arg(dir.join("x.jpg")));
    assert!(line.contains(".png or .exr"), "{line}");
}

#[test]
fn bench_reports_every_pass() {
    let dir = out_dir("bench");
    let json = dir.join("bench.json");
    let table =
        run_ok(lookdev().args(["bench", "--scene", "story", "--size", "128x64", "--frames", "3", "--json"]).arg(&json));
    // The story look has depth of field on, so tone mapping is folded into its composite.
    for pass in ["shadow map", "g-buffer", "ambient + sun", "light volumes", "dof composite", "frame"] {
        assert!(table.contains(pass), "bench table lacks {pass}:\n{table}");
    }
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(text.contains("\"median_ms\"") && text.contains("\"p95_ms\""), "{text}");
}
