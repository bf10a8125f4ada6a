//! The Bevy side of the Bevy comparison: the game arena of `lookdev bench --props N --lights N`
//! (renderer/src/scene/builtin.rs `game_arena`) rebuilt in Bevy 0.19, placed by the same
//! generator with the same seed, so both engines draw the same props and lights:
//! a 100 m ground, N boxes, spheres and cylinders on a jittered grid, N point lights of range
//! 4 m at 1 m height on their own jittered grid, a shadowed sun, an overhead camera 35 m up
//! pitched 55 degrees down (40° vertical field of view), HDR, SSAO and Gaussian depth of
//! field focused at lookdev's default 36 m.
//!
//! Timing: after `--warmup-s` seconds (Bevy compiles its pipelines in the background and
//! draws without them until they are ready), the wall-clock time between consecutive frames
//! over `--frames` frames; the median is printed, as one JSON line with `--json`. With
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
use std::f32::consts::TAU;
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
    ssao: ScreenSpaceAmbientOcclusionQualityLevel,
    ssao_name: String,
    cascades: usize,
    screenshot: Option<String>,
    json: bool,
}

fn usage() -> ! {
    eprintln!(
        "usage: lookdev-bevy-compare [--props N] [--lights N] [--size WxH] [--frames N] [--warmup-s S]\n\
         \x20                           [--ssao low|medium|high|ultra] [--cascades N] [--screenshot PATH.png] [--json]"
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
        ssao: ScreenSpaceAmbientOcclusionQualityLevel::High,
        ssao_name: "high".into(),
        cascades: 1,
        screenshot: None,
        json: false,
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
                let v = value();
                o.ssao = match v.as_str() {
                    "low" => ScreenSpaceAmbientOcclusionQualityLevel::Low,
                    "medium" => ScreenSpaceAmbientOcclusionQualityLevel::Medium,
                    "high" => ScreenSpaceAmbientOcclusionQualityLevel::High,
                    "ultra" => ScreenSpaceAmbientOcclusionQualityLevel::Ultra,
                    _ => usage(),
                };
                o.ssao_name = v;
            }
            "--screenshot" => o.screenshot = Some(value()),
            "--json" => o.json = true,
            _ => usage(),
        }
    }
    o
}

/// splitmix64, as lookdev's builtin.rs `Rng`: the same seed gives the same placements.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() >> 32) as usize * n) >> 32
    }
}

/// A point in cell `i` of a jittered grid of `n` cells over the middle 90 m.
fn jittered(rng: &mut Rng, i: usize, n: usize) -> Vec2 {
    let side = (n as f32).sqrt().ceil().max(1.0) as usize;
    let cell = 90.0 / side as f32;
    let (cx, cz) = ((i % side) as f32, (i / side) as f32);
    Vec2::new(-45.0 + (cx + rng.range(0.15, 0.85)) * cell, -45.0 + (cz + rng.range(0.15, 0.85)) * cell)
}

/// HSV colour of hue `h` with value 1, as lookdev's `hue`.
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

