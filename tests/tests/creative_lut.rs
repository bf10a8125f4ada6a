//! The look's creative LUT (`grading.lut_file`, `grading.lut_mix`; issue 31): the tone map
//! applies a `.cube` table after grading, to the display-encoded values, trilinearly, as
//! Unity's and Godot's grading-LUT slots do.
//!
//! Read back from the GPU and compared with the CPU reference (`reference::tonemap`
//! `creative_lut`, step 8) applied to the same frame rendered without the LUT, on both
//! paths that tone-map: the tone-map pass (DoF off) and the fused DoF composite (DoF on).
//! The tolerance is 2/255 at most: the reference reads the 8-bit picture, the GPU its
//! float value before rounding, and the table is held as half floats.

use std::sync::Arc;

use lookdev_renderer::cube_lut::CubeLut;
use lookdev_renderer::reference::tonemap::{creative_lut, srgb_decode, srgb_encode};
use lookdev_renderer::settings::LookSettings;
use lookdev_renderer::{DebugView, FrameInput, scene};
use lookdev_tests::*;

const W: u32 = 256;
const H: u32 = 128;

/// A grade no tone curve makes: the channels turned (r <- g, g <- b, b <- r) through a
/// lifted, contrasty curve, over a 17-point lattice.
fn teal_orange_lut() -> CubeLut {
    let n = 17;
    let mut lut = CubeLut::identity(n);
    let curve = |x: f32| (0.05 + 0.9 * x * x * (3.0 - 2.0 * x)).clamp(0.0, 1.0);
    for entry in &mut lut.table {
        let [r, g, b] = *entry;
        *entry = [curve(g), curve(b), curve(r)];
    }
    lut
}

/// The largest difference in 1/255 between `gpu` and the reference LUT on `plain` (the
/// same frame without the LUT), over every channel of every pixel.
fn largest_error(plain: &[u8], gpu: &[u8], lut: &CubeLut, mix: f32) -> u8 {
    let mut worst = 0u8;
    for (p, g) in plain.chunks(4).zip(gpu.chunks(4)) {
        let linear = [0, 1, 2].map(|c| srgb_decode(f32::from(p[c]) / 255.0));
        let expected = creative_lut(linear, lut, mix).map(|v| (srgb_encode(v) * 255.0).round() as i32);
        for c in 0..3 {
            worst = worst.max((expected[c] - i32::from(g[c])).unsigned_abs() as u8);
        }
    }
    worst
}

#[test]
fn the_tone_map_applies_the_creative_lut_as_the_cpu_reference_does() {
    let gpu = gpu();
    let scene = scene::builtin::story();
    let camera = scene.default_camera();
    let mut r = renderer(&gpu, &scene, W, H);
    let lut = Arc::new(teal_orange_lut());
    for dof in [false, true] {
        let mut look = LookSettings::default();
        look.dof.enabled = dof;
        look.grading.lut_file = "teal-orange.cube".into();
        r.set_creative_lut(None);
        let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
        let plain = r.render_rgba8(&input).unwrap();
        r.set_creative_lut(Some(lut.clone()));
        for mix in [1.0, 0.35] {
            look.grading.lut_mix = mix;
            let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
            let graded = r.render_rgba8(&input).unwrap();
            let changed = differing_bytes(&plain, &graded);
            assert!(changed > (W * H) as usize, "dof {dof}, mix {mix}: the LUT changes the picture ({changed} bytes)");
            let worst = largest_error(&plain, &graded, &lut, mix);
            println!("dof {dof}, mix {mix}: largest difference from the CPU reference {worst}/255");
            assert!(worst <= 2, "dof {dof}, mix {mix}: {worst}/255 from the CPU reference");
        }
        // A mix of 0 is the picture without the LUT, exactly (the step is compiled out).
        look.grading.lut_mix = 0.0;
        let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
        assert_eq!(r.render_rgba8(&input).unwrap(), plain, "dof {dof}: mix 0");
    }
    // The identity LUT leaves the picture within the sRGB round trip and the half floats.
    let look = LookSettings::default();
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    r.set_creative_lut(None);
    let plain = r.render_rgba8(&input).unwrap();
    r.set_creative_lut(Some(Arc::new(CubeLut::identity(33))));
    let identity = r.render_rgba8(&input).unwrap();
    let worst = plain.iter().zip(&identity).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst <= 1, "the identity LUT moves a value {worst}/255");
}

#[test]
fn a_lut_is_uploaded_once_and_rerendering_with_it_costs_no_upload() {
    let gpu = gpu();
    let scene = scene::builtin::story();
    let camera = scene.default_camera();
    let mut r = renderer(&gpu, &scene, W, H);
    let lut = Arc::new(teal_orange_lut());
    let look = LookSettings::default();
    let input = FrameInput { camera: &camera, look: &look, view: DebugView::Final };
    r.set_creative_lut(Some(lut.clone()));
    let first = r.render_rgba8(&input).unwrap();
    r.set_creative_lut(Some(lut.clone()));
    r.set_creative_lut(Some(Arc::new(teal_orange_lut())));
    assert_eq!(r.creative_lut_uploads(), 1, "the same table (or an equal one) is not sent again");
    assert_eq!(r.render_rgba8(&input).unwrap(), first);
    r.set_creative_lut(None);
    assert!(r.creative_lut().is_none());
    assert_ne!(r.render_rgba8(&input).unwrap(), first, "without the LUT the picture is the plain grade");
}
