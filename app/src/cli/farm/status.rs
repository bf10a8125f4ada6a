//! `lookdev farm status`: where each chunk of a farm job stands, from two sources.
//!
//! 1. The frames on disk: a chunk is done when every one of its frames is in
//!    `frames/frames.jsonl` and on disk as recorded (size and SHA-256, rendered with the
//!    job's size, view and format: what `--resume` keeps).
//! 2. For a chunk not done, Slurm's view of its latest array task (`squeue`, [`classify`]):
//!    pending or running while it is queued; failed when it ended (any way) without all
//!    its frames, or when the controller no longer lists it; not submitted when no
//!    submission held it. The frames are read again after the queue, so that a task that
//!    ends in between counts as done, not failed.
//!
//! The report is one line per chunk (its frames, state, frames done, and for a failed
//! chunk Slurm's state and the log's path) and a summary: the frames done of the total.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Result;

use super::LOGS_DIR;
use super::job::FarmJob;
use super::slurm::{self, QueuedTask, Submissions};
use crate::cli::frames;

/// Where a chunk stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChunkState {
    Done,
    Running,
    Pending,
    Failed,
    NotSubmitted,
}

impl ChunkState {
    pub fn name(self) -> &'static str {
        match self {
            ChunkState::Done => "done",
            ChunkState::Running => "running",
            ChunkState::Pending => "pending",
            ChunkState::Failed => "failed",
            ChunkState::NotSubmitted => "not submitted",
        }
    }

    /// Whether Slurm still has it to run (pending or running).
    pub fn queued(self) -> bool {
        matches!(self, ChunkState::Running | ChunkState::Pending)
    }
}

/// A chunk's state from whether all its frames are on disk, whether it was submitted, and
/// the Slurm state (`squeue`'s `%T`) of its latest array task where Slurm still lists it.
pub fn classify(frames_done: bool, submitted: bool, slurm_state: Option<&str>) -> ChunkState {
    if frames_done {
        return ChunkState::Done;
    }
    match slurm_state {
        Some("PENDING" | "REQUEUED" | "REQUEUE_FED" | "REQUEUE_HOLD" | "CONFIGURING" | "RESV_DEL_HOLD") => {
            ChunkState::Pending
        }
        Some("RUNNING" | "COMPLETING" | "SIGNALING" | "STAGE_OUT" | "SUSPENDED" | "STOPPED" | "RESIZING") => {
            ChunkState::Running
        }
        // Ended (COMPLETED, FAILED, CANCELLED, TIMEOUT, NODE_FAIL, ...) without its frames,
        // or ended long enough ago that the controller forgot it.
        Some(_) => ChunkState::Failed,
        None if submitted => ChunkState::Failed,
        None => ChunkState::NotSubmitted,
    }
}

/// One chunk's status.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkStatus {
    pub index: u32,
    pub frames: (u32, u32),
    pub frames_done: u32,
    pub state: ChunkState,
    /// The Slurm job id of its latest submission, if any.
    pub job_id: Option<u64>,
    /// Its array task as Slurm lists it, if it still does.
    pub task: Option<QueuedTask>,
}

impl ChunkStatus {
    /// The log of its latest array task (`logs/%A_%a.log`).
    pub fn log(&self, dir: &Path) -> Option<PathBuf> {
        self.job_id.map(|id| dir.join(LOGS_DIR).join(format!("{id}_{}.log", self.index)))
    }
}

