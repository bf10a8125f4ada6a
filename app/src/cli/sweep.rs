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

use super::{BenchArgs, check_frames, gpu_errors, measure_frames, require_timestamps, setup};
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
    check_frames(args.frames)?;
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
        require_timestamps(&gpu, r)?;
        r.resize(width, height);
        r.try_set_scene(&setup.scene)?;
        setup.files.give(r, &setup.look, None);
        r.set_profiling(true);
        let input = FrameInput { camera: &setup.camera, look: &setup.look, view: DebugView::Final };
        let mut time = |path: RenderPath| {
            eprintln!("lookdev: {lights} lights, {} path", path.name());
            r.set_path(path);
            measure_frames(r, &input, args.frames, 1, false)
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

/// The rows of a `lights-sweep.csv` (as [`csv`] writes it), e.g. to redraw its chart.
pub fn parse_csv(text: &str) -> Result<Vec<SweepRow>> {
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1).filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let number = |i: usize| -> Result<f64> {
            cells
                .get(i)
                .and_then(|c| c.parse::<f64>().ok())
                .ok_or_else(|| anyhow::anyhow!("line {}: column {} is not a number", n + 1, i + 1))
        };
        rows.push(SweepRow {
            lights: number(0)? as usize,
            deferred_frame_ms: number(1)?,
            forward_frame_ms: number(2)?,
            deferred_lighting_ms: number(3)?,
            forward_lighting_ms: number(4)?,
        });
    }
    Ok(rows)
}

/// `lookdev bench --sweep-redraw FILE.csv`: the chart of an earlier sweep's CSV, written
/// beside it as `.svg`, titled `title`.
pub fn redraw(csv_path: &std::path::Path, title: &str) -> Result<String> {
    let text =
        std::fs::read_to_string(csv_path).map_err(|e| anyhow::anyhow!("cannot read {}: {e}", csv_path.display()))?;
    let rows = parse_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", csv_path.display()))?;
    let svg_path = csv_path.with_extension("svg");
    files::write_atomic(&svg_path, svg(&rows, title).as_bytes())?;
    Ok(format!("{}wrote {}\n", table(&rows, title), svg_path.display()))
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

/// The sweep as a line chart: GPU frame time against the light count, both on log scales
/// (forward grows with the lights, deferred barely), one line per path.
pub fn svg(rows: &[SweepRow], title: &str) -> String {
    let chart = Chart::new(rows);
    let Chart { w, h, left, .. } = chart;
    let (first_line, second_line) = title
        .split_once(", median")
        .map_or((title.to_string(), String::new()), |(a, b)| (a.to_string(), format!("median{b}")));
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{left}\" y=\"20\" font-size=\"14\" font-weight=\"bold\">Deferred vs forward lighting: {}</text>\n<text x=\"{left}\" y=\"38\" fill=\"#555\">{}</text>\n",
        escape(&first_line),
        escape(&second_line)
    );
    chart.axes(&mut out, rows);
    chart.frame_time_grid(&mut out);
    chart.axis_titles(&mut out);
    chart.path_lines(&mut out, rows);
    out.push_str("</svg>\n");
    out
}

/// The chart's size and margins (px) and its log-scale axes: x is log2 of the light count,
/// y log10 of the frame time in ms, in whole decades around the data.
#[derive(Clone, Copy)]
struct Chart {
    w: f64,
    h: f64,
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    x_lo: f64,
    x_span: f64,
    y_lo: f64,
    y_hi: f64,
}

impl Chart {
    fn new(rows: &[SweepRow]) -> Chart {
        let (w, h, left, right, top, bottom) = (760.0, 440.0, 80.0, 30.0, 56.0, 50.0);
        let all_ms = rows.iter().flat_map(|r| [r.forward_frame_ms, r.deferred_frame_ms]);
        let (min_ms, max_ms) = all_ms.fold((f64::MAX, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        // Whole decades around the data.
        let (y_lo, y_hi) =
            (min_ms.max(0.01).log10().floor(), max_ms.max(0.1).log10().ceil().max(min_ms.log10().floor() + 1.0));
        let (x_lo, x_hi) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
            let x = (r.lights.max(1) as f64).log2();
            (lo.min(x), hi.max(x))
        });
        let x_span = (x_hi - x_lo).max(1.0);
        Chart { w, h, left, right, top, bottom, x_lo, x_span, y_lo, y_hi }
    }

    /// The x of a light count.
    fn x_of(&self, lights: usize) -> f64 {
        let Chart { w, left, right, x_lo, x_span, .. } = *self;
        left + ((lights.max(1) as f64).log2() - x_lo) / x_span * (w - left - right)
    }

    /// The y of a frame time in ms.
    fn y_of(&self, ms: f64) -> f64 {
        let Chart { h, top, bottom, y_lo, y_hi, .. } = *self;
        top + (1.0 - (ms.max(1e-3).log10() - y_lo) / (y_hi - y_lo)) * (h - top - bottom)
    }

