//! The depth-of-field panel and the focus tools end to end through egui_kittest.
//!
//! Opens the real `EditorApp` on the story scene (lavapipe where there is no GPU) and checks
//! that the DoF panel is there with its plot and depth histogram and shows the DoF passes'
//! GPU cost; that moving the "Focal depth" slider with the keyboard changes the look and the
//! viewport's pixels; that dragging the plot's focal line is one undo step; that lock once
//! (mouse button X1, and its keyboard alternative L) sets the focal depth to the renderer's
//! depth under the cursor within 1 cm; that lock live (Shift+L) follows the surface under
//! its pin when the camera moves, and stops when toggled off; and that in focus-tool mode
//! (T) the wheel moves the focal depth instead of the camera, as [ / ] do.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.
//! With `LOOKDEV_UI_DUMP=DIR` the test writes the window frame after the plot drag to DIR.

use egui::{Key, Modifiers, MouseWheelUnit, PointerButton, Pos2, Role, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::editor::EditorApp;
use lookdev::state::DofHandle;
use lookdev::ui::dof_panel::{NOT_MEASURED, PASS_LABELS, PLOT_LABEL};
use lookdev_tests::editor::{cost_bars, pixels};

/// Fraction of pixels whose RGB differs by more than 6/255 in some channel.
fn changed_fraction(a: &[u8], b: &[u8]) -> f64 {
    let changed =
        a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 6)).count();
    changed as f64 / (a.len() / 4) as f64
}

/// The point (in the window) at the centre of output pixel (`x`, `y`).
fn point_of_pixel(harness: &Harness<'_, EditorApp>, x: u32, y: u32) -> Pos2 {
    let rect = harness.state().viewport_rect().expect("the viewport was painted");
    let (w, h) = harness.state().viewport_size();
    rect.min + Vec2::new((x as f32 + 0.5) / w as f32 * rect.width(), (y as f32 + 0.5) / h as f32 * rect.height())
}

/// The renderer's depth at an output pixel (the frame on screen); panics on sky.
fn depth_at(harness: &Harness<'_, EditorApp>, x: u32, y: u32) -> f32 {
    harness
        .state()
        .depth_at_pixel(x, y)
        .unwrap_or_else(|| panic!("pixel ({x}, {y}) of the story scene is geometry, not sky"))
}

fn focal(harness: &Harness<'_, EditorApp>) -> f32 {
    harness.state().state.look().dof.focal_depth_m
}

fn press_button(harness: &mut Harness<'_, EditorApp>, button: PointerButton, pos: Pos2) {
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton { pos, button, pressed, modifiers: Modifiers::NONE });
    }
    harness.run();
}

