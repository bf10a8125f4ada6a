//! Tests of the GPU scene's CPU side: the view frustum's culling and the mesh split.

use super::*;
use crate::scene::{Camera, shapes};

#[test]
fn the_frustum_keeps_what_the_camera_may_see_and_drops_what_it_cannot() {
    let camera = Camera {
        eye: Vec3::ZERO,
        target: Vec3::NEG_Z,
        up: Vec3::Y,
        fov_y_rad: 90f32.to_radians(),
        near_m: 0.1,
        far_m: 100.0,
    };
    let frustum = Frustum::new(camera.clip_from_view(1.0) * camera.view_from_world());
    // In front, straddling each side plane, just past the far plane but reaching back.
    for (center, radius) in [
        (Vec3::new(0.0, 0.0, -10.0), 0.5),
        (Vec3::new(10.5, 0.0, -10.0), 1.0),
        (Vec3::new(0.0, -10.5, -10.0), 1.0),
        (Vec3::new(0.0, 0.0, -100.5), 1.0),
        (Vec3::new(0.0, 0.0, 0.5), 1.0),
    ] {
        assert!(frustum.may_see(center, radius), "{center} r {radius} is (partly) inside");
    }
    // Behind the eye, beyond the far plane, wholly left of / above the view.
    for (center, radius) in [
        (Vec3::new(0.0, 0.0, 5.0), 1.0),
        (Vec3::new(0.0, 0.0, -102.0), 1.0),
        (Vec3::new(-12.0, 0.0, -10.0), 1.0),
        (Vec3::new(0.0, 12.0, -10.0), 1.0),
    ] {
        assert!(!frustum.may_see(center, radius), "{center} r {radius} is outside");
    }
}

#[test]
fn a_split_mesh_keeps_every_triangle_within_the_limits() {
    let mesh = shapes::uv_sphere(1.0, 40, 30);
    let (max_vertices, max_indices) = (200, 600);
    let parts = split_mesh(&mesh.vertices, &mesh.indices, max_vertices, max_indices);
    assert!(parts.len() > 1);
    let mut triangles = Vec::new();
    for (vertices, indices) in &parts {
        assert!(vertices.len() <= max_vertices && indices.len() <= max_indices);
        assert!(indices.iter().all(|&i| (i as usize) < vertices.len()));
        for t in indices.chunks_exact(3) {
            triangles.push(t.iter().map(|&i| vertices[i as usize].position).collect::<Vec<_>>());
        }
    }
    let original: Vec<Vec<[f32; 3]>> =
        mesh.indices.chunks_exact(3).map(|t| t.iter().map(|&i| mesh.vertices[i as usize].position).collect()).collect();
    assert_eq!(triangles, original, "the same triangles in the same order");
}

#[test]
fn triangles_naming_missing_vertices_are_dropped() {
    let mesh = shapes::uv_sphere(1.0, 8, 6);
    let mut indices = mesh.indices.clone();
    indices.extend_from_slice(&[0, 1, mesh.vertices.len() as u32]);
    let parts = split_mesh(&mesh.vertices, &indices, 3, 3);
    assert_eq!(parts.len() * 3, mesh.indices.len());
}
