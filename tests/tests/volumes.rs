//! The `volumes` debug view (issue 30): each pixel tinted by the look volume whose shape (or
//! blend band) its world position lies in, the lit picture in grey elsewhere. Its raw values
//! are compared with the CPU reference (`volume_shapes::shown_volume`) at the world positions
//! the `position` view reads back, its picture with the volumes' palette hues and the grey
//! of the final image; setting the shapes re-runs only the view pass.

use glam::{Quat, Vec3};
use lookdev_renderer::scene::builtin;
use lookdev_renderer::settings::Stage;
use lookdev_renderer::volume_shapes::{MAX_VOLUME_SHAPES, shown_volume, volume_color};
use lookdev_renderer::{DebugView, FrameInput, LookSettings, Renderer, ViewData, VolumeShape};
use lookdev_tests::{differing_bytes, gpu, renderer};

const WIDTH: u32 = 256;
const HEIGHT: u32 = 128;

/// A box over the staircase corner, turned 25 degrees about y, and a sphere on the floor in
/// front of the pedestal; they and their bands do not meet.
fn story_volumes() -> Vec<VolumeShape> {
    vec![
        VolumeShape::oriented_box(
            Vec3::new(-1.9, 0.6, -2.0),
            Vec3::new(1.0, 0.7, 0.8),
            Quat::from_rotation_y(25f32.to_radians()),
            0.4,
        ),
        VolumeShape::sphere(Vec3::new(1.0, 0.2, 0.2), 0.7, 0.5),
    ]
}

/// The HSV hue of an sRGB colour in degrees, and its chroma (max - min, 0..1).
fn hue_deg(rgb: [f32; 3]) -> (f32, f32) {
    let [r, g, b] = rgb;
    let (max, min) = (r.max(g).max(b), r.min(g).min(b));
    let chroma = max - min;
    if chroma <= 0.0 {
        return (0.0, 0.0);
    }
    let h = if max == r {
        ((g - b) / chroma).rem_euclid(6.0)
    } else if max == g {
        (b - r) / chroma + 2.0
    } else {
        (r - g) / chroma + 4.0
    };
    (h * 60.0, chroma)
}

fn hue_difference_deg(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

fn pixel(rgba: &[u8], x: u32, y: u32) -> [u8; 4] {
    let i = ((y * WIDTH + x) * 4) as usize;
    [rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]]
}

/// Whether `p` lies within `margin_m` of a shape's surface (inside or out) or of its band's
/// outer edge, where the GPU's and the CPU's rounding may disagree about the side.
fn near_an_edge(shapes: &[VolumeShape], p: Vec3, margin_m: f32) -> bool {
    shapes.iter().any(|s| {
        let d = s.distance_m(p);
        let shrunk = VolumeShape { half_extents_m: s.half_extents_m - Vec3::splat(margin_m), ..*s };
        let just_inside = d == 0.0 && shrunk.distance_m(p) > 0.0;
        just_inside || (d > 0.0 && d < margin_m) || (d - s.blend_distance_m).abs() < margin_m
    })
}

/// What the test saw, for the counts it asserts.
#[derive(Default, Debug)]
struct Counts {
    inside: [usize; 2],
    band: usize,
    none: usize,
    sky: usize,
}

