//! The Bevy side of the Bevy comparison: the game arena of `lookdev bench --props N --lights N`
//! drawn by Bevy 0.19. The scene is lookdev's own (`lookdev_renderer::scene::builtin::
//! game_arena`), so both engines draw the same triangles, transforms, lights and camera:
//! a 100 m ground, N boxes, spheres and cylinders on a jittered grid, N point lights of range
//! 4 m at 1 m height, a shadowed sun, an overhead camera 35 m up pitched 55 degrees down.
//! On top: HDR, SSAO, and Gaussian depth of field focused at the default look's focal depth.
//!
//! Timing: after `--warmup-s` seconds (Bevy compiles its pipelines in the background and
//! draws without them until they are ready), the wall-clock time between consecutive frames
//! over `--frames` frames; the median, minimum and maximum are printed as one JSON line. With
//! pipelined rendering a frame interval is the slower of the app and the render world's
//! frame, i.e. what a user waits per frame. Run it under a window system (Xvfb here):
//! `bash scripts/bevy-compare.sh` builds it and runs both engines back to back.

use bevy::{
    camera::{Exposure, Hdr},
    light::{CascadeShadowConfigBuilder, DirectionalLightShadowMap},
    pbr::{ScreenSpaceAmbientOcclusion, ScreenSpaceAmbientOcclusionQualityLevel},
    post_process::dof::{DepthOfField, DepthOfFieldMode},
    prelude::*,
    render::view::screenshot::{Screenshot, save_to_disk},
    window::{PresentMode, WindowResolution},
};
use std::time::{Duration, Instant};

/// What the command line sets.
#[derive(Resource, Clone)]
struct Options {
    props: usize,
    lights: usize,
    width: u32,
    height: u32,
    frames: usize,
    warmup: Duration,
    /// Bevy's SSAO quality by name (low, medium, high, ultra).
    ssao: String,
    cascades: usize,
    screenshot: Option<String>,
}

fn usage() -> ! {
    eprintln!(
        "usage: lookdev-bevy-compare [--props N] [--lights N] [--size WxH] [--frames N] [--warmup-s S]\n\
         \x20                           [--ssao low|medium|high|ultra] [--cascades N] [--screenshot PATH.png]"
    );
    std::process::exit(2);
}

fn parse_options() -> Options {
    let mut o = Options {
        props: 300,
        lights: 128,
        width: 1280,
        height: 720,
        frames: 20,
        warmup: Duration::from_secs(30),
        ssao: "high".into(),
        cascades: 1,
        screenshot: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| usage());
        let number = |s: String| -> usize { s.parse().unwrap_or_else(|_| usage()) };
        match flag.as_str() {
            "--props" => o.props = number(value()),
            "--lights" => o.lights = number(value()),
            "--frames" => o.frames = number(value()).max(1),
            "--warmup-s" => o.warmup = Duration::from_secs_f64(value().parse().unwrap_or_else(|_| usage())),
            "--cascades" => o.cascades = number(value()).clamp(1, 4),
            "--size" => {
                let v = value();
                let (w, h) = v.split_once('x').unwrap_or_else(|| usage());
                o.width = w.parse().unwrap_or_else(|_| usage());
                o.height = h.parse().unwrap_or_else(|_| usage());
            }
            "--ssao" => {
                o.ssao = value();
                ssao_quality(&o.ssao); // an unknown name stops here with the usage
            }
            "--screenshot" => o.screenshot = Some(value()),
            _ => usage(),
        }
    }
    o
}

/// Bevy's SSAO quality called `name` (the usage for another name).
fn ssao_quality(name: &str) -> ScreenSpaceAmbientOcclusionQualityLevel {
    match name {
        "low" => ScreenSpaceAmbientOcclusionQualityLevel::Low,
        "medium" => ScreenSpaceAmbientOcclusionQualityLevel::Medium,
        "high" => ScreenSpaceAmbientOcclusionQualityLevel::High,
        "ultra" => ScreenSpaceAmbientOcclusionQualityLevel::Ultra,
        _ => usage(),
    }
}

