//! The story mode's room corner: the walls with a window, a staircase, a pedestal with a
//! ball, a stack of boxes and things resting on the floor, four point lights, a ceiling
//! spot, the hologram projector and a dim sun through the window.

use glam::{Mat4, Quat, Vec3};

use super::{Builder, box_between, material, trs};
use crate::scene::{AlphaMode, Camera, Material, Scene, Sun, Texture, TextureSlot, shapes};

/// The talk's story mode: a close-up of a few models with creases and contact points.
pub fn story() -> Scene {
    let mut b = Builder::new("story");
    // Meshes and materials are added in this order, so their indices stay the same.
    let meshes = StoryMeshes::new(&mut b);
    let materials = StoryMaterials::new(&mut b);
    let pedestal = Vec3::new(-0.6, 0.0, -1.6);

    add_story_room(&mut b, &meshes, &materials);
    add_story_props(&mut b, &meshes, &materials, pedestal);
    add_story_lights(&mut b, pedestal);
    add_hologram_projector(&mut b, meshes.unit_box);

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

/// The story scene's meshes.
#[derive(Clone, Copy)]
struct StoryMeshes {
    floor: usize,
    unit_box: usize,
    column: usize,
    sphere: usize,
    torus: usize,
    rounded: usize,
}

impl StoryMeshes {
    fn new(b: &mut Builder) -> StoryMeshes {
        StoryMeshes {
            floor: b.mesh("floor", shapes::plane(6.0, 6.0, 12)),
            unit_box: b.mesh("box", shapes::cuboid(Vec3::ONE)),
            column: b.mesh("column", shapes::cylinder(0.25, 0.9, 48)),
            sphere: b.mesh("sphere", shapes::uv_sphere(1.0, 64, 32)),
            torus: b.mesh("torus", shapes::torus(0.45, 0.15, 96, 32)),
            rounded: b.mesh("rounded box", shapes::rounded_box(Vec3::ONE, 0.08, 4)),
        }
    }
}

/// The story scene's materials.
#[derive(Clone, Copy)]
struct StoryMaterials {
    floor: usize,
    wall: usize,
    marble: usize,
    gold: usize,
    cardboard: usize,
    plastic: usize,
    concrete: usize,
    ceramic: usize,
}

impl StoryMaterials {
    fn new(b: &mut Builder) -> StoryMaterials {
        StoryMaterials {
            floor: b.material(material("wood floor", [0.42, 0.30, 0.19], 0.04, 0.45)),
            wall: b.material(material("plaster", [0.72, 0.70, 0.65], 0.03, 0.12)),
            marble: b.material(material("marble", [0.82, 0.81, 0.78], 0.05, 0.7)),
            gold: b.material(Material {
                specular_color: [0.9, 0.7, 0.35],
                ..material("gold", [0.08, 0.06, 0.03], 0.0, 0.8)
            }),
            cardboard: b.material(material("cardboard", [0.55, 0.40, 0.25], 0.03, 0.1)),
            plastic: b.material(material("red plastic", [0.70, 0.09, 0.07], 0.05, 0.85)),
            concrete: b.material(material("concrete", [0.48, 0.48, 0.47], 0.03, 0.2)),
            ceramic: b.material(material("blue ceramic", [0.10, 0.22, 0.55], 0.06, 0.9)),
        }
    }
}

/// The room corner's floor and walls, and the staircase in its back-left corner.
fn add_story_room(b: &mut Builder, meshes: &StoryMeshes, materials: &StoryMaterials) {
    let StoryMeshes { floor, unit_box, .. } = *meshes;
    let StoryMaterials { floor: m_floor, wall: m_wall, concrete: m_concrete, .. } = *materials;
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
}

/// The props: a pedestal with a ball on it at `pedestal`, a stack of boxes against the back
/// wall and things resting on the floor.
fn add_story_props(b: &mut Builder, meshes: &StoryMeshes, materials: &StoryMaterials, pedestal: Vec3) {
    let StoryMeshes { unit_box, column, sphere, torus, rounded, .. } = *meshes;
    let StoryMaterials {
        marble: m_marble,
        gold: m_gold,
        cardboard: m_cardboard,
        plastic: m_plastic,
        ceramic: m_ceramic,
        ..
    } = *materials;
    // A pedestal with a ball on it.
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
}

/// The story scene's local lights, the spot aimed at the ball on the `pedestal`.
fn add_story_lights(b: &mut Builder, pedestal: Vec3) {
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
