//! Tests of the built-in scenes: valid, deterministic, and shaped as the modes describe.

use std::f32::consts::FRAC_PI_2;

use super::game::{MAP_SIZE, PLATEAUS, ground};
use super::*;

fn check_valid(scene: &Scene) {
    for o in &scene.objects {
        assert!(o.mesh < scene.meshes.len(), "{}: mesh {}", o.name, o.mesh);
        assert!(o.material < scene.materials.len(), "{}: material", o.name);
        assert!(o.world_from_object.is_finite(), "{}", o.name);
        assert!(o.world_from_object.determinant() > 0.0, "{}: mirrored", o.name);
    }
    for m in &scene.materials {
        assert!(m.base_color_texture.is_none_or(|t| t.texture < scene.textures.len()));
        assert!((0.0..=1.0).contains(&m.gloss));
    }
    for mesh in &scene.meshes {
        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
    }
    for l in &scene.lights {
        assert!(l.position.is_finite() && l.color.is_finite(), "{}", l.name);
        assert!(l.range_m.is_finite() && l.range_m > 0.0, "{}", l.name);
        assert!(l.intensity_cd > 0.0, "{}", l.name);
        assert!((l.direction.length() - 1.0).abs() < 1e-4, "{}", l.name);
        if let LocalLightKind::Spot { inner_cone_rad, outer_cone_rad } = l.kind {
            assert!(0.0 <= inner_cone_rad && inner_cone_rad <= outer_cone_rad);
            assert!(outer_cone_rad < FRAC_PI_2);
        }
    }
    let (lo, hi) = scene.bounds();
    assert!(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all());
    let sun = scene.sun.as_ref().expect("sun");
    assert!((sun.direction_to_sun.length() - 1.0).abs() < 1e-4);
    let camera = scene.camera.expect("camera");
    assert!(camera.near_m > 0.0 && camera.far_m > camera.near_m);
    assert!(camera.view_from_world().is_finite());
}

fn fingerprint(scene: &Scene) -> (usize, usize, usize, Vec3, Vec3, Vec3, Vec3) {
    (
        scene.objects.len(),
        scene.lights.len(),
        scene.meshes.len(),
        scene.objects[0].world_from_object.w_axis.truncate(),
        scene.objects.last().unwrap().world_from_object.w_axis.truncate(),
        scene.lights[0].position,
        scene.lights.last().unwrap().position,
    )
}

#[test]
fn scenes_are_deterministic() {
    assert_eq!(fingerprint(&game()), fingerprint(&game()));
    assert_eq!(fingerprint(&story()), fingerprint(&story()));
    assert_eq!(game().bounds(), game().bounds());
}

#[test]
fn by_name_knows_every_name() {
    for name in NAMES {
        assert_eq!(by_name(name).expect(name).name, *name);
    }
    assert!(by_name("nope").is_none());
}

#[test]
fn game_scene() {
    let scene = game();
    check_valid(&scene);
    assert!(scene.lights.len() >= 100, "{} lights", scene.lights.len());
    assert!(scene.objects.len() >= 200, "{} objects", scene.objects.len());
    assert!(scene.meshes.len() <= 10, "props share meshes");
    let (lo, hi) = scene.bounds();
    assert!((hi.x - lo.x - MAP_SIZE).abs() < 0.01 && (hi.z - lo.z - MAP_SIZE).abs() < 0.01);
    for l in &scene.lights {
        if l.kind == LocalLightKind::Point {
            assert!((3.0..=8.0).contains(&l.range_m));
            assert!((2.0..=10.0).contains(&l.intensity_cd));
        }
    }
    // The battle cluster: somewhere more than 8 light volumes overlap.
    let max_overlap = (0..=40)
        .flat_map(|i| (0..=40).map(move |j| Vec2::new(i as f32 - 20.0, j as f32 - 20.0)))
        .map(|p| {
            let p = ground(p);
            scene.lights.iter().filter(|l| l.position.distance(p) < l.range_m).count()
        })
        .max()
        .unwrap();
    assert!(max_overlap > 8, "max overlap {max_overlap}");
    let camera = scene.camera.unwrap();
    let distance = camera.eye.distance(camera.target);
    assert!((30.0..=40.0).contains(&distance));
}

#[test]
fn game_terrain_has_plateaus_and_ramps() {
    let (cx, cz, r, h) = PLATEAUS[0];
    assert!((game_terrain_height(cx, cz) - h).abs() < 0.5);
    assert!(game_terrain_height(cx + r + 2.0, cz) < 1.5);
    // Half-way down the ramp is half-way up.
    let dir = Vec2::new(1.0, 1.0).normalize();
    let mid = Vec2::new(cx, cz) + dir * (r - 1.0 + 4.5);
    let y = game_terrain_height(mid.x, mid.y);
    assert!(y > 0.8 && y < h, "ramp at {y}");
}

#[test]
fn story_scene() {
    let scene = story();
    check_valid(&scene);
    assert!((3..=6).contains(&scene.lights.len()));
    assert!(scene.lights.iter().any(|l| matches!(l.kind, LocalLightKind::Spot { .. })));
    let (lo, hi) = scene.bounds();
    assert!((hi - lo).max_element() < 8.0, "a few metres across");
    let camera = scene.camera.unwrap();
    assert!((4.0..=6.0).contains(&camera.eye.distance(camera.target)));
    for l in &scene.lights {
        assert!((4.0..=12.0).contains(&l.range_m));
    }
}
