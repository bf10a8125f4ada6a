//! Screen-space ambient occlusion settings (the talk's SSAO): sample sets, radii, the
//! occlusion function's falloff, the limiter, the edge-preserving blur, how the term is
//! applied, and the quality tiers. Units, ranges and defaults live in the descriptors.

use serde::{Deserialize, Serialize};

use super::{BoolParam, FloatParam, RangeIssue, UIntParam};

/// One setting that picks sample count, resolution and blur passes together.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SsaoQuality {
    /// 8 samples at quarter size, 1 blur pass.
    Low,
    /// 16 samples at quarter size, 2 blur passes.
    #[default]
    Medium,
    /// 32 samples at quarter size, 2 blur passes.
    High,
    /// 32 samples at full size, 3 blur passes.
    Ultra,
    /// `sample_count`, `full_resolution` and `blur_passes` as set.
    Custom,
}

impl SsaoQuality {
    pub const ALL: [SsaoQuality; 5] =
        [SsaoQuality::Low, SsaoQuality::Medium, SsaoQuality::High, SsaoQuality::Ultra, SsaoQuality::Custom];

    pub fn label(self) -> &'static str {
        match self {
            SsaoQuality::Low => "Low",
            SsaoQuality::Medium => "Medium",
            SsaoQuality::High => "High",
            SsaoQuality::Ultra => "Ultra",
            SsaoQuality::Custom => "Custom",
        }
    }

    /// (samples, full resolution, blur passes) of a tier; None for Custom.
    pub fn preset(self) -> Option<(u32, bool, u32)> {
        match self {
            SsaoQuality::Low => Some((8, false, 1)),
            SsaoQuality::Medium => Some((16, false, 2)),
            SsaoQuality::High => Some((32, false, 2)),
            SsaoQuality::Ultra => Some((32, true, 3)),
            SsaoQuality::Custom => None,
        }
    }
}

/// Which lighting the AO term darkens.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum AoApply {
    /// Only the ambient term (the talk's usual choice).
    #[default]
    AmbientOnly,
    /// Ambient, sun and local lights.
    AmbientAndLights,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SsaoSettings {
    pub enabled: bool,
    pub quality: SsaoQuality,
    pub sample_count: u32,
    pub full_resolution: bool,
    pub blur_passes: u32,
    pub wide_fraction: f32,
    pub wide_radius_m: f32,
    pub wide_strength: f32,
    pub tight_radius_m: f32,
    pub tight_strength: f32,
    pub falloff_scale: f32,
    pub falloff_exponent: f32,
    pub max_screen_radius_px: f32,
    pub blur_depth_threshold: f32,
    pub blur_normal_threshold: f32,
    pub apply: AoApply,
    pub strength: f32,
    pub reference_samples: u32,
}

impl SsaoSettings {
    pub const SECTION: &'static str = "ssao";
    pub const QUALITY_KEY: &'static str = "quality";
    pub const APPLY_KEY: &'static str = "apply";

