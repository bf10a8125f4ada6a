//! Parameter descriptors: the one place a look parameter's path, label, unit, range,
//! default, help text, keyability and frame stage are written.
//!
//! Each section of a look (`lighting`, `tonemap`, `dof`, ...) is declared once with
//! `look_section!`: one line per field names the field, its type and its descriptor. The
//! macro writes the struct (serde, lenient about missing fields, strict about unknown
//! ones), its `Default`, the typed descriptor constants (`ToneMapSettings::EXPOSURE_EV`),
//! the section's [`ParamDesc`] table and get/set by key. Everything else (validation,
//! clamping, the editor's rows, `lookdev params`, `docs/parameters.md`, `lookdev diff`, the
//! timeline's keys) reads the tables, so adding a parameter is one edit.

use std::fmt;

/// The frame stage a parameter affects: an edit must re-run the frame from this stage on
/// (the stages are in frame order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// Shadow maps (opaque and translucent).
    Shadows,
    /// The G-buffer.
    GBuffer,
    /// Screen-space ambient occlusion.
    Ssao,
    /// Ambient, sun and light volumes into HDR.
    Lighting,
    /// Forward-lit transparencies.
    Transparent,
    /// Depth of field.
    Dof,
    /// Exposure, tone curve and grading.
    ToneMap,
    /// Only a debug view's presentation (e.g. the heatmap's budget).
    View,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Shadows => "shadows",
            Stage::GBuffer => "g-buffer",
            Stage::Ssao => "ssao",
            Stage::Lighting => "lighting",
            Stage::Transparent => "transparent",
            Stage::Dof => "dof",
            Stage::ToneMap => "tone map",
            Stage::View => "view",
        }
    }
}

/// One named value of an enum parameter: its name in the file, its UI label and help.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChoiceVariant {
    pub name: &'static str,
    pub label: &'static str,
    pub help: &'static str,
}

/// An enum a look parameter can hold (tone operator, SSAO tier, ...).
pub trait Choice: Copy + PartialEq + 'static {
    /// Every value, in UI order.
    const ALL: &'static [Self];
    /// Names, labels and help of [`Choice::ALL`], in the same order.
    const VARIANTS: &'static [ChoiceVariant];

    fn variant(self) -> &'static ChoiceVariant {
        let i = Self::ALL.iter().position(|v| *v == self).expect("every value is in ALL");
        &Self::VARIANTS[i]
    }
    fn from_name(name: &str) -> Option<Self> {
        Self::VARIANTS.iter().position(|v| v.name == name).map(|i| Self::ALL[i])
    }
}

/// A parameter's value, whatever its type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    Float(f32),
    Float3([f32; 3]),
    UInt(u32),
    Bool(bool),
    /// The variant's name in the file.
    Choice(&'static str),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Float(v) => write!(f, "{v}"),
            ParamValue::Float3([r, g, b]) => write!(f, "({r}, {g}, {b})"),
            ParamValue::UInt(v) => write!(f, "{v}"),
            ParamValue::Bool(v) => write!(f, "{}", if *v { "on" } else { "off" }),
            ParamValue::Choice(name) => f.write_str(name),
        }
    }
}

impl ParamValue {
    /// The scalar a timeline can key (floats only).
    pub fn as_f32(&self) -> Option<f32> {
        match self {
            ParamValue::Float(v) => Some(*v),
            _ => None,
        }
    }
}

/// A Rust field type a descriptor can describe.
pub trait ParamField: Sized {
    fn to_value(&self) -> ParamValue;
    fn from_value(value: &ParamValue) -> Option<Self>;
}

/// Implements [`ParamField`] for a plain field type and the [`ParamValue`] variant it is.
macro_rules! plain_field {
    ($ty:ty, $variant:ident) => {
        impl ParamField for $ty {
            fn to_value(&self) -> ParamValue {
                ParamValue::$variant(*self)
            }
            fn from_value(value: &ParamValue) -> Option<Self> {
                match value {
                    ParamValue::$variant(v) => Some(*v),
                    _ => None,
                }
            }
        }
    };
}
plain_field!(f32, Float);
plain_field!([f32; 3], Float3);
plain_field!(u32, UInt);
plain_field!(bool, Bool);