    /// The axes, with a tick line and label at each row's light count.
    fn axes(&self, out: &mut String, rows: &[SweepRow]) {
        let Chart { w, h, left, right, top, bottom, .. } = *self;
        let _ = writeln!(
            out,
            "<line x1=\"{left}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/><line x1=\"{left}\" y1=\"{top}\" x2=\"{left}\" y2=\"{}\" stroke=\"black\"/>",
            h - bottom,
            w - right,
            h - bottom,
            h - bottom
        );
        for r in rows {
            let x = self.x_of(r.lights);
            let _ = writeln!(
                out,
                "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#e4e4e4\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                h - bottom,
                h - bottom + 16.0,
                r.lights
            );
        }
    }

    /// A grid line per 1, 2 and 5 of each decade of frame time; labels on the decades.
    fn frame_time_grid(&self, out: &mut String) {
        let Chart { w, left, right, y_lo, y_hi, .. } = *self;
        let mut decade = y_lo;
        while decade <= y_hi {
            for step in [1.0, 2.0, 5.0] {
                let ms = 10f64.powf(decade) * step;
                if ms.log10() > y_hi + 1e-9 {
                    continue;
                }
                let y = self.y_of(ms);
                let _ = writeln!(
                    out,
                    "<line x1=\"{left}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"{}\"/>",
                    w - right,
                    if step == 1.0 { "#d0d0d0" } else { "#f0f0f0" }
                );
                if step == 1.0 {
                    let label = if ms >= 1000.0 { format!("{} s", ms / 1000.0) } else { format!("{ms} ms") };
                    let _ = writeln!(
                        out,
                        "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>",
                        left - 6.0,
                        y + 4.0
                    );
                }
            }
            decade += 1.0;
        }
    }

    /// The axis titles.
    fn axis_titles(&self, out: &mut String) {
        let Chart { w, h, left, right, top, bottom, .. } = *self;
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">local lights (log scale)</text><text x=\"16\" y=\"{:.1}\" transform=\"rotate(-90 16 {:.1})\" text-anchor=\"middle\">GPU frame, median (log scale)</text>",
            left + (w - left - right) / 2.0,
            h - 12.0,
            top + (h - top - bottom) / 2.0,
            top + (h - top - bottom) / 2.0
        );
    }

    /// One line per path, its points labelled with their times.
    fn path_lines(&self, out: &mut String, rows: &[SweepRow]) {
        for (name, color, value) in [
            ("deferred", "#1f77b4", (|r: &SweepRow| r.deferred_frame_ms) as fn(&SweepRow) -> f64),
            ("forward", "#d62728", |r: &SweepRow| r.forward_frame_ms),
        ] {
            let points: Vec<String> =
                rows.iter().map(|r| format!("{:.1},{:.1}", self.x_of(r.lights), self.y_of(value(r)))).collect();
            let _ = writeln!(
                out,
                "<polyline fill=\"none\" stroke=\"{color}\" stroke-width=\"2\" points=\"{}\"/>",
                points.join(" ")
            );
            for r in rows {
                let (x, y) = (self.x_of(r.lights), self.y_of(value(r)));
                let _ = writeln!(
                    out,
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"{color}\"><title>{name}, {} lights: {:.1} ms</title></circle><text x=\"{x:.1}\" y=\"{:.1}\" fill=\"{color}\" text-anchor=\"middle\" font-size=\"10\">{:.0}</text>",
                    r.lights,
                    value(r),
                    if name == "forward" { y - 8.0 } else { y + 16.0 },
                    value(r)
                );
            }
            if let Some(first) = rows.first() {
                let _ = writeln!(
                    out,
                    "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{color}\" font-weight=\"bold\">{name}</text>",
                    self.x_of(first.lights) + 8.0,
                    self.y_of(value(first)) + if name == "forward" { -22.0 } else { 32.0 }
                );
            }
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_csv_reads_back_and_the_chart_has_both_lines() {
        let rows = vec![
            SweepRow {
                lights: 16,
                deferred_frame_ms: 500.0,
                forward_frame_ms: 2000.0,
                deferred_lighting_ms: 90.0,
                forward_lighting_ms: 1600.0,
            },
            SweepRow {
                lights: 256,
                deferred_frame_ms: 700.0,
                forward_frame_ms: 22000.0,
                deferred_lighting_ms: 170.0,
                forward_lighting_ms: 21000.0,
            },
        ];
        let back = parse_csv(&csv(&rows)).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].lights, 256);
        assert!((back[1].speedup() - 22000.0 / 700.0).abs() < 1e-3);
        let chart = svg(&rows, "game arena, 300 props, median GPU frame over 2 frames");
        assert_eq!(chart.matches("<polyline").count(), 2);
        assert!(chart.contains("10 s"), "decade labels on the log time axis");
        assert!(parse_csv("lights,a\n16,x\n").unwrap_err().to_string().contains("line 2"));
    }
}
