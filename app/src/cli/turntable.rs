//! `lookdev turntable --scene X.gltf [--frames 36] [--mode camera|environment] --out DIR/`:
//! an asset's turntable, start to finish.
//!
//! 1. The shot: [`turntable_shot`] over the scene's bounds (the camera orbiting them at a
//!    framing distance, or the environment turning under a fixed camera), written to
//!    `DIR/turntable.shot.ron` (its scene and look as absolute paths, so the shot renders
//!    from anywhere).
//! 2. The frames: the very command line `lookdev render --shot DIR/turntable.shot.ron
//!    --frames 0..N-1 --out DIR/frames` (with `--size`), parsed by the command line's own
//!    parser and run by [`super::render`], so the frames, `frames.jsonl` and `timing.csv`
//!    are a shot render's in every way.
//! 3. The contact sheet of the frames (at most 64 of them, evenly spaced),
//!    `DIR/contact-sheet.png` ([`contact_sheet`]).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser};
use lookdev_renderer::scene::builtin;

use super::contact_sheet::{contact_sheet, sheet_frames, tile_size};
use super::frames::FrameFormat;
use super::{Cli, Command, parse_size, write_atomic};
use crate::scene_loading::load_scene;
use crate::timeline::turntable::{TurntableMode, turntable_shot};

/// The shot's file in the output folder.
pub const SHOT_FILE: &str = "turntable.shot.ron";

/// The frames' folder in the output folder.
pub const FRAMES_FOLDER: &str = "frames";

/// The contact sheet's file in the output folder.
pub const CONTACT_SHEET: &str = "contact-sheet.png";

#[derive(Args, Debug)]
pub struct TurntableArgs {
    /// The asset: a .gltf/.glb file (or game, story).
    #[arg(long)]
    pub scene: String,
    /// Frames in the whole turn, 2 to 3600: frame i has turned 360° i / N (so a loop never
    /// shows a frame twice), at 24 frames per second.
    #[arg(long, default_value_t = 36)]
    pub frames: u32,
    /// camera: the camera orbits the asset's bounds, slightly above, at the distance that
    /// frames them; environment: the environment turns under a fixed camera.
    #[arg(long, value_enum, default_value_t = TurntableMode::Camera)]
    pub mode: TurntableMode,
    /// The look the frames are rendered with (.look.ron; default: the default look).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// Frame size in pixels, WxH (default 1280x720).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// The folder the shot, the frames (in `frames/`) and the contact sheet go to; made if
    /// missing (not its parents).
    #[arg(long)]
    pub out: PathBuf,
    /// The environment instead of the look's (in environment mode the shot keys the
    /// rotation, so --env-rotation goes with camera mode).
    #[command(flatten)]
    pub environment: super::EnvironmentArgs,
}

/// Runs `lookdev turntable`; returns the line that says what it wrote.
pub fn turntable(args: &TurntableArgs) -> Result<String> {
    let dir = &args.out;
    if args.mode == TurntableMode::Environment && args.environment.env_rotation.is_some() {
        bail!("--env-rotation goes with --mode camera: in environment mode the turntable keys the rotation itself");
    }
    make_folder(dir)?;
    let scene = load_scene(&args.scene)?;
    let mut shot = turntable_shot(scene.bounds(), &scene_reference(&args.scene)?, args.frames, args.mode)
        .map_err(|e| anyhow!(e))?;
    if let Some(look) = &args.look {
        let look = std::fs::canonicalize(look).with_context(|| format!("cannot read the look {}", look.display()))?;
        shot.look = Some(look.display().to_string());
    }
    let shot_path = dir.join(SHOT_FILE);
    write_atomic(&shot_path, |tmp| Ok(std::fs::write(tmp, shot.to_ron_string())?))?;

    let frames_dir = dir.join(FRAMES_FOLDER);
    let mut line = render_command_line(&shot_path, args.frames, args.size, &frames_dir);
    line.extend(args.environment.to_args());
    let cli = Cli::try_parse_from(line).map_err(|e| anyhow!("{}", e.to_string().trim()))?;
    let Some(Command::Render(render)) = cli.command else { unreachable!("the command line says render") };
    super::render(&render)?;

    // Each frame downscaled to its tile as it is read: the sheet never holds whole frames.
    let frames = sheet_frames(args.frames)
        .into_iter()
        .map(|n| {
            let path = frames_dir.join(FrameFormat::Png.file_name(n));
            let frame = image::open(&path).with_context(|| format!("cannot read the frame {}", path.display()))?;
            let (width, height) = tile_size((frame.width(), frame.height()));
            Ok((n, frame.resize_exact(width, height, image::imageops::FilterType::Triangle).to_rgba8()))
        })
        .collect::<Result<Vec<_>>>()?;
    let sheet_path = dir.join(CONTACT_SHEET);
    let sheet = contact_sheet(&frames);
    write_atomic(&sheet_path, |tmp| {
        sheet
            .save_with_format(tmp, image::ImageFormat::Png)
            .with_context(|| format!("cannot write {}", sheet_path.display()))
    })?;
    Ok(format!(
        "wrote {} ({} frames in {}) and {}\n",
        shot_path.display(),
        args.frames,
        frames_dir.display(),
        sheet_path.display()
    ))
}

/// The `lookdev render` command line that renders the turntable's frames.
pub fn render_command_line(shot: &Path, frames: u32, size: Option<(u32, u32)>, out: &Path) -> Vec<String> {
    let mut line: Vec<String> = vec!["lookdev".into(), "render".into(), "--shot".into(), shot.display().to_string()];
    line.extend(["--frames".into(), format!("0..{}", frames.saturating_sub(1))]);
    if let Some((width, height)) = size {
        line.extend(["--size".into(), format!("{width}x{height}")]);
    }
    line.extend(["--out".into(), out.display().to_string()]);
    line
}

/// What the shot names as its scene: a built-in scene's name, else the file's absolute path.
fn scene_reference(scene: &str) -> Result<String> {
    if builtin::by_name(scene).is_some() {
        return Ok(scene.to_string());
    }
    let path = std::fs::canonicalize(scene).with_context(|| format!("cannot read the scene {scene}"))?;
    Ok(path.display().to_string())
}

/// Make the output folder (its parent must exist); refuse a file.
fn make_folder(dir: &Path) -> Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        bail!("--out {} is a file, and the turntable writes a folder", dir.display());
    }
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("cannot write into {}: the folder {} does not exist", dir.display(), parent.display());
    }
    std::fs::create_dir(dir).with_context(|| format!("cannot create the folder {}", dir.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frames_render_through_the_command_lines_own_parser() {
        let line =
            render_command_line(Path::new("out/turntable.shot.ron"), 8, Some((128, 72)), Path::new("out/frames"));
        let cli = Cli::try_parse_from(&line).unwrap();
        let Some(Command::Render(render)) = cli.command else { panic!("{line:?} is not a render") };
        assert_eq!(render.frames, Some((0, 7)));
        assert_eq!(render.scene.size, Some((128, 72)));
        assert_eq!(render.shot.as_deref(), Some(Path::new("out/turntable.shot.ron")));
        assert_eq!(render.out, Path::new("out/frames"));
    }
}
