//! The command line (DESIGN.md's contract): `lookdev [FILE]`, `lookdev render`, `lookdev bench`,
//! `lookdev views`, `lookdev params`, `lookdev diff`, `lookdev export`. Errors come back as one sentence; `main` prints it to stderr and exits 1.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;
use lookdev_renderer::settings::FrameTier;
use lookdev_renderer::{Camera, DebugView, FrameInput, Gpu, LookSettings, RenderPath, Renderer, Scene, scene};

use crate::document::files;
use crate::timeline::shot::Shot;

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
    /// List a scene file's cameras (index, name, position, vertical FOV) for --camera.
    Cameras(CamerasArgs),
    /// Every look parameter: path, unit, range, default (`--markdown`: the reference page).
    Params(ParamsArgs),
    /// The parameters (or shot keys) that differ between two looks or shots (exit 1 when any differ).
    Diff(DiffArgs),
    /// Write a look (or a shot) resolved for a game runtime (`*.game.ron`).
    Export(crate::export::ExportArgs),
    /// Import a glTF camera animation as a story-mode shot (`*.shot.ron`).
    ImportShot(crate::import_shot::ImportShotArgs),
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
    /// One of the scene file's cameras, by name or index (see `lookdev cameras`).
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
    /// Render frames A..B (inclusive) of the shot into the folder --out.
    #[arg(long, value_parser = parse_frames)]
    pub frames: Option<(u32, u32)>,
    /// Frames per second of the sequence (default: the shot's frame rate).
    #[arg(long)]
    pub fps: Option<f32>,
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
    /// Instead of one measurement, measure the frame at each quality tier (low, medium,
    /// high, ultra) and print their costs.
    #[arg(long)]
    pub tiers: bool,
    /// Instead of one measurement, time what the editor does after a slider moves (a sun
    /// intensity edit: lighting on): from the change to new pixels, at the render scale
    /// (full size) and at the interactive scale used while dragging (half size).
    #[arg(long)]
    pub interactive: bool,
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

/// `bench --edit`: the frame after an edit against a whole frame, wall clock (render
/// submitted to GPU finished), medians over the same number of frames.
#[derive(Clone, Debug)]
pub struct EditReport {
    pub edit: BenchEdit,
    /// The stage the edited frames resumed at ("whole frame" when none).
    pub stage: String,
    pub edited: PassStats,
    pub whole: PassStats,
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
    Ok(load_scene_timed(name_or_path)?.0)
}

/// [`load_scene`] and how long it took (reading, parsing and decoding images), seconds.
/// Several parts joined by [`scene::SCENE_SEPARATOR`] (`a.gltf + b.gltf`, what repeated
/// `--scene` options and the editor's Add give) load into one scene, in order.
pub fn load_scene_timed(name_or_path: &str) -> Result<(Scene, f64)> {
    let start = std::time::Instant::now();
    let mut parts = name_or_path.split(scene::SCENE_SEPARATOR).map(str::trim);
    let mut scene = load_one_scene(parts.next().unwrap_or_default())?;
    for part in parts {
        scene.merge(load_one_scene(part)?);
    }
    Ok((scene, start.elapsed().as_secs_f64()))
}

