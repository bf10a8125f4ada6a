//! The scene's local lights on the GPU: each light's per-instance data ([`LightInstance`],
//! also WGSL `LightData`), which light volume buffer draws it ([`LightVolume`]), and the
//! lists that pick lights for an object: every light that reaches it (the forward path) and
//! the few that matter most (the transparent pass's light blocks).

use glam::Vec3;

use crate::scene::{LocalLightKind, Scene};

/// Local lights a transparent object is forward-lit with.
pub const TRANSPARENT_LIGHTS: usize = 4;

/// One local light: a light volume instance (lights.wgsl's `LightInstance` attributes), and
/// WGSL `LightData` (scene_data.wgsl) for the forward and transparent passes. Positions and
/// directions are in world space (view space in the transparent passes' blocks). Flags
/// are 1 or 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightInstance {
    pub position: Vec3,
    pub range_m: f32,
    /// Linear colour x intensity (cd).
    pub color: Vec3,
    pub _pad: f32,
    /// The spot light's unit axis (a point light's is -Y, unused).
    pub direction: Vec3,
    /// The spot cone's cosines and the outer angle's tangent (0 for a point light).
    pub cos_outer: f32,
    pub cos_inner: f32,
    pub tan_outer: f32,
    /// 1 = the spot light with the spot shadow maps.
    pub shadowed: f32,
    /// 1 = a spot light (lit within its cone), 0 = a point light.
    pub is_spot: f32,
}

/// A vertex attribute of the instance buffer at `offset`.
const fn instance_attribute(format: wgpu::VertexFormat, offset: usize, shader_location: u32) -> wgpu::VertexAttribute {
    wgpu::VertexAttribute { format, offset: offset as u64, shader_location }
}

impl LightInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 9] = {
        use std::mem::offset_of;
        use wgpu::VertexFormat::{Float32, Float32x3};
        [
            instance_attribute(Float32x3, offset_of!(LightInstance, position), 3),
            instance_attribute(Float32, offset_of!(LightInstance, range_m), 4),
            instance_attribute(Float32x3, offset_of!(LightInstance, color), 5),
            instance_attribute(Float32x3, offset_of!(LightInstance, direction), 6),
            instance_attribute(Float32, offset_of!(LightInstance, cos_outer), 7),
            instance_attribute(Float32, offset_of!(LightInstance, cos_inner), 8),
            instance_attribute(Float32, offset_of!(LightInstance, tan_outer), 9),
            instance_attribute(Float32, offset_of!(LightInstance, shadowed), 10),
            instance_attribute(Float32, offset_of!(LightInstance, is_spot), 11),
        ]
    };
}

/// The instance buffer that holds a scene light's volume, and its instance there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightVolume {
    Point(u32),
    Spot(u32),
    ShadowedSpot,
}

/// Where [`GpuScene::new`](super::GpuScene::new) puts each of `scene`'s lights: points in scene order, the
/// unshadowed spots in scene order, the shadowed spot light in its own buffer.
pub fn light_volumes(scene: &Scene) -> Vec<LightVolume> {
    let shadowed_spot =
        scene.lights.iter().position(|l| l.casts_shadows && matches!(l.kind, LocalLightKind::Spot { .. }));
    let (mut points, mut spots) = (0, 0);
    let next = |n: &mut u32| {
        *n += 1;
        *n - 1
    };
    (scene.lights.iter().enumerate())
        .map(|(index, light)| match light.kind {
            LocalLightKind::Point => LightVolume::Point(next(&mut points)),
            LocalLightKind::Spot { .. } if shadowed_spot == Some(index) => LightVolume::ShadowedSpot,
            LocalLightKind::Spot { .. } => LightVolume::Spot(next(&mut spots)),
        })
        .collect()
}

