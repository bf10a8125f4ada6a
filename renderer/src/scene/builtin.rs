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

use std::f32::consts::{FRAC_PI_2, TAU};

use glam::{Mat4, Quat, Vec2, Vec3};

use super::{
    AlphaMode, Camera, LocalLight, LocalLightKind, Material, Mesh, Object, Scene, Sun, Texture, TextureSlot, shapes,
};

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

// ---------------------------------------------------------------------------------------
// Game mode
// ---------------------------------------------------------------------------------------

/// Side of the game map, metres.
const MAP_SIZE: f32 = 80.0;

/// Raised plateaus: centre x, centre z, radius, height above the lowland.
const PLATEAUS: [(f32, f32, f32, f32); 3] =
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

fn ground(p: Vec2) -> Vec3 {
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
    for (i, &(at, team)) in buildings.iter().enumerate() {
        let base = ground(at) - Vec3::Y * 0.1;
        let yaw = rng.range(0.0, TAU);
        let rot = Quat::from_rotation_y(yaw);
        let place = |offset: Vec3| base + rot * offset;
        let name = |part: &str| format!("building {i} {part}");
        if i % 2 == 0 {
            // Barracks: a block with a roof slab, a chimney and a banner.
            let (w, h, d) = (rng.range(2.6, 3.2), rng.range(1.4, 1.9), rng.range(2.2, 2.8));
            b.object(
                name("block"),
                meshes.unit_box,
                materials.stone,
                trs(Vec3::new(w, h, d), yaw, place(Vec3::Y * (h * 0.5))),
            );
            b.object(
                name("roof"),
                meshes.unit_box,
                materials.metal,
                trs(Vec3::new(w + 0.3, 0.25, d + 0.3), yaw, place(Vec3::Y * (h + 0.125))),
            );
            b.object(
                name("chimney"),
                meshes.unit_cylinder,
                materials.metal,
                trs(Vec3::new(0.5, 1.1, 0.5), yaw, place(Vec3::new(w * 0.3, h + 0.8, -d * 0.25))),
            );
            b.object(
                name("banner"),
                meshes.unit_box,
                team,
                trs(Vec3::new(0.08, 1.0, 0.7), yaw, place(Vec3::new(w * 0.5 + 0.04, h * 0.55, 0.0))),
            );
            b.object(
                name("door"),
                meshes.unit_box,
                materials.wood,
                trs(Vec3::new(0.9, 1.1, 0.1), yaw, place(Vec3::new(0.0, 0.55, d * 0.5 + 0.05))),
            );
        } else {
            // Tower: a column with a coloured band, a ring and a conical roof.
            let h = rng.range(2.6, 3.4);
            b.object(
                name("column"),
                meshes.unit_cylinder,
                materials.stone,
                trs(Vec3::new(1.6, h, 1.6), yaw, place(Vec3::Y * (h * 0.5))),
            );
            b.object(
                name("band"),
                meshes.unit_cylinder,
                team,
                trs(Vec3::new(1.7, 0.35, 1.7), yaw, place(Vec3::Y * (h * 0.7))),
            );
            b.object(
                name("ring"),
                meshes.ring,
                materials.metal,
                trs(Vec3::splat(1.9), yaw, place(Vec3::Y * (h * 0.3))),
            );
            b.object(name("roof"), meshes.cone, team, trs(Vec3::splat(2.2), yaw, place(Vec3::Y * (h + 1.1))));
            b.object(
                name("plinth"),
                meshes.unit_box,
                materials.stone,
                trs(Vec3::new(2.4, 0.4, 2.4), yaw, place(Vec3::Y * 0.2)),
            );
        }
    }

    buildings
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

/// A 64 x 64 "video frame" for the hologram: a cyan bust-like silhouette with scan lines,
/// mostly opaque inside the figure and faint outside.
fn hologram_texture() -> Texture {
    let size = 64u32;
    let mut rgba8 = Vec::with_capacity((size * size * 4) as usize);
    for y in 0..size {
        for x in 0..size {
            let u = x as f32 / size as f32 * 2.0 - 1.0;
            let v = y as f32 / size as f32 * 2.0 - 1.0;
            let head = (u * u + (v + 0.35) * (v + 0.35)) < 0.12;
            let shoulders = v > 0.2 && (u * u) / 0.5 + (v - 0.9) * (v - 0.9) / 0.6 < 1.0;
            let scan = if y % 4 < 2 { 1.0 } else { 0.6 };
            let (rgb, alpha) = if head || shoulders { ([0.15, 0.95, 1.0], 0.85) } else { ([0.2, 0.5, 0.9], 0.25) };
            for c in rgb {
                rgba8.push((c * scan * 255.0) as u8);
            }
            rgba8.push((alpha * 255.0) as u8);
        }
    }
    Texture { name: "hologram frame".into(), width: size, height: size, rgba8, source: None }
}

/// The talk's holograph projector: a shadow-casting spot light shining through a blend mesh
/// with a video-like texture, throwing the coloured image onto the back wall.
fn add_hologram_projector(b: &mut Builder, unit_box: usize) {
    b.scene.textures.push(hologram_texture());
    let texture = b.scene.textures.len() - 1;
    let m_holo = b.material(Material {
        alpha_mode: AlphaMode::Blend,
        base_color: [1.0, 1.0, 1.0, 1.0],
        base_color_texture: Some(TextureSlot::new(texture)),
        // The projected image glows in its own colours.
        emissive: [0.21; 3],
        emissive_texture: Some(TextureSlot::new(texture)),
        double_sided: true,
        ..material("hologram", [1.0, 1.0, 1.0], 0.0, 0.0)
    });
    let m_device = b.material(material("projector", [0.08, 0.08, 0.09], 0.3, 0.6));
    let projector = Vec3::new(1.25, 0.55, -0.9);
    let wall_target = Vec3::new(0.45, 1.35, -3.0);
    b.object(
        "projector",
        unit_box,
        m_device,
        box_between(projector + Vec3::new(-0.12, -0.1, -0.05), projector + Vec3::new(0.12, 0.08, 0.25)),
    );
    b.object(
        "projector stand",
        unit_box,
        m_device,
        box_between(
            Vec3::new(projector.x - 0.03, 0.0, projector.z + 0.07),
            Vec3::new(projector.x + 0.03, projector.y - 0.1, projector.z + 0.13),
        ),
    );
    // The blend mesh: a 0.5 x 0.5 m screen a third of the way to the wall, facing the light.
    let quad = b.mesh("hologram screen", shapes::plane(0.5, 0.5, 1));
    let screen_at = projector.lerp(wall_target, 0.3);
    let facing = (projector - screen_at).normalize();
    let rotation = Quat::from_rotation_arc(Vec3::Y, facing);
    b.object("hologram screen", quad, m_holo, Mat4::from_rotation_translation(rotation, screen_at));
    b.spot("hologram projector", projector, wall_target, Vec3::new(0.8, 0.95, 1.0), 30.0, 8.0, 0.12, 0.2);
    if let Some(light) = b.scene.lights.last_mut() {
        light.casts_shadows = true;
    }
}

// ---------------------------------------------------------------------------------------
// Story mode
// ---------------------------------------------------------------------------------------

/// The talk's story mode: a close-up of a few models with creases and contact points.
pub fn story() -> Scene {
    let mut b = Builder::new("story");

    let floor = b.mesh("floor", shapes::plane(6.0, 6.0, 12));
    let unit_box = b.mesh("box", shapes::cuboid(Vec3::ONE));
    let column = b.mesh("column", shapes::cylinder(0.25, 0.9, 48));
    let sphere = b.mesh("sphere", shapes::uv_sphere(1.0, 64, 32));
    let torus = b.mesh("torus", shapes::torus(0.45, 0.15, 96, 32));
    let rounded = b.mesh("rounded box", shapes::rounded_box(Vec3::ONE, 0.08, 4));

    let m_floor = b.material(material("wood floor", [0.42, 0.30, 0.19], 0.04, 0.45));
    let m_wall = b.material(material("plaster", [0.72, 0.70, 0.65], 0.03, 0.12));
    let m_marble = b.material(material("marble", [0.82, 0.81, 0.78], 0.05, 0.7));
    let m_gold =
        b.material(Material { specular_color: [0.9, 0.7, 0.35], ..material("gold", [0.08, 0.06, 0.03], 0.0, 0.8) });
    let m_cardboard = b.material(material("cardboard", [0.55, 0.40, 0.25], 0.03, 0.1));
    let m_plastic = b.material(material("red plastic", [0.70, 0.09, 0.07], 0.05, 0.85));
    let m_concrete = b.material(material("concrete", [0.48, 0.48, 0.47], 0.03, 0.2));
    let m_ceramic = b.material(material("blue ceramic", [0.10, 0.22, 0.55], 0.06, 0.9));

    // The room corner: a floor 6 m square, a back wall at z = -3 and a left wall at
    // x = -3 with a window in it (z 0.2..1.6, y 1.0..2.2).
    b.object("floor", floor, m_floor, Mat4::IDENTITY);
    let t = 0.1;
    b.object("back wall", unit_box, m_wall, box_between(Vec3::new(-3.0 - t, 0.0, -3.0 - t), Vec3::new(3.0, 3.0, -3.0)));
    let left = |z0: f32, z1: f32, y0: f32, y1: f32| box_between(Vec3::new(-3.0 - t, y0, z0), Vec3::new(-3.0, y1, z1));
    b.object("left wall", unit_box, m_wall, left(-3.0, 0.2, 0.0, 3.0));
    b.object("left wall front", unit_box, m_wall, left(1.6, 3.0, 0.0, 3.0));
    b.object("window sill", unit_box, m_wall, left(0.2, 1.6, 0.0, 1.0));
    b.object("window lintel", unit_box, m_wall, left(0.2, 1.6, 2.2, 3.0));

    // A staircase in the back-left corner, each step a separate block touching the next.
    let steps = 5;
    for k in 0..steps {
        let depth = 0.3;
        let z0 = -3.0 + (steps - 1 - k) as f32 * depth;
        let h = (k + 1) as f32 * 0.18;
        b.object(
            format!("step {k}"),
            unit_box,
            m_concrete,
            box_between(Vec3::new(-3.0, 0.0, z0), Vec3::new(-1.8, h, z0 + depth)),
        );
    }

    // A pedestal with a ball on it.
    let pedestal = Vec3::new(-0.6, 0.0, -1.6);
    b.object(
        "pedestal base",
        unit_box,
        m_marble,
        box_between(pedestal + Vec3::new(-0.4, 0.0, -0.4), pedestal + Vec3::new(0.4, 0.15, 0.4)),
    );
    b.object("pedestal column", column, m_marble, Mat4::from_translation(pedestal + Vec3::Y * 0.6));
    b.object(
        "pedestal top",
        unit_box,
        m_marble,
        box_between(pedestal + Vec3::new(-0.3, 1.05, -0.3), pedestal + Vec3::new(0.3, 1.15, 0.3)),
    );
    b.object(
        "pedestal ball",
        sphere,
        m_ceramic,
        Mat4::from_scale_rotation_translation(Vec3::splat(0.22), Quat::IDENTITY, pedestal + Vec3::Y * 1.37),
    );

    // A stack of boxes against the back wall.
    b.object("box large", unit_box, m_cardboard, box_between(Vec3::new(0.7, 0.0, -3.0), Vec3::new(1.5, 0.8, -2.2)));
    b.object("box small", unit_box, m_cardboard, box_between(Vec3::new(1.5, 0.0, -3.0), Vec3::new(2.1, 0.6, -2.4)));
    b.object("box top", unit_box, m_cardboard, trs(Vec3::splat(0.5), 20f32.to_radians(), Vec3::new(1.1, 1.05, -2.6)));

    // Things resting on the floor.
    b.object("torus", torus, m_gold, Mat4::from_translation(Vec3::new(0.6, 0.15, 0.4)));
    b.object(
        "ball in torus",
        sphere,
        m_ceramic,
        Mat4::from_scale_rotation_translation(Vec3::splat(0.2), Quat::IDENTITY, Vec3::new(0.6, 0.2, 0.4)),
    );
    b.object(
        "red ball",
        sphere,
        m_plastic,
        Mat4::from_scale_rotation_translation(Vec3::splat(0.4), Quat::IDENTITY, Vec3::new(-1.3, 0.4, 0.5)),
    );
    b.object("rounded block", rounded, m_marble, trs(Vec3::splat(0.6), 30f32.to_radians(), Vec3::new(1.9, 0.3, 0.9)));

    // Lights: warm lamp, cool fill, key, a low accent and a ceiling spot on the pedestal.
    b.point("lamp", Vec3::new(-0.5, 2.3, -0.6), Vec3::new(1.0, 0.78, 0.55), 6.0, 8.0);
    b.point("fill", Vec3::new(2.3, 1.7, -1.0), Vec3::new(0.55, 0.7, 1.0), 3.5, 6.0);
    b.point("key", Vec3::new(1.6, 2.6, 1.8), Vec3::new(1.0, 0.95, 0.9), 5.0, 10.0);
    b.point("accent", Vec3::new(-0.2, 0.45, 1.3), Vec3::new(1.0, 0.5, 0.2), 1.2, 4.0);
    b.spot(
        "ceiling spot",
        Vec3::new(0.3, 2.95, -0.4),
        pedestal + Vec3::Y * 1.2,
        Vec3::new(1.0, 0.92, 0.8),
        18.0,
        12.0,
        0.3,
        0.5,
    );
    add_hologram_projector(&mut b, unit_box);

    // A dim sun coming in through the window in the left wall.
    b.scene.sun = Some(Sun {
        direction_to_sun: Vec3::new(-0.75, 0.45, 0.2).normalize(),
        color: Vec3::new(1.0, 0.93, 0.82),
        illuminance_lux: 0.5,
    });
    b.scene.camera = Some(Camera {
        eye: Vec3::new(2.8, 2.3, 2.8),
        target: Vec3::new(0.0, 0.45, -0.8),
        up: Vec3::Y,
        fov_y_rad: 35f32.to_radians(),
        near_m: 0.05,
        far_m: 60.0,
    });
    b.scene
}

#[cfg(test)]
mod tests {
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
}
