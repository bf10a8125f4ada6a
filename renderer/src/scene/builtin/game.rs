//! The game mode's battlefield: the hilly terrain with its plateaus, cliffs and ramps, the
//! team bases, armies, crystal fields, rocks and trees placed on it from one random
//! sequence, their coloured lights, the transparent props, and the scalable arena
//! (`--props`, `--lights`) built from the same pieces.

use std::f32::consts::{FRAC_PI_2, TAU};

use glam::{Mat4, Quat, Vec2, Vec3};

use super::{Builder, Rng, box_between, hue, material, smoothstep, trs};
use crate::scene::{AlphaMode, Camera, Material, Scene, Sun, shapes};

/// Side of the game map, metres.
pub(super) const MAP_SIZE: f32 = 80.0;

/// Raised plateaus: centre x, centre z, radius, height above the lowland.
pub(super) const PLATEAUS: [(f32, f32, f32, f32); 3] =
    [(-24.0, -20.0, 11.0, 3.0), (24.0, 20.0, 10.0, 2.5), (-22.0, 25.0, 8.0, 4.0)];

/// Ramps down from a plateau: plateau index, direction (x, z) away from its centre, width.
const RAMPS: [(usize, f32, f32, f32); 2] = [(0, 1.0, 1.0, 5.0), (1, -1.0, -1.0, 5.0)];

/// Gentle rolling hills of the lowland, about +-1 m.
fn hills(x: f32, z: f32) -> f32 {
    0.55 * (x * 0.13).sin() * (z * 0.11 + 0.7).cos()
        + 0.35 * (x * 0.05 + z * 0.08 + 1.3).sin()
        + 0.12 * (x * 0.31 - z * 0.23).sin() * (z * 0.27).cos()
}

/// Terrain height of the game map at (x, z): hills, plateaus with 1.5 m cliffs, ramps.
pub fn game_terrain_height(x: f32, z: f32) -> f32 {
    let p = Vec2::new(x, z);
    let base = hills(x, z);
    let mut h = base;
    for &(cx, cz, radius, height) in &PLATEAUS {
        let d = p.distance(Vec2::new(cx, cz));
        let top = height + 0.25 * hills(x * 1.7, z * 1.7);
        let cliff = smoothstep(radius + 1.0, radius - 0.5, d);
        h = h.max(base + (top - base) * cliff);
    }
    for &(plateau, dx, dz, width) in &RAMPS {
        let (cx, cz, radius, height) = PLATEAUS[plateau];
        let dir = Vec2::new(dx, dz).normalize();
        let top = Vec2::new(cx, cz) + dir * (radius - 1.0);
        let length = 9.0;
        let rel = p - top;
        let t = rel.dot(dir) / length;
        if !(0.0..=1.0).contains(&t) {
            continue;
        }
        let lateral = rel.perp_dot(dir).abs();
        let mask = smoothstep(width * 0.5 + 0.6, width * 0.5, lateral);
        let ramp = height + (base - height) * smoothstep(0.0, 1.0, t);
        h = h.max(base + (ramp - base) * mask);
    }
    h
}

/// Steepness of the terrain at (x, z): the height gradient's length.
fn slope(x: f32, z: f32) -> f32 {
    let e = 0.25;
    let gx = game_terrain_height(x + e, z) - game_terrain_height(x - e, z);
    let gz = game_terrain_height(x, z + e) - game_terrain_height(x, z - e);
    Vec2::new(gx, gz).length() / (2.0 * e)
}

pub(super) fn ground(p: Vec2) -> Vec3 {
    Vec3::new(p.x, game_terrain_height(p.x, p.y), p.y)
}

