//! Look volumes' shapes as the `volumes` debug view draws them ([`crate::DebugView::Volumes`]):
//! boxes (centre, half extents, rotation) and spheres (centre, radius) in world space, each
//! with a blend distance outside the shape. The renderer knows nothing of what a volume
//! overrides; the app hands it the shapes with [`crate::Renderer::set_volume_shapes`], which
//! keeps them (uploaded once, when they change) until they are set again.
//!
//! What the view shows at a pixel, from its world position rebuilt from depth:
//! 1. Each shape's falloff ([`VolumeShape::falloff`]): 1 inside the shape, falling linearly
//!    to 0 over the blend distance outside it (`1 - d / blend`, `d` the distance to the box's
//!    or sphere's surface), 0 beyond; the app's influence without the weight.
//! 2. The shown volume ([`shown_volume`]) is the one with the largest falloff; on a tie (two
//!    shapes that overlap: both 1) the later one in the list wins.
//! 3. Its colour is [`volume_color`] (8 hues by index, repeating), shaded by the lit
//!    picture's brightness (from half to full) so that the room shows through: inside the
//!    shape at full strength, in the blend band mixed over the background by
//!    `BAND_STRENGTH x falloff` ([`BAND_STRENGTH`]), so the shape's edge stays visible where
//!    its band begins. The mix is of sRGB-encoded values, which keeps the hue exact.
//! 4. Pixels no volume reaches show the lit picture (tone-mapped, before depth of field) as
//!    grey at half its brightness; sky pixels are black.
//!
//! At most [`MAX_VOLUME_SHAPES`] shapes are drawn: the first ones set; the rest are left out
//! with a warning (once per renderer). The shader (debug_view.wgsl `VolumeShapes`) reads
//! [`VolumeShapesUniform`]; this module's functions are its CPU reference, which the tests
//! compare the view's raw values with.

use glam::{Quat, Vec3};

/// How many shapes the view draws; shapes past it are left out.
pub const MAX_VOLUME_SHAPES: usize = 16;

/// A band pixel's colour strength at falloff 1 (the band's inner edge), falling linearly to
/// 0 at its outer edge; inside the shape it is 1.
pub const BAND_STRENGTH: f32 = 0.6;

/// The volumes' colours by index (sRGB-encoded display values), eight distinct hues;
/// volume `i` takes `VOLUME_PALETTE[i % 8]`.
pub const VOLUME_PALETTE: [[f32; 3]; 8] = [
    [0.95, 0.30, 0.25], // red
    [0.30, 0.80, 0.35], // green
    [0.30, 0.50, 1.00], // blue
    [1.00, 0.85, 0.20], // yellow
    [0.90, 0.35, 0.90], // magenta
    [0.25, 0.85, 0.90], // cyan
    [1.00, 0.55, 0.15], // orange
    [0.60, 0.40, 1.00], // violet
];

/// Volume `index`'s colour in the view (sRGB-encoded), for a legend beside it.
pub fn volume_color(index: usize) -> [f32; 3] {
    VOLUME_PALETTE[index % VOLUME_PALETTE.len()]
}

/// A volume's shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VolumeShapeKind {
    /// An oriented box: `half_extents_m` along its local axes, turned by `rotation`.
    Box,
    /// A sphere of radius `half_extents_m.x`.
    Sphere,
}

/// One look volume's shape in world space (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeShape {
    pub kind: VolumeShapeKind,
    pub center: Vec3,
    /// A box's half size along its local axes; a sphere's radius in `x`.
    pub half_extents_m: Vec3,
    /// A box's rotation (local to world, xyzw); a sphere ignores it. Normalised when used; a
    /// zero or non-finite one is the identity.
    pub rotation: Quat,
    /// How far outside the shape its falloff reaches 0 (0: none outside).
    pub blend_distance_m: f32,
}

