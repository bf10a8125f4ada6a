//! Look settings: everything a "look" preset (`*.look.ron`) holds.
//!
//! Every field's unit, range, default and tooltip text is defined exactly once, as a
//! descriptor constant on the struct that owns the field (for example
//! [`ToneMapSettings::EXPOSURE_EV`]). The `Default` impls, [`LookSettings::validate`],
//! [`LookSettings::clamped`] and the editor's sliders all read those descriptors, so they
//! cannot drift apart.
//!
//! A look file is strict RON: every field must be present, unknown fields are errors, and
//! values outside their documented range are reported with file, line and column
//! (never silently used or clamped). Saving is atomic: the text goes to a temporary file
//! in the same folder, which is flushed, synced and renamed over the target.
//!
//! ```text
//! (
//!     version: 1,
//!     lighting: ( ambient_color: (0.55, 0.62, 0.75), ambient_intensity: 0.35, ... ),
//!     heatmap: ( budget: 8 ),
//!     tonemap: ( operator: AcesFitted, exposure_ev: 0.0, filmic_white_point: 11.2 ),
//!     grading: ( temperature: 0.0, tint: 0.0, ..., gain: (1.0, 1.0, 1.0) ),
//! )
//! ```

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

/// The look-file format version this build reads and writes.
pub const LOOK_VERSION: u32 = 1;

mod ssao;
pub use ssao::{AoApply, SsaoQuality, SsaoSettings};
mod dof;
pub use dof::DofSettings;

// ---------------------------------------------------------------------------------------
// Descriptors
// ---------------------------------------------------------------------------------------

/// Formats the "Range: a–b. Default: d." tail shared by the tooltips.
fn tooltip_text(help: &str, unit: &str, range: &str, default: &str) -> String {
    let mut s = help.trim_end().to_string();
    if !s.is_empty() && !s.ends_with('.') {
        s.push('.');
    }
    if !unit.is_empty() {
        if !s.is_empty() {
            s.push(' ');
        }
        s.push_str(&format!("Unit: {unit}."));
    }
    if !range.is_empty() {
        if !s.is_empty() {
            s.push(' ');
        }
        s.push_str(&format!("Range: {range}."));
    }
    if !s.is_empty() {
        s.push(' ');
    }
    s.push_str(&format!("Default: {default}."));
    s
}

/// " (unit)" or "" when the unit is empty.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() { String::new() } else { format!(" ({unit})") }
}

/// Describes one scalar `f32` field: its key in the file, UI label, unit, inclusive
/// range, default and help text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatParam {
    /// Field name in the RON file (and the Rust struct).
    pub key: &'static str,
    /// Short label for a UI slider.
    pub label: &'static str,
    /// Unit of the value, e.g. "EV"; may be empty for dimensionless sliders.
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: f32,
    /// Largest allowed value (inclusive).
    pub max: f32,
    /// Default value; always inside `min..=max`.
    pub default: f32,
    /// One-sentence explanation shown in the tooltip.
    pub help: &'static str,
}

impl FloatParam {
    /// Tooltip text: "help. Unit: X. Range: a–b. Default: d."
    pub fn tooltip(&self) -> String {
        tooltip_text(self.help, self.unit, &format!("{}–{}", self.min, self.max), &self.default.to_string())
    }

    /// The allowed range, for a UI slider.
    pub fn range(&self) -> std::ops::RangeInclusive<f32> {
        self.min..=self.max
    }

    /// Whether `v` is inside the range. NaN never is.
    pub fn contains(&self, v: f32) -> bool {
        v >= self.min && v <= self.max
    }

    /// `v` clamped into the range; NaN becomes the default.
    pub fn clamp(&self, v: f32) -> f32 {
        if v.is_nan() { self.default } else { v.clamp(self.min, self.max) }
    }

    fn check(&self, path: String, v: f32, issues: &mut Vec<RangeIssue>) {
        if !self.contains(v) {
            issues.push(RangeIssue {
                message: format!(
                    "{path} = {v} is outside its range {} to {}{}",
                    self.min,
                    self.max,
                    unit_suffix(self.unit)
                ),
                path,
            });
        }
    }
}

/// Describes an `[f32; 3]` field (a colour or per-channel control): the same range
/// applies to every component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Float3Param {
    /// Field name in the RON file (and the Rust struct).
    pub key: &'static str,
    /// Short label for a UI control.
    pub label: &'static str,
    /// Unit of each component; may be empty.
    pub unit: &'static str,
    /// Smallest allowed value of each component (inclusive).
    pub min: f32,
    /// Largest allowed value of each component (inclusive).
    pub max: f32,
    /// Default value; every component inside `min..=max`.
    pub default: [f32; 3],
    /// One-sentence explanation shown in the tooltip.
    pub help: &'static str,
}

impl Float3Param {
    /// Tooltip text: "help. Unit: X. Range: a–b (each component). Default: (r, g, b)."
    pub fn tooltip(&self) -> String {
        let d = self.default;
        let default =
            if d[0] == d[1] && d[1] == d[2] { d[0].to_string() } else { format!("({}, {}, {})", d[0], d[1], d[2]) };
        tooltip_text(self.help, self.unit, &format!("{}–{} per component", self.min, self.max), &default)
    }

    /// The allowed range of each component, for a UI slider.
    pub fn range(&self) -> std::ops::RangeInclusive<f32> {
        self.min..=self.max
    }

    /// Whether every component is inside the range. NaN never is.
    pub fn contains(&self, v: [f32; 3]) -> bool {
        v.iter().all(|&c| c >= self.min && c <= self.max)
    }

    /// Every component clamped into the range; a NaN component becomes its default.
    pub fn clamp(&self, v: [f32; 3]) -> [f32; 3] {
        std::array::from_fn(|i| if v[i].is_nan() { self.default[i] } else { v[i].clamp(self.min, self.max) })
    }

    fn check(&self, path: String, v: [f32; 3], issues: &mut Vec<RangeIssue>) {
        for (i, &c) in v.iter().enumerate() {
            if !(c >= self.min && c <= self.max) {
                let p = format!("{path}[{i}]");
                issues.push(RangeIssue {
                    message: format!(
                        "{p} = {c} is outside its range {} to {}{}",
                        self.min,
                        self.max,
                        unit_suffix(self.unit)
                    ),
                    path: p,
                });
            }
        }
    }
}

