//! Procedural meshes for the built-in scenes and for tests: boxes, rounded boxes, spheres,
//! cylinders, cones and frusta, tori, crystals, planes and heightfield terrain, plus
//! [`generate_normals`], which glTF import uses when a file has no normals.
//!
//! Every mesh is an indexed triangle list with unit-length outward normals and uvs, and
//! glTF's winding: front faces are counter-clockwise seen from outside. Solids are centred
//! on the origin (their bounding box's centre is at (0, 0, 0); odd-sided crystals have their
//! axis through it) with Y up; [`plane`] and
//! [`heightfield_terrain`] lie in the XZ plane facing +Y. Cylinders, cones, frusta and tori
//! have their axis along Y.
//!
//! Under a non-uniform scale the normals must be transformed by the inverse transpose; a
//! cuboid scaled along its axes, and a cylinder scaled (r, h, r), also stay correct with
//! the plain matrix.

use std::f32::consts::{PI, TAU};

use glam::{Mat4, Vec2, Vec3};

use super::{Mesh, Vertex};

fn vertex(position: Vec3, normal: Vec3, uv: Vec2) -> Vertex {
    Vertex::new(position.to_array(), normal.normalize_or(Vec3::Y).to_array(), uv.to_array())
}

/// Appends `src` to `dst`, transformed by `transform` (normals by its inverse transpose).
pub fn append(dst: &mut Mesh, src: &Mesh, transform: Mat4) {
    let normal_matrix = transform.inverse().transpose();
    let base = dst.vertices.len() as u32;
    dst.vertices.extend(src.vertices.iter().map(|v| {
        Vertex {
            position: transform.transform_point3(Vec3::from(v.position)).to_array(),
            normal: normal_matrix.transform_vector3(Vec3::from(v.normal)).normalize_or(Vec3::Y).to_array(),
            tangent: transform
                .transform_vector3(Vec3::new(v.tangent[0], v.tangent[1], v.tangent[2]))
                .normalize_or(Vec3::X)
                .extend(v.tangent[3])
                .to_array(),
            ..*v
        }
    }));
    dst.indices.extend(src.indices.iter().map(|i| i + base));
}

/// A box of the given full size, centred on the origin, with one flat quad per face.
pub fn cuboid(size: Vec3) -> Mesh {
    let half = size * 0.5;
    let mut mesh = Mesh { name: "cuboid".into(), ..Default::default() };
    let faces = [
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::Y),
        (Vec3::Z, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y),
        (Vec3::Y, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::Z),
    ];
    for (n, v) in faces {
        // u x v = n, so (-u-v, +u-v, +u+v, -u+v) runs counter-clockwise seen from outside.
        let u = v.cross(n);
        let base = mesh.vertices.len() as u32;
        for (s, t, uv) in [
            (-1.0, -1.0, Vec2::new(0.0, 1.0)),
            (1.0, -1.0, Vec2::new(1.0, 1.0)),
            (1.0, 1.0, Vec2::new(1.0, 0.0)),
            (-1.0, 1.0, Vec2::new(0.0, 0.0)),
        ] {
            let p = (n + u * s + v * t) * half;
            mesh.vertices.push(vertex(p, n, uv));
        }
        mesh.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh
}

