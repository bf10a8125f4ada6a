//! `lookdev farm task DIR --chunk K`: what one array task runs on a node.
//!
//! 1. Read `DIR/job.ron`; a lookdev of another version than the planner's renders, with a
//!    warning (its frames may differ from the others').
//! 2. Check every input against the hash the plan recorded ([`inputs::check_inputs`]): a
//!    file changed (or gone) since fails the chunk with one sentence naming it, before any
//!    frame is rendered.
//! 3. Render chunk K's frames into `DIR/frames/` as `render --frames --resume` does, sharing
//!    the folder and its `frames.jsonl` with the other chunks (render.rs's `render_chunk`):
//!    the frames an earlier attempt left on disk as recorded are kept.
//!
//! Test hook: with `LOOKDEV_FARM_FAIL_CHUNK=K` in its environment, chunk K's first attempt
//! renders its first frame and then fails; it leaves `DIR/logs/fault-injected-chunk-K` so
//! that every later attempt (a resume, a requeue) renders normally. The farm test uses it
//! to fail one chunk once.

use std::path::Path;

use anyhow::{Context, Result, bail};
use clap::Args;

use super::job::FarmJob;
use super::{LOGS_DIR, absolute, inputs};
use crate::cli::render::{Chunk, render_chunk};

#[derive(Args, Debug)]
pub struct TaskArgs {
    /// The job folder `farm plan --out` wrote.
    pub dir: std::path::PathBuf,
    /// The chunk to render, from 0 (the array task id: $SLURM_ARRAY_TASK_ID).
    #[arg(long)]
    pub chunk: u32,
}

/// `lookdev farm task DIR --chunk K`.
pub fn task(args: &TaskArgs) -> Result<()> {
    let dir = absolute(&args.dir)?;
    let job = FarmJob::read(&dir)?;
    let count = job.chunks.len() as u32;
    let Some(&frames) = job.chunks.get(args.chunk as usize) else {
        bail!("{} has chunks 0 to {}: there is no chunk {}", dir.display(), count - 1, args.chunk);
    };
    if job.lookdev_version != env!("CARGO_PKG_VERSION") {
        eprintln!(
            "lookdev: warning: the job was planned by lookdev {}, this is lookdev {}: its frames may differ from the other chunks'",
            job.lookdev_version,
            env!("CARGO_PKG_VERSION")
        );
    }
    inputs::check_inputs(&job.inputs)?;
    eprintln!(
        "lookdev: chunk {} of {count} of {} (frames {}..{}): the inputs are as planned",
        args.chunk,
        dir.display(),
        frames.0,
        frames.1
    );
    let render = job.render_args(&dir)?;
    let chunk = Chunk { frames, k: args.chunk, n: count };
    if fault_injected(&dir, args.chunk)? {
        render_chunk(&render, Chunk { frames: (frames.0, frames.0), ..chunk })?;
        bail!(
            "chunk {} failed on purpose after its first frame (the test hook LOOKDEV_FARM_FAIL_CHUNK; its next attempt renders normally)",
            args.chunk
        );
    }
    render_chunk(&render, chunk)
}

/// Whether this attempt of `chunk` is to fail (the test hook of the module's doc): the
/// first attempt with `LOOKDEV_FARM_FAIL_CHUNK=chunk`, which leaves its marker.
fn fault_injected(dir: &Path, chunk: u32) -> Result<bool> {
    if std::env::var("LOOKDEV_FARM_FAIL_CHUNK").ok().and_then(|v| v.trim().parse::<u32>().ok()) != Some(chunk) {
        return Ok(false);
    }
    let marker = dir.join(LOGS_DIR).join(format!("fault-injected-chunk-{chunk}"));
    match std::fs::OpenOptions::new().write(true).create_new(true).open(&marker) {
        Ok(_) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
        Err(e) => Err(e).with_context(|| format!("cannot write the test hook's marker {}", marker.display())),
    }
}
