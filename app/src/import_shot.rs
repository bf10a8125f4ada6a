//! `lookdev import-shot FILE.gltf --out FILE.shot.ron`: a glTF camera animation as a
//! story-mode shot, so a cinematic made in Blender or Maya opens as camera keys the artist
//! can retime and re-focus.
//!
//! [`gltf_animation`] reads the motion (the camera's world pose composed down its parent
//! chain, STEP kept as hold keys, LINEAR kept as linear keys where they reproduce the world
//! motion, everything else baked at `--fps`; see its docs for the tolerances). Here it becomes
//! a [`Shot`]: one camera key per sample, `Constant` (hold) for STEP and `Linear` otherwise,
//! the camera's `yfov` on every key, its near and far planes on the track, no parameter
//! tracks and the default look.
//!
//! Times stay as they are in the file (the shot's timeline is the glTF's, so it stays in step
//! with anything else animated in the scene): the shot runs from 0 to the animation's last
//! key, and an animation that starts later holds its first pose until then, as glTF does. A
//! single-key animation gives a one-frame shot. The shot's scene is the glTF file relative
//! to the shot's folder (what `Shot::scene` holds), and the shot is named after the output
//! file. It is checked with [`Shot::validate`] and read back with [`Shot::parse`] before it
//! is written atomically (`files::write_atomic`, keeping a `.bak`), with the same text
//! `Session::save_shot_to` writes.
//!
//! [`gltf_animation`]: lookdev_renderer::scene::gltf_animation

use std::path::{Component, Path, PathBuf};

use anyhow::{Result, anyhow, bail};
use clap::Args;
use lookdev_renderer::scene::gltf_animation::{self, CameraAnimation, CameraAnimations, KeyInterpolation};
use lookdev_renderer::scene::{CameraId, pick_camera};

use crate::document::files;
use crate::timeline::curve::Interpolation;
use crate::timeline::shot::{CameraKey, Shot};

#[derive(Args, Debug)]
pub struct ImportShotArgs {
    /// The .gltf/.glb file with the camera animation.
    pub file: PathBuf,
    /// The animated camera: its name, `#N` (the file's camera N), `node:N` (the camera on
    /// node N) or a bare number (its position as `lookdev cameras` lists them); default:
    /// the only animated one.
    #[arg(long)]
    pub camera: Option<String>,
    /// The animation, by name or index (the file's order); default: the only one that moves
    /// the camera.
    #[arg(long)]
    pub animation: Option<String>,
    /// The shot file to write (.shot.ron).
    #[arg(long)]
    pub out: PathBuf,
    /// The shot's frame rate, which curves that linear keys cannot follow are baked at.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f32,
}

/// `lookdev import-shot`: writes the shot and returns the line to print.
pub fn import_shot_command(args: &ImportShotArgs) -> Result<String> {
    let out_name = args.out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let Some(stem) = out_name.strip_suffix(".shot.ron").filter(|s| !s.is_empty()) else {
        bail!("--out {} must end in .shot.ron", args.out.display());
    };
    if !(args.fps.is_finite() && (1.0..=240.0).contains(&args.fps)) {
        bail!("--fps {} must be from 1 to 240 frames per second", args.fps);
    }
    files::check_writable(&args.out)?;
    let file = args.file.display().to_string();
    let found = gltf_animation::camera_animations(&args.file, args.fps)?;
    let animation = select(&found, &file, args.camera.as_deref(), args.animation.as_deref())?;
    let scene = scene_reference(&args.file, &args.out);
    let shot = shot_from_animation(animation, stem, &scene, args.fps).map_err(|e| anyhow!("{file}: {e}"))?;
    let text = shot.to_ron_string();
    // What the shot reader will make of it: the same shot, or a bug here.
    let back = Shot::parse(&text, &args.out.display().to_string())
        .map_err(|e| anyhow!("{file}: the imported shot does not read back: {e}"))?;
    if !back.warnings.is_empty() {
        bail!("{file}: the imported shot reads back with warnings: {}", back.warnings.join("; "));
    }
    files::write_atomic(&args.out, text.as_bytes())?;
    for warning in &found.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    for skipped in &found.skipped {
        eprintln!("lookdev: warning: {}", skipped.error);
    }
    Ok(format!("{}\n", summary(animation, &shot, &args.out)))
}

