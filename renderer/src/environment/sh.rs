//! The diffuse irradiance as nine spherical-harmonic coefficients (bands 0-2), projected on
//! the CPU (Ramamoorthi & Hanrahan, "An Efficient Representation for Irradiance Environment
//! Maps", 2001): the same basis, band factors and normalisation as the GPU prefilter's
//! `project_sh` (shaders/environment.wgsl), which projects the source cube instead. For the
//! game export and as the tests' reference.
//!
//! [`radiance_sh`] projects the radiance: `L_k = sum over texels of L(d) Y_k(d) dOmega`, the
//! solid angles rescaled to sum to exactly 4 pi (so a uniform environment projects exactly).
//! [`irradiance_sh`] convolves it with the clamped cosine (band factors pi, 2 pi / 3, pi / 4),
//! and [`eval`] sums `c_k Y_k(n)`: the irradiance E(n), so a Lambertian surface of albedo a
//! reflects `a E(n) / pi`.

use std::f32::consts::PI;

use glam::Vec3;

use super::Panorama;

/// Nine RGB coefficients, in the order of [`basis`].
pub type Sh9 = [[f32; 3]; 9];

/// The nine real spherical harmonics of bands 0-2 at unit direction `d`.
pub fn basis(d: Vec3) -> [f32; 9] {
    [
        0.282095,
        0.488603 * d.y,
        0.488603 * d.z,
        0.488603 * d.x,
        1.092548 * d.x * d.y,
        1.092548 * d.y * d.z,
        0.315392 * (3.0 * d.z * d.z - 1.0),
        1.092548 * d.x * d.z,
        0.546274 * (d.x * d.x - d.y * d.y),
    ]
}

/// The clamped cosine's factor for coefficient `k`.
fn band_factor(k: usize) -> f32 {
    match k {
        0 => PI,
        1..=3 => 2.0 * PI / 3.0,
        _ => PI / 4.0,
    }
}

/// The radiance's coefficients in world space, the panorama turned by `rotation_deg` about
/// +Y as the look's `environment.rotation_deg` turns it.
pub fn radiance_sh(panorama: &Panorama, rotation_deg: f32) -> Sh9 {
    let rotation = super::rotation(rotation_deg);
    let mut sums = [[0f64; 3]; 9];
    let mut total_solid_angle = 0f64;
    for y in 0..panorama.height {
        let solid_angle = panorama.texel_solid_angle(y) as f64;
        for x in 0..panorama.width {
            let d = rotation * super::texel_direction(panorama.width, panorama.height, x, y);
            let radiance = panorama.at(x, y);
            for (k, b) in basis(d).iter().enumerate() {
                for c in 0..3 {
                    sums[k][c] += (radiance[c] * b) as f64 * solid_angle;
                }
            }
            total_solid_angle += solid_angle;
        }
    }
    let scale = 4.0 * std::f64::consts::PI / total_solid_angle.max(1e-12);
    sums.map(|s| s.map(|c| (c * scale) as f32))
}

/// The irradiance's coefficients from the radiance's ([`radiance_sh`]).
pub fn irradiance_sh(radiance: &Sh9) -> Sh9 {
    std::array::from_fn(|k| radiance[k].map(|c| c * band_factor(k)))
}

/// `sum c_k Y_k(d)`: the irradiance at normal `d` for [`irradiance_sh`]'s coefficients.
pub fn eval(coefficients: &Sh9, d: Vec3) -> Vec3 {
    basis(d).iter().zip(coefficients).map(|(b, c)| Vec3::from(*c) * *b).sum()
}

/// The irradiance SH9 of the HDRI a look names, for the game export: what a runtime's
/// diffuse ambient evaluates (`eval`), the look's rotation applied and its intensity not.
pub fn irradiance_of(panorama: &Panorama, rotation_deg: f32) -> Sh9 {
    irradiance_sh(&radiance_sh(panorama, rotation_deg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_environment_gives_irradiance_pi() {
        let c = irradiance_of(&Panorama::uniform(64, 32, [1.0, 0.5, 2.0]), 30.0);
        for d in [Vec3::X, Vec3::NEG_Y, Vec3::new(0.3, 0.4, -0.5).normalize()] {
            let e = eval(&c, d);
            let exact = Vec3::new(1.0, 0.5, 2.0) * PI;
            assert!(((e - exact) / exact).abs().max_element() < 1e-3, "{e}");
        }
    }

    #[test]
    fn a_bright_upper_hemisphere_lights_up_facing_normals() {
        // Radiance 1 above the horizon, 0 below: E(up) = pi, E(down) = 0, E(side) = pi / 2;
        // SH9 is within a few percent of these (bands 0-2 only).
        let p = Panorama::from_fn(128, 64, |d| if d.y > 0.0 { [1.0; 3] } else { [0.0; 3] });
        let c = irradiance_of(&p, 0.0);
        assert!((eval(&c, Vec3::Y).x - PI).abs() < 0.12 * PI, "{}", eval(&c, Vec3::Y));
        assert!(eval(&c, Vec3::NEG_Y).x.abs() < 0.12 * PI);
        assert!((eval(&c, Vec3::X).x - PI / 2.0).abs() < 0.02 * PI);
    }

    #[test]
    fn rotation_turns_the_coefficients() {
        // A bright patch towards -Z in the file lights the -X-facing normals after +90°
        // (rotation(90) * -Z = -X).
        let p = Panorama::from_fn(64, 32, |d| if d.z < -0.7 { [10.0; 3] } else { [0.0; 3] });
        let c = irradiance_of(&p, 90.0);
        assert!(eval(&c, Vec3::NEG_X).x > 5.0 * eval(&c, Vec3::X).x.max(0.01));
        assert!(eval(&c, Vec3::NEG_X).x > 5.0 * eval(&c, Vec3::NEG_Z).x.max(0.01));
    }
}
