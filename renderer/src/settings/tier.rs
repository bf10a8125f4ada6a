//! Whole-frame quality tiers, as the talk scales one renderer from a Radeon 9800 to the
//! latest GPUs: each tier sets only the look's cost parameters (shadow-map size and
//! filtering, translucent shadows, SSAO's tier, depth of field on or off) and keeps every
//! artistic one (exposure, grading, light intensities, the focus). `lookdev bench --tiers`
//! measures what each costs; `--tier` applies one to any command's look.

use serde::{Deserialize, Serialize};

use super::{LookSettings, SsaoQuality};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FrameTier {
    /// The low end: 1024² sun shadows with a small filter, no translucent shadows, no SSAO,
    /// no depth of field.
    Low,
    /// 2048² shadows, translucent shadows, SSAO's Low tier (8 samples, quarter size), DoF.
    Medium,
    /// The default look's costs: 2048² shadows, SSAO Medium (16 samples, quarter size), DoF.
    High,
    /// 4096² shadows with the wide filter, SSAO Ultra (32 samples at full size), DoF.
    Ultra,
}

impl FrameTier {
    pub const ALL: [FrameTier; 4] = [FrameTier::Low, FrameTier::Medium, FrameTier::High, FrameTier::Ultra];

    pub fn name(self) -> &'static str {
        match self {
            FrameTier::Low => "low",
            FrameTier::Medium => "medium",
            FrameTier::High => "high",
            FrameTier::Ultra => "ultra",
        }
    }

    /// What the tier sets, in one line (tooltips, `--help`).
    pub fn help(self) -> &'static str {
        match self {
            FrameTier::Low => "1024 shadow map, 1-texel filter, no translucent shadows, SSAO off, DoF off",
            FrameTier::Medium => "2048 shadow map, translucent shadows, SSAO Low, DoF on",
            FrameTier::High => "2048 shadow map, translucent shadows, SSAO Medium, DoF on (the default look)",
            FrameTier::Ultra => "4096 shadow map, 2-texel filter, translucent shadows, SSAO Ultra, DoF on",
        }
    }

    /// `look` with this tier's cost parameters.
    pub fn apply(self, look: &LookSettings) -> LookSettings {
        let mut out = look.clone();
        let (shadow_map_size, pcf_texels, translucent, ssao, dof) = match self {
            FrameTier::Low => (1024, 1.0, false, None, false),
            FrameTier::Medium => (2048, 1.5, true, Some(SsaoQuality::Low), true),
            FrameTier::High => (2048, 1.5, true, Some(SsaoQuality::Medium), true),
            FrameTier::Ultra => (4096, 2.0, true, Some(SsaoQuality::Ultra), true),
        };
        out.lighting.shadow_map_size = shadow_map_size;
        out.lighting.shadow_pcf_radius_texels = pcf_texels;
        out.lighting.translucent_shadows = translucent;
        out.ssao.enabled = ssao.is_some();
        if let Some(quality) = ssao {
            out.ssao.set_quality(quality);
        }
        out.dof.enabled = dof;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiers_set_costs_and_keep_the_look() {
        let mut look = LookSettings::default();
        look.tonemap.exposure_ev = 1.25;
        look.lighting.sun_intensity = 0.7;
        for tier in FrameTier::ALL {
            let tiered = tier.apply(&look);
            assert!(tiered.validate().is_empty(), "{}: {:?}", tier.name(), tiered.validate());
            assert_eq!(tiered.tonemap, look.tonemap, "{} keeps the tone mapping", tier.name());
            assert_eq!(tiered.lighting.sun_intensity, 0.7);
        }
        let high = FrameTier::High.apply(&LookSettings::default());
        let d = LookSettings::default();
        assert_eq!(
            (high.lighting.shadow_map_size, high.ssao.quality, high.dof.enabled),
            (2048, d.ssao.quality, d.dof.enabled)
        );
        let low = FrameTier::Low.apply(&look);
        assert!(!low.ssao.enabled && !low.dof.enabled && !low.lighting.translucent_shadows);
        let ultra = FrameTier::Ultra.apply(&look);
        assert!(ultra.ssao.effective().1, "Ultra's SSAO runs at full size");
        assert_eq!(ultra.lighting.shadow_map_size, 4096);
    }
}
