//! `lookdev render`: one frame, or a shot's frames as an image sequence with its timing,
//! from the scene, look and camera that `setup` builds.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use lookdev_renderer::{Camera, DebugView, FrameInput, LookSettings, PassTime};

use super::encode::{self, ExrDepth};
use super::frame_writer::{self, FrameShown};
use super::{RenderArgs, SceneArgs, Setup, frames, headless_renderer, progress_bar, setup};
use crate::document::files;
use crate::timeline::sequence::Sequence;
use crate::timeline::shot::Shot;

/// The camera and look of `setup` at `time_s` (the shot's, unless --eye/--target fix the
/// camera), with the keyed values.
fn frame_at(setup: &Setup, args: &SceneArgs, time_s: f32) -> (Camera, LookSettings, Vec<(String, f32)>) {
    match &setup.shot {
        Some(shot) => {
            let sample = shot.sample(time_s, &setup.look, &setup.camera);
            let mut camera = if args.eye.is_some() { setup.camera } else { sample.camera };
            if let Some(fov) = args.fov {
                camera.fov_y_rad = fov.to_radians();
            }
            let look = setup.blended(sample.look, &sample.keyed, camera.eye);
            (camera, look, sample.keyed)
        }
        None => (setup.camera, setup.look.clone(), Vec::new()),
    }
}

pub(super) fn view_named(name: &str) -> Result<DebugView> {
    DebugView::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
        anyhow!("unknown view \"{name}\": the views are {}", names.join(", "))
    })
}

pub fn render(args: &RenderArgs) -> Result<()> {
    let view = view_named(&args.view)?;
    if let Some(frames) = args.frames {
        return render_sequence(args, view, frames);
    }
    if args.sequence.is_some() {
        bail!("--sequence renders frames: give them with --frames A..B");
    }
    if args.time.is_some() && args.shot.is_none() {
        bail!("--time needs --shot: it is a time in a shot");
    }
    let ext = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let exr = match ext.as_deref() {
        Some("png") => false,
        Some("exr") => true,
        _ => bail!("--out {} must end in .png or .exr", args.out.display()),
    };
    if args.exr_depth.is_some() && !exr {
        bail!("--exr-depth sets the channels of an EXR, and --out {} is a PNG", args.out.display());
    }
    files::check_writable(&args.out)?;
    let setup = setup(&args.scene, args.shot.as_deref())?;
    let (camera, look, _) = frame_at(&setup, &args.scene, args.time.unwrap_or(0.0));
    let (_gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    renderer.set_volume_shapes(&crate::volumes::render_shapes(&setup.volumes));
    setup.files.give(&mut renderer, &setup.look, None);
    let depth = args.exr_depth.unwrap_or(ExrDepth::default_for(view));
    let pixels =
        encode::read_frame(&mut renderer, &FrameInput { camera: &camera, look: &look, view }, exr.then_some(depth))?;
    frame_writer::write_encoded(&args.out, &pixels.encode()?)
}

/// `render --shot FILE --frames A..B --fps N --out DIR/`: frame N rendered at N/fps (the
/// same time a single `--time` render of it uses) as `DIR/frame-0000N.png` (or `.exr`),
/// each recorded as it completes in `frames.jsonl` (its time, camera, keyed values, size
/// and hash: [`frames`]), so that `--resume` renders only what is missing and `--chunk K/N`
/// one part of the range; `timing.csv` (each pass's GPU time per frame, [`timing_csv`]) is
/// written once the last frame is, and a progress bar shows the time left.
fn render_sequence(args: &RenderArgs, view: DebugView, range: (u32, u32)) -> Result<()> {
    render_frames(args, view, range, None)
}

/// One part of a `render --frames` range rendered beside the others into a shared folder
/// (`--chunk K/N`, or a farm chunk): its frames, and that it is part `k` of `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Chunk {
    pub frames: (u32, u32),
    pub k: u32,
    pub n: u32,
}