/// Implements [`ParamField`] for a [`Choice`] enum.
macro_rules! choice_field {
    ($ty:ty) => {
        impl $crate::settings::param::ParamField for $ty {
            fn to_value(&self) -> $crate::settings::param::ParamValue {
                $crate::settings::param::ParamValue::Choice(
                    <$ty as $crate::settings::param::Choice>::variant(*self).name,
                )
            }
            fn from_value(value: &$crate::settings::param::ParamValue) -> Option<Self> {
                match value {
                    $crate::settings::param::ParamValue::Choice(name) => {
                        <$ty as $crate::settings::param::Choice>::from_name(name)
                    }
                    _ => None,
                }
            }
        }
    };
}
pub(crate) use choice_field;

/// What kind of value a parameter holds, with its range and default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    Float { min: f32, max: f32, default: f32, logarithmic: bool },
    Float3 { min: f32, max: f32, default: [f32; 3] },
    UInt { min: u32, max: u32, default: u32, allowed: &'static [u32] },
    Bool { default: bool },
    Choice { variants: &'static [ChoiceVariant], default: &'static str },
}

/// One look parameter, with its type erased: what the generic code (validation, clamping,
/// docs, diff, UI rows, timeline keys) reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDesc {
    /// Stable dotted path, e.g. `dof.focal_depth_m`.
    pub path: &'static str,
    /// Section key (`dof`).
    pub section: &'static str,
    /// Field key inside the section (`focal_depth_m`).
    pub key: &'static str,
    pub label: &'static str,
    /// The unit, e.g. "m", "EV"; empty for dimensionless values.
    pub unit: &'static str,
    pub help: &'static str,
    /// Whether a shot can key it over time.
    pub keyable: bool,
    /// The earliest frame stage it affects.
    pub stage: Stage,
    pub kind: ParamKind,
}

impl ParamDesc {
    pub fn default_value(&self) -> ParamValue {
        match self.kind {
            ParamKind::Float { default, .. } => ParamValue::Float(default),
            ParamKind::Float3 { default, .. } => ParamValue::Float3(default),
            ParamKind::UInt { default, .. } => ParamValue::UInt(default),
            ParamKind::Bool { default } => ParamValue::Bool(default),
            ParamKind::Choice { default, .. } => ParamValue::Choice(default),
        }
    }

    /// "0–10000", "512–4096, one of 512, 1024", "AcesFitted, Reinhard, ..." or "".
    pub fn range_text(&self) -> String {
        match self.kind {
            ParamKind::Float { min, max, .. } => format!("{min}–{max}"),
            ParamKind::Float3 { min, max, .. } => format!("{min}–{max} per component"),
            ParamKind::UInt { min, max, allowed: [], .. } => format!("{min}–{max}"),
            ParamKind::UInt { min, max, allowed, .. } => format!("{min}–{max}, one of {}", list(allowed)),
            ParamKind::Bool { .. } => String::new(),
            ParamKind::Choice { variants, .. } => variants.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
        }
    }

    /// The default as the docs and tooltips show it.
    pub fn default_text(&self) -> String {
        match self.kind {
            ParamKind::Float3 { default: d, .. } if d[0] == d[1] && d[1] == d[2] => d[0].to_string(),
            _ => self.default_value().to_string(),
        }
    }

    /// Tooltip text: "help. Unit: X. Range: a–b. Default: d."
    pub fn tooltip(&self) -> String {
        tooltip_text(self.help, self.unit, &self.range_text(), &self.default_text())
    }

    /// Whether `value` has this parameter's type and lies in its range (NaN never does).
    pub fn contains(&self, value: &ParamValue) -> bool {
        match (self.kind, value) {
            (ParamKind::Float { min, max, .. }, ParamValue::Float(v)) => *v >= min && *v <= max,
            (ParamKind::Float3 { min, max, .. }, ParamValue::Float3(v)) => v.iter().all(|c| *c >= min && *c <= max),
            (ParamKind::UInt { min, max, allowed, .. }, ParamValue::UInt(v)) => {
                *v >= min && *v <= max && (allowed.is_empty() || allowed.contains(v))
            }
            (ParamKind::Bool { .. }, ParamValue::Bool(_)) => true,
            (ParamKind::Choice { variants, .. }, ParamValue::Choice(name)) => variants.iter().any(|v| v.name == *name),
            _ => false,
        }
    }

