//! The record of an image-sequence render (`render --frames`): what makes it survive a kill.
//!
//! 1. Every frame is written atomically (a temporary file in the folder, synced, renamed)
//!    and then recorded: one line of `frames.jsonl`, appended in one write and synced, with
//!    the file's size and SHA-256. The file is therefore always a true record of what is on
//!    disk: a line exists only for a frame whose file was complete.
//! 2. `--resume` keeps a frame whose file exists, has the recorded size and hash, and was
//!    rendered with the same settings (size, view, format, EXR depth); every other frame of the range
//!    is rendered again. Partial temporary files a kill left behind are removed first.
//! 3. `--chunk K/N` renders the K-th of N contiguous parts of the range ([`chunk_range`]),
//!    so N processes share one range with no overlap and no gap. They append to the same
//!    `frames.jsonl` (one write per line, so lines never interleave).
//! 4. When a render that is not a chunk ends with every frame of its range on disk (kept
//!    or just written; nothing is read again for it), the record is rewritten once,
//!    atomically, one line per frame in frame order.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use sha2::Digest;

pub use super::encode::ExrDepth;
use lookdev_renderer::DebugView;

/// The record's file name inside the output folder.
pub const RECORD: &str = "frames.jsonl";

/// A file that, put in the output folder, stops a render before its next frame (the
/// editor's Cancel writes it; so can anyone). The render removes it when it stops.
pub const STOP_FILE: &str = "lookdev.stop";

/// Whether the folder asks the render to stop ([`STOP_FILE`]); the request is taken (the
/// file removed) when it does.
pub fn stop_requested(dir: &Path) -> bool {
    let stop = dir.join(STOP_FILE);
    stop.exists() && std::fs::remove_file(&stop).is_ok()
}

/// What a sequence frame is written as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum FrameFormat {
    /// The tone-mapped, graded picture (sRGB, 8 bits per channel).
    Png,
    /// The view's raw values as half or 32-bit floats ([`ExrDepth`]): for `final`, the
    /// scene-linear HDR radiance before exposure and tone mapping, as compositing tools expect.
    Exr,
}

impl FrameFormat {
    pub fn extension(self) -> &'static str {
        match self {
            FrameFormat::Png => "png",
            FrameFormat::Exr => "exr",
        }
    }

    /// The file of frame `n`.
    pub fn file_name(self, n: u32) -> String {
        format!("frame-{n:05}.{}", self.extension())
    }
}

/// One line of `frames.jsonl`: a frame on disk and how it was rendered.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameRecord {
    pub frame: u32,
    /// The shot time it shows, seconds.
    pub time_s: f32,
    pub file: String,
    pub camera: CameraRecord,
    /// Every keyed parameter's value at that time, by path.
    pub keyed: BTreeMap<String, f32>,
    pub width: u32,
    pub height: u32,
    pub view: String,
    pub format: FrameFormat,
    /// An EXR frame's channel depth (absent before it was recorded: those were float).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exr_depth: Option<ExrDepth>,
    /// For a sequence's frame: the cut's shot file (as the sequence names it) and the shot
    /// time it shows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shot: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shot_time_s: Option<f32>,
    /// The file's size in bytes and its SHA-256, lower-case hex.
    pub bytes: u64,
    pub sha256: String,
}

/// The camera of a recorded frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraRecord {
    pub position: [f32; 3],
    /// Unit quaternion x, y, z, w.
    pub orientation: [f32; 4],
    pub fov_y_deg: f32,
}

/// What a frame shows: its number and time, the camera, the keyed values and, in a
/// sequence, the cut's shot and shot time.
pub struct Shown {
    pub frame: u32,
    pub time_s: f32,
    pub camera: CameraRecord,
    pub keyed: Vec<(String, f32)>,
    pub cut: Option<(String, f32)>,
}

/// What a kept frame must have been rendered with.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub view: String,
    pub format: FrameFormat,
    /// The channel depth of EXR frames (None for PNG: [`RenderSettings::exr_depth_of`]).
    pub exr_depth: Option<ExrDepth>,
}