/// The one line `import-shot` prints.
fn summary(animation: &CameraAnimation, shot: &Shot, out: &Path) -> String {
    let kind = match (animation.interpolation, animation.baked) {
        (KeyInterpolation::Step, _) => "hold keys".to_string(),
        (KeyInterpolation::Linear, None) => "linear keys".to_string(),
        (KeyInterpolation::Linear, Some(reason)) => format!(
            "linear keys baked at {} fps because of {}; within {:.3} mm and {:.3}° of the glTF motion",
            shot.frame_rate,
            reason.describe(),
            animation.max_error_m * 1000.0,
            animation.max_error_rad.to_degrees()
        ),
    };
    format!(
        "wrote {}: {} camera keys over {} s ({kind}) for camera {} \"{}\" from animation {} \"{}\"",
        out.display(),
        shot.camera.keys.len(),
        shot.duration_s,
        animation.camera_index,
        animation.camera_name,
        animation.animation_index,
        animation.animation_name
    )
}

/// Whether `selector` (a name, else an index) picks `(index, name)` among `all` (the
/// animations; cameras are picked with [`pick_camera`]).
fn picks(selector: &str, all: &[(usize, &str)], index: usize, name: &str) -> bool {
    if all.iter().any(|(_, n)| *n == selector) {
        name == selector
    } else {
        selector.trim().parse::<usize>().is_ok_and(|i| i == index)
    }
}

fn list(items: &[(usize, &str)]) -> String {
    items.iter().map(|(i, n)| format!("{i} \"{n}\"")).collect::<Vec<_>>().join(", ")
}

/// The one camera animation `--camera` and `--animation` (or their absence) pick, or an
/// error sentence naming the file that lists the choices.
pub fn select<'a>(
    found: &'a CameraAnimations,
    file: &str,
    camera: Option<&str>,
    animation: Option<&str>,
) -> Result<&'a CameraAnimation> {
    let cameras: Vec<(usize, &str)> = found.cameras.iter().enumerate().map(|(i, c)| (i, c.name.as_str())).collect();
    let picked = match camera {
        Some(c) if cameras.is_empty() => bail!("{file}: no camera \"{c}\": the file has no perspective cameras"),
        Some(c) => {
            let ids: Vec<&CameraId> = found.cameras.iter().collect();
            Some(pick_camera(c, &ids).map_err(|e| anyhow!("{file}: {e}"))?)
        }
        None => None,
    };
    let mut animations: Vec<(usize, &str)> = found
        .animations
        .iter()
        .map(|a| (a.animation_index, a.animation_name.as_str()))
        .chain(found.skipped.iter().map(|s| (s.animation_index, s.animation_name.as_str())))
        .collect();
    animations.sort_unstable();
    animations.dedup();
    let camera_ok = |index: usize| picked.is_none_or(|p| p == index);
    let animation_ok = |index: usize, name: &str| animation.is_none_or(|a| picks(a, &animations, index, name));
    let candidates: Vec<&CameraAnimation> = found
        .animations
        .iter()
        .filter(|a| camera_ok(a.camera_index) && animation_ok(a.animation_index, &a.animation_name))
        .collect();
    if candidates.is_empty() {
        return Err(no_match(found, file, (camera, picked, animation), &cameras, &animations));
    }
    let mut picked_cameras: Vec<(usize, &str)> =
        candidates.iter().map(|a| (a.camera_index, a.camera_name.as_str())).collect();
    picked_cameras.sort_unstable();
    picked_cameras.dedup();
    if picked_cameras.len() > 1 {
        bail!(
            "{file} has {} animated cameras; pick one with --camera NAME|INDEX: {}",
            picked_cameras.len(),
            list(&picked_cameras)
        );
    }
    if candidates.len() > 1 {
        let names: Vec<(usize, &str)> =
            candidates.iter().map(|a| (a.animation_index, a.animation_name.as_str())).collect();
        bail!(
            "{file}: camera \"{}\" is moved by {} animations; pick one with --animation NAME|INDEX: {}",
            picked_cameras[0].1,
            candidates.len(),
            list(&names)
        );
    }
    Ok(candidates[0])
}