/// Linear RGB from lookdev's colours.
fn linear(rgb: [f32; 3]) -> Color {
    Color::linear_rgb(rgb[0], rgb[1], rgb[2])
}

/// A Bevy mesh with lookdev's vertices and indices (positions, normals, UVs).
fn bevy_mesh(mesh: &lookdev_renderer::scene::Mesh) -> Mesh {
    use bevy::asset::RenderAssetUsages;
    use bevy::mesh::{Indices, PrimitiveTopology};
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::RENDER_WORLD)
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, mesh.vertices.iter().map(|v| v.position).collect::<Vec<_>>())
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, mesh.vertices.iter().map(|v| v.normal).collect::<Vec<_>>())
        .with_inserted_attribute(Mesh::ATTRIBUTE_UV_0, mesh.vertices.iter().map(|v| v.uv).collect::<Vec<_>>())
        .with_inserted_indices(Indices::U32(mesh.indices.clone()))
}

/// lookdev's specular-gloss material as Bevy's metallic-roughness one: the diffuse albedo
/// as the base colour, the specular colour's F0 as the reflectance (Bevy's 0.5 is F0 0.04)
/// and a roughness falling with the gloss.
fn bevy_material(m: &lookdev_renderer::scene::Material) -> StandardMaterial {
    let f0 = m.specular_color.iter().sum::<f32>() / 3.0;
    StandardMaterial {
        base_color: Color::linear_rgba(m.base_color[0], m.base_color[1], m.base_color[2], m.base_color[3]),
        perceptual_roughness: (1.0 - m.gloss).clamp(0.089, 1.0),
        reflectance: (f0 / 0.16).sqrt().clamp(0.0, 1.0),
        emissive: LinearRgba::rgb(m.emissive[0], m.emissive[1], m.emissive[2]),
        ..default()
    }
}

/// Bevy's lights are in lumens and lux against an EV100 exposure; lookdev's in candela and
/// lux against its own exposure. One common factor keeps the two images alike.
const LIGHT_SCALE: f32 = 2000.0;

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    options: Res<Options>,
) {
    let scene = lookdev_renderer::scene::builtin::game_arena(options.props, options.lights);
    let look = lookdev_renderer::LookSettings::default();
    let mesh_handles: Vec<_> = scene.meshes.iter().map(|m| meshes.add(bevy_mesh(m))).collect();
    let material_handles: Vec<_> = scene.materials.iter().map(|m| materials.add(bevy_material(m))).collect();
    for object in &scene.objects {
        commands.spawn((
            Mesh3d(mesh_handles[object.mesh].clone()),
            MeshMaterial3d(material_handles[object.material].clone()),
            Transform::from_matrix(Mat4::from_cols_array(&object.world_from_object.to_cols_array())),
        ));
    }
    for light in &scene.lights {
        commands.spawn((
            PointLight {
                color: linear(light.color.to_array()),
                // Candela times 4 pi lumens per candela.
                intensity: light.intensity_cd * 4.0 * std::f32::consts::PI * LIGHT_SCALE,
                range: light.range_m,
                shadow_maps_enabled: false,
                ..default()
            },
            Transform::from_translation(Vec3::from_array(light.position.to_array())),
        ));
    }
    // The sun with one shadow map of the look's size over the view (lookdev's one map)
    // unless --cascades asks for Bevy's cascades.
    if let Some(sun) = &scene.sun {
        let to_sun = Vec3::from_array(sun.direction_to_sun.to_array());
        commands.spawn((
            DirectionalLight {
                color: linear(sun.color.to_array()),
                illuminance: sun.illuminance_lux * LIGHT_SCALE,
                shadow_maps_enabled: true,
                ..default()
            },
            Transform::from_translation(to_sun).looking_at(Vec3::ZERO, Vec3::Y),
            CascadeShadowConfigBuilder {
                num_cascades: options.cascades,
                maximum_distance: 120.0,
                first_cascade_far_bound: if options.cascades == 1 { 120.0 } else { 30.0 },
                ..default()
            }
            .build(),
        ));
    }
    commands.insert_resource(DirectionalLightShadowMap { size: look.lighting.shadow_map_size as usize });
    let camera = scene.camera.expect("the game arena has a camera");
    let (eye, target, up) = (
        Vec3::from_array(camera.eye.to_array()),
        Vec3::from_array(camera.target.to_array()),
        Vec3::from_array(camera.up.to_array()),
    );
    commands.spawn((
        Camera3d::default(),
        Hdr,
        Msaa::Off,
        Projection::Perspective(PerspectiveProjection {
            fov: camera.fov_y_rad,
            near: camera.near_m,
            far: camera.far_m,
            ..default()
        }),
        Exposure { ev100: 11.0 },
        Transform::from_translation(eye).looking_at(target, up),
        ScreenSpaceAmbientOcclusion { quality_level: ssao_quality(&options.ssao), ..default() },
        // Focused at the default look's focal depth. Bevy's circle of confusion is physical
        // (from the lens); at a real f-number it would be under a pixel here and its blur
        // nearly free, so the aperture is opened until the far edge of the view (about 60 m)
        // blurs over about 18 px, as lookdev's default look blurs it.
        DepthOfField {
            mode: DepthOfFieldMode::Gaussian,
            focal_distance: look.dof.focal_depth_m,
            aperture_f_stops: 1.0 / 64.0,
            ..default()
        },
    ));
    let ambient = look.lighting.ambient_color;
    commands.insert_resource(GlobalAmbientLight { color: linear(ambient), brightness: 400.0, ..default() });
}

