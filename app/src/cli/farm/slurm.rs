//! Talking to Slurm: its command-line tools (`sbatch`, `squeue`, `scancel`) run with
//! `std::process::Command` and their output parsed, and the job's own record of what it
//! submitted (`DIR/slurm-jobs.ron`).
//!
//! The tools are found on the PATH and read the cluster from their usual configuration
//! (`SLURM_CONF` or /etc/slurm). A tool that is not there, or that cannot reach the
//! controller, is one sentence saying so ([`run`]). The queue is read with
//! `squeue --array --states=all` (one line per array task, the recently ended ones too,
//! as long as the controller keeps them: `MinJobAge`, 300 s by default) of this job's ids;
//! when the controller has forgotten all of them, that is an empty queue, not an error.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

/// The record of the job's submissions in its folder.
pub const SUBMISSIONS_FILE: &str = "slurm-jobs.ron";

/// What `farm submit` and `farm resume` submitted, oldest first.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Submissions {
    pub jobs: Vec<Submission>,
}

/// One `sbatch` of the job: its Slurm job id and the chunks (array task ids) it holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Submission {
    pub job_id: u64,
    pub chunks: Vec<u32>,
}

impl Submissions {
    /// The record in `dir` (empty when nothing was submitted yet).
    pub fn read(dir: &Path) -> Result<Submissions> {
        let path = dir.join(SUBMISSIONS_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => ron::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{e}", path.display())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Submissions::default()),
            Err(e) => bail!("cannot read {}: {e}", path.display()),
        }
    }

    /// Write the record into `dir` atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join(SUBMISSIONS_FILE);
        let mut text = ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::new().depth_limit(2))
            .context("cannot encode the job's submissions")?;
        text.push('\n');
        crate::cli::write_atomic(&path, |tmp| {
            std::fs::write(tmp, &text).with_context(|| format!("cannot write {}", path.display()))
        })
    }

    /// The latest submission holding `chunk`.
    pub fn latest_of(&self, chunk: u32) -> Option<&Submission> {
        self.jobs.iter().rev().find(|s| s.chunks.contains(&chunk))
    }
}

/// Run the Slurm tool `tool` with `args`; its standard output. Not installed, not
/// configured, the controller not reachable, or any other failure: one sentence.
pub fn run(tool: &str, args: &[&str]) -> Result<String> {
    run_unless(tool, args, |_| false)
}

/// [`run`], with a failure whose message `is_empty` accepts read as no output.
fn run_unless(tool: &str, args: &[&str], is_empty: impl Fn(&str) -> bool) -> Result<String> {
    let output = match Command::new(tool).args(args).output() {
        Ok(output) => output,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "Slurm is not installed here: `{tool}` is not on the PATH (run this where the cluster's client tools are, e.g. its login node, or install them: Debian's slurm-client)"
        ),
        Err(e) => bail!("cannot run Slurm's `{tool}`: {e}"),
    };
    if output.status.success() {
        return Ok(String::from_utf8_lossy(&output.stdout).into_owned());
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    if is_empty(&stderr) {
        return Ok(String::new());
    }
    let message = stderr.lines().map(str::trim).rfind(|l| !l.is_empty()).unwrap_or("no message").to_string();
    if stderr.contains("Could not establish a configuration source")
        || stderr.contains("Unable to process configuration file")
    {
        bail!(
            "Slurm is not configured here ({message}): set SLURM_CONF to the cluster's slurm.conf, or run this on its login node"
        );
    }
    if unreachable(&stderr) {
        bail!(
            "Slurm's controller is not reachable ({message}): is slurmctld running, and is SLURM_CONF the cluster's configuration?"
        );
    }
    bail!("Slurm's `{tool}` failed ({}): {message}", output.status)
}

/// Whether a Slurm tool's error says it could not reach the controller.
fn unreachable(stderr: &str) -> bool {
    ["Unable to contact slurm controller", "Socket timed out", "Connection refused", "Zero Bytes were transmitted"]
        .iter()
        .any(|needle| stderr.contains(needle))
}

/// `sbatch --parsable [extra] SCRIPT`: the job id.
pub fn sbatch(script: &Path, extra: &[&str]) -> Result<u64> {
    let script = script.display().to_string();
    let mut args = vec!["--parsable"];
    args.extend_from_slice(extra);
    args.push(&script);
    let out = run("sbatch", &args)?;
    parse_job_id(&out).ok_or_else(|| anyhow::anyhow!("sbatch printed no job id (it printed \"{}\")", out.trim()))
}

/// `sbatch --parsable`'s "ID" or "ID;CLUSTER".
pub fn parse_job_id(out: &str) -> Option<u64> {
    out.trim().split(';').next()?.trim().parse().ok()
}

/// An array task as `squeue` lists it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QueuedTask {
    /// The array's job id (`%F`).
    pub job_id: u64,
    /// Its array task id (`%K`): the chunk.
    pub task: u32,
    /// `%T`: PENDING, RUNNING, COMPLETED, FAILED, ...
    pub state: String,
    /// `%r`: why it is pending or how it ended (None, Resources, NonZeroExitCode, ...).
    pub reason: String,
}

