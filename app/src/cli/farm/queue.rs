//! `lookdev farm submit | resume | cancel`: what changes the job's place in Slurm's queue.
//!
//! - submit: `sbatch --parsable DIR/render.sbatch` (the array of every chunk, as the script
//!   says), once: a job already submitted is resumed, not submitted again.
//! - resume: the same script with `--array` set to exactly the chunks that are failed or
//!   not submitted ([`status::job_status`]); chunks still queued are left to run.
//! - cancel: `scancel` of every submission that still has a chunk pending or running.
//!
//! Each submission's job id and chunks go to `DIR/slurm-jobs.ron`, written atomically.

use std::path::Path;

use anyhow::{Result, bail};

use super::job::FarmJob;
use super::slurm::{self, Submission, Submissions};
use super::status::{self, ChunkState};
use super::{LOGS_DIR, SBATCH_FILE};

/// `lookdev farm submit DIR`.
pub fn submit(dir: &Path) -> Result<String> {
    let job = FarmJob::read(dir)?;
    let mut submissions = Submissions::read(dir)?;
    if let Some(first) = submissions.jobs.first() {
        bail!(
            "{} was submitted already (Slurm job {}): `lookdev farm status` shows how it stands, `lookdev farm resume` submits the chunks not done",
            dir.display(),
            first.job_id
        );
    }
    let chunks: Vec<u32> = (0..job.chunks.len() as u32).collect();
    let job_id = slurm::sbatch(&script(dir)?, &[])?;
    submissions.jobs.push(Submission { job_id, chunks: chunks.clone() });
    submissions.write(dir)?;
    Ok(format!(
        "submitted {} as Slurm job {job_id}: {} chunks (array {}), logs {}/{job_id}_<chunk>.log\n",
        dir.display(),
        chunks.len(),
        slurm::array_spec(&chunks, job.max_running),
        dir.join(LOGS_DIR).display()
    ))
}

/// `lookdev farm resume DIR`.
pub fn resume(dir: &Path) -> Result<String> {
    let (job, chunks) = status::job_status(dir)?;
    let todo: Vec<u32> = chunks
        .iter()
        .filter(|c| matches!(c.state, ChunkState::Failed | ChunkState::NotSubmitted))
        .map(|c| c.index)
        .collect();
    let queued = chunks.iter().filter(|c| c.state.queued()).count();
    if todo.is_empty() {
        return Ok(if queued > 0 {
            format!("nothing to resume: every chunk of {} is done or still queued ({queued} queued)\n", dir.display())
        } else {
            format!("nothing to resume: every chunk of {} is done\n", dir.display())
        });
    }
    let array = slurm::array_spec(&todo, job.max_running);
    let job_id = slurm::sbatch(&script(dir)?, &[&format!("--array={array}")])?;
    let mut submissions = Submissions::read(dir)?;
    submissions.jobs.push(Submission { job_id, chunks: todo.clone() });
    submissions.write(dir)?;
    let still = if queued > 0 { format!("; {queued} still queued from before") } else { String::new() };
    Ok(format!(
        "resubmitted chunk{} {} of {} as Slurm job {job_id} (array {array}){still}\n",
        if todo.len() == 1 { "" } else { "s" },
        slurm::ranges(&todo),
        dir.display()
    ))
}

/// `lookdev farm cancel DIR`.
pub fn cancel(dir: &Path) -> Result<String> {
    FarmJob::read(dir)?;
    let submissions = Submissions::read(dir)?;
    let ids: Vec<u64> = submissions.jobs.iter().map(|s| s.job_id).collect();
    let queued: Vec<slurm::QueuedTask> = slurm::queued_tasks(&ids)?
        .into_iter()
        .filter(|t| status::classify(false, true, Some(&t.state)).queued())
        .collect();
    if queued.is_empty() {
        return Ok(format!("nothing to cancel: no chunk of {} is queued\n", dir.display()));
    }
    let mut jobs: Vec<u64> = queued.iter().map(|t| t.job_id).collect();
    jobs.sort_unstable();
    jobs.dedup();
    slurm::scancel(&jobs)?;
    let mut chunks: Vec<u32> = queued.iter().map(|t| t.task).collect();
    chunks.sort_unstable();
    chunks.dedup();
    let jobs: Vec<String> = jobs.iter().map(u64::to_string).collect();
    Ok(format!(
        "cancelled Slurm job {} (chunks {} were queued); `lookdev farm resume {}` submits them again\n",
        jobs.join(", "),
        slurm::ranges(&chunks),
        dir.display()
    ))
}

/// The job's batch script, which must be there.
fn script(dir: &Path) -> Result<std::path::PathBuf> {
    let path = dir.join(SBATCH_FILE);
    if !path.is_file() {
        bail!("{} has no {SBATCH_FILE}: plan the job again with `lookdev farm plan`", dir.display());
    }
    Ok(path)
}