/// The job in `dir` and each of its chunks' status (Slurm is asked only when a submitted
/// chunk is not done).
pub fn job_status(dir: &Path) -> Result<(FarmJob, Vec<ChunkStatus>)> {
    let job = FarmJob::read(dir)?;
    let submissions = Submissions::read(dir)?;
    let settings = job.render_settings();
    let mut kept = frames::kept_frames(&job.frames_dir(dir), &settings);
    let done_in = |kept: &BTreeMap<u32, frames::FrameRecord>, (first, last): (u32, u32)| {
        (first..=last).filter(|n| kept.contains_key(n)).count() as u32
    };
    let mut asked: Vec<u64> = Vec::new();
    for (k, &chunk) in (0u32..).zip(&job.chunks) {
        if let Some(submission) = submissions.latest_of(k)
            && done_in(&kept, chunk) < chunk.1 - chunk.0 + 1
            && !asked.contains(&submission.job_id)
        {
            asked.push(submission.job_id);
        }
    }
    let tasks = slurm::queued_tasks(&asked)?;
    if !asked.is_empty() {
        // The frames again, after the queue: a task that ended between the first look and
        // squeue has its frames on disk by now, and is done, not failed.
        kept = frames::kept_frames(&job.frames_dir(dir), &settings);
    }
    let chunks = (0u32..)
        .zip(&job.chunks)
        .map(|(k, &frames)| {
            let job_id = submissions.latest_of(k).map(|s| s.job_id);
            let task = tasks.iter().find(|t| Some(t.job_id) == job_id && t.task == k).cloned();
            let frames_done = done_in(&kept, frames);
            let all_done = frames_done == frames.1 - frames.0 + 1;
            let state = classify(all_done, job_id.is_some(), task.as_ref().map(|t| t.state.as_str()));
            ChunkStatus { index: k, frames, frames_done, state, job_id, task }
        })
        .collect();
    Ok((job, chunks))
}

/// `lookdev farm status DIR`: the report.
pub fn status(dir: &Path) -> Result<String> {
    let (job, chunks) = job_status(dir)?;
    Ok(format_status(dir, &job, &chunks))
}