impl RenderSettings {
    /// The depth of the EXR frames these settings write; None when they write PNG.
    pub fn exr(&self) -> Option<ExrDepth> {
        (self.format == FrameFormat::Exr).then(|| self.exr_depth.unwrap_or(ExrDepth::Float))
    }

    /// The EXR depth a frame of `format` of the view named `view` gets: `asked`
    /// (`--exr-depth`), else the view's default ([`ExrDepth::default_for`]); None for PNG.
    pub fn exr_depth_of(format: FrameFormat, view: &str, asked: Option<ExrDepth>) -> Option<ExrDepth> {
        let default = DebugView::from_name(view).map_or(ExrDepth::Float, ExrDepth::default_for);
        (format == FrameFormat::Exr).then(|| asked.unwrap_or(default))
    }
}

impl FrameRecord {
    /// The record of `shown`, just written to `dir/file` as `content` with `settings`.
    pub fn of_bytes(file: String, content: &[u8], shown: Shown, settings: &RenderSettings) -> FrameRecord {
        FrameRecord {
            frame: shown.frame,
            time_s: shown.time_s,
            file,
            camera: shown.camera,
            keyed: shown.keyed.into_iter().collect(),
            width: settings.width,
            height: settings.height,
            view: settings.view.clone(),
            format: settings.format,
            shot: shown.cut.as_ref().map(|(shot, _)| shot.clone()),
            shot_time_s: shown.cut.map(|(_, t)| t),
            exr_depth: settings.exr_depth,
            bytes: content.len() as u64,
            sha256: sha256_hex(content),
        }
    }

    fn rendered_with(&self, settings: &RenderSettings) -> bool {
        // An EXR recorded before its depth was is a float one.
        let exr_depth = match self.format {
            FrameFormat::Exr => Some(self.exr_depth.unwrap_or(ExrDepth::Float)),
            FrameFormat::Png => None,
        };
        self.width == settings.width
            && self.height == settings.height
            && self.view == settings.view
            && self.format == settings.format
            && exr_depth == settings.exr_depth
    }
}

/// The SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Size and SHA-256 of the file at `path`.
pub fn file_digest(path: &Path) -> Result<(u64, String)> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok((bytes.len() as u64, sha256_hex(&bytes)))
}

/// The frames of part `k` of `n` of the range `first..=last`: contiguous, in order, the
/// parts together covering the range once (their sizes differ by at most one frame).
/// None for an empty part (more parts than frames).
pub fn chunk_range((first, last): (u32, u32), k: u32, n: u32) -> Option<(u32, u32)> {
    let count = u64::from(last - first) + 1;
    let start = u64::from(first) + count * u64::from(k) / u64::from(n);
    let end = u64::from(first) + count * u64::from(k + 1) / u64::from(n);
    (end > start).then(|| (start as u32, (end - 1) as u32))
}

/// "K/N" (K from 0) as (K, N).
pub fn parse_chunk(text: &str) -> Result<(u32, u32), String> {
    let (k, n) = text.split_once('/').ok_or_else(|| format!("chunk \"{text}\" is not K/N, e.g. 0/4"))?;
    match (k.trim().parse::<u32>(), n.trim().parse::<u32>()) {
        (Ok(k), Ok(n)) if n > 0 && k < n => Ok((k, n)),
        (Ok(_), Ok(0)) => Err(format!("chunk \"{text}\": N must be at least 1")),
        (Ok(k), Ok(n)) => {
            Err(format!("chunk \"{text}\": K counts from 0, so it must be below N ({k} is not below {n})"))
        }
        _ => Err(format!("chunk \"{text}\" needs two whole numbers, e.g. 0/4")),
    }
}