fn load_one_scene(name_or_path: &str) -> Result<Scene> {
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
    let scene = scene::gltf_import::load(path)?;
    for warning in &scene.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    Ok(scene)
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
        Some(name) => scene.find_camera(name).map_err(|e| anyhow!(e))?.camera,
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

fn headless_renderer(scene: &Scene, (width, height): (u32, u32), args: &SceneArgs) -> Result<(Gpu, Renderer)> {
    let gpu = Gpu::new_headless()?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, width, height)?;
    renderer.set_path(args.path.into());
    renderer.set_culling(!args.no_culling);
    renderer.set_back_face_culling(!args.two_sided);
    renderer.set_specialised(!args.general_pipelines);
    renderer.try_set_scene(scene)?;
    gpu_errors("uploading the scene")?;
    Ok((gpu, renderer))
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
    let camera = camera_for(args, &scene)?;
    Ok(Setup { scene, look, camera, shot, load_s })
}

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
    /// Reading and decoding the scene files, seconds.
    pub load_s: f64,
    /// Uploading the scene (mip chains included) and building the renderer, seconds.
    pub upload_s: f64,
    pub textures: usize,
    /// The scene's objects and local lights.
    pub objects: usize,
    pub lights: usize,
    /// GPU memory of the scene's textures with their mips, bytes.
    pub texture_bytes: u64,
    pub passes: Vec<PassStats>,
    /// Sum of the passes' GPU times per frame.
    pub gpu_frame: PassStats,
    /// Submit-to-finished wall-clock time per frame on the CPU.
    pub wall_frame: PassStats,
    /// The same without timestamp queries (see [`measure_frames`]).
    pub untimed_frame: Option<PassStats>,
    pub edit: Option<EditReport>,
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
    check_frames(args.frames)?;
    if let Some(path) = &args.json {
        files::check_writable(path)?;
    }
    let Setup { scene, look, camera, load_s, .. } = setup(&args.scene, None)?;
    let upload = std::time::Instant::now();
    let (gpu, mut renderer) = headless_renderer(&scene, args.scene.output_size(&scene), &args.scene)?;
    let upload_s = upload.elapsed().as_secs_f64();
    require_timestamps(&gpu, &renderer)?;
    renderer.set_profiling(true);
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let measured = measure_frames(&mut renderer, &input, args.frames, 3, true);
    let edit = args.edit.map(|edit| bench_edit(&mut renderer, edit, &look, &camera, args.frames));
    gpu_errors("benchmarking")?;
    let report = BenchReport {
        scene: match (args.scene.props.is_some() || args.scene.lights.is_some(), args.scene.scene.is_empty()) {
            (true, _) => scene.name.clone(),
            (false, true) => "game".into(),
            (false, false) => args.scene.scene.join(scene::SCENE_SEPARATOR),
        },
        objects: scene.objects.len(),
        lights: scene.lights.len(),
        load_s,
        upload_s,
        textures: scene.textures.len(),
        texture_bytes: renderer.texture_bytes(),
        width: renderer.size().0,
        height: renderer.size().1,
        frames: args.frames,
        adapter: gpu.adapter_description(),
        passes: measured.passes,
        gpu_frame: measured.gpu_frame,
        wall_frame: measured.wall_frame,
        untimed_frame: measured.untimed_frame,
        edit,
    };
    if let Some(path) = &args.json {
        let text = serde_json_string(&report);
        write_atomic(path, |tmp| {
            std::fs::write(tmp, text).with_context(|| format!("cannot write {}", path.display()))
        })?;
    }
    Ok(report)
}

/// `lookdev bench --interactive`: the wall-clock time from a slider change (the sun
/// intensity, as the Lighting tab's slider sets it) to new pixels, as the editor renders it
/// (only the passes from the lighting stage on, then waiting for the GPU), at full size and
/// at half size (the editor's default interactive scale while a slider is dragged).
pub fn bench_interactive(args: &BenchArgs) -> Result<String> {
    check_frames(args.frames)?;
    let setup = setup(&args.scene, None)?;
    let (width, height) = args.scene.output_size(&setup.scene);
    let (gpu, mut renderer) = headless_renderer(&setup.scene, (width, height), &args.scene)?;
    let mut rows = Vec::new();
    for (name, scale) in [("render scale 100 %", 1.0f32), ("interactive scale 50 %", 0.5)] {
        let size = (((width as f32 * scale).round() as u32).max(8), ((height as f32 * scale).round() as u32).max(8));
        renderer.resize(size.0, size.1);
        let mut look = setup.look.clone();
        let mut samples = Vec::new();
        let mut stage = None;
        for frame in 0..args.frames + 2 {
            // A slider step each frame, as a drag gives.
            look.lighting.sun_intensity = setup.look.lighting.sun_intensity * if frame % 2 == 0 { 1.05 } else { 0.95 };
            let start = std::time::Instant::now();
            renderer.render(&FrameInput { camera: &setup.camera, look: &look, view: DebugView::Final });
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            if frame >= 2 {
                samples.push(start.elapsed().as_secs_f64() * 1e3);
                stage = renderer.last_resumed();
            }
        }
        rows.push((name, size, stats(name, samples), stage));
    }
    gpu_errors("benchmarking the interactive response")?;
    let mut out = format!(
        "lookdev bench --interactive: {} at {width}x{height}, a sun-intensity slider step per frame, {} frames, {}\n{:<24} {:>10} {:>12} {:>10}  re-runs from\n",
        setup.scene.name,
        args.frames,
        gpu.adapter_description(),
        "",
        "size",
        "median ms",
        "p95 ms"
    );
    for (name, size, s, stage) in &rows {
        out.push_str(&format!(
            "{name:<24} {:>10} {:>12.1} {:>10.1}  {}\n",
            format!("{}x{}", size.0, size.1),
            s.median_ms,
            s.p95_ms,
            stage.map_or("whole frame", |s| s.name())
        ));
    }
    if let [(_, _, full, _), (_, _, half, _)] = rows.as_slice() {
        out.push_str(&format!("interactive / full: {:.2}\n", half.median_ms / full.median_ms.max(1e-9)));
    }
    Ok(out)
}

