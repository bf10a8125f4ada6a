//! Look settings: everything a "look" preset (`*.look.ron`) holds.
//!
//! Every parameter has one stable path (`dof.focal_depth_m`) and one descriptor, written
//! once where its section is declared (`param::look_section!`): label, unit, range,
//! default, help, whether a shot can key it, and the frame stage it affects.
//! [`LookSettings::params`] lists them all; validation, clamping, get/set by path, the
//! diff, `lookdev params`, `docs/parameters.md` and the editor's rows are written over that
//! list, never per field.
//!
//! Reading a file ([`mod@file`]) is strict about typos and lenient about age: an unknown field
//! is an error naming the nearest known one with file:line:column, a missing field takes
//! its default with a warning, older versions migrate one step at a time, a newer version
//! is refused naming both versions, and values out of range are errors.
//!
//! ```text
//! (
//!     version: 6,
//!     lighting: ( ambient_color: (0.55, 0.62, 0.75), ambient_intensity: 0.35, ... ),
//!     environment: ( source: Flat, rotation_deg: 0.0, ..., file: "" ),
//!     heatmap: ( budget: 8 ),
//!     tonemap: ( operator: AcesFitted, exposure_ev: 0.0, filmic_white_point: 11.2 ),
//!     grading: ( temperature: 0.0, tint: 0.0, ..., lut_mix: 1.0, lut_file: "" ),
//!     ssao: ( ... ),
//!     dof: ( ... ),
//! )
//! ```

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

pub mod file;
pub mod param;
pub mod ron_scan;

mod dof;
mod environment;
mod lighting;
mod look_files;
mod ssao;
mod tier;
mod tonemap;

pub use dof::DofSettings;
pub use environment::{EnvironmentBackground, EnvironmentSettings, EnvironmentSource};
pub use file::{Loaded, LocatedIssue, Location, SettingsError, TextPos};
pub use lighting::{HeatmapSettings, LightingSettings};
pub use look_files::FileDiff;
pub use param::{
    BoolParam, Choice, ChoiceParam, ChoiceVariant, Float3Param, FloatParam, ParamDesc, ParamKind, ParamValue,
    RangeIssue, Stage, UIntParam,
};
pub use ssao::{AoApply, SsaoQuality, SsaoSettings};
pub use tier::FrameTier;
pub use tonemap::{GradingSettings, ToneMapSettings, ToneOperator};

/// The look-file format version this build reads and writes. Version 2: a quality tier's
/// values are written into the SSAO fields (version 1 let the tier override them).
/// Version 3: the default sun for scenes with no lights of their own. Version 4: ambient
/// specular. Version 5: the environment (image-based lighting). Version 6: the creative LUT
/// (`grading.lut_file`, `grading.lut_mix`).
pub const LOOK_VERSION: u32 = 6;

/// Everything a look preset holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LookSettings {
    /// File-format version; [`LOOK_VERSION`] once loaded (older files are migrated).
    pub version: u32,
    /// Ambient, sun, local lights and shadows.
    pub lighting: LightingSettings,
    /// Image-based lighting: none, the procedural sky or an HDRI.
    pub environment: EnvironmentSettings,
    /// Light-overlap heatmap debug view.
    pub heatmap: HeatmapSettings,
    /// Exposure and tone curve.
    pub tonemap: ToneMapSettings,
    /// Colour grading after the tone curve.
    pub grading: GradingSettings,
    /// Screen-space ambient occlusion.
    pub ssao: SsaoSettings,
    /// Depth of field.
    pub dof: DofSettings,
}

impl Default for LookSettings {
    fn default() -> Self {
        LookSettings {
            version: LOOK_VERSION,
            lighting: LightingSettings::default(),
            environment: EnvironmentSettings::default(),
            heatmap: HeatmapSettings::default(),
            tonemap: ToneMapSettings::default(),
            grading: GradingSettings::default(),
            ssao: SsaoSettings::default(),
            dof: DofSettings::default(),
        }
    }
}

/// A file a look names (`environment.file`, `grading.lut_file`): `file` joined to the
/// folder of the look file `look_path` when it is relative and the look came from a file,
/// else as it is; None when `file` is empty.
pub fn resolve_look_relative(file: &str, look_path: Option<&std::path::Path>) -> Option<std::path::PathBuf> {
    let file = std::path::Path::new(file.trim());
    if file.as_os_str().is_empty() {
        return None;
    }
    let folder = look_path.and_then(std::path::Path::parent).filter(|_| file.is_relative());
    Some(folder.map_or_else(|| file.to_path_buf(), |dir| dir.join(file)))
}

