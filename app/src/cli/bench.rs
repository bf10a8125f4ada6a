//! `lookdev bench`: every pass timed with GPU timestamps over many frames (median and p95),
//! the frame after an edit against a whole one (`--edit`), the quality tiers (`--tiers`) and
//! a slider step at full and interactive scale (`--interactive`), as a table or JSON.

use anyhow::{Context, Result, bail};
use lookdev_renderer::settings::FrameTier;
use lookdev_renderer::{DebugView, FrameInput, Gpu, LookSettings, Renderer, scene};

use super::{BenchArgs, BenchEdit, Setup, gpu_errors, headless_renderer, progress_bar, setup, write_atomic};
use crate::document::files;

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
    /// The view measured (`--view`).
    pub view: DebugView,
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
    /// With `--volumes`: the look volumes' blend at a camera position on the CPU, what each
    /// frame of a render with volumes runs before it renders (its median over as many
    /// positions as frames, along a line through the volumes).
    pub volume_blend: Option<PassStats>,
}

pub(super) fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[rank.min(sorted.len() - 1)]
}

pub(super) fn stats(name: &str, mut samples: Vec<f64>) -> PassStats {
    samples.sort_by(|a, b| a.total_cmp(b));
    PassStats { pass: name.to_string(), median_ms: percentile(&samples, 0.5), p95_ms: percentile(&samples, 0.95) }
}

pub fn bench(args: &BenchArgs) -> Result<BenchReport> {
    check_frames(args.frames)?;
    if let Some(path) = &args.json {
        files::check_writable(path)?;
    }
    let view = super::render::view_named(&args.view)?;
    let Setup { scene, look, camera, load_s, files, volumes, .. } = setup(&args.scene, None)?;
    let upload = std::time::Instant::now();
    let (gpu, mut renderer) = headless_renderer(&scene, args.scene.output_size(&scene), &args.scene)?;
    files.give(&mut renderer, &look, None);
    let upload_s = upload.elapsed().as_secs_f64();
    require_timestamps(&gpu, &renderer)?;
    renderer.set_profiling(true);
    let input = FrameInput { camera: &camera, look: &look, view };
    let measured = measure_frames(&mut renderer, &input, args.frames, 3, true);
    let edit = args.edit.map(|edit| bench_edit(&mut renderer, edit, &look, &camera, args.frames));
    let volume_blend = (!volumes.is_empty()).then(|| time_volume_blend(&look, &volumes, args.frames));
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
        view,
        adapter: gpu.adapter_description(),
        passes: measured.passes,
        gpu_frame: measured.gpu_frame,
        wall_frame: measured.wall_frame,
        untimed_frame: measured.untimed_frame,
        edit,
        volume_blend,
    };
    if let Some(path) = &args.json {
        let text = serde_json_string(&report);
        write_atomic(path, |tmp| {
            std::fs::write(tmp, text).with_context(|| format!("cannot write {}", path.display()))
        })?;
    }
    Ok(report)
}

