//! The environment prefilter's maths on the CPU (shaders/environment.wgsl and
//! environment_shared.wgsl compute the same):
//! - [`procedural_sky`]: the built-in sky's radiance, step for step as the shader's.
//! - [`prefiltered_radiance`]: the specular cube's value at direction `r` for perceptual
//!   roughness `roughness`, by quadrature over every texel of a panorama rather than by
//!   importance sampling: with n = v = r and alpha = roughness², the GGX lobe's weighted mean
//!   `sum L(l) D(h) max(n.l, 0) dOmega / sum D(h) max(n.l, 0) dOmega`, h = normalize(n + l),
//!   which the GPU's importance-sampled estimator (samples drawn from D(h) (n.h), weighted
//!   by n.l) converges to. Roughness 0 is the panorama itself, bilinear.

use glam::{Vec3, Vec4};

use crate::environment::{Panorama, texel_direction};

/// The procedural sky's radiance towards world direction `d` for a sun towards `to_sun`
/// (None: no sun, assumed straight up).
pub fn procedural_sky(d: Vec3, to_sun: Option<Vec3>) -> Vec3 {
    let sun = to_sun.map_or(Vec4::ZERO, |s| s.normalize_or(Vec3::Y).extend(1.0));
    let to_sun = if sun.w > 0.5 { sun.truncate() } else { Vec3::Y };
    let up = d.y.clamp(0.0, 1.0);
    let horizon = Vec3::new(0.55, 0.62, 0.72);
    let zenith = Vec3::new(0.18, 0.30, 0.55);
    let mut sky = horizon.lerp(zenith, up.sqrt());
    let c = d.dot(to_sun).max(0.0);
    sky += Vec3::new(1.0, 0.82, 0.6) * (0.35 * c.powf(6.0) + 1.5 * c.powf(64.0));
    let ground = Vec3::new(0.16, 0.15, 0.14);
    let above = smoothstep(-0.04, 0.02, d.y);
    let daylight = 0.04 + (1.0 - 0.04) * smoothstep(-0.15, 0.25, to_sun.y);
    ground.lerp(sky, above) * (0.9 * daylight)
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The GGX normal distribution for alpha = roughness².
pub fn ggx_d(n_dot_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let x = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (std::f32::consts::PI * x * x)
}

/// The specular cube's radiance towards `r` at perceptual `roughness` (see the module doc).
pub fn prefiltered_radiance(panorama: &Panorama, r: Vec3, roughness: f32) -> Vec3 {
    let n = r.normalize();
    if roughness <= 0.0 {
        return panorama.sample(n);
    }
    let alpha = roughness * roughness;
    let (mut sum, mut weight) = (glam::DVec3::ZERO, 0f64);
    for y in 0..panorama.height {
        let solid_angle = panorama.texel_solid_angle(y);
        for x in 0..panorama.width {
            let l = texel_direction(panorama.width, panorama.height, x, y);
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 {
                continue;
            }
            let h = (n + l).normalize();
            let w = (ggx_d(n.dot(h).max(0.0), alpha) * n_dot_l * solid_angle) as f64;
            sum += panorama.at(x, y).as_dvec3() * w;
            weight += w;
        }
    }
    (sum / weight.max(1e-30)).as_vec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_panorama_prefilters_to_itself() {
        let p = Panorama::uniform(64, 32, [0.7; 3]);
        for roughness in [0.0, 0.3, 1.0] {
            let v = prefiltered_radiance(&p, Vec3::new(0.2, 0.9, -0.1), roughness);
            assert!((v - Vec3::splat(0.7)).abs().max_element() < 1e-4, "{roughness}: {v}");
        }
    }

    #[test]
    fn the_sky_is_brightest_towards_the_sun_and_dim_below_the_horizon() {
        let sun = Vec3::new(0.3, 0.6, -0.7).normalize();
        let at_sun = procedural_sky(sun, Some(sun));
        assert!(at_sun.x > procedural_sky(Vec3::new(-0.3, 0.6, 0.7).normalize(), Some(sun)).x * 2.0);
        assert!(procedural_sky(Vec3::NEG_Y, Some(sun)).length() < 0.3);
        let night = procedural_sky(Vec3::Y, Some(Vec3::new(0.0, -0.5, 1.0).normalize()));
        assert!(night.length() < procedural_sky(Vec3::Y, Some(sun)).length() * 0.1);
    }
}
