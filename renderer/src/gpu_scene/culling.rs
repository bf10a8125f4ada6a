//! Bounding spheres and culling: the view frustum that tests an object's sphere, the runs a
//! culled instanced draw is cut into, and the spheres themselves (a mesh's in world space,
//! the one that holds two).

use glam::{Mat4, Vec3, Vec4};

/// A view frustum as six inward-facing planes (xyz normal, w offset: inside where
/// `dot(n, p) + w >= 0`), from a clip-from-world matrix with wgpu's 0..1 depth.
#[derive(Clone, Copy, Debug)]
pub struct Frustum {
    planes: [Vec4; 6],
}

impl Frustum {
    pub fn new(clip_from_world: Mat4) -> Frustum {
        let m = clip_from_world.transpose();
        let (x, y, z, w) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
        let planes = [w + x, w - x, w + y, w - y, z, w - z].map(|p| p / p.truncate().length().max(1e-20));
        Frustum { planes }
    }

    /// False only when the sphere lies wholly outside one of the planes (conservative: a
    /// sphere near a corner may be kept although it is outside).
    pub fn may_see(&self, center: Vec3, radius: f32) -> bool {
        self.planes.iter().all(|p| p.truncate().dot(center) + p.w >= -radius)
    }
}

/// The runs of consecutive ids in `ids` that `keep` keeps, appended to `runs` (the instance
/// ranges a culled draw is cut into).
pub(crate) fn kept_runs(
    ids: std::ops::Range<u32>,
    runs: &mut Vec<std::ops::Range<u32>>,
    mut keep: impl FnMut(u32) -> bool,
) {
    for id in ids.filter(|&id| keep(id)) {
        match runs.last_mut() {
            Some(run) if run.end == id => run.end += 1,
            _ => runs.push(id..id + 1),
        }
    }
}

/// The smallest sphere holding spheres `a` and `b`.
pub(super) fn enclosing_sphere(a: (Vec3, f32), b: (Vec3, f32)) -> (Vec3, f32) {
    let d = b.0.distance(a.0);
    if d + b.1 <= a.1 {
        return a;
    }
    if d + a.1 <= b.1 {
        return b;
    }
    let radius = (d + a.1 + b.1) * 0.5;
    let center = a.0 + (b.0 - a.0) * ((radius - a.1) / d.max(1e-12));
    (center, radius)
}

/// Centre and radius of a mesh's bounding sphere in world space.
pub(super) fn world_bounds(mesh: &crate::scene::Mesh, world_from_object: Mat4) -> (Vec3, f32) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for v in &mesh.vertices {
        let p = world_from_object.transform_point3(Vec3::from(v.position));
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if lo.x > hi.x {
        return (world_from_object.transform_point3(Vec3::ZERO), 0.0);
    }
    ((lo + hi) * 0.5, (hi - lo).length() * 0.5)
}