    pub const ENABLED: BoolParam = BoolParam {
        key: "enabled",
        label: "SSAO",
        default: true,
        help: "Screen-space ambient occlusion from the depth and normal buffers",
    };
    pub const SAMPLE_COUNT: UIntParam = UIntParam {
        key: "sample_count",
        label: "Samples",
        unit: "per pixel",
        min: 8,
        max: 32,
        default: 16,
        allowed: &[],
        help: "Offset vectors tested per pixel (used when quality is Custom)",
    };
    pub const FULL_RESOLUTION: BoolParam = BoolParam {
        key: "full_resolution",
        label: "Full resolution",
        default: false,
        help: "Compute AO at full size instead of the talk's quarter size (half width, half height); used when quality is Custom",
    };
    pub const BLUR_PASSES: UIntParam = UIntParam {
        key: "blur_passes",
        label: "Blur passes",
        unit: "passes",
        min: 0,
        max: 4,
        default: 2,
        allowed: &[],
        help: "Edge-preserving blur passes, each horizontal then vertical (used when quality is Custom)",
    };
    pub const WIDE_FRACTION: FloatParam = FloatParam {
        key: "wide_fraction",
        label: "Wide share",
        unit: "of samples",
        min: 0.0,
        max: 1.0,
        default: 0.5,
        help: "Fraction of the samples in the wide set (quasi-GI darkening); the rest form the tight set",
    };
    pub const WIDE_RADIUS_M: FloatParam = FloatParam {
        key: "wide_radius_m",
        label: "Wide radius",
        unit: "m",
        min: 0.02,
        max: 20.0,
        default: 1.2,
        help: "Length of the wide set's offset vectors",
    };
    pub const WIDE_STRENGTH: FloatParam = FloatParam {
        key: "wide_strength",
        label: "Wide strength",
        unit: "",
        min: 0.0,
        max: 2.0,
        default: 0.9,
        help: "How much the wide set darkens",
    };
    pub const TIGHT_RADIUS_M: FloatParam = FloatParam {
        key: "tight_radius_m",
        label: "Tight radius",
        unit: "m",
        min: 0.01,
        max: 5.0,
        default: 0.25,
        help: "Length of the tight set's offset vectors (contact contrast, edge enhancement)",
    };
    pub const TIGHT_STRENGTH: FloatParam = FloatParam {
        key: "tight_strength",
        label: "Tight strength",
        unit: "",
        min: 0.0,
        max: 2.0,
        default: 1.0,
        help: "How much the tight set darkens",
    };
    pub const FALLOFF_SCALE: FloatParam = FloatParam {
        key: "falloff_scale",
        label: "Falloff distance",
        unit: "× set radius",
        min: 0.1,
        max: 8.0,
        default: 1.5,
        help: "A blocker this far in front of a sample point (in units of the set's radius) no longer occludes",
    };
    pub const FALLOFF_EXPONENT: FloatParam = FloatParam {
        key: "falloff_exponent",
        label: "Falloff shape",
        unit: "exponent",
        min: 0.25,
        max: 8.0,
        default: 1.0,
        help: "Shape of the occlusion falloff (1 = linear; higher = only close blockers occlude)",
    };
    pub const MAX_SCREEN_RADIUS_PX: FloatParam = FloatParam {
        key: "max_screen_radius_px",
        label: "Limiter",
        unit: "px",
        min: 2.0,
        max: 512.0,
        default: 80.0,
        help: "Largest screen-space extent of an offset vector, in output pixels (close-ups stay sampled and fast)",
    };
    pub const BLUR_DEPTH_THRESHOLD: FloatParam = FloatParam {
        key: "blur_depth_threshold",
        label: "Blur depth threshold",
        unit: "× depth",
        min: 0.001,
        max: 1.0,
        default: 0.04,
        help: "A blur tap whose depth differs from the centre's by more than this fraction of its depth gets no weight",
    };
    pub const BLUR_NORMAL_THRESHOLD: FloatParam = FloatParam {
        key: "blur_normal_threshold",
        label: "Blur normal threshold",
        unit: "cosine",
        min: -1.0,
        max: 1.0,
        default: 0.8,
        help: "A blur tap whose normal has a dot product with the centre's normal below this gets no weight",
    };
    pub const STRENGTH: FloatParam = FloatParam {
        key: "strength",
        label: "Strength",
        unit: "",
        min: 0.0,
        max: 1.0,
        default: 1.0,
        help: "Blend between no AO (0) and the full term (1)",
    };
    pub const REFERENCE_SAMPLES: UIntParam = UIntParam {
        key: "reference_samples",
        label: "Reference rays",
        unit: "per pixel",
        min: 64,
        max: 4096,
        default: 512,
        allowed: &[],
        help: "Samples per pixel of the slow brute-force reference view (ssao-reference)",
    };

    /// (samples, full resolution, blur passes) after applying the quality tier.
    pub fn effective(&self) -> (u32, bool, u32) {
        self.quality.preset().unwrap_or((self.sample_count, self.full_resolution, self.blur_passes))
    }

    /// Samples in the wide set (the rest are tight); at least one in each when both exist.
    pub fn wide_count(&self, samples: u32) -> u32 {
        let wide = (samples as f32 * self.wide_fraction).round() as u32;
        wide.min(samples)
    }

