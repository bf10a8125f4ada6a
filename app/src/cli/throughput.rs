//! `lookdev bench --throughput SHOT`: what a frame of `render --shot SHOT --frames` costs
//! against bench's untimed frame, in one run (issue 29's goal: at most 1.1x).
//!
//! For each size (1280x720 and 1920x1080, or `--size`), on one renderer, in rounds taken in
//! turn so that the machine's drift falls on all of them alike:
//! 1. bench's untimed frame ([`measure_frames`]: a whole frame with the shadow maps
//!    redrawn, no timestamps, submission to the GPU finishing) of the shot's first frame;
//! 2. frames 0 to `--frames` of the shot written as PNG, then as EXR (its default depth), by
//!    the very loop `render --frames` runs ([`render_and_write`]: timestamps on, the shadow
//!    maps kept while the sun stands still, each frame encoded and written on the writer
//!    thread while the next renders, atomically, hashed and recorded), into a scratch
//!    folder. A frame's cost is the time from one frame's record to the next's (the steady
//!    state: start-up and frame 0, which draws the shadow maps, left out).
//!
//! Each ms figure is the median over the rounds of each round's median, and each ratio the
//! median of the rounds' ratios (a round's frame against the same round's untimed frame),
//! so that a burst of other work on the machine spoils a round or two, not the result.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use lookdev_renderer::{DebugView, FrameInput, Gpu, Renderer};

use super::bench::{check_frames, measure_frames, percentile};
use super::frame_writer::{FrameShown, render_and_write};
use super::frames::{self, FrameFormat, RenderSettings};
use super::{BenchArgs, Setup, progress_bar, renderer_on, setup};

/// Rounds of each measurement, taken in turn.
const ROUNDS: usize = 8;

/// The sizes measured unless `--size` names one.
const SIZES: [(u32, u32); 2] = [(1280, 720), (1920, 1080)];

/// One round's ms per frame: the untimed frame, a PNG frame, an EXR frame.
type Round = [f64; 3];

/// One size's rounds.
struct Row {
    size: (u32, u32),
    rounds: Vec<Round>,
}

impl Row {
    /// The median over the rounds of measurement `i` (0 untimed, 1 PNG, 2 EXR).
    fn ms(&self, i: usize) -> f64 {
        median(self.rounds.iter().map(|r| r[i]).collect())
    }

    /// Measurement `i` against the round's untimed frame, each round's.
    fn ratios(&self, i: usize) -> Vec<f64> {
        self.rounds.iter().map(|r| r[i] / r[0]).collect()
    }

    /// The median of [`Row::ratios`] and their range: `0.98 (0.91-1.04)`.
    fn ratio_text(&self, i: usize) -> String {
        let ratios = self.ratios(i);
        let (low, high) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
        format!("{:.2} ({low:.2}-{high:.2})", median(ratios))
    }
}

/// Runs `lookdev bench --throughput SHOT` and returns its table.
pub fn bench_throughput(args: &BenchArgs, shot_path: &Path) -> Result<String> {
    check_frames(args.frames)?;
    if args.frames < 2 {
        bail!("--throughput needs --frames 2 or more: a frame's cost is the time between frames");
    }
    let setup = setup(&args.scene, Some(shot_path))?;
    let gpu = Gpu::new_headless()?;
    let scratch = std::env::temp_dir().join(format!("lookdev-throughput-{}", std::process::id()));
    let sizes = args.scene.size.map_or(SIZES.to_vec(), |size| vec![size]);
    let rows: Result<Vec<Row>> = sizes.iter().map(|&size| measure_size(&gpu, &setup, args, size, &scratch)).collect();
    let _ = std::fs::remove_dir_all(&scratch);
    let rows = rows?;
    super::gpu_errors("measuring the throughput")?;
    Ok(table(shot_path, args.frames, &gpu.adapter_description(), &rows))
}

