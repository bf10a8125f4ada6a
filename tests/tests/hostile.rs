//! Hostile input: every file in tests/fixtures/hostile/ (glTF files, looks, shots) once
//! crashed, hung or misled lookdev, or stands for a family that did (issue 12). Each must
//! now load, or fail with one sentence that starts with the file and says what is wrong,
//! never panic, and finish quickly without reading endless files (`/dev/zero` as a buffer
//! or image). The tables give each fixture's outcome: the words its refusal must contain,
//! or the warnings it must load with.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use lookdev::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::scene::gltf_import;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/hostile").join(name)
}

/// (file, what the error says) for the files that must be refused.
const REFUSED: &[(&str, &str)] = &[
    ("camera-orthographic-without-object.gltf", "camera 0 is orthographic but has no \"orthographic\" object"),
    ("image-without-source.gltf", "image 0 has neither a \"uri\" nor a \"bufferView\""),
    ("image-view-without-mime-type.gltf", "image 0 is in a buffer view but has no \"mimeType\""),
    ("array-root.gltf", "neither glTF JSON (an object, starting with `{`) nor a GLB file"),
    ("buffer-dev-zero.gltf", "it is not a regular file"),
    ("buffer-file-uri-dev-zero.gltf", "it is not a regular file"),
    ("buffer-relative-dev-zero.gltf", "it is not a regular file"),
    ("image-dev-zero.gltf", "it is not a regular file"),
    ("buffer-empty-uri.gltf", "buffer 0 has an empty \"uri\""),
    ("spot-without-cone.gltf", "lights[0].spot: Missing data"),
    ("sparse-accessor-too-many-elements.gltf", "too many elements (16777217)"),
    // Found by tests/fuzz.rs: gltf-json's own validation indexed out of bounds.
    ("position-accessor-out-of-range.gltf", "mesh 0 primitive 0 names accessor 0, but the file has 0 accessors"),
    (
        "accessor-count-beyond-its-view.gltf",
        "its 2000000000 elements need 24000000000 bytes and run past the end of its buffer view (12 bytes)",
    ),
    ("look-version-not-whole.look.ron", "version = 1.0 must be a whole number"),
    ("look-misspelt-enum.look.ron", "unknown value `AcesFited`"),
    ("look-newer-version.look.ron", "version = 99 is newer than this build of lookdev"),
    ("look-truncated.look.ron", "the file ends unexpectedly (is it truncated?)"),
    ("shot-truncated.shot.ron", "the file ends unexpectedly (is it truncated?)"),
    ("shot-misspelt-interpolation.shot.ron", "unknown value `Smoth`"),
    ("shot-negative-fov.shot.ron", "camera.keys[0].fov_y_deg = -10 is outside 1 to 170 degrees"),
];

/// (file, warnings it must give) for the files that load.
const ACCEPTED: &[(&str, &[&str])] = &[
    ("byte-order-mark.gltf", &[]),
    ("look-byte-order-mark.look.ron", &[]),
    (
        "accepted-with-warnings.gltf",
        &[
            "asset.version is \"3.0\"",
            "has no primitives",
            "camera yfov 0 on node 0 is outside (0, pi)",
            "camera znear -1 on node 0 must be positive",
        ],
    ),
];

/// Read `path` with the reader its kind goes to from the command line and the editor: the
/// warnings it loads with, or the error.
fn read(path: &std::path::Path) -> Result<Vec<String>, String> {
    let name = path.to_string_lossy();
    if name.ends_with(".look.ron") {
        LookSettings::read(path).map(|l| l.warnings).map_err(|e| e.to_string())
    } else if name.ends_with(".shot.ron") {
        Shot::read(path).map(|l| l.warnings).map_err(|e| e.to_string())
    } else {
        gltf_import::load(path).map(|s| s.warnings).map_err(|e| e.to_string())
    }
}

