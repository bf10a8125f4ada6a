//! Which meshes are closed surfaces wound outwards, so that their back faces can be culled.
//!
//! Seen from outside, a ray meets a closed surface first where it enters it, on a front
//! face; the back faces behind are hidden in the G-buffer and never the nearest depth in a
//! shadow map whose light lies outside the mesh. Culling them draws the same surfaces with
//! half the triangles: on lavapipe, whose binning of the geometry passes runs on one
//! thread, that is about 10 ms of a 1280x720 arena frame. Open meshes (a ground plane, a
//! leaf, an imported mesh with holes) and meshes wound inside out keep both sides.
//!
//! The test: vertices at bit-identical positions are welded (a mesh splits a vertex per
//! normal or UV seam, with the same position copied, as glTF exporters write it); then
//! every edge must be used exactly once in each direction (closed, consistently wound,
//! manifold), and every connected part must enclose a positive signed volume
//! (counter-clockwise seen from outside, glTF's front faces).

use super::Mesh;

/// Whether `mesh` is a closed, consistently wound surface whose every connected part has
/// its front faces outwards: back faces are then hidden from any viewer outside it. False
/// for an empty mesh, an out-of-range index, an open or non-manifold edge, or a part wound
/// inside out (or enclosing no volume).
pub fn closed_outward(mesh: &Mesh) -> bool {
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position.map(|x| x + 0.0)).collect();
    // Each vertex's welded id: the rank of its position's bits (+0.0 for -0.0, above).
    let key = |i: u32| positions[i as usize].map(f32::to_bits);
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    order.sort_unstable_by_key(|&i| key(i));
    let mut weld = vec![0u32; positions.len()];
    let mut id = 0u32;
    for (k, &i) in order.iter().enumerate() {
        if k > 0 && key(i) != key(order[k - 1]) {
            id += 1;
        }
        weld[i as usize] = id;
    }
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(mesh.indices.len() / 3);
    for t in mesh.indices.chunks_exact(3) {
        if t.iter().any(|&i| i as usize >= positions.len()) {
            return false;
        }
        let w = [weld[t[0] as usize], weld[t[1] as usize], weld[t[2] as usize]];
        // Collapsed by the weld: it covers no pixel and its edges cancel out.
        if w[0] != w[1] && w[1] != w[2] && w[2] != w[0] {
            triangles.push(w);
        }
    }
    if triangles.is_empty() {
        return false;
    }
    // Directed edges as (from << 32 | to): each must occur once, and its reverse once.
    let mut edges: Vec<u64> = triangles
        .iter()
        .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
        .map(|(from, to)| (u64::from(from) << 32) | u64::from(to))
        .collect();
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0] == w[1]) {
        return false;
    }
    let reverse = |e: u64| e.rotate_left(32);
    if edges.iter().any(|&e| edges.binary_search(&reverse(e)).is_err()) {
        return false;
    }
    // Connected parts (union-find over the welded vertices), each with its signed volume:
    // the sum over its triangles of det(a, b, c) / 6, relative to the mesh's first vertex
    // (the sum of a closed part does not depend on the origin; a near one keeps it exact).
    let mut parent: Vec<u32> = (0..=id).collect();
    fn root(parent: &mut [u32], mut v: u32) -> u32 {
        while parent[v as usize] != v {
            parent[v as usize] = parent[parent[v as usize] as usize];
            v = parent[v as usize];
        }
        v
    }
    for &[a, b, c] in &triangles {
        for (x, y) in [(a, b), (b, c)] {
            let (rx, ry) = (root(&mut parent, x), root(&mut parent, y));
            parent[rx as usize] = ry;
        }
    }
    // A welded id's position (any of its vertices: they are the same).
    let mut welded_position = vec![[0.0f64; 3]; id as usize + 1];
    let origin = positions[0].map(f64::from);
    for (i, p) in positions.iter().enumerate() {
        welded_position[weld[i] as usize] = [0, 1, 2].map(|k| f64::from(p[k]) - origin[k]);
    }
    let mut volume = vec![0.0f64; id as usize + 1];
    for &[a, b, c] in &triangles {
        let [p, q, r] = [a, b, c].map(|v| welded_position[v as usize]);
        let det = p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
            + p[2] * (q[0] * r[1] - q[1] * r[0]);
        volume[root(&mut parent, a) as usize] += det;
    }
    let roots: std::collections::HashSet<u32> = triangles.iter().map(|t| root(&mut parent, t[0])).collect();
    roots.iter().all(|&r| volume[r as usize] > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes;
    use glam::Vec3;

    #[test]
    fn the_solid_shapes_are_closed_and_outward() {
        let solids = [
            ("cuboid", shapes::cuboid(Vec3::new(1.0, 2.0, 3.0))),
            ("rounded box", shapes::rounded_box(Vec3::ONE, 0.08, 4)),
            ("rock", shapes::rounded_box(Vec3::new(1.0, 0.7, 0.8), 0.2, 2)),
            ("uv sphere", shapes::uv_sphere(0.5, 24, 12)),
            ("fine uv sphere", shapes::uv_sphere(1.0, 64, 32)),
            ("cylinder", shapes::cylinder(0.5, 1.0, 20)),
            ("column", shapes::cylinder(0.25, 0.9, 48)),
            ("cone", shapes::cone(0.5, 1.0, 16)),
            ("torus", shapes::torus(0.45, 0.15, 96, 32)),
            ("ring", shapes::torus(0.5, 0.08, 32, 8)),
            ("crystal", shapes::crystal(0.25, 1.0, 6)),
        ];
        for (name, mesh) in solids {
            assert!(closed_outward(&mesh), "{name} should be closed and wound outwards");
        }
    }

    #[test]
    fn open_flipped_and_broken_meshes_keep_both_sides() {
        assert!(!closed_outward(&shapes::plane(6.0, 6.0, 12)), "a plane is open");
        assert!(!closed_outward(&Mesh::default()), "an empty mesh encloses nothing");

        let mut inside_out = shapes::cuboid(Vec3::ONE);
        for t in inside_out.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        assert!(!closed_outward(&inside_out), "a box wound inside out");

        let mut holed = shapes::uv_sphere(0.5, 24, 12);
        holed.indices.truncate(holed.indices.len() - 3);
        assert!(!closed_outward(&holed), "a sphere with a missing triangle");

        let mut flipped_one = shapes::cuboid(Vec3::ONE);
        flipped_one.indices.swap(1, 2);
        assert!(!closed_outward(&flipped_one), "a box with one triangle wound the other way");

        let mut out_of_range = shapes::cuboid(Vec3::ONE);
        out_of_range.indices[0] = 1000;
        assert!(!closed_outward(&out_of_range));

        // Two boxes, one of them inside out: each part must face outwards.
        let mut pair = shapes::cuboid(Vec3::ONE);
        let base = pair.vertices.len() as u32;
        pair.vertices.extend(inside_out.vertices.iter().map(|v| {
            let mut v = *v;
            v.position[0] += 5.0;
            v
        }));
        pair.indices.extend(inside_out.indices.iter().map(|i| i + base));
        assert!(!closed_outward(&pair), "a part wound inside out beside one wound outwards");

        // The same box twice (every edge used twice in each direction): non-manifold.
        let mut doubled = shapes::cuboid(Vec3::ONE);
        let indices = doubled.indices.clone();
        doubled.indices.extend(indices);
        assert!(!closed_outward(&doubled));
    }

    #[test]
    fn two_outward_parts_are_closed() {
        let mut pair = shapes::cuboid(Vec3::ONE);
        let other = shapes::uv_sphere(0.5, 24, 12);
        let base = pair.vertices.len() as u32;
        pair.vertices.extend(other.vertices.iter().map(|v| {
            let mut v = *v;
            v.position[1] += 3.0;
            v
        }));
        pair.indices.extend(other.indices.iter().map(|i| i + base));
        assert!(closed_outward(&pair));
    }
}