fn material(albedo: [f32; 3], roughness: f32) -> StandardMaterial {
    StandardMaterial {
        base_color: Color::linear_rgb(albedo[0], albedo[1], albedo[2]),
        perceptual_roughness: roughness,
        ..default()
    }
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    options: Res<Options>,
) {
    let mut rng = Rng(0xA2E7A);
    let ground = meshes.add(Plane3d::default().mesh().size(100.0, 100.0));
    // lookdev's unit box, its 24 x 12 UV sphere of radius 0.5 and its 20-sided cylinder.
    let shapes = [
        meshes.add(Cuboid::new(1.0, 1.0, 1.0)),
        meshes.add(Sphere::new(0.5).mesh().uv(24, 12)),
        meshes.add(Cylinder::new(0.5, 1.0).mesh().resolution(20)),
    ];
    let palette = [
        materials.add(material([0.42, 0.40, 0.37], 0.75)),
        materials.add(material([0.65, 0.07, 0.05], 0.45)),
        materials.add(material([0.05, 0.14, 0.65], 0.45)),
        materials.add(StandardMaterial { metallic: 0.8, ..material([0.12, 0.12, 0.13], 0.25) }),
    ];
    commands.spawn((Mesh3d(ground), MeshMaterial3d(materials.add(material([0.30, 0.29, 0.22], 0.85)))));
    for i in 0..options.props {
        let at = jittered(&mut rng, i, options.props);
        let kind = rng.below(3);
        let size = rng.range(0.8, 2.0);
        let height = if kind == 1 { size } else { rng.range(0.8, 3.0) };
        let yaw = rng.range(0.0, TAU);
        let m = palette[rng.below(palette.len())].clone();
        commands.spawn((
            Mesh3d(shapes[kind].clone()),
            MeshMaterial3d(m),
            Transform {
                translation: Vec3::new(at.x, height * 0.5, at.y),
                rotation: Quat::from_rotation_y(yaw),
                scale: Vec3::new(size, height, size),
            },
        ));
    }
    for i in 0..options.lights {
        let at = jittered(&mut rng, i, options.lights);
        let color = hue(rng.unit(), 0.7);
        let candela = rng.range(3.0, 8.0);
        commands.spawn((
            PointLight {
                color: Color::linear_rgb(color.x, color.y, color.z),
                // lookdev's candela times 4 pi lumens per candela, scaled with the sun below.
                intensity: candela * 4.0 * std::f32::consts::PI * 2000.0,
                range: 4.0,
                shadow_maps_enabled: false,
                ..default()
            },
            Transform::from_xyz(at.x, 1.0, at.y),
        ));
    }
    // The sun from (0.4, 0.8, 0.3), one 2048-texel shadow map over the view (lookdev's
    // `shadow_map_size` default) unless --cascades asks for Bevy's cascades.
    let to_sun = Vec3::new(0.4, 0.8, 0.3).normalize();
    commands.spawn((
        DirectionalLight {
            color: Color::linear_rgb(1.0, 0.9, 0.76),
            illuminance: 3.0 * 2000.0,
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
    let pitch = 55f32.to_radians();
    commands.spawn((
        Camera3d::default(),
        Hdr,
        Msaa::Off,
        Projection::Perspective(PerspectiveProjection { fov: 40f32.to_radians(), near: 0.5, far: 300.0, ..default() }),
        Exposure { ev100: 11.0 },
        Transform::from_xyz(0.0, 35.0, 35.0 / pitch.tan()).looking_at(Vec3::ZERO, Vec3::Y),
        ScreenSpaceAmbientOcclusion { quality_level: options.ssao, ..default() },
        // Focused at lookdev's default 36 m. Bevy's circle of confusion is physical (from the
        // lens); at a real f-number it would be under a pixel here and its blur nearly free,
        // so the aperture is opened until the far edge of the view (about 60 m) blurs over
        // about 18 px, as lookdev's default look blurs it.
        DepthOfField {
            mode: DepthOfFieldMode::Gaussian,
            focal_distance: 36.0,
            aperture_f_stops: 1.0 / 64.0,
            ..default()
        },
    ));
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
        if options.json {
            println!(
                "{{\"engine\":\"bevy 0.19.1\",\"props\":{},\"lights\":{},\"width\":{},\"height\":{},\"ssao\":\"{}\",\"cascades\":{},\"warmup_frames\":{},\"frames\":{},\"median_ms\":{median:.3},\"min_ms\":{min:.3},\"max_ms\":{max:.3}}}",
                options.props,
                options.lights,
                options.width,
                options.height,
                options.ssao_name,
                options.cascades,
                timing.warm_frames,
                sorted.len()
            );
        } else {
            println!(
                "bevy 0.19.1: {} props, {} lights, {}x{}, SSAO {}, {} cascade(s): median frame {median:.1} ms (min {min:.1}, max {max:.1}) over {} frames after {} warm-up frames",
                options.props,
                options.lights,
                options.width,
                options.height,
                options.ssao_name,
                options.cascades,
                sorted.len(),
                timing.warm_frames
            );
        }
        exit.write(AppExit::Success);
    }
}

fn main() {
    let options = parse_options();
    App::new()
        .insert_resource(options.clone())
        .insert_resource(DirectionalLightShadowMap { size: 2048 })
        .insert_resource(GlobalAmbientLight {
            color: Color::linear_rgb(0.55, 0.62, 0.75),
            brightness: 400.0,
            ..default()
        })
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