/// The report: per size the medians in ms and the median ratio, with the rounds' range.
fn table(shot_path: &Path, frames: u32, adapter: &str, rows: &[Row]) -> String {
    let exr_depth = frames::ExrDepth::default_for(DebugView::Final).name();
    let mut out = format!(
        "lookdev bench --throughput {}: {frames} frames a measurement, medians of {ROUNDS} rounds taken in turn, {adapter}\n{:<10} {:>11} {:>9} {:>22} {:>12} {:>22}\n",
        shot_path.display(),
        "size",
        "untimed ms",
        "PNG ms",
        "x untimed (rounds)",
        format!("EXR {exr_depth} ms"),
        "x untimed (rounds)"
    );
    for row in rows {
        out.push_str(&format!(
            "{:<10} {:>11.1} {:>9.1} {:>22} {:>12.1} {:>22}\n",
            format!("{}x{}", row.size.0, row.size.1),
            row.ms(0),
            row.ms(1),
            row.ratio_text(1),
            row.ms(2),
            row.ratio_text(2)
        ));
    }
    out.push_str(
        "untimed: bench's whole frame without timestamps (shadow maps redrawn) of the shot's first frame; \
         PNG, EXR: a frame of `render --shot --frames` in the steady state (rendered, read back, encoded on the \
         writer thread, written atomically and recorded); x untimed: the median of the rounds' ratios (their range)\n",
    );
    out
}

/// [`ROUNDS`] rounds of the untimed frame, the PNG frames and the EXR frames at `size`.
fn measure_size(gpu: &Gpu, setup: &Setup, args: &BenchArgs, size: (u32, u32), scratch: &Path) -> Result<Row> {
    let mut renderer = renderer_on(gpu, &setup.scene, size, &args.scene)?;
    setup.files.give(&mut renderer, &setup.look, None);
    super::bench::require_timestamps(gpu, &renderer)?;
    let shot = setup.shot.as_ref().expect("bench --throughput sets up a shot");
    let first = shot.sample(0.0, &setup.look, &setup.camera);
    let input = FrameInput { camera: &first.camera, look: &first.look, view: DebugView::Final };
    let mut rounds = Vec::new();
    for round in 0..ROUNDS {
        eprintln!("lookdev: {}x{}, round {} of {ROUNDS}", size.0, size.1, round + 1);
        renderer.set_profiling(true);
        let measured = measure_frames(&mut renderer, &input, args.frames, u32::from(round == 0), true);
        let mut ms = [measured.untimed_frame.map_or(f64::NAN, |u| u.median_ms), 0.0, 0.0];
        for (i, format) in [(1, FrameFormat::Png), (2, FrameFormat::Exr)] {
            let dir = scratch.join(format!("{}x{}-{}-{round}", size.0, size.1, format.extension()));
            ms[i] = frames_ms(&mut renderer, setup, (format, &dir), args.frames)?;
        }
        rounds.push(ms);
    }
    Ok(Row { size, rounds })
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    percentile(&samples, 0.5)
}

/// Frames 0 to `frames` of the setup's shot rendered and written as `format` into `dir` by
/// `render --frames`'s loop: the median ms from one frame's record to the next's.
fn frames_ms(
    renderer: &mut Renderer,
    setup: &Setup,
    (format, dir): (FrameFormat, &PathBuf),
    frames: u32,
) -> Result<f64> {
    std::fs::create_dir_all(dir)?;
    let shot = setup.shot.as_ref().expect("bench --throughput sets up a shot");
    let (width, height) = renderer.size();
    let view = DebugView::Final;
    let exr_depth = RenderSettings::exr_depth_of(format, view.name(), None);
    let settings = RenderSettings { width, height, view: view.name().to_string(), format, exr_depth };
    // As `render --frames` sets the renderer up.
    renderer.set_profiling(renderer.can_profile());
    renderer.set_reuse(true);
    let todo: Vec<u32> = (0..=frames).collect();
    let bar = progress_bar(todo.len() as u64, &format!("{} frames", format.extension()));
    let written = render_and_write(renderer, (dir, &settings, view), &todo, &bar, &setup.files, |n| {
        let time_s = n as f32 / shot.frame_rate;
        let sample = shot.sample(time_s, &setup.look, &setup.camera);
        FrameShown { time_s, camera: sample.camera, look: sample.look, keyed: sample.keyed, cut: None }
    })?;
    bar.finish_and_clear();
    let intervals: Vec<f64> =
        written.recorded_at.windows(2).map(|pair| (pair[1] - pair[0]).as_secs_f64() * 1e3).collect();
    if intervals.is_empty() {
        bail!("the throughput run wrote fewer than two frames");
    }
    Ok(median(intervals))
}
