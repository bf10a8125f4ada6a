//! Look volumes in the game export (`lookdev export --look FILE --volumes FILE`, format
//! version 4): what a runtime needs to blend the look at its camera exactly as lookdev does.
//!
//! 1. `global` holds every look parameter by path with its value, in the parameter's own
//!    unit (EV, metres, 0–1...): the blend starts from it.
//! 2. `volumes` holds each volume's shape, blend distance, weight and priority, in the order
//!    they apply (priority, lowest first; ties by name), and its overrides by path, in the
//!    same units.
//! 3. The rule (docs/game-export.md states it for a runtime): a volume's influence at the
//!    camera is `weight × f`, `f` = 1 inside the shape, `1 - d / blend_distance_m` at a
//!    distance `d` outside it (0 beyond, and 0 outside without a blend distance); each
//!    volume in order moves every parameter it overrides to `v × (1 - i) + v_volume × i`
//!    (colours per channel), or, for a switch, a whole number or a choice, to the volume's
//!    value when `i ≥ 0.5`. The runtime then derives its constants from the blended
//!    parameters with the formulas of the `look` section.
//! 4. [`blend_check`] samples lookdev's own blend ([`crate::volumes::blend`]) at camera
//!    positions, for a runtime to test its blend against (the shipped
//!    `presets/exports/story-volumes.blend-check.ron`, which `examples/game-reader` passes).

use std::collections::BTreeMap;

use glam::Vec3;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::ParamValue;
use serde::{Deserialize, Serialize};

use crate::volumes::{self, LookVolume, Shape, VolumeSet};

/// A parameter's value in the export: a number (blended), a whole number, a colour
/// (blended per channel), a switch or a choice's name (switched at influence 0.5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum GameValue {
    Number(f32),
    Whole(u32),
    Color([f32; 3]),
    Switch(bool),
    Choice(String),
}

impl GameValue {
    pub fn of(value: &ParamValue) -> GameValue {
        match value {
            ParamValue::Float(v) => GameValue::Number(*v),
            ParamValue::Float3(v) => GameValue::Color(*v),
            ParamValue::UInt(v) => GameValue::Whole(*v),
            ParamValue::Bool(v) => GameValue::Switch(*v),
            ParamValue::Choice(name) => GameValue::Choice(name.to_string()),
        }
    }
}

/// A volume's shape, world space, metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum GameShape {
    /// `rotation` is a unit quaternion (x, y, z, w) turning the box's axes into the world's.
    Box {
        center: [f32; 3],
        half_extents_m: [f32; 3],
        rotation: [f32; 4],
    },
    Sphere {
        center: [f32; 3],
        radius_m: f32,
    },
}

/// One volume.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameVolume {
    pub name: String,
    pub shape: GameShape,
    pub blend_distance_m: f32,
    pub weight: f32,
    pub priority: i32,
    pub overrides: BTreeMap<String, GameValue>,
}

/// The volumes section (format version 4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameVolumes {
    /// The scene they are placed in (informative).
    pub scene: String,
    /// Every look parameter by path: what the blend starts from.
    pub global: BTreeMap<String, GameValue>,
    /// In the order they apply.
    pub volumes: Vec<GameVolume>,
}

/// Every parameter of `look` by path.
pub fn parameters(look: &LookSettings) -> BTreeMap<String, GameValue> {
    LookSettings::params()
        .iter()
        .filter_map(|p| Some((p.path.to_string(), GameValue::of(&look.get(p.path)?))))
        .collect()
}

fn game_volume(v: &LookVolume) -> GameVolume {
    let shape = match v.shape {
        Shape::Box { center, half_extents_m, rotation } => {
            let q = glam::Quat::from_array(rotation).normalize().to_array();
            GameShape::Box { center, half_extents_m, rotation: q }
        }
        Shape::Sphere { center, radius_m } => GameShape::Sphere { center, radius_m },
    };
    let overrides = v
        .overrides
        .iter()
        .filter_map(|(path, value)| {
            let param = LookSettings::param(path)?;
            Some((path.clone(), GameValue::of(&param.clamp(&value.value_for(param)?))))
        })
        .collect();
    GameVolume {
        name: v.name.clone(),
        shape,
        blend_distance_m: v.blend_distance_m,
        weight: v.weight.clamp(0.0, 1.0),
        priority: v.priority,
        overrides,
    }
}

