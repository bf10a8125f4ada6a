//! The frame loop of `render --frames` ([`render_and_write`]): the main thread renders
//! frame N and reads it back, then hands its pixels to a writer thread ([`FrameWriter`]) and
//! goes on to frame N+1, so that encoding frame N (PNG, or EXR at 1920x1080, which takes as
//! long as a good part of a frame) overlaps the GPU's work on the next one instead of adding
//! to it.
//!
//! The writer keeps the record's rules (`frames.rs`): frames are written in the order they
//! were rendered, each one's file atomically, then its number appended to
//! `LOOKDEV_RENDER_LOG` (when set), then its line appended to `frames.jsonl`. A record line
//! therefore still exists only for a frame whose file is complete, and a kill loses at most
//! the frames in flight, which `--resume` renders again. At most one frame waits while
//! another is written, so memory holds three frames at most.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;
use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use lookdev_renderer::{Camera, DebugView, FrameInput, LookSettings, PassTime, Renderer};

use super::encode::{self, Pixels};
use super::frames::{self, CameraRecord, FrameRecord, RenderSettings, Shown};

/// What frame N shows, as the caller of [`render_and_write`] works it out.
pub struct FrameShown {
    pub time_s: f32,
    pub camera: Camera,
    pub look: LookSettings,
    /// Every keyed parameter's value, by path.
    pub keyed: Vec<(String, f32)>,
    /// In a sequence: the cut's shot file and the shot time it shows.
    pub cut: Option<(String, f32)>,
}

/// The frames [`render_and_write`] wrote, in order.
pub struct Written {
    pub records: Vec<FrameRecord>,
    /// Each rendered frame's number and pass timings (empty when not profiling).
    pub timings: Vec<(u32, Vec<PassTime>)>,
    /// When each frame's record line was appended (its file complete).
    pub recorded_at: Vec<Instant>,
}

/// Render the frames `todo` in order into `dir` as `settings` says (frame N showing what
/// `shown_at(N)` gives), each one written and recorded by a [`FrameWriter`] while the next
/// renders. Stops before a frame when the folder asks ([`frames::stop_requested`]); what
/// was rendered is written before it returns, also when rendering fails.
pub fn render_and_write(
    renderer: &mut Renderer,
    (dir, settings, view): (&Path, &RenderSettings, DebugView),
    todo: &[u32],
    bar: &indicatif::ProgressBar,
    files: &crate::look_files::LookFiles,
    mut shown_at: impl FnMut(u32) -> FrameShown,
) -> Result<Written> {
    let mut writer = FrameWriter::start(dir, settings, bar);
    let mut timings = Vec::new();
    for &n in todo {
        if frames::stop_requested(dir) {
            eprintln!("lookdev: stopped before frame {n}, as asked: render again with --resume to go on");
            break;
        }
        let FrameShown { time_s, camera, look, keyed, cut } = shown_at(n);
        // A sequence's cuts may name other HDRIs and LUTs: each frame gets its look's.
        files.give(renderer, &look, None);
        let input = FrameInput { camera: &camera, look: &look, view };
        let pixels = encode::read_frame(renderer, &input, settings.exr())?;
        let q = crate::timeline::shot::orientation_of(&camera);
        let camera = CameraRecord {
            position: camera.eye.into(),
            orientation: [q.x, q.y, q.z, q.w],
            fov_y_deg: camera.fov_y_rad.to_degrees(),
        };
        let shown = Shown { frame: n, time_s, camera, keyed, cut };
        writer.send(FrameJob { file: settings.format.file_name(n), pixels, shown })?;
        timings.push((n, renderer.last_timings().to_vec()));
    }
    let (records, recorded_at) = writer.finish()?.into_iter().unzip();
    Ok(Written { records, timings, recorded_at })
}

/// One frame for the writer: its file name in the folder, its pixels, what it shows.
pub struct FrameJob {
    pub file: String,
    pub pixels: Pixels,
    pub shown: Shown,
}

/// What the writer thread returns: each frame's record and when it was appended.
type WriterResult = Result<Vec<(FrameRecord, Instant)>>;

/// The writer thread: encodes, writes and records the frames sent to it, in order.
pub struct FrameWriter {
    jobs: Option<SyncSender<FrameJob>>,
    thread: Option<JoinHandle<WriterResult>>,
}

impl FrameWriter {
    /// Start writing into `dir` with `settings`, stepping `bar` as each frame is recorded.
    pub fn start(dir: &Path, settings: &RenderSettings, bar: &indicatif::ProgressBar) -> FrameWriter {
        // One frame waits while one is written: the renderer never runs ahead further.
        let (jobs, received) = sync_channel::<FrameJob>(1);
        let (dir, settings, bar) = (dir.to_path_buf(), settings.clone(), bar.clone());
        let thread = std::thread::Builder::new()
            .name("frame writer".into())
            .spawn(move || write_all(received, &dir, &settings, &bar))
            .expect("the frame writer thread starts");
        FrameWriter { jobs: Some(jobs), thread: Some(thread) }
    }

