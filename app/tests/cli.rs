//! The command line end to end: the real `lookdev` binary renders PNG and EXR files, lists
//! views, and fails with one sentence on stderr for a missing file or a malformed glTF.

mod common;
use common::*;
use lookdev_renderer::passes::{
    deferred_sun::DeferredSunPass, dof::DofPass, gbuffer::GbufferPass, lights::LightsPass, shadow::ShadowPass,
};

#[test]
fn render_png_and_exr() {
    let dir = out_dir("render");
    let png = dir.join("story.png");
    run_ok(lookdev().args(["render", "--scene", "story", "--size", "128x96", "--view", "final", "--out"]).arg(&png));
    let img = image::open(&png).expect("a PNG was written").to_rgba8();
    assert_eq!(img.dimensions(), (128, 96));
    let mean: f64 = img.pixels().map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64).sum::<f64>() / (128.0 * 96.0 * 3.0);
    assert!(mean > 10.0 && mean < 245.0, "the picture should be neither black nor white (mean {mean})");

    let exr = dir.join("depth.exr");
    run_ok(
        lookdev()
            .args([
                "render", "--scene", "story", "--size", "128x96", "--view", "depth", "--eye", "0,2,5", "--target",
                "0,0,0", "--fov", "40", "--out",
            ])
            .arg(&exr),
    );
    let depth = image::open(&exr).expect("an EXR was written").to_rgba32f();
    assert_eq!(depth.dimensions(), (128, 96));
    // Raw metres: depth is the distance along the view axis to the world position that the
    // `position` view holds for the same pixel.
    let pos = dir.join("position.exr");
    run_ok(
        lookdev()
            .args([
                "render", "--scene", "story", "--size", "128x96", "--view", "position", "--eye", "0,2,5", "--target",
                "0,0,0", "--fov", "40", "--out",
            ])
            .arg(&pos),
    );
    let pos = image::open(&pos).unwrap().to_rgba32f();
    let eye = [0.0f32, 2.0, 5.0];
    let len = 29f32.sqrt();
    let forward = [0.0, -2.0 / len, -5.0 / len];
    let mut checked = 0;
    for (d, p) in depth.pixels().zip(pos.pixels()) {
        if p[3] == 0.0 {
            continue;
        }
        let along: f32 = (0..3).map(|i| (p[i] - eye[i]) * forward[i]).sum();
        assert!((d[0] - along).abs() < 1e-3 * along, "depth {} m, position gives {along} m", d[0]);
        checked += 1;
    }
    assert!(checked > 128 * 96 / 2, "only {checked} pixels have geometry");

    let heat = dir.join("heat.exr");
    run_ok(lookdev().args(["render", "--scene", "game", "--size", "128x64", "--view", "heatmap", "--out"]).arg(&heat));
    let heat = image::open(&heat).unwrap().to_rgba32f();
    let max = heat.pixels().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(max >= 2.0 && max.fract() == 0.0, "heatmap EXR holds whole counts (max {max})");
    // No partial files left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn views_lists_every_view() {
    let text = run_ok(lookdev().arg("views"));
    for name in [
        "final",
        "depth",
        "normals",
        "albedo",
        "specular",
        "lighting",
        "position-error",
        "heatmap",
        "shadow",
        "shadow-map",
    ] {
        assert!(text.lines().any(|l| l.starts_with(name)), "`lookdev views` is missing {name}");
    }
}

#[test]
fn a_missing_scene_file_is_one_sentence() {
    let dir = out_dir("missing");
    let line = run_err(lookdev().args(["render", "--scene", "no/such/file.gltf", "--out"]).arg(dir.join("x.png")));
    assert!(line.contains("no/such/file.gltf"), "{line}");
    assert!(!dir.join("x.png").exists());
}

