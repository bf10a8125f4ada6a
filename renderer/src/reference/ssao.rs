//! CPU reference for the SSAO building blocks that the shaders implement: the sample
//! kernel (generated here and uploaded, so CPU and GPU use the same vectors), the occlusion
//! function, the limiter, and the bilateral blur weights. Tests compare GPU results with
//! these and the shader comments point here.

/// The talk's occlusion function for one sample. `delta_m` is how far the surface stored in
/// the depth map lies in front of the sample point (positive = in front, i.e. a blocker;
/// negative = behind the point). Blockers closer to the sample occlude more, blockers far in
/// front (past `falloff_scale * radius_m`) don't occlude at all, blockers behind don't either.
pub fn occlusion(delta_m: f32, radius_m: f32, falloff_scale: f32, falloff_exponent: f32) -> f32 {
    let bias = 0.02 * radius_m;
    if delta_m <= bias {
        return 0.0;
    }
    let falloff = (falloff_scale * radius_m).max(1e-6);
    let t = (1.0 - (delta_m - bias) / falloff).clamp(0.0, 1.0);
    t.powf(falloff_exponent)
}

/// The limiter: the world radius to use so that the offset's projected extent (in output
/// pixels) stays at or below `max_px`. `pixels_per_m_at_1m` is the projection's vertical
/// scale: output height / (2 tan(fov / 2)).
pub fn limited_radius(radius_m: f32, depth_m: f32, pixels_per_m_at_1m: f32, max_px: f32) -> f32 {
    let extent_px = radius_m * pixels_per_m_at_1m / depth_m.max(1e-6);
    if extent_px > max_px { radius_m * max_px / extent_px } else { radius_m }
}

/// Weight of one blur tap: its Gaussian weight, dropped to zero when its depth differs from
/// the centre's by more than `depth_threshold * centre_depth` or the dot product of the
/// normals is below `normal_threshold`.
pub fn bilateral_weight(
    gaussian: f32,
    centre_depth: f32,
    tap_depth: f32,
    centre_normal: [f32; 3],
    tap_normal: [f32; 3],
    depth_threshold: f32,
    normal_threshold: f32,
) -> f32 {
    let n_dot = centre_normal[0] * tap_normal[0] + centre_normal[1] * tap_normal[1] + centre_normal[2] * tap_normal[2];
    if (tap_depth - centre_depth).abs() > depth_threshold * centre_depth || n_dot < normal_threshold {
        0.0
    } else {
        gaussian
    }
}

/// Blur taps either side of the centre, and their Gaussian sigma (in AO-target pixels).
pub const BLUR_RADIUS: i32 = 4;
pub const BLUR_SIGMA: f32 = 2.0;

pub fn gaussian(offset: i32) -> f32 {
    (-(offset * offset) as f32 / (2.0 * BLUR_SIGMA * BLUR_SIGMA)).exp()
}

/// Largest kernel the shader holds.
pub const MAX_SAMPLES: usize = 32;

/// Low-discrepancy value in [0, 1): the radical inverse in `base`.
fn radical_inverse(mut i: u32, base: u32) -> f32 {
    let mut result = 0.0;
    let mut f = 1.0 / base as f32;
    while i > 0 {
        result += f * (i % base) as f32;
        i /= base;
        f /= base as f32;
    }
    result
}

/// One set of `count` offsets inside the unit ball, spread over all directions (the shader
/// reflects each by a per-pixel random vector and flips it into the normal's hemisphere).
/// Lengths grow linearly from 0.2 to 1, so that short and long offsets are both covered.
fn sample_set(count: u32, seed: u32) -> Vec<[f32; 3]> {
    (0..count)
        .map(|i| {
            let u = radical_inverse(i + 1 + seed, 2);
            let v = radical_inverse(i + 1 + seed, 3);
            let z = 1.0 - 2.0 * u;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = v * std::f32::consts::TAU;
            let t = (i as f32 + 0.5) / count as f32;
            let length = 0.2 + 0.8 * t;
            [r * phi.cos() * length, r * phi.sin() * length, z * length]
        })
        .collect()
}

