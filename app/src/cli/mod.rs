//! The command line (DESIGN.md's contract): `lookdev [FILE]`, `lookdev render`, `lookdev bench`,
//! `lookdev views`, `lookdev params`, `lookdev diff`, `lookdev export`. Errors come back as
//! one sentence; `main` prints it to stderr and exits 1. This file holds the arguments and
//! what every command shares (loading looks, the render setup, atomic output; scenes load
//! through [`crate::scene_loading`], which the editor uses too);
//! `render.rs` and `bench.rs` are those two commands, `sweep.rs` is `bench --sweep`,
//! `lights_pair.rs` is `bench --lights-pair`, `farm/` is `lookdev farm` (render's frames
//! as a Slurm job array; it uses render.rs, never the other way round), `turntable.rs` is
//! `lookdev turntable` (a shot made, rendered through render's parser, `contact_sheet.rs`).

use std::path::{Path, PathBuf};

use crate::look_files::LookFiles;
use anyhow::{Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;
use lookdev_renderer::settings::{EnvironmentSettings, EnvironmentSource, FrameTier};
use lookdev_renderer::{Camera, DebugView, Gpu, LookSettings, RenderPath, Renderer, Scene, scene};

use crate::document::files;
use crate::scene_loading::{load_scene, load_scene_timed};
use crate::timeline::shot::Shot;

mod bench;
pub mod contact_sheet;
pub mod encode;
mod env_bench;
pub mod farm;
mod frame_writer;
pub mod frames;
pub mod hdri;
pub mod lights_pair;
pub mod look_at;
mod render;
pub mod sweep;
mod throughput;
pub mod turntable;

pub use bench::{
    ALL_VIEWS, BenchReport, EditReport, Measured, PassStats, bench, bench_interactive, bench_tiers, bench_views,
    check_frames, format_report, measure_frames, require_timestamps,
};
pub use env_bench::{bench_creative_lut, bench_environment};
pub use render::render;
pub use throughput::bench_throughput;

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
    /// A second look to compare with (the compare panel and the A/B wipe).
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// Look volumes (.volumes.ron) for the editor: looks placed in the scene, blended at the
    /// camera.
    #[arg(long)]
    pub volumes: Option<PathBuf>,
    /// Print the full text of GPU errors (and other details) as they happen.
    #[arg(short, long, global = true)]
    pub verbose: bool,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render one frame to a PNG (picture) or EXR (the view's raw float values).
    Render(RenderArgs),
    /// Time every pass with GPU timestamps over many frames (median and p95).
    Bench(BenchArgs),
    /// List the debug view names for --view.
    Views,
    /// List a scene file's cameras for --camera: position in the list, name, glTF camera
    /// index (#N), node (node:N) and its name, eye, vertical FOV, near, far, aspect.
    Cameras(CamerasArgs),
    /// Every look parameter: path, unit, range, default (`--markdown`: the reference page).
    Params(ParamsArgs),
    /// The parameters (or shot keys) that differ between two looks or shots (exit 1 when any differ).
    Diff(DiffArgs),
    /// Write a look (or a shot, or a sequence) resolved for a game runtime (`*.game.ron`).
    Export(crate::export::ExportArgs),
    /// Import a glTF camera animation as a story-mode shot (`*.shot.ron`).
    ImportShot(crate::import_shot::ImportShotArgs),
    /// Render a sequence's or a shot's frames on a Slurm cluster as a job array of chunks:
    /// plan, submit, status, resume, cancel (and task, what each array task runs).
    Farm(farm::FarmArgs),
    /// What the look volumes do at a camera position: each volume's influence, and the
    /// blended parameters that differ from the global look (`--json`: every parameter).
    LookAt(look_at::LookAtArgs),
    /// An asset's turntable: the camera orbiting its bounds (or the environment turning),
    /// written as a shot, rendered as its frames, and a contact sheet of them.
    Turntable(turntable::TurntableArgs),
    /// Write a built-in environment (the synthetic studio, or a uniform radiance) as a
    /// Radiance .hdr, to try image-based lighting without an HDRI of one's own.
    Hdri(hdri::HdriArgs),
}

#[derive(Args, Debug)]
pub struct CamerasArgs {
    /// A .gltf/.glb file (or game, story).
    pub file: String,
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
    /// game, story, or a path to a .gltf/.glb file (default: the shot's scene, else game).
    /// Repeat it to load several files into one scene in a shared world frame.
    #[arg(long)]
    pub scene: Vec<String>,
    /// Output size in pixels, WxH (default 1280x720, or 1280 wide at the aspect ratio of
    /// the --camera when the file gives one).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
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
    #[arg(long, allow_hyphen_values = true)]
    pub fov: Option<f32>,
    /// One of the scene file's cameras (see `lookdev cameras`): its name, `#N` for the
    /// file's glTF camera N, `node:N` for the camera on node N, or a bare number for its
    /// position in the list `lookdev cameras` prints (not the glTF index).
    #[arg(long)]
    pub camera: Option<String>,
    /// The game scene rebuilt with this many props on a jittered grid over a 100 m ground,
    /// to match another engine's benchmark scene (default 300 when only --lights is given).
    #[arg(long)]
    pub props: Option<usize>,
    /// ...and this many small point lights (range 4 m, 1 m above the ground; default 128
    /// when only --props is given).
    #[arg(long)]
    pub lights: Option<usize>,
    /// How the frame is lit: deferred (the talk's G-buffer and light volumes) or forward
    /// (the reference: each object lit by every light that reaches it).
    #[arg(long, value_enum, default_value_t = PathArg::Deferred)]
    pub path: PathArg,
    /// A whole-frame quality tier applied to the look: its shadow-map size and filter,
    /// translucent shadows, SSAO tier and DoF (low, medium, high = the default look's, ultra).
    #[arg(long, value_enum)]
    pub tier: Option<TierArg>,
    /// Draw every object, also those outside the camera's view (culling on by default: the
    /// same pixels; for measuring what culling saves).
    #[arg(long)]
    pub no_culling: bool,
    /// Draw both sides of every mesh (by default the back faces of closed meshes with
    /// opaque single-sided materials are culled: the same surfaces from half the triangles;
    /// for measuring what that saves).
    #[arg(long)]
    pub two_sided: bool,
    /// Draw with the general pipelines, which test every switch (shadow filter, translucent
    /// shadows, SSAO, tone curve...) at run time, instead of ones with what the look switches
    /// off compiled out (the same pixels; for measuring what specialising saves).
    #[arg(long)]
    pub general_pipelines: bool,
    /// Look volumes (.volumes.ron) blended at the camera, each frame's (default: the ones
    /// the shot or sequence names, if any).
    #[arg(long)]
    pub volumes: Option<PathBuf>,
    #[command(flatten)]
    pub environment: EnvironmentArgs,
}

/// `--environment`, `--env-rotation` and `--env-intensity`: the environment instead of the
/// look's (render, bench, turntable).
#[derive(Args, Debug, Clone, Default)]
pub struct EnvironmentArgs {
    /// The environment that lights the frame instead of the look's: an equirectangular HDRI
    /// (.hdr or .exr, relative to the working folder), `sky` (the procedural sky, its sun
    /// the frame's) or `none` (the flat ambient).
    #[arg(long, value_name = "FILE.hdr|FILE.exr|sky|none")]
    pub environment: Option<String>,
    /// The environment's rotation about the vertical, degrees, instead of the look's.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub env_rotation: Option<f32>,
    /// The environment's intensity, EV, instead of the look's.
    #[arg(long, value_name = "EV", allow_hyphen_values = true)]
    pub env_intensity: Option<f32>,
}

impl EnvironmentArgs {
    /// The same options as command-line words (for a render the turntable runs).
    pub fn to_args(&self) -> Vec<String> {
        let mut words = Vec::new();
        if let Some(environment) = &self.environment {
            words.extend(["--environment".to_string(), environment.clone()]);
        }
        if let Some(deg) = self.env_rotation {
            words.extend(["--env-rotation".to_string(), deg.to_string()]);
        }
        if let Some(ev) = self.env_intensity {
            words.extend(["--env-intensity".to_string(), ev.to_string()]);
        }
        words
    }
}

/// `--tier`: [`FrameTier`] on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TierArg {
    Low,
    Medium,
    High,
    Ultra,
}