/// `lookdev bench --tiers`: the median GPU and wall-clock frame at each [`FrameTier`] of
/// the scene's look, and each against High's, as a table.
pub fn bench_tiers(args: &BenchArgs) -> Result<String> {
    check_frames(args.frames)?;
    let setup = setup(&args.scene, None)?;
    let (gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    require_timestamps(&gpu, &renderer)?;
    renderer.set_profiling(true);
    let mut rows = Vec::new();
    for tier in FrameTier::ALL {
        eprintln!("lookdev: tier {}", tier.name());
        let look = tier.apply(&setup.look);
        let input = FrameInput { camera: &setup.camera, look: &look, view: DebugView::Final };
        rows.push((tier, measure_frames(&mut renderer, &input, args.frames, 3, true)));
    }
    gpu_errors("benchmarking the tiers")?;
    let (width, height) = renderer.size();
    let high = rows.iter().find(|(t, _)| *t == FrameTier::High).map_or(1.0, |(_, m)| m.gpu_frame.median_ms);
    let mut out = format!(
        "lookdev bench --tiers: {} ({} objects, {} lights) at {width}x{height}, {} frames, {}\n{:<8} {:>14} {:>14} {:>14} {:>9}  {}\n",
        setup.scene.name,
        setup.scene.objects.len(),
        setup.scene.lights.len(),
        args.frames,
        gpu.adapter_description(),
        "tier",
        "GPU frame ms",
        "wall ms",
        "untimed ms",
        "vs high",
        "what it sets"
    );
    for (tier, m) in &rows {
        out.push_str(&format!(
            "{:<8} {:>14.1} {:>14.1} {:>14.1} {:>8.2}x  {}\n",
            tier.name(),
            m.gpu_frame.median_ms,
            m.wall_frame.median_ms,
            m.untimed_frame.as_ref().map_or(f64::NAN, |u| u.median_ms),
            m.gpu_frame.median_ms / high.max(1e-9),
            tier.help()
        ));
    }
    Ok(out)
}

/// `--frames` must ask for at least one frame.
pub fn check_frames(frames: u32) -> Result<()> {
    if frames == 0 {
        bail!("--frames must be at least 1");
    }
    Ok(())
}

/// Benchmarks time passes with GPU timestamps: say so when the adapter has none.
pub fn require_timestamps(gpu: &Gpu, renderer: &Renderer) -> Result<()> {
    if !renderer.can_profile() {
        bail!("this adapter ({}) has no GPU timestamp queries, so passes cannot be timed", gpu.adapter_description());
    }
    Ok(())
}

/// Per-pass, GPU-frame and wall-clock statistics over some frames.
pub struct Measured {
    pub passes: Vec<PassStats>,
    pub gpu_frame: PassStats,
    pub wall_frame: PassStats,
    /// The same whole frames drawn without timestamp queries, as the editor draws them when
    /// it is not profiling: the figure to compare with another engine's frame time (None
    /// when not asked for).
    pub untimed_frame: Option<PassStats>,
}

impl Measured {
    /// The median of the passes called `labels`, summed (0 for a pass that did not run).
    pub fn median_of(&self, labels: &[&str]) -> f64 {
        self.passes.iter().filter(|p| labels.contains(&p.pass.as_str())).map(|p| p.median_ms).sum()
    }
}

/// Render `frames` whole frames of `input` (after `warm_up` frames) on a profiling renderer,
/// shadow maps included as if the sun moved every frame, with a progress bar on stderr
/// (hidden when it is not a terminal). With `untimed`, each timed frame is followed by the
/// same whole frame drawn without timestamp queries (reuse off), timed on the CPU from
/// submission to the GPU finishing, as the editor draws when it is not profiling: the figure
/// to compare with an engine that writes no timestamps (on lavapipe the two differ by less
/// than the machine's noise).
pub fn measure_frames(
    renderer: &mut Renderer,
    input: &FrameInput,
    frames: u32,
    warm_up: u32,
    untimed: bool,
) -> Measured {
    let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
    let mut gpu_totals = Vec::new();
    let mut walls = Vec::new();
    let mut untimed_walls = Vec::new();
    let reuse = renderer.reuses();
    let bar = indicatif::ProgressBar::new(u64::from(frames + warm_up)).with_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} frames ({warm_up} warm-up), {{elapsed}} elapsed, ETA {{eta}}"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    for frame in 0..frames + warm_up {
        bar.inc(1);
        renderer.invalidate_shadows();
        let start = std::time::Instant::now();
        renderer.render(input);
        let wall = start.elapsed().as_secs_f64() * 1e3;
        if frame >= warm_up {
            walls.push(wall);
            gpu_totals.push(renderer.last_timings().iter().map(|t| t.ms).sum());
            for t in renderer.last_timings() {
                match per_pass.iter_mut().find(|(name, _)| name == t.label) {
                    Some((_, samples)) => samples.push(t.ms),
                    None => per_pass.push((t.label.to_string(), vec![t.ms])),
                }
            }
        }
        if untimed {
            renderer.set_profiling(false);
            renderer.set_reuse(false);
            renderer.invalidate_shadows();
            let wall = render_and_wait_ms(renderer, input);
            if frame >= warm_up {
                untimed_walls.push(wall);
            }
            renderer.set_reuse(reuse);
            renderer.set_profiling(true);
        }
    }
    bar.finish_and_clear();
    Measured {
        passes: per_pass.into_iter().map(|(name, samples)| stats(&name, samples)).collect(),
        gpu_frame: stats("frame (GPU, sum of passes)", gpu_totals),
        wall_frame: stats("frame (wall clock)", walls),
        untimed_frame: untimed.then(|| stats("frame (wall, no timestamps)", untimed_walls)),
    }
}

