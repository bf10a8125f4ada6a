//! Environments on the CPU: the equirectangular panorama an HDRI is read into
//! ([`Panorama`], [`hdri::load`]), the direction conventions the GPU prefilter shares
//! (shaders/environment_shared.wgsl), and the diffuse irradiance as nine spherical-harmonic
//! coefficients ([`sh`]) for the game export and the tests.
//!
//! Conventions: world space is glTF's (Y up). A panorama's centre column looks along -Z, a
//! quarter of the width to the right looks along +X, its top row straight up
//! ([`equirect_uv`]). `environment.rotation_deg` turns the environment counter-clockwise
//! about +Y seen from above: what the file shows in direction `a` lights the world from
//! `rotation(θ) · a` ([`rotation`]). Cube faces are +X, -X, +Y, -Y, +Z, -Z in the
//! orientation the hardware samples cubes by ([`cube_direction`]).

use std::f32::consts::PI;

use glam::{Quat, Vec3};

pub mod hdri;
pub mod sh;

/// A linear-RGB radiance panorama in equirectangular projection: `width` x `height` texels,
/// top row (straight up) first.
#[derive(Clone, Debug, PartialEq)]
pub struct Panorama {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
}

impl Panorama {
    /// Every texel the same radiance (the white furnace's environment).
    pub fn uniform(width: u32, height: u32, rgb: [f32; 3]) -> Panorama {
        Panorama { width, height, rgb: vec![rgb; (width * height) as usize] }
    }

    /// Each texel the radiance `f` gives in the direction through its centre.
    pub fn from_fn(width: u32, height: u32, f: impl Fn(Vec3) -> [f32; 3]) -> Panorama {
        let rgb = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| f(texel_direction(width, height, x, y)))
            .collect();
        Panorama { width, height, rgb }
    }

    pub fn at(&self, x: u32, y: u32) -> Vec3 {
        Vec3::from(self.rgb[(y * self.width + x) as usize])
    }

    /// The radiance towards `d` (a direction in the panorama's own frame), bilinear,
    /// wrapping around and clamped at the poles as the GPU reads it.
    pub fn sample(&self, d: Vec3) -> Vec3 {
        let (u, v) = equirect_uv(d);
        let tx = u * self.width as f32 - 0.5;
        let ty = v * self.height as f32 - 0.5;
        let (bx, by) = (tx.floor(), ty.floor());
        let (fx, fy) = (tx - bx, ty - by);
        let w = self.width as i64;
        let x0 = (bx as i64).rem_euclid(w) as u32;
        let x1 = ((bx as i64 + 1).rem_euclid(w)) as u32;
        let y0 = (by as i64).clamp(0, self.height as i64 - 1) as u32;
        let y1 = (by as i64 + 1).clamp(0, self.height as i64 - 1) as u32;
        let top = self.at(x0, y0).lerp(self.at(x1, y0), fx);
        let bottom = self.at(x0, y1).lerp(self.at(x1, y1), fx);
        top.lerp(bottom, fy)
    }

    /// The solid angle of texel row `y`, steradians.
    pub fn texel_solid_angle(&self, y: u32) -> f32 {
        let theta = (y as f32 + 0.5) / self.height as f32 * PI;
        (2.0 * PI / self.width as f32) * (PI / self.height as f32) * theta.sin()
    }
}

/// A synthetic studio-like HDRI, since none ships with lookdev: a sky gradient over a dim
/// ground and two soft lights (a warm key up front-right, a cooler fill back-left), at most
/// radiance 8.4. For tests, examples and `lookdev bench --env-cost`.
pub fn studio_panorama(width: u32, height: u32) -> Panorama {
    let key = Vec3::new(0.6, 0.5, 0.6).normalize();
    let fill = Vec3::new(-0.8, 0.2, -0.3).normalize();
    Panorama::from_fn(width, height, |d| {
        let sky = if d.y > 0.0 { 0.2 + 0.4 * d.y } else { 0.1 };
        let lobe = |axis: Vec3, power: f32| power * (-(d.dot(axis).clamp(-1.0, 1.0).acos() / 0.2).powi(2)).exp();
        let v = sky + lobe(key, 8.0) + lobe(fill, 3.0);
        [v + lobe(key, 0.4), v * 0.9, v * 0.8 + lobe(fill, 0.6)]
    })
}