/// The talk's game mode: an overhead view of a battlefield with many units and lights.
pub fn game() -> Scene {
    let mut rng = Rng::new(0x5C2_2008);
    let mut b = Builder::new("game");
    // Meshes and materials are added in this order, so their indices stay the same.
    let terrain = b.mesh("terrain", shapes::heightfield_terrain(MAP_SIZE, 160, game_terrain_height));
    let meshes = GameMeshes::new(&mut b);
    let m_terrain = b.material(material("terrain", [0.26, 0.27, 0.13], 0.03, 0.15));
    let materials = GameMaterials::new(&mut b);
    b.object("terrain", terrain, m_terrain, Mat4::IDENTITY);

    // Every step draws from the one random sequence, in this order.
    let buildings = add_game_buildings(&mut b, &mut rng, &meshes, &materials);
    add_game_armies(&mut b, &mut rng, &meshes, &materials);
    let fields = add_game_crystal_fields(&mut b, &mut rng, &meshes, &materials);
    add_game_rocks_and_trees(&mut b, &mut rng, &meshes, &materials);
    add_game_lights(&mut b, &mut rng, &buildings, &fields, &materials);
    add_game_transparencies(&mut b, &mut rng, meshes.unit_box, meshes.unit_sphere);

    b.scene.sun = Some(Sun {
        direction_to_sun: Vec3::new(0.4, 0.8, 0.3).normalize(),
        color: Vec3::new(1.0, 0.9, 0.76),
        illuminance_lux: 3.0,
    });
    // Overhead at 55 degrees of pitch, 36 m from the middle of the map, looking north (-Z).
    let target = ground(Vec2::ZERO);
    let pitch = 55f32.to_radians();
    b.scene.camera = Some(Camera {
        eye: target + Vec3::new(0.0, pitch.sin(), pitch.cos()) * 36.0,
        target,
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.5,
        far_m: 300.0,
    });
    b.scene
}

/// The game scene's shared meshes: every prop is one of these under a transform.
struct GameMeshes {
    unit_box: usize,
    unit_cylinder: usize,
    unit_sphere: usize,
    cone: usize,
    crystal: usize,
    rock: usize,
    ring: usize,
}

impl GameMeshes {
    fn new(b: &mut Builder) -> GameMeshes {
        GameMeshes {
            unit_box: b.mesh("box", shapes::cuboid(Vec3::ONE)),
            unit_cylinder: b.mesh("cylinder", shapes::cylinder(0.5, 1.0, 20)),
            unit_sphere: b.mesh("sphere", shapes::uv_sphere(0.5, 24, 12)),
            cone: b.mesh("cone", shapes::cone(0.5, 1.0, 16)),
            crystal: b.mesh("crystal", shapes::crystal(0.25, 1.0, 6)),
            rock: b.mesh("rock", shapes::rounded_box(Vec3::new(1.0, 0.7, 0.8), 0.2, 2)),
            ring: b.mesh("ring", shapes::torus(0.5, 0.08, 32, 8)),
        }
    }
}

/// The game scene's materials besides the terrain's.
struct GameMaterials {
    stone: usize,
    metal: usize,
    red: usize,
    blue: usize,
    crystal: usize,
    foliage: usize,
    wood: usize,
}

impl GameMaterials {
    fn new(b: &mut Builder) -> GameMaterials {
        GameMaterials {
            stone: b.material(material("stone", [0.42, 0.40, 0.37], 0.04, 0.25)),
            metal: b.material(Material {
                specular_color: [0.62, 0.62, 0.65],
                ..material("metal", [0.12, 0.12, 0.13], 0.0, 0.75)
            }),
            red: b.material(material("team red", [0.65, 0.07, 0.05], 0.08, 0.55)),
            blue: b.material(material("team blue", [0.05, 0.14, 0.65], 0.08, 0.55)),
            crystal: b.material(Material {
                specular_color: [0.35, 0.45, 0.55],
                emissive: [0.08, 0.30, 0.55],
                ..material("crystal", [0.15, 0.45, 0.85], 0.0, 0.85)
            }),
            foliage: b.material(material("foliage", [0.10, 0.26, 0.07], 0.03, 0.2)),
            wood: b.material(material("wood", [0.28, 0.18, 0.10], 0.03, 0.2)),
        }
    }
}

