//! Look volumes (`*.volumes.ron`): places in a scene that change the look as the camera
//! enters them, as Unreal's post-process volumes and HDRP's local volumes do.
//!
//! 1. A volume is a shape (a box: centre, half extents and a rotation; or a sphere: centre
//!    and radius), a blend distance in metres outside the shape, a weight 0–1, a priority
//!    and a partial look: only the parameters it overrides, by path.
//! 2. Its influence at a camera position is `weight × f`, `f` = 1 inside the shape, falling
//!    linearly to 0 over the blend distance outside it (the distance to the box's surface,
//!    or to the sphere's) ([`LookVolume::influence`]).
//! 3. [`blend`] starts from the global look and applies the volumes in priority order
//!    (lowest first, ties by name), each moving every parameter it overrides towards its
//!    value by its influence: `v + (v_volume - v) × influence` for numbers (colours per
//!    channel); booleans, integers and choices switch at influence ≥ 0.5. A pure function:
//!    the editor, the command line and the game reader blend alike.
//! 4. Volumes belong to one scene's space; a look stays reusable across scenes. The file is
//!    versioned and read by the shots' rules ([`crate::timeline::versioned`]): typos name the
//!    nearest field at file:line:column, and every bad value (a negative blend distance, a
//!    parameter path that does not exist, a value out of its range) is one sentence.

use std::collections::BTreeMap;
use std::path::Path;

use glam::{Quat, Vec3};
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::file::{Loaded, SettingsError, nearest, read_text_file};
use lookdev_renderer::settings::{ParamDesc, ParamKind, ParamValue, RangeIssue};
use serde::{Deserialize, Serialize};

use crate::timeline::versioned;

/// The volumes-file format version this build reads and writes.
pub const VOLUMES_VERSION: u32 = 1;

/// How deep a volumes file's brackets nest: the file, its list, a volume, its shape or its
/// overrides, a value's tuple.
pub const VOLUMES_NESTING: usize = 5;

const VOLUMES_FORMAT: versioned::Format = versioned::Format {
    kind: "volumes",
    version: VOLUMES_VERSION,
    nesting: VOLUMES_NESTING,
    section_of: |name| match name {
        "LookVolume" => Some("volume"),
        "Shape" => Some("shape"),
        _ => None,
    },
};

fn version_one() -> u32 {
    1
}

fn one() -> f32 {
    1.0
}

fn identity() -> [f32; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

/// A scene's look volumes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VolumeSet {
    #[serde(default = "version_one")]
    pub version: u32,
    /// The scene the volumes are placed in (`story`, `game` or a glTF path).
    #[serde(default)]
    pub scene: String,
    #[serde(default)]
    pub volumes: Vec<LookVolume>,
}

/// One volume.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LookVolume {
    pub name: String,
    pub shape: Shape,
    /// How far outside the shape its influence fades to nothing, metres.
    #[serde(default)]
    pub blend_distance_m: f32,
    /// Its influence inside the shape, 0–1.
    #[serde(default = "one")]
    pub weight: f32,
    /// Higher priorities apply later, over lower ones.
    #[serde(default)]
    pub priority: i32,
    /// The parameters it overrides, by path, and their values.
    #[serde(default)]
    pub overrides: BTreeMap<String, Override>,
}

/// A volume's shape, in world space (metres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    Box {
        center: [f32; 3],
        half_extents_m: [f32; 3],
        /// The box's rotation, a quaternion (x, y, z, w).
        #[serde(default = "identity")]
        rotation: [f32; 4],
    },
    Sphere {
        center: [f32; 3],
        radius_m: f32,
    },
}

/// An overridden value as the file writes it: a number, a colour, a switch or a choice's
/// name; typed by the parameter it overrides ([`Override::value_for`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Override {
    Float(f32),
    Float3([f32; 3]),
    Bool(bool),
    Name(String),
}