/// Render one frame with profiling off and wait for the GPU to finish it: its wall-clock time
/// from submission, in ms.
fn render_and_wait_ms(renderer: &mut Renderer, input: &FrameInput) -> f64 {
    let start = std::time::Instant::now();
    renderer.render(input);
    let _ = renderer.device().poll(wgpu::PollType::wait_indefinitely());
    start.elapsed().as_secs_f64() * 1e3
}

/// Time `frames` frames that alternate between the look and camera before and after `edit`,
/// first as whole frames (reuse off, the shadow maps redrawn as in the main measurement),
/// then as the editor renders them (only the passes the edit affects).
fn bench_edit(
    renderer: &mut Renderer,
    edit: BenchEdit,
    look: &LookSettings,
    camera: &lookdev_renderer::Camera,
    frames: u32,
) -> EditReport {
    let (look_b, camera_b) = edit.apply(look, camera);
    let inputs = [
        FrameInput { camera, look, view: DebugView::Final },
        FrameInput { camera: &camera_b, look: &look_b, view: DebugView::Final },
    ];
    renderer.set_profiling(false);
    let time = |renderer: &mut Renderer, whole: bool| -> (Vec<f64>, Option<lookdev_renderer::settings::Stage>) {
        renderer.set_reuse(!whole);
        let mut walls = Vec::new();
        let mut stage = None;
        for frame in 0..=frames {
            if whole {
                renderer.invalidate_shadows();
            }
            let wall = render_and_wait_ms(renderer, &inputs[frame as usize % 2]);
            // The first frame follows the main measurement's look: not an edit.
            if frame > 0 {
                walls.push(wall);
                stage = renderer.last_resumed();
            }
        }
        (walls, stage)
    };
    let (whole, _) = time(renderer, true);
    let (edited, stage) = time(renderer, false);
    renderer.set_reuse(true);
    EditReport {
        edit,
        stage: stage.map_or("whole frame".to_string(), |s| s.name().to_string()),
        edited: stats(&format!("frame after {} edit", edit.with_article()), edited),
        whole: stats("whole frame (no reuse)", whole),
    }
}