    /// `value` brought into range (NaN becomes the default, an integer snaps to the
    /// nearest allowed value); a value of the wrong type becomes the default.
    pub fn clamp(&self, value: &ParamValue) -> ParamValue {
        match (self.kind, value) {
            (ParamKind::Float { min, max, default, .. }, ParamValue::Float(v)) => {
                ParamValue::Float(if v.is_nan() { default } else { v.clamp(min, max) })
            }
            (ParamKind::Float3 { min, max, default }, ParamValue::Float3(v)) => ParamValue::Float3(
                std::array::from_fn(|i| if v[i].is_nan() { default[i] } else { v[i].clamp(min, max) }),
            ),
            (ParamKind::UInt { min, max, allowed, .. }, ParamValue::UInt(v)) => {
                ParamValue::UInt(snap_uint(*v, min, max, allowed))
            }
            (ParamKind::Bool { .. }, ParamValue::Bool(v)) => ParamValue::Bool(*v),
            _ if self.contains(value) => *value,
            _ => self.default_value(),
        }
    }

    /// Every way `value` fails its range, as issues naming the path.
    pub fn check(&self, value: &ParamValue, issues: &mut Vec<RangeIssue>) {
        let path = self.path;
        let unit = unit_suffix(self.unit);
        match (self.kind, value) {
            (ParamKind::Float { min, max, .. }, ParamValue::Float(v)) if !(*v >= min && *v <= max) => {
                issues.push(RangeIssue::new(path, format!("{path} = {v} is outside its range {min} to {max}{unit}")))
            }
            (ParamKind::Float3 { min, max, .. }, ParamValue::Float3(v)) => {
                for (i, c) in v.iter().enumerate() {
                    if !(*c >= min && *c <= max) {
                        let p = format!("{path}[{i}]");
                        let message = format!("{p} = {c} is outside its range {min} to {max}{unit}");
                        issues.push(RangeIssue { path: p, message });
                    }
                }
            }
            (ParamKind::UInt { min, max, .. }, ParamValue::UInt(v)) if *v < min || *v > max => {
                issues.push(RangeIssue::new(path, format!("{path} = {v} is outside its range {min} to {max}{unit}")))
            }
            (ParamKind::UInt { allowed, .. }, ParamValue::UInt(v)) if !allowed.is_empty() && !allowed.contains(v) => {
                issues.push(RangeIssue::new(path, format!("{path} = {v} is not one of {}{unit}", list(allowed))))
            }
            _ if self.contains(value) => {}
            _ => issues.push(RangeIssue::new(path, format!("{path} = {value} is not a valid value"))),
        }
    }
}

fn list(values: &[u32]) -> String {
    values.iter().map(|a| a.to_string()).collect::<Vec<_>>().join(", ")
}

/// `v` clamped into `min..=max`, then snapped to the nearest allowed value (ties go to the
/// larger one).
fn snap_uint(v: u32, min: u32, max: u32, allowed: &[u32]) -> u32 {
    let v = v.clamp(min, max);
    let mut best = match allowed.first() {
        Some(first) => *first,
        None => return v,
    };
    for &a in allowed {
        if a.abs_diff(v) <= best.abs_diff(v) {
            best = a;
        }
    }
    best
}

/// Formats the "Unit: u. Range: a–b. Default: d." tail shared by the tooltips.
fn tooltip_text(help: &str, unit: &str, range: &str, default: &str) -> String {
    let mut parts = Vec::new();
    let help = help.trim_end();
    if !help.is_empty() {
        parts.push(if help.ends_with('.') { help.to_string() } else { format!("{help}.") });
    }
    if !unit.is_empty() {
        parts.push(format!("Unit: {unit}."));
    }
    if !range.is_empty() {
        parts.push(format!("Range: {range}."));
    }
    parts.push(format!("Default: {default}."));
    parts.join(" ")
}

/// " (unit)" or "" when the unit is empty.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() { String::new() } else { format!(" ({unit})") }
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

impl RangeIssue {
    pub fn new(path: &str, message: String) -> RangeIssue {
        RangeIssue { path: path.to_string(), message }
    }
}

impl fmt::Display for RangeIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

// ---------------------------------------------------------------------------------------
// Typed descriptors (what a section's constants are)
// ---------------------------------------------------------------------------------------