#[test]
fn a_malformed_gltf_is_one_sentence() {
    let dir = out_dir("malformed");
    let bad = dir.join("broken.gltf");
    std::fs::write(&bad, "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ { \"primitives\": [ { \"attributes\": { \"POSITION\": 7 } } ] } ] ").unwrap();
    let line = run_err(lookdev().args(["render", "--scene"]).arg(&bad).arg("--out").arg(dir.join("x.png")));
    assert!(line.contains("broken.gltf"), "{line}");
}

#[test]
fn a_malformed_look_names_file_line_and_column() {
    let dir = out_dir("look");
    let look = dir.join("bad.look.ron");
    let mut text = lookdev_renderer::LookSettings::default().to_ron_string();
    text = text.replacen("exposure_ev: 0.0", "exposure_ev: 14.0", 1);
    assert!(text.contains("14.0"), "{text}");
    std::fs::write(&look, text).unwrap();
    let line = run_err(
        lookdev()
            .args(["render", "--scene", "story", "--size", "64x64", "--look"])
            .arg(&look)
            .arg("--out")
            .arg(dir.join("x.png")),
    );
    assert!(line.contains("bad.look.ron:") && line.contains("exposure_ev"), "{line}");
}

#[test]
fn bad_arguments_are_reported() {
    let dir = out_dir("args");
    let line =
        run_err(lookdev().args(["render", "--scene", "story", "--view", "nope", "--out"]).arg(dir.join("x.png")));
    assert!(line.contains("unknown view"), "{line}");
    let line = run_err(lookdev().args(["render", "--scene", "story", "--out"]).arg(dir.join("x.jpg")));
    assert!(line.contains(".png or .exr"), "{line}");
    // Frames the GPU or the memory budget cannot hold are refused before anything is
    // allocated, with the sizes.
    let start = std::time::Instant::now();
    let line = run_err(
        lookdev().args(["render", "--scene", "story", "--size", "16384x16384", "--out"]).arg(dir.join("big.exr")),
    );
    assert!(line.contains("a 16384x16384 frame needs about 32768 MiB of GPU memory"), "{line}");
    assert!(line.contains("LOOKDEV_GPU_BUDGET_MIB"), "{line}");
    // Past 16384 per side (every desktop GPU's limit or above it) the argument is refused.
    let line = run_err(
        lookdev().args(["render", "--scene", "story", "--size", "65536x64", "--out"]).arg(dir.join("wide.png")),
    );
    assert!(line.contains("from 1 to 16384"), "{line}");
    assert!(start.elapsed() < std::time::Duration::from_secs(20), "refused early: {:?}", start.elapsed());
    assert!(!dir.join("big.exr").exists() && !dir.join("wide.png").exists());
    // No display: one sentence saying what to do, not winit's source path.
    let line =
        run_err(lookdev().arg("story").env("DISPLAY", "").env("WAYLAND_DISPLAY", "").env_remove("WAYLAND_SOCKET"));
    assert!(line.contains("no display: set DISPLAY") && !line.contains(".rs:"), "{line}");
}