/// A box of the given full size whose edges and corners are rounded with `radius`
/// (clamped to half the smallest side), `segments` steps per rounded edge; smooth normals.
pub fn rounded_box(size: Vec3, radius: f32, segments: u32) -> Mesh {
    let half = size * 0.5;
    let radius = radius.min(half.min_element()).max(0.0);
    if radius <= 1e-6 {
        return cuboid(size);
    }
    let segments = segments.max(1);
    let inner = half - Vec3::splat(radius);
    // Grid coordinates along one face axis of half-length h: `segments` steps across each
    // rounded band and one across the flat middle.
    let coords = |h: f32, inner: f32| -> Vec<f32> {
        let mut c = Vec::new();
        for k in 0..=segments {
            c.push(-h + (h - inner) * k as f32 / segments as f32);
        }
        for k in 0..=segments {
            c.push(inner + (h - inner) * k as f32 / segments as f32);
        }
        if inner <= 1e-6 {
            c.remove(segments as usize + 1);
        }
        c
    };
    let mut mesh = Mesh { name: "rounded box".into(), ..Default::default() };
    let faces = [
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::Y),
        (Vec3::Z, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y),
        (Vec3::Y, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::Z),
    ];
    for (n, v) in faces {
        let u = v.cross(n);
        let (hn, hu, hv) = (n.abs().dot(half), u.abs().dot(half), v.abs().dot(half));
        let (iu, iv) = (u.abs().dot(inner), v.abs().dot(inner));
        let cu = coords(hu, iu);
        let cv = coords(hv, iv);
        let base = mesh.vertices.len() as u32;
        for (j, &t) in cv.iter().enumerate() {
            for (i, &s) in cu.iter().enumerate() {
                let p = n * hn + u * s + v * t;
                let core = p.clamp(-inner, inner);
                let dir = (p - core).normalize_or(n);
                let uv = Vec2::new(i as f32 / (cu.len() - 1) as f32, 1.0 - j as f32 / (cv.len() - 1) as f32);
                mesh.vertices.push(vertex(core + dir * radius, dir, uv));
            }
        }
        let row = cu.len() as u32;
        for j in 0..cv.len() as u32 - 1 {
            for i in 0..row - 1 {
                let a = base + j * row + i;
                let b = a + 1;
                let c = a + row + 1;
                let d = a + row;
                mesh.indices.extend([a, b, c, a, c, d]);
            }
        }
    }
    mesh
}

/// The angle of step `s` of `n` around a full turn, exactly 0 again at `s = n`: the two
/// copies of a seam's vertex (one per UV side) get bit-identical positions, which is what
/// makes the mesh closed for [`super::closed::closed_outward`] (and back-face culled).
fn turn(s: u32, n: u32) -> f32 {
    TAU * (s % n) as f32 / n as f32
}

/// A sphere with `segments` steps around the Y axis and `rings` from pole to pole; the
/// uv seam is at +X, v = 0 at the north pole.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let segments = segments.max(3);
    let rings = rings.max(2);
    let mut mesh = Mesh { name: "sphere".into(), ..Default::default() };
    for r in 0..=rings {
        // The poles exactly on the axis (sin(PI) is not 0 in f32), so that each pole's
        // vertices share one position.
        let (sin_phi, cos_phi) = if r == rings { (0.0, -1.0) } else { (PI * r as f32 / rings as f32).sin_cos() };
        for s in 0..=segments {
            let theta = turn(s, segments);
            let n = Vec3::new(sin_phi * theta.cos(), cos_phi, -sin_phi * theta.sin());
            let uv = Vec2::new(s as f32 / segments as f32, r as f32 / rings as f32);
            mesh.vertices.push(vertex(n * radius, n, uv));
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * row + s;
            let b = a + row;
            let c = b + 1;
            let d = a + 1;
            if r != rings - 1 {
                mesh.indices.extend([a, b, c]);
            }
            if r != 0 {
                mesh.indices.extend([a, c, d]);
            }
        }
    }
    mesh
}

/// A capped frustum along Y from y = -height/2 (radius `bottom_radius`) to y = +height/2
/// (radius `top_radius`); a zero radius makes a point (a cone) and no cap there.
pub fn frustum(bottom_radius: f32, top_radius: f32, height: f32, segments: u32) -> Mesh {
    let segments = segments.max(3);
    let (rb, rt) = (bottom_radius.max(0.0), top_radius.max(0.0));
    let h2 = height * 0.5;
    let mut mesh = Mesh { name: "frustum".into(), ..Default::default() };
    let ring = |theta: f32| Vec3::new(theta.cos(), 0.0, -theta.sin());
    // Side: two rows, top first. The apex of a cone gets one vertex per segment, at the
    // segment's middle angle, so that its normal is the average of the segment's edges.
    for (row, (radius, y)) in [(rt, h2), (rb, -h2)].into_iter().enumerate() {
        for s in 0..=segments {
            let mut theta = turn(s, segments);
            if radius == 0.0 && row == 0 {
                theta += PI / segments as f32;
            }
            let radial = ring(theta);
            let normal = radial * height + Vec3::Y * (rb - rt);
            let uv = Vec2::new(s as f32 / segments as f32, row as f32);
            mesh.vertices.push(vertex(radial * radius + Vec3::Y * y, normal, uv));
        }
    }
    let row = segments + 1;
    for s in 0..segments {
        let (a, b, c, d) = (s, s + row, s + row + 1, s + 1);
        // Skip the triangles that collapse at an apex.
        if rb > 0.0 {
            mesh.indices.extend([a, b, c]);
        }
        if rt > 0.0 {
            mesh.indices.extend([a, c, d]);
        }
    }
    // Caps.
    for (radius, y, n) in [(rt, h2, Vec3::Y), (rb, -h2, Vec3::NEG_Y)] {
        if radius <= 0.0 {
            continue;
        }
        let center = mesh.vertices.len() as u32;
        mesh.vertices.push(vertex(Vec3::Y * y, n, Vec2::new(0.5, 0.5)));
        for s in 0..=segments {
            let radial = ring(turn(s, segments));
            let uv = Vec2::new(0.5 + 0.5 * radial.x, 0.5 + 0.5 * radial.z * n.y);
            mesh.vertices.push(vertex(radial * radius + Vec3::Y * y, n, uv));
        }
        for s in 0..segments {
            let (p, q) = (center + 1 + s, center + 2 + s);
            if n.y > 0.0 {
                mesh.indices.extend([center, p, q]);
            } else {
                mesh.indices.extend([center, q, p]);
            }
        }
    }
    mesh
}

