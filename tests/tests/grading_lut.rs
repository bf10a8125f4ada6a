//! The grading LUT (`lookdev export --look FILE --lut OUT.cube`) against the renderer: the
//! `.cube` file applied trilinearly, through its log2 shaper, to a rendered frame's
//! scene-linear HDR (the `final` view's EXR values) gives that frame's PNG.
//!
//! Over every channel of every pixel whose three values lie inside the shaper's range
//! (2^-10 to 2^6; all of the story frame), for the default look and every shipped preset, at
//! the default size 33 and at 65: 2/255 at the 99th percentile and 4/255 at most (the issue's
//! bounds), except night-ops at 33 (7/255, below). What is left is the trilinear
//! interpolation between lattice points (half a stop apart at 33, a quarter at 65) and the
//! 8-bit rounding: the tone-map pass has no dither or vignette, nothing that depends on the
//! pixel's position, and the LUT is fitted to the CPU reference, which matches the pass
//! within 1/255 (tests/tests/deferred.rs). Interpolation is worst where a channel leaves 0
//! inside a lattice cell, at the foot of the sRGB curve, where it is steepest; the export
//! continues clamped channels past the clamp and fits the lattice by least squares there
//! (app/src/export/lut.rs), which takes the default look's saturated sky (red) from 5.5/255
//! to 1.1/255 at 33. Night-ops' cool white balance leaves a blue sky whose red rises from 0
//! to 50/255 within one cell at 33, along a diagonal of the lattice: 6.4/255 at 33 (13 with
//! the tone map's values at the lattice points), 3.3/255 at 65. No LUT of size 33 with this
//! shaper can do 4/255 over all inputs for night-ops: along the lattice line (red, 1/2, 1/2)
//! the least largest difference any function linear between 33 knots can have is 5.0/255
//! (`no_lut_of_33_points_holds_night_ops_within_4_255_everywhere` in app/src/export/lut.rs
//! computes it). A minimax fit of the whole cube (tried: the sum of the differences' 64th
//! powers, by Newton's method) takes the cube's worst from about 16 to 10/255 but this
//! frame's from 6.4 to 9.7, so the export keeps its least-squares fit, which serves the
//! colours frames hold. Depth of field is off, so the pass tone-maps the HDR as it is.

use std::path::{Path, PathBuf};

use clap::Parser;
use lookdev::export::lut::{CubeLut, SHAPER_LOG2_MIN, SHAPER_STOPS, cube_text, shaper};
use lookdev::export::{ExportArgs, export_command};
use lookdev_renderer::settings::LookSettings;
use lookdev_renderer::{DebugView, FrameInput, scene};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 128;

fn preset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets").join(format!("{name}.look.ron"))
}

/// Each channel's error in 1/255 between `lut` on `hdr` (clamped to [0, 1], as a UNORM
/// target clamps) and the PNG `rgba`, over the pixels whose values are inside the shaper's
/// range, sorted; and how many pixels that is.
fn errors(lut: &CubeLut, hdr: &[f32], rgba: &[u8]) -> (Vec<f32>, usize) {
    let (low, high) = (SHAPER_LOG2_MIN.exp2(), (SHAPER_LOG2_MIN + SHAPER_STOPS).exp2());
    let mut errors = Vec::new();
    let mut pixels = 0;
    for (v, png) in hdr.chunks(4).zip(rgba.chunks(4)) {
        if !v[..3].iter().all(|v| (low..=high).contains(v)) {
            continue;
        }
        pixels += 1;
        let out = lut.sample([shaper(v[0]), shaper(v[1]), shaper(v[2])]).map(|o| o.clamp(0.0, 1.0));
        errors.extend((0..3).map(|c| (out[c] * 255.0 - f32::from(png[c])).abs()));
    }
    errors.sort_by(f32::total_cmp);
    (errors, pixels)
}