/// Every pixel's raw values against the CPU reference at its world position, and its
/// colour: the volume's hue inside its shape and in the stronger part of its band, grey
/// where none reaches, black on sky.
fn check_against_reference(shapes: &[VolumeShape], position: &ViewData, data: &ViewData, picture: &[u8]) -> Counts {
    let mut counts = Counts::default();
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let [px, py, pz, covered] = position.at(x, y);
            let got = data.at(x, y);
            let [r, g, b, _] = pixel(picture, x, y);
            if covered == 0.0 {
                assert_eq!(got[..3], [-1.0, 0.0, 0.0], "sky at ({x}, {y}): no volume");
                assert_eq!([r, g, b], [0, 0, 0], "sky at ({x}, {y}) is black");
                counts.sky += 1;
                continue;
            }
            let p = Vec3::new(px, py, pz);
            if near_an_edge(shapes, p, 2e-3) {
                continue;
            }
            let expected = shown_volume(shapes, p);
            let reaching = shapes.iter().filter(|s| s.falloff(p) > 0.0).count() as f32;
            let at = format!("({x}, {y}) at {p}");
            match expected {
                None => {
                    assert_eq!(got[..3], [-1.0, 0.0, 0.0], "{at}: no volume reaches");
                    let spread = r.max(g).max(b) - r.min(g).min(b);
                    assert!(spread <= 1, "{at}: no volume, so grey, got {:?}", [r, g, b]);
                    counts.none += 1;
                }
                Some((index, falloff)) => {
                    assert_eq!(got[0], index as f32, "{at}: the volume shown");
                    assert!((got[1] - falloff).abs() < 1e-3, "{at}: falloff {} vs the reference {falloff}", got[1]);
                    assert_eq!(got[2], reaching, "{at}: volumes reaching");
                    let (hue, chroma) = hue_deg([r, g, b].map(|c| c as f32 / 255.0));
                    let (palette_hue, _) = hue_deg(volume_color(index));
                    if falloff >= 1.0 {
                        counts.inside[index] += 1;
                    } else {
                        counts.band += 1;
                    }
                    // Inside: the volume's colour at full strength; in the band's stronger
                    // half, the same hue mixed over the grey (8-bit rounding aside).
                    let tolerance = if falloff >= 1.0 { 4.0 } else { 12.0 };
                    if falloff >= 0.5 {
                        assert!(
                            chroma > 0.05,
                            "{at}: volume {index} (falloff {falloff}) is tinted, got {:?}",
                            [r, g, b]
                        );
                        let off = hue_difference_deg(hue, palette_hue);
                        assert!(off <= tolerance, "{at}: hue {hue} vs volume {index}'s {palette_hue}");
                    }
                }
            }
        }
    }
    counts
}

#[test]
fn the_volumes_view_tints_each_pixel_by_the_volume_its_world_position_lies_in() {
    let gpu = gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let shapes = story_volumes();
    let mut r = renderer(&gpu, &scene, WIDTH, HEIGHT);
    r.set_volume_shapes(&shapes);
    let input = |view| FrameInput { camera: &camera, look: &look, view };
    let position = r.render_view_data(&input(DebugView::Position)).unwrap();
    let data = r.render_view_data(&input(DebugView::Volumes)).unwrap();
    let picture = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    let path = std::env::temp_dir().join("volumes-view.png");
    image::RgbaImage::from_raw(WIDTH, HEIGHT, picture.clone()).unwrap().save(&path).unwrap();
    eprintln!("wrote {}", path.display());

    let counts = check_against_reference(&shapes, &position, &data, &picture);
    eprintln!("{counts:?}");
    assert!(counts.inside[0] > 500, "the box covers part of the view: {counts:?}");
    assert!(counts.inside[1] > 200, "the sphere covers part of the view: {counts:?}");
    assert!(counts.band > 200, "the blend bands show: {counts:?}");
    assert!(counts.none > 5000, "most of the room is in no volume: {counts:?}");
}

#[test]
fn with_no_volumes_the_view_is_the_lit_picture_in_grey() {
    let gpu = gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let mut look = LookSettings::default();
    look.dof.enabled = false;
    let mut r = renderer(&gpu, &scene, WIDTH, HEIGHT);
    let input = |view| FrameInput { camera: &camera, look: &look, view };
    let lit = r.render_rgba8(&input(DebugView::Final)).unwrap();
    let position = r.render_view_data(&input(DebugView::Position)).unwrap();
    let grey = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    let decode = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    let encode = |c: f32| if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    let mut brightest = 0;
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let [r, g, b, _] = pixel(&grey, x, y);
            assert!(r == g && g == b, "({x}, {y}) is grey, got {:?}", [r, g, b]);
            if position.at(x, y)[3] == 0.0 {
                assert_eq!(r, 0, "sky at ({x}, {y}) is black");
                continue;
            }
            // Half the brightness of the final image's luminance (display-encoded).
            let [fr, fg, fb, _] = pixel(&lit, x, y);
            let luma = 0.2126 * decode(fr) + 0.7152 * decode(fg) + 0.0722 * decode(fb);
            let expected = 0.5 * encode(luma) * 255.0;
            assert!((r as f32 - expected).abs() <= 2.0, "({x}, {y}): grey {r} vs half the picture's {expected}");
            brightest = brightest.max(r);
        }
    }
    assert!(brightest > 40, "the room shows through (brightest grey {brightest})");
}