/// Buildings of several pieces each (barracks and towers): team bases on the two ramped
/// plateaus, neutral ones in the lowland and on the cliff-ringed plateau. Returns where
/// each stands and its team's material, for their lights.
fn add_game_buildings(
    b: &mut Builder,
    rng: &mut Rng,
    meshes: &GameMeshes,
    materials: &GameMaterials,
) -> Vec<(Vec2, usize)> {
    let buildings = game_building_sites(materials);
    for (i, &(site, team)) in buildings.iter().enumerate() {
        let base = ground(site) - Vec3::Y * 0.1;
        let yaw = rng.range(0.0, TAU);
        let building = BuildingPlacement { index: i, base, yaw, rotation: Quat::from_rotation_y(yaw), team };
        if i % 2 == 0 {
            add_game_barracks(b, rng, meshes, materials, &building);
        } else {
            add_game_tower(b, rng, meshes, materials, &building);
        }
    }

    buildings
}

/// Where each building stands and its team's material: four per team base around the two
/// ramped plateaus, then the neutral ones.
fn game_building_sites(materials: &GameMaterials) -> Vec<(Vec2, usize)> {
    let mut buildings: Vec<(Vec2, usize)> = Vec::new();
    let (ra, rb) = (PLATEAUS[0], PLATEAUS[1]);
    for k in 0..4 {
        let a = k as f32 * TAU / 4.0 + 0.4;
        buildings.push((Vec2::new(ra.0, ra.1) + Vec2::from_angle(a) * 5.5, materials.red));
        buildings.push((Vec2::new(rb.0, rb.1) + Vec2::from_angle(a + 0.8) * 5.0, materials.blue));
    }
    let pc = PLATEAUS[2];
    buildings.push((Vec2::new(pc.0, pc.1), materials.stone));
    buildings.push((Vec2::new(6.0, 24.0), materials.stone));
    buildings.push((Vec2::new(28.0, -18.0), materials.stone));
    buildings
}

/// One building's placement: its number (in its parts' names), its base on the ground, its
/// yaw and the team material of its coloured parts.
struct BuildingPlacement {
    index: usize,
    base: Vec3,
    yaw: f32,
    rotation: Quat,
    team: usize,
}

impl BuildingPlacement {
    /// A point `offset` from the base in the building's frame.
    fn place(&self, offset: Vec3) -> Vec3 {
        self.base + self.rotation * offset
    }

    fn name(&self, part: &str) -> String {
        format!("building {} {part}", self.index)
    }
}

/// Barracks: a block with a roof slab, a chimney, a banner in the team's colour and a door.
fn add_game_barracks(
    b: &mut Builder,
    rng: &mut Rng,
    meshes: &GameMeshes,
    materials: &GameMaterials,
    building: &BuildingPlacement,
) {
    let (w, h, d) = (rng.range(2.6, 3.2), rng.range(1.4, 1.9), rng.range(2.2, 2.8));
    b.object(
        building.name("block"),
        meshes.unit_box,
        materials.stone,
        trs(Vec3::new(w, h, d), building.yaw, building.place(Vec3::Y * (h * 0.5))),
    );
    b.object(
        building.name("roof"),
        meshes.unit_box,
        materials.metal,
        trs(Vec3::new(w + 0.3, 0.25, d + 0.3), building.yaw, building.place(Vec3::Y * (h + 0.125))),
    );
    b.object(
        building.name("chimney"),
        meshes.unit_cylinder,
        materials.metal,
        trs(Vec3::new(0.5, 1.1, 0.5), building.yaw, building.place(Vec3::new(w * 0.3, h + 0.8, -d * 0.25))),
    );
    b.object(
        building.name("banner"),
        meshes.unit_box,
        building.team,
        trs(Vec3::new(0.08, 1.0, 0.7), building.yaw, building.place(Vec3::new(w * 0.5 + 0.04, h * 0.55, 0.0))),
    );
    b.object(
        building.name("door"),
        meshes.unit_box,
        materials.wood,
        trs(Vec3::new(0.9, 1.1, 0.1), building.yaw, building.place(Vec3::new(0.0, 0.55, d * 0.5 + 0.05))),
    );
}

