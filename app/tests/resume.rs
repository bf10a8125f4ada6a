//! Renders that survive a kill (issue 29): a 60-frame sequence render SIGKILLed at 20
//! moments and resumed after each ends as a folder equal, byte for byte, to an uninterrupted
//! render's (frames and frames.jsonl), with no frame rendered more than twice; `--chunk K/N`
//! parts together render the range once; `--format exr` frames hold the scene-linear HDR, as
//! half floats unless `--exr-depth float` asks (recorded, so a resume at the other depth
//! renders the frames again).

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{lookdev, out_dir, repo, run_err, run_ok};

/// Run lookdev, which must succeed; what it said on stderr.
fn run_ok_stderr(cmd: &mut std::process::Command) -> String {
    let out = cmd.output().expect("run lookdev");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "lookdev failed ({}): {stderr}", out.status);
    stderr
}

const SHOT: &str = "presets/story-dolly-rack-focus.shot.ron";

fn render_args(out: &Path) -> Vec<String> {
    let shot = repo(SHOT).display().to_string();
    let out = out.display().to_string();
    ["render", "--shot", &shot, "--frames", "0..59", "--fps", "10", "--size", "64x36", "--out", &out]
        .map(String::from)
        .to_vec()
}

/// The files of `dir` that a render's result is (every frame and its record), by name.
fn result_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with("timing"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

/// A small deterministic generator for the kill moments.
fn next_random(state: &mut u64) -> u64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    *state >> 33
}

#[test]
fn a_render_killed_20_times_and_resumed_equals_an_uninterrupted_one() {
    let whole = out_dir("resume-whole");
    let started = Instant::now();
    run_ok(lookdev().args(render_args(&whole)));
    let whole_s = started.elapsed().as_secs_f64();
    let expected = result_files(&whole);
    assert_eq!(expected.len(), 61, "60 frames and frames.jsonl: {:?}", expected.keys().collect::<Vec<_>>());

    // Start-up (scene, device, pipelines) against the time a frame takes, so that the kills
    // land while frames are being rendered.
    let probe = out_dir("resume-probe");
    let mut args = render_args(&probe);
    args[4] = "0..0".into();
    let started = Instant::now();
    run_ok(lookdev().args(&args));
    let startup_s = started.elapsed().as_secs_f64();
    let frame_s = ((whole_s - startup_s) / 59.0).max(0.005);
    std::fs::remove_dir_all(&probe).unwrap();

    let dir = out_dir("resume-killed");
    let log = dir.with_extension("log");
    let _ = std::fs::remove_file(&log);
    let mut seed = 0x5eed_u64;
    let mut done_early = 0;
    for _ in 0..20 {
        // A moment somewhere in what is left of the render.
        let left = 60 - std::fs::read_to_string(dir.join("frames.jsonl")).map_or(0, |t| t.lines().count());
        let fraction = (next_random(&mut seed) % 1000) as f64 / 1000.0;
        let wait = Duration::from_secs_f64(startup_s * 0.8 + fraction * left as f64 * frame_s);
        let mut child = lookdev()
            .args(render_args(&dir))
            .arg("--resume")
            .env("LOOKDEV_RENDER_LOG", &log)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start the render");
        std::thread::sleep(wait);
        if child.try_wait().unwrap().is_some() {
            done_early += 1;
        }
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
    }
    let out = run_ok_stderr(lookdev().args(render_args(&dir)).arg("--resume").env("LOOKDEV_RENDER_LOG", &log));
    let got = result_files(&dir);
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        expected.keys().collect::<Vec<_>>(),
        "the same files, no partial ones left"
    );
    for (name, bytes) in &expected {
        assert!(got[name] == *bytes, "{name} differs from the uninterrupted render's");
    }
    let mut renders: BTreeMap<u32, u32> = BTreeMap::new();
    for line in std::fs::read_to_string(&log).unwrap().lines() {
        *renders.entry(line.parse().unwrap()).or_default() += 1;
    }
    let most = renders.values().max().copied().unwrap_or(0);
    let total: u32 = renders.values().sum();
    println!(
        "20 kills ({done_early} after the render had ended), {total} frames written for 60, at most {most} times one; last run: {out}"
    );
    // A frame is written again only when a kill fell between its file and its record line.
    assert!(most <= 2, "no frame is rendered (written) more than twice: {renders:?}");
    std::fs::remove_dir_all(&whole).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let _ = std::fs::remove_file(&log);
}

