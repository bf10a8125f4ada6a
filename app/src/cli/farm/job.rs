//! `DIR/job.ron`, a farm job's manifest: what to render and from which files, with nothing
//! of Slurm in it, so that another queue could run the same job from it.
//!
//! It holds the render (a sequence or a shot file) with the options `render --frames`
//! takes (frame range, frames per second, size, view, format, EXR depth, tier, look), the
//! chunks (each a first and last frame, in order, covering the range once), the most
//! chunks that should run at once, the output (folder and file pattern, relative to the job
//! folder), the lookdev version that planned it and every input file the render reads (the
//! sequence, its shots, the looks, the glTF files with their buffers and images; a built-in
//! scene as its name) with its size and SHA-256. [`FarmJob::render_args`] turns it back
//! into the `lookdev render` a chunk runs. It is RON, read strictly: an unknown field is an
//! error, and a newer format version is refused naming both versions.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Parser as _;
use serde::{Deserialize, Serialize};

use super::{FRAMES_DIR, JOB_FILE};
use crate::cli::encode::ExrDepth;
use crate::cli::frames::{FrameFormat, RenderSettings};
use crate::cli::{Cli, Command, RenderArgs};

/// The manifest format's name and the version this build reads and writes.
pub const JOB_FORMAT: &str = "lookdev-farm-job";
pub const JOB_VERSION: u32 = 1;

/// A planned farm job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FarmJob {
    pub format: String,
    pub version: u32,
    /// The lookdev that planned it (`CARGO_PKG_VERSION`).
    pub lookdev_version: String,
    /// The sequence's or the shot's name.
    pub name: String,
    pub render: RenderSource,
    /// The frames, first and last (inclusive).
    pub frames: (u32, u32),
    /// Frames per second (None: the sequence's or the shot's own rate).
    pub fps: Option<f32>,
    /// Each chunk's first and last frame, in order.
    pub chunks: Vec<(u32, u32)>,
    /// At most this many chunks run at once.
    pub max_running: u32,
    pub output: Output,
    /// Pixels, width and height.
    pub size: (u32, u32),
    pub view: String,
    /// `render --exr-depth` (half, float), if given (else the view's default).
    #[serde(default)]
    pub exr_depth: Option<ExrDepth>,
    /// `render --tier` (low, medium, high, ultra), if any.
    pub tier: Option<String>,
    /// `render --look`: a look replacing every cut's and shot's own.
    pub look: Option<PathBuf>,
    pub inputs: Vec<Input>,
}

/// What the job renders: a sequence or a shot file (absolute).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RenderSource {
    Sequence(PathBuf),
    Shot(PathBuf),
}

/// Where the frames go.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// The frames' folder, relative to the job folder.
    pub folder: PathBuf,
    /// Frame N's file name, printf style (`frame-%05d.png`).
    pub pattern: String,
    pub format: FrameFormat,
    /// The record of the frames on disk in that folder (size and SHA-256 of each).
    pub record: String,
}

/// One input of the render.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Input {
    /// A file the render reads, with its size and SHA-256 when planned.
    File { role: Role, path: PathBuf, bytes: u64, sha256: String },
    /// A scene built into lookdev (`game`, `story`): no file.
    BuiltinScene(String),
}

/// What an input file is to the render.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Role {
    Sequence,
    Shot,
    Look,
    Gltf,
    Buffer,
    Image,
}

/// The chunks of `first..=last`, `size` frames each (the last may be shorter).
pub fn chunks((first, last): (u32, u32), size: u32) -> Vec<(u32, u32)> {
    let size = size.max(1);
    let mut out = Vec::new();
    let mut start = first;
    loop {
        let end = start.saturating_add(size - 1).min(last);
        out.push((start, end));
        if end == last {
            return out;
        }
        start = end + 1;
    }
}