#[test]
fn setting_the_volumes_redraws_only_the_view_and_keeps_them_until_changed() {
    let gpu = gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    let shapes = story_volumes();
    let input = |view| FrameInput { camera: &camera, look: &look, view };
    let mut whole = renderer(&gpu, &scene, WIDTH, HEIGHT);
    whole.set_volume_shapes(&shapes);
    let expected = whole.render_rgba8(&input(DebugView::Volumes)).unwrap();

    let mut r = renderer(&gpu, &scene, WIDTH, HEIGHT);
    let final_before = r.render_rgba8(&input(DebugView::Final)).unwrap();
    r.set_volume_shapes(&shapes);
    let final_after = r.render_rgba8(&input(DebugView::Final)).unwrap();
    assert_eq!(r.last_resumed(), Some(Stage::View), "new volumes under the final view: only the output pass");
    assert_eq!(differing_bytes(&final_before, &final_after), 0, "the final image does not show volumes");
    let switched = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    assert_eq!(r.last_resumed(), Some(Stage::View), "a switch to the volumes view: only the view pass");
    assert_eq!(differing_bytes(&expected, &switched), 0, "the switched-to view equals a whole frame");
    r.set_volume_shapes(&[]);
    let empty = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    assert_eq!(r.last_resumed(), Some(Stage::View), "volumes cleared: only the view pass");
    assert!(differing_bytes(&empty, &expected) > 0, "cleared volumes are not drawn");
    r.set_volume_shapes(&shapes);
    let got = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    assert_eq!(r.last_resumed(), Some(Stage::View), "new volumes under the volumes view: only the view pass");
    assert_eq!(differing_bytes(&expected, &got), 0, "the resumed view equals a whole frame with the volumes");
    // Kept until changed: a camera move renders them again.
    let moved = lookdev_renderer::Camera { eye: camera.eye + Vec3::new(0.0, 0.1, 0.0), ..camera };
    let _ = r.render_rgba8(&FrameInput { camera: &moved, look: &look, view: DebugView::Volumes }).unwrap();
    let back = r.render_rgba8(&input(DebugView::Volumes)).unwrap();
    assert_eq!(differing_bytes(&expected, &back), 0);
    assert_eq!(r.volume_shapes(), shapes.as_slice());
}

#[test]
fn only_the_first_sixteen_volumes_are_drawn() {
    let gpu = gpu();
    let scene = builtin::story();
    let camera = scene.default_camera();
    let look = LookSettings::default();
    // Sixteen small spheres far below the floor, then one that holds the whole room.
    let mut shapes: Vec<VolumeShape> =
        (0..MAX_VOLUME_SHAPES).map(|i| VolumeShape::sphere(Vec3::new(i as f32, -50.0, 0.0), 0.1, 0.0)).collect();
    shapes.push(VolumeShape::sphere(Vec3::ZERO, 100.0, 0.0));
    let mut r: Renderer = renderer(&gpu, &scene, WIDTH, HEIGHT);
    r.set_volume_shapes(&shapes);
    assert_eq!(r.volume_shapes().len(), MAX_VOLUME_SHAPES + 1, "every shape is kept");
    let data = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Volumes }).unwrap();
    let shown = data.rgba.chunks(4).filter(|t| t[0] >= 0.0).count();
    assert_eq!(shown, 0, "the seventeenth volume is left out");
    r.set_volume_shapes(&shapes[MAX_VOLUME_SHAPES..]);
    let data = r.render_view_data(&FrameInput { camera: &camera, look: &look, view: DebugView::Volumes }).unwrap();
    let covered = data.rgba.chunks(4).filter(|t| t[0] == 0.0).count();
    assert!(covered > (WIDTH * HEIGHT / 2) as usize, "alone, it is drawn ({covered} pixels)");
}
