//! `lookdev bench --sweep lights=16,64,256,1024`: the talk's case for deferred lighting,
//! measured. The game arena (`--props`, default 300) is rebuilt at each light count and
//! timed on both paths: deferred (G-buffer, then one volume per light, which costs the
//! pixels each light touches) and forward (each object lit by every light that reaches
//! it, which costs objects' pixels times their lights). Prints a table and writes it as
//! `lights-sweep.csv` and a chart, `lights-sweep.svg`, into `--sweep-out`.

use std::fmt::Write as _;

use anyhow::{Result, bail};
use lookdev_renderer::passes::deferred_sun::DeferredSunPass;
use lookdev_renderer::passes::forward::ForwardPass;
use lookdev_renderer::passes::lights::LightsPass;
use lookdev_renderer::{DebugView, FrameInput, Gpu, RenderPath, Renderer};

use crate::cli::{BenchArgs, gpu_errors, measure_frames, setup};
use crate::document::files;

/// One light count's medians, milliseconds.
#[derive(Clone, Debug)]
pub struct SweepRow {
    pub lights: usize,
    pub deferred_frame_ms: f64,
    pub forward_frame_ms: f64,
    /// The passes that light the opaque scene: ambient + sun and the light volumes
    /// (deferred), the forward lighting pass (forward).
    pub deferred_lighting_ms: f64,
    pub forward_lighting_ms: f64,
}

impl SweepRow {
    /// How many times faster the deferred frame is.
    pub fn speedup(&self) -> f64 {
        self.forward_frame_ms / self.deferred_frame_ms.max(1e-9)
    }
}

/// Run the sweep over `counts`; returns the rows (also written as CSV and SVG).
pub fn sweep(args: &BenchArgs, counts: &[usize]) -> Result<(Vec<SweepRow>, String)> {
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if !args.scene.scene.is_empty() && args.scene.scene != ["game"] {
        bail!("--sweep rebuilds the game arena; it cannot go with --scene {}", args.scene.scene.join(","));
    }
    std::fs::create_dir_all(&args.sweep_out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", args.sweep_out.display()))?;
    let csv_path = args.sweep_out.join("lights-sweep.csv");
    let svg_path = args.sweep_out.join("lights-sweep.svg");
    files::check_writable(&csv_path)?;
    let gpu = Gpu::new_headless()?;
    let mut renderer: Option<Renderer> = None;
    let mut rows = Vec::new();
    for &lights in counts {
        let mut scene_args = args.scene.clone();
        scene_args.props = Some(args.scene.props.unwrap_or(300));
        scene_args.lights = Some(lights);
        let setup = setup(&scene_args, None)?;
        let (width, height) = scene_args.output_size(&setup.scene);
        let r = match &mut renderer {
            Some(r) => r,
            None => renderer.insert(Renderer::new(&gpu.device, &gpu.queue, width, height)?),
        };
        if !r.can_profile() {
            bail!(
                "this adapter ({}) has no GPU timestamp queries, so passes cannot be timed",
                gpu.adapter_description()
            );
        }
        r.resize(width, height);
        r.try_set_scene(&setup.scene)?;
        r.set_profiling(true);
        let input = FrameInput { camera: &setup.camera, look: &setup.look, view: DebugView::Final };
        let mut time = |path: RenderPath| {
            eprintln!("lookdev: {lights} lights, {} path", path.name());
            r.set_path(path);
            measure_frames(r, &input, args.frames, 1)
        };
        let deferred = time(RenderPath::Deferred);
        let forward = time(RenderPath::Forward);
        rows.push(SweepRow {
            lights,
            deferred_frame_ms: deferred.gpu_frame.median_ms,
            forward_frame_ms: forward.gpu_frame.median_ms,
            deferred_lighting_ms: deferred.median_of(&[DeferredSunPass::LABEL, LightsPass::LABEL]),
            forward_lighting_ms: forward.median_of(&[ForwardPass::LABEL]),
        });
    }
    gpu_errors("sweeping the light count")?;
    let props = args.scene.props.unwrap_or(300);
    let (width, height) = renderer.as_ref().map_or((0, 0), |r| r.size());
    let title = format!(
        "game arena, {props} props, {width}x{height}, median GPU frame over {} frames, {}",
        args.frames,
        gpu.adapter_description()
    );
    files::write_atomic(&csv_path, csv(&rows).as_bytes())?;
    files::write_atomic(&svg_path, svg(&rows, &title).as_bytes())?;
    let mut out = table(&rows, &title);
    let _ = writeln!(out, "wrote {} and {}", csv_path.display(), svg_path.display());
    Ok((rows, out))
}

pub fn csv(rows: &[SweepRow]) -> String {
    let mut out = String::from(
        "lights,deferred_frame_ms,forward_frame_ms,deferred_lighting_ms,forward_lighting_ms,forward_over_deferred\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{},{:.3},{:.3},{:.3},{:.3},{:.3}",
            r.lights,
            r.deferred_frame_ms,
            r.forward_frame_ms,
            r.deferred_lighting_ms,
            r.forward_lighting_ms,
            r.speedup()
        );
    }
    out
}