/// A capped cylinder along Y, centred on the origin.
pub fn cylinder(radius: f32, height: f32, segments: u32) -> Mesh {
    Mesh { name: "cylinder".into(), ..frustum(radius, radius, height, segments) }
}

/// A cone along Y with its base (capped) at y = -height/2 and its apex at y = +height/2.
pub fn cone(radius: f32, height: f32, segments: u32) -> Mesh {
    Mesh { name: "cone".into(), ..frustum(radius, 0.0, height, segments) }
}

/// A torus around the Y axis (lying flat on the XZ plane): `major_radius` to the tube's
/// centre, `minor_radius` the tube's; `major_segments` around Y, `minor_segments` around
/// the tube.
pub fn torus(major_radius: f32, minor_radius: f32, major_segments: u32, minor_segments: u32) -> Mesh {
    let (ms, ns) = (major_segments.max(3), minor_segments.max(3));
    let mut mesh = Mesh { name: "torus".into(), ..Default::default() };
    for i in 0..=ms {
        let theta = turn(i, ms);
        let radial = Vec3::new(theta.cos(), 0.0, -theta.sin());
        for j in 0..=ns {
            let phi = turn(j, ns);
            let n = radial * phi.cos() + Vec3::Y * phi.sin();
            let p = radial * major_radius + n * minor_radius;
            let uv = Vec2::new(i as f32 / ms as f32, j as f32 / ns as f32);
            mesh.vertices.push(vertex(p, n, uv));
        }
    }
    let row = ns + 1;
    for i in 0..ms {
        for j in 0..ns {
            let a = i * row + j;
            let b = a + row;
            let c = b + 1;
            let d = a + 1;
            mesh.indices.extend([a, b, c, a, c, d]);
        }
    }
    mesh
}

/// A flat-shaded crystal: a `sides`-sided bipyramid `height` tall, centred on the origin,
/// widest (`radius`) at 30% of its height from the bottom tip.
pub fn crystal(radius: f32, height: f32, sides: u32) -> Mesh {
    let sides = sides.max(3);
    let mut mesh = Mesh { name: "crystal".into(), ..Default::default() };
    let top = Vec3::Y * (height * 0.5);
    let bottom = Vec3::Y * (-height * 0.5);
    let waist_y = -height * 0.5 + height * 0.3;
    let ring = |s: u32| {
        let theta = turn(s, sides);
        Vec3::new(theta.cos() * radius, waist_y, -theta.sin() * radius)
    };
    for s in 0..sides {
        let (p, q) = (ring(s), ring(s + 1));
        for tri in [[top, p, q], [bottom, q, p]] {
            let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
            let base = mesh.vertices.len() as u32;
            for (k, corner) in tri.into_iter().enumerate() {
                let uv = Vec2::new([0.5, 0.0, 1.0][k], if k == 0 { 0.0 } else { 1.0 });
                mesh.vertices.push(vertex(corner, n, uv));
            }
            mesh.indices.extend([base, base + 1, base + 2]);
        }
    }
    mesh
}

