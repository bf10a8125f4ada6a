//! `lookdev bench --env-cost`: what image-based lighting costs, in one run.
//! 1. The prefilter: the environment's maps rebuilt `--frames` times (after 3 warm-up
//!    runs), its compute pass timed with GPU timestamps; and the wall-clock time from a new
//!    image to new pixels (upload, prefilter and a frame) against a plain frame's.
//! 2. The frame lit by the environment against the flat ambient's: whole frames, one of
//!    each in turn, so that the machine's drift falls on both; each pass's median and the
//!    frames' ratio.
//!
//! The environment is the look's (or `--environment`'s); with none, a synthetic 2048x1024
//! HDRI (`environment::studio_panorama`, since none ships with lookdev).
//!
//! `lookdev bench --lut-cost` the same way times the creative LUT: whole frames at the
//! look's `lut_mix` (1 if it is 0) and at mix 0 (the step compiled out, as with no LUT: the
//! table stays uploaded), one of each in turn. The LUT is the look's, else a 33³ identity
//! (its cost does not depend on what the table holds).

use std::fmt::Write as _;
use std::sync::Arc;

use anyhow::Result;
use lookdev_renderer::cube_lut::CubeLut;
use lookdev_renderer::environment::studio_panorama;
use lookdev_renderer::passes::environment::EnvironmentPass;
use lookdev_renderer::settings::EnvironmentSource;
use lookdev_renderer::{FrameInput, Renderer};

use super::bench::{PassSamples, stats};
use super::{BenchArgs, check_frames, gpu_errors, headless_renderer, progress_bar, require_timestamps, setup};

/// What both measurements start from: `args`' view, its setup, and a renderer of its scene
/// that has timestamp queries.
fn timed_setup(
    args: &BenchArgs,
) -> Result<(lookdev_renderer::DebugView, super::Setup, lookdev_renderer::Gpu, Renderer)> {
    check_frames(args.frames)?;
    let view = super::render::view_named(&args.view)?;
    let setup = setup(&args.scene, None)?;
    let (gpu, renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    require_timestamps(&gpu, &renderer)?;
    Ok((view, setup, gpu, renderer))
}

/// `lookdev bench --env-cost`'s table.
pub fn bench_environment(args: &BenchArgs) -> Result<String> {
    let (view, setup, gpu, mut renderer) = timed_setup(args)?;
    let mut lit = setup.look.clone();
    let (image, what) = match (lit.environment.source, setup.files.hdri(&setup.look, None)) {
        (EnvironmentSource::Flat, _) | (EnvironmentSource::Hdri, None) => {
            lit.environment.source = EnvironmentSource::Hdri;
            (Some(Arc::new(studio_panorama(2048, 1024))), "a synthetic 2048x1024 HDRI".to_string())
        }
        (EnvironmentSource::Sky, _) => (None, "the procedural sky".to_string()),
        (EnvironmentSource::Hdri, Some(image)) => {
            let what = format!("the {}x{} HDRI {}", image.width, image.height, lit.environment.file);
            (Some(image), what)
        }
    };
    let mut flat = lit.clone();
    flat.environment.source = EnvironmentSource::Flat;
    renderer.set_environment_image(image.clone());
    let camera = setup.camera;
    let (lit_input, flat_input) =
        (FrameInput { camera: &camera, look: &lit, view }, FrameInput { camera: &camera, look: &flat, view });
    let prefilter = time_prefilter(&mut renderer, &lit_input, args.frames);
    let new_image = time_new_image(&mut renderer, &lit_input, image.as_deref());
    let (flat_samples, lit_samples) = time_in_turn(&mut renderer, [&flat_input, &lit_input], args.frames);
    gpu_errors("benchmarking the environment")?;
    let (width, height) = renderer.size();
    let mut out = format!(
        "environment cost: {what}, {width}x{height}, {} frames each, {}\n",
        args.frames,
        gpu.adapter_description()
    );
    let _ =
        writeln!(out, "prefilter (GPU, median of {}): {:.2} ms (p95 {:.2} ms)", args.frames, prefilter.0, prefilter.1);
    if let Some((with, without)) = new_image {
        let _ = writeln!(
            out,
            "new image to new pixels (wall, median of 3): {with:.1} ms, a plain frame {without:.1} ms: the image costs {:.1} ms",
            with - without
        );
    }
    out.push_str(&format_in_turn(&flat_samples, &lit_samples, ["flat ambient", "environment"]));
    Ok(out)
}

/// `lookdev bench --lut-cost`'s table (see the module doc).
pub fn bench_creative_lut(args: &BenchArgs) -> Result<String> {
    let (view, setup, gpu, mut renderer) = timed_setup(args)?;
    setup.files.give(&mut renderer, &setup.look, None);
    let (lut, what) = match setup.files.lut(&setup.look, None) {
        Some(lut) => (lut.clone(), format!("the {0}³ LUT {1}", lut.size, setup.look.grading.lut_file)),
        None => (Arc::new(CubeLut::identity(33)), "a 33³ identity LUT".to_string()),
    };
    renderer.set_creative_lut(Some(lut));
    let mut graded = setup.look.clone();
    if graded.grading.lut_mix <= 0.0 {
        graded.grading.lut_mix = 1.0;
    }
    let mut plain = graded.clone();
    plain.grading.lut_mix = 0.0;
    let camera = setup.camera;
    let (plain_input, graded_input) =
        (FrameInput { camera: &camera, look: &plain, view }, FrameInput { camera: &camera, look: &graded, view });
    let (plain_samples, graded_samples) = time_in_turn(&mut renderer, [&plain_input, &graded_input], args.frames);
    gpu_errors("benchmarking the creative LUT")?;
    let (width, height) = renderer.size();
    let mut out = format!(
        "creative LUT cost: {what} at mix {}, {width}x{height}, {} frames each, {}\n",
        graded.grading.lut_mix,
        args.frames,
        gpu.adapter_description()
    );
    out.push_str(&format_in_turn(&plain_samples, &graded_samples, ["no LUT", "creative LUT"]));
    Ok(out)
}

/// The prefilter's GPU time over `frames` rebuilds (3 warm-up): (median, p95) ms.
fn time_prefilter(renderer: &mut Renderer, input: &FrameInput, frames: u32) -> (f64, f64) {
    renderer.set_profiling(true);
    let bar = progress_bar(u64::from(frames + 3), "prefilters (3 warm-up)");
    let mut samples = Vec::new();
    for run in 0..frames + 3 {
        bar.inc(1);
        renderer.invalidate_environment();
        renderer.render(input);
        let ms = renderer.last_timings().iter().find(|t| t.label == EnvironmentPass::LABEL).map(|t| t.ms);
        if let (true, Some(ms)) = (run >= 3, ms) {
            samples.push(ms);
        }
    }
    bar.finish_and_clear();
    let s = stats("prefilter", samples);
    (s.median_ms, s.p95_ms)
}

/// Wall-clock ms from a new copy of `image` to its frame's pixels, and of a plain frame
/// (medians of 3, untimed): None for the sky, which has no image.
fn time_new_image(
    renderer: &mut Renderer,
    input: &FrameInput,
    image: Option<&lookdev_renderer::environment::Panorama>,
) -> Option<(f64, f64)> {
    let image = image?;
    renderer.set_profiling(false);
    let wait = |r: &Renderer| {
        let _ = r.device().poll(wgpu::PollType::wait_indefinitely());
    };
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        let start = std::time::Instant::now();
        renderer.set_environment_image(Some(Arc::new(image.clone())));
        renderer.render(input);
        wait(renderer);
        with.push(start.elapsed().as_secs_f64() * 1e3);
        renderer.set_reuse(false);
        let start = std::time::Instant::now();
        renderer.render(input);
        wait(renderer);
        without.push(start.elapsed().as_secs_f64() * 1e3);
        renderer.set_reuse(true);
    }
    Some((stats("", with).median_ms, stats("", without).median_ms))
}