impl Override {
    /// The value as parameter `param` holds it, None when it is of another type.
    pub fn value_for(&self, param: &ParamDesc) -> Option<ParamValue> {
        match (param.kind, self) {
            (ParamKind::Float { .. }, Override::Float(v)) => Some(ParamValue::Float(*v)),
            (ParamKind::Float3 { .. }, Override::Float3(v)) => Some(ParamValue::Float3(*v)),
            (ParamKind::UInt { .. }, Override::Float(v)) if *v >= 0.0 && v.fract() == 0.0 => {
                Some(ParamValue::UInt(*v as u32))
            }
            (ParamKind::Bool { .. }, Override::Bool(v)) => Some(ParamValue::Bool(*v)),
            (ParamKind::Choice { variants, .. }, Override::Name(name)) => {
                variants.iter().find(|v| v.name == name).map(|v| ParamValue::Choice(v.name))
            }
            _ => None,
        }
    }

    /// `value` as the file writes it.
    pub fn of(value: &ParamValue) -> Override {
        match value {
            ParamValue::Float(v) => Override::Float(*v),
            ParamValue::Float3(v) => Override::Float3(*v),
            ParamValue::UInt(v) => Override::Float(*v as f32),
            ParamValue::Bool(v) => Override::Bool(*v),
            ParamValue::Choice(name) => Override::Name(name.to_string()),
        }
    }
}

impl Shape {
    pub fn center(&self) -> Vec3 {
        match self {
            Shape::Box { center, .. } | Shape::Sphere { center, .. } => Vec3::from(*center),
        }
    }

    /// The distance from `p` to the shape, metres (0 inside).
    pub fn distance_m(&self, p: Vec3) -> f32 {
        match *self {
            Shape::Box { center, half_extents_m, rotation } => {
                let local = Quat::from_array(rotation).normalize().inverse() * (p - Vec3::from(center));
                let outside = local.abs() - Vec3::from(half_extents_m);
                outside.max(Vec3::ZERO).length()
            }
            Shape::Sphere { center, radius_m } => ((p - Vec3::from(center)).length() - radius_m).max(0.0),
        }
    }
}

impl LookVolume {
    /// Its influence at `p`: the weight inside the shape, falling linearly to 0 over the
    /// blend distance outside it.
    pub fn influence(&self, p: Vec3) -> f32 {
        let d = self.shape.distance_m(p);
        let f = if d <= 0.0 {
            1.0
        } else if self.blend_distance_m > 0.0 {
            (1.0 - d / self.blend_distance_m).max(0.0)
        } else {
            0.0
        };
        self.weight.clamp(0.0, 1.0) * f
    }

    /// Each bad value, one sentence each (paths `volumes[i].…`).
    fn check(&self, i: usize, issues: &mut Vec<RangeIssue>) {
        let at = |field: &str| format!("volumes[{i}].{field}");
        let name = &self.name;
        if !(self.blend_distance_m >= 0.0 && self.blend_distance_m.is_finite()) {
            issues.push(RangeIssue::new(
                &at("blend_distance_m"),
                format!("volume \"{name}\": blend_distance_m = {} must be 0 or more metres", self.blend_distance_m),
            ));
        }
        if !(0.0..=1.0).contains(&self.weight) {
            issues.push(RangeIssue::new(
                &at("weight"),
                format!("volume \"{name}\": weight = {} must be from 0 to 1", self.weight),
            ));
        }
        let size_ok = match self.shape {
            Shape::Box { half_extents_m, .. } => half_extents_m.iter().all(|h| *h > 0.0 && h.is_finite()),
            Shape::Sphere { radius_m, .. } => radius_m > 0.0 && radius_m.is_finite(),
        };
        if !size_ok {
            issues.push(RangeIssue::new(
                &at("shape"),
                format!("volume \"{name}\": the shape's size must be more than 0 metres"),
            ));
        }
        for (path, value) in &self.overrides {
            check_override(name, path, value, &at("overrides"), issues);
        }
    }
}

/// One override's path and value against the look's parameters.
fn check_override(volume: &str, path: &str, value: &Override, at: &str, issues: &mut Vec<RangeIssue>) {
    let Some(param) = LookSettings::param(path) else {
        let paths = LookSettings::params().iter().map(|p| p.path);
        let near = nearest(path, paths).map(|p| format!(" (did you mean \"{p}\"?)")).unwrap_or_default();
        issues.push(RangeIssue::new(
            at,
            format!("volume \"{volume}\" overrides \"{path}\", which is not a look parameter{near}"),
        ));
        return;
    };
    match value.value_for(param) {
        None => issues.push(RangeIssue::new(
            at,
            format!(
                "volume \"{volume}\": {path} = {value:?} is not a value of that parameter ({})",
                param.range_text()
            ),
        )),
        Some(v) if !param.contains(&v) => issues.push(RangeIssue::new(
            at,
            format!("volume \"{volume}\": {path} = {v} is out of its range {}", param.range_text()),
        )),
        Some(_) => {}
    }
}

