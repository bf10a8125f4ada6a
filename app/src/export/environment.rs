//! The look's environment in the game export (format version 5): its source, the HDRI's
//! path, rotation, intensity and background, and the diffuse irradiance as nine
//! spherical-harmonic coefficients, projected on the CPU by the renderer's own
//! [`sh::irradiance_of`] (the basis, order and normalisation of [`sh::basis`], as
//! docs/game-export.md states them for a runtime).
//!
//! What the coefficients hold: `E(n) = 2^intensity_ev × Σ_k c_k Y_k(n)` is the irradiance
//! at a world-space unit normal `n` (glTF's frame, Y up): the look's rotation is applied to
//! the coefficients, its intensity is not (it is `intensity_multiplier`, alongside). A
//! Lambertian surface of albedo `a` reflects `a E(n) / π`.
//!
//! - `Flat`: no coefficients; the look's `lighting.ambient_rgb` lights as before.
//! - `Sky`: the procedural sky ([`procedural_sky`], the shader's formula step for step)
//!   sampled into a [`SKY_WIDTH`] x [`SKY_HEIGHT`] panorama for the sun it follows: the
//!   frame's sun of the shot's scene in a shot or sequence export, the look's default sun
//!   in a look export (lookdev lights a scene without a sun or lights by it). The rotation
//!   turns no sky, as lookdev renders it.
//! - `Hdri`: the panorama read from the look's file ([`hdri::load`], its repairs reported
//!   as warnings); a file that cannot be read fails the export in one sentence that names
//!   it. The path is written relative to the export file's folder ([`relative_files`]).

use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use anyhow::{Result, bail};
use glam::Vec3;
use lookdev_renderer::LookSettings;
use lookdev_renderer::environment::{Panorama, hdri, sh};
use lookdev_renderer::reference::environment::procedural_sky;
use lookdev_renderer::settings::EnvironmentSource;
use serde::{Deserialize, Serialize};

use super::GameExport;

/// The sky's panorama the export projects: 256 x 128 texels (1.4° each, a tenth of the sun
/// glow's width).
pub const SKY_WIDTH: u32 = 256;
/// See [`SKY_WIDTH`].
pub const SKY_HEIGHT: u32 = 128;

/// A look's environment resolved for a runtime (format version 5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameEnvironment {
    /// `Flat` (the look's ambient colour), `Sky` (the procedural sky) or `Hdri` (a file).
    pub source: String,
    /// `Hdri`: the panorama (`.hdr` or `.exr`), relative to the export file's folder with
    /// `/` between folders (absolute where the two share no folder but the root); None for
    /// the other sources.
    pub file: Option<String>,
    /// Degrees counter-clockwise about +Y seen from above: what the file shows in direction
    /// `a` lights the world from `R_y(rotation_deg) a`. Turns only an HDRI; already applied
    /// to `irradiance_sh`.
    pub rotation_deg: f32,
    /// Brightness of the environment's light and background in stops (0 = the file's
    /// radiance); not applied to `irradiance_sh`.
    pub intensity_ev: f32,
    /// `2^intensity_ev`: what the environment's radiance and `irradiance_sh` are multiplied by.
    pub intensity_multiplier: f32,
    /// What is seen where no geometry is: `Sharp`, `Blurred` or `Flat` (the ambient colour).
    pub background: String,
    /// With `Blurred`: the roughness whose reflection the background shows, 0 to 1.
    pub background_blur: f32,
    /// `Sky`: the unit direction towards the sun the sky was computed for (None: no sun,
    /// the sky's glow straight up, as lookdev renders a scene with lights but no sun). None
    /// for the other sources.
    pub sky_sun_direction: Option<[f32; 3]>,
    /// `Sky` and `Hdri`: the irradiance's nine RGB coefficients `c_k` in the order of
    /// [`sh::basis`], world space, the rotation applied and the intensity not:
    /// `E(n) = intensity_multiplier × Σ_k c_k Y_k(n)`. None for `Flat`.
    pub irradiance_sh: Option<[[f32; 3]; 9]>,
}

