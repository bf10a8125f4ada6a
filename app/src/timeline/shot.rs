//! Shots (`*.shot.ron`): a story-mode camera move and the look parameters keyed over time.
//!
//! A shot has a name, a duration and frame rate, the scene it belongs to, the look it starts
//! from, one camera track (position, unit-quaternion orientation, vertical field of view)
//! and any number of parameter tracks, each keyed by a keyable look parameter's path
//! (`dof.focal_depth_m`, `tonemap.exposure_ev`, ...). [`Shot::sample`] is a pure function of
//! time: the editor, `lookdev render --shot` and the game export all call it.
//!
//! Files are read like looks: strict about typos (an unknown field names the nearest one,
//! with file:line:column), lenient about age (versions migrate), a newer version refused,
//! keys checked (times inside the shot, paths that exist and are keyable, values in range).

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use lookdev_renderer::settings::file::{Loaded, SettingsError, echo, nearest, read_text_file};
use lookdev_renderer::settings::{ParamDesc, ParamKind, ParamValue, RangeIssue, Stage};
use lookdev_renderer::{Camera, LookSettings};
use serde::{Deserialize, Serialize};

use super::curve::{self, Interpolation, ScalarKey};
use super::versioned;

/// The shot-file format version this build reads and writes.
pub const SHOT_VERSION: u32 = 1;

/// How shot files are read ([`versioned::parse`]).
const SHOT_FORMAT: versioned::Format = versioned::Format {
    kind: "shot",
    version: SHOT_VERSION,
    nesting: SHOT_NESTING,
    section_of: |name| match name {
        "CameraTrack" => Some("camera"),
        "CameraKey" => Some("camera key"),
        "ParamTrack" => Some("track"),
        "ScalarKey" => Some("key"),
        _ => None,
    },
};

/// How deep a shot file's brackets nest: the shot, its tracks, a track, its keys, a key,
/// `Some(` and the pair of a key's tangents.
pub const SHOT_NESTING: usize = 7;

/// One key of the camera track.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraKey {
    pub time_s: f32,
    /// Eye position, metres.
    pub position: [f32; 3],
    /// Unit quaternion (x, y, z, w): the camera looks along its -Z, up along its +Y.
    pub orientation: [f32; 4],
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    #[serde(default)]
    pub interpolation: Interpolation,
}

impl CameraKey {
    /// A key at `time_s` that looks through `camera`.
    pub fn from_camera(time_s: f32, camera: &Camera, interpolation: Interpolation) -> CameraKey {
        CameraKey {
            time_s,
            position: camera.eye.into(),
            orientation: orientation_of(camera).to_array(),
            fov_y_deg: camera.fov_y_rad.to_degrees(),
            interpolation,
        }
    }

    pub fn quat(&self) -> Quat {
        Quat::from_array(self.orientation).normalize()
    }
}

/// The orientation of a camera (looking along -Z, up +Y) as a unit quaternion.
pub fn orientation_of(camera: &Camera) -> Quat {
    let forward = (camera.target - camera.eye).normalize_or(-Vec3::Z);
    let right = forward.cross(camera.up.normalize_or(Vec3::Y)).normalize_or(Vec3::X);
    let up = right.cross(forward);
    Quat::from_mat3(&glam::Mat3::from_cols(right, up, -forward)).normalize()
}

/// The roll of an orientation around its view axis, degrees (0: the camera's right is
/// level).
pub fn roll_deg(q: Quat) -> f32 {
    let forward = q * -Vec3::Z;
    let right = q * Vec3::X;
    let level_right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
    let level_up = level_right.cross(forward);
    right.dot(level_up).atan2(right.dot(level_right)).to_degrees()
}

/// `q` with its roll set to `roll_deg`, keeping where it looks.
pub fn with_roll(q: Quat, roll_deg_value: f32) -> Quat {
    let delta = roll_deg_value - roll_deg(q);
    (q * Quat::from_rotation_z(delta.to_radians())).normalize()
}

/// The camera track: keys plus the clip planes, which are not keyed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraTrack {
    #[serde(default)]
    pub keys: Vec<CameraKey>,
    #[serde(default = "default_near")]
    pub near_m: f32,
    #[serde(default = "default_far")]
    pub far_m: f32,
}

fn default_near() -> f32 {
    0.05
}
fn default_far() -> f32 {
    500.0
}