/// `lookdev farm task`'s render: the frames `chunk.frames` of `args`' range (which must
/// hold them), as `--chunk` renders its part (resuming when `args.resume`; the shared
/// record is appended to, never rewritten).
pub(crate) fn render_chunk(args: &RenderArgs, chunk: Chunk) -> Result<()> {
    let range = args.frames.ok_or_else(|| anyhow!("a chunk is part of a --frames range"))?;
    if chunk.frames.0 < range.0 || chunk.frames.1 > range.1 || chunk.frames.0 > chunk.frames.1 {
        bail!("chunk frames {}..{} are not inside the range {}..{}", chunk.frames.0, chunk.frames.1, range.0, range.1);
    }
    render_frames(args, view_named(&args.view)?, range, Some(chunk))
}

/// [`render_sequence`] of `range`, or of the given chunk of it (else `--chunk`'s, if any).
fn render_frames(args: &RenderArgs, view: DebugView, range: (u32, u32), chunk: Option<Chunk>) -> Result<()> {
    if args.time.is_some() {
        bail!("--time and --frames do not go together: --frames sets each frame's time");
    }
    let dir = &args.out;
    output_folder(dir)?;
    let (setup, source) = match (args.shot.as_deref(), args.sequence.as_deref()) {
        (Some(shot_path), None) => (setup(&args.scene, Some(shot_path))?, FrameSource::Shot),
        (None, Some(sequence_path)) => sequence_setup(&args.scene, sequence_path)?,
        (Some(_), Some(_)) => bail!("--shot and --sequence do not go together: a sequence names its shots"),
        (None, None) => bail!("--frames needs --shot or --sequence: it renders the frames of a shot or a sequence"),
    };
    let fps = args.fps.unwrap_or(source.frame_rate(&setup));
    if !(fps > 0.0 && fps <= 1000.0) {
        bail!("--fps {fps} must be more than 0 and at most 1000");
    }
    source.check_range(range, fps)?;
    if args.exr_depth.is_some() && args.format != frames::FrameFormat::Exr {
        bail!("--exr-depth sets the channels of EXR frames: give it with --format exr");
    }
    let (gpu, mut renderer) = headless_renderer(&setup.scene, args.scene.output_size(&setup.scene), &args.scene)?;
    renderer.set_volume_shapes(&crate::volumes::render_shapes(&setup.volumes));
    setup.files.give(&mut renderer, &setup.look, None);
    let (width, height) = renderer.size();
    let settings = frames::RenderSettings {
        width,
        height,
        view: view.name().to_string(),
        format: args.format,
        exr_depth: frames::RenderSettings::exr_depth_of(args.format, view.name(), args.exr_depth),
    };
    let Some(FramesToRender { chunk, todo, mut kept }) = frames_to_render(args, range, chunk, &settings)? else {
        return Ok(());
    };
    renderer.set_profiling(renderer.can_profile());
    let bar = progress_bar(todo.len() as u64, "frames");
    // Frame N is encoded and written on a thread of its own while N+1 renders.
    let written =
        frame_writer::render_and_write(&mut renderer, (dir, &settings, view), &todo, &bar, &setup.files, |n| {
            let time_s = n as f32 / fps;
            let (camera, look, keyed, cut) = source.frame_at(&setup, &args.scene, time_s);
            FrameShown { time_s, camera, look, keyed, cut }
        })?;
    bar.finish_and_clear();
    kept.extend(written.records.into_iter().map(|record| (record.frame, record)));
    let timings: Vec<FrameTimes> = written
        .timings
        .into_iter()
        .map(|(frame, passes)| FrameTimes { frame, time_s: frame as f32 / fps, passes })
        .collect();
    let timing_name = match chunk {
        Some(Chunk { k, n, .. }) => format!("timing.chunk-{k}-of-{n}.csv"),
        None => "timing.csv".to_string(),
    };
    if !timings.is_empty() {
        files::write_atomic(&dir.join(timing_name), timing_csv(&timings).as_bytes())?;
    }
    if chunk.is_none() {
        frames::finish_records(dir, range, &kept)?;
    }
    let part = chunk.map_or(range, |c| c.frames);
    let kept_here = (part.1 - part.0 + 1) as usize - todo.len();
    eprintln!(
        "lookdev: wrote {} frames to {}{} ({})",
        todo.len(),
        dir.display(),
        if kept_here > 0 { format!(", kept {kept_here} already there") } else { String::new() },
        gpu.adapter_description()
    );
    Ok(())
}