#[test]
fn every_hostile_fixture_gets_its_one_sentence() {
    let mut listed: Vec<&str> = REFUSED.iter().map(|(f, _)| *f).chain(ACCEPTED.iter().map(|(f, _)| *f)).collect();
    listed.sort();
    let mut present: Vec<String> = std::fs::read_dir(fixture(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    assert_eq!(listed, present, "every fixture has an expected outcome in this table");
    for (file, expected) in REFUSED {
        let path = fixture(file);
        let start = Instant::now();
        let result = std::panic::catch_unwind(|| read(&path));
        let elapsed = start.elapsed();
        let error = match result {
            Err(_) => panic!("{file}: the importer panicked"),
            Ok(Ok(_)) => panic!("{file}: loaded, but must be refused with \"{expected}\""),
            Ok(Err(e)) => e,
        };
        println!("{file}: {error}");
        assert!(error.starts_with(&path.display().to_string()), "{file}: names the file: {error}");
        assert!(error.contains(expected), "{file}: says \"{expected}\": {error}");
        assert!(!error.contains('\n'), "{file}: one line: {error}");
        assert!(elapsed < Duration::from_secs(5), "{file}: took {elapsed:?}");
    }
    for (file, warnings) in ACCEPTED {
        let given = read(&fixture(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        for expected in *warnings {
            assert!(given.iter().any(|w| w.contains(expected)), "{file}: warns \"{expected}\": {given:?}");
        }
        assert_eq!(given.len(), warnings.len(), "{file}: {given:?}");
    }
}

#[test]
fn an_uncaught_gpu_error_is_kept_as_one_sentence() {
    let gpu = lookdev_tests::gpu();
    lookdev_renderer::gpu::take_uncaptured_errors();
    // A buffer both mappable for reading and writing is invalid: outside any error scope.
    let _bad = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid on purpose"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: false,
    });
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let errors = lookdev_renderer::gpu::take_uncaptured_errors();
    println!("{errors:?}");
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(!errors[0].contains('\n') && !errors[0].is_empty() && errors[0] != "Caused by:", "{errors:?}");
    assert!(lookdev_renderer::gpu::take_uncaptured_errors().is_empty(), "taken once");
}

#[test]
fn a_scene_and_a_mesh_bigger_than_one_buffer_are_split_and_render_the_same() {
    use lookdev_renderer::scene::{Camera, Material, Mesh, Object, Scene, shapes};
    use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer};
    // The same machine's adapter, with a device that allows buffers of only 1 MiB.
    let gpu = lookdev_tests::gpu();
    let limits = wgpu::Limits {
        max_buffer_size: 1 << 20,
        ..lookdev_renderer::gpu::wanted_limits(&gpu.adapter, wgpu::Limits::default())
    };
    let (small_device, small_queue) = pollster::block_on(gpu.adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("small buffers"),
        required_features: lookdev_renderer::gpu::wanted_features(&gpu.adapter),
        required_limits: limits,
        ..Default::default()
    }))
    .unwrap();
    lookdev_renderer::gpu::install_error_handler(&small_device);
    // Three spheres of 9,801 vertices (627 KB each): two buffer pairs on the small device.
    let sphere = |x: f32| -> (Mesh, Object) {
        let mesh = shapes::uv_sphere(0.6, 98, 99);
        let object = lookdev_tests::object_at(0, 0, glam::Mat4::from_translation(glam::Vec3::new(x, 0.6, 0.0)));
        (mesh, object)
    };
    let mut scene = lookdev_tests::floor_scene(6.0);
    for (k, x) in [-1.5f32, 0.0, 1.5].into_iter().enumerate() {
        let (mesh, mut object) = sphere(x);
        scene.meshes.push(mesh);
        object.mesh = k + 1;
        scene.objects.push(object);
    }
    scene.materials.push(Material::default());
    let vertex_bytes = scene.meshes[1].vertices.len() * std::mem::size_of::<lookdev_renderer::scene::Vertex>();
    assert!(vertex_bytes * 2 > 1 << 20 && vertex_bytes < 1 << 20, "two spheres overflow one small buffer");
    let camera = Camera {
        eye: glam::Vec3::new(0.0, 2.5, 5.0),
        target: glam::Vec3::new(0.0, 0.5, 0.0),
        up: glam::Vec3::Y,
        fov_y_rad: 45f32.to_radians(),
        near_m: 0.1,
        far_m: 30.0,
    };
    let look = LookSettings::default();
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let mut small = Renderer::new(&small_device, &small_queue, 128, 128).unwrap();
    small.try_set_scene(&scene).unwrap_or_else(|e| panic!("{e}"));
    let split = small.render_rgba8(&input).unwrap();
    let mut normal = lookdev_tests::renderer(&gpu, &scene, 128, 128);
    let whole = normal.render_rgba8(&input).unwrap();
    assert_eq!(split, whole, "split over buffers, the picture is the same");
    // One mesh bigger than a buffer (40,401 vertices: 2.5 MiB) is split into parts.
    let mut huge: Scene = lookdev_tests::floor_scene(6.0);
    huge.meshes.push(shapes::uv_sphere(0.6, 200, 200));
    huge.objects.push(lookdev_tests::object_at(1, 0, glam::Mat4::from_translation(glam::Vec3::new(0.0, 0.6, 0.0))));
    let vertex_bytes = huge.meshes[1].vertices.len() * std::mem::size_of::<lookdev_renderer::scene::Vertex>();
    assert!(vertex_bytes > 2 << 20, "the mesh is bigger than two small buffers");
    small.try_set_scene(&huge).unwrap_or_else(|e| panic!("{e}"));
    let split = small.render_rgba8(&input).unwrap();
    normal.set_scene(&huge);
    let whole = normal.render_rgba8(&input).unwrap();
    assert_eq!(split, whole, "one mesh split over buffers, the picture is the same");
    assert!(lookdev_renderer::gpu::take_uncaptured_errors().is_empty());
    // What exceeds the GPU memory budget is refused with the sizes.
    let error = lookdev_renderer::gpu_scene::check_fits(&huge, 1).unwrap_err().to_string();
    println!("{error}");
    assert!(error.contains("the scene's geometry (") && error.contains("than the 1 MiB GPU memory budget"), "{error}");
}

