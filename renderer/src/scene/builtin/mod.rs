//! The two built-in procedural scenes, after the talk's two modes:
//!
//! - `game`: an overhead RTS battlefield, 80 m x 80 m of hilly terrain with plateaus,
//!   cliffs and ramps, a few hundred unit-sized props (units, buildings, crystals, rocks,
//!   trees) instanced from a handful of shared meshes, 120 small coloured point lights
//!   (clustered where the armies meet, so that more than 8 light volumes overlap there, as
//!   in the talk's heatmap), two spot lights and a warm sun.
//! - `story`: a close-up of a room corner a few metres across with creases and contact
//!   points where ambient occlusion shows (walls meeting the floor, a staircase, a stack of
//!   boxes, a pedestal with a ball on it, a torus and spheres resting on the floor), lit by
//!   four point lights, a spot light and a dim sun through a window.
//!
//! Both are deterministic: the only randomness is a fixed-seed splitmix64 generator.
//! Light units follow [`super`]: candela for local lights, lux for the sun, where the sun
//! is about 3 lux and exposure defaults to 0 EV.
//!
//! This file holds what both build with (the random generator, material and transform
//! helpers, the scene builder); `game.rs` and `story.rs` hold the two scenes.

mod game;
mod story;
#[cfg(test)]
mod tests;

use std::f32::consts::TAU;

use glam::{Mat4, Quat, Vec2, Vec3};

use super::{LocalLight, LocalLightKind, Material, Mesh, Object, Scene};

pub use game::{game, game_arena, game_terrain_height};
pub use story::story;

/// The built-in scenes' names, as `--scene` takes them.
pub const NAMES: &[&str] = &["game", "story"];

/// The built-in scene called `name` (one of [`NAMES`]).
pub fn by_name(name: &str) -> Option<Scene> {
    match name {
        "game" => Some(game()),
        "story" => Some(story()),
        _ => None,
    }
}

/// splitmix64: tiny, fast and good enough for placing props.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() >> 32) as usize * n) >> 32
    }
    /// Uniform in a disc of `radius` around `center`.
    fn in_disc(&mut self, center: Vec2, radius: f32) -> Vec2 {
        let r = radius * self.unit().sqrt();
        let a = self.range(0.0, TAU);
        center + Vec2::new(a.cos(), a.sin()) * r
    }
}

/// Fully saturated-ish colour of hue `h` in [0, 1) (HSV with the given saturation, V = 1).
fn hue(h: f32, saturation: f32) -> Vec3 {
    let h6 = h.rem_euclid(1.0) * 6.0;
    let x = 1.0 - (h6 % 2.0 - 1.0).abs();
    let rgb = match h6 as u32 {
        0 => Vec3::new(1.0, x, 0.0),
        1 => Vec3::new(x, 1.0, 0.0),
        2 => Vec3::new(0.0, 1.0, x),
        3 => Vec3::new(0.0, x, 1.0),
        4 => Vec3::new(x, 0.0, 1.0),
        _ => Vec3::new(1.0, 0.0, x),
    };
    Vec3::ONE.lerp(rgb, saturation)
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn material(name: &str, albedo: [f32; 3], specular: f32, gloss: f32) -> Material {
    Material {
        name: name.into(),
        base_color: [albedo[0], albedo[1], albedo[2], 1.0],
        specular_color: [specular; 3],
        gloss,
        ..Default::default()
    }
}

/// The unit cuboid's transform that fills the box from `lo` to `hi`.
fn box_between(lo: Vec3, hi: Vec3) -> Mat4 {
    Mat4::from_scale_rotation_translation(hi - lo, Quat::IDENTITY, (lo + hi) * 0.5)
}

fn trs(scale: Vec3, yaw: f32, translation: Vec3) -> Mat4 {
    Mat4::from_scale_rotation_translation(scale, Quat::from_rotation_y(yaw), translation)
}

struct Builder {
    scene: Scene,
}

impl Builder {
    fn new(name: &str) -> Builder {
        Builder { scene: Scene { name: name.into(), ..Default::default() } }
    }
    fn mesh(&mut self, name: &str, mesh: Mesh) -> usize {
        self.scene.meshes.push(Mesh { name: name.into(), ..mesh });
        self.scene.meshes.len() - 1
    }
    fn material(&mut self, material: Material) -> usize {
        self.scene.materials.push(material);
        self.scene.materials.len() - 1
    }
    fn object(&mut self, name: impl Into<String>, mesh: usize, material: usize, transform: Mat4) {
        self.scene.objects.push(Object { name: name.into(), mesh, material, world_from_object: transform });
    }
    fn point(&mut self, name: impl Into<String>, position: Vec3, color: Vec3, cd: f32, range: f32) {
        self.scene.lights.push(LocalLight {
            name: name.into(),
            kind: LocalLightKind::Point,
            position,
            direction: Vec3::NEG_Y,
            color,
            intensity_cd: cd,
            range_m: range,
            casts_shadows: false,
        });
    }
    #[allow(clippy::too_many_arguments)]
    fn spot(
        &mut self,
        name: impl Into<String>,
        position: Vec3,
        target: Vec3,
        color: Vec3,
        cd: f32,
        range: f32,
        inner: f32,
        outer: f32,
    ) {
        self.scene.lights.push(LocalLight {
            name: name.into(),
            kind: LocalLightKind::Spot { inner_cone_rad: inner, outer_cone_rad: outer },
            position,
            direction: (target - position).normalize(),
            color,
            intensity_cd: cd,
            range_m: range,
            casts_shadows: false,
        });
    }
}