/// The bench report as a table.
pub fn format_report(report: &BenchReport) -> String {
    let mut out = format!(
        "lookdev bench: scene {} ({} objects, {} lights) at {}x{}, {} frames, {}\nscene loaded in {:.2} s, uploaded in {:.2} s; {} textures, {:.1} MiB on the GPU with mips\n{:<28} {:>11} {:>11}\n",
        report.scene,
        report.objects,
        report.lights,
        report.width,
        report.height,
        report.frames,
        report.adapter,
        report.load_s,
        report.upload_s,
        report.textures,
        report.texture_bytes as f64 / (1024.0 * 1024.0),
        "pass",
        "median ms",
        "p95 ms"
    );
    for p in report.passes.iter().chain([&report.gpu_frame, &report.wall_frame]).chain(&report.untimed_frame) {
        out.push_str(&format!("{:<28} {:>11.3} {:>11.3}\n", p.pass, p.median_ms, p.p95_ms));
    }
    if let Some(edit) = &report.edit {
        out.push_str(&format!(
            "\nafter {} edit the frame re-runs from {} (wall clock, {} frames):\n",
            edit.edit.with_article(),
            edit.stage,
            report.frames
        ));
        for p in [&edit.whole, &edit.edited] {
            out.push_str(&format!("{:<28} {:>11.3} {:>11.3}\n", p.pass, p.median_ms, p.p95_ms));
        }
        out.push_str(&format!("{:<28} {:>11.3}\n", "ratio (edited / whole)", edit.ratio()));
    }
    out
}

impl EditReport {
    /// The edited frame's median over the whole frame's.
    pub fn ratio(&self) -> f64 {
        self.edited.median_ms / self.whole.median_ms.max(1e-9)
    }
}

/// A tiny JSON writer for the bench report (keeps serde_json out of the dependency tree).
fn serde_json_string(report: &BenchReport) -> String {
    let pass = |p: &PassStats| {
        format!("{{\"pass\": \"{}\", \"median_ms\": {:.6}, \"p95_ms\": {:.6}}}", p.pass, p.median_ms, p.p95_ms)
    };
    let passes: Vec<String> = report.passes.iter().map(|p| format!("    {}", pass(p))).collect();
    let edit = report.edit.as_ref().map_or(String::new(), |e| {
        format!(
            ",\n  \"edit\": {{\"kind\": \"{}\", \"stage\": \"{}\", \"edited\": {}, \"whole\": {}, \"ratio\": {:.6}}}",
            e.edit.name(),
            e.stage,
            pass(&e.edited),
            pass(&e.whole),
            e.ratio()
        )
    });
    format!(
        "{{\n  \"scene\": \"{}\",\n  \"width\": {},\n  \"height\": {},\n  \"frames\": {},\n  \"adapter\": \"{}\",\n  \"load_s\": {:.6},\n  \"upload_s\": {:.6},\n  \"textures\": {},\n  \"objects\": {},\n  \"lights\": {},\n  \"texture_bytes\": {},\n  \"passes\": [\n{}\n  ],\n  \"gpu_frame\": {},\n  \"wall_frame\": {}{}{}\n}}\n",
        report.scene.replace('\\', "\\\\").replace('"', "\\\""),
        report.width,
        report.height,
        report.frames,
        report.adapter.replace('\\', "\\\\").replace('"', "\\\""),
        report.load_s,
        report.upload_s,
        report.textures,
        report.objects,
        report.lights,
        report.texture_bytes,
        passes.join(",\n"),
        pass(&report.gpu_frame),
        pass(&report.wall_frame),
        report.untimed_frame.as_ref().map_or(String::new(), |p| format!(",\n  \"untimed_frame\": {}", pass(p))),
        edit
    )
}

/// `lookdev cameras FILE`: one line per camera.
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
            let e = c.camera.eye;
            format!(
                "{i:<3} {:<24} eye ({:.3}, {:.3}, {:.3})  fov {:.1}°  near {} m  far {} m{}\n",
                c.name,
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
