//! `lookdev farm plan`: a farm job's folder, before anything is submitted.
//!
//! 1. The render is resolved and checked as `render --frames` would (the inputs, each
//!    hashed: [`super::inputs`]), the range cut into chunks of `--chunk-size` frames.
//! 2. `DIR/frames/` and `DIR/logs/` are made (Slurm writes the logs but makes no folder).
//! 3. `DIR/render.sbatch` is written ([`sbatch_script`]): the job array, one task per
//!    chunk, at most `--max-running` at once, requeued if its node fails, each task's log
//!    `logs/%A_%a.log` (job id, chunk), running `farm task` with the absolute path of this
//!    lookdev (or `--lookdev`).
//! 4. `DIR/job.ron` last, so that a folder with a manifest is a complete plan. Both are
//!    written atomically.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum as _};

use super::job::{self, FarmJob, RenderSource};
use super::{FRAMES_DIR, JOB_FILE, LOGS_DIR, SBATCH_FILE, absolute, inputs};
use crate::cli::encode::ExrDepth;
use crate::cli::frames::FrameFormat;
use crate::cli::{TierArg, parse_frames, parse_size};

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// A sequence (.sequence.ron) to render.
    #[arg(long, conflicts_with = "shot", required_unless_present = "shot")]
    pub sequence: Option<PathBuf>,
    /// A story-mode shot (.shot.ron) to render.
    #[arg(long)]
    pub shot: Option<PathBuf>,
    /// The frames A..B (inclusive), as `render --frames`.
    #[arg(long, value_parser = parse_frames)]
    pub frames: (u32, u32),
    /// Frames per chunk: each chunk is one array task (the last may be shorter).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    pub chunk_size: u32,
    /// At most this many chunks render at once (the array's `%K`).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_running: u32,
    /// Frames per second (default: the sequence's or the shot's).
    #[arg(long)]
    pub fps: Option<f32>,
    /// Output size in pixels, WxH (default 1280x720).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// A whole-frame quality tier applied to the looks (low, medium, high, ultra).
    #[arg(long, value_enum)]
    pub tier: Option<TierArg>,
    /// png or exr, as `render --format`.
    #[arg(long, value_enum, default_value_t = FrameFormat::Png)]
    pub format: FrameFormat,
    /// EXR channels with --format exr: half or float (default: the view's, as `render`).
    #[arg(long, value_enum, value_name = "DEPTH")]
    pub exr_depth: Option<ExrDepth>,
    /// A look preset (.look.ron) replacing every cut's and shot's own.
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// Debug view name (see `lookdev views`).
    #[arg(long, default_value = "final")]
    pub view: String,
    /// The lookdev the array tasks run (default: this one, by its absolute path); for a
    /// cluster where it lives elsewhere.
    #[arg(long)]
    pub lookdev: Option<PathBuf>,
    /// One more `#SBATCH` option for the job, e.g. `--sbatch=--partition=gpu` (repeatable).
    #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch_options: Vec<String>,
    /// The job folder (created): job.ron, render.sbatch, frames/, logs/. On a cluster, a
    /// folder every node sees at the same path.
    #[arg(long)]
    pub out: PathBuf,
}

/// `lookdev farm plan`: returns what it prints.
pub fn plan(args: &PlanArgs) -> Result<String> {
    let dir = absolute(&args.out)?;
    if dir.join(JOB_FILE).exists() {
        bail!(
            "{} already holds a planned job ({JOB_FILE}): plan into a new folder (its frames were rendered from the inputs as they were then)",
            dir.display()
        );
    }
    let job = job_of(args)?;
    let view = crate::cli::render::view_named(&job.view)?;
    let lookdev = match &args.lookdev {
        Some(path) => path.clone(),
        None => std::env::current_exe().context("cannot find the path of this lookdev for the job's tasks")?,
    };
    for folder in [dir.clone(), dir.join(FRAMES_DIR), dir.join(LOGS_DIR)] {
        std::fs::create_dir_all(&folder).with_context(|| format!("cannot create the folder {}", folder.display()))?;
    }
    let script = sbatch_script(&job, &dir, &lookdev, &args.sbatch_options)?;
    let sbatch_path = dir.join(SBATCH_FILE);
    crate::cli::write_atomic(&sbatch_path, |tmp| {
        std::fs::write(tmp, &script).with_context(|| format!("cannot write {}", sbatch_path.display()))
    })?;
    job.write(&dir)?;
    let files = job.inputs.iter().filter(|i| matches!(i, job::Input::File { .. })).count();
    Ok(format!(
        "planned \"{}\" ({} view): frames {}..{} in {} chunks of up to {} at {}x{}, {files} input files hashed, in {}; submit it with `lookdev farm submit {}`\n",
        job.name,
        view.name(),
        job.frames.0,
        job.frames.1,
        job.chunks.len(),
        args.chunk_size,
        job.size.0,
        job.size.1,
        dir.display(),
        dir.display()
    ))
}

