//! Helpers shared by the integration tests: the one place that acquires the GPU adapter
//! (a missing adapter fails the test and says what to install — never a skip), small test
//! scenes, fresh temporary folders, and golden-image comparison with `-actual` / `-diff` PNGs on failure.
//!
//! Re-bless golden images with `LOOKDEV_BLESS=1 cargo test -p lookdev-tests`; write only the
//! ones that do not exist yet (a new test's) with `LOOKDEV_BLESS_MISSING=1`.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};
use lookdev_renderer::scene::{Material, Mesh, Object, Vertex};
use lookdev_renderer::{Gpu, Renderer, Scene};

/// The GPU every test uses. Panics (fails the test) with install instructions when there is none.
pub fn gpu() -> Gpu {
    match Gpu::new_headless() {
        Ok(gpu) => gpu,
        Err(e) => panic!(
            "GPU tests need a graphics adapter and none was found ({e}). On a machine without a GPU install Mesa's software Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1"
        ),
    }
}

/// A renderer of `width` x `height` over `scene`.
pub fn renderer(gpu: &Gpu, scene: &Scene, width: u32, height: u32) -> Renderer {
    let mut r = Renderer::new(&gpu.device, &gpu.queue, width, height).expect("renderer pipelines compile");
    r.set_scene(scene);
    r
}

/// A fresh, empty folder for test `name` (`lookdev-NAME-PID` in the system's temporary
/// folder; whatever an earlier run left there is removed).
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lookdev-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// How many bytes differ between two images of the same size (0: the same pixels).
pub fn differing_bytes(a: &[u8], b: &[u8]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// A flat quad in the XZ plane (normal +Y), `size` metres on a side, centred at the origin.
pub fn quad_mesh(size: f32) -> Mesh {
    let h = size * 0.5;
    let v = |x: f32, z: f32, u: f32, w: f32| Vertex::new([x, 0.0, z], [0.0, 1.0, 0.0], [u, w]);
    Mesh {
        name: "quad".into(),
        vertices: vec![v(-h, -h, 0.0, 0.0), v(-h, h, 0.0, 1.0), v(h, h, 1.0, 1.0), v(h, -h, 1.0, 0.0)],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

/// A scene holding one white matte floor quad and nothing else (no sun, no lights).
pub fn floor_scene(size: f32) -> Scene {
    Scene {
        name: "floor".into(),
        meshes: vec![quad_mesh(size)],
        materials: vec![Material {
            name: "white".into(),
            base_color: [1.0, 1.0, 1.0, 1.0],
            specular_color: [0.0; 3],
            gloss: 0.0,
            ..Default::default()
        }],
        objects: vec![Object { name: "floor".into(), mesh: 0, material: 0, world_from_object: Mat4::IDENTITY }],
        ..Default::default()
    }
}

pub fn object_at(mesh: usize, material: usize, world_from_object: Mat4) -> Object {
    Object { name: String::new(), mesh, material, world_from_object }
}

pub fn vec3(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// Where golden images live.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

/// Result of comparing an image with its golden.
#[derive(Debug)]
pub struct ImageDiff {
    /// Largest per-channel difference, 0..255.
    pub max_channel_diff: u8,
    /// Fraction of pixels whose largest channel difference exceeds the per-pixel tolerance.
    pub fraction_over: f64,
    /// Mean absolute per-channel difference, 0..255.
    pub mean_abs_diff: f64,
}

/// Compare `rgba` (width x height, sRGB bytes) with golden `name`.png. Passes when at most
/// `max_fraction` of pixels differ by more than `pixel_tolerance` (0..255) in any channel.
/// With LOOKDEV_BLESS=1 (or no golden yet and LOOKDEV_BLESS_MISSING=1) the golden is written.
/// On failure `name-actual.png` and `name-diff.png` are written next to the golden.
pub fn check_golden(name: &str, width: u32, height: u32, rgba: &[u8], pixel_tolerance: u8, max_fraction: f64) {
    let dir = golden_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let golden_path = dir.join(format!("{name}.png"));
    let actual = image::RgbaImage::from_raw(width, height, rgba.to_vec()).expect("image size");
    let bless = std::env::var("LOOKDEV_BLESS").is_ok_and(|v| v == "1");
    if bless {
        actual.save(&golden_path).unwrap();
        return;
    }
    let golden = match image::open(&golden_path) {
        Ok(img) => img.to_rgba8(),
        Err(_) if !golden_path.exists() && std::env::var("LOOKDEV_BLESS_MISSING").is_ok_and(|v| v == "1") => {
            actual.save(&golden_path).unwrap();
            eprintln!("{name}: no golden yet; wrote {} (LOOKDEV_BLESS_MISSING=1)", golden_path.display());
            return;
        }
        Err(e) => {
            actual.save(dir.join(format!("{name}-actual.png"))).unwrap();
            panic!(
                "golden image {} cannot be read ({e}); bless it with LOOKDEV_BLESS=1 after checking {name}-actual.png",
                golden_path.display()
            );
        }
    };
    assert_eq!(golden.dimensions(), (width, height), "golden {} has a different size", golden_path.display());
    let diff = compare(&golden, &actual, pixel_tolerance);
    if diff.0.fraction_over > max_fraction {
        actual.save(dir.join(format!("{name}-actual.png"))).unwrap();
        diff.1.save(dir.join(format!("{name}-diff.png"))).unwrap();
        panic!(
            "{name}: {:.3}% of pixels differ by more than {pixel_tolerance}/255 (allowed {:.3}%), max diff {}, mean {:.3}; see {name}-actual.png and {name}-diff.png in {}",
            diff.0.fraction_over * 100.0,
            max_fraction * 100.0,
            diff.0.max_channel_diff,
            diff.0.mean_abs_diff,
            dir.display()
        );
    }
}

/// Per-pixel comparison; the diff image shows differing pixels in red over a dimmed golden.
pub fn compare(
    golden: &image::RgbaImage,
    actual: &image::RgbaImage,
    pixel_tolerance: u8,
) -> (ImageDiff, image::RgbaImage) {
    let mut diff_image = image::RgbaImage::new(golden.width(), golden.height());
    let (mut max, mut over, mut sum) = (0u8, 0usize, 0u64);
    for ((g, a), d) in golden.pixels().zip(actual.pixels()).zip(diff_image.pixels_mut()) {
        let m = (0..3).map(|c| g[c].abs_diff(a[c])).max().unwrap();
        sum += (0..3).map(|c| g[c].abs_diff(a[c]) as u64).sum::<u64>();
        max = max.max(m);
        if m > pixel_tolerance {
            over += 1;
            *d = image::Rgba([255, 0, 0, 255]);
        } else {
            *d = image::Rgba([g[0] / 3, g[1] / 3, g[2] / 3, 255]);
        }
    }
    let n = (golden.width() * golden.height()) as f64;
    (
        ImageDiff { max_channel_diff: max, fraction_over: over as f64 / n, mean_abs_diff: sum as f64 / (n * 3.0) },
        diff_image,
    )
}

pub mod editor;
pub mod gltf_quad;