impl GameEnvironment {
    /// The irradiance at world-space unit normal `n`, the intensity applied (None for `Flat`).
    pub fn irradiance(&self, n: Vec3) -> Option<Vec3> {
        Some(sh::eval(self.irradiance_sh.as_ref()?, n) * self.intensity_multiplier)
    }
}

/// The sky's irradiance SH for a sun towards `to_sun` (None: no sun), as [`GameEnvironment`]
/// holds it.
pub fn sky_irradiance(to_sun: Option<Vec3>) -> sh::Sh9 {
    let panorama = Panorama::from_fn(SKY_WIDTH, SKY_HEIGHT, |d| procedural_sky(d, to_sun).to_array());
    sh::irradiance_of(&panorama, 0.0)
}

/// The sun the look's sky follows in a look export: its default sun.
pub fn default_sky_sun(look: &LookSettings) -> Option<Vec3> {
    Some(look.lighting.default_sun().direction_to_sun)
}

/// The environment of `look` with the HDRI `hdri` (its path as the export writes it and its
/// panorama; None: the file as the look names it, and no coefficients), the sky lit by a
/// sun towards `sky_sun`.
pub fn game_environment(
    look: &LookSettings,
    sky_sun: Option<Vec3>,
    hdri: Option<(String, &Panorama)>,
) -> GameEnvironment {
    let env = &look.environment;
    let (file, sky_sun_direction, irradiance_sh) = match env.source {
        EnvironmentSource::Flat => (None, None, None),
        EnvironmentSource::Sky => {
            (None, sky_sun.map(|s| s.normalize_or(Vec3::Y).to_array()), Some(sky_irradiance(sky_sun)))
        }
        EnvironmentSource::Hdri => match hdri {
            Some((file, panorama)) => (Some(file), None, Some(sh::irradiance_of(panorama, env.rotation_deg))),
            None => ((!env.file.trim().is_empty()).then(|| env.file.trim().replace('\\', "/")), None, None),
        },
    };
    GameEnvironment {
        source: super::look::choice_name(env.source),
        file,
        rotation_deg: env.rotation_deg,
        intensity_ev: env.intensity_ev,
        intensity_multiplier: 2f32.powf(env.intensity_ev),
        background: super::look::choice_name(env.background),
        background_blur: env.background_blur,
        sky_sun_direction,
        irradiance_sh,
    }
}

/// Resolves looks' environments for an export: reads each HDRI once (however many cuts
/// name it) and keeps the readers' warnings.
#[derive(Default)]
pub struct EnvironmentResolver {
    panoramas: HashMap<PathBuf, Arc<Panorama>>,
    /// The HDRI reader's repairs, each a sentence that starts with the file.
    pub warnings: Vec<String>,
}

impl EnvironmentResolver {
    /// The environment of `look`, read from the file at `look_path` (None: not from a file;
    /// its HDRI path is then taken as it stands), the sky lit by a sun towards `sky_sun`.
    /// The HDRI's path is written absolute here; [`relative_files`] makes it relative to
    /// the export file. Fails, naming the file, when the HDRI cannot be read.
    pub fn resolve(
        &mut self,
        look: &LookSettings,
        look_path: Option<&Path>,
        sky_sun: Option<Vec3>,
    ) -> Result<GameEnvironment> {
        let env = &look.environment;
        if env.source != EnvironmentSource::Hdri {
            return Ok(game_environment(look, sky_sun, None));
        }
        let Some(path) = env.resolved_file(look_path) else {
            let look = look_path.map_or_else(|| "the look".to_string(), |p| p.display().to_string());
            bail!("{look}: the environment is an HDRI but it names no file (environment.file)");
        };
        let path = normalised(&path);
        let panorama = match self.panoramas.get(&path) {
            Some(panorama) => panorama.clone(),
            None => {
                let loaded = hdri::load(&path)?;
                self.warnings.extend(loaded.warnings);
                let panorama = Arc::new(loaded.panorama);
                self.panoramas.insert(path.clone(), panorama.clone());
                panorama
            }
        };
        Ok(game_environment(look, sky_sun, Some((slashed(&path), &panorama))))
    }
}