/// Describes one `f32` field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatParam {
    /// Field key in the file (and the Rust struct); filled in by `look_section!`.
    pub key: &'static str,
    /// Dotted path (`section.key`); filled in by `look_section!`.
    pub path: &'static str,
    pub label: &'static str,
    /// Unit of the value, e.g. "EV"; may be empty for dimensionless sliders.
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: f32,
    /// Largest allowed value (inclusive).
    pub max: f32,
    /// Default value; always inside `min..=max`.
    pub default: f32,
    /// Whether the UI's slider is logarithmic (ranges spanning orders of magnitude).
    pub logarithmic: bool,
    pub keyable: bool,
    pub stage: Stage,
    /// One-sentence explanation shown in the tooltip.
    pub help: &'static str,
}

/// Describes an `[f32; 3]` field (a colour or per-channel control): the same range
/// applies to every component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Float3Param {
    pub key: &'static str,
    pub path: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub min: f32,
    pub max: f32,
    pub default: [f32; 3],
    pub keyable: bool,
    pub stage: Stage,
    pub help: &'static str,
}

/// Describes one `u32` field. When `allowed` is not empty the value must also be one of
/// those values (e.g. shadow-map sizes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UIntParam {
    pub key: &'static str,
    pub path: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub min: u32,
    pub max: u32,
    pub default: u32,
    /// If not empty, the only values allowed (sorted ascending, all inside `min..=max`).
    pub allowed: &'static [u32],
    pub keyable: bool,
    pub stage: Stage,
    pub help: &'static str,
}

/// Describes one `bool` field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoolParam {
    pub key: &'static str,
    pub path: &'static str,
    pub label: &'static str,
    pub default: bool,
    pub keyable: bool,
    pub stage: Stage,
    pub help: &'static str,
}

/// Describes one enum field of type `T`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChoiceParam<T: Choice> {
    pub key: &'static str,
    pub path: &'static str,
    pub label: &'static str,
    pub default: T,
    pub keyable: bool,
    pub stage: Stage,
    pub help: &'static str,
}

impl FloatParam {
    pub const fn desc(&self, section: &'static str) -> ParamDesc {
        ParamDesc {
            path: self.path,
            section,
            key: self.key,
            label: self.label,
            unit: self.unit,
            help: self.help,
            keyable: self.keyable,
            stage: self.stage,
            kind: ParamKind::Float {
                min: self.min,
                max: self.max,
                default: self.default,
                logarithmic: self.logarithmic,
            },
        }
    }
    pub fn tooltip(&self) -> String {
        self.desc("").tooltip()
    }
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
}

impl Float3Param {
    pub const fn desc(&self, section: &'static str) -> ParamDesc {
        ParamDesc {
            path: self.path,
            section,
            key: self.key,
            label: self.label,
            unit: self.unit,
            help: self.help,
            keyable: self.keyable,
            stage: self.stage,
            kind: ParamKind::Float3 { min: self.min, max: self.max, default: self.default },
        }
    }
    pub fn tooltip(&self) -> String {
        self.desc("").tooltip()
    }
    pub fn range(&self) -> std::ops::RangeInclusive<f32> {
        self.min..=self.max
    }
    pub fn contains(&self, v: [f32; 3]) -> bool {
        v.iter().all(|&c| c >= self.min && c <= self.max)
    }
    pub fn clamp(&self, v: [f32; 3]) -> [f32; 3] {
        std::array::from_fn(|i| if v[i].is_nan() { self.default[i] } else { v[i].clamp(self.min, self.max) })
    }
}

impl UIntParam {
    pub const fn desc(&self, section: &'static str) -> ParamDesc {
        ParamDesc {
            path: self.path,
            section,
            key: self.key,
            label: self.label,
            unit: self.unit,
            help: self.help,
            keyable: self.keyable,
            stage: self.stage,
            kind: ParamKind::UInt { min: self.min, max: self.max, default: self.default, allowed: self.allowed },
        }
    }
    pub fn tooltip(&self) -> String {
        self.desc("").tooltip()
    }
    pub fn range(&self) -> std::ops::RangeInclusive<u32> {
        self.min..=self.max
    }
    pub fn contains(&self, v: u32) -> bool {
        v >= self.min && v <= self.max && (self.allowed.is_empty() || self.allowed.contains(&v))
    }
    /// `v` clamped into the range, then snapped to the nearest allowed value.
    pub fn clamp(&self, v: u32) -> u32 {
        snap_uint(v, self.min, self.max, self.allowed)
    }
}

