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

use serde::{Deserialize, Serialize};

use super::{BoolParam, FloatParam, RangeIssue};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofSettings {
    /// See [`DofSettings::ENABLED`].
    pub enabled: bool,
    /// See [`DofSettings::DOF_AMOUNT`].
    pub dof_amount: f32,
    /// See [`DofSettings::FOCAL_DEPTH_M`].
    pub focal_depth_m: f32,
    /// See [`DofSettings::NO_BLUR_RANGE_M`].
    pub no_blur_range_m: f32,
    /// See [`DofSettings::MAX_BLUR_RANGE_M`].
    pub max_blur_range_m: f32,
    /// See [`DofSettings::NEAR_ENABLED`].
    pub near_enabled: bool,
    /// See [`DofSettings::NEAR_AMOUNT`].
    pub near_amount: f32,
    /// See [`DofSettings::NEAR_NO_BLUR_RANGE_M`].
    pub near_no_blur_range_m: f32,
    /// See [`DofSettings::NEAR_MAX_BLUR_RANGE_M`].
    pub near_max_blur_range_m: f32,
    /// See [`DofSettings::MAX_BLUR_RADIUS_PX`].
    pub max_blur_radius_px: f32,
}

/// Smallest gap [`DofSettings::clamped`] leaves between a no-blur range and its max-blur
/// range.
const MIN_RANGE_GAP_M: f32 = 0.01;

impl DofSettings {
    /// Key of this section in the look file.
    pub const SECTION: &'static str = "dof";

    pub const ENABLED: BoolParam = BoolParam {
        key: "enabled",
        label: "Depth of field",
        default: true,
        help: "Blur by circle of confusion from depth: three Gaussian levels blended with the sharp image",
    };
    pub const DOF_AMOUNT: FloatParam = FloatParam {
        key: "dof_amount",
        label: "Amount",
        unit: "factor",
        min: 0.0,
        max: 4.0,
        default: 1.0,
        help: "The talk's DofAmount: scales the circle of confusion before it is saturated to 1 (0 = no blur; above 1 the full blur is reached sooner)",
    };
    pub const FOCAL_DEPTH_M: FloatParam = FloatParam {
        key: "focal_depth_m",
        label: "Focal depth",
        unit: "m",
        min: 0.0,
        max: 10000.0,
        default: 36.0,
        help: "Depth (distance along the view axis) of the focal point",
    };
    pub const NO_BLUR_RANGE_M: FloatParam = FloatParam {
        key: "no_blur_range_m",
        label: "No-blur range",
        unit: "m",
        min: 0.0,
        max: 10000.0,
        default: 4.0,
        help: "Distance behind the focal depth that stays sharp",
    };
    pub const MAX_BLUR_RANGE_M: FloatParam = FloatParam {
        key: "max_blur_range_m",
        label: "Max-blur range",
        unit: "m",
        min: 0.0,
        max: 10000.0,
        default: 40.0,
        help: "Distance behind the focal depth where the blur reaches its maximum (times the amount); must be greater than the no-blur range",
    };
    pub const NEAR_ENABLED: BoolParam = BoolParam {
        key: "near_enabled",
        label: "Near blur",
        default: false,
        help: "Also blur objects in front of the focal point, with their own ranges (an extension of the talk, which blurs only behind it)",
    };
    pub const NEAR_AMOUNT: FloatParam = FloatParam {
        key: "near_amount",
        label: "Near amount",
        unit: "factor",
        min: 0.0,
        max: 4.0,
        default: 1.0,
        help: "DofAmount for the near field: scales the near circle of confusion before it is saturated to 1",
    };
    pub const NEAR_NO_BLUR_RANGE_M: FloatParam = FloatParam {
        key: "near_no_blur_range_m",
        label: "Near no-blur range",
        unit: "m",
        min: 0.0,
        max: 10000.0,
        default: 4.0,
        help: "Distance in front of the focal depth that stays sharp",
    };
    pub const NEAR_MAX_BLUR_RANGE_M: FloatParam = FloatParam {
        key: "near_max_blur_range_m",
        label: "Near max-blur range",
        unit: "m",
        min: 0.0,
        max: 10000.0,
        default: 20.0,
        help: "Distance in front of the focal depth where the near blur reaches its maximum; must be greater than the near no-blur range",
    };
    pub const MAX_BLUR_RADIUS_PX: FloatParam = FloatParam {
        key: "max_blur_radius_px",
        label: "Max blur radius",
        unit: "px at 720 lines",
        min: 1.0,
        max: 64.0,
        default: 20.0,
        help: "Radius (two standard deviations) of the widest of the three Gaussian blur levels, in pixels of a 720-line image; it scales with the image height so the look is the same at every size",
    };