/// The kernel the SSAO pass uploads: `samples` entries, the first `wide` of them the wide
/// set (w = 0), the rest the tight set (w = 1). xyz is a unit-ball offset.
pub fn kernel(samples: u32, wide: u32) -> Vec<[f32; 4]> {
    let samples = samples.min(MAX_SAMPLES as u32);
    let wide = wide.min(samples);
    let mut out: Vec<[f32; 4]> = sample_set(wide, 0).into_iter().map(|v| [v[0], v[1], v[2], 0.0]).collect();
    out.extend(sample_set(samples - wide, 7).into_iter().map(|v| [v[0], v[1], v[2], 1.0]));
    out
}

/// The 4x4 tiled random texture: unit vectors used to reflect the kernel per pixel, so
/// banding becomes noise that the blur removes. RGBA8, xyz mapped from [-1, 1].
pub fn noise_texture() -> Vec<u8> {
    let mut state = 0x9E37_79B9u32;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32
    };
    let mut out = Vec::with_capacity(64);
    for _ in 0..16 {
        let z = next() * 2.0 - 1.0;
        let phi = next() * std::f32::consts::TAU;
        let r = (1.0 - z * z).sqrt();
        for c in [r * phi.cos(), r * phi.sin(), z] {
            out.push(((c * 0.5 + 0.5) * 255.0).round() as u8);
        }
        out.push(255);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn occlusion_follows_the_talks_rules() {
        // Behind: none. Far in front: none. Close in front: more than farther in front.
        assert_eq!(occlusion(-0.1, 1.0, 1.5, 1.0), 0.0);
        assert_eq!(occlusion(2.0, 1.0, 1.5, 1.0), 0.0);
        assert!(occlusion(0.1, 1.0, 1.5, 1.0) > occlusion(0.8, 1.0, 1.5, 1.0));
        assert!(occlusion(0.1, 1.0, 1.5, 1.0) > 0.9);
        // A steeper shape only lets close blockers occlude.
        assert!(occlusion(0.6, 1.0, 1.5, 3.0) < occlusion(0.6, 1.0, 1.5, 1.0));
    }

    #[test]
    fn limiter_caps_the_screen_extent() {
        let pixels_per_m = 720.0 / (2.0 * (30f32.to_radians()).tan());
        for depth in [0.1, 0.5, 1.0, 5.0, 50.0] {
            let r = limited_radius(1.0, depth, pixels_per_m, 64.0);
            assert!(r * pixels_per_m / depth <= 64.0 + 1e-3);
            assert!(r <= 1.0);
        }
        assert_eq!(limited_radius(1.0, 100.0, pixels_per_m, 64.0), 1.0);
    }

    #[test]
    fn bilateral_drops_taps_across_edges() {
        let n = [0.0, 0.0, 1.0];
        assert_eq!(bilateral_weight(0.5, 10.0, 10.2, n, n, 0.04, 0.8), 0.5);
        assert_eq!(bilateral_weight(0.5, 10.0, 11.0, n, n, 0.04, 0.8), 0.0);
        assert_eq!(bilateral_weight(0.5, 10.0, 10.0, n, [1.0, 0.0, 0.0], 0.04, 0.8), 0.0);
    }

    #[test]
    fn kernel_splits_into_wide_and_tight_sets() {
        let k = kernel(16, 8);
        assert_eq!(k.len(), 16);
        assert_eq!(k.iter().filter(|v| v[3] == 0.0).count(), 8);
        for v in &k {
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!(len > 0.1 && len <= 1.0 + 1e-5, "{len}");
        }
        assert_eq!(kernel(32, 32).iter().filter(|v| v[3] == 0.0).count(), 32);
        assert_eq!(noise_texture().len(), 64);
    }
}