impl Default for CameraTrack {
    fn default() -> Self {
        CameraTrack { keys: Vec::new(), near_m: default_near(), far_m: default_far() }
    }
}

/// One look parameter keyed over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamTrack {
    /// The parameter's path, e.g. `dof.focal_depth_m`.
    pub path: String,
    #[serde(default)]
    pub keys: Vec<ScalarKey>,
}

/// A story-mode shot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shot {
    pub version: u32,
    pub name: String,
    pub duration_s: f32,
    pub frame_rate: f32,
    /// `game`, `story` or a glTF path (relative to the shot file).
    pub scene: String,
    /// The look it starts from: a `.look.ron` path relative to the shot file; None: the
    /// default look.
    #[serde(default)]
    pub look: Option<String>,
    /// The look volumes it is seen through: a `.volumes.ron` path relative to the shot file
    /// (blended at the shot's camera; `--volumes` replaces them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volumes: Option<String>,
    #[serde(default)]
    pub camera: CameraTrack,
    #[serde(default)]
    pub tracks: Vec<ParamTrack>,
}

/// A look volume's weight as a shot keys it: the track `volumes.NAME.weight`, 0 to 1 (the
/// look changes over the shot's time as well as across space).
pub const VOLUME_WEIGHT: ParamDesc = ParamDesc {
    path: "volumes.NAME.weight",
    section: "volumes",
    key: "weight",
    label: "Volume weight",
    unit: "",
    help: "A look volume's influence inside its shape, keyed over the shot",
    keyable: true,
    stage: Stage::Shadows,
    kind: ParamKind::Float { min: 0.0, max: 1.0, default: 1.0, logarithmic: false },
};

/// The volume whose weight the track `path` keys (`volumes.NAME.weight`), if it is one.
pub fn volume_weight_track(path: &str) -> Option<&str> {
    path.strip_prefix("volumes.")?.strip_suffix(".weight").filter(|name| !name.is_empty())
}

/// The track path that keys volume `name`'s weight.
pub fn volume_weight_path(name: &str) -> String {
    format!("volumes.{name}.weight")
}

/// What a shot gives at one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct ShotSample {
    pub camera: Camera,
    pub look: LookSettings,
    /// Each keyed parameter's value at that time, by path (for frames.jsonl).
    pub keyed: Vec<(String, f32)>,
}

impl Shot {
    /// An empty shot on `scene`.
    pub fn new(name: &str, scene: &str, duration_s: f32, frame_rate: f32) -> Shot {
        Shot {
            version: SHOT_VERSION,
            name: name.to_string(),
            duration_s,
            frame_rate,
            scene: scene.to_string(),
            look: None,
            volumes: None,
            camera: CameraTrack::default(),
            tracks: Vec::new(),
        }
    }

    /// The time of frame `n`, seconds.
    pub fn frame_time(&self, n: u32) -> f32 {
        n as f32 / self.frame_rate
    }

    /// Frames in the shot, the last one at its end.
    pub fn frame_count(&self) -> u32 {
        (self.duration_s * self.frame_rate).round() as u32 + 1
    }

    /// The camera at `t` (clamped to the shot), or None when the track has no keys.
    pub fn camera_at(&self, t: f32) -> Option<Camera> {
        let keys = &self.camera.keys;
        if keys.is_empty() {
            return None;
        }
        let t = t.clamp(0.0, self.duration_s);
        let axis = |i: usize| -> Vec<ScalarKey> {
            keys.iter().map(|k| ScalarKey::new(k.time_s, k.position[i], k.interpolation)).collect()
        };
        let position = Vec3::new(
            curve::sample_scalar(&axis(0), t)?,
            curve::sample_scalar(&axis(1), t)?,
            curve::sample_scalar(&axis(2), t)?,
        );
        let fov: Vec<ScalarKey> = keys.iter().map(|k| ScalarKey::new(k.time_s, k.fov_y_deg, k.interpolation)).collect();
        let fov_deg = curve::sample_scalar(&fov, t)?;
        let rotations: Vec<(f32, Quat, Interpolation)> =
            keys.iter().map(|k| (k.time_s, k.quat(), k.interpolation)).collect();
        let q = curve::sample_orientation(&rotations, t)?;
        let forward = q * -Vec3::Z;
        Some(Camera {
            eye: position,
            target: position + forward * 10.0,
            up: q * Vec3::Y,
            fov_y_rad: fov_deg.to_radians(),
            near_m: self.camera.near_m,
            far_m: self.camera.far_m,
        })
    }

