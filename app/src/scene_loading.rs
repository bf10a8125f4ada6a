//! Loading a scene by what the user typed: a built-in scene's name (`story`, `game`), a
//! glTF file, or several of them joined by [`scene::SCENE_SEPARATOR`]. The command line, the
//! editor and the shot export all load scenes here; the glTF reader's warnings go to stderr.

use std::path::Path;

use anyhow::{Result, bail};
use lookdev_renderer::{Scene, scene};

/// A built-in scene by name, or a glTF file.
pub fn load_scene(name_or_path: &str) -> Result<Scene> {
    Ok(load_scene_timed(name_or_path)?.0)
}

/// [`load_scene`] and how long it took (reading, parsing and decoding images), seconds.
/// Several parts joined by [`scene::SCENE_SEPARATOR`] (`a.gltf + b.gltf`, what repeated
/// `--scene` options and the editor's Add give) load into one scene, in order.
pub fn load_scene_timed(name_or_path: &str) -> Result<(Scene, f64)> {
    let start = std::time::Instant::now();
    let mut parts = name_or_path.split(scene::SCENE_SEPARATOR).map(str::trim);
    let mut scene = load_one_scene(parts.next().unwrap_or_default())?;
    for part in parts {
        scene.merge(load_one_scene(part)?);
    }
    Ok((scene, start.elapsed().as_secs_f64()))
}

fn load_one_scene(name_or_path: &str) -> Result<Scene> {
    if let Some(scene) = scene::builtin::by_name(name_or_path) {
        return Ok(scene);
    }
    let path = Path::new(name_or_path);
    let is_gltf = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"));
    if !is_gltf && !path.exists() {
        bail!("unknown scene \"{name_or_path}\": use game, story, or a .gltf/.glb file");
    }
    let scene = scene::gltf_import::load(path)?;
    for warning in &scene.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    Ok(scene)
}