fn grid(size_x: f32, size_z: f32, nx: u32, nz: u32, height: impl Fn(f32, f32) -> f32) -> Mesh {
    let (nx, nz) = (nx.max(1), nz.max(1));
    let mut mesh = Mesh::default();
    for i in 0..=nx {
        for j in 0..=nz {
            let (u, v) = (i as f32 / nx as f32, j as f32 / nz as f32);
            let x = (u - 0.5) * size_x;
            let z = (v - 0.5) * size_z;
            mesh.vertices.push(vertex(Vec3::new(x, height(x, z), z), Vec3::Y, Vec2::new(u, v)));
        }
    }
    let row = nz + 1;
    for i in 0..nx {
        for j in 0..nz {
            let a = i * row + j;
            let b = a + 1; // +z
            let c = b + row; // +x +z
            let d = a + row; // +x
            mesh.indices.extend([a, b, c, a, c, d]);
        }
    }
    mesh
}

/// A flat rectangle at y = 0 facing +Y, centred on the origin, split into
/// `subdivisions` x `subdivisions` quads; u runs along +X, v along +Z.
pub fn plane(size_x: f32, size_z: f32, subdivisions: u32) -> Mesh {
    Mesh { name: "plane".into(), ..grid(size_x, size_z, subdivisions, subdivisions, |_, _| 0.0) }
}

/// A square terrain `size` metres on a side centred on the origin, with
/// `resolution` x `resolution` quads and heights `height_fn(x, z)`; smooth normals.
pub fn heightfield_terrain(size: f32, resolution: u32, height_fn: impl Fn(f32, f32) -> f32) -> Mesh {
    let mut mesh = Mesh { name: "terrain".into(), ..grid(size, size, resolution, resolution, height_fn) };
    generate_normals(&mut mesh);
    mesh
}

/// Replaces every vertex normal with the area-weighted average of the normals of the
/// triangles that use the vertex (smooth across shared vertices, flat across split ones).
/// A vertex no triangle uses (or only degenerate ones) gets +Y. Out-of-range indices are
/// ignored.
pub fn generate_normals(mesh: &mut Mesh) {
    let mut sums = vec![Vec3::ZERO; mesh.vertices.len()];
    for tri in mesh.indices.chunks_exact(3) {
        let idx = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        if idx.iter().any(|&i| i >= sums.len()) {
            continue;
        }
        let [a, b, c] = idx.map(|i| Vec3::from(mesh.vertices[i].position));
        // The cross product's length is twice the triangle's area: area weighting.
        let n = (b - a).cross(c - a);
        if !n.is_finite() {
            continue;
        }
        for i in idx {
            sums[i] += n;
        }
    }
    for (v, n) in mesh.vertices.iter_mut().zip(sums) {
        v.normal = n.normalize_or(Vec3::Y).to_array();
    }
}