    /// The camera and look at `t`: `base` (the look the shot starts from) with every keyed
    /// parameter set to its curve's value (clamped into the parameter's range), and the
    /// camera track's pose (`fallback` when the track has no keys). Outside the shot the
    /// ends hold.
    pub fn sample(&self, t: f32, base: &LookSettings, fallback: &Camera) -> ShotSample {
        let t = t.clamp(0.0, self.duration_s.max(0.0));
        let mut look = base.clone();
        let mut keyed = Vec::new();
        for track in &self.tracks {
            if volume_weight_track(&track.path).is_some()
                && let Some(value) = curve::sample_scalar(&track.keys, t)
            {
                // A volume's weight: the look blends it where the camera is.
                keyed.push((track.path.clone(), value.clamp(0.0, 1.0)));
                continue;
            }
            let (Some(param), Some(value)) = (LookSettings::param(&track.path), curve::sample_scalar(&track.keys, t))
            else {
                continue;
            };
            let value = param.clamp(&ParamValue::Float(value));
            look.set(param.path, &value);
            keyed.push((track.path.clone(), value.as_f32().unwrap_or_default()));
        }
        look.dof = look.dof.clamped();
        ShotSample { camera: self.camera_at(t).unwrap_or(*fallback), look, keyed }
    }

    /// The track for `path`, if there is one.
    pub fn track(&self, path: &str) -> Option<&ParamTrack> {
        self.tracks.iter().find(|t| t.path == path)
    }

    /// Set (or add) a key of the parameter at `path` at `time_s`, keeping keys sorted; a
    /// key within half a frame of `time_s` is replaced.
    pub fn set_param_key(&mut self, path: &str, time_s: f32, value: f32) {
        let half_frame = 0.5 / self.frame_rate.max(1.0);
        let track = match self.tracks.iter().position(|t| t.path == path) {
            Some(i) => &mut self.tracks[i],
            None => {
                self.tracks.push(ParamTrack { path: path.to_string(), keys: Vec::new() });
                self.tracks.last_mut().expect("just pushed")
            }
        };
        match track.keys.iter_mut().find(|k| (k.time_s - time_s).abs() <= half_frame) {
            Some(k) => k.value = value,
            None => {
                track.keys.push(ScalarKey::new(time_s, value, Interpolation::Smooth));
                track.keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
            }
        }
    }

    /// Set (or add) a camera key at `time_s` from `camera`.
    pub fn set_camera_key(&mut self, time_s: f32, camera: &Camera) {
        let half_frame = 0.5 / self.frame_rate.max(1.0);
        let keys = &mut self.camera.keys;
        match keys.iter_mut().find(|k| (k.time_s - time_s).abs() <= half_frame) {
            Some(k) => {
                *k = CameraKey {
                    time_s: k.time_s,
                    interpolation: k.interpolation,
                    ..CameraKey::from_camera(0.0, camera, k.interpolation)
                }
            }
            None => {
                keys.push(CameraKey::from_camera(time_s, camera, Interpolation::Smooth));
                keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
            }
        }
        self.normalize();
    }

    /// Unit, sign-continuous orientations and time-sorted keys.
    pub fn normalize(&mut self) {
        self.camera.keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let mut qs: Vec<Quat> = self.camera.keys.iter().map(|k| Quat::from_array(k.orientation)).collect();
        curve::make_sign_continuous(&mut qs);
        for (k, q) in self.camera.keys.iter_mut().zip(qs) {
            k.orientation = q.to_array();
        }
        for track in &mut self.tracks {
            track.keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        }
    }

    /// Every problem a parsed shot has (paths, times, values), as issues naming where.
    pub fn validate(&self) -> Vec<RangeIssue> {
        let mut issues = Vec::new();
        if !(self.duration_s > 0.0 && self.duration_s <= 3600.0) {
            issues.push(RangeIssue::new(
                "duration_s",
                format!("duration_s = {} must be more than 0 and at most 3600 s", self.duration_s),
            ));
        }
        if !(self.frame_rate >= 1.0 && self.frame_rate <= 240.0) {
            issues.push(RangeIssue::new(
                "frame_rate",
                format!("frame_rate = {} must be from 1 to 240 frames per second", self.frame_rate),
            ));
        }
        for (i, k) in self.camera.keys.iter().enumerate() {
            self.validate_camera_key(i, k, &mut issues);
        }
        if !(self.camera.near_m > 0.0 && self.camera.far_m > self.camera.near_m) {
            issues.push(RangeIssue::new(
                "camera.near_m",
                format!(
                    "camera.near_m = {} and far_m = {} must satisfy 0 < near < far",
                    self.camera.near_m, self.camera.far_m
                ),
            ));
        }
        for (i, track) in self.tracks.iter().enumerate() {
            self.validate_track(i, track, &mut issues);
        }
        issues
    }

