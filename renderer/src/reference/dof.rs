//! CPU reference for the depth of field (shaders/dof.wgsl): the circle of confusion, the
//! blur widths of the three levels, the four-way blend and the depth-ordering rule.
//!
//! Circle of confusion (CoC, 0 = sharp, 1 = the widest blur level), from the pixel's linear
//! view depth `d` in scene units. Far field, the talk's formula:
//!
//! ```text
//! far(d)  = saturate(DofAmount  * max(0, d - FocalDepth - NoBlurRange)     / max(MaxBlurRange - NoBlurRange, 1e-4))
//! ```
//!
//! Near field (our extension, off unless `near_enabled`), the same curve mirrored in front
//! of the focal point, with its own amount and ranges measured towards the camera:
//!
//! ```text
//! near(d) = saturate(NearAmount * max(0, FocalDepth - d - NearNoBlurRange) / max(NearMaxBlurRange - NearNoBlurRange, 1e-4))
//! CoC(d)  = max(far(d), near(d))       (at most one of them is non-zero)
//! ```
//!
//! With DoF disabled the CoC is 0 everywhere. The `1e-4` guard only matters for settings
//! that validation rejects (a max-blur range not beyond its no-blur range).
//!
//! Blur levels: level k (k = 1, 2, 3) is a Gaussian of standard deviation
//! `sigma_k = (max_blur_radius_px / 2) * (k / 3) * (height / 720)` output pixels, so the
//! blur width grows linearly with the CoC and keeps its size relative to the frame at every
//! resolution. A pixel whose (effective) CoC is `c` sits at blend position `p = 3c` between
//! level `floor(p)` and the next (level 0 is the sharp source): see [`blend_weights`].
//!
//! Depth ordering (the talk's "Depth ordering of blurriness"): where the blurred depth map
//! (the area's average depth) is closer than the pixel's own depth by more than
//! [`BEHIND_TOLERANCE`] of it, the pixel is behind its neighbours and takes the larger of its
//! own CoC and the blurred CoC map (it accepts their halo, and is never made sharper than
//! its own CoC); otherwise it keeps its own CoC: see [`effective_coc`].

use crate::settings::DofSettings;

/// Number of blurred levels (the sharp source is a fourth, level 0).
pub const LEVELS: usize = 3;

/// The 720-line image the blur radius is specified at.
pub const REFERENCE_HEIGHT_PX: f32 = 720.0;

/// Relative depth difference below which a pixel is not "behind" its neighbourhood
/// (0.2 %: flat surfaces stay on their own CoC despite rounding).
pub const BEHIND_TOLERANCE: f32 = 0.002;

/// Smallest divisor of the ramps (settings that validation rejects only).
const MIN_RAMP_M: f32 = 1e-4;

fn saturate(x: f32) -> f32 {
    x.clamp(0.0, 1.0)
}

/// The talk's far-field CoC.
pub fn far_coc(depth_m: f32, s: &DofSettings) -> f32 {
    let ramp = (s.max_blur_range_m - s.no_blur_range_m).max(MIN_RAMP_M);
    saturate(s.dof_amount * (depth_m - s.focal_depth_m - s.no_blur_range_m).max(0.0) / ramp)
}

/// The near-field CoC (0 unless `near_enabled`).
pub fn near_coc(depth_m: f32, s: &DofSettings) -> f32 {
    if !s.near_enabled {
        return 0.0;
    }
    let ramp = (s.near_max_blur_range_m - s.near_no_blur_range_m).max(MIN_RAMP_M);
    saturate(s.near_amount * (s.focal_depth_m - depth_m - s.near_no_blur_range_m).max(0.0) / ramp)
}

/// The CoC at `depth_m`: what the `coc` view holds (0 with DoF off).
pub fn coc(depth_m: f32, s: &DofSettings) -> f32 {
    if !s.enabled {
        return 0.0;
    }
    far_coc(depth_m, s).max(near_coc(depth_m, s))
}

/// The worked example the formulas are checked on, here and by the game export's curve:
/// focus at 10 m; the far ramp from 12 m to 16 m at amount 1, so `far_coc(13 m) = 0.25`;
/// the near ramp from 9 m to 5 m at amount 0.5, so `near_coc(7 m) = 0.25`.
pub fn worked_example() -> DofSettings {
    DofSettings {
        focal_depth_m: 10.0,
        no_blur_range_m: 2.0,
        max_blur_range_m: 6.0,
        dof_amount: 1.0,
        near_enabled: true,
        near_no_blur_range_m: 1.0,
        near_max_blur_range_m: 5.0,
        near_amount: 0.5,
        ..Default::default()
    }
}

/// Standard deviations of the three levels, in output pixels of an image `height_px` tall.
pub fn level_sigmas_px(s: &DofSettings, height_px: u32) -> [f32; LEVELS] {
    let widest = s.max_blur_radius_px * 0.5 * height_px as f32 / REFERENCE_HEIGHT_PX;
    std::array::from_fn(|i| widest * (i + 1) as f32 / LEVELS as f32)
}