/// The report of `chunks` of `job` in `dir`: a heading, a line per chunk, a summary.
pub fn format_status(dir: &Path, job: &FarmJob, chunks: &[ChunkStatus]) -> String {
    let total: u32 = chunks.iter().map(|c| c.frames.1 - c.frames.0 + 1).sum();
    let done: u32 = chunks.iter().map(|c| c.frames_done).sum();
    let mut out = format!(
        "{}: \"{}\", frames {}..{} in {} chunks, {}x{} {} {}\n",
        dir.display(),
        job.name,
        job.frames.0,
        job.frames.1,
        chunks.len(),
        job.size.0,
        job.size.1,
        job.view,
        job.output.format.extension()
    );
    let width = chunks.iter().map(|c| format!("{}..{}", c.frames.0, c.frames.1).len()).max().unwrap_or(0);
    for c in chunks {
        let size = c.frames.1 - c.frames.0 + 1;
        let range = format!("{}..{}", c.frames.0, c.frames.1);
        let mut line =
            format!("chunk {:<3} frames {range:<width$}  {:<13} {}/{size}", c.index, c.state.name(), c.frames_done);
        if let (Some(id), ChunkState::Running | ChunkState::Pending) = (c.job_id, c.state) {
            line.push_str(&format!("  Slurm job {id}_{}", c.index));
        }
        if c.state == ChunkState::Failed {
            let how = match &c.task {
                Some(t) if t.reason.is_empty() || t.reason == "None" => format!("{} ", t.state),
                Some(t) => format!("{} ({}) ", t.state, t.reason),
                None => String::new(),
            };
            let log = match c.log(dir) {
                Some(log) if log.exists() => format!("log {}", log.display()),
                Some(_) => "no log: it never started".to_string(),
                None => String::new(),
            };
            line.push_str(&format!("  {how}{log}"));
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out.push_str(&summary(dir, chunks, done, total));
    out
}

/// The report's last line: the frames done, and what there is to do.
fn summary(dir: &Path, chunks: &[ChunkStatus], done: u32, total: u32) -> String {
    let count = |state: ChunkState| chunks.iter().filter(|c| c.state == state).count();
    if count(ChunkState::Done) == chunks.len() {
        return format!("{done} of {total} frames done: the job is complete\n");
    }
    let mut parts = Vec::new();
    for state in [ChunkState::Running, ChunkState::Pending, ChunkState::Failed, ChunkState::NotSubmitted] {
        let n = count(state);
        if n > 0 {
            parts.push(format!("{n} {}", state.name()));
        }
    }
    let todo: Vec<u32> = chunks
        .iter()
        .filter(|c| matches!(c.state, ChunkState::Failed | ChunkState::NotSubmitted))
        .map(|c| c.index)
        .collect();
    let next = match todo.len() {
        0 => String::new(),
        n => format!(
            "; `lookdev farm resume {}` submits chunk{} {}",
            dir.display(),
            if n == 1 { "" } else { "s" },
            slurm::ranges(&todo)
        ),
    };
    format!("{done} of {total} frames done; chunks: {}{next}\n", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::farm::job::tests::sample_job;

    #[test]
    fn a_chunk_is_done_by_its_frames_else_as_slurm_lists_its_task() {
        assert_eq!(classify(true, true, Some("FAILED")), ChunkState::Done, "the frames on disk decide");
        assert_eq!(classify(true, false, None), ChunkState::Done);
        assert_eq!(classify(false, true, Some("PENDING")), ChunkState::Pending);
        assert_eq!(classify(false, true, Some("REQUEUED")), ChunkState::Pending);
        assert_eq!(classify(false, true, Some("RUNNING")), ChunkState::Running);
        assert_eq!(classify(false, true, Some("COMPLETING")), ChunkState::Running);
        for ended in ["FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "COMPLETED"] {
            assert_eq!(classify(false, true, Some(ended)), ChunkState::Failed, "{ended}");
        }
        assert_eq!(classify(false, true, None), ChunkState::Failed, "ended and forgotten");
        assert_eq!(classify(false, false, None), ChunkState::NotSubmitted);
    }

    #[test]
    fn squeue_output_classifies_each_chunk() {
        let tasks = slurm::parse_squeue("12|0|COMPLETED|None\n12|1|FAILED|NonZeroExitCode\n12|2|RUNNING|None\n");
        let state = |k: u32, done: bool| {
            let task = tasks.iter().find(|t| t.task == k);
            classify(done, true, task.map(|t| t.state.as_str()))
        };
        assert_eq!(
            [state(0, true), state(1, false), state(2, false)],
            [ChunkState::Done, ChunkState::Failed, ChunkState::Running]
        );
    }

    #[test]
    fn the_report_names_each_chunk_and_the_failed_ones_logs() {
        let job = sample_job();
        let dir = crate::temp_dir("farm-status-report");
        std::fs::create_dir(dir.join(LOGS_DIR)).unwrap();
        std::fs::write(dir.join(LOGS_DIR).join("12_1.log"), "chunk 1 failed").unwrap();
        let task = |k: u32, state: &str, reason: &str| {
            Some(QueuedTask { job_id: 12, task: k, state: state.into(), reason: reason.into() })
        };
        let chunks = [
            ChunkStatus {
                index: 0,
                frames: (44, 47),
                frames_done: 4,
                state: ChunkState::Done,
                job_id: Some(12),
                task: None,
            },
            ChunkStatus {
                index: 1,
                frames: (48, 51),
                frames_done: 1,
                state: ChunkState::Failed,
                job_id: Some(12),
                task: task(1, "FAILED", "NonZeroExitCode"),
            },
            ChunkStatus {
                index: 2,
                frames: (52, 55),
                frames_done: 2,
                state: ChunkState::Running,
                job_id: Some(12),
                task: task(2, "RUNNING", "None"),
            },
        ];
        let report = format_status(&dir, &job, &chunks).replace(&dir.display().to_string(), "DIR");
        assert_eq!(
            report,
            "DIR: \"story: three cuts\", frames 44..55 in 3 chunks, 128x72 final png\n\
             chunk 0   frames 44..47  done          4/4\n\
             chunk 1   frames 48..51  failed        1/4  FAILED (NonZeroExitCode) log DIR/logs/12_1.log\n\
             chunk 2   frames 52..55  running       2/4  Slurm job 12_2\n\
             7 of 12 frames done; chunks: 1 running, 1 failed; `lookdev farm resume DIR` submits chunk 1\n"
        );
        std::fs::remove_file(dir.join(LOGS_DIR).join("12_1.log")).unwrap();
        let report = format_status(&dir, &job, &chunks[1..2]);
        assert!(report.contains("FAILED (NonZeroExitCode) no log: it never started"), "{report}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
