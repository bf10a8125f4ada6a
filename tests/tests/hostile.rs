//! Hostile input: every file in tests/fixtures/hostile/ (glTF files, looks, shots) once
//! crashed, hung or misled lookdev, or stands for a family that did (issue 12). Each must
//! now load, or fail with one sentence that starts with the file and says what is wrong,
//! never panic, and finish quickly without reading endless files (`/dev/zero` as a buffer
//! or image). The tables give each fixture's outcome: the words its refusal must contain,
//! or the warnings it must load with. Deeply nested files (issue 28: 100,000 brackets grew
//! past 8 GB) are made when the test runs, 100 KB each, and must be refused at the bracket
//! that passes 128 levels, in memory linear in their size. HDRIs (`hdri-*.hdr`) are read
//! as an environment is: their size from the header, checked before any pixel is decoded.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use lookdev::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::environment::{Panorama, hdri};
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
    // HDRIs (issue 31): sizes come from the header, checked before anything is decoded.
    ("hdri-truncated.hdr", "could not be decoded, truncated or corrupt"),
    ("hdri-wrong-header.hdr", "is not a Radiance HDR file"),
    ("hdri-zero-size.hdr", "is 0x0: an environment needs pixels"),
    ("hdri-100000x1.hdr", "is 100000x1; an equirectangular panorama is twice as wide as it is tall"),
    (
        "hdri-16k.hdr",
        "is 16384x8192, which would take 1536 MiB to decode, over the 512 MiB limit; scale it down to 8192x4096",
    ),
];