impl From<TierArg> for FrameTier {
    fn from(tier: TierArg) -> FrameTier {
        match tier {
            TierArg::Low => FrameTier::Low,
            TierArg::Medium => FrameTier::Medium,
            TierArg::High => FrameTier::High,
            TierArg::Ultra => FrameTier::Ultra,
        }
    }
}

/// `--path`: [`RenderPath`] on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PathArg {
    Deferred,
    Forward,
}

impl From<PathArg> for RenderPath {
    fn from(path: PathArg) -> RenderPath {
        match path {
            PathArg::Deferred => RenderPath::Deferred,
            PathArg::Forward => RenderPath::Forward,
        }
    }
}

/// The most props or lights `--props` / `--lights` build.
pub const MAX_ARENA_ITEMS: usize = 100_000;

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// A story-mode shot (.shot.ron): its scene, look and camera at --time.
    #[arg(long)]
    pub shot: Option<PathBuf>,
    /// The time in the shot, seconds (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub time: Option<f32>,
    /// A sequence (.sequence.ron) to render with --frames: frame N shows the cut and shot
    /// time that the sequence's cut list gives for N / fps (default: its frame rate).
    #[arg(long)]
    pub sequence: Option<PathBuf>,
    /// Render frames A..B (inclusive) of the shot into the folder --out.
    #[arg(long, value_parser = parse_frames)]
    pub frames: Option<(u32, u32)>,
    /// Frames per second of the sequence (default: the shot's frame rate).
    #[arg(long)]
    pub fps: Option<f32>,
    /// With --frames: render only the frames not already in the folder as recorded in its
    /// frames.jsonl (file present, same size and SHA-256, same size, view and format).
    #[arg(long)]
    pub resume: bool,
    /// With --frames: render only part K of N (K from 0) of the range: contiguous parts, so
    /// N processes can share one range with no overlap and no gap.
    #[arg(long, value_parser = frames::parse_chunk, value_name = "K/N")]
    pub chunk: Option<(u32, u32)>,
    /// With --frames: png (the tone-mapped picture) or exr (the view's raw float values, see
    /// --exr-depth; for final, the scene-linear HDR before exposure and tone mapping).
    #[arg(long, value_enum, default_value_t = frames::FrameFormat::Png)]
    pub format: frames::FrameFormat,
    /// EXR channels (--format exr, or --out FILE.exr): half (16-bit) or float (32-bit).
    /// Default: half for final and lighting, the scene-linear HDR, which the renderer holds
    /// in half floats (so half loses nothing, and is what compositing tools expect); float
    /// for the data views (depth in metres, positions, exact counts).
    #[arg(long, value_enum, value_name = "DEPTH")]
    pub exr_depth: Option<encode::ExrDepth>,
    /// Debug view name (see `lookdev views`).
    #[arg(long, default_value = "final")]
    pub view: String,
    /// Output file: .png for a picture, .exr for raw float data (with --frames: a folder).
    #[arg(long)]
    pub out: PathBuf,
}