/// Why no animation matched `--camera` / `--animation` (`wanted`: the camera as given and
/// its position in the list, the animation as given): a matching animation that could not
/// be read says why; else the one sentence that names what the file has.
fn no_match(
    found: &CameraAnimations,
    file: &str,
    wanted: (Option<&str>, Option<usize>, Option<&str>),
    cameras: &[(usize, &str)],
    animations: &[(usize, &str)],
) -> anyhow::Error {
    let (camera, picked, animation) = wanted;
    let camera_ok = |index: usize| picked.is_none_or(|p| p == index);
    let animation_ok = |index: usize, name: &str| animation.is_none_or(|a| picks(a, animations, index, name));
    // An animation that was meant but could not be read: say why.
    if let Some(skipped) =
        found.skipped.iter().find(|s| camera_ok(s.camera_index) && animation_ok(s.animation_index, &s.animation_name))
    {
        return anyhow!("{}", skipped.error);
    }
    let mut animated: Vec<(usize, &str)> =
        found.animations.iter().map(|a| (a.camera_index, a.camera_name.as_str())).collect();
    animated.sort_unstable();
    animated.dedup();
    match (camera, animation) {
        (_, Some(a)) if !animations.iter().any(|&(i, n)| picks(a, animations, i, n)) => {
            if animations.is_empty() {
                anyhow!("{file}: no animation \"{a}\": no animation in the file moves a camera")
            } else {
                anyhow!("{file}: no animation \"{a}\": the animations that move cameras are {}", list(animations))
            }
        }
        (Some(c), Some(a)) => anyhow!("{file}: animation \"{a}\" does not move camera \"{c}\""),
        (Some(c), None) if animated.is_empty() => {
            anyhow!("{file}: camera \"{c}\" is not animated, and no animation in the file moves a camera")
        }
        (Some(c), None) => {
            anyhow!("{file}: camera \"{c}\" is not animated; the animated cameras are {}", list(&animated))
        }
        (None, _) if cameras.is_empty() => {
            anyhow!("{file}: no animated camera: the file has no perspective cameras")
        }
        (None, _) => anyhow!(
            "{file}: no animated camera: no animation moves a camera node or any of its parents (the cameras are {})",
            list(cameras)
        ),
    }
}

/// The shot of one camera animation: `name`, on `scene` (a path relative to the shot's
/// folder), at `frame_rate`; checked with [`Shot::validate`].
pub fn shot_from_animation(animation: &CameraAnimation, name: &str, scene: &str, frame_rate: f32) -> Result<Shot> {
    let interpolation = match animation.interpolation {
        KeyInterpolation::Step => Interpolation::Constant,
        KeyInterpolation::Linear => Interpolation::Linear,
    };
    let last = animation.keys.last().map_or(0.0, |k| k.time_s);
    // A single key at 0 s still makes a shot: one frame long.
    let duration = if last > 0.0 { last } else { 1.0 / frame_rate };
    let mut shot = Shot::new(name, scene, duration, frame_rate);
    shot.camera.near_m = animation.near_m;
    shot.camera.far_m = animation.far_m;
    shot.camera.keys = animation
        .keys
        .iter()
        .map(|k| CameraKey {
            time_s: k.time_s,
            position: k.eye.into(),
            orientation: k.orientation.normalize().to_array(),
            fov_y_deg: k.fov_y_rad.to_degrees(),
            interpolation,
        })
        .collect();
    shot.normalize();
    let issues = shot.validate();
    if let Some(first) = issues.first() {
        let more = match issues.len() {
            1 => String::new(),
            n => format!(" (and {} more problems)", n - 1),
        };
        bail!(
            "animation \"{}\" of camera \"{}\" does not make a valid shot: {}{more}",
            animation.animation_name,
            animation.camera_name,
            first.message
        );
    }
    Ok(shot)
}

/// `gltf` as the shot at `shot` refers to it: relative to the shot's folder where the two
/// share more than the file system root, else absolute; `/`-separated.
pub fn scene_reference(gltf: &Path, shot: &Path) -> String {
    let absolute = |p: &Path| std::fs::canonicalize(p).or_else(|_| std::path::absolute(p)).unwrap_or(p.to_path_buf());
    let folder = match shot.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let target = absolute(gltf);
    let base = absolute(&folder);
    let t: Vec<Component> = target.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let shares_a_folder = t.iter().take(common).any(|c| matches!(c, Component::Normal(_)));
    if !shares_a_folder {
        return target.display().to_string();
    }
    let mut parts: Vec<String> = vec!["..".to_string(); b.len() - common];
    parts.extend(t[common..].iter().map(|c| c.as_os_str().to_string_lossy().into_owned()));
    parts.join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_references_are_relative_to_the_shot_folder() {
        let dir = crate::temp_dir("import-ref");
        std::fs::create_dir_all(dir.join("shots")).unwrap();
        std::fs::create_dir_all(dir.join("scenes")).unwrap();
        std::fs::write(dir.join("scenes/a.gltf"), "{}").unwrap();
        assert_eq!(scene_reference(&dir.join("scenes/a.gltf"), &dir.join("shots/a.shot.ron")), "../scenes/a.gltf");
        assert_eq!(scene_reference(&dir.join("scenes/a.gltf"), &dir.join("scenes/a.shot.ron")), "a.gltf");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