/// The CPU time of [`crate::volumes::blend`] over `volumes` at `frames` camera positions on
/// the line through the first and last volume's centres (and a volume's length beyond), each
/// timed alone: the work a render with volumes adds to each frame.
fn time_volume_blend(look: &LookSettings, volumes: &[crate::volumes::LookVolume], frames: u32) -> PassStats {
    let (first, last) = (volumes[0].shape.center(), volumes[volumes.len() - 1].shape.center());
    let mut samples: Vec<f64> = (0..frames.max(1))
        .map(|i| {
            let t = i as f32 / frames.max(2).saturating_sub(1) as f32 * 1.4 - 0.2;
            let eye = first.lerp(last, t) + glam::Vec3::Y * 0.1;
            let start = std::time::Instant::now();
            std::hint::black_box(crate::volumes::blend(look, volumes, std::hint::black_box(eye)));
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    PassStats {
        pass: format!("volume blend (CPU, {} volumes)", volumes.len()),
        median_ms: percentile(&samples, 0.5),
        p95_ms: percentile(&samples, 0.95),
    }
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
    setup.files.give(&mut renderer, &setup.look, None);
    let mut rows = Vec::new();
    let bar = progress_bar(2 * u64::from(args.frames + 2), "slider steps (full size, then half)");
    for (name, scale) in [("render scale 100 %", 1.0f32), ("interactive scale 50 %", 0.5)] {
        let size = (((width as f32 * scale).round() as u32).max(8), ((height as f32 * scale).round() as u32).max(8));
        renderer.resize(size.0, size.1);
        let mut look = setup.look.clone();
        let mut samples = Vec::new();
        let mut stage = None;
        for frame in 0..args.frames + 2 {
            bar.inc(1);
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
    bar.finish_and_clear();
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

/// `--view all`.
pub const ALL_VIEWS: &str = "all";

/// `lookdev bench --view all`: every view's frames in turn on one renderer, each view's
/// own pass (the tone map for `final` and `lighting`, else the debug view pass) with its
/// median against the tone map's, and the GPU frame, as a table. The brute-force
/// `ssao-reference` is left out (`--view ssao-reference` measures it alone).
pub fn bench_views(args: &BenchArgs) -> Result<String> {
    check_frames(args.frames)?;
    let setup = setup(&args.scene, None)?;
    let (gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    setup.files.give(&mut renderer, &setup.look, None);
    require_timestamps(&gpu, &renderer)?;
    renderer.set_profiling(true);
    // As the editor does while it starts.
    let build = std::time::Instant::now();
    if !args.scene.general_pipelines {
        renderer.build_view_pipelines();
    }
    let build_s = build.elapsed().as_secs_f64();
    let warm = std::time::Instant::now();
    if !args.scene.general_pipelines {
        let input = FrameInput { camera: &setup.camera, look: &setup.look, view: DebugView::Final };
        renderer.warm_views(&input);
        let _ = renderer.device().poll(wgpu::PollType::wait_indefinitely());
    }
    let warm_s = warm.elapsed().as_secs_f64();
    // The tone map's own pass: with depth of field on, the final image's composite
    // tone-maps it itself, so the reference frame has DoF off.
    let mut reference_look = setup.look.clone();
    reference_look.dof.enabled = false;
    let reference = FrameInput { camera: &setup.camera, look: &reference_look, view: DebugView::Final };
    let mut rows = vec![measure_view(&mut renderer, &reference, args.frames, "final, DoF off")];
    let mut previous = DebugView::Final;
    for view in DebugView::ALL.into_iter().filter(|v| *v != DebugView::SsaoReference) {
        eprintln!("lookdev: view {view}");
        let input = FrameInput { camera: &setup.camera, look: &setup.look, view };
        let first_switch = switch_ms(&mut renderer, &input, previous);
        let again = switch_ms(&mut renderer, &input, previous);
        let mut row = measure_view(&mut renderer, &input, args.frames, view.name());
        row.switch_ms = Some((first_switch, again));
        rows.push(row);
        previous = view;
    }
    gpu_errors("benchmarking the views")?;
    let tone_map_ms = rows[0].pass.as_ref().map_or(f64::NAN, |p| p.median_ms);
    let (width, height) = renderer.size();
    let mut out = format!(
        "lookdev bench --view all: {} at {width}x{height}, {} frames of each view, {}{}\n{}\n{:<20} {:>13} {:>11} {:>13} {:>13} {:>9}\n",
        setup.scene.name,
        args.frames,
        gpu.adapter_description(),
        if args.scene.general_pipelines { ", general pipelines" } else { "" },
        if args.scene.general_pipelines {
            "every view drawn by the general pipeline (the view from a uniform)".to_string()
        } else {
            format!(
                "every view's own pipeline built first and drawn once, as the editor does: {build_s:.2} s and {warm_s:.2} s"
            )
        },
        "view",
        "view pass ms",
        "x tone map",
        "GPU frame ms",
        "switch ms",
        "again ms"
    );
    for row in &rows {
        let (ms, ratio) = match &row.pass {
            Some(p) => (format!("{:.3}", p.median_ms), format!("{:.2}", p.median_ms / tone_map_ms)),
            // DoF on: the composite tone-maps the final image itself.
            None => ("fused".to_string(), "-".to_string()),
        };
        let (switch, again) =
            row.switch_ms.map_or(("-".into(), "-".into()), |(a, b)| (format!("{a:.1}"), format!("{b:.1}")));
        out.push_str(&format!(
            "{:<20} {ms:>13} {ratio:>11} {:>13.3} {switch:>13} {again:>9}\n",
            row.name, row.frame.median_ms
        ));
    }
    out.push_str(
        "view pass: the tone map for final and lighting, else the debug view pass (GPU timestamps, median); \
         switch: the wall-clock time of the first frame after switching from the view above, \
         as the editor renders it (only what the new view needs); again: the same switch a second time\n",
    );
    Ok(out)
}

/// One row of `--view all`.
struct ViewRow {
    name: String,
    /// The view's own pass (None: tone-mapped by the fused DoF composite).
    pass: Option<PassStats>,
    frame: PassStats,
    /// The first switch to the view, and the same switch again.
    switch_ms: Option<(f64, f64)>,
}

fn measure_view(renderer: &mut Renderer, input: &FrameInput, frames: u32, name: &str) -> ViewRow {
    let measured = measure_frames(renderer, input, frames, 3, false);
    let label = if input.view.is_tonemapped() { TONE_MAP_LABEL } else { DEBUG_VIEW_LABEL };
    let pass = measured.passes.iter().find(|p| p.pass == label).cloned();
    ViewRow { name: name.to_string(), pass, frame: measured.gpu_frame, switch_ms: None }
}

/// The first frame of `input`'s view after one of `previous`, as the editor draws it (reuse
/// on, not profiled), wall clock to the GPU being done, in ms.
fn switch_ms(renderer: &mut Renderer, input: &FrameInput, previous: DebugView) -> f64 {
    let (reuse, profiling) = (renderer.reuses(), renderer.is_profiling());
    renderer.set_profiling(false);
    renderer.set_reuse(true);
    render_and_wait_ms(renderer, &FrameInput { view: previous, ..*input });
    let ms = render_and_wait_ms(renderer, input);
    renderer.set_reuse(reuse);
    renderer.set_profiling(profiling);
    ms
}

/// The passes `--view all` compares: the tone map's and the debug view's timestamp labels.
const TONE_MAP_LABEL: &str = lookdev_renderer::passes::tonemap::TonemapPass::LABEL;
const DEBUG_VIEW_LABEL: &str = lookdev_renderer::passes::debug_view::DebugViewPass::LABEL;

/// `lookdev bench --tiers`: the median GPU and wall-clock frame at each [`FrameTier`] of
/// the scene's look, and each against High's, as a table.
pub fn bench_tiers(args: &BenchArgs) -> Result<String> {
    check_frames(args.frames)?;
    let setup = setup(&args.scene, None)?;
    let (gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    setup.files.give(&mut renderer, &setup.look, None);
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

/// Each pass's GPU times over some frames (in the order the passes first ran) and each
/// frame's sum of passes.
#[derive(Default)]
pub(super) struct PassSamples {
    per_pass: Vec<(String, Vec<f64>)>,
    gpu_totals: Vec<f64>,
}

impl PassSamples {
    /// Adds the renderer's last frame.
    pub(super) fn record(&mut self, renderer: &Renderer) {
        self.gpu_totals.push(renderer.last_timings().iter().map(|t| t.ms).sum());
        for t in renderer.last_timings() {
            match self.per_pass.iter_mut().find(|(name, _)| name == t.label) {
                Some((_, samples)) => samples.push(t.ms),
                None => self.per_pass.push((t.label.to_string(), vec![t.ms])),
            }
        }
    }

    /// The frames' sums of passes, in the order they were recorded.
    pub(super) fn gpu_totals(&self) -> &[f64] {
        &self.gpu_totals
    }

    pub(super) fn passes(&self) -> Vec<PassStats> {
        self.per_pass.iter().map(|(name, samples)| stats(name, samples.clone())).collect()
    }

    pub(super) fn gpu_frame(&self) -> PassStats {
        stats("frame (GPU, sum of passes)", self.gpu_totals.clone())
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
    let mut samples = PassSamples::default();
    let mut walls = Vec::new();
    let mut untimed_walls = Vec::new();
    let reuse = renderer.reuses();
    let bar = progress_bar(u64::from(frames + warm_up), &format!("frames ({warm_up} warm-up)"));
    for frame in 0..frames + warm_up {
        bar.inc(1);
        renderer.invalidate_shadows();
        let start = std::time::Instant::now();
        renderer.render(input);
        let wall = start.elapsed().as_secs_f64() * 1e3;
        if frame >= warm_up {
            walls.push(wall);
            samples.record(renderer);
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
        passes: samples.passes(),
        gpu_frame: samples.gpu_frame(),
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
    let what = format!("frames around {} edit (whole, then as the editor renders them)", edit.with_article());
    let bar = progress_bar(2 * u64::from(frames + 1), &what);
    let time = |renderer: &mut Renderer, whole: bool| -> (Vec<f64>, Option<lookdev_renderer::settings::Stage>) {
        renderer.set_reuse(!whole);
        let mut walls = Vec::new();
        let mut stage = None;
        for frame in 0..=frames {
            bar.inc(1);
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
    bar.finish_and_clear();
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
        "lookdev bench: scene {} ({} objects, {} lights) at {}x{}, {} frames{}, {}\nscene loaded in {:.2} s, uploaded in {:.2} s; {} textures, {:.1} MiB on the GPU with mips\n{:<28} {:>11} {:>11}\n",
        report.scene,
        report.objects,
        report.lights,
        report.width,
        report.height,
        report.frames,
        if report.view == DebugView::Final { String::new() } else { format!(" of the {} view", report.view) },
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
    if let Some(blend) = &report.volume_blend {
        out.push_str(&format!(
            "{}: median {:.1} µs, p95 {:.1} µs a frame on the CPU ({:.4} % of the GPU frame)\n",
            blend.pass,
            blend.median_ms * 1e3,
            blend.p95_ms * 1e3,
            100.0 * blend.median_ms / report.gpu_frame.median_ms.max(1e-9)
        ));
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

/// `text` as a JSON string literal, quotes included.
pub(super) fn json_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A tiny JSON writer for the bench report (keeps serde_json out of the dependency tree).
fn serde_json_string(report: &BenchReport) -> String {
    let pass = |p: &PassStats| {
        format!(
            "{{\"pass\": {}, \"median_ms\": {:.6}, \"p95_ms\": {:.6}}}",
            json_string(&p.pass),
            p.median_ms,
            p.p95_ms
        )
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
        "{{\n  \"scene\": {},\n  \"width\": {},\n  \"height\": {},\n  \"frames\": {},\n  \"view\": {},\n  \"adapter\": {},\n  \"load_s\": {:.6},\n  \"upload_s\": {:.6},\n  \"textures\": {},\n  \"objects\": {},\n  \"lights\": {},\n  \"texture_bytes\": {},\n  \"passes\": [\n{}\n  ],\n  \"gpu_frame\": {},\n  \"wall_frame\": {}{}{}\n}}\n",
        json_string(&report.scene),
        report.width,
        report.height,
        report.frames,
        json_string(report.view.name()),
        json_string(&report.adapter),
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
