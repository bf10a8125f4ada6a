//! `lookdev farm`: `render --frames` of a sequence or a shot, cut into chunks of frames and
//! rendered as a Slurm job array, one array task per chunk, into one shared folder.
//!
//! 1. `farm plan ... --out DIR` writes `DIR/job.ron` ([`job::FarmJob`]: engine-neutral,
//!    every input file with its SHA-256, the frame range, the chunks, the output pattern,
//!    size, tier, look and lookdev version) and `DIR/render.sbatch` (its Slurm form: an
//!    array `0-(n-1)%K` whose task runs `lookdev farm task DIR --chunk $SLURM_ARRAY_TASK_ID`),
//!    and makes `DIR/frames/` and `DIR/logs/`. Nothing talks to Slurm yet ([`plan`]).
//! 2. `farm submit DIR` runs `sbatch --parsable` on it and keeps the job id in
//!    `DIR/slurm-jobs.ron` ([`slurm::Submissions`]), for status, resume and cancel
//!    ([`queue`]).
//! 3. On a node, `farm task DIR --chunk K` checks every input's hash against the plan (a
//!    changed file fails the chunk, naming it), then renders chunk K's frames with
//!    `--resume` semantics into `DIR/frames/` (render.rs's [`render_chunk`]): the frames of
//!    an earlier attempt that are on disk as recorded are kept ([`task`]).
//! 4. `farm status DIR` classifies each chunk ([`status`]): done when all its frames are on
//!    disk as `frames.jsonl` records them, else running / pending / failed as `squeue`
//!    reports its latest array task (failed too when Slurm no longer lists it), or not
//!    submitted; with the frames done of the total and the failed chunks' logs.
//! 5. `farm resume DIR` submits an array of exactly the chunks that are failed or not
//!    submitted; `farm cancel DIR` runs `scancel` on the jobs with queued chunks ([`queue`]).
//!
//! Every file of DIR is written atomically, so a kill never leaves half a manifest; every
//! Slurm tool is run with `std::process::Command` ([`slurm`]), and a missing tool or an
//! unreachable controller is one sentence.
//!
//! [`render_chunk`]: super::render::render_chunk

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand};

mod inputs;
pub mod job;
mod plan;
mod queue;
pub mod slurm;
pub mod status;
mod task;

/// The manifest's file name in the job folder.
pub const JOB_FILE: &str = "job.ron";
/// The job's Slurm batch script, beside the manifest.
pub const SBATCH_FILE: &str = "render.sbatch";
/// The shared output folder of the frames, inside the job folder.
pub const FRAMES_DIR: &str = "frames";
/// The array tasks' logs (`%A_%a.log`: job id, chunk), inside the job folder.
pub const LOGS_DIR: &str = "logs";

#[derive(Args, Debug)]
pub struct FarmArgs {
    #[command(subcommand)]
    pub command: FarmCommand,
}

#[derive(Subcommand, Debug)]
pub enum FarmCommand {
    /// Write DIR/job.ron (every input with its hash, the chunks) and DIR/render.sbatch.
    Plan(plan::PlanArgs),
    /// Submit DIR/render.sbatch with sbatch (one array task per chunk) and keep the job id.
    Submit(DirArgs),
    /// Render one chunk of a planned job (what each array task runs): check the inputs'
    /// hashes, then render the chunk's frames with --resume semantics into DIR/frames/.
    Task(task::TaskArgs),
    /// Each chunk: done, running, pending or failed (with its log); the frames done.
    Status(DirArgs),
    /// Submit an array of exactly the chunks not done (failed, or never submitted).
    Resume(DirArgs),
    /// Cancel the job's queued chunks (scancel).
    Cancel(DirArgs),
}

#[derive(Args, Debug)]
pub struct DirArgs {
    /// The job folder `farm plan --out` wrote.
    pub dir: PathBuf,
}

/// `lookdev farm ...`: what the command prints on success.
pub fn farm(args: &FarmArgs) -> Result<String> {
    match &args.command {
        FarmCommand::Plan(plan) => plan::plan(plan),
        FarmCommand::Submit(DirArgs { dir }) => queue::submit(&absolute(dir)?),
        FarmCommand::Task(task) => task::task(task).map(|()| String::new()),
        FarmCommand::Status(DirArgs { dir }) => status::status(&absolute(dir)?),
        FarmCommand::Resume(DirArgs { dir }) => queue::resume(&absolute(dir)?),
        FarmCommand::Cancel(DirArgs { dir }) => queue::cancel(&absolute(dir)?),
    }
}

/// `path` made absolute against the working folder (not resolving links): the form the job
/// files name it in, so that any node's task finds it on the shared folder.
pub(crate) fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path).map_err(|e| anyhow::anyhow!("cannot make {} an absolute path: {e}", path.display()))
}