#[test]
fn chunks_render_the_range_once_and_resume_keeps_what_matches() {
    let whole = out_dir("chunks-whole");
    let mut args = render_args(&whole);
    args[4] = "0..11".into();
    run_ok(lookdev().args(&args));
    let expected = result_files(&whole);

    let dir = out_dir("chunks");
    let log = dir.with_extension("log");
    let _ = std::fs::remove_file(&log);
    let mut args = render_args(&dir);
    args[4] = "0..11".into();
    for k in 0..3 {
        run_ok(lookdev().args(&args).args(["--chunk", &format!("{k}/3")]).env("LOOKDEV_RENDER_LOG", &log));
    }
    let log_text = std::fs::read_to_string(&log).unwrap();
    let mut rendered: Vec<u32> = log_text.lines().map(|l| l.parse().unwrap()).collect();
    rendered.sort();
    assert_eq!(rendered, (0..12).collect::<Vec<_>>(), "three chunks render each frame once");
    for n in 0..12u32 {
        let name = format!("frame-{n:05}.png");
        assert_eq!(std::fs::read(dir.join(&name)).unwrap(), expected[&name], "{name}");
    }
    // Damage two frames; a resume renders exactly those again and orders the record.
    std::fs::write(dir.join("frame-00003.png"), b"not a png").unwrap();
    std::fs::remove_file(dir.join("frame-00007.png")).unwrap();
    std::fs::remove_file(&log).unwrap();
    let out = run_ok_stderr(lookdev().args(&args).arg("--resume").env("LOOKDEV_RENDER_LOG", &log));
    assert!(out.contains("kept 10"), "{out}");
    assert_eq!(std::fs::read_to_string(&log).unwrap(), "3\n7\n");
    assert_eq!(result_files(&dir), expected, "frames and the record equal an unchunked render's");
    // Bad chunks are one sentence.
    let err = run_err(lookdev().args(&args).args(["--chunk", "3/3"]));
    assert!(err.contains("K counts from 0"), "{err}");
    std::fs::remove_dir_all(&whole).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let _ = std::fs::remove_file(&log);
}