/// Weights of (sharp, level 1, level 2, level 3) for CoC `c`: linear between the two levels
/// that `3c` falls between; they sum to 1.
pub fn blend_weights(c: f32) -> [f32; LEVELS + 1] {
    let p = saturate(c) * LEVELS as f32;
    let i = (p.floor() as usize).min(LEVELS - 1);
    let t = p - i as f32;
    let mut w = [0.0; LEVELS + 1];
    w[i] = 1.0 - t;
    w[i + 1] = t;
    w
}

/// Whether a pixel at `depth_m` is behind its neighbourhood, whose average depth is
/// `blurred_depth_m`.
pub fn is_behind(depth_m: f32, blurred_depth_m: f32) -> bool {
    blurred_depth_m < depth_m * (1.0 - BEHIND_TOLERANCE)
}

/// The CoC the blend uses: the blurred CoC map's value where the pixel is behind its
/// neighbours (but never less than its own), its own CoC otherwise.
pub fn effective_coc(own_coc: f32, depth_m: f32, blurred_coc: f32, blurred_depth_m: f32) -> f32 {
    if is_behind(depth_m, blurred_depth_m) { own_coc.max(blurred_coc) } else { own_coc }
}

/// Standard deviation, in texels of a target `ratio` times smaller per side, of the Gaussian
/// that gives `sigma_out_px` output pixels once the box downsample that fed the target
/// (variance `(ratio^2 - 1) / 12`) and the bilinear upsample that reads it (a tent of
/// half-width `ratio`, variance `ratio^2 / 6`) are accounted for; 0 when those two alone
/// are wider.
pub fn working_sigma(sigma_out_px: f32, ratio: u32) -> f32 {
    let r = ratio as f32;
    let already = (r * r - 1.0) / 12.0 + r * r / 6.0;
    (sigma_out_px * sigma_out_px - already).max(0.0).sqrt() / r
}

/// Normalised 1D Gaussian taps for `sigma` texels, from -r to r with r = ceil(3 sigma)
/// (at most `max_radius`); a single tap of 1 when sigma is (almost) zero.
pub fn gaussian_taps(sigma: f32, max_radius: u32) -> Vec<f32> {
    if sigma < 0.05 {
        return vec![1.0];
    }
    let r = ((3.0 * sigma).ceil() as u32).min(max_radius) as i32;
    let w: Vec<f32> = (-r..=r).map(|i| (-(i * i) as f32 / (2.0 * sigma * sigma)).exp()).collect();
    let sum: f32 = w.iter().sum();
    w.into_iter().map(|x| x / sum).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_talk_curve_at_known_depths() {
        let s = DofSettings { near_enabled: false, ..worked_example() };
        assert_eq!(coc(5.0, &s), 0.0);
        assert_eq!(coc(12.0, &s), 0.0);
        assert!((coc(13.0, &s) - 0.25).abs() < 1e-6);
        assert!((coc(16.0, &s) - 1.0).abs() < 1e-6);
        assert_eq!(coc(100.0, &s), 1.0);
        let off = DofSettings { enabled: false, ..s };
        assert_eq!(coc(100.0, &off), 0.0);
    }

    #[test]
    fn the_near_curve_mirrors_it() {
        let s = worked_example();
        assert_eq!(coc(9.0, &s), 0.0);
        // 10 - 7 - 1 = 2 of a 4 m ramp, times 0.5.
        assert!((coc(7.0, &s) - 0.25).abs() < 1e-6);
        // 10 - 5 - 1 = 4: the whole ramp, times 0.5; saturated further in front.
        assert!((coc(5.0, &s) - 0.5).abs() < 1e-6);
        assert_eq!(coc(0.0, &s), 1.0);
    }

    #[test]
    fn a_degenerate_ramp_never_divides_by_zero() {
        let s = DofSettings { no_blur_range_m: 3.0, max_blur_range_m: 3.0, ..worked_example() };
        assert!(coc(20.0, &s).is_finite());
        assert_eq!(coc(20.0, &s), 1.0);
        assert_eq!(coc(12.0, &s), 0.0);
    }

    #[test]
    fn blend_weights_sum_to_one_and_walk_the_levels() {
        assert_eq!(blend_weights(0.0), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(blend_weights(1.0), [0.0, 0.0, 0.0, 1.0]);
        let w = blend_weights(0.5);
        assert!((w[1] - 0.5).abs() < 1e-6 && (w[2] - 0.5).abs() < 1e-6);
        for i in 0..=100 {
            let w = blend_weights(i as f32 / 100.0);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn depth_ordering_takes_the_blurred_coc_only_behind() {
        assert_eq!(effective_coc(0.0, 10.0, 0.6, 6.0), 0.6);
        assert_eq!(effective_coc(0.0, 10.0, 0.6, 14.0), 0.0);
        assert_eq!(effective_coc(0.8, 10.0, 0.3, 6.0), 0.8);
        assert_eq!(effective_coc(0.0, 10.0, 0.6, 10.0), 0.0);
    }

    #[test]
    fn level_sigmas_scale_with_height() {
        let s = DofSettings { max_blur_radius_px: 24.0, ..Default::default() };
        assert_eq!(level_sigmas_px(&s, 720), [4.0, 8.0, 12.0]);
        assert_eq!(level_sigmas_px(&s, 360), [2.0, 4.0, 6.0]);
        let taps = gaussian_taps(2.0, 64);
        assert_eq!(taps.len(), 13);
        assert!((taps.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    }
}