/// Tower: a column with a coloured band, a ring, a conical roof and a plinth.
fn add_game_tower(
    b: &mut Builder,
    rng: &mut Rng,
    meshes: &GameMeshes,
    materials: &GameMaterials,
    building: &BuildingPlacement,
) {
    let h = rng.range(2.6, 3.4);
    b.object(
        building.name("column"),
        meshes.unit_cylinder,
        materials.stone,
        trs(Vec3::new(1.6, h, 1.6), building.yaw, building.place(Vec3::Y * (h * 0.5))),
    );
    b.object(
        building.name("band"),
        meshes.unit_cylinder,
        building.team,
        trs(Vec3::new(1.7, 0.35, 1.7), building.yaw, building.place(Vec3::Y * (h * 0.7))),
    );
    b.object(
        building.name("ring"),
        meshes.ring,
        materials.metal,
        trs(Vec3::splat(1.9), building.yaw, building.place(Vec3::Y * (h * 0.3))),
    );
    b.object(
        building.name("roof"),
        meshes.cone,
        building.team,
        trs(Vec3::splat(2.2), building.yaw, building.place(Vec3::Y * (h + 1.1))),
    );
    b.object(
        building.name("plinth"),
        meshes.unit_box,
        materials.stone,
        trs(Vec3::new(2.4, 0.4, 2.4), building.yaw, building.place(Vec3::Y * 0.2)),
    );
}

/// Two armies of 50 units meeting in the middle of the map.
fn add_game_armies(b: &mut Builder, rng: &mut Rng, meshes: &GameMeshes, materials: &GameMaterials) {
    let armies = [(Vec2::new(-4.5, -3.0), materials.red), (Vec2::new(4.5, 3.0), materials.blue)];
    for (army, &(center, team)) in armies.iter().enumerate() {
        let facing = (-center).to_angle();
        for u in 0..50 {
            let at = rng.in_disc(center, 6.5);
            let g = ground(at);
            let yaw = -facing + FRAC_PI_2 + rng.range(-0.4, 0.4);
            let name = |part: &str| format!("army {army} unit {u} {part}");
            match rng.below(3) {
                0 => {
                    let s = rng.range(0.8, 1.2);
                    b.object(
                        name("hull"),
                        meshes.unit_box,
                        team,
                        trs(Vec3::new(1.1, 0.5, 1.7) * s, yaw, g + Vec3::Y * (0.25 * s)),
                    );
                    b.object(
                        name("turret"),
                        meshes.unit_cylinder,
                        materials.metal,
                        trs(Vec3::new(0.8, 0.35, 0.8) * s, yaw, g + Vec3::Y * (0.675 * s)),
                    );
                }
                1 => {
                    let d = rng.range(0.6, 1.0);
                    b.object(name("orb"), meshes.unit_sphere, team, trs(Vec3::splat(d), yaw, g + Vec3::Y * (d * 0.5)));
                }
                _ => {
                    let h = rng.range(0.9, 1.4);
                    b.object(
                        name("body"),
                        meshes.unit_cylinder,
                        team,
                        trs(Vec3::new(0.55, h, 0.55), yaw, g + Vec3::Y * (h * 0.5)),
                    );
                    b.object(
                        name("head"),
                        meshes.unit_sphere,
                        materials.metal,
                        trs(Vec3::splat(0.5), yaw, g + Vec3::Y * (h + 0.2)),
                    );
                }
            }
        }
    }
}