impl FarmJob {
    /// The manifest of the folder `dir`.
    pub fn read(dir: &Path) -> Result<FarmJob> {
        let path = dir.join(JOB_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                bail!("{} holds no farm job ({JOB_FILE} is missing): plan one with `lookdev farm plan`", dir.display())
            }
            Err(e) => bail!("cannot read {}: {e}", path.display()),
        };
        FarmJob::parse(&text, &path)
    }

    /// The manifest in `text` (read from `path`, which errors name).
    pub fn parse(text: &str, path: &Path) -> Result<FarmJob> {
        /// The version alone, read before the rest (a newer job may have other fields).
        #[derive(Deserialize)]
        struct Probe {
            #[serde(default)]
            version: u32,
        }
        if let Ok(Probe { version }) = ron::from_str::<Probe>(text)
            && version > JOB_VERSION
        {
            bail!(
                "{} is a version {version} farm job; this lookdev ({}) reads version {JOB_VERSION}: plan it with this lookdev, or use a newer one",
                path.display(),
                env!("CARGO_PKG_VERSION")
            );
        }
        let job: FarmJob = ron::from_str(text).map_err(|e| anyhow::anyhow!("{}:{e}", path.display()))?;
        if job.format != JOB_FORMAT {
            bail!("{} is not a lookdev farm job (its format is \"{}\")", path.display(), job.format);
        }
        if job.chunks.is_empty() {
            bail!("{} has no chunks", path.display());
        }
        Ok(job)
    }

    /// The manifest as RON (what [`FarmJob::parse`] reads back equal).
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        let mut text = ron::ser::to_string_pretty(self, config).expect("a farm job always serialises");
        text.push('\n');
        text
    }

    /// Write the manifest into `dir` atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join(JOB_FILE);
        let text = self.to_ron_string();
        crate::cli::write_atomic(&path, |tmp| {
            std::fs::write(tmp, &text).with_context(|| format!("cannot write {}", path.display()))
        })
    }

    /// What a frame on disk must have been rendered with to count as done (what
    /// `--resume` keeps).
    pub fn render_settings(&self) -> RenderSettings {
        RenderSettings {
            width: self.size.0,
            height: self.size.1,
            view: self.view.clone(),
            format: self.output.format,
            exr_depth: RenderSettings::exr_depth_of(self.output.format, &self.view, self.exr_depth),
        }
    }

    /// The frames' folder of the job in `dir`.
    pub fn frames_dir(&self, dir: &Path) -> PathBuf {
        dir.join(&self.output.folder)
    }

    /// The `lookdev render` that renders this job's range into `dir`'s frames folder, with
    /// `--resume` (a chunk renders its part of it: `render::render_chunk`).
    pub fn render_args(&self, dir: &Path) -> Result<RenderArgs> {
        let mut argv: Vec<std::ffi::OsString> = vec!["lookdev".into(), "render".into()];
        let mut push = |flag: &str, value: std::ffi::OsString| {
            argv.push(flag.into());
            argv.push(value);
        };
        match &self.render {
            RenderSource::Sequence(path) => push("--sequence", path.into()),
            RenderSource::Shot(path) => push("--shot", path.into()),
        }
        push("--frames", format!("{}..{}", self.frames.0, self.frames.1).into());
        if let Some(fps) = self.fps {
            push("--fps", fps.to_string().into());
        }
        push("--size", format!("{}x{}", self.size.0, self.size.1).into());
        push("--view", self.view.clone().into());
        push("--format", self.output.format.extension().into());
        if let Some(depth) = self.exr_depth {
            push("--exr-depth", depth.name().into());
        }
        if let Some(tier) = &self.tier {
            push("--tier", tier.into());
        }
        if let Some(look) = &self.look {
            push("--look", look.into());
        }
        push("--out", self.frames_dir(dir).into());
        argv.push("--resume".into());
        match Cli::try_parse_from(argv) {
            Ok(Cli { command: Some(Command::Render(args)), .. }) => Ok(args),
            Ok(_) => unreachable!("the arguments start with the render command"),
            Err(e) => {
                let first = e.to_string().lines().next().unwrap_or_default().trim_start_matches("error: ").to_string();
                bail!("{}: its render options do not parse: {first}", dir.join(JOB_FILE).display())
            }
        }
    }
}

/// The default output of a job in `format`: `frames/frame-%05d.EXT` with its record.
pub fn output_of(format: FrameFormat) -> Output {
    Output {
        folder: PathBuf::from(FRAMES_DIR),
        pattern: format!("frame-%05d.{}", format.extension()),
        format,
        record: crate::cli::frames::RECORD.to_string(),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A job of frames 44..55 of the story sequence in 3 chunks, for the farm's tests.
    pub(crate) fn sample_job() -> FarmJob {
        FarmJob {
            format: JOB_FORMAT.into(),
            version: JOB_VERSION,
            lookdev_version: "0.1.0".into(),
            name: "story: three cuts".into(),
            render: RenderSource::Sequence("/jobs/presets/story-sequence.sequence.ron".into()),
            frames: (44, 55),
            fps: None,
            chunks: chunks((44, 55), 4),
            max_running: 16,
            output: output_of(FrameFormat::Png),
            size: (128, 72),
            view: "final".into(),
            exr_depth: None,
            tier: Some("low".into()),
            look: None,
            inputs: vec![
                Input::File {
                    role: Role::Sequence,
                    path: "/jobs/presets/story-sequence.sequence.ron".into(),
                    bytes: 812,
                    sha256: "ab".repeat(32),
                },
                Input::BuiltinScene("story".into()),
            ],
        }
    }

    #[test]
    fn chunks_are_the_size_asked_for_and_cover_the_range_once() {
        assert_eq!(chunks((0, 29), 10), [(0, 9), (10, 19), (20, 29)]);
        assert_eq!(chunks((5, 27), 10), [(5, 14), (15, 24), (25, 27)], "the last one shorter");
        assert_eq!(chunks((7, 7), 10), [(7, 7)]);
        assert_eq!(chunks((0, 2), 1), [(0, 0), (1, 1), (2, 2)]);
        assert_eq!(chunks((u32::MAX - 1, u32::MAX), 10), [(u32::MAX - 1, u32::MAX)]);
    }

    #[test]
    fn the_manifest_reads_back_equal_and_strictly() {
        let job = sample_job();
        let path = Path::new("/jobs/out/job.ron");
        let text = job.to_ron_string();
        assert_eq!(FarmJob::parse(&text, path).unwrap(), job);
        assert!(text.contains("sha256: \"abab"), "{text}");
        let typo = text.replace("max_running", "max_runing");
        assert!(FarmJob::parse(&typo, path).unwrap_err().to_string().contains("max_runing"));
        let newer = text.replace("version: 1,", "version: 2,");
        let err = FarmJob::parse(&newer, path).unwrap_err().to_string();
        assert!(err.contains("version 2") && err.contains("reads version 1"), "{err}");
    }

    #[test]
    fn the_render_a_chunk_runs_is_the_jobs_render_with_resume() {
        let args = sample_job().render_args(Path::new("/jobs/out")).unwrap();
        assert_eq!(args.sequence.as_deref(), Some(Path::new("/jobs/presets/story-sequence.sequence.ron")));
        assert_eq!(args.frames, Some((44, 55)));
        assert_eq!(args.scene.size, Some((128, 72)));
        assert_eq!(args.scene.tier, Some(crate::cli::TierArg::Low));
        assert_eq!(args.out, Path::new("/jobs/out/frames"));
        assert!(args.resume && args.chunk.is_none() && args.fps.is_none());
    }
}
