//! `lookdev bench --lights-pair 16,512`: what more lights cost, measured in one run. The
//! game arena (`--props`, default 300) is built at both light counts, each with its own
//! renderer on one GPU, and their frames are drawn in turn (one of each, shadow maps
//! redrawn every frame), so the machine's drift between runs (up to 1.5x within an hour
//! on a shared two-core VM) falls on both alike. Reports each pass's median at both counts,
//! the ratio of the median frames and the median of the per-pair ratios: the figure the
//! "16 -> 512 lights at most 1.3x" goal is read from.

use std::fmt::Write as _;

use anyhow::{Result, bail};
use lookdev_renderer::{DebugView, FrameInput, Gpu, RenderPath};

use super::bench::{PassSamples, json_string, percentile};
use super::{
    BenchArgs, PassStats, check_frames, gpu_errors, progress_bar, renderer_on, require_timestamps, setup, write_atomic,
};
use crate::document::files;

/// One light count's medians.
#[derive(Clone, Debug)]
pub struct PairSide {
    pub lights: usize,
    pub passes: Vec<PassStats>,
    pub gpu_frame: PassStats,
}

/// The two light counts' frames, drawn in turn.
#[derive(Clone, Debug)]
pub struct LightsPair {
    pub props: usize,
    /// The lighting path (`--path`): "deferred" or "forward".
    pub path: &'static str,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub adapter: String,
    pub sides: [PairSide; 2],
    /// The second count's median GPU frame over the first's.
    pub ratio_of_medians: f64,
    /// The median over the frame pairs of (second's GPU frame / first's), each pair drawn
    /// one after the other.
    pub median_pair_ratio: f64,
    /// The pairs' ratios at the 10th and 90th percentiles.
    pub pair_ratio_p10: f64,
    pub pair_ratio_p90: f64,
}

/// Frames (after 3 warm-up pairs) drawn in turn at `counts[0]` and `counts[1]` lights.
pub fn lights_pair(args: &BenchArgs, counts: [usize; 2]) -> Result<LightsPair> {
    check_frames(args.frames)?;
    if !args.scene.scene.is_empty() && args.scene.scene != ["game"] {
        bail!("--lights-pair builds the game arena; it cannot go with --scene {}", args.scene.scene.join(","));
    }
    if let Some(path) = &args.json {
        files::check_writable(path)?;
    }
    let props = args.scene.props.unwrap_or(300);
    let gpu = Gpu::new_headless()?;
    let mut sides = Vec::new();
    for lights in counts {
        let mut scene_args = args.scene.clone();
        scene_args.props = Some(props);
        scene_args.lights = Some(lights);
        let setup = setup(&scene_args, None)?;
        let mut renderer = renderer_on(&gpu, &setup.scene, scene_args.output_size(&setup.scene), &args.scene)?;
        setup.files.give(&mut renderer, &setup.look, None);
        require_timestamps(&gpu, &renderer)?;
        renderer.set_profiling(true);
        sides.push((lights, setup, renderer));
    }
    const WARM_UP: u32 = 3;
    let mut samples = [PassSamples::default(), PassSamples::default()];
    let bar = progress_bar(u64::from(args.frames + WARM_UP), &format!("frame pairs ({WARM_UP} warm-up)"));
    for frame in 0..args.frames + WARM_UP {
        bar.inc(1);
        for (side, (_, setup, renderer)) in sides.iter_mut().enumerate() {
            let input = FrameInput { camera: &setup.camera, look: &setup.look, view: DebugView::Final };
            renderer.invalidate_shadows();
            renderer.render(&input);
            if frame < WARM_UP {
                continue;
            }
            samples[side].record(renderer);
        }
    }
    bar.finish_and_clear();
    gpu_errors("benchmarking the light counts")?;
    let [first_totals, second_totals] = [0, 1].map(|side| samples[side].gpu_totals());
    let mut pair_ratios: Vec<f64> = second_totals.iter().zip(first_totals).map(|(b, a)| b / a.max(1e-9)).collect();
    pair_ratios.sort_by(f64::total_cmp);
    let (width, height) = sides[0].2.size();
    let [first, second] = [0, 1].map(|side| PairSide {
        lights: sides[side].0,
        passes: samples[side].passes(),
        gpu_frame: samples[side].gpu_frame(),
    });
    let quantile = |p: f64| percentile(&pair_ratios, p);
    let pair = LightsPair {
        props,
        path: RenderPath::from(args.scene.path).name(),
        width,
        height,
        frames: args.frames,
        adapter: gpu.adapter_description(),
        ratio_of_medians: second.gpu_frame.median_ms / first.gpu_frame.median_ms.max(1e-9),
        median_pair_ratio: quantile(0.5),
        pair_ratio_p10: quantile(0.1),
        pair_ratio_p90: quantile(0.9),
        sides: [first, second],
    };
    if let Some(path) = &args.json {
        let text = json(&pair);
        write_atomic(path, |tmp| {
            std::fs::write(tmp, text).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
        })?;
    }
    Ok(pair)
}