/// Four fields of 12 crystals; returns their centres.
fn add_game_crystal_fields(
    b: &mut Builder,
    rng: &mut Rng,
    meshes: &GameMeshes,
    materials: &GameMaterials,
) -> [Vec2; 4] {
    let fields = [Vec2::new(-6.0, 20.0), Vec2::new(14.0, -14.0), Vec2::new(-31.0, 2.0), Vec2::new(33.0, -2.0)];
    for (f, &center) in fields.iter().enumerate() {
        for c in 0..12 {
            let at = rng.in_disc(center, 3.5);
            let size = rng.range(0.8, 2.6);
            let tilt = Quat::from_rotation_x(rng.range(-0.35, 0.35)) * Quat::from_rotation_z(rng.range(-0.35, 0.35));
            let rot = Quat::from_rotation_y(rng.range(0.0, TAU)) * tilt;
            let t = Mat4::from_scale_rotation_translation(Vec3::splat(size), rot, ground(at) + Vec3::Y * (size * 0.4));
            b.object(format!("crystal field {f} crystal {c}"), meshes.crystal, materials.crystal, t);
        }
    }

    fields
}

/// Rocks and trees scattered on gentle ground away from the battle.
fn add_game_rocks_and_trees(b: &mut Builder, rng: &mut Rng, meshes: &GameMeshes, materials: &GameMaterials) {
    let scatter = |rng: &mut Rng, keep_out: f32| loop {
        let at = Vec2::new(rng.range(-38.0, 38.0), rng.range(-38.0, 38.0));
        if at.length() > keep_out && slope(at.x, at.y) < 0.35 {
            break at;
        }
    };
    for r in 0..40 {
        let at = scatter(rng, 12.0);
        let size = rng.range(0.5, 2.2);
        let rot = Quat::from_rotation_y(rng.range(0.0, TAU)) * Quat::from_rotation_x(rng.range(-0.3, 0.3));
        let (mesh, y) = if r % 3 == 0 { (meshes.unit_sphere, 0.3) } else { (meshes.rock, 0.25) };
        let t = Mat4::from_scale_rotation_translation(Vec3::splat(size), rot, ground(at) + Vec3::Y * (y * size));
        b.object(format!("rock {r}"), mesh, materials.stone, t);
    }
    for t in 0..30 {
        let at = scatter(rng, 14.0);
        let g = ground(at);
        let h = rng.range(0.8, 1.4);
        let crown = rng.range(1.4, 2.4);
        b.object(
            format!("tree {t} trunk"),
            meshes.unit_cylinder,
            materials.wood,
            trs(Vec3::new(0.3, h, 0.3), 0.0, g + Vec3::Y * (h * 0.5)),
        );
        b.object(
            format!("tree {t} crown"),
            meshes.cone,
            materials.foliage,
            trs(Vec3::splat(crown), rng.range(0.0, TAU), g + Vec3::Y * (h + crown * 0.45)),
        );
    }
}