/// The transparent objects' light blocks (transparent.wgsl `ObjectLights`), in world space:
/// for each, its chosen lights in order, then zeros (range 0 ends the list).
pub(super) fn transparent_light_blocks(
    lights: &[LightInstance],
    blocks: &[[u32; TRANSPARENT_LIGHTS]],
) -> Vec<[LightInstance; TRANSPARENT_LIGHTS]> {
    let light = |i: u32| lights.get(i as usize).copied().unwrap_or_else(bytemuck::Zeroable::zeroed);
    blocks.iter().map(|chosen| chosen.map(light)).collect()
}

/// Bytes of one transparent object's light block: four lights.
pub const TRANSPARENT_LIGHT_BLOCK_BYTES: u64 = (TRANSPARENT_LIGHTS * std::mem::size_of::<LightInstance>()) as u64;

/// Per-instance data of every point light, then every spot light (the light volume pass
/// draws them in this order; the transparent pass indexes the same list).
/// `volumes` is [`light_volumes`] of the scene.
pub fn light_instances(scene: &Scene, volumes: &[LightVolume]) -> (Vec<LightInstance>, Vec<LightInstance>) {
    let mut points = Vec::new();
    let mut spots = Vec::new();
    for (light, &volume) in scene.lights.iter().zip(volumes) {
        let point = LightInstance {
            position: light.position,
            range_m: light.range_m.max(0.01),
            color: light.color * light.intensity_cd,
            _pad: 0.0,
            direction: Vec3::NEG_Y,
            cos_outer: 0.0,
            cos_inner: 0.0,
            tan_outer: 0.0,
            shadowed: 0.0,
            is_spot: 0.0,
        };
        match light.kind {
            LocalLightKind::Point => points.push(point),
            LocalLightKind::Spot { inner_cone_rad, outer_cone_rad } => {
                let outer = outer_cone_rad.clamp(0.001, 1.55);
                let inner = inner_cone_rad.clamp(0.0, outer);
                spots.push(LightInstance {
                    direction: light.direction.normalize_or(Vec3::NEG_Y),
                    cos_outer: outer.cos(),
                    cos_inner: inner.cos(),
                    tan_outer: outer.tan(),
                    shadowed: if volume == LightVolume::ShadowedSpot { 1.0 } else { 0.0 },
                    is_spot: 1.0,
                    ..point
                })
            }
        }
    }
    (points, spots)
}

/// The forward path's light list of an opaque object: every local light whose range reaches
/// its bounding sphere (indices into the points-then-spots list of [`light_instances`]).
pub fn forward_lights(lights: &[LightInstance], center: Vec3, radius: f32) -> impl Iterator<Item = u32> + '_ {
    lights.iter().enumerate().filter_map(move |(i, l)| {
        let reaches = l.position.distance(center) - radius < l.range_m;
        reaches.then_some(i as u32)
    })
}

/// The transparent pass's smaller light set: the (at most four) local lights whose volume
/// reaches the object's bounding sphere, ranked by the illuminance they would give at its
/// centre (intensity / distance², distance clamped to the sphere's surface, times the range
/// window). `lights` is the points-then-spots list of [`light_instances`], which the indices
/// point into; `u32::MAX` = none.
pub fn lights_that_matter(lights: &[LightInstance], center: Vec3, radius: f32) -> [u32; TRANSPARENT_LIGHTS] {
    let mut ranked: Vec<(f32, u32)> = lights
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let range = l.range_m;
            let d = l.position.distance(center);
            if d - radius >= range {
                return None;
            }
            let surface = (d - radius).max(0.1);
            let ratio = (surface / range).min(1.0);
            let window = (1.0 - ratio.powi(4)).max(0.0).powi(2);
            let brightness = l.color.length() * window / (surface * surface);
            Some((brightness, i as u32))
        })
        .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = [u32::MAX; TRANSPARENT_LIGHTS];
    for (slot, (_, i)) in out.iter_mut().zip(ranked) {
        *slot = i;
    }
    out
}