/// The recorded frames of `dir` (the last line for each frame wins); lines that do not
/// parse (a line cut short) are left out.
pub fn read_records(dir: &Path) -> BTreeMap<u32, FrameRecord> {
    let text = std::fs::read_to_string(dir.join(RECORD)).unwrap_or_default();
    text.lines().filter_map(|line| serde_json::from_str::<FrameRecord>(line).ok()).map(|r| (r.frame, r)).collect()
}

/// The recorded frames of `dir` that are on disk as recorded and were rendered with
/// `settings`: the ones `--resume` keeps.
pub fn kept_frames(dir: &Path, settings: &RenderSettings) -> BTreeMap<u32, FrameRecord> {
    read_records(dir)
        .into_iter()
        .filter(|(n, record)| {
            let path = dir.join(&record.file);
            record.file == settings.format.file_name(*n)
                && record.rendered_with(settings)
                && file_digest(&path).is_ok_and(|(bytes, hash)| bytes == record.bytes && hash == record.sha256)
        })
        .collect()
}

/// Remove the temporary files an interrupted frame write left in `dir`
/// (`.frame-00012.png.<pid>-<n>.partial.png`, see `files::write_atomic_with`): all of them,
/// the record's and the timing table's too (`.timing.csv.<pid>-<n>.partial.csv`, a kill
/// while it was written), or with `only`, those of the frames `only.0..=only.1` (a chunk's:
/// the chunks beside it may be writing theirs).
pub fn remove_partial_files(dir: &Path, only: Option<(u32, u32)>) -> Result<usize> {
    let mut removed = 0;
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let name = entry?.file_name();
        let name = name.to_string_lossy();
        let digits = name.strip_prefix(".frame-").map(|rest| rest.split(|c: char| !c.is_ascii_digit()).next());
        let frame = digits.flatten().and_then(|n| n.parse::<u32>().ok());
        let ours = match only {
            None => frame.is_some() || name.starts_with(&format!(".{RECORD}")) || name.starts_with(".timing."),
            Some((first, last)) => frame.is_some_and(|n| (first..=last).contains(&n)),
        };
        if ours && name.contains(".partial.") {
            std::fs::remove_file(dir.join(name.as_ref()))
                .with_context(|| format!("cannot remove the partial file {name} in {}", dir.display()))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Append `record` to `dir`'s record as one line in one write, and sync it.
pub fn append_record(dir: &Path, record: &FrameRecord) -> Result<()> {
    let path = dir.join(RECORD);
    let mut line = serde_json::to_string(record).context("cannot encode the frame record")?;
    line.push('\n');
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    file.write_all(line.as_bytes())
        .and_then(|_| file.sync_data())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Start `dir`'s record afresh (a render that does not resume).
pub fn clear_records(dir: &Path) -> Result<()> {
    let path = dir.join(RECORD);
    match std::fs::remove_file(&path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => bail!("cannot start {} afresh: {e}", path.display()),
    }
}

/// Rewrite `dir`'s record as one line per frame of `first..=last`, in frame order, if
/// `records` (the frames on disk as recorded: those a resume kept and those just written)
/// has every one of them (else leave it as it is). Returns whether it was rewritten.
pub fn finish_records(dir: &Path, (first, last): (u32, u32), records: &BTreeMap<u32, FrameRecord>) -> Result<bool> {
    if !(first..=last).all(|n| records.contains_key(&n)) {
        return Ok(false);
    }
    let mut text = String::new();
    for record in records.values() {
        text.push_str(&serde_json::to_string(record).context("cannot encode the frame record")?);
        text.push('\n');
    }
    let path = dir.join(RECORD);
    super::write_atomic(&path, |tmp| {
        std::fs::write(tmp, &text).with_context(|| format!("cannot write {}", path.display()))
    })?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_the_range_once_in_order() {
        for (range, n) in [((0, 59), 3), ((10, 10), 1), ((5, 104), 7), ((0, 2), 5), ((3, 1000), 64)] {
            let mut next = range.0;
            for k in 0..n {
                if let Some((a, b)) = chunk_range(range, k, n) {
                    assert_eq!(a, next, "{range:?} {k}/{n} starts where the part before ended");
                    assert!(b >= a);
                    next = b + 1;
                }
            }
            assert_eq!(next, range.1 + 1, "{range:?} in {n} parts covers every frame");
        }
        assert_eq!(chunk_range((0, 59), 1, 3), Some((20, 39)));
        assert_eq!(chunk_range((0, 2), 0, 5), None, "more parts than frames: some are empty");
        assert_eq!(chunk_range((0, 2), 1, 5), Some((0, 0)));
    }

    #[test]
    fn a_chunk_is_k_of_n_from_zero() {
        assert_eq!(parse_chunk("0/4"), Ok((0, 4)));
        assert_eq!(parse_chunk(" 3 / 4 "), Ok((3, 4)));
        assert!(parse_chunk("4/4").unwrap_err().contains("K counts from 0"));
        assert!(parse_chunk("1/0").unwrap_err().contains("at least 1"));
        assert!(parse_chunk("a/b").unwrap_err().contains("whole numbers"));
        assert!(parse_chunk("3").unwrap_err().contains("K/N"));
    }

    #[test]
    fn only_frames_on_disk_as_recorded_are_kept() {
        let dir = std::env::temp_dir().join(format!("lookdev-frames-record-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let settings =
            RenderSettings { width: 64, height: 36, view: "final".into(), format: FrameFormat::Png, exr_depth: None };
        let record = |n: u32, content: &[u8]| FrameRecord {
            frame: n,
            time_s: n as f32 / 10.0,
            file: FrameFormat::Png.file_name(n),
            camera: CameraRecord { position: [0.0; 3], orientation: [0.0, 0.0, 0.0, 1.0], fov_y_deg: 40.0 },
            keyed: BTreeMap::new(),
            width: 64,
            height: 36,
            view: "final".into(),
            format: FrameFormat::Png,
            shot: None,
            shot_time_s: None,
            exr_depth: None,
            bytes: content.len() as u64,
            sha256: sha256_hex(content),
        };
        for n in 0..5u32 {
            let content = format!("frame {n}").into_bytes();
            std::fs::write(dir.join(FrameFormat::Png.file_name(n)), &content).unwrap();
            append_record(&dir, &record(n, &content)).unwrap();
        }
        std::fs::write(dir.join(FrameFormat::Png.file_name(1)), b"frame 1, cut").unwrap(); // changed
        std::fs::remove_file(dir.join(FrameFormat::Png.file_name(2))).unwrap(); // gone
        let mut other_size = record(3, b"frame 3");
        other_size.width = 128; // rendered at another size
        append_record(&dir, &other_size).unwrap();
        // A line cut short by a kill.
        let mut f = std::fs::OpenOptions::new().append(true).open(dir.join(RECORD)).unwrap();
        f.write_all(b"{\"frame\": 4, \"time_s\"").unwrap();
        std::fs::write(dir.join(".frame-00005.png.77-0.partial.png"), b"half").unwrap();
        let kept: Vec<u32> = kept_frames(&dir, &settings).into_keys().collect();
        assert_eq!(kept, [0, 4]);
        std::fs::write(dir.join(".frame-00009.png.78-0.partial.png"), b"another chunk's").unwrap();
        // The timing table, cut short by a kill while it was written.
        std::fs::write(dir.join(".timing.csv.79-3.partial.csv"), b"frame,").unwrap();
        assert_eq!(remove_partial_files(&dir, Some((4, 5))).unwrap(), 1, "a chunk removes its own frames' only");
        assert_eq!(remove_partial_files(&dir, None).unwrap(), 2, "the other chunk's frame and the timing table");
        assert!(
            !finish_records(&dir, (0, 4), &kept_frames(&dir, &settings)).unwrap(),
            "frames 1 to 3 are not on disk as recorded"
        );
        assert!(finish_records(&dir, (4, 4), &kept_frames(&dir, &settings)).unwrap());
        assert_eq!(read_records(&dir).into_keys().collect::<Vec<_>>(), [0, 4], "one line a kept frame, in order");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