#[test]
fn the_lut_on_a_frames_hdr_gives_its_png() {
    // (look, the most error at size 33 and at 65, in 1/255; see the module doc).
    // The last: the warm-dusk look through the example creative LUT (grading.lut_file),
    // which the export bakes in as the pass applies it.
    let looks = [
        ("default", false, 4.0, 4.0),
        ("warm-dusk", false, 4.0, 4.0),
        ("asset-review", false, 4.0, 4.0),
        ("story-closeup", false, 4.0, 4.0),
        ("night-ops", false, 7.0, 4.0),
        ("warm-dusk", true, 4.0, 4.0),
    ];
    let gpu = gpu();
    let scene = scene::builtin::story();
    let camera = scene.default_camera();
    let mut r = renderer(&gpu, &scene, W, H);
    let teal_orange = Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/luts/teal-orange.cube");
    let creative = std::sync::Arc::new(CubeLut::read(&teal_orange).unwrap());
    for (name, with_lut, max_33, max_65) in looks {
        let mut look = LookSettings::read(&preset(name)).unwrap().value;
        look.dof.enabled = false;
        if with_lut {
            look.grading.lut_file = teal_orange.display().to_string();
            look.grading.lut_mix = 0.8;
        }
        let creative = with_lut.then(|| creative.clone());
        r.set_creative_lut(creative.clone());
        let name = if with_lut { format!("{name} + teal-orange.cube at 0.8") } else { name.to_string() };
        let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
        let hdr = r.render_view_data(&input).unwrap().rgba;
        let rgba = r.render_rgba8(&input).unwrap();
        for (size, max_allowed) in [(33, max_33), (65, max_65)] {
            let lut = CubeLut::parse(&cube_text(&look, creative.as_deref(), size, &name), &name).unwrap();
            let (errors, pixels) = errors(&lut, &hdr, &rgba);
            assert!(pixels > (W * H) as usize * 3 / 4, "{name}: only {pixels} pixels inside the shaper's range");
            let (p99, max) = (errors[errors.len() * 99 / 100], errors[errors.len() - 1]);
            println!("{name}: LUT {size} vs PNG over {pixels} pixels: p99 {p99:.2}/255, max {max:.2}/255");
            assert!(p99 <= 2.0, "{name} at {size}: p99 {p99}/255");
            assert!(max <= max_allowed, "{name} at {size}: max {max}/255, over {max_allowed}");
        }
    }
}

#[test]
fn export_writes_the_lut_file_that_reads_back() {
    let dir = temp_dir("grading-lut");
    let preset = preset("warm-dusk");
    let out = dir.join("warm-dusk.cube");
    // The arguments as the command line parses them (`export --look FILE --lut OUT [--size N]`).
    let args = |size: Option<u32>, out: &Path| -> ExportArgs {
        let mut line = vec!["lookdev".to_string(), "export".into(), "--look".into(), preset.display().to_string()];
        line.extend(["--lut".into(), out.display().to_string()]);
        line.extend(size.map(|n| ["--size".to_string(), n.to_string()]).into_iter().flatten());
        match lookdev::cli::Cli::try_parse_from(line).unwrap().command {
            Some(lookdev::cli::Command::Export(args)) => args,
            other => panic!("not an export: {other:?}"),
        }
    };
    export_command(&args(Some(17), &out)).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with('#') && text.contains("x = clamp((log2(v) + 10) / 16, 0, 1)"), "{text:.400}");
    let lut = CubeLut::read(&out).unwrap();
    assert_eq!((lut.size, lut.table.len()), (17, 17 * 17 * 17));
    let look = LookSettings::read(&preset).unwrap().value;
    assert_eq!(lut, CubeLut::parse(&cube_text(&look, None, 17, "warm-dusk"), "x").unwrap());
    let error = |size, out: &Path| export_command(&args(size, out)).unwrap_err().to_string();
    assert_eq!(error(Some(1), &out), "--size 1 is outside 2 to 65 points per axis");
    assert_eq!(error(None, &dir.join("a.png")), format!("--lut {} must end in .cube", dir.join("a.png").display()));
}