/// The sections of a look in file order: key, Rust type name, parameters.
fn sections() -> [(&'static str, &'static str, Vec<ParamDesc>); 7] {
    [
        (LightingSettings::SECTION, LightingSettings::TYPE_NAME, LightingSettings::params()),
        (EnvironmentSettings::SECTION, EnvironmentSettings::TYPE_NAME, EnvironmentSettings::params()),
        (HeatmapSettings::SECTION, HeatmapSettings::TYPE_NAME, HeatmapSettings::params()),
        (ToneMapSettings::SECTION, ToneMapSettings::TYPE_NAME, ToneMapSettings::params()),
        (GradingSettings::SECTION, GradingSettings::TYPE_NAME, GradingSettings::params()),
        (SsaoSettings::SECTION, SsaoSettings::TYPE_NAME, SsaoSettings::params()),
        (DofSettings::SECTION, DofSettings::TYPE_NAME, DofSettings::params()),
    ]
}

/// One parameter whose value differs between two looks.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamDiff {
    pub param: &'static ParamDesc,
    pub mine: ParamValue,
    pub theirs: ParamValue,
}

impl LookSettings {
    /// Every look parameter, in file order.
    pub fn params() -> &'static [ParamDesc] {
        static PARAMS: OnceLock<Vec<ParamDesc>> = OnceLock::new();
        PARAMS.get_or_init(|| sections().into_iter().flat_map(|(_, _, params)| params).collect())
    }

    /// The section keys, in file order.
    pub fn section_keys() -> [&'static str; 7] {
        let s = sections();
        std::array::from_fn(|i| s[i].0)
    }

    /// The section key (`dof`) of a section's Rust type name (`DofSettings`).
    pub fn section_of_type(type_name: &str) -> Option<&'static str> {
        sections().into_iter().find(|(_, name, _)| *name == type_name).map(|(key, _, _)| key)
    }

    /// The descriptor of the parameter at `path` (`dof.focal_depth_m`).
    pub fn param(path: &str) -> Option<&'static ParamDesc> {
        Self::params().iter().find(|p| p.path == path)
    }

    /// The value at `path`.
    pub fn get(&self, path: &str) -> Option<ParamValue> {
        let (section, key) = path.split_once('.')?;
        match section {
            LightingSettings::SECTION => self.lighting.get(key),
            EnvironmentSettings::SECTION => self.environment.get(key),
            HeatmapSettings::SECTION => self.heatmap.get(key),
            ToneMapSettings::SECTION => self.tonemap.get(key),
            GradingSettings::SECTION => self.grading.get(key),
            SsaoSettings::SECTION => self.ssao.get(key),
            DofSettings::SECTION => self.dof.get(key),
            _ => None,
        }
    }

    /// Set the value at `path` as it is (no range check); false when there is no such
    /// parameter or the value has the wrong type.
    pub fn set(&mut self, path: &str, value: &ParamValue) -> bool {
        let Some((section, key)) = path.split_once('.') else { return false };
        match section {
            LightingSettings::SECTION => self.lighting.set(key, value),
            EnvironmentSettings::SECTION => self.environment.set(key, value),
            HeatmapSettings::SECTION => self.heatmap.set(key, value),
            ToneMapSettings::SECTION => self.tonemap.set(key, value),
            GradingSettings::SECTION => self.grading.set(key, value),
            SsaoSettings::SECTION => self.ssao.set(key, value),
            DofSettings::SECTION => self.dof.set(key, value),
            _ => false,
        }
    }

    /// Every value that is outside its descriptor's range (NaN always is), the cross-field
    /// rules, and a version other than [`LOOK_VERSION`]. Empty when the look is valid.
    pub fn validate(&self) -> Vec<RangeIssue> {
        let mut issues = Vec::new();
        if self.version != LOOK_VERSION {
            issues.push(file::version_issue(self.version));
        }
        for param in Self::params() {
            if let Some(value) = self.get(param.path) {
                param.check(&value, &mut issues);
            }
        }
        self.dof.check_pairs(&mut issues);
        issues
    }

    /// A copy with every value clamped into its range (NaN becomes the default, an integer
    /// snaps to the nearest allowed value), the cross-field rules repaired and the version
    /// set to [`LOOK_VERSION`]. The result always passes [`LookSettings::validate`].
    pub fn clamped(&self) -> LookSettings {
        let mut look = self.clone();
        look.version = LOOK_VERSION;
        for param in Self::params() {
            if let Some(value) = look.get(param.path) {
                look.set(param.path, &param.clamp(&value));
            }
        }
        look.dof = look.dof.clamped();
        look
    }

    /// The parameters whose values differ from `other`'s, in path order.
    pub fn diff(&self, other: &LookSettings) -> Vec<ParamDiff> {
        let mut out: Vec<ParamDiff> = Self::params()
            .iter()
            .filter_map(|param| {
                let mine = self.get(param.path)?;
                let theirs = other.get(param.path)?;
                (mine != theirs).then_some(ParamDiff { param, mine, theirs })
            })
            .collect();
        out.sort_by_key(|d| d.param.path);
        out
    }
}

