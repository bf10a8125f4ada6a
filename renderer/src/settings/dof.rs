//! Depth-of-field settings (the talk's "Depth of Field" slides): the circle-of-confusion
//! curve, an optional near-field extension and the width of the widest blur level. Units,
//! ranges and defaults live in the descriptors; the curve itself is
//! [`crate::reference::dof::coc`].
//!
//! The talk's curve, per pixel, from its linear depth (all depths in scene units, metres):
//!
//! ```text
//! CoC = saturate(DofAmount * max(0, Depth - FocalDepth - NoBlurRange) / (MaxBlurRange - NoBlurRange))
//! ```
//!
//! `NoBlurRange` and `MaxBlurRange` are both measured behind the focal depth: the image is
//! sharp up to `FocalDepth + NoBlurRange` and the CoC reaches `DofAmount` (saturated to 1)
//! at `FocalDepth + MaxBlurRange`. `MaxBlurRange <= NoBlurRange` is rejected by
//! validation; the shader also guards the division so a bad value can never divide by zero.
//! The near field (off by default, so that the talk's formula is the default) mirrors the
//! curve in front of the focal depth; see [`crate::reference::dof`].
//!
//! The defaults focus on the built-in `game` scene's camera target (36 m away), with the
//! far part of its view gently blurred; a story shot sets its own focus (the editor's focus
//! tools write `focal_depth_m`).

use super::RangeIssue;
use super::param::{Stage, look_section};

look_section! {
    /// Depth of field.
    pub struct DofSettings in "dof" {
        enabled: bool = ENABLED: BoolParam {
            label: "Depth of field",
            default: true,
            keyable: false,
            stage: Stage::Dof,
            help: "Blur by circle of confusion from depth: three Gaussian levels blended with the sharp image",
        },
        dof_amount: f32 = DOF_AMOUNT: FloatParam {
            label: "Amount",
            unit: "factor",
            min: 0.0,
            max: 4.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Dof,
            help: "The talk's DofAmount: scales the circle of confusion before it is saturated to 1 (0 = no blur; above 1 the full blur is reached sooner)",
        },
        focal_depth_m: f32 = FOCAL_DEPTH_M: FloatParam {
            label: "Focal depth",
            unit: "m",
            min: 0.0,
            max: 10000.0,
            default: 36.0,
            logarithmic: true,
            keyable: true,
            stage: Stage::Dof,
            help: "Depth (distance along the view axis) of the focal point",
        },
        no_blur_range_m: f32 = NO_BLUR_RANGE_M: FloatParam {
            label: "No-blur range",
            unit: "m",
            min: 0.0,
            max: 10000.0,
            default: 4.0,
            logarithmic: true,
            keyable: true,
            stage: Stage::Dof,
            help: "Distance behind the focal depth that stays sharp",
        },
        max_blur_range_m: f32 = MAX_BLUR_RANGE_M: FloatParam {
            label: "Max-blur range",
            unit: "m",
            min: 0.0,
            max: 10000.0,
            default: 40.0,
            logarithmic: true,
            keyable: true,
            stage: Stage::Dof,
            help: "Distance behind the focal depth where the blur reaches its maximum (times the amount); must be greater than the no-blur range",
        },
        near_enabled: bool = NEAR_ENABLED: BoolParam {
            label: "Near blur",
            default: false,
            keyable: false,
            stage: Stage::Dof,
            help: "Also blur objects in front of the focal point, with their own ranges (an extension of the talk, which blurs only behind it)",
        },
        near_amount: f32 = NEAR_AMOUNT: FloatParam {
            label: "Near amount",
            unit: "factor",
            min: 0.0,
            max: 4.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Dof,
            help: "DofAmount for the near field: scales the near circle of confusion before it is saturated to 1",
        },
        near_no_blur_range_m: f32 = NEAR_NO_BLUR_RANGE_M: FloatParam {
            label: "Near no-blur range",
            unit: "m",
            min: 0.0,
            max: 10000.0,
            default: 4.0,
            logarithmic: true,
            keyable: true,
            stage: Stage::Dof,
            help: "Distance in front of the focal depth that stays sharp",
        },
        near_max_blur_range_m: f32 = NEAR_MAX_BLUR_RANGE_M: FloatParam {
            label: "Near max-blur range",
            unit: "m",
            min: 0.0,
            max: 10000.0,
            default: 20.0,
            logarithmic: true,
            keyable: true,
            stage: Stage::Dof,
            help: "Distance in front of the focal depth where the near blur reaches its maximum; must be greater than the near no-blur range",
        },
        max_blur_radius_px: f32 = MAX_BLUR_RADIUS_PX: FloatParam {
            label: "Max blur radius",
            unit: "px at 720 lines",
            min: 1.0,
            max: 64.0,
            default: 20.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::Dof,
            help: "Radius (two standard deviations) of the widest of the three Gaussian blur levels, in pixels of a 720-line image; it scales with the image height so the look is the same at every size",
        },
    }
}

/// Smallest gap [`DofSettings::clamped`] leaves between a no-blur range and its max-blur
/// range.
const MIN_RANGE_GAP_M: f32 = 0.01;

impl DofSettings {
    /// The rule one field's range cannot say: each max-blur range must lie beyond its
    /// no-blur range (the talk's formula divides by their difference).
    pub(super) fn check_pairs(&self, issues: &mut Vec<RangeIssue>) {
        let pairs = [
            (Self::NO_BLUR_RANGE_M, self.no_blur_range_m, Self::MAX_BLUR_RANGE_M, self.max_blur_range_m),
            (
                Self::NEAR_NO_BLUR_RANGE_M,
                self.near_no_blur_range_m,
                Self::NEAR_MAX_BLUR_RANGE_M,
                self.near_max_blur_range_m,
            ),
        ];
        for (no_blur, no_blur_v, max_blur, max_blur_v) in pairs {
            // Only when both are in range (out-of-range or NaN values are reported already).
            if no_blur.contains(no_blur_v) && max_blur.contains(max_blur_v) && max_blur_v <= no_blur_v {
                issues.push(RangeIssue::new(
                    max_blur.path,
                    format!(
                        "{} = {max_blur_v} must be greater than {} = {no_blur_v} (the blur ramps up between the two, from sharp to full)",
                        max_blur.path, no_blur.path
                    ),
                ));
            }
        }
    }