/// Frame intervals after the warm-up; exits with the median.
#[derive(Resource)]
struct Timing {
    start: Instant,
    last: Option<Instant>,
    intervals_ms: Vec<f64>,
    warm_frames: usize,
    screenshot_taken: bool,
}

fn time_frames(
    mut timing: ResMut<Timing>,
    options: Res<Options>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
) {
    let now = Instant::now();
    if now.duration_since(timing.start) < options.warmup {
        timing.warm_frames += 1;
        return;
    }
    if !timing.screenshot_taken {
        timing.screenshot_taken = true;
        if let Some(path) = &options.screenshot {
            commands.spawn(Screenshot::primary_window()).observe(save_to_disk(path.clone()));
        }
    }
    if let Some(last) = timing.last {
        timing.intervals_ms.push(now.duration_since(last).as_secs_f64() * 1000.0);
    }
    timing.last = Some(now);
    if timing.intervals_ms.len() >= options.frames {
        let mut sorted = timing.intervals_ms.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
        println!(
            "{{\"engine\":\"bevy 0.19.1\",\"props\":{},\"lights\":{},\"width\":{},\"height\":{},\"ssao\":\"{}\",\"cascades\":{},\"warmup_frames\":{},\"frames\":{},\"median_ms\":{median:.3},\"min_ms\":{min:.3},\"max_ms\":{max:.3}}}",
            options.props,
            options.lights,
            options.width,
            options.height,
            options.ssao,
            options.cascades,
            timing.warm_frames,
            sorted.len()
        );
        exit.write(AppExit::Success);
    }
}

fn main() {
    let options = parse_options();
    App::new()
        .insert_resource(options.clone())
        .insert_resource(Timing {
            start: Instant::now(),
            last: None,
            intervals_ms: Vec::new(),
            warm_frames: 0,
            screenshot_taken: false,
        })
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window {
                title: "lookdev: the Bevy comparison".into(),
                resolution: WindowResolution::from((options.width, options.height)),
                present_mode: PresentMode::AutoNoVsync,
                resizable: false,
                ..default()
            }),
            ..default()
        }))
        .add_systems(Startup, setup)
        .add_systems(Update, time_frames)
        .run();
}