/// The table: each pass's median at both counts, then the frame and the ratios.
pub fn format_pair(pair: &LightsPair) -> String {
    let [a, b] = &pair.sides;
    let mut out = format!(
        "lookdev bench --lights-pair: game arena ({} props) at {} and {} lights, {}x{}, {} frames of each in turn, {} path, {}\n",
        pair.props, a.lights, b.lights, pair.width, pair.height, pair.frames, pair.path, pair.adapter
    );
    let _ = writeln!(
        out,
        "{:<28} {:>12} {:>12}",
        "pass (median ms)",
        format!("{} lights", a.lights),
        format!("{} lights", b.lights)
    );
    let mut names: Vec<&str> = a.passes.iter().map(|p| p.pass.as_str()).collect();
    for p in &b.passes {
        if !names.contains(&p.pass.as_str()) {
            names.push(&p.pass);
        }
    }
    let median = |side: &PairSide, name: &str| side.passes.iter().find(|p| p.pass == name).map_or(0.0, |p| p.median_ms);
    for name in names {
        let _ = writeln!(out, "{name:<28} {:>12.3} {:>12.3}", median(a, name), median(b, name));
    }
    let _ = writeln!(
        out,
        "{:<28} {:>12.3} {:>12.3}",
        "frame (GPU, sum of passes)", a.gpu_frame.median_ms, b.gpu_frame.median_ms
    );
    let _ = writeln!(out, "ratio of the median frames   {:.3}", pair.ratio_of_medians);
    let _ = writeln!(
        out,
        "median per-pair ratio        {:.3} (10th-90th percentile {:.3}-{:.3})",
        pair.median_pair_ratio, pair.pair_ratio_p10, pair.pair_ratio_p90
    );
    out
}

fn json(pair: &LightsPair) -> String {
    let side = |s: &PairSide| {
        let passes: Vec<String> = s
            .passes
            .iter()
            .map(|p| format!("{{\"pass\": {}, \"median_ms\": {:.6}}}", json_string(&p.pass), p.median_ms))
            .collect();
        format!(
            "{{\"lights\": {}, \"gpu_frame_ms\": {:.6}, \"passes\": [{}]}}",
            s.lights,
            s.gpu_frame.median_ms,
            passes.join(", ")
        )
    };
    format!(
        "{{\n  \"props\": {},\n  \"path\": \"{}\",\n  \"width\": {},\n  \"height\": {},\n  \"frames\": {},\n  \"adapter\": {},\n  \"sides\": [{}, {}],\n  \"ratio_of_medians\": {:.6},\n  \"median_pair_ratio\": {:.6},\n  \"pair_ratio_p10\": {:.6},\n  \"pair_ratio_p90\": {:.6}\n}}\n",
        pair.props,
        pair.path,
        pair.width,
        pair.height,
        pair.frames,
        json_string(&pair.adapter),
        side(&pair.sides[0]),
        side(&pair.sides[1]),
        pair.ratio_of_medians,
        pair.median_pair_ratio,
        pair.pair_ratio_p10,
        pair.pair_ratio_p90
    )
}