/// A copy of a section with every field clamped into its descriptor's range (the shared
/// table is read in place: no allocation, since the DoF pass clamps every frame).
fn clamp_fields<S: Clone>(
    section_value: &S,
    section: &str,
    get: fn(&S, &str) -> Option<ParamValue>,
    set: fn(&mut S, &str, &ParamValue) -> bool,
) -> S {
    let mut out = section_value.clone();
    for param in LookSettings::params().iter().filter(|p| p.section == section) {
        if let Some(value) = get(&out, param.key) {
            set(&mut out, param.key, &param.clamp(&value));
        }
    }
    out
}

/// The parameter reference (`docs/parameters.md`, `lookdev params --markdown`), made from
/// the descriptors.
pub fn parameters_markdown() -> String {
    let mut out = String::from(
        "# Look parameters\n\n\
         Generated from the descriptors in `renderer/src/settings/` by `lookdev params --markdown`;\n\
         a test fails when this file is stale. Every parameter has one path, used by look files\n\
         (`*.look.ron`), shot tracks, `lookdev diff` and the game export.\n\n\
         Keyable: a shot can animate it. Stage: the earliest part of the frame an edit re-runs.\n",
    );
    for key in LookSettings::section_keys() {
        out.push_str(&format!("\n## `{key}`\n\n| path | label | unit | range | default | keyable | stage | what it does |\n|---|---|---|---|---|---|---|---|\n"));
        for p in LookSettings::params().iter().filter(|p| p.section == key) {
            out.push_str(&format!(
                "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
                p.path,
                p.label,
                p.unit,
                p.range_text(),
                p.default_text(),
                if p.keyable { "yes" } else { "no" },
                p.stage.name(),
                p.help.replace('|', "\\|"),
            ));
        }
        if key == GradingSettings::SECTION {
            out.push_str(
                "\nBeside these, `grading.lut_file` names the creative 3D LUT (`.cube`), relative to the look \
                 file, applied after grading to the display-encoded (sRGB) values with `grading.lut_mix`; \
                 it is saved with the look but is no parameter (no key).\n",
            );
        }
        if key == EnvironmentSettings::SECTION {
            out.push_str(
                "\nBeside these, `environment.file` names the HDRI (`.hdr` or `.exr`) for `source: Hdri`, \
                 relative to the look file (rebased when the look is saved to another folder); it is saved \
                 with the look but is no parameter (no key); `lookdev diff` compares the file it names.\n",
            );
        }
    }
    out
}