/// Describes one `u32` field. When `allowed` is not empty the value must also be one of
/// those values (e.g. shadow-map sizes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UIntParam {
    /// Field name in the RON file (and the Rust struct).
    pub key: &'static str,
    /// Short label for a UI control.
    pub label: &'static str,
    /// Unit of the value; may be empty.
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: u32,
    /// Largest allowed value (inclusive).
    pub max: u32,
    /// Default value.
    pub default: u32,
    /// If not empty, the only values allowed (sorted ascending, all inside `min..=max`).
    pub allowed: &'static [u32],
    /// One-sentence explanation shown in the tooltip.
    pub help: &'static str,
}

impl UIntParam {
    /// Tooltip text: "help. Unit: X. Range: a–b. Default: d." (or "One of: ..." when the
    /// value is restricted to a list).
    pub fn tooltip(&self) -> String {
        let range = if self.allowed.is_empty() {
            format!("{}–{}", self.min, self.max)
        } else {
            format!("{}–{}, one of {}", self.min, self.max, self.allowed_list())
        };
        tooltip_text(self.help, self.unit, &range, &self.default.to_string())
    }

    /// The allowed range, for a UI slider.
    pub fn range(&self) -> std::ops::RangeInclusive<u32> {
        self.min..=self.max
    }

    /// Whether `v` is allowed.
    pub fn contains(&self, v: u32) -> bool {
        v >= self.min && v <= self.max && (self.allowed.is_empty() || self.allowed.contains(&v))
    }

    /// `v` clamped into the range, then snapped to the nearest allowed value (ties go to
    /// the larger one).
    pub fn clamp(&self, v: u32) -> u32 {
        let v = v.clamp(self.min, self.max);
        if self.allowed.is_empty() {
            return v;
        }
        let mut best = self.allowed[0];
        for &a in self.allowed {
            if a.abs_diff(v) <= best.abs_diff(v) {
                best = a;
            }
        }
        best
    }

    fn allowed_list(&self) -> String {
        self.allowed.iter().map(|a| a.to_string()).collect::<Vec<_>>().join(", ")
    }

    fn check(&self, path: String, v: u32, issues: &mut Vec<RangeIssue>) {
        if v < self.min || v > self.max {
            issues.push(RangeIssue {
                message: format!(
                    "{path} = {v} is outside its range {} to {}{}",
                    self.min,
                    self.max,
                    unit_suffix(self.unit)
                ),
                path,
            });
        } else if !self.contains(v) {
            issues.push(RangeIssue {
                message: format!("{path} = {v} is not one of {}{}", self.allowed_list(), unit_suffix(self.unit)),
                path,
            });
        }
    }
}

/// Describes one `bool` field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoolParam {
    /// Field name in the RON file (and the Rust struct).
    pub key: &'static str,
    /// Short label for a UI checkbox.
    pub label: &'static str,
    /// Default value.
    pub default: bool,
    /// One-sentence explanation shown in the tooltip.
    pub help: &'static str,
}

impl BoolParam {
    /// Tooltip text: "help. Default: on|off."
    pub fn tooltip(&self) -> String {
        tooltip_text(self.help, "", "", if self.default { "on" } else { "off" })
    }
}

/// One value that fails validation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RangeIssue {
    /// Dotted path of the value in the file, e.g. `tonemap.exposure_ev` or
    /// `grading.lift[1]`.
    pub path: String,
    /// What is wrong, as a sentence fragment that starts with the path, e.g.
    /// `tonemap.exposure_ev = 14 is outside its range -10 to 10 (EV)`.
    pub message: String,
}

impl fmt::Display for RangeIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

// ---------------------------------------------------------------------------------------
// Settings types
// ---------------------------------------------------------------------------------------

/// Everything a look preset holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LookSettings {
    /// File-format version; must equal [`LOOK_VERSION`].
    pub version: u32,
    /// Ambient, sun, local lights and shadows.
    pub lighting: LightingSettings,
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
            heatmap: HeatmapSettings::default(),
            tonemap: ToneMapSettings::default(),
            grading: GradingSettings::default(),
            ssao: SsaoSettings::default(),
            dof: DofSettings::default(),
        }
    }
}

/// Ambient, sun, local-light and shadow settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightingSettings {
    /// See [`LightingSettings::AMBIENT_COLOR`].
    pub ambient_color: [f32; 3],
    /// See [`LightingSettings::AMBIENT_INTENSITY`].
    pub ambient_intensity: f32,
    /// See [`LightingSettings::SUN_INTENSITY`].
    pub sun_intensity: f32,
    /// See [`LightingSettings::LOCAL_LIGHT_INTENSITY`].
    pub local_light_intensity: f32,
    /// See [`LightingSettings::SHADOWS_ENABLED`].
    pub shadows_enabled: bool,
    /// See [`LightingSettings::TRANSLUCENT_SHADOWS`].
    pub translucent_shadows: bool,
    /// See [`LightingSettings::SHADOW_BIAS_TEXELS`].
    pub shadow_bias_texels: f32,
    /// See [`LightingSettings::SHADOW_PCF_RADIUS_TEXELS`].
    pub shadow_pcf_radius_texels: f32,
    /// See [`LightingSettings::SHADOW_MAP_SIZE`].
    pub shadow_map_size: u32,
}

impl LightingSettings {
    /// Key of this section in the look file.
    pub const SECTION: &'static str = "lighting";

