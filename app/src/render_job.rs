//! A render started from the editor (File > Render…): `lookdev render --frames` of the
//! open shot or sequence, run on a thread of its own with a GPU device of its own, so the
//! editor stays usable while it runs.
//!
//! 1. The request becomes the very command line a user would type ([`RenderRequest::
//!    command_line`]) and is parsed by the command line's own parser, so the editor's render
//!    and `lookdev render` are one code path with one set of checks and messages.
//! 2. Progress is read from what is on disk: the render's `frames.jsonl` gains a line per
//!    finished frame (flushed), so [`RenderJob::frames_done`] counts the frames of the range
//!    recorded there (at most four reads a second), and the time left follows from the rate
//!    since the start.
//! 3. Cancel asks the render to stop after the frame in flight: it writes the folder's stop
//!    file ([`crate::cli::frames::STOP_FILE`]), which the render checks before each frame.
//!    What is on disk then is a valid record, so Render… with Resume continues it.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use clap::Parser;

use crate::cli::frames::{self, FrameFormat};
use crate::cli::{Cli, Command, TierArg};

/// What a render renders.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    Shot(PathBuf),
    Sequence(PathBuf),
}

/// A render of frames `first..=last` of `source`.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderRequest {
    pub source: Source,
    pub first: u32,
    pub last: u32,
    pub width: u32,
    pub height: u32,
    /// None: the look's own settings.
    pub tier: Option<TierArg>,
    pub format: FrameFormat,
    /// The folder the frames go to.
    pub out: PathBuf,
    /// Keep the frames already there and recorded.
    pub resume: bool,
}

impl RenderRequest {
    /// The `lookdev render` command line that renders it.
    pub fn command_line(&self) -> Vec<String> {
        let (kind, path) = match &self.source {
            Source::Shot(p) => ("--shot", p),
            Source::Sequence(p) => ("--sequence", p),
        };
        let mut args: Vec<String> = vec!["lookdev".into(), "render".into(), kind.into(), path.display().to_string()];
        args.extend(["--frames".into(), format!("{}..{}", self.first, self.last)]);
        args.extend(["--size".into(), format!("{}x{}", self.width, self.height)]);
        if let Some(tier) = self.tier {
            let name = clap::ValueEnum::to_possible_value(&tier).map(|v| v.get_name().to_string()).unwrap_or_default();
            args.extend(["--tier".into(), name]);
        }
        args.extend(["--format".into(), self.format.extension().into()]);
        args.extend(["--out".into(), self.out.display().to_string()]);
        if self.resume {
            args.push("--resume".into());
        }
        args
    }

    pub fn frame_count(&self) -> u32 {
        self.last - self.first + 1
    }
}

/// How a render ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Finished {
    /// Every frame of the range is on disk.
    Done { frames: u32, seconds: f64 },
    /// Cancelled: `done` of `total` frames are on disk and recorded.
    Stopped { done: u32, total: u32 },
    /// The render failed: one sentence.
    Failed(String),
}

/// A render running in the background.
pub struct RenderJob {
    pub request: RenderRequest,
    started: Instant,
    thread: Option<JoinHandle<Result<(), String>>>,
    /// Frames done at the last count, and when it was counted.
    counted: (u32, Option<Instant>),
    /// Frames already done when the render started (a resume keeps them).
    done_at_start: Option<u32>,
    pub cancelling: bool,
}

impl RenderJob {
    /// Start rendering `request` on a thread. Err (one sentence) when the command line's
    /// parser refuses it.
    pub fn start(request: RenderRequest) -> Result<RenderJob, String> {
        let cli = Cli::try_parse_from(request.command_line()).map_err(|e| e.to_string().trim().to_string())?;
        let Some(Command::Render(args)) = cli.command else { unreachable!("the command line says render") };
        // A stop asked of an earlier render of this folder is not this one's.
        let _ = std::fs::remove_file(request.out.join(frames::STOP_FILE));
        let thread = std::thread::Builder::new()
            .name("lookdev render".into())
            .spawn(move || crate::cli::render(&args).map_err(|e| format!("{e:#}")))
            .map_err(|e| format!("cannot start the render: {e}"))?;
        Ok(RenderJob {
            request,
            started: Instant::now(),
            thread: Some(thread),
            counted: (0, None),
            done_at_start: None,
            cancelling: false,
        })
    }

    /// Frames of the range recorded in the folder (read at most every 0.25 s).
    pub fn frames_done(&mut self) -> u32 {
        let fresh = self.counted.1.is_some_and(|at| at.elapsed() < Duration::from_millis(250));
        if !fresh {
            let range = self.request.first..=self.request.last;
            let done = frames::read_records(&self.request.out).keys().filter(|n| range.contains(n)).count() as u32;
            self.counted = (done, Some(Instant::now()));
            self.done_at_start.get_or_insert(done);
        }
        self.counted.0
    }

    /// The time left, from the rate of the frames rendered since the start.
    pub fn seconds_left(&mut self) -> Option<f64> {
        let done = self.frames_done();
        let rendered = done.saturating_sub(self.done_at_start.unwrap_or(0));
        if rendered == 0 {
            return None;
        }
        let per_frame = self.started.elapsed().as_secs_f64() / f64::from(rendered);
        Some(per_frame * f64::from(self.request.frame_count().saturating_sub(done)))
    }

    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Stop after the frame in flight.
    pub fn cancel(&mut self) {
        if let Err(e) = std::fs::write(self.request.out.join(frames::STOP_FILE), b"stop\n") {
            eprintln!("lookdev: warning: cannot ask the render to stop: {e}");
        }
        self.cancelling = true;
    }

    /// How the render ended, once it has (None while it runs).
    pub fn poll(&mut self) -> Option<Finished> {
        if !self.thread.as_ref()?.is_finished() {
            return None;
        }
        let result = self.thread.take()?.join().unwrap_or_else(|_| Err("the render stopped unexpectedly".into()));
        self.counted.1 = None;
        let (done, total) = (self.frames_done(), self.request.frame_count());
        Some(match result {
            Err(message) => Finished::Failed(message),
            Ok(()) if done < total => Finished::Stopped { done, total },
            Ok(()) => Finished::Done { frames: total, seconds: self.elapsed_s() },
        })
    }

    /// Wait for the render to end (tests and quitting).
    pub fn wait(&mut self) -> Finished {
        loop {
            if let Some(finished) = self.poll() {
                return finished;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// Where the frames of `source` go by default: `renders/NAME/` beside it.
pub fn default_folder(source: &Path) -> PathBuf {
    let name = source.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = name.split('.').next().unwrap_or("render").to_string();
    source.parent().unwrap_or(Path::new(".")).join("renders").join(stem)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_is_the_command_line_a_user_would_type() {
        let request = RenderRequest {
            source: Source::Sequence("/a/s.sequence.ron".into()),
            first: 0,
            last: 47,
            width: 1280,
            height: 720,
            tier: Some(TierArg::Ultra),
            format: FrameFormat::Exr,
            out: "/a/renders/s".into(),
            resume: true,
        };
        assert_eq!(
            request.command_line().join(" "),
            "lookdev render --sequence /a/s.sequence.ron --frames 0..47 --size 1280x720 --tier ultra --format exr --out /a/renders/s --resume"
        );
        assert!(Cli::try_parse_from(request.command_line()).is_ok());
        assert_eq!(default_folder(Path::new("/a/s.sequence.ron")), Path::new("/a/renders/s"));
    }
}