/// The manifest of `args`' render (the inputs read and hashed now).
fn job_of(args: &PlanArgs) -> Result<FarmJob> {
    let render = match (&args.sequence, &args.shot) {
        (Some(path), None) => RenderSource::Sequence(absolute(path)?),
        (None, Some(path)) => RenderSource::Shot(absolute(path)?),
        _ => bail!("give --sequence FILE or --shot FILE: the job renders the frames of one of them"),
    };
    if args.exr_depth.is_some() && args.format != FrameFormat::Exr {
        bail!("--exr-depth sets the channels of EXR frames: give it with --format exr");
    }
    if let Some(fps) = args.fps
        && !(fps > 0.0 && fps <= 1000.0)
    {
        bail!("--fps {fps} must be more than 0 and at most 1000");
    }
    let look = args.look.as_deref().map(absolute).transpose()?;
    let planned = inputs::plan_inputs(&render, look.as_deref(), args.frames.1, args.fps)?;
    let tier = args.tier.map(|t| t.to_possible_value().expect("every tier has a name").get_name().to_string());
    Ok(FarmJob {
        format: job::JOB_FORMAT.to_string(),
        version: job::JOB_VERSION,
        lookdev_version: env!("CARGO_PKG_VERSION").to_string(),
        name: planned.name,
        render,
        frames: args.frames,
        fps: args.fps,
        chunks: job::chunks(args.frames, args.chunk_size),
        max_running: args.max_running,
        output: job::output_of(args.format),
        size: args.size.unwrap_or((1280, 720)),
        view: args.view.clone(),
        exr_depth: args.exr_depth,
        tier,
        look,
        inputs: planned.inputs,
    })
}

/// `render.sbatch`: the job array of `job` in `dir`, its tasks running `lookdev`, with the
/// extra `#SBATCH` options.
pub fn sbatch_script(job: &FarmJob, dir: &Path, lookdev: &Path, extra: &[String]) -> Result<String> {
    let dir_text = dir.display().to_string();
    if dir_text.contains(['"', '\'', '\n', '\\', '%']) {
        bail!(
            "the job folder {dir_text} has a quote, a backslash, a % or a line break, which #SBATCH lines cannot hold"
        );
    }
    let quote = |text: &str| if text.contains(char::is_whitespace) { format!("\"{text}\"") } else { text.to_string() };
    let words: Vec<&str> =
        job.name.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).collect();
    let name = words.join("-");
    let mut options = vec![
        format!("--job-name=lookdev-{name}"),
        format!("--array=0-{}%{}", job.chunks.len() - 1, job.max_running),
        "--requeue".to_string(),
        format!("--chdir={}", quote(&dir_text)),
        format!("--output={}", quote(&format!("{dir_text}/{LOGS_DIR}/%A_%a.log"))),
        "--open-mode=append".to_string(),
    ];
    options.extend(extra.iter().cloned());
    let mut text = String::from("#!/bin/bash\n");
    text.push_str(&format!(
        "# The Slurm form of {JOB_FILE} beside it, written by `lookdev farm plan` (lookdev {}):\n\
         # one array task per chunk of frames ({} chunks of frames {}..{}), each rendering its\n\
         # chunk into {FRAMES_DIR}/ with `lookdev farm task`. Submit it with `lookdev farm submit`\n\
         # (which keeps the job id for `farm status`); `farm resume` submits it again with\n\
         # --array set to the chunks not done.\n",
        job.lookdev_version,
        job.chunks.len(),
        job.frames.0,
        job.frames.1
    ));
    for option in &options {
        text.push_str(&format!("#SBATCH {option}\n"));
    }
    text.push_str(&format!(
        "set -eu\nexec {} farm task {} --chunk \"$SLURM_ARRAY_TASK_ID\"\n",
        shell_quote(&lookdev.display().to_string()),
        shell_quote(&dir_text)
    ));
    Ok(text)
}

/// `text` as one shell word.
fn shell_quote(text: &str) -> String {
    if !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@".contains(c)) {
        return text.to_string();
    }
    format!("'{}'", text.replace('\'', r"'\''"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::farm::job::tests::sample_job as job;

    #[test]
    fn the_sbatch_script_is_an_array_of_the_chunks_running_farm_task() {
        let extra = ["--partition=gpu".to_string()];
        let text =
            sbatch_script(&job(), Path::new("/shared/jobs/a"), Path::new("/opt/look dev/lookdev"), &extra).unwrap();
        let directives: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("#SBATCH ")).collect();
        assert_eq!(
            directives,
            [
                "--job-name=lookdev-story-three-cuts",
                "--array=0-2%16",
                "--requeue",
                "--chdir=/shared/jobs/a",
                "--output=/shared/jobs/a/logs/%A_%a.log",
                "--open-mode=append",
                "--partition=gpu",
            ]
        );
        assert!(text.starts_with("#!/bin/bash\n"));
        assert!(
            text.ends_with("exec '/opt/look dev/lookdev' farm task /shared/jobs/a --chunk \"$SLURM_ARRAY_TASK_ID\"\n"),
            "{text}"
        );
        let err = sbatch_script(&job(), Path::new("/jobs/100%"), Path::new("/l"), &[]).unwrap_err().to_string();
        assert!(err.contains("#SBATCH lines cannot hold"), "{err}");
    }

    #[test]
    fn shell_words_are_quoted_only_when_they_need_it() {
        assert_eq!(shell_quote("/usr/bin/lookdev"), "/usr/bin/lookdev");
        assert_eq!(shell_quote("/a b/it's"), r"'/a b/it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }
}