/// 120 point lights: a dense cluster over the battle (overlap well above 8), two per
/// building, a few per crystal field, the rest next to random props; and a searchlight
/// from each team base onto the battle.
fn add_game_lights(
    b: &mut Builder,
    rng: &mut Rng,
    buildings: &[(Vec2, usize)],
    fields: &[Vec2],
    materials: &GameMaterials,
) {
    let light_height = |rng: &mut Rng, at: Vec2| ground(at) + Vec3::Y * rng.range(0.8, 2.5);
    for i in 0..30 {
        let at = rng.in_disc(Vec2::ZERO, 7.0);
        let p = light_height(rng, at);
        let color = hue(rng.unit(), 0.8);
        let (cd, range) = (rng.range(2.0, 10.0), rng.range(3.5, 6.5));
        b.point(format!("battle light {i}"), p, color, cd, range);
    }
    for (i, &(at, team)) in buildings.iter().enumerate() {
        let tint = match team {
            t if t == materials.red => Vec3::new(1.0, 0.35, 0.2),
            t if t == materials.blue => Vec3::new(0.3, 0.5, 1.0),
            _ => Vec3::new(1.0, 0.8, 0.55),
        };
        for k in 0..2 {
            let around = at + Vec2::from_angle(rng.range(0.0, TAU)) * rng.range(2.0, 3.0);
            let p = ground(around) + Vec3::Y * rng.range(1.5, 3.0);
            let (cd, range) = (rng.range(4.0, 10.0), rng.range(5.0, 8.0));
            b.point(format!("building {i} light {k}"), p, tint, cd, range);
        }
    }
    for (f, &center) in fields.iter().enumerate() {
        for k in 0..5 {
            let at = rng.in_disc(center, 3.0);
            let p = light_height(rng, at);
            let color = hue(rng.range(0.5, 0.8), 0.7);
            let (cd, range) = (rng.range(2.0, 6.0), rng.range(4.0, 6.0));
            b.point(format!("crystal field {f} light {k}"), p, color, cd, range);
        }
    }
    let props = b.scene.objects.len();
    let mut k = 0;
    while b.scene.lights.len() < 120 {
        let object = &b.scene.objects[1 + rng.below(props - 1)];
        let at = object.world_from_object.w_axis.truncate();
        let at = Vec2::new(at.x, at.z) + Vec2::from_angle(rng.range(0.0, TAU)) * rng.range(0.5, 2.0);
        if at.abs().max_element() > MAP_SIZE * 0.5 - 1.0 {
            continue;
        }
        let p = light_height(rng, at);
        let color = hue(rng.unit(), 0.6);
        let (cd, range) = (rng.range(2.0, 8.0), rng.range(3.0, 6.0));
        b.point(format!("prop light {k}"), p, color, cd, range);
        k += 1;
    }
    // A searchlight from each team base onto the battle.
    for (i, (&(cx, cz, _, _), color)) in
        PLATEAUS[..2].iter().zip([Vec3::new(1.0, 0.6, 0.5), Vec3::new(0.6, 0.75, 1.0)]).enumerate()
    {
        let base = Vec2::new(cx, cz) * 0.72;
        let p = ground(base) + Vec3::Y * 7.0;
        let target = ground(Vec2::new(cx, cz) * 0.2);
        b.spot(format!("searchlight {i}"), p, target, color, 40.0, 25.0, 0.2, 0.35);
    }
}

