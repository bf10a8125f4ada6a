//! `lookdev render`: one frame, or a shot's frames as an image sequence with its timing,
//! from the scene, look and camera that `setup` builds.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use lookdev_renderer::{Camera, DebugView, FrameInput, LookSettings, Renderer};

use super::{RenderArgs, SceneArgs, Setup, gpu_errors, headless_renderer, setup, write_atomic};
use crate::document::files;

/// The camera and look of `setup` at `time_s` (the shot's, unless --eye/--target fix the
/// camera), with the keyed values.
fn frame_at(setup: &Setup, args: &SceneArgs, time_s: f32) -> (Camera, LookSettings, Vec<(String, f32)>) {
    match &setup.shot {
        Some(shot) => {
            let sample = shot.sample(time_s, &setup.look, &setup.camera);
            let mut camera = if args.eye.is_some() { setup.camera } else { sample.camera };
            if let Some(fov) = args.fov {
                camera.fov_y_rad = fov.to_radians();
            }
            (camera, sample.look, sample.keyed)
        }
        None => (setup.camera, setup.look.clone(), Vec::new()),
    }
}

fn view_named(name: &str) -> Result<DebugView> {
    DebugView::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
        anyhow!("unknown view \"{name}\": the views are {}", names.join(", "))
    })
}

/// Render `input` and write it to `out` (.png picture or .exr raw data) atomically.
fn write_frame(renderer: &mut Renderer, input: &FrameInput, out: &Path, exr: bool) -> Result<()> {
    let (width, height) = renderer.size();
    if exr {
        let data = renderer.render_view_data(input)?;
        gpu_errors("rendering")?;
        let image = image::Rgba32FImage::from_raw(width, height, data.rgba)
            .ok_or_else(|| anyhow!("the GPU returned the wrong amount of data"))?;
        write_atomic(out, |tmp| {
            image::DynamicImage::ImageRgba32F(image)
                .save_with_format(tmp, image::ImageFormat::OpenExr)
                .with_context(|| format!("cannot write the EXR file {}", out.display()))
        })
    } else {
        let rgba = renderer.render_rgba8(input)?;
        gpu_errors("rendering")?;
        let image = image::RgbaImage::from_raw(width, height, rgba)
            .ok_or_else(|| anyhow!("the GPU returned the wrong amount of data"))?;
        write_atomic(out, |tmp| {
            image
                .save_with_format(tmp, image::ImageFormat::Png)
                .with_context(|| format!("cannot write the PNG file {}", out.display()))
        })
    }
}

pub fn render(args: &RenderArgs) -> Result<()> {
    let view = view_named(&args.view)?;
    if let Some(frames) = args.frames {
        return render_sequence(args, view, frames);
    }
    if args.time.is_some() && args.shot.is_none() {
        bail!("--time needs --shot: it is a time in a shot");
    }
    let ext = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let exr = match ext.as_deref() {
        Some("png") => false,
        Some("exr") => true,
        _ => bail!("--out {} must end in .png or .exr", args.out.display()),
    };
    files::check_writable(&args.out)?;
    let setup = setup(&args.scene, args.shot.as_deref())?;
    let (camera, look, _) = frame_at(&setup, &args.scene, args.time.unwrap_or(0.0));
    let (_gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    write_frame(&mut renderer, &FrameInput { camera: &camera, look: &look, view }, &args.out, exr)
}

/// `render --shot FILE --frames A..B --fps N --out DIR/`: frame N rendered at N/fps (the
/// same time a single `--time` render of it uses) as `DIR/frame-0000N.png`, with
/// `frames.jsonl` (each frame's time, camera and keyed values) and `timing.csv` (each
/// pass's GPU time per frame), and a progress bar with the time left.
fn render_sequence(args: &RenderArgs, view: DebugView, (first, last): (u32, u32)) -> Result<()> {
    let Some(shot_path) = args.shot.as_deref() else { bail!("--frames needs --shot: it renders frames of a shot") };
    if args.time.is_some() {
        bail!("--time and --frames do not go together: --frames sets each frame's time");
    }
    let dir = &args.out;
    if dir.extension().is_some_and(|e| e == "png" || e == "exr") {
        bail!("with --frames, --out is a folder (e.g. frames/), not {}", dir.display());
    }
    if !dir.is_dir() {
        let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !parent.is_dir() {
            bail!("cannot write into {}: the folder {} does not exist", dir.display(), parent.display());
        }
        std::fs::create_dir(dir).with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    let setup = setup(&args.scene, Some(shot_path))?;
    let shot = setup.shot.as_ref().expect("a shot was given");
    let fps = args.fps.unwrap_or(shot.frame_rate);
    if !(fps > 0.0 && fps <= 1000.0) {
        bail!("--fps {fps} must be more than 0 and at most 1000");
    }
    let (gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    renderer.set_profiling(renderer.can_profile());
    let count = u64::from(last - first + 1);
    let bar = indicatif::ProgressBar::new(count).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames, {elapsed} elapsed, ETA {eta}")
            .expect("a valid progress template"),
    );
    let mut jsonl = String::new();
    let mut timing_header: Vec<&'static str> = Vec::new();
    let mut timing_rows = String::new();
    for n in first..=last {
        let time_s = n as f32 / fps;
        let (camera, look, keyed) = frame_at(&setup, &args.scene, time_s);
        let out = dir.join(format!("frame-{n:05}.png"));
        write_frame(&mut renderer, &FrameInput { camera: &camera, look: &look, view }, &out, false)?;
        let q = crate::timeline::shot::orientation_of(&camera);
        let keyed: serde_json::Map<String, serde_json::Value> =
            keyed.into_iter().map(|(p, v)| (p, serde_json::json!(v))).collect();
        let line = serde_json::json!({
            "frame": n,
            "time_s": time_s,
            "file": out.file_name().map(|f| f.to_string_lossy().into_owned()),
            "camera": {
                "position": [camera.eye.x, camera.eye.y, camera.eye.z],
                "orientation": [q.x, q.y, q.z, q.w],
                "fov_y_deg": camera.fov_y_rad.to_degrees(),
            },
            "keyed": keyed,
        });
        jsonl.push_str(&line.to_string());
        jsonl.push('\n');
        let timings = renderer.last_timings();
        if timing_header.is_empty() {
            timing_header = timings.iter().map(|t| t.label).collect();
        }
        let cells: Vec<String> = timing_header
            .iter()
            .map(|l| timings.iter().find(|t| t.label == *l).map_or(String::new(), |t| format!("{:.3}", t.ms)))
            .collect();
        timing_rows.push_str(&format!("{n},{time_s},{}\n", cells.join(",")));
        bar.inc(1);
    }
    bar.finish_and_clear();
    files::write_atomic(&dir.join("frames.jsonl"), jsonl.as_bytes())?;
    let header = std::iter::once("frame".to_string())
        .chain(std::iter::once("time_s".to_string()))
        .chain(timing_header.iter().map(|l| format!("{l} ms")))
        .collect::<Vec<_>>()
        .join(",");
    files::write_atomic(&dir.join("timing.csv"), format!("{header}\n{timing_rows}").as_bytes())?;
    eprintln!("lookdev: wrote {count} frames to {} ({})", dir.display(), gpu.adapter_description());
    Ok(())
}