/// Whole frames of each input in turn (3 warm-up rounds), shadow maps redrawn every frame
/// as the bench's main measurement does.
fn time_in_turn(renderer: &mut Renderer, inputs: [&FrameInput; 2], frames: u32) -> (PassSamples, PassSamples) {
    renderer.set_profiling(true);
    renderer.set_reuse(false);
    let bar = progress_bar(u64::from(frames + 3), "rounds of a flat and an environment frame (3 warm-up)");
    let mut samples = [PassSamples::default(), PassSamples::default()];
    for round in 0..frames + 3 {
        bar.inc(1);
        for (input, samples) in inputs.iter().zip(samples.iter_mut()) {
            renderer.invalidate_shadows();
            renderer.render(input);
            if round >= 3 {
                samples.record(renderer);
            }
        }
    }
    bar.finish_and_clear();
    renderer.set_reuse(true);
    let [flat, lit] = samples;
    (flat, lit)
}

/// Each pass's median with the flat ambient and with the environment, and the frames'.
/// The two in-turn measurements side by side, `names` heading their columns: each pass's
/// median, the frames', and their ratio (goal: the second at most 1.1x the first).
fn format_in_turn(flat: &PassSamples, lit: &PassSamples, names: [&str; 2]) -> String {
    let (flat_passes, lit_passes) = (flat.passes(), lit.passes());
    let mut out = format!("{:<28} {:>12} {:>14}\n", "pass (median ms)", names[0], names[1]);
    for pass in &lit_passes {
        let before = flat_passes.iter().find(|p| p.pass == pass.pass).map_or(0.0, |p| p.median_ms);
        let _ = writeln!(out, "{:<28} {before:>12.3} {:>14.3}", pass.pass, pass.median_ms);
    }
    let (a, b) = (flat.gpu_frame().median_ms, lit.gpu_frame().median_ms);
    let _ = writeln!(out, "{:<28} {a:>12.3} {b:>14.3}", "frame (GPU, sum of passes)");
    // Each round's two frames back to back: the machine's drift falls on both.
    let ratios: Vec<f64> = lit.gpu_totals().iter().zip(flat.gpu_totals()).map(|(l, f)| l / f.max(1e-9)).collect();
    let per_round = stats("", ratios).median_ms;
    let _ = writeln!(
        out,
        "{} / {}: {:.3}x the medians, {per_round:.3}x the median of the rounds' ratios (goal at most 1.1x)",
        names[1],
        names[0],
        b / a.max(1e-9)
    );
    out
}