    /// Camera key `i`: inside the shot, a finite position, a unit orientation, a field of
    /// view from 1 to 170 degrees.
    fn validate_camera_key(&self, i: usize, k: &CameraKey, issues: &mut Vec<RangeIssue>) {
        let end = self.duration_s;
        let path = format!("camera.keys[{i}]");
        if !(k.time_s >= 0.0 && k.time_s <= end) {
            issues.push(RangeIssue {
                path: format!("{path}.time_s"),
                message: format!("{path}.time_s = {} is outside the shot (0 to {end} s)", k.time_s),
            });
        }
        if !k.position.iter().all(|c| c.is_finite()) {
            issues.push(RangeIssue {
                path: format!("{path}.position"),
                message: format!("{path}.position must be three finite numbers"),
            });
        }
        let q = Quat::from_array(k.orientation);
        if !(q.is_finite() && q.length() > 0.5 && q.length() < 1.5) {
            issues.push(RangeIssue {
                path: format!("{path}.orientation"),
                message: format!(
                    "{path}.orientation must be a unit quaternion (x, y, z, w); its length is {}",
                    q.length()
                ),
            });
        }
        if !(k.fov_y_deg >= 1.0 && k.fov_y_deg <= 170.0) {
            issues.push(RangeIssue {
                path: format!("{path}.fov_y_deg"),
                message: format!("{path}.fov_y_deg = {} is outside 1 to 170 degrees", k.fov_y_deg),
            });
        }
    }

    /// Track `i`: a keyable look parameter with no other track, and keys inside the shot
    /// with values in the parameter's range and finite tangents.
    fn validate_track(&self, i: usize, track: &ParamTrack, issues: &mut Vec<RangeIssue>) {
        let end = self.duration_s;
        let tpath = format!("tracks[{i}]");
        let volume_weight = volume_weight_track(&track.path).map(|_| &VOLUME_WEIGHT);
        let Some(param) = LookSettings::param(&track.path).or(volume_weight) else {
            let keyable = LookSettings::params().iter().filter(|p| p.keyable).map(|p| p.path);
            let hint = nearest(&track.path, keyable).map(|n| format!("; did you mean `{n}`?")).unwrap_or_default();
            issues.push(RangeIssue {
                path: format!("{tpath}.path"),
                message: format!("{tpath}.path `{}` is not a look parameter{hint}", echo(&track.path)),
            });
            return;
        };
        if !param.keyable {
            issues.push(RangeIssue {
                path: format!("{tpath}.path"),
                message: format!("{tpath}.path `{}` cannot be keyed over time", track.path),
            });
        }
        if tracks_before(&self.tracks, i, &track.path) {
            issues.push(RangeIssue {
                path: format!("{tpath}.path"),
                message: format!("{tpath}.path `{}` has two tracks", track.path),
            });
        }
        for (j, k) in track.keys.iter().enumerate() {
            let kpath = format!("{tpath}.keys[{j}]");
            if !(k.time_s >= 0.0 && k.time_s <= end) {
                issues.push(RangeIssue {
                    path: format!("{kpath}.time_s"),
                    message: format!("{kpath}.time_s = {} is outside the shot (0 to {end} s)", k.time_s),
                });
            }
            if !param.contains(&ParamValue::Float(k.value)) {
                issues.push(RangeIssue {
                    path: format!("{kpath}.value"),
                    message: format!(
                        "{kpath}.value = {} is outside {}'s range {}{}",
                        k.value,
                        track.path,
                        param.range_text(),
                        if param.unit.is_empty() { String::new() } else { format!(" {}", param.unit) }
                    ),
                });
            }
            if let Some((a, b)) = k.tangents
                && !(a.is_finite() && b.is_finite())
            {
                issues.push(RangeIssue {
                    path: format!("{kpath}.tangents"),
                    message: format!("{kpath}.tangents must be finite"),
                });
            }
        }
    }

