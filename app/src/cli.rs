//! The command line (DESIGN.md's contract): `lookdev [FILE]`, `lookdev render`, `lookdev bench`,
//! `lookdev views`, `lookdev params`, `lookdev diff`, `lookdev export`. Errors come back as one sentence; `main` prints it to stderr and exits 1.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;
use lookdev_renderer::{Camera, DebugView, FrameInput, Gpu, LookSettings, Renderer, Scene, scene};

use crate::document::files;

#[derive(Parser, Debug)]
#[command(
    name = "lookdev",
    version,
    about = "lookdev: a look-development editor over a deferred renderer (StarCraft II: Effects & Techniques)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A scene to open in the editor: game, story, or a .gltf/.glb file.
    pub file: Option<String>,
    /// A look preset (.look.ron) for the editor to start from.
    #[arg(long)]
    pub look: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render one frame to a PNG (picture) or EXR (the view's raw float values).
    Render(RenderArgs),
    /// Time every pass with GPU timestamps over many frames (median and p95).
    Bench(BenchArgs),
    /// List the debug view names for --view.
    Views,
    /// Every look parameter: path, unit, range, default (`--markdown`: the reference page).
    Params(ParamsArgs),
    /// The parameters that differ between two looks (exit 1 when any differ).
    Diff(DiffArgs),
    /// Write a look (or a shot) resolved for a game runtime (`*.game.ron`).
    Export(crate::export::ExportArgs),
}

#[derive(Args, Debug)]
pub struct ParamsArgs {
    /// Print the Markdown reference (`docs/parameters.md`) instead of the table.
    #[arg(long)]
    pub markdown: bool,
}

#[derive(Args, Debug)]
pub struct DiffArgs {
    /// The first look (.look.ron).
    pub a: PathBuf,
    /// The second look (.look.ron).
    pub b: PathBuf,
}

#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// game, story, or a path to a .gltf/.glb file.
    #[arg(long, default_value = "game")]
    pub scene: String,
    /// Output size in pixels, WxH.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// A look preset (.look.ron).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// Camera position X,Y,Z in metres (needs --target).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point the camera looks at, X,Y,Z in metres (needs --eye).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    pub fov: Option<f32>,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Debug view name (see `lookdev views`).
    #[arg(long, default_value = "final")]
    pub view: String,
    /// Output file: .png for a picture, .exr for raw float data.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Frames to measure (after 3 warm-up frames).
    #[arg(long, default_value_t = 30)]
    pub frames: u32,
    /// Also write the results as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("size \"{text}\" is not WxH, e.g. 1280x720"))?;
    let parse = |s: &str| s.trim().parse::<u32>().ok().filter(|v| (1..=16384).contains(v));
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("size \"{text}\" needs two whole numbers from 1 to 16384, e.g. 1280x720")),
    }
}

pub fn parse_vec3(text: &str) -> Result<Vec3, String> {
    let parts: Vec<f32> = text
        .split(',')
        .map(|p| p.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("\"{text}\" is not X,Y,Z"))?;
    match parts.as_slice() {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(format!("\"{text}\" is not three numbers X,Y,Z")),
    }
}

/// A built-in scene by name, or a glTF file.
pub fn load_scene(name_or_path: &str) -> Result<Scene> {
    if let Some(scene) = scene::builtin::by_name(name_or_path) {
        return Ok(scene);
    }
    let path = Path::new(name_or_path);
    let is_gltf = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"));
    if !is_gltf && !path.exists() {
        bail!("unknown scene \"{name_or_path}\": use game, story, or a .gltf/.glb file");
    }
    Ok(scene::gltf_import::load(path)?)
}

/// The look at `path` (the defaults when None); the reader's warnings go to stderr.
pub fn load_look(path: Option<&Path>) -> Result<LookSettings> {
    match path {
        Some(path) => {
            let loaded = LookSettings::read(path)?;
            for warning in &loaded.warnings {
                eprintln!("lookdev: warning: {warning}");
            }
            Ok(loaded.value)
        }
        None => Ok(LookSettings::default()),
    }
}

