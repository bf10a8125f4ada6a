//! Screen-space ambient occlusion settings (the talk's SSAO): sample sets, radii, the
//! occlusion function's falloff, the limiter, the edge-preserving blur, how the term is
//! applied, and the quality tiers. Units, ranges and defaults live in the descriptors.
//!
//! A quality tier is a way to set three fields at once: choosing one writes its sample
//! count, resolution and blur passes into `sample_count`, `full_resolution` and
//! `blur_passes`, and those fields are what the renderer uses. `quality` records which
//! tier they came from; a file whose fields do not match its tier is loaded as Custom,
//! with a warning (version 1 files, where the tier overrode the fields, are migrated).

use serde::{Deserialize, Serialize};

use super::param::{Choice, ChoiceVariant, Stage, choice_field, look_section};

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

impl Choice for SsaoQuality {
    const ALL: &'static [SsaoQuality] =
        &[SsaoQuality::Low, SsaoQuality::Medium, SsaoQuality::High, SsaoQuality::Ultra, SsaoQuality::Custom];
    const VARIANTS: &'static [ChoiceVariant] = &[
        ChoiceVariant { name: "Low", label: "Low", help: "8 samples at quarter size, 1 blur pass" },
        ChoiceVariant { name: "Medium", label: "Medium", help: "16 samples at quarter size, 2 blur passes" },
        ChoiceVariant { name: "High", label: "High", help: "32 samples at quarter size, 2 blur passes" },
        ChoiceVariant { name: "Ultra", label: "Ultra", help: "32 samples at full size, 3 blur passes" },
        ChoiceVariant {
            name: "Custom",
            label: "Custom",
            help: "Sample count, resolution and blur passes as set by hand",
        },
    ];
}
choice_field!(SsaoQuality);

impl SsaoQuality {
    pub fn label(self) -> &'static str {
        self.variant().label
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

impl Choice for AoApply {
    const ALL: &'static [AoApply] = &[AoApply::AmbientOnly, AoApply::AmbientAndLights];
    const VARIANTS: &'static [ChoiceVariant] = &[
        ChoiceVariant {
            name: "AmbientOnly",
            label: "Ambient only",
            help: "AO darkens only the ambient term (the talk's usual choice)",
        },
        ChoiceVariant {
            name: "AmbientAndLights",
            label: "Ambient and lights",
            help: "AO darkens the ambient term, the sun and every local light",
        },
    ];
}
choice_field!(AoApply);