    /// Parses, migrates and checks a shot from RON text; `file_label` names the file in
    /// messages.
    pub fn parse(text: &str, file_label: &str) -> Result<Loaded<Shot>, SettingsError> {
        let mut shot: Shot = versioned::parse(text, file_label, &SHOT_FORMAT, Shot::validate)?;
        shot.version = SHOT_VERSION;
        shot.normalize();
        Ok(Loaded { value: shot, warnings: Vec::new(), migrated_from: None })
    }

    /// Reads a shot file.
    pub fn read(path: &Path) -> Result<Loaded<Shot>, SettingsError> {
        let text = read_text_file(path)?;
        Shot::parse(&text, &path.display().to_string())
    }

    /// Pretty RON that [`Shot::parse`] reads back equal; the same shot gives the same bytes.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(4);
        let mut s = ron::ser::to_string_pretty(self, config).expect("a shot always serialises");
        s.push('\n');
        s
    }

    /// The look volumes file it names, resolved against the shot's folder.
    pub fn volumes_path(&self, shot_path: &Path) -> Option<PathBuf> {
        let volumes = self.volumes.as_ref()?;
        Some(shot_path.parent().unwrap_or(Path::new(".")).join(volumes))
    }

    /// The look file a shot starts from, resolved against the shot's folder.
    pub fn look_path(&self, shot_path: &Path) -> Option<PathBuf> {
        let look = self.look.as_ref()?;
        Some(shot_path.parent().unwrap_or(Path::new(".")).join(look))
    }

    /// The scene reference resolved against the shot's folder (built-in names stay).
    pub fn scene_ref(&self, shot_path: &Path) -> String {
        if lookdev_renderer::scene::builtin::by_name(&self.scene).is_some() {
            return self.scene.clone();
        }
        shot_path.parent().unwrap_or(Path::new(".")).join(&self.scene).display().to_string()
    }
}

impl Shot {
    /// What differs from `other`, one line per difference (`camera.keys[1].time_s: 2 -> 3`),
    /// in the order of the file.
    pub fn diff(&self, other: &Shot) -> Vec<String> {
        let mut out = Vec::new();
        let mut field = |path: String, a: String, b: String| {
            if a != b {
                out.push(format!("{path}: {a} -> {b}"));
            }
        };
        field("name".into(), format!("{:?}", self.name), format!("{:?}", other.name));
        field("duration_s".into(), self.duration_s.to_string(), other.duration_s.to_string());
        field("frame_rate".into(), self.frame_rate.to_string(), other.frame_rate.to_string());
        field("scene".into(), self.scene.clone(), other.scene.clone());
        field("look".into(), format!("{:?}", self.look), format!("{:?}", other.look));
        field("camera.near_m".into(), self.camera.near_m.to_string(), other.camera.near_m.to_string());
        field("camera.far_m".into(), self.camera.far_m.to_string(), other.camera.far_m.to_string());
        let (a, b) = (&self.camera.keys, &other.camera.keys);
        for i in 0..a.len().max(b.len()) {
            let p = format!("camera.keys[{i}]");
            match (a.get(i), b.get(i)) {
                (Some(x), Some(y)) => {
                    field(format!("{p}.time_s"), x.time_s.to_string(), y.time_s.to_string());
                    field(format!("{p}.position"), format!("{:?}", x.position), format!("{:?}", y.position));
                    // q and -q are the same orientation.
                    let same = x.quat().dot(y.quat()).abs() > 1.0 - 1e-6;
                    if !same {
                        field(
                            format!("{p}.orientation"),
                            format!("{:?}", x.orientation),
                            format!("{:?}", y.orientation),
                        );
                    }
                    field(format!("{p}.fov_y_deg"), x.fov_y_deg.to_string(), y.fov_y_deg.to_string());
                    field(
                        format!("{p}.interpolation"),
                        format!("{:?}", x.interpolation),
                        format!("{:?}", y.interpolation),
                    );
                }
                (Some(x), None) => field(p, format!("key at {} s", x.time_s), "none".into()),
                (None, Some(y)) => field(p, "none".into(), format!("key at {} s", y.time_s)),
                (None, None) => {}
            }
        }
        let mut paths: Vec<&str> = self.tracks.iter().chain(&other.tracks).map(|t| t.path.as_str()).collect();
        paths.sort_unstable();
        paths.dedup();
        for path in paths {
            let (ka, kb) = (
                self.track(path).map(|t| t.keys.as_slice()).unwrap_or(&[]),
                other.track(path).map(|t| t.keys.as_slice()).unwrap_or(&[]),
            );
            for i in 0..ka.len().max(kb.len()) {
                let p = format!("tracks[{path}].keys[{i}]");
                match (ka.get(i), kb.get(i)) {
                    (Some(x), Some(y)) => {
                        field(format!("{p}.time_s"), x.time_s.to_string(), y.time_s.to_string());
                        field(format!("{p}.value"), x.value.to_string(), y.value.to_string());
                        field(
                            format!("{p}.interpolation"),
                            format!("{:?}", x.interpolation),
                            format!("{:?}", y.interpolation),
                        );
                        field(format!("{p}.tangents"), format!("{:?}", x.tangents), format!("{:?}", y.tangents));
                    }
                    (Some(x), None) => field(p, format!("{} at {} s", x.value, x.time_s), "none".into()),
                    (None, Some(y)) => field(p, "none".into(), format!("{} at {} s", y.value, y.time_s)),
                    (None, None) => {}
                }
            }
        }
        out
    }
}