#[test]
fn bench_reports_every_pass() {
    let dir = out_dir("bench");
    let json = dir.join("bench.json");
    let table =
        run_ok(lookdev().args(["bench", "--scene", "story", "--size", "128x64", "--frames", "3", "--json"]).arg(&json));
    // The story look has depth of field on, so tone mapping is folded into its composite.
    for pass in
        [ShadowPass::SUN, GbufferPass::LABEL, DeferredSunPass::LABEL, LightsPass::LABEL, DofPass::COMPOSITE, "frame"]
    {
        assert!(table.contains(pass), "bench table lacks {pass}:\n{table}");
    }
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(text.contains("\"median_ms\"") && text.contains("\"p95_ms\""), "{text}");
    // The same whole frames drawn without timestamps (the figure the Bevy comparison uses):
    // in the table and in the JSON, with a real time.
    assert!(table.contains("frame (wall, no timestamps)"), "{table}");
    let untimed = text.lines().find(|l| l.contains("\"untimed_frame\"")).unwrap_or_else(|| panic!("{text}"));
    let median: f64 =
        untimed.split("\"median_ms\": ").nth(1).and_then(|r| r.split(',').next()).unwrap().parse().unwrap();
    assert!(median > 0.0, "{untimed}");
    // Load time and texture memory are reported (the story scene has one texture).
    assert!(table.contains("scene loaded in") && table.contains("1 textures"), "{table}");
    // With look volumes, the blend's CPU time a frame is reported too.
    let volumes = repo("presets/story.volumes.ron");
    let table = run_ok(
        lookdev().args(["bench", "--scene", "story", "--size", "64x64", "--frames", "2", "--volumes"]).arg(&volumes),
    );
    assert!(table.contains("volume blend (CPU, 2 volumes): median") && table.contains("of the GPU frame"), "{table}");
    // --lut-cost: frames with and without a creative LUT in turn, and their ratio.
    let table = run_ok(lookdev().args(["bench", "--scene", "story", "--size", "64x64", "--frames", "2", "--lut-cost"]));
    assert!(table.contains("a 33³ identity LUT") && table.contains("creative LUT / no LUT:"), "{table}");
    assert!(text.contains("\"load_s\"") && text.contains("\"texture_bytes\""), "{text}");
}

#[test]
fn bench_edits_and_a_game_scene_sized_to_match_a_peer() {
    let dir = out_dir("bench-arena");
    let json = dir.join("arena.json");
    let table = run_ok(
        lookdev()
            .args([
                "bench", "--props", "20", "--lights", "10", "--size", "64x64", "--frames", "2", "--edit", "exposure",
            ])
            .arg("--json")
            .arg(&json),
    );
    assert!(table.contains("scene game (20 props, 10 lights) (21 objects, 10 lights)"), "{table}");
    assert!(table.contains("after an exposure edit the frame re-runs from tone map"), "{table}");
    assert!(table.contains("ratio (edited / whole)"), "{table}");
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(text.contains("\"objects\": 21") && text.contains("\"lights\": 10"), "{text}");
    assert!(text.contains("\"edit\": {\"kind\": \"exposure\", \"stage\": \"tone map\""), "{text}");
    let error = run_err(lookdev().args(["bench", "--scene", "story", "--props", "5", "--frames", "1"]));
    assert!(error.contains("--props and --lights rebuild the game scene"), "{error}");
}

#[test]
fn bench_times_two_light_counts_in_turn() {
    let dir = out_dir("bench-lights-pair");
    let json = dir.join("pair.json");
    let table = run_ok(
        lookdev()
            .args(["bench", "--lights-pair", "2,40", "--props", "10", "--size", "64x64", "--frames", "2", "--json"])
            .arg(&json),
    );
    assert!(
        table.contains("game arena (10 props) at 2 and 40 lights, 64x64, 2 frames of each in turn, deferred path"),
        "{table}"
    );
    let volumes = table.lines().find(|l| l.starts_with(LightsPass::LABEL)).unwrap_or_else(|| panic!("{table}"));
    let times: Vec<f64> = volumes.split_whitespace().filter_map(|c| c.parse().ok()).collect();
    assert!(times.len() == 2 && times.iter().all(|&t| t > 0.0), "the light volumes timed at both counts: {volumes}");
    for line in ["ratio of the median frames", "median per-pair ratio"] {
        let ratio: f64 = table
            .lines()
            .find_map(|l| l.strip_prefix(line))
            .and_then(|r| r.split_whitespace().next())
            .and_then(|r| r.parse().ok())
            .unwrap_or_else(|| panic!("{line} in {table}"));
        assert!(ratio.is_finite() && ratio > 0.0, "{line} {ratio}");
    }
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(text.contains("\"lights\": 2,") && text.contains("\"lights\": 40,"), "{text}");
    assert!(text.contains("\"median_pair_ratio\"") && text.contains("\"adapter\": \""), "{text}");
    assert!(text.contains("\"path\": \"deferred\""), "{text}");
    let error = run_err(lookdev().args(["bench", "--lights-pair", "16"]));
    assert!(error.contains("needs two whole numbers"), "{error}");
    let error = run_err(lookdev().args(["bench", "--lights-pair", "16,512", "--scene", "story", "--frames", "1"]));
    assert!(error.contains("--lights-pair builds the game arena"), "{error}");
}