    pub const AMBIENT_COLOR: Float3Param = Float3Param {
        key: "ambient_color",
        label: "Ambient colour",
        unit: "linear RGB",
        min: 0.0,
        max: 1.0,
        default: [0.55, 0.62, 0.75],
        help: "Colour of the uniform ambient light, multiplied by ambient occlusion",
    };
    pub const AMBIENT_INTENSITY: FloatParam = FloatParam {
        key: "ambient_intensity",
        label: "Ambient intensity",
        unit: "multiplier",
        min: 0.0,
        max: 4.0,
        default: 0.35,
        help: "Strength of the ambient light",
    };
    pub const SUN_INTENSITY: FloatParam = FloatParam {
        key: "sun_intensity",
        label: "Sun intensity",
        unit: "multiplier",
        min: 0.0,
        max: 10.0,
        default: 1.0,
        help: "Multiplier on the scene's sun (directional light)",
    };
    pub const LOCAL_LIGHT_INTENSITY: FloatParam = FloatParam {
        key: "local_light_intensity",
        label: "Local lights",
        unit: "multiplier",
        min: 0.0,
        max: 10.0,
        default: 1.0,
        help: "Multiplier on every point and spot light in the scene",
    };
    pub const SHADOWS_ENABLED: BoolParam = BoolParam {
        key: "shadows_enabled",
        label: "Shadows",
        default: true,
        help: "Whether the sun and the shadowed spot light cast shadows",
    };
    pub const TRANSLUCENT_SHADOWS: BoolParam = BoolParam {
        key: "translucent_shadows",
        label: "Translucent shadows",
        default: true,
        help: "Shadow-casting transparencies filter the light through their colour (a second shadow map and colour buffer); off: they cast no shadow",
    };
    pub const SHADOW_BIAS_TEXELS: FloatParam = FloatParam {
        key: "shadow_bias_texels",
        label: "Shadow bias",
        unit: "shadow-map texels",
        min: 0.0,
        max: 8.0,
        default: 1.5,
        help: "Depth bias against shadow acne; too much makes shadows detach from their casters",
    };
    pub const SHADOW_PCF_RADIUS_TEXELS: FloatParam = FloatParam {
        key: "shadow_pcf_radius_texels",
        label: "Shadow softness",
        unit: "texels",
        min: 0.0,
        max: 4.0,
        default: 1.5,
        help: "Radius of the percentage-closer filtering kernel; 0 gives hard shadow edges",
    };
    pub const SHADOW_MAP_SIZE: UIntParam = UIntParam {
        key: "shadow_map_size",
        label: "Shadow map size",
        unit: "texels per side",
        min: 512,
        max: 4096,
        default: 2048,
        allowed: &[512, 1024, 2048, 4096],
        help: "Resolution of the sun's shadow map",
    };
}

impl Default for LightingSettings {
    fn default() -> Self {
        LightingSettings {
            ambient_color: Self::AMBIENT_COLOR.default,
            ambient_intensity: Self::AMBIENT_INTENSITY.default,
            sun_intensity: Self::SUN_INTENSITY.default,
            local_light_intensity: Self::LOCAL_LIGHT_INTENSITY.default,
            shadows_enabled: Self::SHADOWS_ENABLED.default,
            translucent_shadows: Self::TRANSLUCENT_SHADOWS.default,
            shadow_bias_texels: Self::SHADOW_BIAS_TEXELS.default,
            shadow_pcf_radius_texels: Self::SHADOW_PCF_RADIUS_TEXELS.default,
            shadow_map_size: Self::SHADOW_MAP_SIZE.default,
        }
    }
}

/// Light-overlap heatmap debug view settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatmapSettings {
    /// See [`HeatmapSettings::BUDGET`].
    pub budget: u32,
}

impl HeatmapSettings {
    /// Key of this section in the look file.
    pub const SECTION: &'static str = "heatmap";

    pub const BUDGET: UIntParam = UIntParam {
        key: "budget",
        label: "Light budget",
        unit: "lights per pixel",
        min: 1,
        max: 64,
        default: 8,
        allowed: &[],
        help: "Number of overlapping lights per pixel shown as red in the heatmap view",
    };
}

impl Default for HeatmapSettings {
    fn default() -> Self {
        HeatmapSettings { budget: Self::BUDGET.default }
    }
}

/// Tone curve applied after exposure and white balance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ToneOperator {
    /// Stephen Hill's fit of the ACES RRT + sRGB ODT.
    #[default]
    AcesFitted,
    /// Extended Reinhard, with `filmic_white_point` mapped to white.
    Reinhard,
    /// John Hable's Uncharted 2 filmic curve, with `filmic_white_point` mapped to white.
    Filmic,
    /// No curve: values are clamped to [0, 1].
    Linear,
}

impl ToneOperator {
    /// Every operator, in UI order.
    pub const ALL: [ToneOperator; 4] =
        [ToneOperator::AcesFitted, ToneOperator::Reinhard, ToneOperator::Filmic, ToneOperator::Linear];

    /// Human-readable name for a UI.
    pub fn label(self) -> &'static str {
        match self {
            ToneOperator::AcesFitted => "ACES (fitted)",
            ToneOperator::Reinhard => "Reinhard (extended)",
            ToneOperator::Filmic => "Filmic (Hable)",
            ToneOperator::Linear => "Linear (clamp)",
        }
    }

    /// Tooltip text for a UI.
    pub fn help(self) -> &'static str {
        match self {
            ToneOperator::AcesFitted => {
                "Stephen Hill's fit of the ACES reference rendering and sRGB output transforms: \
                 filmic contrast and a gentle highlight roll-off"
            }
            ToneOperator::Reinhard => "Extended Reinhard per channel: soft, low-contrast; the white point maps to 1",
            ToneOperator::Filmic => "John Hable's Uncharted 2 curve, normalised so the white point maps to 1",
            ToneOperator::Linear => "No tone curve: values above 1 clip to white",
        }
    }

    /// Whether `filmic_white_point` affects this operator.
    pub fn uses_white_point(self) -> bool {
        matches!(self, ToneOperator::Reinhard | ToneOperator::Filmic)
    }
}

/// Exposure and tone-curve settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToneMapSettings {
    /// Tone curve; default [`ToneOperator::AcesFitted`].
    pub operator: ToneOperator,
    /// See [`ToneMapSettings::EXPOSURE_EV`].
    pub exposure_ev: f32,
    /// See [`ToneMapSettings::FILMIC_WHITE_POINT`].
    pub filmic_white_point: f32,
}

impl ToneMapSettings {
    /// Key of this section in the look file.
    pub const SECTION: &'static str = "tonemap";
    /// Key of the operator field in the look file.
    pub const OPERATOR_KEY: &'static str = "operator";

    pub const EXPOSURE_EV: FloatParam = FloatParam {
        key: "exposure_ev",
        label: "Exposure",
        unit: "EV",
        min: -10.0,
        max: 10.0,
        default: 0.0,
        help: "Exposure compensation in stops: each +1 doubles the scene brightness before the tone curve",
    };
    pub const FILMIC_WHITE_POINT: FloatParam = FloatParam {
        key: "filmic_white_point",
        label: "White point",
        unit: "linear scene value",
        min: 1.0,
        max: 20.0,
        default: 11.2,
        help: "Linear scene value (after exposure) that maps to white with the Filmic and Reinhard operators",
    };
}

impl Default for ToneMapSettings {
    fn default() -> Self {
        ToneMapSettings {
            operator: ToneOperator::default(),
            exposure_ev: Self::EXPOSURE_EV.default,
            filmic_white_point: Self::FILMIC_WHITE_POINT.default,
        }
    }
}