/// A game-mode scene sized to match another engine's benchmark (`--props N --lights N`):
/// a 100 m ground, `props` props (boxes, spheres, cylinders) on a jittered grid, `lights`
/// small point lights (range 4 m, 1 m above the ground) on their own jittered grid, a
/// shadowed sun, and an overhead camera 35 m up, pitched 55 degrees down. Deterministic.
pub fn game_arena(props: usize, lights: usize) -> Scene {
    let mut rng = Rng::new(0xA2E7A);
    let mut b = Builder::new(&format!("game ({props} props, {lights} lights)"));
    let ground = b.mesh("ground", shapes::plane(100.0, 100.0, 1));
    let shapes = [
        b.mesh("box", shapes::cuboid(Vec3::ONE)),
        b.mesh("sphere", shapes::uv_sphere(0.5, 24, 12)),
        b.mesh("cylinder", shapes::cylinder(0.5, 1.0, 20)),
    ];
    let m_ground = b.material(material("ground", [0.30, 0.29, 0.22], 0.03, 0.15));
    let palette = [
        b.material(material("stone", [0.42, 0.40, 0.37], 0.04, 0.25)),
        b.material(material("team red", [0.65, 0.07, 0.05], 0.08, 0.55)),
        b.material(material("team blue", [0.05, 0.14, 0.65], 0.08, 0.55)),
        b.material(Material { specular_color: [0.62, 0.62, 0.65], ..material("metal", [0.12, 0.12, 0.13], 0.0, 0.75) }),
    ];
    b.object("ground", ground, m_ground, Mat4::IDENTITY);
    // A jittered grid over the middle 90 m: one cell per item, placed at random in its cell.
    let jittered = |rng: &mut Rng, i: usize, n: usize| -> Vec2 {
        let side = (n as f32).sqrt().ceil().max(1.0) as usize;
        let cell = 90.0 / side as f32;
        let (cx, cz) = ((i % side) as f32, (i / side) as f32);
        Vec2::new(-45.0 + (cx + rng.range(0.15, 0.85)) * cell, -45.0 + (cz + rng.range(0.15, 0.85)) * cell)
    };
    for i in 0..props {
        let at = jittered(&mut rng, i, props);
        let kind = rng.below(3);
        let size = rng.range(0.8, 2.0);
        let height = if kind == 1 { size } else { rng.range(0.8, 3.0) };
        let scale = Vec3::new(size, height, size);
        let transform = trs(scale, rng.range(0.0, TAU), Vec3::new(at.x, height * 0.5, at.y));
        b.object(format!("prop {i}"), shapes[kind], palette[rng.below(palette.len())], transform);
    }
    for i in 0..lights {
        let at = jittered(&mut rng, i, lights);
        b.point(format!("light {i}"), Vec3::new(at.x, 1.0, at.y), hue(rng.unit(), 0.7), rng.range(3.0, 8.0), 4.0);
    }
    b.scene.sun = Some(Sun {
        direction_to_sun: Vec3::new(0.4, 0.8, 0.3).normalize(),
        color: Vec3::new(1.0, 0.9, 0.76),
        illuminance_lux: 3.0,
    });
    let pitch = 55f32.to_radians();
    b.scene.camera = Some(Camera {
        eye: Vec3::new(0.0, 35.0, 35.0 / pitch.tan()),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_rad: 40f32.to_radians(),
        near_m: 0.5,
        far_m: 300.0,
    });
    b.scene
}

/// The talk's translucent shadows in game mode: tinted glass canopies over three spots of the
/// battlefield and a particle cloud (smoke/fire) drifting above the middle, all shadow-casting
/// transparencies that colour the sun's light on the ground.
fn add_game_transparencies(b: &mut Builder, rng: &mut Rng, unit_box: usize, unit_sphere: usize) {
    let glass = [
        ("cyan glass", [0.2, 0.85, 0.95], Vec2::new(-6.0, 4.0)),
        ("amber glass", [1.0, 0.65, 0.15], Vec2::new(5.0, -3.0)),
        ("violet glass", [0.7, 0.3, 1.0], Vec2::new(9.0, 7.0)),
    ];
    for (name, rgb, at) in glass {
        let m = b.material(Material {
            alpha_mode: AlphaMode::Blend,
            base_color: [rgb[0], rgb[1], rgb[2], 0.55],
            double_sided: true,
            ..material(name, rgb, 0.3, 0.9)
        });
        let base = ground(at);
        // A force-field canopy, 3.2 m square, hovering at 2.6 m.
        b.object(
            format!("{name} canopy"),
            unit_box,
            m,
            box_between(base + Vec3::new(-1.6, 2.55, -1.6), base + Vec3::new(1.6, 2.6, 1.6)),
        );
    }
    let smoke = b.material(Material {
        alpha_mode: AlphaMode::Blend,
        base_color: [1.0, 0.45, 0.12, 0.3],
        emissive: [0.35, 0.12, 0.02],
        double_sided: true,
        ..material("fire smoke", [1.0, 0.45, 0.12], 0.0, 0.0)
    });
    let centre = ground(Vec2::new(0.5, 1.0));
    for k in 0..48 {
        let offset = Vec3::new(rng.range(-2.2, 2.2), rng.range(1.5, 5.5), rng.range(-2.2, 2.2));
        let size = rng.range(0.35, 0.9);
        b.object(
            format!("particle {k}"),
            unit_sphere,
            smoke,
            Mat4::from_scale_rotation_translation(Vec3::splat(size), Quat::IDENTITY, centre + offset),
        );
    }
}