/// `path` absolute, its `.` and `..` components folded away (lexically, as a runtime
/// joining the export's folder and the written path would).
fn normalised(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for component in absolute.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push(component);
                }
            }
            other => out.push(other),
        }
    }
    out
}

fn slashed(path: &Path) -> String {
    path.to_string_lossy().replace('\\', "/")
}

/// `target` relative to the folder `dir` (`../hdri/studio.hdr`), both made absolute first;
/// `target` absolute when the two share nothing but the root (or a drive).
pub fn relative_path(target: &Path, dir: &Path) -> String {
    let (target, dir) = (normalised(target), normalised(dir));
    let (t, d): (Vec<Component>, Vec<Component>) = (target.components().collect(), dir.components().collect());
    let common = t.iter().zip(&d).take_while(|(a, b)| a == b).count();
    let shared_folder = t[..common].iter().any(|c| matches!(c, Component::Normal(_)));
    if !shared_folder {
        return slashed(&target);
    }
    let mut parts: Vec<String> = vec!["..".to_string(); d.len() - common];
    parts.extend(t[common..].iter().map(|c| c.as_os_str().to_string_lossy().into_owned()));
    parts.join("/")
}

/// Every HDRI path of `export` (its look's and each cut's) made relative to the folder of
/// the export file at `export_path`, as the export is written there.
pub fn relative_files(export: &mut GameExport, export_path: &Path) {
    let dir = normalised(export_path).parent().map(Path::to_path_buf).unwrap_or_default();
    let looks = std::iter::once(&mut export.look)
        .chain(export.sequences.iter_mut().flat_map(|s| s.cuts.iter_mut().map(|c| &mut c.look)));
    for look in looks {
        if let Some(file) = look.environment.as_mut().and_then(|e| e.file.as_mut()) {
            *file = relative_path(Path::new(file.as_str()), &dir);
        }
        if let Some(lut) = look.grading.creative_lut.as_mut() {
            lut.file = relative_path(Path::new(lut.file.as_str()), &dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::PI;

    use lookdev_renderer::settings::EnvironmentBackground;

    use super::*;
    use crate::export::{ExportArgs, export_command, from_ron_str};

    /// A look lit by the HDRI `file` (relative to the look), turned by `rotation_deg`.
    fn hdri_look(file: &str, rotation_deg: f32, intensity_ev: f32) -> LookSettings {
        let mut look = LookSettings::default();
        look.environment.source = EnvironmentSource::Hdri;
        look.environment.file = file.to_string();
        look.environment.rotation_deg = rotation_deg;
        look.environment.intensity_ev = intensity_ev;
        look.environment.background = EnvironmentBackground::Blurred;
        look.environment.background_blur = 0.25;
        look
    }

    /// `dir/looks/NAME.look.ron` lighting with `dir/hdri/NAME.hdr` (`panorama`), exported
    /// with `lookdev export --look` to `dir/exports/NAME.game.ron`; the export read back.
    fn export_hdri(dir: &Path, name: &str, panorama: &Panorama, rotation_deg: f32, intensity_ev: f32) -> GameExport {
        for folder in ["looks", "hdri", "exports"] {
            std::fs::create_dir_all(dir.join(folder)).unwrap();
        }
        std::fs::write(dir.join(format!("hdri/{name}.hdr")), hdri::encode_hdr(panorama)).unwrap();
        let look_path = dir.join(format!("looks/{name}.look.ron"));
        std::fs::write(
            &look_path,
            hdri_look(&format!("../hdri/{name}.hdr"), rotation_deg, intensity_ev).to_ron_string(),
        )
        .unwrap();
        let out = dir.join(format!("exports/{name}.game.ron"));
        export_command(&look_args(&look_path, &out)).unwrap();
        from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap()
    }

    fn look_args(look: &Path, out: &Path) -> ExportArgs {
        crate::export::tests::args(Some(look), None, None, out)
    }

    fn normals() -> Vec<Vec3> {
        vec![
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
            Vec3::new(0.3, 0.8, -0.5).normalize(),
            Vec3::new(-0.7, -0.2, 0.6).normalize(),
        ]
    }

    /// The exported coefficients are the renderer's irradiance SH of the panorama the HDRI
    /// file reads back as, the rotation applied and the intensity alongside; the path is
    /// relative to the export's folder and leads to the file.
    #[test]
    fn an_hdri_look_exports_the_renderers_irradiance_sh_and_a_relative_path() {
        let dir = crate::temp_dir("export-env-hdri");
        let studio = lookdev_renderer::environment::studio_panorama(64, 32);
        let export = export_hdri(&dir, "studio", &studio, 30.0, 1.5);
        assert_eq!(export.format_version, 5);
        let env = export.look.environment.as_ref().expect("a version-5 export has the environment");
        assert_eq!(env.source, "Hdri");
        assert_eq!(env.file.as_deref(), Some("../hdri/studio.hdr"));
        assert!(dir.join("exports").join(env.file.as_ref().unwrap()).is_file());
        assert_eq!((env.rotation_deg, env.intensity_ev, env.background.as_str()), (30.0, 1.5, "Blurred"));
        assert_eq!(env.background_blur, 0.25);
        assert!((env.intensity_multiplier - 2f32.powf(1.5)).abs() < 1e-6);
        assert_eq!(env.sky_sun_direction, None);
        // The same panorama as the renderer reads the file.
        let read = hdri::load(&dir.join("hdri/studio.hdr")).unwrap().panorama;
        let reference = sh::irradiance_of(&read, 30.0);
        let exported = env.irradiance_sh.expect("an HDRI has coefficients");
        for n in normals() {
            let (e, r) = (sh::eval(&exported, n), sh::eval(&reference, n));
            assert!(((e - r).abs() / r.abs().max(Vec3::splat(1e-3))).max_element() < 1e-4, "{n}: {e} vs {r}");
            let lit = env.irradiance(n).unwrap();
            assert!((lit - r * 2f32.powf(1.5)).abs().max_element() < 1e-4 * lit.max_element(), "{lit}");
        }
        // Unrotated, the coefficients differ: the rotation is in them.
        let unrotated = sh::irradiance_of(&read, 0.0);
        let n = Vec3::new(0.6, 0.5, 0.6).normalize();
        assert!((sh::eval(&unrotated, n) - sh::eval(&exported, n)).length() > 0.05 * sh::eval(&unrotated, n).length());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_uniform_radiance_1_environment_exports_irradiance_pi() {
        let dir = crate::temp_dir("export-env-uniform");
        let export = export_hdri(&dir, "white", &Panorama::uniform(64, 32, [1.0; 3]), 70.0, 0.0);
        let env = export.look.environment.unwrap();
        for n in normals() {
            let e = env.irradiance(n).unwrap();
            assert!(((e - Vec3::splat(PI)) / PI).abs().max_element() < 1e-3, "{n}: {e}");
        }
        // Band 0 alone: c_0 Y_0 = pi; nothing in the higher bands.
        let c = env.irradiance_sh.unwrap();
        assert!((c[0][0] * 0.282095 - PI).abs() < 1e-3 * PI, "{:?}", c[0]);
        assert!(c[1..].iter().flatten().all(|v| v.abs() < 1e-3 * c[0][0]), "{c:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The direction the exported SH is brightest towards, by its linear band (red):
    /// `(c_3, c_1, c_2)` are the x, y and z of the irradiance's gradient.
    fn bright_direction(env: &GameEnvironment) -> Vec3 {
        let c = env.irradiance_sh.unwrap();
        Vec3::new(c[3][0], c[1][0], c[2][0]).normalize()
    }

    #[test]
    fn rotation_90_turns_the_bright_direction_by_90_degrees() {
        let dir = crate::temp_dir("export-env-rotation");
        // A bright patch towards -Z (and a little up) in the file.
        let patch = Vec3::new(0.0, 0.3, -1.0).normalize();
        let p = Panorama::from_fn(64, 32, |d| if d.dot(patch) > 0.9 { [10.0; 3] } else { [0.1; 3] });
        let env_0 = export_hdri(&dir, "patch0", &p, 0.0, 0.0).look.environment.unwrap();
        let env_90 = export_hdri(&dir, "patch90", &p, 90.0, 0.0).look.environment.unwrap();
        let (at_0, at_90) = (bright_direction(&env_0), bright_direction(&env_90));
        assert!(at_0.angle_between(patch) < 3f32.to_radians(), "{at_0}");
        // +90° counter-clockwise from above: -Z turns to -X, the height stays.
        let turned = lookdev_renderer::environment::rotation(90.0) * patch;
        assert!(turned.x < -0.95 && (turned.y - patch.y).abs() < 1e-6, "{turned}");
        assert!(at_90.angle_between(turned) < 3f32.to_radians(), "{at_90} vs {turned}");
        let horizontal = |v: Vec3| Vec3::new(v.x, 0.0, v.z).normalize();
        let angle = horizontal(at_0).angle_between(horizontal(at_90)).to_degrees();
        assert!((angle - 90.0).abs() < 0.5, "{angle}°");
        assert!((at_0.y - at_90.y).abs() < 1e-3, "{at_0} {at_90}");
        // And the irradiance itself: the turned patch's side is lit, the old one no more.
        let (lit, old) = (env_90.irradiance(turned).unwrap().x, env_90.irradiance(patch).unwrap().x);
        assert!(lit > 2.0 * old, "{lit} vs {old}");
        assert!((lit - env_0.irradiance(patch).unwrap().x).abs() < 1e-3 * lit);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_missing_hdri_fails_the_export_naming_the_file() {
        let dir = crate::temp_dir("export-env-missing");
        let look_path = dir.join("a.look.ron");
        std::fs::write(&look_path, hdri_look("nowhere/gone.hdr", 0.0, 0.0).to_ron_string()).unwrap();
        let out = dir.join("a.game.ron");
        let err = format!("{:#}", export_command(&look_args(&look_path, &out)).unwrap_err());
        assert!(err.contains("gone.hdr: could not read the environment"), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!out.exists());
        std::fs::write(&look_path, hdri_look("", 0.0, 0.0).to_ron_string()).unwrap();
        let err = format!("{:#}", export_command(&look_args(&look_path, &out)).unwrap_err());
        assert!(err.contains("names no file"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn flat_and_sky_environments() {
        let flat = game_environment(&LookSettings::default(), None, None);
        assert_eq!((flat.source.as_str(), flat.file.as_ref(), flat.irradiance_sh), ("Flat", None, None));
        let mut look = LookSettings::default();
        look.environment.source = EnvironmentSource::Sky;
        look.environment.rotation_deg = 90.0;
        let sun = Vec3::new(0.4, 0.8, 0.3).normalize();
        let sky = EnvironmentResolver::default().resolve(&look, None, Some(sun)).unwrap();
        assert_eq!(sky.source, "Sky");
        assert!(Vec3::from(sky.sky_sun_direction.unwrap()).distance(sun) < 1e-6);
        // The sky's own irradiance: the sky panorama projected, the rotation not applied.
        let panorama = Panorama::from_fn(256, 128, |d| procedural_sky(d, Some(sun)).to_array());
        let reference = sh::irradiance_of(&panorama, 0.0);
        for n in normals() {
            let (e, r) = (sky.irradiance(n).unwrap(), sh::eval(&reference, n));
            assert!((e - r).abs().max_element() < 1e-4 * r.max_element(), "{n}: {e} vs {r}");
        }
        // Brighter from above than from below, and towards the sun than away from it.
        assert!(sky.irradiance(Vec3::Y).unwrap().z > 2.0 * sky.irradiance(Vec3::NEG_Y).unwrap().z);
        assert!(sky.irradiance(sun).unwrap().x > sky.irradiance(-Vec3::new(sun.x, -sun.y, sun.z)).unwrap().x);
    }

    /// Each cut's look carries its own environment: the sky follows the shot's scene's sun,
    /// an HDRI's path is relative to the export, the export's look is the first cut's.
    #[test]
    fn shot_and_sequence_exports_carry_each_looks_environment() {
        let dir = crate::temp_dir("export-env-sequence");
        let presets = crate::export::tests::workspace().join("presets");
        for file in ["story-dolly-rack-focus.shot.ron", "story-side-push.shot.ron", "story-sequence.sequence.ron"] {
            std::fs::copy(presets.join(file), dir.join(file)).unwrap();
        }
        let mut sky = LookSettings::load(&presets.join("story-closeup.look.ron")).unwrap();
        sky.environment.source = EnvironmentSource::Sky;
        std::fs::write(dir.join("story-closeup.look.ron"), sky.to_ron_string()).unwrap();
        std::fs::create_dir_all(dir.join("hdri")).unwrap();
        let studio = lookdev_renderer::environment::studio_panorama(32, 16);
        std::fs::write(dir.join("hdri/studio.hdr"), hdri::encode_hdr(&studio)).unwrap();
        let mut lit = LookSettings::load(&presets.join("warm-dusk.look.ron")).unwrap();
        lit.environment = hdri_look("hdri/studio.hdr", -45.0, 0.0).environment;
        std::fs::write(dir.join("warm-dusk.look.ron"), lit.to_ron_string()).unwrap();

        // The story room's own sun.
        let story_sun = Vec3::new(-0.75, 0.45, 0.2).normalize();
        let (shot, _) = crate::export::read_shot_export(&dir.join("story-dolly-rack-focus.shot.ron"), None).unwrap();
        let env = shot.look.environment.unwrap();
        assert_eq!(env.source, "Sky");
        assert!(Vec3::from(env.sky_sun_direction.unwrap()).distance(story_sun) < 1e-5, "{env:?}");
        assert_eq!(env.irradiance_sh, Some(sky_irradiance(Some(story_sun))));

        let out = dir.join("exports/story.game.ron");
        std::fs::create_dir_all(out.parent().unwrap()).unwrap();
        let args = ExportArgs {
            sequence: Some(dir.join("story-sequence.sequence.ron")),
            ..crate::export::tests::args(None, None, None, &out)
        };
        export_command(&args).unwrap();
        let export = from_ron_str(&std::fs::read_to_string(&out).unwrap(), "out").unwrap();
        let cuts = &export.sequences[0].cuts;
        let envs: Vec<&GameEnvironment> = cuts.iter().map(|c| c.look.environment.as_ref().unwrap()).collect();
        assert_eq!(envs.iter().map(|e| e.source.as_str()).collect::<Vec<_>>(), ["Sky", "Hdri", "Sky"]);
        assert_eq!(export.look.environment.as_ref(), Some(envs[0]));
        assert_eq!(envs[1].file.as_deref(), Some("../hdri/studio.hdr"));
        let read = hdri::load(&dir.join("hdri/studio.hdr")).unwrap().panorama;
        assert_eq!(envs[1].irradiance_sh, Some(sh::irradiance_of(&read, -45.0)));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn paths_are_relative_to_the_exports_folder() {
        let root = Path::new("/data/project");
        assert_eq!(relative_path(&root.join("hdri/a.hdr"), &root.join("exports")), "../hdri/a.hdr");
        assert_eq!(relative_path(&root.join("exports/a.hdr"), &root.join("exports")), "a.hdr");
        assert_eq!(relative_path(&root.join("x/../hdri/./a.hdr"), root), "hdri/a.hdr");
        assert_eq!(relative_path(Path::new("/elsewhere/a.hdr"), root), "/elsewhere/a.hdr");
    }
}