/// `lookdev diff A B`: each parameter that differs, with its unit and both values, in path
/// order. Returns the text and whether anything differs.
pub fn diff(args: &DiffArgs) -> Result<(String, bool)> {
    let a = load_look(Some(&args.a))?;
    let b = load_look(Some(&args.b))?;
    let diffs = a.diff(&b);
    let mut out = String::new();
    for d in &diffs {
        let unit = if d.param.unit.is_empty() { String::new() } else { format!(" {}", d.param.unit) };
        out.push_str(&format!("{}: {}{unit} -> {}{unit}\n", d.param.path, d.mine, d.theirs));
    }
    if diffs.is_empty() {
        out.push_str(&format!("{} and {} are the same look\n", args.a.display(), args.b.display()));
    }
    Ok((out, !diffs.is_empty()))
}

/// The camera: --eye/--target when given, else the scene's own, else one framing its bounds.
pub fn camera_for(args: &SceneArgs, scene: &Scene) -> Result<Camera> {
    let mut camera = scene.default_camera();
    match (args.eye, args.target) {
        (Some(eye), Some(target)) => {
            if (eye - target).length() < 1e-6 {
                bail!("--eye and --target are the same point");
            }
            let distance = (eye - target).length();
            let radius = {
                let (lo, hi) = scene.bounds();
                (hi - lo).length() * 0.5
            };
            camera.eye = eye;
            camera.target = target;
            camera.up = if (eye - target).normalize().abs().y > 0.999 { Vec3::Z } else { Vec3::Y };
            camera.near_m = camera.near_m.min(distance * 0.05).max(0.01);
            camera.far_m = camera.far_m.max(distance + radius * 2.0);
        }
        (None, None) => {}
        _ => bail!("--eye and --target go together: give both or neither"),
    }
    if let Some(fov) = args.fov {
        if !(1.0..=170.0).contains(&fov) {
            bail!("--fov {fov} is outside 1 to 170 degrees");
        }
        camera.fov_y_rad = fov.to_radians();
    }
    Ok(camera)
}

fn headless_renderer(scene: &Scene, (width, height): (u32, u32)) -> Result<(Gpu, Renderer)> {
    let gpu = Gpu::new_headless()?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, width, height)?;
    renderer.set_scene(scene);
    Ok((gpu, renderer))
}

/// Write an output file atomically (never half-written; no `.bak` for renders).
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    files::write_atomic_with(path, false, write)
}

pub fn render(args: &RenderArgs) -> Result<()> {
    let view = DebugView::from_name(&args.view).ok_or_else(|| {
        let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
        anyhow!("unknown view \"{}\": the views are {}", args.view, names.join(", "))
    })?;
    let ext = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let exr = match ext.as_deref() {
        Some("png") => false,
        Some("exr") => true,
        _ => bail!("--out {} must end in .png or .exr", args.out.display()),
    };
    files::check_writable(&args.out)?;
    let scene = load_scene(&args.scene.scene)?;
    let look = load_look(args.scene.look.as_deref())?;
    let camera = camera_for(&args.scene, &scene)?;
    let (width, height) = args.scene.size;
    let (_gpu, mut renderer) = headless_renderer(&scene, args.scene.size)?;
    let input = FrameInput { camera: &camera, look: &look, view };
    if exr {
        let data = renderer.render_view_data(&input)?;
        let image = image::Rgba32FImage::from_raw(width, height, data.rgba)
            .ok_or_else(|| anyhow!("the GPU returned the wrong amount of data"))?;
        write_atomic(&args.out, |tmp| {
            image::DynamicImage::ImageRgba32F(image)
                .save_with_format(tmp, image::ImageFormat::OpenExr)
                .with_context(|| format!("cannot write {}", args.out.display()))
        })
    } else {
        let rgba = renderer.render_rgba8(&input)?;
        let image = image::RgbaImage::from_raw(width, height, rgba)
            .ok_or_else(|| anyhow!("the GPU returned the wrong amount of data"))?;
        write_atomic(&args.out, |tmp| {
            image
                .save_with_format(tmp, image::ImageFormat::Png)
                .with_context(|| format!("cannot write {}", args.out.display()))
        })
    }
}

/// One pass's statistics over the measured frames, in milliseconds.
#[derive(Clone, Debug)]
pub struct PassStats {
    pub pass: String,
    pub median_ms: f64,
    pub p95_ms: f64,
}

#[derive(Clone, Debug)]
pub struct BenchReport {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub adapter: String,
    pub passes: Vec<PassStats>,
    /// Sum of the passes' GPU times per frame.
    pub gpu_frame: PassStats,
    /// Submit-to-finished wall-clock time per frame on the CPU.
    pub wall_frame: PassStats,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[rank.min(sorted.len() - 1)]
}