/// The array tasks Slurm lists (queued or recently ended) of the jobs `job_ids`.
pub fn queued_tasks(job_ids: &[u64]) -> Result<Vec<QueuedTask>> {
    if job_ids.is_empty() {
        return Ok(Vec::new());
    }
    let jobs = format!("--jobs={}", job_ids.iter().map(u64::to_string).collect::<Vec<_>>().join(","));
    let args = ["--noheader", "--array", "--states=all", "--format=%F|%K|%T|%r", &jobs];
    // When the controller has forgotten every one of them, squeue fails saying so.
    let out = run_unless("squeue", &args, |stderr| stderr.contains("Invalid job id specified"))?;
    Ok(parse_squeue(&out).into_iter().filter(|t| job_ids.contains(&t.job_id)).collect())
}

/// `squeue --format=%F|%K|%T|%r` lines; a line that is not an array task is left out.
pub fn parse_squeue(out: &str) -> Vec<QueuedTask> {
    out.lines()
        .filter_map(|line| {
            let mut fields = line.trim().split('|');
            let job_id = fields.next()?.trim().parse().ok()?;
            let task = fields.next()?.trim().parse().ok()?;
            let state = fields.next()?.trim().to_string();
            let reason = fields.next().unwrap_or("").trim().to_string();
            Some(QueuedTask { job_id, task, state, reason })
        })
        .collect()
}

/// `scancel JOB...`.
pub fn scancel(job_ids: &[u64]) -> Result<()> {
    let ids: Vec<String> = job_ids.iter().map(u64::to_string).collect();
    let args: Vec<&str> = ids.iter().map(String::as_str).collect();
    run("scancel", &args).map(|_| ())
}

/// `--array=` of `chunks` (ascending) with at most `max_running` at once (`1,4-6,9%16`).
pub fn array_spec(chunks: &[u32], max_running: u32) -> String {
    format!("{}%{max_running}", ranges(chunks))
}

/// `chunks` (ascending) with runs of consecutive ones as ranges: `1,4-6,9`.
pub fn ranges(chunks: &[u32]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < chunks.len() {
        let mut j = i;
        while j + 1 < chunks.len() && chunks[j + 1] == chunks[j] + 1 {
            j += 1;
        }
        parts.push(if i == j { chunks[i].to_string() } else { format!("{}-{}", chunks[i], chunks[j]) });
        i = j + 1;
    }
    parts.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squeue_lines_are_array_tasks_of_a_job() {
        let out = "12|0|COMPLETED|None\n12|1|FAILED|NonZeroExitCode\n 12|2|RUNNING|None\n13|N/A|PENDING|Priority\n\n";
        let tasks = parse_squeue(out);
        assert_eq!(tasks.len(), 3, "a job that is not an array is left out");
        assert_eq!(
            tasks[1],
            QueuedTask { job_id: 12, task: 1, state: "FAILED".into(), reason: "NonZeroExitCode".into() }
        );
        assert_eq!(tasks[2].state, "RUNNING");
    }

    #[test]
    fn sbatch_prints_the_id_and_maybe_the_cluster() {
        assert_eq!(parse_job_id("4711\n"), Some(4711));
        assert_eq!(parse_job_id("4711;lookdev-local\n"), Some(4711));
        assert_eq!(parse_job_id("Submitted batch job 4711"), None);
    }

    #[test]
    fn an_array_of_chunks_is_its_runs() {
        assert_eq!(array_spec(&[1], 16), "1%16");
        assert_eq!(array_spec(&[0, 1, 2, 5, 7, 8], 4), "0-2,5,7-8%4");
    }

    #[test]
    fn the_record_of_submissions_finds_a_chunks_latest() {
        let dir = crate::temp_dir("farm-submissions");
        assert_eq!(Submissions::read(&dir).unwrap(), Submissions::default());
        let record = Submissions {
            jobs: vec![Submission { job_id: 7, chunks: vec![0, 1, 2] }, Submission { job_id: 9, chunks: vec![1] }],
        };
        record.write(&dir).unwrap();
        let read = Submissions::read(&dir).unwrap();
        assert_eq!(read, record);
        assert_eq!(read.latest_of(1).map(|s| s.job_id), Some(9));
        assert_eq!(read.latest_of(2).map(|s| s.job_id), Some(7));
        assert_eq!(read.latest_of(3), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_tool_is_one_sentence() {
        let err = run("lookdev-no-such-slurm-tool", &[]).unwrap_err().to_string();
        assert!(
            err.starts_with("Slurm is not installed here: `lookdev-no-such-slurm-tool` is not on the PATH"),
            "{err}"
        );
        assert!(unreachable(
            "sbatch: error: Batch job submission failed: Unable to contact slurm controller (connect failure)"
        ));
    }
}