    pub(super) fn check(&self, issues: &mut Vec<RangeIssue>) {
        let p = |key: &str| format!("{}.{key}", Self::SECTION);
        Self::SAMPLE_COUNT.check(p(Self::SAMPLE_COUNT.key), self.sample_count, issues);
        Self::BLUR_PASSES.check(p(Self::BLUR_PASSES.key), self.blur_passes, issues);
        Self::REFERENCE_SAMPLES.check(p(Self::REFERENCE_SAMPLES.key), self.reference_samples, issues);
        for (param, v) in self.floats() {
            param.check(p(param.key), v, issues);
        }
    }

    fn floats(&self) -> [(FloatParam, f32); 11] {
        [
            (Self::WIDE_FRACTION, self.wide_fraction),
            (Self::WIDE_RADIUS_M, self.wide_radius_m),
            (Self::WIDE_STRENGTH, self.wide_strength),
            (Self::TIGHT_RADIUS_M, self.tight_radius_m),
            (Self::TIGHT_STRENGTH, self.tight_strength),
            (Self::FALLOFF_SCALE, self.falloff_scale),
            (Self::FALLOFF_EXPONENT, self.falloff_exponent),
            (Self::MAX_SCREEN_RADIUS_PX, self.max_screen_radius_px),
            (Self::BLUR_DEPTH_THRESHOLD, self.blur_depth_threshold),
            (Self::BLUR_NORMAL_THRESHOLD, self.blur_normal_threshold),
            (Self::STRENGTH, self.strength),
        ]
    }

    pub(super) fn clamped(&self) -> SsaoSettings {
        SsaoSettings {
            enabled: self.enabled,
            quality: self.quality,
            sample_count: Self::SAMPLE_COUNT.clamp(self.sample_count),
            full_resolution: self.full_resolution,
            blur_passes: Self::BLUR_PASSES.clamp(self.blur_passes),
            wide_fraction: Self::WIDE_FRACTION.clamp(self.wide_fraction),
            wide_radius_m: Self::WIDE_RADIUS_M.clamp(self.wide_radius_m),
            wide_strength: Self::WIDE_STRENGTH.clamp(self.wide_strength),
            tight_radius_m: Self::TIGHT_RADIUS_M.clamp(self.tight_radius_m),
            tight_strength: Self::TIGHT_STRENGTH.clamp(self.tight_strength),
            falloff_scale: Self::FALLOFF_SCALE.clamp(self.falloff_scale),
            falloff_exponent: Self::FALLOFF_EXPONENT.clamp(self.falloff_exponent),
            max_screen_radius_px: Self::MAX_SCREEN_RADIUS_PX.clamp(self.max_screen_radius_px),
            blur_depth_threshold: Self::BLUR_DEPTH_THRESHOLD.clamp(self.blur_depth_threshold),
            blur_normal_threshold: Self::BLUR_NORMAL_THRESHOLD.clamp(self.blur_normal_threshold),
            apply: self.apply,
            strength: Self::STRENGTH.clamp(self.strength),
            reference_samples: Self::REFERENCE_SAMPLES.clamp(self.reference_samples),
        }
    }
}

impl Default for SsaoSettings {
    fn default() -> Self {
        SsaoSettings {
            enabled: Self::ENABLED.default,
            quality: SsaoQuality::default(),
            sample_count: Self::SAMPLE_COUNT.default,
            full_resolution: Self::FULL_RESOLUTION.default,
            blur_passes: Self::BLUR_PASSES.default,
            wide_fraction: Self::WIDE_FRACTION.default,
            wide_radius_m: Self::WIDE_RADIUS_M.default,
            wide_strength: Self::WIDE_STRENGTH.default,
            tight_radius_m: Self::TIGHT_RADIUS_M.default,
            tight_strength: Self::TIGHT_STRENGTH.default,
            falloff_scale: Self::FALLOFF_SCALE.default,
            falloff_exponent: Self::FALLOFF_EXPONENT.default,
            max_screen_radius_px: Self::MAX_SCREEN_RADIUS_PX.default,
            blur_depth_threshold: Self::BLUR_DEPTH_THRESHOLD.default,
            blur_normal_threshold: Self::BLUR_NORMAL_THRESHOLD.default,
            apply: AoApply::default(),
            strength: Self::STRENGTH.default,
            reference_samples: Self::REFERENCE_SAMPLES.default,
        }
    }
}