impl VolumeSet {
    /// Every value out of range or unknown, one issue each; names must be unique.
    pub fn validate(&self) -> Vec<RangeIssue> {
        let mut issues = Vec::new();
        for (i, volume) in self.volumes.iter().enumerate() {
            volume.check(i, &mut issues);
            if self.volumes[..i].iter().any(|v| v.name == volume.name) {
                issues.push(RangeIssue::new(
                    &format!("volumes[{i}].name"),
                    format!("two volumes are named \"{}\": names must be unique", volume.name),
                ));
            }
        }
        issues
    }

    /// Read a volumes file's text (`file_label` names it in messages); a volume missing an
    /// optional field gets its default, with a warning naming it.
    pub fn parse(text: &str, file_label: &str) -> Result<Loaded<VolumeSet>, SettingsError> {
        let mut set: VolumeSet = versioned::parse(text, file_label, &VOLUMES_FORMAT, VolumeSet::validate)?;
        set.version = VOLUMES_VERSION;
        let present = lookdev_renderer::settings::ron_scan::value_positions(text);
        let mut warnings = Vec::new();
        for (i, v) in set.volumes.iter().enumerate() {
            for (field, default) in [("blend_distance_m", "0 m"), ("weight", "1"), ("priority", "0")] {
                if !present.contains(&format!("volumes[{i}].{field}")) {
                    warnings.push(format!(
                        "{file_label}: `volumes[{i}].{field}` (\"{}\") is missing; it takes its default {default}",
                        v.name
                    ));
                }
            }
        }
        Ok(Loaded { value: set, warnings, migrated_from: None })
    }

    pub fn read(path: &Path) -> Result<Loaded<VolumeSet>, SettingsError> {
        let text = read_text_file(path)?;
        VolumeSet::parse(&text, &path.display().to_string())
    }

    /// Pretty RON that [`VolumeSet::parse`] reads back equal.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(4);
        let mut s = ron::ser::to_string_pretty(self, config).expect("volumes always serialise");
        s.push('\n');
        s
    }

    pub fn volume(&self, name: &str) -> Option<&LookVolume> {
        self.volumes.iter().find(|v| v.name == name)
    }
}

/// The volumes' shapes as the renderer's `volumes` debug view draws them (in list order, so
/// the view's colours follow the Scene tab's rows).
pub fn render_shapes(volumes: &[LookVolume]) -> Vec<lookdev_renderer::VolumeShape> {
    use lookdev_renderer::VolumeShape;
    volumes
        .iter()
        .map(|v| match v.shape {
            Shape::Box { center, half_extents_m, rotation } => VolumeShape::oriented_box(
                Vec3::from(center),
                Vec3::from(half_extents_m),
                Quat::from_array(rotation),
                v.blend_distance_m,
            ),
            Shape::Sphere { center, radius_m } => VolumeShape::sphere(Vec3::from(center), radius_m, v.blend_distance_m),
        })
        .collect()
}

/// The volumes in the order they apply: priority, lowest first; ties by name.
pub fn apply_order(volumes: &[LookVolume]) -> Vec<&LookVolume> {
    let mut order: Vec<&LookVolume> = volumes.iter().collect();
    order.sort_by(|a, b| a.priority.cmp(&b.priority).then_with(|| a.name.cmp(&b.name)));
    order
}

/// `c + (t - c) × f`, written `c × (1 - f) + t × f` so that it is `t` exactly at `f` = 1
/// (the game reader computes it the same way).
pub fn lerp(c: f32, t: f32, f: f32) -> f32 {
    c * (1.0 - f) + t * f
}

/// `current` moved towards `target` by `influence` (numbers, per channel), or switched to
/// it at influence ≥ 0.5 (booleans, integers, choices).
pub fn mix(current: &ParamValue, target: &ParamValue, influence: f32) -> ParamValue {
    match (current, target) {
        (ParamValue::Float(c), ParamValue::Float(t)) => ParamValue::Float(lerp(*c, *t, influence)),
        (ParamValue::Float3(c), ParamValue::Float3(t)) => {
            ParamValue::Float3(std::array::from_fn(|i| lerp(c[i], t[i], influence)))
        }
        _ if influence >= 0.5 => *target,
        _ => *current,
    }
}