    /// A copy with every value in range and each max-blur range greater than its no-blur
    /// range (the max-blur range moves; at the top of the range the no-blur range does).
    pub fn clamped(&self) -> DofSettings {
        fn pair(no_blur: f32, max_blur: f32, top: f32) -> (f32, f32) {
            if max_blur > no_blur {
                (no_blur, max_blur)
            } else if no_blur + MIN_RANGE_GAP_M <= top {
                (no_blur, no_blur + MIN_RANGE_GAP_M)
            } else {
                (top - MIN_RANGE_GAP_M, top)
            }
        }
        let mut d = super::clamp_fields(self, Self::SECTION, Self::get, Self::set);
        (d.no_blur_range_m, d.max_blur_range_m) =
            pair(d.no_blur_range_m, d.max_blur_range_m, Self::MAX_BLUR_RANGE_M.max);
        (d.near_no_blur_range_m, d.near_max_blur_range_m) =
            pair(d.near_no_blur_range_m, d.near_max_blur_range_m, Self::NEAR_MAX_BLUR_RANGE_M.max);
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::{LookSettings, SettingsError};

    #[test]
    fn defaults_are_valid_and_in_range() {
        let d = DofSettings::default();
        let look = LookSettings { dof: d.clone(), ..Default::default() };
        assert!(look.validate().is_empty(), "{:?}", look.validate());
        assert!(!d.near_enabled, "the talk's far-only curve is the default");
    }

    #[test]
    fn max_blur_at_or_before_no_blur_is_rejected_with_both_fields_named() {
        let mut look = LookSettings::default();
        look.dof.no_blur_range_m = 3.0;
        look.dof.max_blur_range_m = 2.0;
        let issues = look.validate();
        assert_eq!(issues.len(), 1, "{issues:?}");
        assert_eq!(issues[0].path, "dof.max_blur_range_m");
        assert!(
            issues[0].message.starts_with("dof.max_blur_range_m = 2 must be greater than dof.no_blur_range_m = 3"),
            "{}",
            issues[0].message
        );
        // Equal is rejected too: the formula would divide by zero.
        look.dof.max_blur_range_m = 3.0;
        assert_eq!(look.validate().len(), 1);
        // The near pair likewise.
        let mut look = LookSettings::default();
        look.dof.near_no_blur_range_m = 5.0;
        look.dof.near_max_blur_range_m = 1.0;
        let issues = look.validate();
        assert_eq!(issues.len(), 1, "{issues:?}");
        assert_eq!(issues[0].path, "dof.near_max_blur_range_m");
        assert!(issues[0].message.contains("dof.near_no_blur_range_m = 5"), "{}", issues[0].message);
    }

    #[test]
    fn a_bad_pair_in_a_file_is_located_at_the_max_blur_value() {
        let mut look = LookSettings::default();
        look.dof.no_blur_range_m = 3.0;
        look.dof.max_blur_range_m = 2.0;
        let text = look.to_ron_string();
        let err = LookSettings::from_ron_str(&text, "shot.look.ron").unwrap_err();
        let SettingsError::Invalid { issues } = &err else { panic!("{err}") };
        let pos = issues[0].location.pos.expect("located");
        let line = text.lines().nth(pos.line - 1).unwrap();
        assert!(line.trim_start().starts_with("max_blur_range_m:"), "{line}");
        let rest: String = line.chars().skip(pos.column - 1).collect();
        assert!(rest.starts_with("2.0"), "{rest}");
        assert!(
            err.to_string().starts_with(&format!(
                "shot.look.ron:{}:{}: dof.max_blur_range_m = 2 must be greater than dof.no_blur_range_m = 3",
                pos.line, pos.column
            )),
            "{err}"
        );
    }

    #[test]
    fn out_of_range_dof_values_are_located() {
        let text = LookSettings::default().to_ron_string().replace("dof_amount: 1.0", "dof_amount: 9.0");
        let err = LookSettings::from_ron_str(&text, "a.look.ron").unwrap_err();
        let msg = err.to_string();
        let line = text.lines().position(|l| l.contains("dof_amount: 9.0")).unwrap() + 1;
        assert!(msg.starts_with(&format!("a.look.ron:{line}:")), "{msg}");
        assert!(msg.contains("dof.dof_amount = 9 is outside its range 0 to 4 (factor)"), "{msg}");
    }

    #[test]
    fn clamped_repairs_ranges_and_pairs() {
        let mut d = DofSettings { dof_amount: f32::NAN, max_blur_radius_px: 1000.0, ..Default::default() };
        d.no_blur_range_m = 7.0;
        d.max_blur_range_m = 7.0;
        d.near_no_blur_range_m = 10000.0;
        d.near_max_blur_range_m = 2.0;
        let c = d.clamped();
        let look = LookSettings { dof: c.clone(), ..Default::default() };
        assert!(look.validate().is_empty(), "{:?}", look.validate());
        assert_eq!(c.dof_amount, 1.0);
        assert_eq!(c.max_blur_radius_px, 64.0);
        assert!(c.max_blur_range_m > 7.0 && c.no_blur_range_m == 7.0);
        assert!(c.near_max_blur_range_m > c.near_no_blur_range_m);
    }
}