/// "A..B" (inclusive) as (A, B).
pub fn parse_frames(text: &str) -> Result<(u32, u32), String> {
    let (a, b) = text.split_once("..").ok_or_else(|| format!("frames \"{text}\" is not A..B, e.g. 0..47"))?;
    match (a.trim().parse::<u32>(), b.trim().trim_start_matches('=').parse::<u32>()) {
        (Ok(a), Ok(b)) if a <= b => Ok((a, b)),
        (Ok(_), Ok(_)) => Err(format!("frames \"{text}\": the first frame comes after the last")),
        _ => Err(format!("frames \"{text}\" needs two whole numbers, e.g. 0..47")),
    }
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
    /// Also measure the frame after an edit of this kind (frames alternate between two
    /// values), which re-runs only the passes the edit affects, against a whole frame.
    #[arg(long, value_enum)]
    pub edit: Option<BenchEdit>,
    /// Instead of one measurement, sweep the game arena's light count over a list, e.g.
    /// `lights=16,64,256,1024`, timing the deferred and the forward path at each (keeps
    /// --props, default 300); prints the table and writes it as CSV and an SVG chart.
    #[arg(long, value_parser = parse_sweep)]
    pub sweep: Option<LightSweep>,
    /// Instead of one measurement, time the game arena (keeps --props, default 300) at two
    /// light counts, e.g. `16,512`, in one run: a frame of each in turn, so the machine's
    /// drift falls on both; prints each pass at both counts and the frame ratios.
    #[arg(long, value_parser = parse_lights_pair)]
    pub lights_pair: Option<[usize; 2]>,
    /// Instead of one measurement, measure the frame at each quality tier (low, medium,
    /// high, ultra) and print their costs.
    #[arg(long)]
    pub tiers: bool,
    /// Instead of one measurement, time the frames of `render --shot FILE --frames` (PNG,
    /// and EXR) against bench's untimed frame, at 1280x720 and 1920x1080 (or --size), in
    /// 8 rounds taken in turn of --frames frames each (3 keeps it to a few minutes on
    /// lavapipe); prints ms per frame and the ratios.
    #[arg(long, value_name = "FILE.shot.ron")]
    pub throughput: Option<PathBuf>,
    /// Instead of one measurement, time what the editor does after a slider moves (a sun
    /// intensity edit: lighting on): from the change to new pixels, at the render scale
    /// (full size) and at the interactive scale used while dragging (half size).
    #[arg(long)]
    pub interactive: bool,
    /// The view whose frames are measured (see `lookdev views`), or `all`: every debug
    /// view in turn (the brute-force `ssao-reference` aside), each view's own pass against
    /// the tone map's, in one run.
    #[arg(long, default_value = "final")]
    pub view: String,
    /// Instead of one measurement, time the environment: prefiltering it (the look's or
    /// --environment's HDRI, else a synthetic 2048x1024 one), and the frame it lights
    /// against the flat ambient's, a frame of each in turn.
    #[arg(long)]
    pub env_cost: bool,
    /// Instead of one measurement, time the creative LUT: frames with it (the look's
    /// `grading.lut_file`, else a 33³ identity) and without it, a frame of each in turn.
    #[arg(long)]
    pub lut_cost: bool,
    /// Redraw the chart of an earlier sweep from its CSV (written beside it as .svg).
    #[arg(long)]
    pub sweep_redraw: Option<PathBuf>,
    /// The folder the sweep's `lights-sweep.csv` and `lights-sweep.svg` go to.
    #[arg(long, default_value = ".")]
    pub sweep_out: PathBuf,
}