impl BoolParam {
    pub const fn desc(&self, section: &'static str) -> ParamDesc {
        ParamDesc {
            path: self.path,
            section,
            key: self.key,
            label: self.label,
            unit: "",
            help: self.help,
            keyable: self.keyable,
            stage: self.stage,
            kind: ParamKind::Bool { default: self.default },
        }
    }
    pub fn tooltip(&self) -> String {
        self.desc("").tooltip()
    }
}

impl<T: Choice> ChoiceParam<T> {
    pub fn desc(&self, section: &'static str) -> ParamDesc {
        ParamDesc {
            path: self.path,
            section,
            key: self.key,
            label: self.label,
            unit: "",
            help: self.help,
            keyable: self.keyable,
            stage: self.stage,
            kind: ParamKind::Choice { variants: T::VARIANTS, default: self.default.variant().name },
        }
    }
    pub fn tooltip(&self) -> String {
        self.desc("").tooltip()
    }
}

/// Declares one section of a look. For each field: its doc, name, type, descriptor
/// constant and the descriptor's literal without `key` and `path` (the macro fills them):
///
/// ```text
/// look_section! {
///     /// Exposure and tone curve.
///     pub struct ToneMapSettings in "tonemap" {
///         /// Exposure compensation.
///         exposure_ev: f32 = EXPOSURE_EV: FloatParam { label: "Exposure", unit: "EV", ... },
///     }
/// }
/// ```
///
/// After the fields, an optional `extra { name: Type = default, ... }` block adds fields
/// that are saved with the section but are not parameters (no descriptor, not keyable, not
/// in the table: the environment's file path).
macro_rules! look_section {
    (
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $fty:ty = $konst:ident : $dty:ident $(<$dgen:ty>)? { $($body:tt)* }
            ),* $(,)?
        }
        $(
            extra {
                $(
                    $(#[$xmeta:meta])*
                    $xfield:ident : $xty:ty = $xdefault:expr
                ),* $(,)?
            }
        )?
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$fmeta])*
                #[doc = concat!("\n\nDescriptor: [`", stringify!($name), "::", stringify!($konst), "`].")]
                pub $field: $fty,
            )*
            $($(
                $(#[$xmeta])*
                pub $xfield: $xty,
            )*)?
        }

        impl $name {
            /// Key of this section in the look file.
            pub const SECTION: &'static str = $section;
            /// The Rust type name, as serde names it in errors.
            pub const TYPE_NAME: &'static str = stringify!($name);
            $(
                pub const $konst: $crate::settings::param::$dty $(<$dgen>)? = $crate::settings::param::$dty {
                    key: stringify!($field),
                    path: concat!($section, ".", stringify!($field)),
                    $($body)*
                };
            )*

            /// Every parameter of the section, in file order.
            pub fn params() -> Vec<$crate::settings::param::ParamDesc> {
                vec![$(Self::$konst.desc($section)),*]
            }

            /// The value of the field `key`.
            pub fn get(&self, key: &str) -> Option<$crate::settings::param::ParamValue> {
                use $crate::settings::param::ParamField;
                match key {
                    $(stringify!($field) => Some(self.$field.to_value()),)*
                    _ => None,
                }
            }

            /// Set the field `key`; false when there is no such field or the value has the
            /// wrong type (ranges are not checked here).
            pub fn set(&mut self, key: &str, value: &$crate::settings::param::ParamValue) -> bool {
                use $crate::settings::param::ParamField;
                match key {
                    $(stringify!($field) => match <$fty>::from_value(value) {
                        Some(v) => { self.$field = v; true }
                        None => false,
                    },)*
                    _ => false,
                }
            }
        }

        impl Default for $name {
            fn default() -> Self {
                $name { $($field: Self::$konst.default,)* $($($xfield: $xdefault,)*)? }
            }
        }
    };
}
pub(crate) use look_section;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uint_snaps_to_allowed() {
        assert_eq!(snap_uint(1000, 512, 4096, &[512, 1024, 2048, 4096]), 1024);
        assert_eq!(snap_uint(768, 512, 4096, &[512, 1024, 2048, 4096]), 1024, "ties go up");
        assert_eq!(snap_uint(9, 1, 64, &[]), 9);
    }

    #[test]
    fn tooltip_tail() {
        assert_eq!(tooltip_text("Help", "m", "0–1", "0.5"), "Help. Unit: m. Range: 0–1. Default: 0.5.");
        assert_eq!(tooltip_text("", "", "", "on"), "Default: on.");
    }
}