#[test]
fn bench_sweeps_the_lights_on_both_paths_and_measures_the_tiers() {
    let dir = out_dir("bench-sweep");
    let table = run_ok(
        lookdev()
            .args([
                "bench",
                "--sweep",
                "lights=4,32",
                "--props",
                "10",
                "--size",
                "64x64",
                "--frames",
                "1",
                "--sweep-out",
            ])
            .arg(&dir),
    );
    assert!(table.contains("game arena, 10 props, 64x64"), "{table}");
    assert!(table.contains("deferred frame from 4 to 32 lights"), "{table}");
    let csv = std::fs::read_to_string(dir.join("lights-sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 3, "a header and a row per light count: {csv}");
    assert!(rows[0].starts_with("lights,deferred_frame_ms,forward_frame_ms"), "{csv}");
    for (row, lights) in rows[1..].iter().zip(["4", "32"]) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells[0], lights, "{csv}");
        assert!(cells[1..].iter().all(|c| c.parse::<f64>().is_ok_and(|v| v > 0.0)), "every time measured: {csv}");
    }
    let svg = std::fs::read_to_string(dir.join("lights-sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polyline").count() == 2, "two lines in the chart");
    let error = run_err(lookdev().args(["bench", "--sweep", "lights=4,x"]));
    assert!(error.contains("needs whole numbers"), "{error}");

    let tiers = run_ok(lookdev().args(["bench", "--tiers", "--size", "64x64", "--frames", "1"]));
    for tier in ["low", "medium", "high", "ultra"] {
        assert!(tiers.lines().any(|l| l.starts_with(tier) && l.contains('x')), "{tier} has a row: {tiers}");
    }
    // Each path renders a picture from the command line.
    for path in ["deferred", "forward"] {
        let out = dir.join(format!("{path}.png"));
        run_ok(lookdev().args(["render", "--path", path, "--tier", "low", "--size", "64x64", "--out"]).arg(&out));
        assert!(out.exists(), "{path}");
    }
    // Culling off gives the same picture.
    let culled = dir.join("deferred.png");
    let all = dir.join("no-culling.png");
    run_ok(
        lookdev()
            .args(["render", "--path", "deferred", "--tier", "low", "--size", "64x64", "--no-culling"])
            .arg("--out")
            .arg(&all),
    );
    assert_eq!(
        image::open(&culled).unwrap().to_rgba8().into_raw(),
        image::open(&all).unwrap().to_rgba8().into_raw(),
        "--no-culling changes no pixel"
    );
    // So do the general pipelines (the default look, so the switches compile work out).
    let general = dir.join("general-pipelines.png");
    let specialised = dir.join("specialised.png");
    for (out, extra) in [(&general, Some("--general-pipelines")), (&specialised, None)] {
        let mut command = lookdev();
        command.args(["render", "--size", "64x64"]).args(extra).arg("--out").arg(out);
        run_ok(&mut command);
    }
    assert_eq!(
        image::open(&specialised).unwrap().to_rgba8().into_raw(),
        image::open(&general).unwrap().to_rgba8().into_raw(),
        "--general-pipelines changes no pixel"
    );
}