/// MikkTSpace tangents (the convention normal-map bakers use, via `bevy_mikktspace`) from
/// the mesh's positions, normals and UV set `uv_set` (0 or 1), written into each vertex's
/// `tangent` (xyz unit, w the bitangent sign). Vertices shared between triangles take the
/// last triangle's tangent, which MikkTSpace makes the same for a vertex whose position,
/// normal and UV agree (files split vertices at UV seams). Degenerate triangles keep the
/// default tangent.
pub fn generate_tangents(mesh: &mut Mesh, uv_set: u32) {
    struct Geometry<'a> {
        mesh: &'a mut Mesh,
        uv_set: u32,
    }
    impl Geometry<'_> {
        fn vertex(&self, face: usize, vert: usize) -> &Vertex {
            &self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize]
        }
    }
    impl bevy_mikktspace::Geometry for Geometry<'_> {
        fn num_faces(&self) -> usize {
            self.mesh.indices.len() / 3
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.vertex(face, vert).position
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.vertex(face, vert).normal
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            // glTF's v runs down the image; MikkTSpace (as the baking tools run it) wants it
            // up, so that bitangent = cross(normal, tangent) * w points up the image, the
            // normal map's +Y (what glTF specifies and its sample viewer does).
            let v = self.vertex(face, vert);
            let uv = if self.uv_set == 1 { v.uv1 } else { v.uv };
            [uv[0], 1.0 - uv[1]]
        }
        fn set_tangent(&mut self, tangent_space: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
            if let Some(t) = tangent_space {
                let i = self.mesh.indices[face * 3 + vert] as usize;
                self.mesh.vertices[i].tangent = t.tangent_encoded();
            }
        }
    }
    if mesh.indices.iter().any(|&i| i as usize >= mesh.vertices.len()) {
        return;
    }
    // The crate's error type has no values: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut Geometry { mesh, uv_set });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Indices in range, unit normals, no degenerate triangles, and every triangle's
    /// vertex normals agree with its winding (counter-clockwise from outside).
    fn check(mesh: &Mesh) {
        assert!(!mesh.vertices.is_empty(), "{}: no vertices", mesh.name);
        assert!(!mesh.indices.is_empty(), "{}: no indices", mesh.name);
        assert_eq!(mesh.indices.len() % 3, 0, "{}", mesh.name);
        for v in &mesh.vertices {
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-4, "{}: normal {n}", mesh.name);
            assert!(Vec3::from(v.position).is_finite());
            assert!(v.uv.iter().all(|c| c.is_finite()));
        }
        for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
            for &i in tri {
                assert!((i as usize) < mesh.vertices.len(), "{}: index {i}", mesh.name);
            }
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| mesh.vertices[i as usize]);
            let face = (Vec3::from(b.position) - Vec3::from(a.position))
                .cross(Vec3::from(c.position) - Vec3::from(a.position));
            assert!(face.length() > 1e-9, "{}: triangle {t} is degenerate", mesh.name);
            let face = face.normalize();
            for v in [a, b, c] {
                assert!(Vec3::from(v.normal).dot(face) > 0.0, "{}: triangle {t} winds against its normal", mesh.name);
            }
        }
    }

    /// For a convex solid around the origin, face normals point away from the centre.
    fn check_outward(mesh: &Mesh) {
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| Vec3::from(mesh.vertices[i as usize].position));
            let face = (b - a).cross(c - a);
            let centroid = (a + b + c) / 3.0;
            assert!(face.dot(centroid) > 0.0, "{}: face points inwards", mesh.name);
        }
    }

    /// The signed volume (divergence theorem) is positive for an outward-wound closed mesh.
    fn volume(mesh: &Mesh) -> f32 {
        mesh.indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.vertices[i as usize].position));
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn solids_are_valid_and_outward() {
        let solids = [
            cuboid(Vec3::new(1.0, 2.0, 3.0)),
            rounded_box(Vec3::new(1.0, 0.6, 2.0), 0.1, 3),
            rounded_box(Vec3::splat(1.0), 0.5, 4),
            uv_sphere(1.5, 24, 12),
            cylinder(0.5, 2.0, 16),
            cone(0.5, 1.0, 12),
            frustum(1.0, 0.5, 1.0, 8),
            crystal(0.3, 1.0, 6),
        ];
        for mesh in &solids {
            check(mesh);
            check_outward(mesh);
            assert!(volume(mesh) > 0.0, "{}", mesh.name);
        }
        let torus = torus(1.0, 0.25, 32, 12);
        check(&torus);
        assert!(volume(&torus) > 0.0);
    }

    #[test]
    fn volumes_match_formulas() {
        let close = |a: f32, b: f32, tol: f32| (a - b).abs() <= tol * b.abs();
        assert!(close(volume(&cuboid(Vec3::new(1.0, 2.0, 3.0))), 6.0, 1e-5));
        assert!(close(volume(&uv_sphere(1.0, 64, 32)), 4.0 / 3.0 * PI, 0.01));
        assert!(close(volume(&cylinder(1.0, 2.0, 64)), TAU, 0.01));
        assert!(close(volume(&cone(1.0, 3.0, 64)), PI, 0.01));
        assert!(close(volume(&torus(2.0, 0.5, 64, 32)), 2.0 * PI * PI * 2.0 * 0.25, 0.01));
        // A fully rounded unit box is a sphere.
        assert!(close(volume(&rounded_box(Vec3::splat(2.0), 1.0, 16)), 4.0 / 3.0 * PI, 0.02));
    }

    #[test]
    fn solids_are_centred() {
        for mesh in
            [cuboid(Vec3::ONE), uv_sphere(1.0, 8, 6), cylinder(1.0, 1.0, 8), cone(1.0, 2.0, 8), crystal(0.5, 2.0, 6)]
        {
            let mut lo = Vec3::splat(f32::MAX);
            let mut hi = Vec3::splat(f32::MIN);
            for v in &mesh.vertices {
                lo = lo.min(Vec3::from(v.position));
                hi = hi.max(Vec3::from(v.position));
            }
            assert!(((lo + hi) * 0.5).abs().max_element() < 1e-5, "{}", mesh.name);
        }
    }

    #[test]
    fn planes_and_terrain_face_up() {
        let p = plane(4.0, 2.0, 3);
        check(&p);
        assert_eq!(p.vertices.len(), 16);
        assert!(p.vertices.iter().all(|v| v.normal == [0.0, 1.0, 0.0]));
        let t = heightfield_terrain(10.0, 20, |x, z| (x * 0.7).sin() + 0.3 * z);
        check(&t);
        assert!(t.vertices.iter().all(|v| v.normal[1] > 0.0));
        // Smooth normals of a tilted plane are the plane's normal.
        let tilted = heightfield_terrain(10.0, 8, |x, _| 0.5 * x);
        let expected = Vec3::new(-0.5, 1.0, 0.0).normalize();
        for v in &tilted.vertices {
            assert!(Vec3::from(v.normal).distance(expected) < 1e-5);
        }
    }

    #[test]
    fn mikktspace_tangents_follow_u_on_a_quad() {
        // A quad in the XZ plane, normal +Y, u along +X and v along +Z: tangent +X. glTF's
        // v runs down the image, so the image's up (the normal map's +Y) is -Z: w = +1,
        // bitangent = cross(n, t) = -Z.
        let mut mesh = Mesh {
            name: "quad".into(),
            vertices: vec![
                Vertex::new([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0]),
                Vertex::new([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0]),
                Vertex::new([1.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 1.0]),
                Vertex::new([0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 1.0]),
            ],
            indices: vec![0, 2, 1, 0, 3, 2],
        };
        for v in &mut mesh.vertices {
            v.tangent = [0.0; 4];
        }
        generate_tangents(&mut mesh, 0);
        for v in &mesh.vertices {
            let t = Vec3::new(v.tangent[0], v.tangent[1], v.tangent[2]);
            assert!(t.distance(Vec3::X) < 1e-5, "{t}");
            let bitangent = Vec3::from(v.normal).cross(t) * v.tangent[3];
            assert!(bitangent.distance(-Vec3::Z) < 1e-5, "up the image is -Z: {bitangent}");
            assert_eq!(v.tangent[3], 1.0);
        }
    }

    #[test]
    fn generate_normals_recovers_shape_normals() {
        for original in [uv_sphere(1.0, 32, 16), torus(1.0, 0.3, 32, 16)] {
            let mut mesh = original.clone();
            for v in &mut mesh.vertices {
                v.normal = [0.0; 3];
            }
            generate_normals(&mut mesh);
            check(&mesh);
            // Away from the uv seams and poles (where vertices are split) they match.
            for (a, b) in mesh.vertices.iter().zip(&original.vertices) {
                let interior = a.uv.iter().all(|&c| c > 1e-4 && c < 1.0 - 1e-4);
                if interior {
                    let dot = Vec3::from(a.normal).dot(Vec3::from(b.normal));
                    assert!(dot > 0.995, "{}: {dot}", mesh.name);
                }
            }
        }
        let mut cube = cuboid(Vec3::ONE);
        let expected: Vec<_> = cube.vertices.iter().map(|v| v.normal).collect();
        generate_normals(&mut cube);
        for (v, n) in cube.vertices.iter().zip(expected) {
            assert!(Vec3::from(v.normal).distance(Vec3::from(n)) < 1e-6);
        }
        // Bad indices and unused vertices do not panic.
        let mut broken = Mesh { name: "broken".into(), vertices: vec![Vertex::default(); 4], indices: vec![0, 1, 9] };
        generate_normals(&mut broken);
        assert!(broken.vertices.iter().all(|v| v.normal == [0.0, 1.0, 0.0]));
    }

    #[test]
    fn append_transforms_normals() {
        let mut dst = Mesh::default();
        let src = uv_sphere(1.0, 16, 8);
        append(&mut dst, &src, Mat4::from_translation(Vec3::X * 3.0));
        append(&mut dst, &src, Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0)));
        assert_eq!(dst.vertices.len(), 2 * src.vertices.len());
        check(&dst);
    }
}