impl VolumeShape {
    /// A box of `half_extents_m` at `center`, turned by `rotation`.
    pub fn oriented_box(center: Vec3, half_extents_m: Vec3, rotation: Quat, blend_distance_m: f32) -> VolumeShape {
        VolumeShape { kind: VolumeShapeKind::Box, center, half_extents_m, rotation, blend_distance_m }
    }

    /// A sphere of `radius_m` at `center`.
    pub fn sphere(center: Vec3, radius_m: f32, blend_distance_m: f32) -> VolumeShape {
        VolumeShape {
            kind: VolumeShapeKind::Sphere,
            center,
            half_extents_m: Vec3::new(radius_m, 0.0, 0.0),
            rotation: Quat::IDENTITY,
            blend_distance_m,
        }
    }

    /// The rotation from world to the box's local axes (the inverse of the normalised
    /// `rotation`; the identity for a degenerate one).
    fn local_from_world(&self) -> Quat {
        let length = self.rotation.length();
        if length.is_finite() && length > 0.0 { (self.rotation / length).conjugate() } else { Quat::IDENTITY }
    }

    /// The blend distance as drawn: 0 for a negative or non-finite one.
    fn blend_m(&self) -> f32 {
        if self.blend_distance_m.is_finite() { self.blend_distance_m.max(0.0) } else { 0.0 }
    }

    /// The distance from `p` to the shape's surface, metres (0 inside). Negative extents
    /// count as their size.
    pub fn distance_m(&self, p: Vec3) -> f32 {
        let offset = p - self.center;
        match self.kind {
            VolumeShapeKind::Box => {
                let local = self.local_from_world() * offset;
                (local.abs() - self.half_extents_m.abs()).max(Vec3::ZERO).length()
            }
            VolumeShapeKind::Sphere => (offset.length() - self.half_extents_m.x.abs()).max(0.0),
        }
    }

    /// 1 inside the shape, `1 - d / blend` in the blend band (`d` the distance to the shape),
    /// 0 beyond it.
    pub fn falloff(&self, p: Vec3) -> f32 {
        let d = self.distance_m(p);
        let blend = self.blend_m();
        if d <= 0.0 {
            1.0
        } else if blend > 0.0 {
            (1.0 - d / blend).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The volume the view shows at world position `p` and its falloff there: the largest
/// falloff among the first [`MAX_VOLUME_SHAPES`] shapes, the later one on a tie; None where
/// none reaches `p`.
pub fn shown_volume(shapes: &[VolumeShape], p: Vec3) -> Option<(usize, f32)> {
    let mut shown = None;
    for (i, shape) in shapes.iter().take(MAX_VOLUME_SHAPES).enumerate() {
        let f = shape.falloff(p);
        if f > 0.0 && shown.is_none_or(|(_, best)| f >= best) {
            shown = Some((i, f));
        }
    }
    shown
}

/// WGSL `VolumeShapeData` (debug_view.wgsl): one shape as the shader reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct VolumeShapeData {
    pub center: [f32; 3],
    /// 1 for a sphere, 0 for a box.
    pub is_sphere: f32,
    /// A box's half extents; a sphere's radius in x (both made non-negative).
    pub half_extents_m: [f32; 3],
    pub blend_distance_m: f32,
    /// World to the box's local axes, a unit quaternion (xyzw).
    pub local_from_world: [f32; 4],
    /// The volume's colour ([`volume_color`]), sRGB-encoded; alpha unused.
    pub color: [f32; 4],
}

/// WGSL `VolumeShapes` (debug_view.wgsl): how many shapes there are and the shapes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct VolumeShapesUniform {
    pub count: u32,
    /// [`BAND_STRENGTH`].
    pub band_strength: f32,
    pub _pad: [u32; 2],
    pub shapes: [VolumeShapeData; MAX_VOLUME_SHAPES],
}

impl VolumeShapesUniform {
    /// The block for the first [`MAX_VOLUME_SHAPES`] of `shapes`.
    pub fn new(shapes: &[VolumeShape]) -> VolumeShapesUniform {
        let mut block: VolumeShapesUniform = bytemuck::Zeroable::zeroed();
        for (i, (data, shape)) in block.shapes.iter_mut().zip(shapes).enumerate() {
            let [r, g, b] = volume_color(i);
            *data = VolumeShapeData {
                center: shape.center.to_array(),
                is_sphere: if shape.kind == VolumeShapeKind::Sphere { 1.0 } else { 0.0 },
                half_extents_m: shape.half_extents_m.abs().to_array(),
                blend_distance_m: shape.blend_m(),
                local_from_world: shape.local_from_world().to_array(),
                color: [r, g, b, 1.0],
            };
        }
        block.count = shapes.len().min(MAX_VOLUME_SHAPES) as u32;
        block.band_strength = BAND_STRENGTH;
        block
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloff_is_one_inside_linear_in_the_band_and_zero_beyond() {
        let turned = Quat::from_rotation_y(std::f32::consts::FRAC_PI_4);
        let b = VolumeShape::oriented_box(Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 0.5, 0.5), turned, 2.0);
        assert_eq!(b.falloff(Vec3::new(1.0, 0.0, 0.0)), 1.0);
        // The box's local x axis points along world (1, 0, -1) / sqrt 2.
        let along = Vec3::new(1.0, 0.0, -1.0).normalize();
        assert_eq!(b.falloff(b.center + along * 0.99), 1.0);
        assert!((b.falloff(b.center + along * 2.0) - 0.5).abs() < 1e-5);
        assert_eq!(b.falloff(b.center + along * 3.5), 0.0);
        let s = VolumeShape::sphere(Vec3::ZERO, 1.0, 0.0);
        assert_eq!(s.falloff(Vec3::new(0.0, 0.999, 0.0)), 1.0);
        assert_eq!(s.falloff(Vec3::new(0.0, 1.001, 0.0)), 0.0, "no blend distance: nothing outside");
    }