#[test]
fn several_scene_files_load_into_one_scene() {
    let dir = out_dir("multi-scene");
    // Two parts in one world: the game scene's objects join the story scene's.
    let table =
        run_ok(lookdev().args(["bench", "--scene", "story", "--scene", "game", "--size", "64x64", "--frames", "1"]));
    assert!(table.contains("scene story + game"), "{table}");
    let out = dir.join("both.png");
    run_ok(lookdev().args(["render", "--scene", "story", "--scene", "game", "--size", "64x64", "--out"]).arg(&out));
    assert!(out.exists());
    let err =
        run_err(lookdev().args(["render", "--scene", "story", "--scene", "/nonexistent/b.gltf", "--out"]).arg(&out));
    assert!(err.contains("/nonexistent/b.gltf"), "{err}");
}

#[test]
fn params_lists_every_parameter_and_the_markdown_matches_the_docs() {
    let table = run_ok(lookdev().arg("params"));
    assert!(table.lines().any(|l| l.starts_with("dof.focal_depth_m") && l.contains(" m ") && l.contains("default 36")));
    assert_eq!(table.lines().count(), lookdev_renderer::LookSettings::params().len());
    let markdown = run_ok(lookdev().args(["params", "--markdown"]));
    assert_eq!(markdown, std::fs::read_to_string(repo("docs/parameters.md")).unwrap());
}