fn stats(name: &str, mut samples: Vec<f64>) -> PassStats {
    samples.sort_by(|a, b| a.total_cmp(b));
    PassStats { pass: name.to_string(), median_ms: percentile(&samples, 0.5), p95_ms: percentile(&samples, 0.95) }
}

pub fn bench(args: &BenchArgs) -> Result<BenchReport> {
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if let Some(path) = &args.json {
        files::check_writable(path)?;
    }
    let scene = load_scene(&args.scene.scene)?;
    let look = load_look(args.scene.look.as_deref())?;
    let camera = camera_for(&args.scene, &scene)?;
    let (gpu, mut renderer) = headless_renderer(&scene, args.scene.size)?;
    if !renderer.can_profile() {
        bail!("this adapter ({}) has no GPU timestamp queries, so passes cannot be timed", gpu.adapter_description());
    }
    renderer.set_profiling(true);
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
    let mut gpu_totals = Vec::new();
    let mut walls = Vec::new();
    for frame in 0..args.frames + 3 {
        // Measure the whole frame, shadow map included, as if the sun moved every frame.
        renderer.invalidate_shadows();
        let start = std::time::Instant::now();
        renderer.render(&input);
        let wall = start.elapsed().as_secs_f64() * 1e3;
        if frame < 3 {
            continue;
        }
        walls.push(wall);
        gpu_totals.push(renderer.last_timings().iter().map(|t| t.ms).sum());
        for t in renderer.last_timings() {
            match per_pass.iter_mut().find(|(name, _)| name == t.label) {
                Some((_, samples)) => samples.push(t.ms),
                None => per_pass.push((t.label.to_string(), vec![t.ms])),
            }
        }
    }
    let report = BenchReport {
        scene: args.scene.scene.clone(),
        width: args.scene.size.0,
        height: args.scene.size.1,
        frames: args.frames,
        adapter: gpu.adapter_description(),
        passes: per_pass.into_iter().map(|(name, samples)| stats(&name, samples)).collect(),
        gpu_frame: stats("frame (GPU, sum of passes)", gpu_totals),
        wall_frame: stats("frame (wall clock)", walls),
    };
    if let Some(path) = &args.json {
        let text = serde_json_string(&report);
        write_atomic(path, |tmp| {
            std::fs::write(tmp, text).with_context(|| format!("cannot write {}", path.display()))
        })?;
    }
    Ok(report)
}

/// The bench report as a table.
pub fn format_report(report: &BenchReport) -> String {
    let mut out = format!(
        "lookdev bench: scene {} at {}x{}, {} frames, {}\n{:<28} {:>11} {:>11}\n",
        report.scene, report.width, report.height, report.frames, report.adapter, "pass", "median ms", "p95 ms"
    );
    for p in report.passes.iter().chain([&report.gpu_frame, &report.wall_frame]) {
        out.push_str(&format!("{:<28} {:>11.3} {:>11.3}\n", p.pass, p.median_ms, p.p95_ms));
    }
    out
}

/// A tiny JSON writer for the bench report (keeps serde_json out of the dependency tree).
fn serde_json_string(report: &BenchReport) -> String {
    let pass = |p: &PassStats| {
        format!("{{\"pass\": \"{}\", \"median_ms\": {:.6}, \"p95_ms\": {:.6}}}", p.pass, p.median_ms, p.p95_ms)
    };
    let passes: Vec<String> = report.passes.iter().map(|p| format!("    {}", pass(p))).collect();
    format!(
        "{{\n  \"scene\": \"{}\",\n  \"width\": {},\n  \"height\": {},\n  \"frames\": {},\n  \"adapter\": \"{}\",\n  \"passes\": [\n{}\n  ],\n  \"gpu_frame\": {},\n  \"wall_frame\": {}\n}}\n",
        report.scene.replace('\\', "\\\\").replace('"', "\\\""),
        report.width,
        report.height,
        report.frames,
        report.adapter.replace('\\', "\\\\").replace('"', "\\\""),
        passes.join(",\n"),
        pass(&report.gpu_frame),
        pass(&report.wall_frame)
    )
}

pub fn views() -> String {
    let mut out = String::new();
    for v in DebugView::ALL {
        out.push_str(&format!("{:<16} {}\n{:<16} EXR: {}\n", v.name(), v.description(), "", v.data_description()));
    }
    out
}