/// `--sweep lights=...`: the light counts to measure.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LightSweep(pub Vec<usize>);

/// "lights=16,64,256" as the light counts.
pub fn parse_sweep(text: &str) -> Result<LightSweep, String> {
    let Some(list) = text.strip_prefix("lights=") else {
        return Err(format!("sweep \"{text}\" must be lights=N,N,..., e.g. lights=16,64,256,1024"));
    };
    let counts: Result<Vec<usize>, _> = list.split(',').map(|n| n.trim().parse::<usize>()).collect();
    match counts {
        Ok(counts) if !counts.is_empty() && counts.iter().all(|&n| n <= MAX_ARENA_ITEMS) => Ok(LightSweep(counts)),
        Ok(_) => Err(format!("sweep \"{text}\": each light count must be at most {MAX_ARENA_ITEMS}")),
        Err(_) => Err(format!("sweep \"{text}\" needs whole numbers, e.g. lights=16,64,256,1024")),
    }
}

/// "16,512" as the two light counts of `--lights-pair`.
pub fn parse_lights_pair(text: &str) -> Result<[usize; 2], String> {
    let counts: Vec<Result<usize, _>> = text.split(',').map(|n| n.trim().parse::<usize>()).collect();
    match counts.as_slice() {
        [Ok(a), Ok(b)] if *a <= MAX_ARENA_ITEMS && *b <= MAX_ARENA_ITEMS => Ok([*a, *b]),
        [Ok(_), Ok(_)] => Err(format!("--lights-pair \"{text}\": each light count must be at most {MAX_ARENA_ITEMS}")),
        _ => Err(format!("--lights-pair \"{text}\" needs two whole numbers, e.g. 16,512")),
    }
}

/// The edits `lookdev bench --edit` measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchEdit {
    /// Exposure +0.5 EV: tone mapping only.
    Exposure,
    /// Focal depth x0.8: depth of field and tone mapping.
    Dof,
    /// SSAO strength x0.8: SSAO and everything after it.
    Ssao,
    /// Sun intensity x1.2: lighting and everything after it.
    Light,
    /// The camera orbits 1 degree: everything but the cached shadow maps.
    Camera,
}