    #[test]
    fn the_later_volume_wins_inside_and_the_stronger_in_the_bands() {
        let a = VolumeShape::sphere(Vec3::ZERO, 1.0, 1.0);
        let b = VolumeShape::sphere(Vec3::new(1.5, 0.0, 0.0), 1.0, 1.0);
        assert_eq!(shown_volume(&[a, b], Vec3::new(0.75, 0.0, 0.0)), Some((1, 1.0)), "both inside: the later");
        assert_eq!(shown_volume(&[a, b], Vec3::new(-0.5, 0.0, 0.0)), Some((0, 1.0)));
        let (i, f) = shown_volume(&[a, b], Vec3::new(-1.25, 0.0, 0.0)).unwrap();
        assert_eq!(i, 0);
        assert!((f - 0.75).abs() < 1e-6);
        assert_eq!(shown_volume(&[a, b], Vec3::new(0.0, 3.0, 0.0)), None);
    }

    #[test]
    fn the_uniform_holds_the_first_shapes_with_their_colours_and_sane_values() {
        let odd = VolumeShape {
            kind: VolumeShapeKind::Box,
            center: Vec3::ONE,
            half_extents_m: Vec3::new(-1.0, 2.0, 3.0),
            rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            blend_distance_m: f32::NAN,
        };
        let shapes = vec![odd; MAX_VOLUME_SHAPES + 3];
        let block = VolumeShapesUniform::new(&shapes);
        assert_eq!(block.count as usize, MAX_VOLUME_SHAPES);
        assert_eq!(block.shapes[0].half_extents_m, [1.0, 2.0, 3.0]);
        assert_eq!(block.shapes[0].local_from_world, [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(block.shapes[0].blend_distance_m, 0.0);
        assert_eq!(&block.shapes[9].color[..3], &volume_color(1));
        let empty = VolumeShapesUniform::new(&[]);
        assert_eq!(empty.count, 0);
    }
}