/// The volumes section for `set` over the global look `global`.
pub fn volumes_export(set: &VolumeSet, global: &LookSettings) -> GameVolumes {
    GameVolumes {
        scene: set.scene.clone(),
        global: parameters(global),
        volumes: volumes::apply_order(&set.volumes).into_iter().map(game_volume).collect(),
    }
}

/// lookdev's blended look at one camera position: every parameter some volume overrides, by
/// path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlendSample {
    pub eye: [f32; 3],
    pub look: BTreeMap<String, GameValue>,
}

/// A check file for a runtime's blend: `count` camera positions spread over the volumes'
/// reach (a fixed pseudo-random sequence, so the file is stable), each with lookdev's
/// blended look there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlendCheck {
    pub samples: Vec<BlendSample>,
}

/// [`BlendCheck`] of `set` over `global` at `count` positions: around each volume in turn,
/// anywhere within 1.2 times its shape's and blend band's reach of its centre (inside, in
/// the band, beyond it, and where volumes overlap), from a fixed pseudo-random sequence so
/// the file is stable.
pub fn blend_check(set: &VolumeSet, global: &LookSettings, count: usize) -> BlendCheck {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        // SplitMix64: the same positions on every machine; a float in [-1, 1).
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    };
    // Only what some volume overrides: every other parameter is the global one everywhere.
    let overridden: std::collections::BTreeSet<&String> = set.volumes.iter().flat_map(|v| v.overrides.keys()).collect();
    let samples = (0..count)
        .map(|k| {
            let eye = match set.volumes.get(k % set.volumes.len().max(1)) {
                Some(v) => v.shape.center() + Vec3::new(next(), next(), next()) * reach_m(v) * 1.2,
                None => Vec3::new(next(), next(), next()),
            };
            let mut look = parameters(&volumes::blend(global, &set.volumes, eye));
            look.retain(|path, _| overridden.contains(path));
            BlendSample { eye: eye.to_array(), look }
        })
        .collect();
    BlendCheck { samples }
}

/// How far from its centre a volume reaches: its shape's extent and its blend distance.
fn reach_m(v: &LookVolume) -> Vec3 {
    let size = match v.shape {
        Shape::Box { half_extents_m, .. } => Vec3::splat(Vec3::from(half_extents_m).length()),
        Shape::Sphere { radius_m, .. } => Vec3::splat(radius_m),
    };
    size + v.blend_distance_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::{from_ron_str, look_export, to_ron_string};

    fn story() -> VolumeSet {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story.volumes.ron");
        VolumeSet::read(&path).unwrap().value
    }

    #[test]
    fn the_volumes_round_trip_in_priority_order_with_every_global_parameter() {
        let mut export = look_export(&LookSettings::default(), "default");
        export.volumes = Some(volumes_export(&story(), &LookSettings::default()));
        let back = from_ron_str(&to_ron_string(&export), "v.game.ron").unwrap();
        assert_eq!(back, export);
        let section = back.volumes.unwrap();
        assert_eq!(
            section.volumes.iter().map(|v| v.name.as_str()).collect::<Vec<_>>(),
            ["warm corner", "cold doorway"]
        );
        assert_eq!(section.global.len(), LookSettings::params().len());
        assert_eq!(section.volumes[1].overrides["grading.temperature"], GameValue::Number(-35.0));
    }

    /// The check file a runtime tests its blend against: lookdev's blend at 1,000 positions
    /// (re-bless with LOOKDEV_BLESS=1 when the presets change).
    #[test]
    fn the_shipped_blend_check_is_lookdevs_blend() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/exports/story-volumes.blend-check.ron");
        let check = blend_check(&story(), &LookSettings::default(), 1000);
        let mut global = parameters(&LookSettings::default());
        global.retain(|path, _| check.samples[0].look.contains_key(path));
        let inside = check.samples.iter().filter(|s| s.look != global).count();
        assert!(
            inside > 200 && inside < 900,
            "the positions reach in and out of the volumes ({inside} of 1000 blended)"
        );
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        let text = ron::ser::to_string_pretty(&check, config).unwrap() + "\n";
        if std::env::var_os("LOOKDEV_BLESS").is_some_and(|v| v == "1") {
            std::fs::write(&path, &text).unwrap();
        }
        assert!(
            std::fs::read_to_string(&path).ok() == Some(text),
            "{} is stale: re-bless with LOOKDEV_BLESS=1",
            path.display()
        );
    }
}