#[test]
fn dof_panel_and_focus_tools_drive_the_look() {
    // The harness acquires the adapter; no adapter fails there with install steps.
    let mut state = lookdev_tests::editor::story();
    state.profiling.auto = false;
    let dir = lookdev_tests::editor::state_dir("dof");
    let mut harness = lookdev_tests::editor::editor_on(state, Vec2::new(1100.0, 800.0), &dir);
    harness.run();

    // The panel is there: its checkbox, sliders and plot, and the depth histogram behind
    // the plot was read from the rendered frame.
    assert!(harness.state().state.look().dof.enabled, "DoF is on by default");
    harness.get_by_role_and_label(Role::CheckBox, "Depth of field");
    harness.get_by_role_and_label(Role::Slider, "Max-blur range");
    harness.get_by_role_and_label(Role::Image, PLOT_LABEL);
    let (w, h) = harness.state().viewport_size();
    {
        let hist =
            harness.state().state.dof_plot.histogram.clone().expect("the plot has a histogram of the frame's depths");
        let counted: u64 = hist.counts.iter().map(|&c| u64::from(c)).sum();
        println!("histogram: {} bins over 0..{} m, {counted} of {} pixels", hist.counts.len(), hist.range_m, w * h);
        assert!(
            counted > u64::from(w * h) / 2,
            "most of the story scene's pixels are geometry within the plot's range ({counted} of {})",
            w * h
        );
    }
    // Idle frames neither render nor read anything back.
    let rendered = harness.state().state.frames_rendered;
    harness.run_steps(5);
    assert_eq!(harness.state().state.frames_rendered, rendered);

    // The GPU cost of the DoF passes, after Measure DoF.
    assert!(cost_bars(&harness, "Depth of field").iter().all(|f| f.trim() == NOT_MEASURED), "nothing measured yet");
    harness.get_by_role_and_label(Role::Button, "Measure DoF").scroll_to_me();
    harness.run();
    harness.get_by_role_and_label(Role::Button, "Measure DoF").click();
    harness.run();
    let figures: Vec<f64> = cost_bars(&harness, "Depth of field")
        .iter()
        .filter_map(|f| f.strip_suffix(" ms")?.trim().parse().ok())
        .collect();
    println!("DoF GPU cost (ms): {figures:?}");
    assert_eq!(figures.len(), PASS_LABELS.len() + 1, "{figures:?}");
    let sum: f64 = figures[..PASS_LABELS.len()].iter().sum();
    assert!(figures[PASS_LABELS.len()] > 0.0, "{figures:?}");
    assert!((sum - figures[PASS_LABELS.len()]).abs() < 0.01, "{figures:?}");

    // (a) The focal-depth slider, through the keyboard: the look and the pixels change. A
    // short blur ramp first (the default one, 36 m long, is made for the game scene), so the
    // few-metre room shows the change clearly; at the default 36 m focus it is all sharp.
    harness.get_by_role_and_label(Role::Slider, "Max-blur range").set_value_accesskit(6.0);
    harness.run();
    assert_eq!(harness.state().state.look().dof.max_blur_range_m, 6.0);
    let before_px = pixels(&harness);
    let focal0 = focal(&harness);
    harness.get_by_role_and_label(Role::Slider, "Focal depth").focus();
    harness.run();
    for _ in 0..30 {
        if focal(&harness) < 1.0 {
            break;
        }
        for _ in 0..5 {
            harness.key_press(Key::ArrowLeft);
        }
        harness.run();
    }
    let focal1 = focal(&harness);
    println!("focal depth slider: {focal0} -> {focal1} m");
    assert!(focal1 < 1.0 && focal1 < focal0, "arrow keys lower the focal depth ({focal0} -> {focal1})");
    let after_px = pixels(&harness);
    let changed = changed_fraction(&before_px, &after_px);
    println!("focal {focal0} -> {focal1} m changed {:.1}% of the viewport's pixels", changed * 100.0);
    assert!(
        changed > 0.05,
        "focusing near the camera blurs the room behind: {:.1}% of pixels changed",
        changed * 100.0
    );

    // Dragging the plot's focal line: the focal depth follows, one drag is one undo step.
    harness.get_by_role_and_label(Role::Image, PLOT_LABEL).scroll_to_me();
    // egui_plot sizes its axes from the frame before: let the layout settle.
    for _ in 0..3 {
        harness.run();
    }
    let handle = |harness: &Harness<'_, EditorApp>, which: DofHandle| {
        let [x, y] = harness
            .state()
            .state
            .dof_plot
            .handles_on_screen
            .iter()
            .find(|(h, _)| *h == which)
            .expect("the plot drew the handle")
            .1;
        Pos2::new(x, y)
    };
    let start = handle(&harness, DofHandle::Focal);
    let plot_rect = harness.get_by_role_and_label(Role::Image, PLOT_LABEL).rect();
    let before_drag = focal(&harness);
    harness.drag_at(start);
    harness.run();
    for dx in [3.0, 10.0, 25.0, 40.0, 60.0] {
        harness.hover_at(start + Vec2::new(dx, 0.0));
        harness.run();
    }
    harness.drop_at(start + Vec2::new(60.0, 0.0));
    harness.run();
    let after_drag = focal(&harness);
    println!("plot drag of the focal line by 60 points: {before_drag} -> {after_drag} m (plot {plot_rect:?})");
    assert!(
        after_drag > before_drag + 0.1,
        "dragging the focal line right moves the focus farther ({before_drag} -> {after_drag})"
    );
    let moved = handle(&harness, DofHandle::Focal);
    assert!(
        (moved.x - (start.x + 60.0)).abs() < 2.0,
        "the line follows the pointer: now at x {} (dropped at {})",
        moved.x,
        start.x + 60.0
    );
    if let Ok(dir) = std::env::var("LOOKDEV_UI_DUMP") {
        let image = harness.render().expect("renders");
        image.save(format!("{dir}/dof-after-drag.png")).unwrap();
    }
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run();
    assert_eq!(focal(&harness), before_drag, "one Ctrl+Z takes back the whole drag");

    // (b) Lock once with mouse button X1 over a known pixel: the focal depth becomes the
    // renderer's depth there.
    let (x, y) = (w / 2, h * 3 / 5);
    let target = depth_at(&harness, x, y);
    let pos = point_of_pixel(&harness, x, y);
    harness.hover_at(pos);
    harness.run();
    press_button(&mut harness, PointerButton::Extra1, pos);
    let locked = focal(&harness);
    println!("X1 lock once at pixel ({x}, {y}): depth {target} m, focal {locked} m");
    assert!(
        (locked - target).abs() < 0.01,
        "lock once sets the focal depth to the depth under the cursor: {locked} vs {target}"
    );
    // ...and with its keyboard alternative, L, somewhere else (clicking the view first gives
    // it the keyboard).
    let (x2, y2) = (w / 4, h * 4 / 5);
    let pos2 = point_of_pixel(&harness, x2, y2);
    press_button(&mut harness, PointerButton::Primary, pos2);
    let target2 = depth_at(&harness, x2, y2);
    harness.key_press(Key::L);
    harness.run();
    let locked2 = focal(&harness);
    println!("L lock once at pixel ({x2}, {y2}): depth {target2} m, focal {locked2} m");
    assert!((locked2 - target2).abs() < 0.01, "L locks like X1: {locked2} vs {target2}");
    assert!((target2 - target).abs() > 0.05, "two different depths were picked");

    // (c) Lock live (Shift+L) pins the cursor's point and follows it when the camera moves.
    harness.key_press_modifiers(Modifiers::SHIFT, Key::L);
    harness.run();
    assert!(harness.state().state.focus.lock_live, "Shift+L turns lock live on");
    let live0 = focal(&harness);
    assert!((live0 - depth_at(&harness, x2, y2)).abs() < 0.01);
    {
        let state = &mut harness.state_mut().state;
        let controller = state.controller.clone();
        let mut camera = *state.camera();
        controller.dolly(&mut camera, 3.0);
        state.set_camera(camera, "Dolly camera");
    }
    harness.run();
    let moved_depth = depth_at(&harness, x2, y2);
    let live1 = focal(&harness);
    println!("lock live: camera dollied in, focus {live0} -> {live1} m (depth at pin {moved_depth} m)");
    assert!((live0 - moved_depth).abs() > 0.1, "the dolly changed the depth under the pin ({live0} -> {moved_depth})");
    assert!(
        (live1 - moved_depth).abs() < 0.01,
        "lock live re-locked to the new depth under the pin: {live1} vs {moved_depth}"
    );
    // Settled: nothing changes, so nothing renders.
    let rendered = harness.state().state.frames_rendered;
    harness.run_steps(5);
    assert_eq!(
        harness.state().state.frames_rendered,
        rendered,
        "lock live marks the state changed only when the depth changes"
    );
    // Off again: the camera moves, the focus stays.
    harness.key_press_modifiers(Modifiers::SHIFT, Key::L);
    harness.run();
    assert!(!harness.state().state.focus.lock_live);
    {
        let state = &mut harness.state_mut().state;
        let controller = state.controller.clone();
        let mut camera = *state.camera();
        controller.dolly(&mut camera, -3.0);
        state.set_camera(camera, "Dolly camera");
    }
    harness.run();
    assert_eq!(focal(&harness), live1, "without lock live the focus stays put");

    // Focus-tool mode (T): the wheel sets the target depth and leaves the camera alone.
    harness.hover_at(pos2);
    harness.key_press(Key::T);
    harness.run();
    assert!(harness.state().state.focus.wheel_sets_focus);
    let camera = *harness.state().state.camera();
    let before_wheel = focal(&harness);
    harness.event(egui::Event::MouseWheel {
        unit: MouseWheelUnit::Line,
        delta: Vec2::new(0.0, 2.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: Modifiers::NONE,
    });
    harness.run();
    harness.run();
    let after_wheel = focal(&harness);
    println!("wheel up two notches in focus-tool mode: focus {before_wheel} -> {after_wheel} m");
    assert!(after_wheel > before_wheel, "wheel up pushes the focus away");
    assert_eq!(*harness.state().state.camera(), camera, "the camera did not dolly");
    // [ brings it nearer again.
    harness.key_press(Key::OpenBracket);
    harness.run();
    assert!(focal(&harness) < after_wheel, "[ moves the focus nearer");
    // Out of focus-tool mode the wheel dollies again.
    harness.key_press(Key::T);
    harness.run();
    let before = focal(&harness);
    harness.event(egui::Event::MouseWheel {
        unit: MouseWheelUnit::Line,
        delta: Vec2::new(0.0, 2.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: Modifiers::NONE,
    });
    harness.run();
    harness.run();
    assert_eq!(focal(&harness), before);
    assert_ne!(*harness.state().state.camera(), camera, "the wheel dollies the camera");
}