impl BenchEdit {
    pub fn name(self) -> &'static str {
        match self {
            BenchEdit::Exposure => "exposure",
            BenchEdit::Dof => "dof",
            BenchEdit::Ssao => "ssao",
            BenchEdit::Light => "light",
            BenchEdit::Camera => "camera",
        }
    }

    /// The name with its article, as the report's sentences read ("an exposure", "a dof").
    pub fn with_article(self) -> String {
        let article = if self.name().starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("{article} {}", self.name())
    }

    /// The look and camera after the edit.
    pub fn apply(
        self,
        look: &LookSettings,
        camera: &lookdev_renderer::Camera,
    ) -> (LookSettings, lookdev_renderer::Camera) {
        let (mut look, mut camera) = (look.clone(), *camera);
        match self {
            BenchEdit::Exposure => look.tonemap.exposure_ev += 0.5,
            BenchEdit::Dof => look.dof.focal_depth_m *= 0.8,
            BenchEdit::Ssao => look.ssao.strength *= 0.8,
            BenchEdit::Light => look.lighting.sun_intensity *= 1.2,
            BenchEdit::Camera => {
                let orbit = glam::Quat::from_rotation_y(1f32.to_radians());
                camera.eye = camera.target + orbit * (camera.eye - camera.target);
            }
        }
        (look, camera)
    }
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
    let is_shot = |p: &Path| p.to_string_lossy().ends_with(".shot.ron");
    if is_shot(&args.a) || is_shot(&args.b) {
        let a = Shot::read(&args.a)?.value;
        let b = Shot::read(&args.b)?.value;
        let diffs = a.diff(&b);
        let mut out: String = diffs.iter().map(|d| format!("{d}\n")).collect();
        if diffs.is_empty() {
            out.push_str(&format!("{} and {} are the same shot\n", args.a.display(), args.b.display()));
        }
        return Ok((out, !diffs.is_empty()));
    }
    let a = load_look(Some(&args.a))?;
    let b = load_look(Some(&args.b))?;
    let diffs = crate::compare::look_diff_lines(&a, Some(&args.a), &b, Some(&args.b));
    let mut out: String = diffs.iter().map(|d| format!("{d}\n")).collect();
    if diffs.is_empty() {
        out.push_str(&format!("{} and {} are the same look\n", args.a.display(), args.b.display()));
    }
    Ok((out, !diffs.is_empty()))
}

impl SceneArgs {
    /// The output size: --size, else 1280 wide at the aspect ratio of the --camera where
    /// the scene file gives it one (height rounded to even), else 1280x720.
    pub fn output_size(&self, scene: &Scene) -> (u32, u32) {
        if let Some(size) = self.size {
            return size;
        }
        let aspect = self.camera.as_deref().and_then(|name| scene.find_camera(name).ok()).and_then(|c| c.aspect_ratio);
        match aspect {
            Some(aspect) => (1280, ((1280.0 / aspect / 2.0).round() as u32 * 2).clamp(2, 8192)),
            None => (1280, 720),
        }
    }
}

/// The camera: --eye/--target when given, else the scene's own, else one framing its bounds.
pub fn camera_for(args: &SceneArgs, scene: &Scene) -> Result<Camera> {
    let mut camera = match &args.camera {
        Some(selector) => {
            let named = scene.find_camera(selector).map_err(|e| anyhow!(e))?;
            eprintln!("lookdev: using camera \"{}\" ({})", named.id.name, named.id.origin());
            named.camera
        }
        None => scene.default_camera(),
    };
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

fn headless_renderer(scene: &Scene, size: (u32, u32), args: &SceneArgs) -> Result<(Gpu, Renderer)> {
    let gpu = Gpu::new_headless()?;
    let renderer = renderer_on(&gpu, scene, size, args)?;
    Ok((gpu, renderer))
}

/// A renderer on `gpu` for `scene` at `width` x `height`, set up as the command line says
/// (`--path`, `--no-culling`, `--two-sided`, `--general-pipelines`).
fn renderer_on(gpu: &Gpu, scene: &Scene, (width, height): (u32, u32), args: &SceneArgs) -> Result<Renderer> {
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, width, height)?;
    renderer.set_path(args.path.into());
    renderer.set_culling(!args.no_culling);
    renderer.set_back_face_culling(!args.two_sided);
    renderer.set_specialised(!args.general_pipelines);
    renderer.try_set_scene(scene)?;
    gpu_errors("uploading the scene")?;
    Ok(renderer)
}