/// (file, warnings it must give) for the files that load.
const ACCEPTED: &[(&str, &[&str])] = &[
    ("byte-order-mark.gltf", &[]),
    ("look-byte-order-mark.look.ron", &[]),
    ("hdri-too-bright.hdr", &["32 texels were brighter than 65504, the most the environment's half floats hold"]),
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
    } else if name.ends_with(".hdr") || name.ends_with(".exr") {
        hdri::load(path).map(|l| l.warnings).map_err(|e| e.to_string())
    } else if name.ends_with(".game.ron") {
        let text = lookdev_renderer::settings::file::read_text_file(path).map_err(|e| e.to_string())?;
        lookdev::export::from_ron_str(&text, &name).map(|_| Vec::new()).map_err(|e| e.to_string())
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
        assert_refused(&fixture(file), expected);
    }
    for (file, warnings) in ACCEPTED {
        let given = read(&fixture(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        for expected in *warnings {
            assert!(given.iter().any(|w| w.contains(expected)), "{file}: warns \"{expected}\": {given:?}");
        }
        assert_eq!(given.len(), warnings.len(), "{file}: {given:?}");
    }
}

/// Reads `path`, which must be refused, quickly and without a panic, with one line that
/// starts with the file and says `expected`.
fn assert_refused(path: &std::path::Path, expected: &str) {
    let file = path.file_name().unwrap().to_string_lossy();
    let start = Instant::now();
    let result = std::panic::catch_unwind(|| read(path));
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

/// `n` opening brackets, `(`, `[` and `{` in turn.
fn mixed_brackets(n: usize) -> String {
    "([{".chars().cycle().take(n).collect()
}

/// `text` with `value` in place of the first `key: ...` value, and the line and column
/// (1-based) where `value` starts.
fn with_value(text: &str, key: &str, value: &str) -> (String, usize, usize) {
    let at = text.find(&format!("{key}: ")).unwrap_or_else(|| panic!("{key} is in the file")) + key.len() + 2;
    let end = at + text[at..].find([',', '\n']).unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
    (format!("{}{value}{}", &text[..at], &text[end..]), line, column)
}

/// How many brackets are open where the first `key: ...` value starts in `text`.
fn depth_at(text: &str, key: &str) -> usize {
    let before = &text[..text.find(&format!("{key}: ")).unwrap()];
    before.chars().filter(|c| "([{".contains(*c)).count() - before.chars().filter(|c| ")]}".contains(*c)).count()
}

/// Deep nesting (issue 28) for every RON family: (file, text, what the refusal says after
/// the file). 128 levels is the cap and the 129th bracket is the one named; a file at the
/// cap reaches its parser.
fn deep_refused() -> Vec<(String, String, String)> {
    let n = 100_000;
    let at_cap = format!("{}{}", "[".repeat(128), "]".repeat(128));
    let families = [
        ("look.ron", "presets/default.look.ron", "exposure_ev", "a look file needs at most 3", "LookSettings"),
        ("shot.ron", "presets/story-dolly-rack-focus.shot.ron", "fov_y_deg", "a shot file needs at most 7", "Shot"),
        (
            "game.ron",
            "presets/exports/story-dolly-rack-focus.game.ron",
            "sun_multiplier",
            "a game export needs at most 11",
            "",
        ),
    ];
    let mut cases = Vec::new();
    for (ext, valid, key, needs, type_name) in families {
        let refused = |line: usize, column: usize| format!(":{line}:{column}: nesting deeper than 128 levels; {needs}");
        for (name, text) in [
            ("square", "[".repeat(n)),
            ("round", "(".repeat(n)),
            ("mixed", mixed_brackets(n)),
            ("closed-at-129", format!("{}{}", "[".repeat(129), "]".repeat(129))),
        ] {
            cases.push((format!("deep-{name}.{ext}"), text, refused(1, 129)));
        }
        // Inside a field's value, past brackets in a comment, which do not count.
        let valid = std::fs::read_to_string(repo(valid)).unwrap();
        let value = format!("/* {} */ {}", "[".repeat(500), mixed_brackets(n));
        let (text, line, column) = with_value(&valid, key, &value);
        let column = column + value.find("*/").unwrap() + 3 + (128 - depth_at(&valid, key));
        cases.push((format!("deep-in-a-value.{ext}"), text, refused(line, column)));
        let parser_says = if type_name.is_empty() {
            " is not a game export: 1:1: Expected opening `(`".to_string()
        } else {
            format!(":1:1: expected opening `(` for struct `{type_name}`")
        };
        cases.push((format!("at-the-cap.{ext}"), at_cap.clone(), parser_says));
    }
    // JSON: a glTF file cut off deep inside.
    let gltf = |extras: &str| format!("{{\"asset\":{{\"version\":\"2.0\"}},\"extras\":{extras}");
    cases.push(("deep-unclosed.gltf".into(), gltf(&"[".repeat(n)), ": not a valid glTF file: EOF".into()));
    cases
}

/// Deep nesting that loads (with no warnings): brackets in RON comments and strings do not
/// count, and a glTF file's extras and unknown fields are skipped by its JSON parser in
/// linear memory (serde_json's own limit, 128 levels, guards what lookdev parses of them).
fn deep_accepted() -> Vec<(String, String)> {
    let n = 100_000;
    let look = std::fs::read_to_string(repo("presets/default.look.ron")).unwrap();
    let shot = std::fs::read_to_string(repo("presets/story-dolly-rack-focus.shot.ron")).unwrap();
    let closed = format!("{}{}", "[".repeat(n), "]".repeat(n));
    let gltf = |field: &str| format!("{{\"asset\":{{\"version\":\"2.0\"}},\"{field}\":{closed}}}");
    vec![
        ("deep-in-comments.look.ron".into(), format!("/* {} */\n{look}// {}\n", "[".repeat(n), "(".repeat(n))),
        ("deep-in-a-string.shot.ron".into(), with_value(&shot, "name", &format!("\"{}\"", "[".repeat(n))).0),
        ("deep-extras.gltf".into(), gltf("extras")),
        ("deep-unknown-field.gltf".into(), gltf("lookdev_unknown")),
    ]
}

#[test]
fn deep_nesting_is_refused_at_the_bracket_that_passes_128_levels() {
    let dir = std::env::temp_dir().join(format!("lookdev-hostile-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text, expected) in deep_refused() {
        let path = dir.join(&file);
        std::fs::write(&path, &text).unwrap();
        assert_refused(&path, &format!("{}{expected}", path.display()));
    }
    for (file, text) in deep_accepted() {
        let path = dir.join(&file);
        std::fs::write(&path, &text).unwrap();
        let start = Instant::now();
        assert_eq!(read(&path), Ok(Vec::new()), "{file}");
        assert!(start.elapsed() < Duration::from_secs(5), "{file}: took {:?}", start.elapsed());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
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

/// HDRIs made when the test runs (issue 31): an EXR with NaN and infinite texels loads with
/// them repaired to black, and a panorama wider than the environment keeps is scaled down,
/// each with one warning.
#[test]
fn hostile_hdris_made_here_are_repaired_with_a_warning() {
    let dir = lookdev_tests::temp_dir("hostile-hdri");
    let exr = dir.join("nan-inf.exr");
    let mut rgb = vec![0.5f32; 16 * 8 * 3];
    rgb[0] = f32::NAN;
    rgb[4] = f32::INFINITY;
    rgb[8] = -3.0;
    let image = image::Rgb32FImage::from_raw(16, 8, rgb).unwrap();
    image::DynamicImage::ImageRgb32F(image).save(&exr).unwrap();
    let loaded = hdri::load(&exr).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(loaded.warnings[0].contains("3 texels were NaN, infinite or negative"), "{:?}", loaded.warnings);
    assert!(loaded.panorama.rgb.iter().flatten().all(|c| c.is_finite() && *c >= 0.0));
    let wide = dir.join("wide.hdr");
    std::fs::write(&wide, hdri::encode_hdr(&Panorama::uniform(2560, 1280, [0.25; 3]))).unwrap();
    let start = Instant::now();
    let loaded = hdri::load(&wide).unwrap_or_else(|e| panic!("{e}"));
    assert!(start.elapsed() < Duration::from_secs(20), "{:?}", start.elapsed());
    assert_eq!((loaded.panorama.width, loaded.panorama.height), (1280, 640));
    assert!(loaded.warnings[0].contains("the 2560x1280 panorama is scaled down to 1280x640"), "{:?}", loaded.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}