#[test]
fn diff_prints_what_differs_and_exits_1() {
    let same = lookdev()
        .args(["diff"])
        .arg(repo("presets/default.look.ron"))
        .arg(repo("presets/default.look.ron"))
        .output()
        .unwrap();
    assert_eq!(same.status.code(), Some(0), "equal looks exit 0");
    let out = lookdev()
        .args(["diff"])
        .arg(repo("presets/default.look.ron"))
        .arg(repo("presets/warm-dusk.look.ron"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "different looks exit 1");
    let text = String::from_utf8_lossy(&out.stdout);
    let paths: Vec<&str> = text.lines().map(|l| l.split(':').next().unwrap()).collect();
    let mut sorted = paths.clone();
    sorted.sort();
    assert_eq!(paths, sorted, "in path order: {text}");
    assert!(text.lines().any(|l| l.starts_with("tonemap.exposure_ev: 0 EV -> ")), "{text}");
    // A missing file is an error (exit 2, one sentence), not "different".
    let out =
        lookdev().args(["diff", "/nonexistent/a.look.ron"]).arg(repo("presets/default.look.ron")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn diff_reports_a_different_hdri_file() {
    use lookdev_renderer::LookSettings;
    let dir = out_dir("diff-hdri");
    std::fs::create_dir_all(dir.join("shots")).unwrap();
    let write = |name: &str, file: &str| {
        let mut look = LookSettings::default();
        look.environment.source = lookdev_renderer::settings::EnvironmentSource::Hdri;
        look.environment.file = file.into();
        let path = dir.join(name);
        std::fs::write(&path, look.to_ron_string()).unwrap();
        path
    };
    let studio = write("studio.look.ron", "hdri/studio.hdr");
    let night = write("night.look.ron", "hdri/night.hdr");
    let out = lookdev().arg("diff").arg(&studio).arg(&night).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "only the HDRI differs, and that is a difference: {text}");
    assert_eq!(text, "environment.file: \"hdri/studio.hdr\" -> \"hdri/night.hdr\"\n");
    // The same HDRI named from another folder is the same look.
    let moved = write("shots/studio.look.ron", "../hdri/studio.hdr");
    let out = lookdev().arg("diff").arg(&studio).arg(&moved).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_look_with_missing_fields_loads_with_warnings_and_typos_are_named() {
    let dir = out_dir("warnings");
    let text = std::fs::read_to_string(repo("presets/default.look.ron")).unwrap();
    let partial: String = text.lines().filter(|l| !l.contains("focal_depth_m")).map(|l| format!("{l}\n")).collect();
    let look = dir.join("partial.look.ron");
    std::fs::write(&look, partial).unwrap();
    let out_file = dir.join("partial.game.ron");
    let out = lookdev().args(["export", "--look"]).arg(&look).arg("--out").arg(&out_file).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("`dof.focal_depth_m` is missing; it takes its default 36 m"),
        "{stderr}"
    );
    assert!(std::fs::read_to_string(&out_file).unwrap().contains("lookdev.game"));

    let typo = dir.join("typo.look.ron");
    std::fs::write(&typo, text.replace("focal_depth_m:", "foacl_depth_m:")).unwrap();
    let line = text.lines().position(|l| l.contains("focal_depth_m:")).unwrap() + 1;
    let err = run_err(lookdev().args(["export", "--look"]).arg(&typo).arg("--out").arg(dir.join("t.game.ron")));
    assert!(err.contains(&format!("typo.look.ron:{line}:")), "{err}");
    assert!(err.ends_with("unknown field `foacl_depth_m` in `dof`; did you mean `focal_depth_m`?"), "{err}");

    let newer = dir.join("newer.look.ron");
    let current = format!("version: {},", lookdev_renderer::settings::LOOK_VERSION);
    std::fs::write(&newer, text.replace(&current, "version: 9,")).unwrap();
    let err = run_err(lookdev().args(["diff"]).arg(&newer).arg(&newer));
    let said = format!("which reads look versions 1 to {}", lookdev_renderer::settings::LOOK_VERSION);
    assert!(err.contains("version = 9 is newer than this build of lookdev") && err.contains(&said), "{err}");
}

#[test]
fn a_missing_output_folder_is_reported_before_any_work() {
    let start = std::time::Instant::now();
    let err = run_err(lookdev().args(["render", "--scene", "game", "--out", "/nonexistent-dir/x.png"]));
    assert!(err.contains("the folder /nonexistent-dir does not exist"), "{err}");
    let err =
        run_err(lookdev().args(["bench", "--scene", "game", "--frames", "1", "--json", "/nonexistent-dir/b.json"]));
    assert!(err.contains("does not exist"), "{err}");
    assert!(start.elapsed().as_secs_f64() < 20.0, "checked before rendering");
}

#[test]
fn a_sequence_frame_equals_the_single_render_at_its_time() {
    let dir = out_dir("sequence");
    let shot = repo("presets/story-dolly-rack-focus.shot.ron");
    let seq = dir.join("frames");
    run_ok(
        lookdev()
            .args(["render", "--shot"])
            .arg(&shot)
            .args(["--frames", "3..5", "--fps", "24", "--size", "128x64", "--out"])
            .arg(&seq),
    );
    let names: Vec<String> = (3..=5).map(|n| format!("frame-{n:05}.png")).collect();
    for name in &names {
        assert!(seq.join(name).is_file(), "{name} was written");
    }
    // frames.jsonl: one line per frame with its time, camera and keyed values.
    let jsonl = std::fs::read_to_string(seq.join("frames.jsonl")).unwrap();
    let lines: Vec<&str> = jsonl.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(
        lines[1].contains("\"frame\":4")
            && lines[1].contains("\"orientation\"")
            && lines[1].contains("dof.focal_depth_m"),
        "{}",
        lines[1]
    );
    let csv = std::fs::read_to_string(seq.join("timing.csv")).unwrap();
    assert!(csv.starts_with("frame,time_s,") && csv.lines().count() == 4, "{csv}");
    // A cell per column in every row: the first frame draws the shadow maps, the later ones
    // reuse them, and their cells are empty rather than shifted.
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == rows[0].len()), "{csv}");
    let shadow = rows[0].iter().position(|c| *c == "shadow map ms").expect("a shadow map column");
    let gbuffer = rows[0].iter().position(|c| *c == "g-buffer ms").expect("a g-buffer column");
    assert!(rows[1][shadow].parse::<f64>().is_ok() && rows[2][shadow].is_empty(), "{csv}");
    assert!(rows[1..].iter().all(|r| r[gbuffer].parse::<f64>().is_ok()), "{csv}");
    // Frame 4 at 24 fps is t = 4/24 s: the single render there is bit-equal.
    let single = dir.join("single.png");
    let t = 4f32 / 24.0;
    run_ok(
        lookdev()
            .args(["render", "--shot"])
            .arg(&shot)
            .args(["--time", &t.to_string(), "--size", "128x64", "--out"])
            .arg(&single),
    );
    let a = image::open(seq.join(&names[1])).unwrap().to_rgba8();
    let b = image::open(&single).unwrap().to_rgba8();
    assert!(a.as_raw() == b.as_raw(), "frame 4 of the sequence differs from the render at {t} s");
    // And a different time gives a different picture (the shot moves).
    let c = image::open(seq.join(&names[0])).unwrap().to_rgba8();
    assert!(c.as_raw() != a.as_raw());
    // A sequence without a shot, and --time without one, are one sentence each.
    let err = run_err(lookdev().args(["render", "--frames", "0..2", "--out"]).arg(dir.join("x")));
    assert!(err.contains("--frames needs --shot"), "{err}");
    let err = run_err(lookdev().args(["render", "--time", "1", "--out"]).arg(dir.join("x.png")));
    assert!(err.contains("--time needs --shot"), "{err}");
}