/// The HDRI the look's environment names, read from its file (relative to the look file
/// at `look_path`, as saved); None when the environment is not an HDRI or names no file.
/// What the command line, the editor and a turntable load before
/// [`crate::Renderer::set_environment_image`].
pub fn load_for_look(
    settings: &crate::settings::EnvironmentSettings,
    look_path: Option<&std::path::Path>,
) -> Result<Option<hdri::LoadedPanorama>, hdri::HdriError> {
    settings.resolved_file(look_path).map(|path| hdri::load(&path)).transpose()
}

/// Where direction `d` falls in an equirectangular panorama: (u, v) in 0..1, v down.
pub fn equirect_uv(d: Vec3) -> (f32, f32) {
    let d = d.normalize_or(Vec3::NEG_Z);
    (0.5 + d.x.atan2(-d.z) / (2.0 * PI), d.y.clamp(-1.0, 1.0).acos() / PI)
}

/// The direction through the centre of texel (`x`, `y`) of a `width` x `height` panorama.
pub fn texel_direction(width: u32, height: u32, x: u32, y: u32) -> Vec3 {
    let phi = ((x as f32 + 0.5) / width as f32 - 0.5) * 2.0 * PI;
    let theta = (y as f32 + 0.5) / height as f32 * PI;
    Vec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos())
}

/// The world direction through texel coordinates (u, v) in 0..1 of cube face `face`.
pub fn cube_direction(face: u32, u: f32, v: f32) -> Vec3 {
    let (s, t) = (u * 2.0 - 1.0, v * 2.0 - 1.0);
    let d = match face {
        0 => Vec3::new(1.0, -t, -s),
        1 => Vec3::new(-1.0, -t, s),
        2 => Vec3::new(s, 1.0, t),
        3 => Vec3::new(s, -1.0, -t),
        4 => Vec3::new(s, -t, 1.0),
        _ => Vec3::new(-s, -t, -1.0),
    };
    d.normalize()
}

/// The environment's rotation about +Y for `environment.rotation_deg`: the file's direction
/// `a` lights the world from `rotation(deg) * a`.
pub fn rotation(rotation_deg: f32) -> Quat {
    Quat::from_rotation_y(rotation_deg.to_radians())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_mapping_round_trips_and_faces_the_documented_way() {
        let (u, v) = equirect_uv(Vec3::NEG_Z);
        assert!((u - 0.5).abs() < 1e-6 && (v - 0.5).abs() < 1e-6);
        let (u, _) = equirect_uv(Vec3::X);
        assert!((u - 0.75).abs() < 1e-6, "{u}");
        assert!(equirect_uv(Vec3::Y).1.abs() < 1e-6);
        for (x, y) in [(0, 0), (17, 9), (63, 31)] {
            let (u, v) = equirect_uv(texel_direction(64, 32, x, y));
            assert!(((u * 64.0 - 0.5) - x as f32).abs() < 1e-3 && ((v * 32.0 - 0.5) - y as f32).abs() < 1e-3);
        }
        let p = Panorama::uniform(64, 32, [1.0; 3]);
        let total: f32 = (0..32).map(|y| p.texel_solid_angle(y) * 64.0).sum();
        assert!((total - 4.0 * PI).abs() < 0.01, "{total}");
    }

    #[test]
    fn cube_faces_point_along_their_axes() {
        let axes = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
        for (face, axis) in axes.iter().enumerate() {
            assert!(cube_direction(face as u32, 0.5, 0.5).distance(*axis) < 1e-6, "face {face}");
        }
        // +Z face: u to the right is +X, v down is -Y (as the hardware samples).
        assert!(cube_direction(4, 1.0, 0.5).x > 0.5 && cube_direction(4, 0.5, 1.0).y < -0.5);
        let turned = rotation(90.0) * Vec3::NEG_Z;
        assert!(turned.distance(Vec3::NEG_X) < 1e-6, "+90° turns -Z towards -X: {turned}");
    }
}