/// The chunk of `range` this render covers (`chunk`, else `--chunk K/N`'s; None: all of it)
/// and the frames of it to render (with `--resume`, those not on disk as recorded); None for
/// an empty chunk. Prepares the folder: partial files removed (a chunk's own frames' only:
/// the other chunks may be writing theirs), the record started afresh unless resuming or a
/// chunk.
fn frames_to_render(
    args: &RenderArgs,
    range: (u32, u32),
    chunk: Option<Chunk>,
    settings: &frames::RenderSettings,
) -> Result<Option<FramesToRender>> {
    let dir = &args.out;
    let chunk = match (chunk, args.chunk) {
        (Some(chunk), _) => Some(chunk),
        (None, Some((k, n))) => match frames::chunk_range(range, k, n) {
            Some(frames) => Some(Chunk { frames, k, n }),
            None => {
                eprintln!("lookdev: chunk {k}/{n} of frames {}..{} is empty: nothing to render", range.0, range.1);
                return Ok(None);
            }
        },
        (None, None) => None,
    };
    let part = chunk.map_or(range, |c| c.frames);
    // Chunks share the record: only a whole render that does not resume starts it afresh.
    frames::remove_partial_files(dir, chunk.map(|c| c.frames))?;
    if !args.resume && chunk.is_none() {
        frames::clear_records(dir)?;
    }
    let kept = if args.resume { frames::kept_frames(dir, settings) } else { Default::default() };
    let todo: Vec<u32> = (part.0..=part.1).filter(|n| !kept.contains_key(n)).collect();
    Ok(Some(FramesToRender { chunk, todo, kept }))
}

/// [`frames_to_render`]: the chunk this render covers (None: the whole range), and the
/// frames of it to render.
struct FramesToRender {
    chunk: Option<Chunk>,
    todo: Vec<u32>,
    /// The frames a resume keeps, by number (the written ones join them).
    kept: std::collections::BTreeMap<u32, frames::FrameRecord>,
}

/// What the frames of `render --frames` show: a shot's time, or a sequence's cuts.
enum FrameSource {
    /// The shot of the render's [`Setup`].
    Shot,
    /// Each cut's shot with the look it starts from, and the shots' durations.
    Sequence { sequence: Sequence, cuts: Vec<(Shot, LookSettings)>, durations_s: Vec<f32> },
}

impl FrameSource {
    fn frame_rate(&self, setup: &Setup) -> f32 {
        match self {
            FrameSource::Shot => setup.shot.as_ref().map_or(24.0, |s| s.frame_rate),
            FrameSource::Sequence { sequence, .. } => sequence.frame_rate,
        }
    }

    /// A sequence's frames must lie inside it (a shot's may run past its end: it holds).
    fn check_range(&self, (_, last): (u32, u32), fps: f32) -> Result<()> {
        if let FrameSource::Sequence { sequence, durations_s, .. } = self {
            let end_s = sequence.duration_s(durations_s);
            let time_s = last as f32 / fps;
            if time_s >= end_s {
                bail!(
                    "frame {last} (at {time_s} s) is past the end of the sequence \"{}\" ({end_s} s, its last frame at {fps} fps is {})",
                    sequence.name,
                    ((end_s * fps).ceil() as u32).saturating_sub(1)
                );
            }
        }
        Ok(())
    }