/// Colour grading applied after the tone curve (see `reference::tonemap` for the exact
/// maths).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradingSettings {
    /// See [`GradingSettings::TEMPERATURE`].
    pub temperature: f32,
    /// See [`GradingSettings::TINT`].
    pub tint: f32,
    /// See [`GradingSettings::SATURATION`].
    pub saturation: f32,
    /// See [`GradingSettings::CONTRAST`].
    pub contrast: f32,
    /// See [`GradingSettings::LIFT`].
    pub lift: [f32; 3],
    /// See [`GradingSettings::GAMMA`].
    pub gamma: [f32; 3],
    /// See [`GradingSettings::GAIN`].
    pub gain: [f32; 3],
}

impl GradingSettings {
    /// Key of this section in the look file.
    pub const SECTION: &'static str = "grading";

    pub const TEMPERATURE: FloatParam = FloatParam {
        key: "temperature",
        label: "Temperature",
        unit: "",
        min: -100.0,
        max: 100.0,
        default: 0.0,
        help: "White-balance shift: negative is cooler (bluer), positive warmer (more orange)",
    };
    pub const TINT: FloatParam = FloatParam {
        key: "tint",
        label: "Tint",
        unit: "",
        min: -100.0,
        max: 100.0,
        default: 0.0,
        help: "White-balance tint: negative is greener, positive more magenta",
    };
    pub const SATURATION: FloatParam = FloatParam {
        key: "saturation",
        label: "Saturation",
        unit: "factor",
        min: 0.0,
        max: 2.0,
        default: 1.0,
        help: "Colour saturation around Rec. 709 luma: 0 is greyscale, 1 unchanged",
    };
    pub const CONTRAST: FloatParam = FloatParam {
        key: "contrast",
        label: "Contrast",
        unit: "factor",
        min: 0.0,
        max: 2.0,
        default: 1.0,
        help: "Contrast around middle grey (0.18): 1 is unchanged, above 1 more contrast",
    };
    pub const LIFT: Float3Param = Float3Param {
        key: "lift",
        label: "Lift",
        unit: "offset",
        min: -0.5,
        max: 0.5,
        default: [0.0, 0.0, 0.0],
        help: "Raises (or lowers) the shadows per channel while leaving white in place",
    };
    pub const GAMMA: Float3Param = Float3Param {
        key: "gamma",
        label: "Gamma",
        unit: "exponent",
        min: 0.2,
        max: 5.0,
        default: [1.0, 1.0, 1.0],
        help: "Midtone adjustment per channel: above 1 brightens the midtones",
    };
    pub const GAIN: Float3Param = Float3Param {
        key: "gain",
        label: "Gain",
        unit: "multiplier",
        min: 0.0,
        max: 4.0,
        default: [1.0, 1.0, 1.0],
        help: "Scales the highlights per channel",
    };
}

impl Default for GradingSettings {
    fn default() -> Self {
        GradingSettings {
            temperature: Self::TEMPERATURE.default,
            tint: Self::TINT.default,
            saturation: Self::SATURATION.default,
            contrast: Self::CONTRAST.default,
            lift: Self::LIFT.default,
            gamma: Self::GAMMA.default,
            gain: Self::GAIN.default,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

/// A 1-based line and column (in characters) in a text file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct TextPos {
    pub line: usize,
    pub column: usize,
}

/// A file label with a position in it, where known. Displays as `file:line:col` or
/// `file`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub pos: Option<TextPos>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.pos {
            Some(p) => write!(f, "{}:{}:{}", self.file, p.line, p.column),
            None => f.write_str(&self.file),
        }
    }
}

/// A range issue together with where it is in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocatedIssue {
    pub location: Location,
    pub issue: RangeIssue,
}

impl fmt::Display for LocatedIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.issue)
    }
}

/// Why a look file could not be read or written. `Display` is one sentence that starts
/// with `file:line:col` where the position is known.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// The file could not be read.
    #[error("{file}: could not read the look file ({error})")]
    Read { file: String, error: std::io::Error },
    /// The file could not be written.
    #[error("{file}: could not save the look file ({error})")]
    Write { file: String, error: std::io::Error },
    /// The text is not a valid look: RON syntax, unknown, missing or duplicate field,
    /// wrong type.
    #[error("{location}: {message}")]
    Parse { location: Location, message: String },
    /// The text parsed, but values are out of range (or the version is wrong). The first
    /// issue is displayed; every issue is in `issues`.
    #[error("{}", display_issues(.issues))]
    Invalid { issues: Vec<LocatedIssue> },
}

fn display_issues(issues: &[LocatedIssue]) -> String {
    match issues {
        [] => "invalid look settings".to_string(),
        [one] => one.to_string(),
        [first, rest @ ..] => {
            format!("{first} (and {} more invalid value{})", rest.len(), if rest.len() == 1 { "" } else { "s" })
        }
    }
}

impl SettingsError {
    /// Where the error is, when it is about the file's contents.
    pub fn location(&self) -> Option<&Location> {
        match self {
            SettingsError::Parse { location, .. } => Some(location),
            SettingsError::Invalid { issues } => issues.first().map(|i| &i.location),
            _ => None,
        }
    }
}