/// Fails when the GPU reported an error no scope caught while `what` ran (a picture made
/// despite one is not to be trusted): one sentence, the details behind `-v`.
pub fn gpu_errors(what: &str) -> Result<()> {
    let errors = lookdev_renderer::gpu::take_uncaptured_errors();
    match errors.first() {
        None => Ok(()),
        Some(first) => {
            let more =
                if errors.len() > 1 { format!(" (and {} more GPU errors)", errors.len() - 1) } else { String::new() };
            bail!("the GPU reported an error while {what}: {first}{more}; run with -v for the details")
        }
    }
}

/// A progress bar on stderr over `len` steps of `what` ("{bar} 12/40 frames, 3s elapsed,
/// ETA 7s"), for every long command (`render --frames`, each of `bench`'s loops). Drawn
/// only when stderr is a terminal: CI, tests and pipes get nothing extra, so what a command
/// prints stays as it is.
fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal as _;
    let target = if std::io::stderr().is_terminal() {
        indicatif::ProgressDrawTarget::stderr()
    } else {
        indicatif::ProgressDrawTarget::hidden()
    };
    let template = format!("{{bar:40}} {{pos}}/{{len}} {what}, {{elapsed}} elapsed, ETA {{eta}}");
    let style =
        indicatif::ProgressStyle::with_template(&template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    indicatif::ProgressBar::with_draw_target(Some(len), target).with_style(style)
}

/// Write an output file atomically (never half-written; no `.bak` for renders).
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    files::write_atomic_with(path, false, write)
}

/// What a render starts from: the scene, the base look and the camera, with the shot
/// when there is one.
pub(crate) struct Setup {
    pub scene: Scene,
    pub look: LookSettings,
    pub camera: Camera,
    shot: Option<Shot>,
    /// Seconds the scene took to load.
    load_s: f64,
    /// The look volumes blended at the camera (without a shot, `look` is already blended).
    pub volumes: Vec<crate::volumes::LookVolume>,
    /// The HDRI and the creative LUT `look` names (its paths anchored: absolute), read,
    /// with those of a sequence's cuts' looks; [`LookFiles::give`] hands a frame's to the
    /// renderer.
    pub files: LookFiles,
}

impl Setup {
    /// `look` (a shot's sample at some time, with its `keyed` values) with the volumes
    /// blended at `eye`, the shot's keyed volume weights applied.
    pub fn blended(&self, look: LookSettings, keyed: &[(String, f32)], eye: Vec3) -> LookSettings {
        if self.volumes.is_empty() {
            return look;
        }
        crate::volumes::blend(&look, &crate::volumes::with_keyed_weights(&self.volumes, keyed), eye)
    }
}

/// The volumes `args` names, else the shot's (resolved against its folder).
fn volumes_for(args: &SceneArgs, shot: Option<(&Shot, &Path)>) -> Result<Vec<crate::volumes::LookVolume>> {
    let path = args.volumes.clone().or_else(|| shot.and_then(|(s, p)| s.volumes_path(p)));
    let Some(path) = path else { return Ok(Vec::new()) };
    let loaded = crate::volumes::VolumeSet::read(&path)?;
    for w in &loaded.warnings {
        eprintln!("lookdev: warning: {w}");
    }
    Ok(loaded.value.volumes)
}

pub(crate) fn setup(args: &SceneArgs, shot_path: Option<&Path>) -> Result<Setup> {
    let shot = match shot_path {
        Some(p) => {
            let loaded = Shot::read(p)?;
            for w in &loaded.warnings {
                eprintln!("lookdev: warning: {w}");
            }
            Some(loaded.value)
        }
        None => None,
    };
    let scene_name = match (args.scene.is_empty(), &shot, shot_path) {
        (false, _, _) => args.scene.join(scene::SCENE_SEPARATOR),
        (true, Some(shot), Some(p)) => shot.scene_ref(p),
        _ => "game".to_string(),
    };
    let (scene, load_s) = if args.props.is_some() || args.lights.is_some() {
        if scene_name != "game" {
            bail!("--props and --lights rebuild the game scene; they cannot go with --scene {scene_name}");
        }
        let (props, lights) = (args.props.unwrap_or(300), args.lights.unwrap_or(128));
        if props.max(lights) > MAX_ARENA_ITEMS {
            bail!("--props and --lights take at most {MAX_ARENA_ITEMS} each");
        }
        let start = std::time::Instant::now();
        (scene::builtin::game_arena(props, lights), start.elapsed().as_secs_f64())
    } else {
        load_scene_timed(&scene_name)?
    };
    let look_path = match (&args.look, &shot, shot_path) {
        (Some(l), _, _) => Some(l.clone()),
        (None, Some(shot), Some(p)) => shot.look_path(p),
        _ => None,
    };
    let mut look = load_look(look_path.as_deref())?;
    if let Some(tier) = args.tier {
        look = FrameTier::from(tier).apply(&look);
    }
    let mut files = LookFiles::default();
    look_files_for(args, &mut look, look_path.as_deref(), &mut files)?;
    let camera = camera_for(args, &scene)?;
    let volumes = volumes_for(args, shot.as_ref().zip(shot_path))?;
    if shot.is_none() {
        look = crate::volumes::blend(&look, &volumes, camera.eye);
    }
    Ok(Setup { scene, look, camera, shot, load_s, volumes, files })
}