#[test]
fn cameras_are_listed_and_picked_by_name_or_index() {
    let file = repo("assets/shapes.gltf");
    let out = run_ok(lookdev().arg("cameras").arg(&file));
    assert!(out.starts_with("0   main"), "{out}");
    let dir = out_dir("cameras");
    for pick in ["main", "0"] {
        run_ok(
            lookdev()
                .args(["render", "--scene"])
                .arg(&file)
                .args(["--camera", pick, "--size", "64x64", "--out"])
                .arg(dir.join(format!("{pick}.png"))),
        );
    }
    let a = std::fs::read(dir.join("main.png")).unwrap();
    assert_eq!(a, std::fs::read(dir.join("0.png")).unwrap(), "by name and by index: the same camera");
    let err = run_err(
        lookdev().args(["render", "--scene"]).arg(&file).args(["--camera", "nope", "--out"]).arg(dir.join("x.png")),
    );
    assert!(
        err.contains("no camera \"nope\": the cameras are 0 \"main\" (glTF camera #0, node 6 \"camera\")"),
        "{err}"
    );
    // The camera's aspect ratio (1.5) sets the output size when --size is not given.
    assert!(out.contains("aspect 1.500"), "{out}");
    let framed = dir.join("aspect.png");
    run_ok(lookdev().args(["render", "--scene"]).arg(&file).args(["--camera", "main", "--out"]).arg(&framed));
    let png = std::fs::read(&framed).unwrap();
    let (w, h) =
        (u32::from_be_bytes(png[16..20].try_into().unwrap()), u32::from_be_bytes(png[20..24].try_into().unwrap()));
    assert_eq!((w, h), (1280, 854), "1280 wide at aspect 1.5");
}

/// shapes.gltf with two more cameras, so the list (traversal order) differs from the file's
/// camera and node numbering: node 8 (unnamed, glTF camera 2), node 6 ("main", camera 0),
/// node 7 ("top rig", camera 1 "overhead").
fn three_cameras(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(repo("assets/shapes.gltf")).unwrap();
    let mut gltf: serde_json::Value = serde_json::from_str(&text).unwrap();
    let perspective = serde_json::json!({"yfov": 0.9, "znear": 0.1, "zfar": 100});
    let cameras = gltf["cameras"].as_array_mut().unwrap();
    cameras.push(serde_json::json!({"name": "overhead", "type": "perspective", "perspective": perspective}));
    cameras.push(serde_json::json!({"type": "perspective", "perspective": perspective}));
    let nodes = gltf["nodes"].as_array_mut().unwrap();
    assert_eq!(nodes.len(), 7, "shapes.gltf has 7 nodes, its camera on node 6");
    // Looking straight down: a quarter turn about X.
    let half = std::f32::consts::FRAC_1_SQRT_2;
    nodes.push(serde_json::json!({"name": "top rig", "camera": 1, "translation": [0, 12, 0.1],
        "rotation": [-half, 0, 0, half]}));
    nodes.push(serde_json::json!({"camera": 2, "translation": [-6, 3, 6], "rotation": [-0.1, -0.38, -0.04, 0.92]}));
    gltf["scenes"][0]["nodes"] = serde_json::json!([0, 1, 2, 3, 4, 5, 8, 6, 7]);
    let path = dir.join("three-cameras.gltf");
    std::fs::write(&path, gltf.to_string()).unwrap();
    path
}