    /// Hand a frame to the writer (waiting while one is queued already). Fails with the
    /// writer's error when it has stopped on one.
    pub fn send(&mut self, job: FrameJob) -> Result<()> {
        let sent = self.jobs.as_ref().map(|jobs| jobs.send(job).is_ok());
        if sent == Some(true) {
            return Ok(());
        }
        match self.join() {
            Err(e) => Err(e),
            Ok(_) => Err(anyhow!("the frame writer stopped before the last frame")),
        }
    }

    /// Wait for every frame sent to be written and recorded; their records, in order.
    pub fn finish(mut self) -> WriterResult {
        self.join()
    }

    fn join(&mut self) -> WriterResult {
        self.jobs = None;
        let thread = self.thread.take().ok_or_else(|| anyhow!("the frame writer was already joined"))?;
        thread.join().map_err(|_| anyhow!("the frame writer thread panicked"))?
    }
}

impl Drop for FrameWriter {
    /// A render that fails still writes the frames it rendered.
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.join();
        }
    }
}

/// The writer thread's loop: every frame received, written and recorded in order.
fn write_all(
    jobs: Receiver<FrameJob>,
    dir: &Path,
    settings: &RenderSettings,
    bar: &indicatif::ProgressBar,
) -> WriterResult {
    let mut written = Vec::new();
    for job in jobs {
        written.push((write_and_record(dir, settings, job)?, Instant::now()));
        bar.inc(1);
    }
    Ok(written)
}

/// Encode one frame, write it atomically, log it, then append its record line.
fn write_and_record(dir: &Path, settings: &RenderSettings, job: FrameJob) -> Result<FrameRecord> {
    let bytes = job.pixels.encode()?;
    write_encoded(&dir.join(&job.file), &bytes)?;
    log_frame_written(job.shown.frame);
    let record = FrameRecord::of_bytes(job.file, &bytes, job.shown, settings);
    frames::append_record(dir, &record)?;
    Ok(record)
}

/// Write an encoded frame to `out` atomically.
pub fn write_encoded(out: &Path, bytes: &[u8]) -> Result<()> {
    super::write_atomic(out, |tmp| {
        std::fs::write(tmp, bytes).with_context(|| format!("cannot write {}", out.display()))
    })
}

/// `LOOKDEV_RENDER_LOG=FILE`: append each sequence frame's number to FILE once its file is
/// written, before it is recorded (one write a line), so a test can count how often a frame
/// was rendered across killed and resumed runs: a kill between the two renders it again.
fn log_frame_written(n: u32) {
    let Some(path) = std::env::var_os("LOOKDEV_RENDER_LOG") else {
        return;
    };
    let line = format!("{n}\n");
    let written = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut f| std::io::Write::write_all(&mut f, line.as_bytes()));
    if let Err(e) = written {
        eprintln!("lookdev: warning: cannot append to LOOKDEV_RENDER_LOG {}: {e}", PathBuf::from(&path).display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::frames::FrameFormat;

    fn job(n: u32) -> FrameJob {
        let camera = CameraRecord { position: [0.0; 3], orientation: [0.0, 0.0, 0.0, 1.0], fov_y_deg: 40.0 };
        FrameJob {
            file: FrameFormat::Png.file_name(n),
            pixels: Pixels::Rgba8 { width: 4, height: 2, rgba: vec![n as u8; 32] },
            shown: Shown { frame: n, time_s: n as f32 / 24.0, camera, keyed: Vec::new(), cut: None },
        }
    }

    fn settings() -> RenderSettings {
        RenderSettings { width: 4, height: 2, view: "final".into(), format: FrameFormat::Png, exr_depth: None }
    }

    #[test]
    fn frames_are_written_then_recorded_in_the_order_sent() {
        let dir = crate::temp_dir("frame-writer");
        let mut writer = FrameWriter::start(&dir, &settings(), &indicatif::ProgressBar::hidden());
        for n in [3, 1, 2] {
            writer.send(job(n)).unwrap();
        }
        let written = writer.finish().unwrap();
        assert_eq!(written.iter().map(|(r, _)| r.frame).collect::<Vec<_>>(), [3, 1, 2]);
        let lines: Vec<FrameRecord> = std::fs::read_to_string(dir.join(frames::RECORD))
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines, written.iter().map(|(r, _)| r.clone()).collect::<Vec<_>>(), "one line a frame, in order");
        for (record, _) in &written {
            let (bytes, sha256) = frames::file_digest(&dir.join(&record.file)).unwrap();
            assert_eq!((bytes, sha256), (record.bytes, record.sha256.clone()), "the record is the file's");
        }
        assert!(written.windows(2).all(|w| w[0].1 <= w[1].1));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_writer_that_fails_says_why_and_records_nothing_after() {
        let dir = crate::temp_dir("frame-writer-fails");
        let missing = dir.join("missing");
        let mut writer = FrameWriter::start(&missing, &settings(), &indicatif::ProgressBar::hidden());
        // The first send is taken; the failure shows at a later send or at the end.
        let sent: Result<()> = (0..3).try_for_each(|n| writer.send(job(n)));
        let err = sent.and_then(|()| writer.finish().map(|_| ())).unwrap_err().to_string();
        assert!(err.contains("missing") && err.contains("does not exist"), "{err}");
        assert!(!missing.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