    /// The camera, look and keyed values at `time_s`, and for a sequence the cut's shot
    /// file and shot time.
    fn frame_at(
        &self,
        setup: &Setup,
        args: &SceneArgs,
        time_s: f32,
    ) -> (Camera, LookSettings, Keyed, Option<(String, f32)>) {
        let FrameSource::Sequence { sequence, cuts, durations_s } = self else {
            let (camera, look, keyed) = frame_at(setup, args, time_s);
            return (camera, look, keyed, None);
        };
        let at = sequence.at(time_s, durations_s).expect("check_range keeps the frames inside the sequence");
        let (shot, look) = &cuts[at.cut];
        let sample = shot.sample(at.shot_time_s, look, &setup.camera);
        let name = sequence.cuts[at.cut].shot.display().to_string();
        let look = setup.blended(sample.look, &sample.keyed, sample.camera.eye);
        (sample.camera, look, sample.keyed, Some((name, at.shot_time_s)))
    }
}

type Keyed = Vec<(String, f32)>;

/// The scene of a sequence's first shot, and every cut's shot and look (the cut's own
/// look, else the shot's; the tier applied). Every shot must be of the same scene.
fn sequence_setup(args: &SceneArgs, sequence_path: &Path) -> Result<(Setup, FrameSource)> {
    let sequence = Sequence::read(sequence_path)?.value;
    let first_shot = sequence.shot_path(0, sequence_path);
    let mut setup = setup(args, Some(&first_shot))?;
    if let (None, Some(path)) = (&args.volumes, sequence.volumes_path(sequence_path)) {
        setup.volumes = crate::volumes::VolumeSet::read(&path)?.value.volumes;
    }
    let first_scene = setup.shot.as_ref().map(|s| s.scene_ref(&first_shot));
    let mut cuts = Vec::new();
    for i in 0..sequence.cuts.len() {
        let path = sequence.shot_path(i, sequence_path);
        let shot = Shot::read(&path)?.value;
        if args.scene.is_empty() && Some(shot.scene_ref(&path)) != first_scene {
            bail!(
                "{}: cuts[{i}] ({}) is of the scene \"{}\", the first cut's of \"{}\": a sequence renders one scene",
                sequence_path.display(),
                path.display(),
                shot.scene,
                first_scene.unwrap_or_default()
            );
        }
        let look_path =
            args.look.clone().or_else(|| sequence.look_path(i, sequence_path)).or_else(|| shot.look_path(&path));
        let mut look = super::load_look(look_path.as_deref())?;
        if let Some(tier) = args.tier {
            look = lookdev_renderer::settings::FrameTier::from(tier).apply(&look);
        }
        // `--environment` and the rest apply to every cut; each cut's files are read once.
        super::look_files_for(args, &mut look, look_path.as_deref(), &mut setup.files)?;
        cuts.push((shot, look));
    }
    let durations_s: Vec<f32> = cuts.iter().map(|(shot, _)| shot.duration_s).collect();
    let problems = sequence.check_trims(&durations_s);
    if let Some(first) = problems.first() {
        bail!("{}: {first}", sequence_path.display());
    }
    Ok((setup, FrameSource::Sequence { sequence, cuts, durations_s }))
}