/// `render --camera` with `selector`, the picture's bytes and the line on stderr that names
/// the camera.
fn render_through(file: &std::path::Path, selector: &str, out: &std::path::Path) -> (Vec<u8>, String) {
    let output = lookdev()
        .args(["render", "--scene"])
        .arg(file)
        .args(["--camera", selector, "--size", "64x64", "--out"])
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "--camera {selector}: {stderr}");
    let line = stderr.lines().find(|l| l.starts_with("lookdev: using camera")).unwrap_or_default().to_string();
    (std::fs::read(out).unwrap(), line)
}

#[test]
fn cameras_are_listed_with_their_gltf_index_and_node_and_picked_by_either() {
    let dir = out_dir("cameras-gltf");
    let file = three_cameras(&dir);
    let out = run_ok(lookdev().arg("cameras").arg(&file));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    let starts = [
        "0   camera 0                 #2    node 8                   eye (-6.000, 3.000, 6.000)",
        "1   main                     #0    node 6 \"camera\"          eye (6.000, 4.000, 8.000)",
        "2   overhead                 #1    node 7 \"top rig\"         eye (0.000, 12.000, 0.100)",
    ];
    for (line, start) in lines.iter().zip(starts) {
        assert!(line.starts_with(start), "{line}\nshould start with\n{start}");
    }
    // `#N` is the glTF camera, `node:N` the node, a bare number the position in the list.
    let (overhead, line) = render_through(&file, "#1", &dir.join("gltf-1.png"));
    assert_eq!(line, "lookdev: using camera \"overhead\" (glTF camera #1, node 7 \"top rig\")");
    assert_eq!(render_through(&file, "node:7", &dir.join("node-7.png")).0, overhead);
    assert_eq!(render_through(&file, "overhead", &dir.join("overhead.png")).0, overhead);
    let (first, line) = render_through(&file, "0", &dir.join("0.png"));
    assert_eq!(line, "lookdev: using camera \"camera 0\" (glTF camera #2, node 8)");
    assert_eq!(render_through(&file, "#2", &dir.join("gltf-2.png")).0, first);
    assert_eq!(render_through(&file, "node:8", &dir.join("node-8.png")).0, first);
    assert_ne!(first, overhead, "two cameras, two pictures");
    // Nothing that names no camera renders: one sentence listing what there is.
    for bad in ["#3", "node:5", "3", "nope"] {
        let err = run_err(
            lookdev().args(["render", "--scene"]).arg(&file).args(["--camera", bad, "--out"]).arg(dir.join("x.png")),
        );
        assert_eq!(
            err,
            format!(
                "lookdev: no camera \"{bad}\": the cameras are 0 \"camera 0\" (glTF camera #2, node 8), \
                 1 \"main\" (glTF camera #0, node 6 \"camera\"), 2 \"overhead\" (glTF camera #1, node 7 \"top rig\")"
            )
        );
    }
    assert!(!dir.join("x.png").exists());
    // --help says what a bare number means.
    let help = run_ok(lookdev().args(["render", "--help"]));
    assert!(help.contains("node:N") && help.contains("not the glTF index"), "{help}");
}