#[test]
fn exr_frames_hold_the_scene_linear_image_of_a_single_render() {
    let dir = out_dir("exr-frames");
    let mut args = render_args(&dir);
    args[4] = "4..5".into();
    run_ok(lookdev().args(&args).args(["--format", "exr"]));
    let single = dir.join("single.exr");
    let shot = repo(SHOT).display().to_string();
    run_ok(lookdev().args(["render", "--shot", &shot, "--time", "0.5", "--size", "64x36", "--out"]).arg(&single));
    assert_eq!(std::fs::read(dir.join("frame-00005.exr")).unwrap(), std::fs::read(&single).unwrap());
    let record = std::fs::read_to_string(dir.join("frames.jsonl")).unwrap();
    assert!(record.contains("\"format\":\"exr\"") && record.contains("frame-00004.exr"), "{record}");
    // A single render takes --exr-depth too: float holds the same values in twice the bytes.
    let float = dir.join("single-float.exr");
    let single_args = ["render", "--shot", &shot, "--time", "0.5", "--size", "64x36"];
    run_ok(lookdev().args(single_args).args(["--exr-depth", "float", "--out"]).arg(&float));
    assert!(std::fs::read(&float).unwrap().len() > std::fs::read(&single).unwrap().len());
    let decoded = |path: &Path| image::open(path).unwrap().to_rgba32f().into_raw();
    for (h, f) in decoded(&single).iter().zip(decoded(&float)) {
        assert!((h - f).abs() <= 1e-3 * f.abs().max(6.1e-5), "half {h} against float {f}");
    }
    // Equal, with depth of field off too (read from the HDR target) and in the lighting view.
    for (i, extra) in [["--tier", "low"], ["--view", "lighting"]].into_iter().enumerate() {
        let at = |depth: &str| {
            let out = dir.join(format!("other-{i}-{depth}.exr"));
            let args = ["render", "--scene", "game", "--size", "48x32", "--exr-depth", depth];
            run_ok(lookdev().args(args).args(extra).arg("--out").arg(&out));
            decoded(&out)
        };
        assert_eq!(at("half"), at("float"), "{extra:?}");
    }
    let err = run_err(lookdev().args(single_args).args(["--exr-depth", "half", "--out"]).arg(dir.join("x.png")));
    assert!(err.contains("--exr-depth") && err.contains("is a PNG"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exr_depth_is_recorded_and_a_resume_at_the_other_depth_renders_again() {
    let dir = out_dir("exr-depth");
    let log = dir.with_extension("log");
    let _ = std::fs::remove_file(&log);
    let mut args = render_args(&dir);
    args[4] = "2..3".into();
    args.extend(["--format", "exr"].map(String::from));
    let frame = dir.join("frame-00002.exr");
    let rendered = || std::fs::read_to_string(&log).unwrap_or_default();
    // The final view's EXR frames are half floats unless asked otherwise.
    run_ok(lookdev().args(&args).env("LOOKDEV_RENDER_LOG", &log));
    let record = std::fs::read_to_string(dir.join("frames.jsonl")).unwrap();
    assert_eq!(record.matches("\"exr_depth\":\"half\"").count(), 2, "{record}");
    let half_bytes = std::fs::read(&frame).unwrap().len();
    let half = image::open(&frame).unwrap().to_rgba32f().into_raw();
    run_ok(lookdev().args(&args).arg("--resume").env("LOOKDEV_RENDER_LOG", &log));
    assert_eq!(rendered(), "2\n3\n", "a resume at the same depth keeps the frames");
    // At the other depth every frame is rendered again.
    let float_args: Vec<&str> = ["--exr-depth", "float", "--resume"].to_vec();
    run_ok(lookdev().args(&args).args(&float_args).env("LOOKDEV_RENDER_LOG", &log));
    assert_eq!(rendered(), "2\n3\n2\n3\n", "a resume at another depth renders them again");
    let record = std::fs::read_to_string(dir.join("frames.jsonl")).unwrap();
    assert_eq!(record.matches("\"exr_depth\":\"float\"").count(), 2, "{record}");
    let float = image::open(&frame).unwrap().to_rgba32f().into_raw();
    assert!(std::fs::read(&frame).unwrap().len() > half_bytes, "float frames are the larger");
    assert_eq!(half.len(), float.len());
    let worst = half.iter().zip(&float).map(|(h, f)| (h - f).abs() / f.abs().max(6.1e-5)).fold(0.0f32, f32::max);
    assert!(worst <= 1e-3, "the half frame is within half precision of the float one (worst {worst})");
    // In fact equal: the renderer holds the HDR image in half floats, and the half frame is
    // read straight from it while the float one comes through the data pass.
    assert_eq!(half, float, "the half frame holds exactly the float frame's values");
    // A record from before depths were recorded (no exr_depth) was a float frame.
    std::fs::write(dir.join("frames.jsonl"), record.replace(",\"exr_depth\":\"float\"", "")).unwrap();
    run_ok(lookdev().args(&args).args(&float_args).env("LOOKDEV_RENDER_LOG", &log));
    assert_eq!(rendered(), "2\n3\n2\n3\n", "an older EXR record counts as float");
    // --exr-depth needs EXR frames.
    let err = run_err(lookdev().args(&args[..args.len() - 2]).args(["--exr-depth", "half"]));
    assert!(err.contains("--exr-depth") && err.contains("--format exr"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
    let _ = std::fs::remove_file(&log);
}