    /// Every float field with its descriptor, in file order.
    pub fn floats(&self) -> [(FloatParam, f32); 8] {
        [
            (Self::DOF_AMOUNT, self.dof_amount),
            (Self::FOCAL_DEPTH_M, self.focal_depth_m),
            (Self::NO_BLUR_RANGE_M, self.no_blur_range_m),
            (Self::MAX_BLUR_RANGE_M, self.max_blur_range_m),
            (Self::NEAR_AMOUNT, self.near_amount),
            (Self::NEAR_NO_BLUR_RANGE_M, self.near_no_blur_range_m),
            (Self::NEAR_MAX_BLUR_RANGE_M, self.near_max_blur_range_m),
            (Self::MAX_BLUR_RADIUS_PX, self.max_blur_radius_px),
        ]
    }

    /// The circle of confusion at `depth_m` (see [`crate::reference::dof::coc`]).
    pub fn coc(&self, depth_m: f32) -> f32 {
        crate::reference::dof::coc(depth_m, self)
    }

    pub(super) fn check(&self, issues: &mut Vec<RangeIssue>) {
        let p = |key: &str| format!("{}.{key}", Self::SECTION);
        for (param, v) in self.floats() {
            param.check(p(param.key), v, issues);
        }
        // The talk's formula divides by MaxBlurRange - NoBlurRange: a max-blur range at or
        // in front of the no-blur range has no meaning (the blur would never ramp up).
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
            // Only when both are in range (out-of-range or NaN values are reported above).
            if no_blur.contains(no_blur_v) && max_blur.contains(max_blur_v) && max_blur_v <= no_blur_v {
                let path = p(max_blur.key);
                issues.push(RangeIssue {
                    message: format!(
                        "{path} = {max_blur_v} must be greater than {} = {no_blur_v} (the blur ramps up between the two, from sharp to full)",
                        p(no_blur.key)
                    ),
                    path,
                });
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
        let (no_blur, max_blur) = pair(
            Self::NO_BLUR_RANGE_M.clamp(self.no_blur_range_m),
            Self::MAX_BLUR_RANGE_M.clamp(self.max_blur_range_m),
            Self::MAX_BLUR_RANGE_M.max,
        );
        let (near_no_blur, near_max_blur) = pair(
            Self::NEAR_NO_BLUR_RANGE_M.clamp(self.near_no_blur_range_m),
            Self::NEAR_MAX_BLUR_RANGE_M.clamp(self.near_max_blur_range_m),
            Self::NEAR_MAX_BLUR_RANGE_M.max,
        );
        DofSettings {
            enabled: self.enabled,
            dof_amount: Self::DOF_AMOUNT.clamp(self.dof_amount),
            focal_depth_m: Self::FOCAL_DEPTH_M.clamp(self.focal_depth_m),
            no_blur_range_m: no_blur,
            max_blur_range_m: max_blur,
            near_enabled: self.near_enabled,
            near_amount: Self::NEAR_AMOUNT.clamp(self.near_amount),
            near_no_blur_range_m: near_no_blur,
            near_max_blur_range_m: near_max_blur,
            max_blur_radius_px: Self::MAX_BLUR_RADIUS_PX.clamp(self.max_blur_radius_px),
        }
    }
}

impl Default for DofSettings {
    fn default() -> Self {
        DofSettings {
            enabled: Self::ENABLED.default,
            dof_amount: Self::DOF_AMOUNT.default,
            focal_depth_m: Self::FOCAL_DEPTH_M.default,
            no_blur_range_m: Self::NO_BLUR_RANGE_M.default,
            max_blur_range_m: Self::MAX_BLUR_RANGE_M.default,
            near_enabled: Self::NEAR_ENABLED.default,
            near_amount: Self::NEAR_AMOUNT.default,
            near_no_blur_range_m: Self::NEAR_NO_BLUR_RANGE_M.default,
            near_max_blur_range_m: Self::NEAR_MAX_BLUR_RANGE_M.default,
            max_blur_radius_px: Self::MAX_BLUR_RADIUS_PX.default,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::{LookSettings, SettingsError};

    #[test]
    fn defaults_are_valid_and_in_range() {
        let d = DofSettings::default();
        let mut issues = Vec::new();
        d.check(&mut issues);
        assert!(issues.is_empty(), "{issues:?}");
        for (p, _) in d.floats() {
            assert!(p.contains(p.default), "{}", p.key);
        }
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
        let mut issues = Vec::new();
        c.check(&mut issues);
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(c.dof_amount, 1.0);
        assert_eq!(c.max_blur_radius_px, 64.0);
        assert!(c.max_blur_range_m > 7.0 && c.no_blur_range_m == 7.0);
        assert!(c.near_max_blur_range_m > c.near_no_blur_range_m);
    }
}
