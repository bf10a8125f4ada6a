//! The environment: what lights the scene besides its sun and lights, and what is seen
//! behind it. None (the talk's flat ambient colour, the default), the built-in procedural
//! sky (its sun where the frame's sun is, so the two agree), or an equirectangular HDRI
//! (`.hdr` or `.exr`) named by a path relative to the look file. Prefiltered on the GPU
//! when the source changes (passes/environment.rs); rotation and intensity are applied
//! when the maps are read, so editing them re-runs the lighting alone.

use serde::{Deserialize, Serialize};

use super::param::{Choice, ChoiceVariant, Stage, choice_field, look_section};

/// Where the ambient light (diffuse and specular) comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EnvironmentSource {
    /// The look's flat ambient colour (`lighting.ambient_color`), as the talk lights.
    #[default]
    Flat,
    /// lookdev's procedural sky, with its sun at the frame's sun.
    Sky,
    /// An equirectangular HDRI file (`environment.file`).
    Hdri,
}

impl Choice for EnvironmentSource {
    const ALL: &'static [EnvironmentSource] =
        &[EnvironmentSource::Flat, EnvironmentSource::Sky, EnvironmentSource::Hdri];
    const VARIANTS: &'static [ChoiceVariant] = &[
        ChoiceVariant {
            name: "Flat",
            label: "None (flat ambient)",
            help: "The talk's ambient light: the look's ambient colour from every direction",
        },
        ChoiceVariant {
            name: "Sky",
            label: "Procedural sky",
            help: "A built-in clear sky whose sun glow sits where the frame's sun is",
        },
        ChoiceVariant {
            name: "Hdri",
            label: "HDRI file",
            help: "An equirectangular panorama (.hdr or .exr), environment.file, relative to the look file",
        },
    ];
}
choice_field!(EnvironmentSource);

/// What is drawn where no geometry is, with an environment on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EnvironmentBackground {
    /// The environment itself, sharp.
    #[default]
    Sharp,
    /// The environment as a surface of roughness `environment.background_blur` reflects it.
    Blurred,
    /// The look's flat ambient colour (`lighting.ambient_color` x `ambient_intensity`).
    Flat,
}

impl Choice for EnvironmentBackground {
    const ALL: &'static [EnvironmentBackground] =
        &[EnvironmentBackground::Sharp, EnvironmentBackground::Blurred, EnvironmentBackground::Flat];
    const VARIANTS: &'static [ChoiceVariant] = &[
        ChoiceVariant { name: "Sharp", label: "Environment", help: "The environment, sharp" },
        ChoiceVariant {
            name: "Blurred",
            label: "Blurred environment",
            help: "The environment blurred as a surface of roughness environment.background_blur reflects it",
        },
        ChoiceVariant {
            name: "Flat",
            label: "Flat colour",
            help: "The look's ambient colour times its ambient intensity",
        },
    ];
}
choice_field!(EnvironmentBackground);

look_section! {
    /// Image-based lighting: the source, its rotation and intensity, and the background.
    pub struct EnvironmentSettings in "environment" {
        source: EnvironmentSource = SOURCE: ChoiceParam<EnvironmentSource> {
            label: "Environment",
            default: EnvironmentSource::Flat,
            keyable: false,
            stage: Stage::Lighting,
            help: "What lights the scene besides its sun and lights: the flat ambient colour, the procedural sky, or an HDRI file (prefiltered once per change)",
        },
        rotation_deg: f32 = ROTATION_DEG: FloatParam {
            label: "Rotation",
            unit: "°",
            min: -180.0,
            max: 180.0,
            default: 0.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Lighting,
            help: "Turns the HDRI about the vertical axis (counter-clockwise seen from above); applied as the maps are read, so it re-runs no prefilter. The sky follows the sun instead",
        },
        intensity_ev: f32 = INTENSITY_EV: FloatParam {
            label: "Intensity",
            unit: "EV",
            min: -10.0,
            max: 10.0,
            default: 0.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Lighting,
            help: "Brightness of the environment's light and background in stops: each +1 doubles it (0 = the file's radiance)",
        },
        background: EnvironmentBackground = BACKGROUND: ChoiceParam<EnvironmentBackground> {
            label: "Background",
            default: EnvironmentBackground::Sharp,
            keyable: false,
            stage: Stage::Lighting,
            help: "What is seen where no geometry is, with an environment on",
        },
        background_blur: f32 = BACKGROUND_BLUR: FloatParam {
            label: "Background blur",
            unit: "roughness",
            min: 0.0,
            max: 1.0,
            default: 0.5,
            logarithmic: false,
            keyable: true,
            stage: Stage::Lighting,
            help: "With the blurred background: the roughness whose reflection the background shows (0 sharp, 1 the widest lobe)",
        },
    }
    extra {
        /// The HDRI (`.hdr` or `.exr`) for [`EnvironmentSource::Hdri`]: relative to the look
        /// file (as saved), or absolute; empty for none.
        file: String = String::new(),
    }
}

impl EnvironmentSettings {
    /// Whether the environment replaces the flat ambient light.
    pub fn is_on(&self) -> bool {
        self.source != EnvironmentSource::Flat
    }

    /// The HDRI's path: `file` joined to the folder of the look file `look_path` (when
    /// the look came from a file and `file` is relative). None when the source is not an
    /// HDRI or no file is named.
    pub fn resolved_file(&self, look_path: Option<&std::path::Path>) -> Option<std::path::PathBuf> {
        if self.source != EnvironmentSource::Hdri {
            return None;
        }
        super::resolve_look_relative(&self.file, look_path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn the_file_is_relative_to_the_look() {
        let mut env = EnvironmentSettings { source: EnvironmentSource::Hdri, ..Default::default() };
        assert_eq!(env.resolved_file(Some(Path::new("looks/a.look.ron"))), None, "no file named");
        env.file = "hdri/studio.hdr".into();
        let resolved = env.resolved_file(Some(Path::new("looks/a.look.ron")));
        assert_eq!(resolved.as_deref(), Some(Path::new("looks/hdri/studio.hdr")));
        assert_eq!(env.resolved_file(None).as_deref(), Some(Path::new("hdri/studio.hdr")));
        env.file = "/abs/x.exr".into();
        assert_eq!(env.resolved_file(Some(Path::new("looks/a.look.ron"))).as_deref(), Some(Path::new("/abs/x.exr")));
        env.source = EnvironmentSource::Sky;
        assert_eq!(env.resolved_file(None), None, "only an HDRI has a file");
        assert!(env.is_on() && !EnvironmentSettings::default().is_on());
    }
}