/// `look` with every parameter `volume` overrides set to its value (the volume at full
/// influence): what the Look tab shows while the volume is selected.
pub fn with_overrides(look: &LookSettings, volume: &LookVolume) -> LookSettings {
    let mut look = look.clone();
    for (path, value) in &volume.overrides {
        if let Some(param) = LookSettings::param(path)
            && let Some(v) = value.value_for(param)
        {
            look.set(path, &param.clamp(&v));
        }
    }
    look
}

/// `volumes` with the weights a shot keys at this moment (`keyed`: the shot sample's keyed
/// values, `volumes.NAME.weight` among them) in place of their own.
pub fn with_keyed_weights(volumes: &[LookVolume], keyed: &[(String, f32)]) -> Vec<LookVolume> {
    let mut volumes = volumes.to_vec();
    for (path, weight) in keyed {
        if let Some(name) = crate::timeline::shot::volume_weight_track(path)
            && let Some(v) = volumes.iter_mut().find(|v| v.name == name)
        {
            v.weight = weight.clamp(0.0, 1.0);
        }
    }
    volumes
}

/// The look at camera position `position`: the global look with every volume applied by
/// its influence there, in priority order.
pub fn blend(global: &LookSettings, volumes: &[LookVolume], position: Vec3) -> LookSettings {
    let mut look = global.clone();
    for volume in apply_order(volumes) {
        let influence = volume.influence(position);
        if influence <= 0.0 {
            continue;
        }
        for (path, value) in &volume.overrides {
            let (Some(param), Some(current)) = (LookSettings::param(path), look.get(path)) else { continue };
            let Some(target) = value.value_for(param) else { continue };
            look.set(path, &param.clamp(&mix(&current, &target, influence)));
        }
    }
    look
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sphere(name: &str, center: [f32; 3], radius_m: f32, blend_m: f32) -> LookVolume {
        LookVolume {
            name: name.into(),
            shape: Shape::Sphere { center, radius_m },
            blend_distance_m: blend_m,
            weight: 1.0,
            priority: 0,
            overrides: BTreeMap::from([("tonemap.exposure_ev".to_string(), Override::Float(2.0))]),
        }
    }

    #[test]
    fn influence_is_the_weight_inside_and_falls_linearly_over_the_blend_distance() {
        let mut v = sphere("a", [0.0, 0.0, 0.0], 1.0, 2.0);
        assert_eq!(v.influence(Vec3::ZERO), 1.0);
        assert_eq!(v.influence(Vec3::new(2.0, 0.0, 0.0)), 0.5, "1 m out of 2 m of blend");
        assert_eq!(v.influence(Vec3::new(3.5, 0.0, 0.0)), 0.0);
        v.weight = 0.4;
        assert!((v.influence(Vec3::new(2.0, 0.0, 0.0)) - 0.2).abs() < 1e-6);
        v.blend_distance_m = 0.0;
        assert_eq!(v.influence(Vec3::new(1.01, 0.0, 0.0)), 0.0, "no blend: a hard edge");
        let boxed = LookVolume {
            shape: Shape::Box {
                center: [0.0; 3],
                half_extents_m: [2.0, 1.0, 1.0],
                rotation: Quat::from_rotation_y(std::f32::consts::FRAC_PI_2).to_array(),
            },
            blend_distance_m: 1.0,
            ..sphere("b", [0.0; 3], 1.0, 1.0)
        };
        // Turned a quarter about y, the box's long side lies along z.
        assert_eq!(boxed.influence(Vec3::new(0.0, 0.0, 1.9)), 1.0);
        assert!((boxed.influence(Vec3::new(1.5, 0.0, 0.0)) - 0.5).abs() < 1e-5, "0.5 m past the short side");
    }

    #[test]
    fn volumes_apply_in_priority_order_numbers_blend_and_switches_flip_at_a_half() {
        let global = LookSettings::default();
        let mut low = sphere("low", [0.0; 3], 1.0, 2.0);
        low.overrides.insert("ssao.enabled".into(), Override::Bool(false));
        low.overrides.insert("tonemap.operator".into(), Override::Name("Reinhard".into()));
        let mut high = sphere("high", [0.0; 3], 1.0, 0.0);
        high.priority = 1;
        high.overrides.insert("tonemap.exposure_ev".into(), Override::Float(-1.0));
        let volumes = [high.clone(), low.clone()];
        let inside = blend(&global, &volumes, Vec3::ZERO);
        assert_eq!(inside.tonemap.exposure_ev, -1.0, "the higher priority applies last");
        assert!(!inside.ssao.enabled);
        // Half a blend out: only the low one reaches, at 0.5; the switch flips.
        let at = blend(&global, &volumes, Vec3::new(2.0, 0.0, 0.0));
        assert!(
            (at.tonemap.exposure_ev - (global.tonemap.exposure_ev + (2.0 - global.tonemap.exposure_ev) * 0.5)).abs()
                < 1e-6
        );
        assert!(!at.ssao.enabled, "at influence 0.5 a switch takes the volume's value");
        let less = blend(&global, &volumes, Vec3::new(2.2, 0.0, 0.0));
        assert_eq!(less.ssao.enabled, global.ssao.enabled, "below 0.5 it keeps the global one");
        assert_eq!(less.tonemap.operator, global.tonemap.operator);
    }

    #[test]
    fn bad_volume_files_get_one_sentence_each_at_their_place() {
        let text = r#"(
    version: 1,
    scene: "story",
    volumes: [
        (
            name: "cave",
            shape: Sphere(center: (0.0, 0.0, 0.0), radius_m: 2.0),
            blend_distance_m: -1.0,
            overrides: {
                "tonemap.exposure": 1.0,
                "ssao.strength": 99.0,
            },
        ),
    ],
)"#;
        let Err(SettingsError::Invalid { issues }) = VolumeSet::parse(text, "s.volumes.ron") else {
            panic!("the values are refused")
        };
        let err: String = issues.iter().map(|i| format!("{i}\n")).collect();
        assert_eq!(issues.len(), 3, "{err}");
        assert!(
            err.contains("s.volumes.ron:8:31: volume \"cave\": blend_distance_m = -1 must be 0 or more metres"),
            "{err}"
        );
        assert!(
            err.contains("\"tonemap.exposure\", which is not a look parameter (did you mean \"tonemap.exposure_ev\"?)"),
            "{err}"
        );
        assert!(err.contains("ssao.strength = 99 is out of its range"), "{err}");
        assert!(err.contains("s.volumes.ron:"), "{err}");
        let typo = text.replace("blend_distance_m", "blend_distanse_m");
        let err = VolumeSet::parse(&typo, "s.volumes.ron").unwrap_err().to_string();
        assert!(err.contains("s.volumes.ron:8:") && err.contains("blend_distance_m"), "{err}");
    }

    #[test]
    fn a_missing_field_is_its_default_with_a_warning() {
        let text = r#"(version: 1, scene: "story", volumes: [(name: "a", shape: Sphere(center: (0.0, 0.0, 0.0), radius_m: 1.0), weight: 0.5)])"#;
        let loaded = VolumeSet::parse(text, "a.volumes.ron").unwrap();
        assert_eq!(loaded.value.volumes[0].blend_distance_m, 0.0);
        assert_eq!(
            loaded.warnings,
            [
                "a.volumes.ron: `volumes[0].blend_distance_m` (\"a\") is missing; it takes its default 0 m",
                "a.volumes.ron: `volumes[0].priority` (\"a\") is missing; it takes its default 0"
            ]
        );
    }

    #[test]
    fn a_volume_set_round_trips() {
        let mut set =
            VolumeSet { version: 1, scene: "story".into(), volumes: vec![sphere("a", [1.0, 2.0, 3.0], 1.5, 0.5)] };
        set.volumes[0].overrides.insert("lighting.ambient_color".into(), Override::Float3([0.2, 0.3, 0.4]));
        set.volumes[0].overrides.insert("ssao.sample_count".into(), Override::Float(8.0));
        let back = VolumeSet::parse(&set.to_ron_string(), "x.volumes.ron").unwrap().value;
        assert_eq!(back, set);
    }

    #[test]
    fn the_shipped_story_volumes_read_and_blend_where_they_stand() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story.volumes.ron");
        let set = VolumeSet::read(&path).unwrap().value;
        assert_eq!(set.scene, "story");
        let global = LookSettings::default();
        let corner = blend(&global, &set.volumes, Vec3::new(-2.0, 1.2, -2.0));
        assert_eq!(corner.grading.temperature, 40.0, "inside the warm corner");
        let door = blend(&global, &set.volumes, Vec3::new(2.8, 2.3, 2.8));
        assert!(
            door.grading.temperature < -20.0 && door.tonemap.exposure_ev < 0.0,
            "the default camera stands in the doorway"
        );
        assert_eq!(
            blend(&global, &set.volumes, Vec3::new(0.6, 1.0, 0.2)),
            global,
            "the middle of the room is the global look"
        );
    }

    #[test]
    fn a_shot_keys_a_volumes_weight_over_its_time() {
        use crate::timeline::shot::{Shot, volume_weight_path};
        let mut shot = Shot::new("s", "story", 2.0, 24.0);
        shot.set_param_key(&volume_weight_path("a"), 0.0, 0.0);
        shot.set_param_key(&volume_weight_path("a"), 2.0, 1.0);
        let back = Shot::parse(&shot.to_ron_string(), "s.shot.ron").unwrap().value;
        assert_eq!(back, shot, "a weight track is a valid shot track");
        let volumes = [sphere("a", [0.0; 3], 1.0, 0.0)];
        let fallback = lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera();
        let global = LookSettings::default();
        let at = |t: f32| {
            let sample = shot.sample(t, &global, &fallback);
            blend(&global, &with_keyed_weights(&volumes, &sample.keyed), Vec3::ZERO).tonemap.exposure_ev
        };
        assert_eq!(at(0.0), global.tonemap.exposure_ev, "weight 0 at the start");
        assert_eq!(at(2.0), 2.0, "weight 1 at the end");
        assert!(at(1.0) > 0.3 && at(1.0) < 1.7, "between: {}", at(1.0));
        let mut bad = shot.clone();
        bad.tracks[0].keys[0].value = 1.5;
        let err = Shot::parse(&bad.to_ron_string(), "s.shot.ron").unwrap_err().to_string();
        assert!(err.contains("is outside volumes.a.weight's range 0–1"), "{err}");
    }

    fn any_volume() -> impl Strategy<Value = LookVolume> {
        (-5.0f32..5.0, 0.1f32..3.0, 0.0f32..3.0, 0.0f32..=1.0, -2i32..3, -3.0f32..3.0, 0.0f32..2.0).prop_map(
            |(x, r, blend_m, weight, priority, ev, ambient)| LookVolume {
                name: format!("v{priority}{x}"),
                shape: Shape::Sphere { center: [x, 0.0, 0.0], radius_m: r },
                blend_distance_m: blend_m,
                weight,
                priority,
                overrides: BTreeMap::from([
                    ("tonemap.exposure_ev".to_string(), Override::Float(ev)),
                    ("lighting.ambient_intensity".to_string(), Override::Float(ambient)),
                ]),
            },
        )
    }

    proptest! {
        #[test]
        fn influence_zero_changes_nothing_and_the_top_volume_at_one_gives_its_values(
            volumes in proptest::collection::vec(any_volume(), 1..5),
            x in -12.0f32..12.0,
        ) {
            let global = LookSettings::default();
            let p = Vec3::new(x, 0.0, 0.0);
            let silent: Vec<LookVolume> = volumes.iter().cloned().map(|mut v| { v.weight = 0.0; v }).collect();
            prop_assert_eq!(blend(&global, &silent, p), global.clone());
            let mut top = volumes[0].clone();
            top.priority = 10;
            top.weight = 1.0;
            top.name = "top".into();
            top.shape = Shape::Sphere { center: [x, 0.0, 0.0], radius_m: 1.0 };
            let mut all = volumes.clone();
            all.push(top.clone());
            let look = blend(&global, &all, p);
            for (path, value) in &top.overrides {
                let param = LookSettings::param(path).unwrap();
                prop_assert_eq!(look.get(path), Some(param.clamp(&value.value_for(param).unwrap())));
            }
        }
    }
}