/// Check that `--out` of `render --frames` is a folder, creating it (not its parents).
fn output_folder(dir: &Path) -> Result<()> {
    if dir.extension().is_some_and(|e| e == "png" || e == "exr") {
        bail!("with --frames, --out is a folder (e.g. frames/), not {}", dir.display());
    }
    if !dir.is_dir() {
        let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !parent.is_dir() {
            bail!("cannot write into {}: the folder {} does not exist", dir.display(), parent.display());
        }
        std::fs::create_dir(dir).with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    Ok(())
}

/// One frame of a sequence as `timing.csv` records it.
struct FrameTimes {
    frame: u32,
    time_s: f32,
    /// The passes that ran, in the order they ran.
    passes: Vec<PassTime>,
}

/// `timing.csv`: `frame,time_s,` then a `LABEL ms` column per pass that ran in any frame
/// ([`pass_columns`]), one row per frame, empty where the pass did not run in that frame.
fn timing_csv(frames: &[FrameTimes]) -> String {
    let orders: Vec<Vec<&str>> = frames.iter().map(|f| f.passes.iter().map(|p| p.label).collect()).collect();
    let columns = pass_columns(&orders);
    let mut csv = String::from("frame,time_s");
    for label in &columns {
        csv.push_str(&format!(",{label} ms"));
    }
    csv.push('\n');
    for f in frames {
        csv.push_str(&format!("{},{}", f.frame, f.time_s));
        for label in &columns {
            let ms = f.passes.iter().find(|p| p.label == *label);
            csv.push_str(&ms.map_or(",".to_string(), |p| format!(",{:.3}", p.ms)));
        }
        csv.push('\n');
    }
    csv
}

/// The union of the frames' passes, each frame's in the order it ran them: a pass first
/// seen in a later frame goes where it sits in that frame relative to the passes already
/// known (after the pass before it there; the first of its frame before the first known
/// pass after it, else last). Passes that stop running keep their column.
fn pass_columns<'a>(frames: &[Vec<&'a str>]) -> Vec<&'a str> {
    let mut columns: Vec<&str> = Vec::new();
    for frame in frames {
        for (i, &pass) in frame.iter().enumerate() {
            if columns.contains(&pass) {
                continue;
            }
            let position = |label: &str| columns.iter().position(|c| *c == label);
            let at = match i.checked_sub(1) {
                // The pass before it in this frame is known by now.
                Some(before) => position(frame[before]).map_or(columns.len(), |p| p + 1),
                None => frame[1..].iter().find_map(|&after| position(after)).unwrap_or(columns.len()),
            };
            columns.insert(at, pass);
        }
    }
    columns
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(list: &[&[&'static str]]) -> Vec<Vec<&'static str>> {
        list.iter().map(|f| f.to_vec()).collect()
    }

    #[test]
    fn the_columns_are_every_pass_of_every_frame_in_frame_order() {
        // The first frame's passes, as they ran.
        assert_eq!(pass_columns(&frames(&[&["shadow", "gbuffer", "tonemap"]])), ["shadow", "gbuffer", "tonemap"]);
        // A pass that first runs later goes after the pass before it in its frame.
        let later = frames(&[&["gbuffer", "lights", "tonemap"], &["gbuffer", "lights", "transparent", "tonemap"]]);
        assert_eq!(pass_columns(&later), ["gbuffer", "lights", "transparent", "tonemap"]);
        // ...or, first in its frame, before the first known pass after it; else last.
        let first = frames(&[&["gbuffer", "lights", "tonemap"], &["shadow", "lights"], &["bloom"]]);
        assert_eq!(pass_columns(&first), ["gbuffer", "shadow", "lights", "tonemap", "bloom"]);
        // Passes that stop running keep their column; a frame that runs none adds none.
        let gone = frames(&[&["shadow", "gbuffer", "tonemap"], &["gbuffer"], &[]]);
        assert_eq!(pass_columns(&gone), ["shadow", "gbuffer", "tonemap"]);
        // A frame that runs the known passes in another order keeps the first order, and
        // places its new ones by its own neighbours.
        let reordered = frames(&[&["a", "b", "c"], &["c", "x", "a", "y"]]);
        assert_eq!(pass_columns(&reordered), ["a", "y", "b", "c", "x"]);
        // Several new passes in a row keep their frame's order.
        let run = frames(&[&["a", "d"], &["a", "b", "c", "d"]]);
        assert_eq!(pass_columns(&run), ["a", "b", "c", "d"]);
    }

    #[test]
    fn every_row_has_a_cell_per_column_and_an_absent_pass_is_empty() {
        let pass = |label: &'static str, ms: f64| PassTime { label, ms };
        let frames = [
            FrameTimes { frame: 3, time_s: 0.125, passes: vec![pass("shadow map", 2.0), pass("g-buffer", 1.5)] },
            FrameTimes { frame: 4, time_s: 0.25, passes: vec![pass("g-buffer", 1.25), pass("transparent", 0.5)] },
        ];
        assert_eq!(
            timing_csv(&frames),
            "frame,time_s,shadow map ms,g-buffer ms,transparent ms\n3,0.125,2.000,1.500,\n4,0.25,,1.250,0.500\n"
        );
    }
}