/// `lookdev params`: one line per parameter with path, unit, range and default.
pub fn parameters_table() -> String {
    let mut out = String::new();
    for p in LookSettings::params() {
        let unit = if p.unit.is_empty() { "-" } else { p.unit };
        out.push_str(&format!(
            "{:<34} {:<18} range {:<34} default {}{}\n",
            p.path,
            unit,
            p.range_text(),
            p.default_text(),
            if p.keyable { "  (keyable)" } else { "" }
        ));
    }
    out
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_validation() {
        let d = LookSettings::default();
        assert_eq!(d.version, LOOK_VERSION);
        assert!(d.validate().is_empty(), "{:?}", d.validate());
        assert_eq!(d.lighting.ambient_color, [0.55, 0.62, 0.75]);
        assert_eq!(d.lighting.shadow_map_size, 2048);
        assert_eq!(d.tonemap.operator, ToneOperator::AcesFitted);
        assert_eq!(d.heatmap.budget, 8);
    }

    #[test]
    fn every_param_has_a_unique_path_and_a_default_in_range() {
        let params = LookSettings::params();
        assert!(params.len() >= 45, "{}", params.len());
        let d = LookSettings::default();
        for (i, p) in params.iter().enumerate() {
            assert_eq!(p.path, format!("{}.{}", p.section, p.key));
            assert!(params[..i].iter().all(|q| q.path != p.path), "duplicate {}", p.path);
            assert!(p.contains(&p.default_value()), "{}: default out of range", p.path);
            assert_eq!(d.get(p.path), Some(p.default_value()), "{}: Default disagrees with its descriptor", p.path);
            assert!(!p.help.is_empty() && !p.label.is_empty(), "{}", p.path);
        }
        assert!(LookSettings::param("dof.focal_depth_m").unwrap().keyable);
        assert_eq!(LookSettings::param("tonemap.exposure_ev").unwrap().stage, Stage::ToneMap);
        assert_eq!(LookSettings::section_of_type("DofSettings"), Some("dof"));
    }

    #[test]
    fn get_and_set_by_path() {
        let mut look = LookSettings::default();
        assert!(look.set("dof.focal_depth_m", &ParamValue::Float(7.5)));
        assert_eq!(look.dof.focal_depth_m, 7.5);
        assert!(look.set("tonemap.operator", &ParamValue::Choice("Filmic")));
        assert_eq!(look.tonemap.operator, ToneOperator::Filmic);
        assert!(!look.set("tonemap.operator", &ParamValue::Choice("Nope")));
        assert!(!look.set("dof.focal_depth_m", &ParamValue::Bool(true)), "wrong type");
        assert!(!look.set("dof.nothing", &ParamValue::Float(1.0)));
        assert_eq!(look.get("grading.gain"), Some(ParamValue::Float3([1.0; 3])));
    }

    #[test]
    fn diff_lists_what_differs_in_path_order() {
        let a = LookSettings::default();
        let mut b = a.clone();
        b.tonemap.exposure_ev = 1.5;
        b.dof.focal_depth_m = 3.0;
        let d = a.diff(&b);
        let paths: Vec<_> = d.iter().map(|d| d.param.path).collect();
        assert_eq!(paths, ["dof.focal_depth_m", "tonemap.exposure_ev"]);
        assert_eq!(d[1].mine, ParamValue::Float(0.0));
        assert_eq!(d[1].theirs, ParamValue::Float(1.5));
        assert!(a.diff(&a).is_empty());
    }

    #[test]
    fn nan_is_out_of_range_and_clamped_repairs_it() {
        let mut s = LookSettings::default();
        s.tonemap.exposure_ev = f32::NAN;
        s.grading.lift[2] = f32::NAN;
        let issues = s.validate();
        let paths: Vec<_> = issues.iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["tonemap.exposure_ev", "grading.lift[2]"]);
        assert!(issues[0].message.contains("NaN"));
        let c = s.clamped();
        assert!(c.validate().is_empty());
        assert_eq!(c.tonemap.exposure_ev, 0.0);
    }

    #[test]
    fn clamped_brings_everything_into_range() {
        let mut s = LookSettings::default();
        s.version = 7;
        s.lighting.ambient_color = [2.0, -1.0, 0.5];
        s.lighting.sun_intensity = 100.0;
        s.lighting.shadow_map_size = 1000;
        s.heatmap.budget = 1000;
        s.tonemap.filmic_white_point = 0.0;
        s.grading.gamma = [0.0, 10.0, 1.0];
        assert!(!s.validate().is_empty());
        let c = s.clamped();
        assert!(c.validate().is_empty(), "{:?}", c.validate());
        assert_eq!(c.lighting.ambient_color, [1.0, 0.0, 0.5]);
        assert_eq!(c.lighting.shadow_map_size, 1024);
        assert_eq!(c.heatmap.budget, 64);
        assert_eq!(c.grading.gamma, [0.2, 5.0, 1.0]);
    }

    #[test]
    fn shadow_map_size_must_be_allowed() {
        let mut s = LookSettings::default();
        s.lighting.shadow_map_size = 1000;
        let issues = s.validate();
        assert_eq!(issues.len(), 1);
        assert!(issues[0].message.contains("not one of 512, 1024, 2048, 4096"), "{}", issues[0].message);
    }

    #[test]
    fn tooltips_show_unit_range_default() {
        assert_eq!(
            ToneMapSettings::EXPOSURE_EV.tooltip(),
            "Exposure compensation in stops: each +1 doubles the scene brightness before \
             the tone curve. Unit: EV. Range: -10–10. Default: 0."
        );
        let t = LightingSettings::SHADOW_MAP_SIZE.tooltip();
        assert!(t.contains("one of 512, 1024, 2048, 4096"), "{t}");
        assert!(t.contains("Default: 2048."), "{t}");
        let t = LightingSettings::AMBIENT_COLOR.tooltip();
        assert!(t.contains("Default: (0.55, 0.62, 0.75)."), "{t}");
        let t = GradingSettings::TEMPERATURE.tooltip();
        assert!(!t.contains("Unit:"), "{t}");
        assert!(LightingSettings::SHADOWS_ENABLED.tooltip().ends_with("Default: on."));
    }

    #[test]
    fn the_reference_lists_every_parameter() {
        let md = parameters_markdown();
        for p in LookSettings::params() {
            assert!(md.contains(&format!("`{}`", p.path)), "{}", p.path);
        }
        assert_eq!(parameters_table().lines().count(), LookSettings::params().len());
    }
}