/// The look's environment with `--environment`, `--env-rotation` and `--env-intensity`
/// applied (a file named on the command line is relative to the working folder, one the
/// look names to the look file at `look_path`), the look's file paths anchored (made
/// absolute), and its HDRI and creative LUT read into `files`; the readers' repairs go to
/// stderr.
pub fn look_files_for(
    args: &SceneArgs,
    look: &mut LookSettings,
    look_path: Option<&Path>,
    files: &mut LookFiles,
) -> Result<()> {
    let env = &mut look.environment;
    let args = &args.environment;
    match args.environment.as_deref() {
        None => {}
        Some("none") => env.source = EnvironmentSource::Flat,
        Some("sky") => env.source = EnvironmentSource::Sky,
        Some(file) => {
            env.source = EnvironmentSource::Hdri;
            env.file = std::path::absolute(file).unwrap_or_else(|_| file.into()).display().to_string();
        }
    }
    for (value, param, field) in [
        (args.env_rotation, EnvironmentSettings::ROTATION_DEG, &mut env.rotation_deg),
        (args.env_intensity, EnvironmentSettings::INTENSITY_EV, &mut env.intensity_ev),
    ] {
        if let Some(value) = value {
            if !param.contains(value) {
                let flag = if param.key == "rotation_deg" { "--env-rotation" } else { "--env-intensity" };
                bail!("{flag} {value} is outside {} to {} {}", param.min, param.max, param.unit);
            }
            *field = value;
        }
    }
    if env.source == EnvironmentSource::Hdri && env.file.trim().is_empty() {
        bail!("the look's environment is an HDRI but it names no file (environment.file); give --environment FILE.hdr");
    }
    crate::look_files::anchor(look, look_path);
    for warning in files.load(look, None)? {
        eprintln!("lookdev: warning: {warning}");
    }
    Ok(())
}

/// `lookdev cameras FILE`: one line per camera, in the order a bare `--camera N` counts:
/// its position, name, glTF camera index, node (with the node's name where it has one),
/// eye, vertical FOV, near and far planes, and aspect ratio where the file gives one.
pub fn cameras(args: &CamerasArgs) -> Result<String> {
    let scene = load_scene(&args.file)?;
    if scene.cameras.is_empty() {
        return Ok(format!("{} has no cameras of its own (the default camera frames its bounds)\n", args.file));
    }
    Ok(scene
        .cameras
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (id, e) = (&c.id, c.camera.eye);
            let node_name = id.node_name.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default();
            format!(
                "{i:<3} {:<24} {:<5} {:<24} eye ({:.3}, {:.3}, {:.3})  fov {:.1}°  near {} m  far {} m{}\n",
                id.name,
                format!("#{}", id.gltf_camera),
                format!("node {}{node_name}", id.node),
                e.x,
                e.y,
                e.z,
                c.camera.fov_y_rad.to_degrees(),
                c.camera.near_m,
                c.camera.far_m,
                c.aspect_ratio.map(|a| format!("  aspect {a:.3}")).unwrap_or_default()
            )
        })
        .collect())
}

pub fn views() -> String {
    let mut out = String::new();
    for v in DebugView::ALL {
        out.push_str(&format!("{:<16} {}\n{:<16} EXR: {}\n", v.name(), v.description(), "", v.data_description()));
    }
    out
}