look_section! {
    /// Screen-space ambient occlusion.
    pub struct SsaoSettings in "ssao" {
        enabled: bool = ENABLED: BoolParam {
            label: "SSAO",
            default: true,
            keyable: false,
            stage: Stage::Ssao,
            help: "Screen-space ambient occlusion from the depth and normal buffers",
        },
        quality: SsaoQuality = QUALITY: ChoiceParam<SsaoQuality> {
            label: "Quality",
            default: SsaoQuality::Medium,
            keyable: false,
            stage: Stage::Ssao,
            help: "The tier the sample count, resolution and blur passes come from; choosing a tier writes its three values into those fields",
        },
        sample_count: u32 = SAMPLE_COUNT: UIntParam {
            label: "Samples",
            unit: "per pixel",
            min: 8,
            max: 32,
            default: 16,
            allowed: &[],
            keyable: false,
            stage: Stage::Ssao,
            help: "Offset vectors tested per pixel (a quality tier sets it; Custom lets you)",
        },
        full_resolution: bool = FULL_RESOLUTION: BoolParam {
            label: "Full resolution",
            default: false,
            keyable: false,
            stage: Stage::Ssao,
            help: "Compute AO at full size instead of the talk's quarter size (half width, half height); a quality tier sets it",
        },
        blur_passes: u32 = BLUR_PASSES: UIntParam {
            label: "Blur passes",
            unit: "passes",
            min: 0,
            max: 4,
            default: 2,
            allowed: &[],
            keyable: false,
            stage: Stage::Ssao,
            help: "Edge-preserving blur passes, each horizontal then vertical (a quality tier sets it)",
        },
        wide_fraction: f32 = WIDE_FRACTION: FloatParam {
            label: "Wide share",
            unit: "of samples",
            min: 0.0,
            max: 1.0,
            default: 0.5,
            logarithmic: false,
            keyable: false,
            stage: Stage::Ssao,
            help: "Fraction of the samples in the wide set (quasi-GI darkening); the rest form the tight set",
        },
        wide_radius_m: f32 = WIDE_RADIUS_M: FloatParam {
            label: "Wide radius",
            unit: "m",
            min: 0.02,
            max: 20.0,
            default: 1.2,
            logarithmic: true,
            keyable: true,
            stage: Stage::Ssao,
            help: "Length of the wide set's offset vectors",
        },
        wide_strength: f32 = WIDE_STRENGTH: FloatParam {
            label: "Wide strength",
            unit: "",
            min: 0.0,
            max: 2.0,
            default: 0.9,
            logarithmic: false,
            keyable: true,
            stage: Stage::Ssao,
            help: "How much the wide set darkens",
        },
        tight_radius_m: f32 = TIGHT_RADIUS_M: FloatParam {
            label: "Tight radius",
            unit: "m",
            min: 0.01,
            max: 5.0,
            default: 0.25,
            logarithmic: true,
            keyable: true,
            stage: Stage::Ssao,
            help: "Length of the tight set's offset vectors (contact contrast, edge enhancement)",
        },
        tight_strength: f32 = TIGHT_STRENGTH: FloatParam {
            label: "Tight strength",
            unit: "",
            min: 0.0,
            max: 2.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Ssao,
            help: "How much the tight set darkens",
        },
        falloff_scale: f32 = FALLOFF_SCALE: FloatParam {
            label: "Falloff distance",
            unit: "× set radius",
            min: 0.1,
            max: 8.0,
            default: 1.5,
            logarithmic: false,
            keyable: false,
            stage: Stage::Ssao,
            help: "A blocker this far in front of a sample point (in units of the set's radius) no longer occludes",
        },
        falloff_exponent: f32 = FALLOFF_EXPONENT: FloatParam {
            label: "Falloff shape",
            unit: "exponent",
            min: 0.25,
            max: 8.0,
            default: 1.0,
            logarithmic: false,
            keyable: false,
            stage: Stage::Ssao,
            help: "Shape of the occlusion falloff (1 = linear; higher = only close blockers occlude)",
        },
        max_screen_radius_px: f32 = MAX_SCREEN_RADIUS_PX: FloatParam {
            label: "Limiter",
            unit: "px",
            min: 2.0,
            max: 512.0,
            default: 80.0,
            logarithmic: true,
            keyable: false,
            stage: Stage::Ssao,
            help: "Largest screen-space extent of an offset vector, in output pixels (close-ups stay sampled and fast)",
        },
        blur_depth_threshold: f32 = BLUR_DEPTH_THRESHOLD: FloatParam {
            label: "Blur depth threshold",
            unit: "× depth",
            min: 0.001,
            max: 1.0,
            default: 0.04,
            logarithmic: true,
            keyable: false,
            stage: Stage::Ssao,
            help: "A blur tap whose depth differs from the centre's by more than this fraction of its depth gets no weight",
        },
        blur_normal_threshold: f32 = BLUR_NORMAL_THRESHOLD: FloatParam {
            label: "Blur normal threshold",
            unit: "cosine",
            min: -1.0,
            max: 1.0,
            default: 0.8,
            logarithmic: false,
            keyable: false,
            stage: Stage::Ssao,
            help: "A blur tap whose normal has a dot product with the centre's normal below this gets no weight",
        },
        apply: AoApply = APPLY: ChoiceParam<AoApply> {
            label: "Apply to",
            default: AoApply::AmbientOnly,
            keyable: false,
            stage: Stage::Lighting,
            help: "Which lighting the AO term darkens",
        },
        strength: f32 = STRENGTH: FloatParam {
            label: "Strength",
            unit: "",
            min: 0.0,
            max: 1.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Ssao,
            help: "Blend between no AO (0) and the full term (1)",
        },
        reference_samples: u32 = REFERENCE_SAMPLES: UIntParam {
            label: "Reference rays",
            unit: "per pixel",
            min: 64,
            max: 4096,
            default: 512,
            allowed: &[],
            keyable: false,
            stage: Stage::View,
            help: "Samples per pixel of the slow brute-force reference view (ssao-reference)",
        },
    }
}

impl SsaoSettings {
    /// (samples, full resolution, blur passes): what the renderer uses.
    pub fn effective(&self) -> (u32, bool, u32) {
        (self.sample_count, self.full_resolution, self.blur_passes)
    }

    /// Choose a tier: its values are written into the three fields it sets (Custom keeps
    /// them as they are).
    pub fn set_quality(&mut self, quality: SsaoQuality) {
        self.quality = quality;
        if let Some((samples, full_resolution, blur_passes)) = quality.preset() {
            self.sample_count = samples;
            self.full_resolution = full_resolution;
            self.blur_passes = blur_passes;
        }
    }

    /// The fields whose values differ from what the chosen tier sets, as
    /// `(key, value in the fields, the tier's value)`.
    pub fn tier_mismatches(&self) -> Vec<(&'static str, String, String)> {
        let Some((samples, full_resolution, blur_passes)) = self.quality.preset() else { return Vec::new() };
        let mut out = Vec::new();
        if self.sample_count != samples {
            out.push((Self::SAMPLE_COUNT.key, self.sample_count.to_string(), samples.to_string()));
        }
        if self.full_resolution != full_resolution {
            out.push((Self::FULL_RESOLUTION.key, self.full_resolution.to_string(), full_resolution.to_string()));
        }
        if self.blur_passes != blur_passes {
            out.push((Self::BLUR_PASSES.key, self.blur_passes.to_string(), blur_passes.to_string()));
        }
        out
    }

    /// Samples in the wide set (the rest are tight).
    pub fn wide_count(&self, samples: u32) -> u32 {
        let wide = (samples as f32 * self.wide_fraction).round() as u32;
        wide.min(samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choosing_a_tier_writes_its_fields() {
        let mut s = SsaoSettings::default();
        assert!(s.tier_mismatches().is_empty(), "the defaults are the Medium tier");
        s.set_quality(SsaoQuality::Ultra);
        assert_eq!(s.effective(), (32, true, 3));
        s.set_quality(SsaoQuality::Custom);
        assert_eq!(s.effective(), (32, true, 3), "Custom keeps the values");
        s.quality = SsaoQuality::Low;
        assert_eq!(s.tier_mismatches().len(), 3);
    }
}