#[test]
fn a_destroyed_device_is_reported_lost_and_nothing_panics() {
    use lookdev_renderer::{DebugView, FrameInput, Renderer};
    let gpu = lookdev_tests::gpu();
    // A device of the test's own, so destroying it touches nothing else.
    let (device, queue) = pollster::block_on(gpu.adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("destroyed on purpose"),
        required_features: lookdev_renderer::gpu::wanted_features(&gpu.adapter),
        required_limits: lookdev_renderer::gpu::wanted_limits(&gpu.adapter, wgpu::Limits::default()),
        ..Default::default()
    }))
    .unwrap();
    lookdev_renderer::gpu::install_error_handler(&device);
    let loss = lookdev_renderer::gpu::watch_device_loss(&device);
    let scene = lookdev_tests::floor_scene(4.0);
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    let mut renderer = Renderer::new(&device, &queue, 64, 64).unwrap();
    renderer.set_scene(&scene);
    renderer.render_rgba8(&input).unwrap();
    assert!(loss.lost().is_none());
    device.destroy();
    let _ = device.poll(wgpu::PollType::wait_indefinitely());
    assert_eq!(loss.lost().as_deref(), Some("the device was destroyed"));
    // Rendering on, or building a renderer on, the lost device fails without a panic.
    let frame = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| renderer.render_rgba8(&input)));
    println!(
        "a frame on the lost device: {:?}",
        frame.as_ref().map(|r| r.as_ref().map(|p| p.len()).map_err(|e| e.to_string()))
    );
    assert!(matches!(frame, Ok(Err(_))), "a frame on a lost device is an error");
    let rebuilt =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| Renderer::new(&device, &queue, 64, 64).map(|_| ())));
    println!("a renderer on the lost device: {:?}", rebuilt.as_ref().map(|r| r.as_ref().map_err(|e| e.to_string())));
    assert!(
        matches!(rebuilt, Ok(Err(lookdev_renderer::GpuError::Lost))),
        "building a renderer on a lost device is the lost-device error, not a panic"
    );
    let upload = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| renderer.try_set_scene(&scene)));
    assert!(matches!(upload, Ok(Err(lookdev_renderer::GpuError::Lost))), "so is uploading a scene");
    lookdev_renderer::gpu::take_uncaptured_errors();
}