fn tracks_before(tracks: &[ParamTrack], i: usize, path: &str) -> bool {
    tracks[..i].iter().any(|t| t.path == path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::scene::builtin;
    use proptest::prelude::*;

    fn story_camera() -> Camera {
        builtin::by_name("story").unwrap().default_camera()
    }

    fn example() -> Shot {
        let mut shot = Shot::new("dolly", "story", 4.0, 24.0);
        let mut cam = story_camera();
        shot.set_camera_key(0.0, &cam);
        cam.eye += Vec3::new(1.0, 0.2, -1.0);
        shot.set_camera_key(4.0, &cam);
        shot.set_param_key("dof.focal_depth_m", 0.0, 2.0);
        shot.set_param_key("dof.focal_depth_m", 4.0, 6.0);
        shot
    }

    #[test]
    fn sampling_follows_the_keys() {
        let shot = example();
        let base = LookSettings::default();
        let s0 = shot.sample(0.0, &base, &story_camera());
        assert_eq!(s0.look.dof.focal_depth_m, 2.0);
        assert!((s0.camera.eye - story_camera().eye).length() < 1e-4);
        let s1 = shot.sample(2.0, &base, &story_camera());
        assert!(s1.look.dof.focal_depth_m > 2.0 && s1.look.dof.focal_depth_m < 6.0);
        assert_eq!(s1.keyed, [("dof.focal_depth_m".to_string(), s1.look.dof.focal_depth_m)]);
        let after = shot.sample(99.0, &base, &story_camera());
        assert_eq!(after.look.dof.focal_depth_m, 6.0, "after the end the last key holds");
        // The camera at a key looks where the key camera looked.
        let c = shot.camera_at(0.0).unwrap();
        let f0 = (story_camera().target - story_camera().eye).normalize();
        assert!((c.target - c.eye).normalize().dot(f0) > 0.9999);
    }

    #[test]
    fn round_trip_and_errors_with_positions() {
        let shot = example();
        let text = shot.to_ron_string();
        let back = Shot::parse(&text, "a.shot.ron").unwrap().value;
        assert_eq!(back, shot);
        assert_eq!(back.to_ron_string(), text);
        let bad = text.replace("fov_y_deg:", "fov_deg:");
        let msg = Shot::parse(&bad, "a.shot.ron").unwrap_err().to_string();
        assert!(
            msg.starts_with("a.shot.ron:")
                && msg.contains("unknown field `fov_deg`")
                && msg.contains("did you mean `fov_y_deg`?"),
            "{msg}"
        );
        let bad = text.replace("dof.focal_depth_m", "dof.focal_dept_m");
        let msg = Shot::parse(&bad, "a.shot.ron").unwrap_err().to_string();
        assert!(msg.contains("is not a look parameter; did you mean `dof.focal_depth_m`?"), "{msg}");
        let bad = text.replace("dof.focal_depth_m", "lighting.shadow_map_size");
        assert!(Shot::parse(&bad, "a").unwrap_err().to_string().contains("cannot be keyed"));
        let newer = text.replace("version: 1", "version: 5");
        assert!(Shot::parse(&newer, "a").unwrap_err().to_string().contains("newer than this build"));
    }

    #[test]
    fn a_shot_nests_as_deep_as_it_says_and_deeper_is_refused() {
        use lookdev_renderer::settings::ron_scan::{MAX_NESTING, nesting_depth};
        // The deepest a shot goes: a key's tangents, `Some((in, out))`.
        let mut shot = example();
        shot.tracks[0].keys[0].tangents = Some((0.5, 0.5));
        shot.look = Some("a.look.ron".to_string());
        let text = shot.to_ron_string();
        assert_eq!(nesting_depth(&text, MAX_NESTING), Ok(SHOT_NESTING));
        assert_eq!(Shot::parse(&text, "a").unwrap().value.tracks[0].keys[0].tangents, Some((0.5, 0.5)));
        let deep = text.replace("name: \"dolly\"", &format!("name: {}", "[".repeat(1000)));
        let line = deep.lines().position(|l| l.contains("name: [")).unwrap() + 1;
        let msg = Shot::parse(&deep, "d.shot.ron").unwrap_err().to_string();
        assert_eq!(
            msg,
            format!("d.shot.ron:{line}:{}: nesting deeper than 128 levels; a shot file needs at most 7", 11 + 127)
        );
    }

    #[test]
    fn diff_names_each_difference() {
        let a = example();
        let mut b = a.clone();
        assert!(a.diff(&b).is_empty());
        b.camera.keys[1].time_s = 3.0;
        b.tracks[0].keys[0].value = 2.5;
        b.camera.keys[0].orientation = (-b.camera.keys[0].quat()).to_array();
        assert_eq!(a.diff(&b), ["camera.keys[1].time_s: 4 -> 3", "tracks[dof.focal_depth_m].keys[0].value: 2 -> 2.5"]);
    }

    #[test]
    fn roll_is_editable_as_an_angle() {
        let q = orientation_of(&story_camera());
        assert!(roll_deg(q).abs() < 1e-3, "a level camera has no roll");
        let rolled = with_roll(q, 15.0);
        assert!((roll_deg(rolled) - 15.0).abs() < 1e-2);
        assert!((rolled * -Vec3::Z).dot(q * -Vec3::Z) > 0.99999, "roll keeps the view direction");
    }

    proptest! {
        #[test]
        fn shots_round_trip_through_ron(
            keys in prop::collection::vec((0.0f32..10.0, -50.0f32..50.0, -50.0f32..50.0, 5.0f32..100.0, 0usize..4), 0..6),
            focal in prop::collection::vec((0.0f32..10.0, 0.0f32..200.0, 0usize..4), 0..6),
        ) {
            let mut shot = Shot::new("p", "story", 10.0, 30.0);
            for (t, x, z, fov, i) in keys {
                let cam = Camera { eye: Vec3::new(x, 2.0, z), target: Vec3::new(x + 1.0, 1.0, z - 3.0), up: Vec3::Y, fov_y_rad: fov.to_radians(), near_m: 0.1, far_m: 100.0 };
                shot.set_camera_key(t, &cam);
                if let Some(k) = shot.camera.keys.iter_mut().find(|k| k.time_s == t) { k.interpolation = Interpolation::ALL[i]; }
            }
            for (t, v, i) in focal {
                shot.set_param_key("dof.focal_depth_m", t, v);
                if let Some(k) = shot.tracks[0].keys.iter_mut().find(|k| k.time_s == t) { k.interpolation = Interpolation::ALL[i]; }
            }
            shot.normalize();
            let text = shot.to_ron_string();
            let back = Shot::parse(&text, "p.shot.ron").unwrap().value;
            prop_assert_eq!(back, shot);
        }

        #[test]
        fn truncated_or_mutated_shots_never_panic(cut in 0usize..2000, flip in 0usize..2000, byte in any::<u8>()) {
            let text = example().to_ron_string();
            let cut = cut.min(text.len());
            let _ = Shot::parse(&text[..text.floor_char_boundary(cut)], "t.shot.ron");
            let mut bytes = text.into_bytes();
            let i = flip % bytes.len();
            bytes[i] = byte;
            if let Ok(s) = String::from_utf8(bytes)
                && let Err(e) = Shot::parse(&s, "m.shot.ron")
            {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("m.shot.ron"), "{}", msg);
                prop_assert!(!msg.contains('\n'), "{}", msg);
            }
        }
    }
}