pub fn table(rows: &[SweepRow], title: &str) -> String {
    let mut out = format!(
        "lookdev bench --sweep: {title}\n{:>8} {:>14} {:>14} {:>16} {:>16} {:>10}\n",
        "lights", "deferred ms", "forward ms", "deferred light", "forward light", "fwd/def"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{:>8} {:>14.1} {:>14.1} {:>16.1} {:>16.1} {:>9.2}x",
            r.lights,
            r.deferred_frame_ms,
            r.forward_frame_ms,
            r.deferred_lighting_ms,
            r.forward_lighting_ms,
            r.speedup()
        );
    }
    if let (Some(first), Some(last)) = (rows.first(), rows.last())
        && rows.len() > 1
    {
        let _ = writeln!(
            out,
            "deferred frame from {} to {} lights: {:.2}x; forward: {:.2}x",
            first.lights,
            last.lights,
            last.deferred_frame_ms / first.deferred_frame_ms.max(1e-9),
            last.forward_frame_ms / first.forward_frame_ms.max(1e-9)
        );
    }
    out
}

/// The sweep as a line chart: GPU frame time against the light count (log scale), one
/// line per path.
pub fn svg(rows: &[SweepRow], title: &str) -> String {
    let (w, h, left, right, top, bottom) = (720.0, 420.0, 70.0, 20.0, 40.0, 50.0);
    let max_ms = rows.iter().map(|r| r.forward_frame_ms.max(r.deferred_frame_ms)).fold(1.0, f64::max) * 1.1;
    let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        let x = (r.lights.max(1) as f64).log2();
        (lo.min(x), hi.max(x))
    });
    let span = (hi - lo).max(1.0);
    let x_of = |lights: usize| left + ((lights.max(1) as f64).log2() - lo) / span * (w - left - right);
    let y_of = |ms: f64| top + (1.0 - ms / max_ms) * (h - top - bottom);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{left}\" y=\"22\" font-size=\"13\">{}</text>\n",
        escape(title)
    );
    // Axes, with a grid line and label per light count and five on the time axis.
    let _ = writeln!(
        out,
        "<line x1=\"{left}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/><line x1=\"{left}\" y1=\"{top}\" x2=\"{left}\" y2=\"{}\" stroke=\"black\"/>",
        h - bottom,
        w - right,
        h - bottom,
        h - bottom
    );
    for r in rows {
        let x = x_of(r.lights);
        let _ = writeln!(
            out,
            "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            h - bottom,
            h - bottom + 16.0,
            r.lights
        );
    }
    for i in 0..=5 {
        let ms = max_ms * i as f64 / 5.0;
        let y = y_of(ms);
        let _ = writeln!(
            out,
            "<line x1=\"{left}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#eee\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{ms:.0}</text>",
            w - right,
            left - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">local lights (log scale)</text><text x=\"16\" y=\"{:.1}\" transform=\"rotate(-90 16 {:.1})\" text-anchor=\"middle\">GPU frame, ms (median)</text>",
        left + (w - left - right) / 2.0,
        h - 12.0,
        top + (h - top - bottom) / 2.0,
        top + (h - top - bottom) / 2.0
    );
    for (name, color, value) in [
        ("deferred", "#1f77b4", (|r: &SweepRow| r.deferred_frame_ms) as fn(&SweepRow) -> f64),
        ("forward", "#d62728", |r: &SweepRow| r.forward_frame_ms),
    ] {
        let points: Vec<String> = rows.iter().map(|r| format!("{:.1},{:.1}", x_of(r.lights), y_of(value(r)))).collect();
        let _ = writeln!(
            out,
            "<polyline fill=\"none\" stroke=\"{color}\" stroke-width=\"2\" points=\"{}\"/>",
            points.join(" ")
        );
        for r in rows {
            let _ = writeln!(
                out,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{color}\"><title>{name}, {} lights: {:.1} ms</title></circle>",
                x_of(r.lights),
                y_of(value(r)),
                r.lights,
                value(r)
            );
        }
        if let Some(last) = rows.last() {
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{color}\" text-anchor=\"end\">{name}</text>",
                x_of(last.lights) - 6.0,
                y_of(value(last)) - 8.0
            );
        }
    }
    out.push_str("</svg>\n");
    out
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