/// One sentence, lower-case start, for a ron deserialisation error.
fn describe_ron_error(code: &ron::Error) -> String {
    use ron::Error as E;
    let list = |xs: &[&str]| xs.join(", ");
    match code {
        E::NoSuchStructField { expected, found, outer } => {
            let within = outer.as_ref().map(|o| format!(" in {o}")).unwrap_or_default();
            format!("unknown field \"{found}\"{within} (expected one of: {})", list(expected))
        }
        E::MissingStructField { field, outer } => {
            let within = outer.as_ref().map(|o| format!(" in {o}")).unwrap_or_default();
            format!("missing field \"{field}\"{within} (every field of a look must be present)")
        }
        E::DuplicateStructField { field, outer } => {
            let within = outer.as_ref().map(|o| format!(" in {o}")).unwrap_or_default();
            format!("field \"{field}\" appears more than once{within}")
        }
        E::NoSuchEnumVariant { expected, found, outer } => {
            let within = outer.as_ref().map(|o| format!(" for {o}")).unwrap_or_default();
            format!("unknown value \"{found}\"{within} (expected one of: {})", list(expected))
        }
        E::Eof => "the file ends unexpectedly (is it truncated?)".to_string(),
        E::IntegerOutOfBounds => {
            "this number does not fit the field (it must be a whole number from 0 to 4294967295)".to_string()
        }
        other => {
            let s = other.to_string();
            let mut chars = s.chars();
            match chars.next() {
                Some(c) => c.to_lowercase().chain(chars).collect(),
                None => "invalid look file".to_string(),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Loading, saving, validation
// ---------------------------------------------------------------------------------------

/// Only the version, read leniently before the strict parse, so that a file from a newer
/// lookdev is reported as such rather than as unknown fields.
#[derive(Deserialize)]
#[serde(rename = "LookSettings")]
struct VersionProbe {
    version: u32,
}

impl LookSettings {
    /// Parses and validates a look from RON text. `file_label` names the file in error
    /// messages (e.g. `presets/x.look.ron`).
    pub fn from_ron_str(text: &str, file_label: &str) -> Result<LookSettings, SettingsError> {
        if let Ok(probe) = ron::from_str::<VersionProbe>(text)
            && probe.version != LOOK_VERSION
        {
            let issue = version_issue(probe.version);
            return Err(SettingsError::Invalid {
                issues: vec![LocatedIssue {
                    location: Location { file: file_label.to_string(), pos: locate_path(text, "version") },
                    issue,
                }],
            });
        }
        let settings: LookSettings = ron::from_str(text).map_err(|e| SettingsError::Parse {
            location: Location {
                file: file_label.to_string(),
                pos: Some(TextPos { line: e.span.start.line, column: e.span.start.col }),
            },
            message: describe_ron_error(&e.code),
        })?;
        let issues = settings.validate();
        if issues.is_empty() {
            return Ok(settings);
        }
        let paths = value_positions(text);
        Err(SettingsError::Invalid {
            issues: issues
                .into_iter()
                .map(|issue| LocatedIssue {
                    location: Location { file: file_label.to_string(), pos: find_position(&paths, &issue.path) },
                    issue,
                })
                .collect(),
        })
    }

    /// Reads, parses and validates a look file.
    pub fn load(path: &Path) -> Result<LookSettings, SettingsError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|error| SettingsError::Read { file: file.clone(), error })?;
        let text = String::from_utf8(bytes).map_err(|e| SettingsError::Parse {
            location: Location { file: file.clone(), pos: None },
            message: format!("the file is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
        })?;
        LookSettings::from_ron_str(&text, &file)
    }

    /// Pretty, human-readable RON that [`LookSettings::from_ron_str`] reads back to an
    /// equal value. Colours and per-channel values stay on one line.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(2);
        let mut s = ron::ser::to_string_pretty(self, config).expect("LookSettings always serialises to RON");
        s.push('\n');
        s
    }

    /// Writes the look atomically: to a temporary file in the same folder, flushed and
    /// synced, then renamed over `path`. The target is never left half-written. Values are
    /// written as they are (call [`LookSettings::clamped`] first if they may be out of
    /// range).
    pub fn save_atomic(&self, path: &Path) -> Result<(), SettingsError> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let file = path.display().to_string();
        let write_err = |error| SettingsError::Write { file: file.clone(), error };
        let name = path.file_name().ok_or_else(|| {
            write_err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path has no file name"))
        })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".tmp-{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        let tmp = dir.join(tmp_name);
        let text = self.to_ron_string();
        let result = (|| -> std::io::Result<()> {
            let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.flush()?;
            f.sync_all()?;
            drop(f);
            std::fs::rename(&tmp, path)?;
            // Make the rename itself durable where the platform allows it.
            #[cfg(unix)]
            if let Ok(d) = std::fs::File::open(&dir) {
                let _ = d.sync_all();
            }
            Ok(())
        })();
        if let Err(error) = result {
            let _ = std::fs::remove_file(&tmp);
            return Err(write_err(error));
        }
        Ok(())
    }

    /// Every value that is outside its descriptor's range (NaN always is), and a version
    /// other than [`LOOK_VERSION`]. Empty when the look is valid.
    pub fn validate(&self) -> Vec<RangeIssue> {
        let mut issues = Vec::new();
        if self.version != LOOK_VERSION {
            issues.push(version_issue(self.version));
        }
        let p = |section: &str, key: &str| format!("{section}.{key}");

        type L = LightingSettings;
        let l = &self.lighting;
        let s = L::SECTION;
        L::AMBIENT_COLOR.check(p(s, L::AMBIENT_COLOR.key), l.ambient_color, &mut issues);
        L::AMBIENT_INTENSITY.check(p(s, L::AMBIENT_INTENSITY.key), l.ambient_intensity, &mut issues);
        L::SUN_INTENSITY.check(p(s, L::SUN_INTENSITY.key), l.sun_intensity, &mut issues);
        L::LOCAL_LIGHT_INTENSITY.check(p(s, L::LOCAL_LIGHT_INTENSITY.key), l.local_light_intensity, &mut issues);
        L::SHADOW_BIAS_TEXELS.check(p(s, L::SHADOW_BIAS_TEXELS.key), l.shadow_bias_texels, &mut issues);
        L::SHADOW_PCF_RADIUS_TEXELS.check(
            p(s, L::SHADOW_PCF_RADIUS_TEXELS.key),
            l.shadow_pcf_radius_texels,
            &mut issues,
        );
        L::SHADOW_MAP_SIZE.check(p(s, L::SHADOW_MAP_SIZE.key), l.shadow_map_size, &mut issues);

        type H = HeatmapSettings;
        H::BUDGET.check(p(H::SECTION, H::BUDGET.key), self.heatmap.budget, &mut issues);

        type T = ToneMapSettings;
        let t = &self.tonemap;
        T::EXPOSURE_EV.check(p(T::SECTION, T::EXPOSURE_EV.key), t.exposure_ev, &mut issues);
        T::FILMIC_WHITE_POINT.check(p(T::SECTION, T::FILMIC_WHITE_POINT.key), t.filmic_white_point, &mut issues);

        type G = GradingSettings;
        let g = &self.grading;
        let s = G::SECTION;
        G::TEMPERATURE.check(p(s, G::TEMPERATURE.key), g.temperature, &mut issues);
        G::TINT.check(p(s, G::TINT.key), g.tint, &mut issues);
        G::SATURATION.check(p(s, G::SATURATION.key), g.saturation, &mut issues);
        G::CONTRAST.check(p(s, G::CONTRAST.key), g.contrast, &mut issues);
        G::LIFT.check(p(s, G::LIFT.key), g.lift, &mut issues);
        G::GAMMA.check(p(s, G::GAMMA.key), g.gamma, &mut issues);
        G::GAIN.check(p(s, G::GAIN.key), g.gain, &mut issues);
        self.ssao.check(&mut issues);
        self.dof.check(&mut issues);
        issues
    }

    /// A copy with every value clamped into its range (NaN becomes the default, the
    /// shadow-map size snaps to the nearest allowed size) and the version set to
    /// [`LOOK_VERSION`]. The result always passes [`LookSettings::validate`].
    pub fn clamped(&self) -> LookSettings {
        type L = LightingSettings;
        type H = HeatmapSettings;
        type T = ToneMapSettings;
        type G = GradingSettings;
        let l = &self.lighting;
        let t = &self.tonemap;
        let g = &self.grading;
        LookSettings {
            version: LOOK_VERSION,
            lighting: LightingSettings {
                ambient_color: L::AMBIENT_COLOR.clamp(l.ambient_color),
                ambient_intensity: L::AMBIENT_INTENSITY.clamp(l.ambient_intensity),
                sun_intensity: L::SUN_INTENSITY.clamp(l.sun_intensity),
                local_light_intensity: L::LOCAL_LIGHT_INTENSITY.clamp(l.local_light_intensity),
                shadows_enabled: l.shadows_enabled,
                translucent_shadows: l.translucent_shadows,
                shadow_bias_texels: L::SHADOW_BIAS_TEXELS.clamp(l.shadow_bias_texels),
                shadow_pcf_radius_texels: L::SHADOW_PCF_RADIUS_TEXELS.clamp(l.shadow_pcf_radius_texels),
                shadow_map_size: L::SHADOW_MAP_SIZE.clamp(l.shadow_map_size),
            },
            heatmap: HeatmapSettings { budget: H::BUDGET.clamp(self.heatmap.budget) },
            tonemap: ToneMapSettings {
                operator: t.operator,
                exposure_ev: T::EXPOSURE_EV.clamp(t.exposure_ev),
                filmic_white_point: T::FILMIC_WHITE_POINT.clamp(t.filmic_white_point),
            },
            grading: GradingSettings {
                temperature: G::TEMPERATURE.clamp(g.temperature),
                tint: G::TINT.clamp(g.tint),
                saturation: G::SATURATION.clamp(g.saturation),
                contrast: G::CONTRAST.clamp(g.contrast),
                lift: G::LIFT.clamp(g.lift),
                gamma: G::GAMMA.clamp(g.gamma),
                gain: G::GAIN.clamp(g.gain),
            },
            ssao: self.ssao.clamped(),
            dof: self.dof.clamped(),
        }
    }
}

fn version_issue(version: u32) -> RangeIssue {
    let message = if version > LOOK_VERSION {
        format!(
            "version = {version} is newer than this build of lookdev supports \
             ({LOOK_VERSION}); open the file with a newer lookdev"
        )
    } else {
        format!("version = {version} is not a known look version (this build reads version {LOOK_VERSION})")
    };
    RangeIssue { path: "version".to_string(), message }
}

// ---------------------------------------------------------------------------------------
// Locating values in the source text
// ---------------------------------------------------------------------------------------

/// Position of the value at `path` (e.g. `tonemap.exposure_ev`, `grading.lift[1]`) in
/// RON text, falling back to the nearest enclosing value that can be found.
fn locate_path(text: &str, path: &str) -> Option<TextPos> {
    find_position(&value_positions(text), path)
}

fn find_position(positions: &[(String, TextPos)], path: &str) -> Option<TextPos> {
    let mut p = path;
    loop {
        if let Some((_, pos)) = positions.iter().find(|(k, _)| k == p) {
            return Some(*pos);
        }
        // Strip the last `.key` or `[i]` and try the parent.
        let cut = p.rfind(['.', '['])?;
        p = &p[..cut];
        if p.is_empty() {
            return None;
        }
    }
}

/// A small RON scanner: returns the start position of every value, keyed by its path
/// (`section.key`, `section.key[i]` for tuple/array elements). Strings, char literals and
/// comments are skipped; struct names before `(` are ignored. It never fails: on odd
/// input it just finds fewer paths.
fn value_positions(text: &str) -> Vec<(String, TextPos)> {
    struct Frame {
        path: String,
        index: usize,
        expect_element: bool,
        pending_key: Option<String>,
    }

    let chars: Vec<char> = text.chars().collect();
    // Line/column of every char index (and one past the end).
    let mut pos_of = Vec::with_capacity(chars.len() + 1);
    let (mut line, mut col) = (1usize, 1usize);
    for &c in &chars {
        pos_of.push(TextPos { line, column: col });
        if c == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    pos_of.push(TextPos { line, column: col });

    // Index of the next char that is not whitespace or inside a comment.
    let skip_trivia = |mut i: usize| -> usize {
        loop {
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '/' {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            } else if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '*' {
                let mut depth = 0usize;
                while i < chars.len() {
                    if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '*' {
                        depth += 1;
                        i += 2;
                    } else if i + 1 < chars.len() && chars[i] == '*' && chars[i + 1] == '/' {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            } else {
                return i;
            }
        }
    };

    let join = |parent: &str, key: &str| {
        if parent.is_empty() { key.to_string() } else { format!("{parent}.{key}") }
    };

    // Path of a value starting now in `frame`, if any.
    let value_path = |frame: &mut Frame| -> Option<String> {
        let p = if let Some(k) = frame.pending_key.take() {
            Some(join(&frame.path, &k))
        } else if frame.expect_element {
            Some(format!("{}[{}]", frame.path, frame.index))
        } else {
            None
        };
        frame.expect_element = false;
        p
    };

    let mut out: Vec<(String, TextPos)> = Vec::new();
    let mut stack: Vec<Frame> = Vec::new();
    let mut name_start: Option<usize> = None;
    let mut i = skip_trivia(0);
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        match c {
            '(' | '[' | '{' => {
                // A struct name before the `(` is where the value starts.
                let value_start = name_start.take().unwrap_or(start);
                let path = match stack.last_mut() {
                    Some(top) => {
                        let p = value_path(top);
                        if let Some(p) = &p {
                            out.push((p.clone(), pos_of[value_start]));
                        }
                        p.unwrap_or_default()
                    }
                    None => String::new(),
                };
                stack.push(Frame { path, index: 0, expect_element: true, pending_key: None });
                i += 1;
            }
            ')' | ']' | '}' => {
                stack.pop();
                i += 1;
            }
            ',' => {
                if let Some(top) = stack.last_mut() {
                    top.index += 1;
                    top.expect_element = true;
                    top.pending_key = None;
                }
                i += 1;
            }
            ':' | '#' | '!' => i += 1,
            '"' => {
                // Plain string with escapes.
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                if let Some(top) = stack.last_mut()
                    && let Some(p) = value_path(top)
                {
                    out.push((p, pos_of[start]));
                }
            }
            '\'' => {
                i += 1;
                while i < chars.len() && chars[i] != '\'' {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                if let Some(top) = stack.last_mut()
                    && let Some(p) = value_path(top)
                {
                    out.push((p, pos_of[start]));
                }
            }
            _ => {
                // Raw string r"..." / r#"..."#.
                if c == 'r' && i + 1 < chars.len() && (chars[i + 1] == '"' || chars[i + 1] == '#') {
                    let mut j = i + 1;
                    let mut hashes = 0;
                    while j < chars.len() && chars[j] == '#' {
                        hashes += 1;
                        j += 1;
                    }
                    if j < chars.len() && chars[j] == '"' {
                        j += 1;
                        'scan: while j < chars.len() {
                            if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                                j += 1 + hashes;
                                break 'scan;
                            }
                            j += 1;
                        }
                        i = j;
                        if let Some(top) = stack.last_mut()
                            && let Some(p) = value_path(top)
                        {
                            out.push((p, pos_of[start]));
                        }
                        i = skip_trivia(i);
                        continue;
                    }
                }
                // Identifier or number (or any other run of word characters).
                while i < chars.len() && !chars[i].is_whitespace() && !"()[]{},:\"'#!/".contains(chars[i]) {
                    i += 1;
                }
                if i == start {
                    // A lone '/' that does not start a comment.
                    i += 1;
                }
                let word: String = chars[start..i].iter().collect();
                let is_ident = word.chars().next().is_some_and(|f| f.is_alphabetic() || f == '_');
                let next = skip_trivia(i);
                let next_c = chars.get(next).copied();
                if let Some(top) = stack.last_mut() {
                    if is_ident && next_c == Some(':') && chars.get(next + 1) != Some(&':') {
                        top.pending_key = Some(word);
                        top.expect_element = true;
                    } else if is_ident && next_c == Some('(') {
                        // Struct or enum name before its `(`: the `(` is the value.
                        name_start = Some(start);
                    } else if let Some(p) = value_path(top) {
                        out.push((p, pos_of[start]));
                    }
                }
            }
        }
        i = skip_trivia(i);
    }
    out
}

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;

    fn default_text() -> String {
        LookSettings::default().to_ron_string()
    }

    /// Line (1-based) of the first line containing `needle`.
    fn line_of(text: &str, needle: &str) -> usize {
        text.lines().position(|l| l.contains(needle)).expect("needle present") + 1
    }

    #[test]
    fn defaults_pass_validation() {
        let d = LookSettings::default();
        assert_eq!(d.version, LOOK_VERSION);
        assert!(d.validate().is_empty(), "{:?}", d.validate());
        assert_eq!(d.lighting.ambient_color, [0.55, 0.62, 0.75]);
        assert_eq!(d.lighting.shadow_map_size, 2048);
        assert_eq!(d.tonemap.operator, ToneOperator::AcesFitted);
        assert_eq!(d.tonemap.filmic_white_point, 11.2);
        assert_eq!(d.heatmap.budget, 8);
    }

    #[test]
    fn round_trip() {
        let mut s = LookSettings::default();
        s.tonemap.operator = ToneOperator::Filmic;
        s.tonemap.exposure_ev = -1.25;
        s.grading.lift = [0.01, -0.02, 0.03];
        s.lighting.shadows_enabled = false;
        s.lighting.shadow_map_size = 4096;
        let text = s.to_ron_string();
        let back = LookSettings::from_ron_str(&text, "mem.look.ron").unwrap();
        assert_eq!(back, s);
        // Defaults round-trip too, and the text is human-readable.
        let d = default_text();
        assert!(d.contains("exposure_ev: 0.0"), "{d}");
        assert!(d.contains("operator: AcesFitted"), "{d}");
        assert_eq!(LookSettings::from_ron_str(&d, "d").unwrap(), LookSettings::default());
    }

    #[test]
    fn unknown_field_names_field_and_position() {
        let text = default_text().replace("exposure_ev:", "exposur:");
        let line = line_of(&text, "exposur:");
        let err = LookSettings::from_ron_str(&text, "presets/x.look.ron").unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, SettingsError::Parse { .. }), "{msg}");
        assert!(msg.contains("\"exposur\""), "{msg}");
        assert!(msg.contains("ToneMapSettings"), "{msg}");
        assert!(msg.contains("expected one of: operator, exposure_ev, filmic_white_point"), "{msg}");
        assert!(msg.starts_with(&format!("presets/x.look.ron:{line}:")), "{msg}");
    }

    #[test]
    fn missing_field_is_named() {
        let text: String =
            default_text().lines().filter(|l| !l.contains("filmic_white_point")).map(|l| format!("{l}\n")).collect();
        let err = LookSettings::from_ron_str(&text, "m.look.ron").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("missing field \"filmic_white_point\""), "{msg}");
        assert!(msg.contains("ToneMapSettings"), "{msg}");
        assert!(msg.starts_with("m.look.ron:"), "{msg}");
        assert!(err.location().unwrap().pos.is_some());
    }

    #[test]
    fn out_of_range_names_path_and_line() {
        let text = default_text().replace("exposure_ev: 0.0", "exposure_ev: 14.0");
        let line = line_of(&text, "exposure_ev: 14.0");
        let col = text.lines().nth(line - 1).unwrap().find("14.0").unwrap() + 1;
        let err = LookSettings::from_ron_str(&text, "presets/x.look.ron").unwrap_err();
        let msg = err.to_string();
        assert_eq!(
            msg,
            format!("presets/x.look.ron:{line}:{col}: tonemap.exposure_ev = 14 is outside its range -10 to 10 (EV)")
        );
    }

    #[test]
    fn out_of_range_array_component_located() {
        let mut s = LookSettings::default();
        s.grading.gain = [1.0, 9.0, 1.0];
        s.heatmap.budget = 0;
        let text = s.to_ron_string();
        let err = LookSettings::from_ron_str(&text, "g.look.ron").unwrap_err();
        let SettingsError::Invalid { issues } = &err else { panic!("{err}") };
        assert_eq!(issues.len(), 2);
        assert_eq!(issues[0].issue.path, "heatmap.budget");
        assert_eq!(issues[1].issue.path, "grading.gain[1]");
        let pos = issues[1].location.pos.unwrap();
        let line_text = text.lines().nth(pos.line - 1).unwrap();
        assert!(line_text.contains("gain"), "{line_text}");
        let rest: String = line_text.chars().skip(pos.column - 1).collect();
        assert!(rest.starts_with("9.0"), "{rest}");
        assert!(err.to_string().contains("(and 1 more invalid value)"));
    }

    #[test]
    fn shadow_map_size_must_be_allowed() {
        let mut s = LookSettings::default();
        s.lighting.shadow_map_size = 1000;
        let issues = s.validate();
        assert_eq!(issues.len(), 1);
        assert!(issues[0].message.contains("not one of 512, 1024, 2048, 4096"));
        assert_eq!(s.clamped().lighting.shadow_map_size, 1024);
    }

    #[test]
    fn newer_version_is_reported() {
        let text =
            default_text().replace("version: 1", "version: 2").replace("budget: 8", "budget: 8, future_thing: 3");
        let err = LookSettings::from_ron_str(&text, "new.look.ron").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("newer"), "{msg}");
        assert!(msg.starts_with(&format!("new.look.ron:{}:", line_of(&text, "version"))), "{msg}");
        // Also when the file names its struct types.
        let named = format!("LookSettings{text}");
        let msg = LookSettings::from_ron_str(&named, "n").unwrap_err().to_string();
        assert!(msg.contains("newer"), "{msg}");
        // And a named struct with the right version loads.
        let ok = format!("LookSettings{}", default_text());
        assert_eq!(LookSettings::from_ron_str(&ok, "n").unwrap(), LookSettings::default());
    }

    #[test]
    fn truncated_file_is_an_error_not_a_panic() {
        let text = default_text();
        for cut in [0, 1, text.len() / 3, text.len() / 2, text.len() - 3] {
            let err = LookSettings::from_ron_str(&text[..cut], "t.look.ron").unwrap_err();
            let msg = err.to_string();
            assert!(msg.starts_with("t.look.ron"), "{msg}");
        }
        let msg = LookSettings::from_ron_str("(version: 1, lighting: (", "t").unwrap_err().to_string();
        assert!(msg.contains("truncated"), "{msg}");
        assert!(LookSettings::from_ron_str("}}}]]) ::: \"", "t").is_err());
    }

    #[test]
    fn save_atomic_then_load() {
        let dir = std::env::temp_dir().join(format!("lookdev-settings-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.look.ron");
        let mut s = LookSettings::default();
        s.grading.temperature = 20.0;
        s.save_atomic(&path).unwrap();
        assert_eq!(LookSettings::load(&path).unwrap(), s);
        // Overwrite an existing file.
        s.grading.tint = -5.0;
        s.save_atomic(&path).unwrap();
        assert_eq!(LookSettings::load(&path).unwrap(), s);
        // No temporary files left behind.
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
        std::fs::remove_dir_all(&dir).unwrap();
        // Missing file is a Read error naming the file.
        let err = LookSettings::load(&dir.join("none.look.ron")).unwrap_err();
        assert!(err.to_string().contains("none.look.ron"), "{err}");
    }

    #[test]
    fn nan_is_out_of_range() {
        let mut s = LookSettings::default();
        s.tonemap.exposure_ev = f32::NAN;
        s.grading.lift[2] = f32::NAN;
        let issues = s.validate();
        let paths: Vec<_> = issues.iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["tonemap.exposure_ev", "grading.lift[2]"]);
        assert!(issues[0].message.contains("NaN"));
        // A NaN written to a file is caught on load.
        let text = s.to_ron_string();
        assert!(LookSettings::from_ron_str(&text, "n").is_err());
        // clamped() repairs it.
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
        s.heatmap.budget = 1000;
        s.tonemap.filmic_white_point = 0.0;
        s.grading.gamma = [0.0, 10.0, 1.0];
        assert!(!s.validate().is_empty());
        let c = s.clamped();
        assert!(c.validate().is_empty(), "{:?}", c.validate());
        assert_eq!(c.lighting.ambient_color, [1.0, 0.0, 0.5]);
        assert_eq!(c.heatmap.budget, 64);
        assert_eq!(c.grading.gamma, [0.2, 5.0, 1.0]);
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
    fn descriptor_defaults_are_in_range() {
        for p in [
            LightingSettings::AMBIENT_INTENSITY,
            LightingSettings::SUN_INTENSITY,
            LightingSettings::LOCAL_LIGHT_INTENSITY,
            LightingSettings::SHADOW_BIAS_TEXELS,
            LightingSettings::SHADOW_PCF_RADIUS_TEXELS,
            ToneMapSettings::EXPOSURE_EV,
            ToneMapSettings::FILMIC_WHITE_POINT,
            GradingSettings::TEMPERATURE,
            GradingSettings::TINT,
            GradingSettings::SATURATION,
            GradingSettings::CONTRAST,
        ] {
            assert!(p.contains(p.default), "{}", p.key);
        }
        for p in [LightingSettings::AMBIENT_COLOR, GradingSettings::LIFT, GradingSettings::GAMMA, GradingSettings::GAIN]
        {
            assert!(p.contains(p.default), "{}", p.key);
        }
        for p in [LightingSettings::SHADOW_MAP_SIZE, HeatmapSettings::BUDGET] {
            assert!(p.contains(p.default), "{}", p.key);
        }
    }

    #[test]
    fn unknown_operator_is_reported() {
        let text = default_text().replace("AcesFitted", "Aces");
        let msg = LookSettings::from_ron_str(&text, "o").unwrap_err().to_string();
        assert!(msg.contains("\"Aces\""), "{msg}");
        assert!(msg.contains("AcesFitted, Reinhard, Filmic, Linear"), "{msg}");
    }

    #[test]
    fn scanner_handles_comments_and_struct_names() {
        let text = "// header\n#![enable(implicit_some)]\nLookSettings( /* c ( */\n  tonemap: ToneMapSettings(\n    exposure_ev: \"(\" , filmic_white_point: 3,\n  ),\n  grading: ( lift: (1, 2, 3) ),\n)";
        let pos = value_positions(text);
        let get = |p: &str| find_position(&pos, p).unwrap();
        assert_eq!(get("tonemap"), TextPos { line: 4, column: 12 });
        assert_eq!(get("tonemap.exposure_ev"), TextPos { line: 5, column: 18 });
        assert_eq!(get("tonemap.filmic_white_point"), TextPos { line: 5, column: 44 });
        assert_eq!(get("grading.lift[2]"), TextPos { line: 7, column: 27 });
        // Unknown leaf falls back to its section.
        assert_eq!(get("tonemap.nothing"), TextPos { line: 4, column: 12 });
    }
}
