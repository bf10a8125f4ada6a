//! The depth-of-field panel: every `DofSettings` field live (on/off, the talk's amount, focal
//! depth, no-blur and max-blur ranges, the near-field extension, the widest blur radius), a
//! plot of the circle of confusion against depth drawn over a histogram of the current
//! frame's depths with draggable lines for the focal depth and the ranges, the focus tools'
//! switches, buttons that switch the viewport to the DoF debug views, and the GPU cost of the
//! DoF passes. Reset restores the defaults; edits (a whole drag of a plot line included) are
//! look changes, so undo covers them like every other panel's.
//!
//! Nothing here can make an invalid look: after every edit each max-blur range stays beyond
//! its no-blur range ([`DofSettings::clamped`]), and the plot's lines are limited likewise.

use egui::{Color32, CursorIcon, Pos2, Stroke};
use egui_plot::{AxisHints, Bar, BarChart, HoverPosition, Line, LineStyle, Plot, PlotBounds, PlotPoints, VLine};
use lookdev_renderer::DebugView;
use lookdev_renderer::passes::dof::DofPass;
use lookdev_renderer::reference::dof::{far_coc, near_coc};
use lookdev_renderer::settings::DofSettings;

use crate::state::{DofHandle, EditorState};
use crate::ui::pass_costs::{self, PassCosts};
use crate::ui::{checkbox, commit_look, float_slider, float_slider_log, section_header};

/// The renderer's timestamp labels for the DoF passes, in frame order
/// (`Renderer::last_timings`).
pub const PASS_LABELS: [&str; 3] = DofPass::LABELS;

/// What each timed pass does, for its tooltip.
const PASS_HELP: [&str; 3] = [
    "Half- and quarter-size CoC-weighted copies, with each block's largest CoC and mean depth (the CoC comes from the depth)",
    "The three CoC-weighted Gaussian levels (horizontal then vertical)",
    "Depth-ordering test and the four-way blend of sharp image and levels by CoC",
];

/// The debug views the panel can jump to, with their button text (the tooltip has the
/// full `--view` name and what it shows).
pub const VIEWS: [(DebugView, &str); 5] = [
    (DebugView::Final, "final image"),
    (DebugView::Coc, "coc"),
    (DebugView::CocBlurred, "coc-blurred"),
    (DebugView::DepthBlurred, "depth-blurred"),
    (DebugView::DofLevels, "dof-levels"),
];

/// The text the cost grid shows for a pass that has not been measured.
pub use crate::ui::pass_costs::NOT_MEASURED;

/// Accessible label of the CoC plot.
pub const PLOT_LABEL: &str = "CoC plot";

/// Smallest gap the plot's lines leave between a no-blur range and its max-blur range, m.
const MIN_GAP_M: f32 = 0.01;

/// How close (points) the pointer must be to a line to grab it.
const GRAB_DISTANCE: f32 = 8.0;

const FOCAL_COLOR: Color32 = Color32::from_rgb(250, 220, 80);
const NO_BLUR_COLOR: Color32 = Color32::from_rgb(90, 200, 120);
const MAX_BLUR_COLOR: Color32 = Color32::from_rgb(235, 110, 80);
const FAR_CURVE_COLOR: Color32 = Color32::from_rgb(255, 160, 60);
const NEAR_CURVE_COLOR: Color32 = Color32::from_rgb(100, 160, 255);

pub fn dof_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Depth of field", "Reset every depth-of-field setting to its default") {
        look.dof = DofSettings::default();
        step = Some("Reset DoF");
    }
    {
        let dof = &mut look.dof;
        changed |= checkbox(ui, &mut dof.enabled, &DofSettings::ENABLED);
        ui.add_enabled_ui(dof.enabled, |ui| {
            changed |= float_slider(ui, &mut dof.dof_amount, &DofSettings::DOF_AMOUNT);
            changed |= float_slider_log(ui, &mut dof.focal_depth_m, &DofSettings::FOCAL_DEPTH_M);
            changed |= float_slider_log(ui, &mut dof.no_blur_range_m, &DofSettings::NO_BLUR_RANGE_M);
            changed |= float_slider_log(ui, &mut dof.max_blur_range_m, &DofSettings::MAX_BLUR_RANGE_M);
            changed |= float_slider(ui, &mut dof.max_blur_radius_px, &DofSettings::MAX_BLUR_RADIUS_PX);

            ui.separator();
            changed |= checkbox(ui, &mut dof.near_enabled, &DofSettings::NEAR_ENABLED);
            ui.add_enabled_ui(dof.near_enabled, |ui| {
                changed |= float_slider(ui, &mut dof.near_amount, &DofSettings::NEAR_AMOUNT);
                changed |= float_slider_log(ui, &mut dof.near_no_blur_range_m, &DofSettings::NEAR_NO_BLUR_RANGE_M);
                changed |= float_slider_log(ui, &mut dof.near_max_blur_range_m, &DofSettings::NEAR_MAX_BLUR_RANGE_M);
            });
        });
    }
    keep_valid(&mut look.dof);
    changed |= commit_look(state, look, step);

    ui.separator();
    ui.add_enabled_ui(state.look().dof.enabled, |ui| {
        changed |= plot_ui(ui, state);
    });

    ui.separator();
    focus_tools_ui(ui, state);
    ui.separator();
    changed |= views_ui(ui, state);
    changed |= cost_ui(ui, state);
    changed
}

/// Keep each max-blur range beyond its no-blur range after a slider edit
/// ([`DofSettings::clamped`] moves the max-blur range): moving the no-blur range past the
/// max-blur one pushes it along; the max-blur range stops just past the no-blur one.
fn keep_valid(dof: &mut DofSettings) -> bool {
    let fixed = dof.clamped();
    if fixed == *dof {
        return false;
    }
    *dof = fixed;
    true
}

/// A "nice" depth (1, 2 or 5 times a power of ten) at or above `v`.
fn nice_ceil(v: f32) -> f32 {
    let v = v.max(0.1);
    let p = 10f32.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * p).find(|&n| n >= v * 0.9999).unwrap_or(10.0 * p)
}

/// The plot's depth range: the whole scene from the camera, and the blur ramps with room to
/// spare, rounded to a nice number so small edits do not rescale it.
pub fn plot_range_m(state: &EditorState) -> f32 {
    let dof = &state.look().dof;
    let c = &state.controller;
    let scene_far =
        ((state.camera().eye - c.scene_center).length() + c.scene_radius).min(state.camera().far_m).max(0.1);
    let ramp_end = dof.focal_depth_m + dof.max_blur_range_m;
    nice_ceil(scene_far.max(ramp_end * 1.1))
}

/// Where a handle sits on the depth axis.
fn handle_depth(handle: DofHandle, dof: &DofSettings) -> f32 {
    match handle {
        DofHandle::Focal => dof.focal_depth_m,
        DofHandle::NoBlur => dof.focal_depth_m + dof.no_blur_range_m,
        DofHandle::MaxBlur => dof.focal_depth_m + dof.max_blur_range_m,
        DofHandle::NearNoBlur => dof.focal_depth_m - dof.near_no_blur_range_m,
        DofHandle::NearMaxBlur => dof.focal_depth_m - dof.near_max_blur_range_m,
    }
}

/// Move `handle` to `depth_m`, keeping the look valid: ranges are never negative and each
/// max-blur range stays `MIN_GAP_M` beyond its no-blur range. The focal line carries the
/// range lines with it (they are measured from it).
pub fn drag_handle(dof: &mut DofSettings, handle: DofHandle, depth_m: f32) {
    let focal = dof.focal_depth_m;
    let range_max = DofSettings::MAX_BLUR_RANGE_M.max;
    match handle {
        DofHandle::Focal => dof.focal_depth_m = DofSettings::FOCAL_DEPTH_M.clamp(depth_m),
        DofHandle::NoBlur => dof.no_blur_range_m = (depth_m - focal).clamp(0.0, dof.max_blur_range_m - MIN_GAP_M),
        DofHandle::MaxBlur => {
            dof.max_blur_range_m = (depth_m - focal).clamp(dof.no_blur_range_m + MIN_GAP_M, range_max)
        }
        DofHandle::NearNoBlur => {
            dof.near_no_blur_range_m = (focal - depth_m).clamp(0.0, dof.near_max_blur_range_m - MIN_GAP_M)
        }
        DofHandle::NearMaxBlur => {
            dof.near_max_blur_range_m =
                (focal - depth_m).clamp(dof.near_no_blur_range_m + MIN_GAP_M, DofSettings::NEAR_MAX_BLUR_RANGE_M.max)
        }
    }
}

/// `n` samples of a CoC curve over [0, `range`], plus its corners exactly.
fn curve(range: f32, corners: &[f32], f: impl Fn(f32) -> f32) -> Vec<[f64; 2]> {
    let n = 256;
    let mut xs: Vec<f32> = (0..=n).map(|i| range * i as f32 / n as f32).collect();
    xs.extend(corners.iter().copied().filter(|&x| (0.0..=range).contains(&x)));
    xs.sort_by(f32::total_cmp);
    xs.into_iter().map(|x| [f64::from(x), f64::from(f(x))]).collect()
}

/// The CoC curve over the depth histogram, with draggable lines for the focal depth and the
/// ranges. Returns whether a drag changed the look.
fn plot_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let range = match state.dof_plot.dragging {
        Some((_, frozen)) => frozen,
        None => plot_range_m(state),
    };
    // Ask the viewport for a histogram over this range (read back only when the depth map
    // or the range changed).
    state.dof_plot.wanted_range_m = Some(range);

    let dof = state.look().dof.clone();
    let mut handles = vec![DofHandle::Focal, DofHandle::NoBlur, DofHandle::MaxBlur];
    if dof.near_enabled {
        handles.extend([DofHandle::NearNoBlur, DofHandle::NearMaxBlur]);
    }
    let dragging = state.dof_plot.dragging.map(|(h, _)| h);
    let response = show_plot(ui, range, histogram_bars(state), &dof, &handles, dragging);
    let plot = &response.response;
    plot.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, PLOT_LABEL));
    let transform = response.transform;
    let screen_x = |h: DofHandle| {
        let depth = f64::from(handle_depth(h, &dof));
        transform.position_from_point(&egui_plot::PlotPoint::new(depth, 0.0)).x
    };
    let top = plot.rect.top() + plot.rect.height() * 0.5;
    state.dof_plot.handles_on_screen = handles.iter().map(|&h| (h, [screen_x(h), top])).collect();

    // The line nearest the pointer, if close enough to grab (the focal line wins ties).
    let nearest = |pos: Pos2| {
        handles
            .iter()
            .map(|&h| (h, (screen_x(h) - pos.x).abs()))
            .filter(|&(_, dx)| dx <= GRAB_DISTANCE)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(h, _)| h)
    };
    if let Some(pos) = plot.hover_pos()
        && (dragging.is_some() || nearest(pos).is_some())
    {
        ui.ctx().set_cursor_icon(CursorIcon::ResizeHorizontal);
    }

    let mut changed = false;
    // Grab by where the button went down: the drag is recognised a few points later.
    if plot.drag_started_by(egui::PointerButton::Primary)
        && let Some(pos) = ui.input(|i| i.pointer.press_origin())
        && let Some(h) = nearest(pos)
    {
        state.dof_plot.dragging = Some((h, range));
    }
    if let Some((h, _)) = state.dof_plot.dragging {
        if plot.dragged()
            && let Some(pos) = plot.interact_pointer_pos()
        {
            let depth = transform.value_from_position(pos).x as f32;
            let mut look = state.look().clone();
            drag_handle(&mut look.dof, h, depth.max(0.0));
            changed |= state.set_look(look);
        }
        if !plot.dragged() || plot.drag_stopped() {
            state.dof_plot.dragging = None;
        }
    }
    legend_ui(ui, state);
    changed
}

/// The depth histogram's bars, tallest bin = the plot's full height; none before the
/// viewport has read one back.
fn histogram_bars(state: &EditorState) -> Option<BarChart> {
    state.dof_plot.histogram.as_ref().filter(|h| h.range_m > 0.0 && !h.counts.is_empty()).map(|h| {
        let peak = h.counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        let width = f64::from(h.range_m) / h.counts.len() as f64;
        let bars: Vec<Bar> = h
            .counts
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .map(|(i, &c)| {
                Bar::new((i as f64 + 0.5) * width, f64::from(c) / peak)
                    .width(width)
                    .fill(Color32::from_gray(110).gamma_multiply(0.6))
                    .stroke(Stroke::NONE)
            })
            .collect();
        BarChart::new("depths", bars).allow_hover(false)
    })
}

/// The plot over depths 0..`range` m: the histogram, the far CoC curve (and the near one
/// when on), and a vertical line per handle (the dragged one drawn thicker).
fn show_plot(
    ui: &mut egui::Ui,
    range: f32,
    bars: Option<BarChart>,
    dof: &DofSettings,
    handles: &[DofHandle],
    dragging: Option<DofHandle>,
) -> egui_plot::PlotResponse<()> {
    let color = |h: DofHandle| match h {
        DofHandle::Focal => FOCAL_COLOR,
        DofHandle::NoBlur | DofHandle::NearNoBlur => NO_BLUR_COLOR,
        DofHandle::MaxBlur | DofHandle::NearMaxBlur => MAX_BLUR_COLOR,
    };
    // The curves' corners are sampled exactly, so the kinks stay sharp.
    let far_corners = [
        dof.focal_depth_m + dof.no_blur_range_m,
        dof.focal_depth_m
            + dof.no_blur_range_m
            + (dof.max_blur_range_m - dof.no_blur_range_m) / dof.dof_amount.max(1e-3),
    ];
    let far = curve(range, &far_corners, |d| far_coc(d, dof));
    let near = dof.near_enabled.then(|| {
        let corners = [
            dof.focal_depth_m - dof.near_no_blur_range_m,
            dof.focal_depth_m
                - dof.near_no_blur_range_m
                - (dof.near_max_blur_range_m - dof.near_no_blur_range_m) / dof.near_amount.max(1e-3),
        ];
        curve(range, &corners, |d| near_coc(d, dof))
    });
    // No wider than the part of the tab that is visible (a wide row elsewhere can make the
    // available width larger than the tab).
    let width = ui.available_width().min(ui.clip_rect().right() - ui.cursor().left() - 8.0).max(120.0);
    Plot::new("dof coc plot")
        .width(width)
        .height(170.0)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_grid([true, true])
        // Labels closer together than egui_plot's default: a metre every ~35 points in a
        // side-bar-wide plot of a room.
        .custom_x_axes(vec![AxisHints::new_x().label("depth (m)").label_spacing(22.0..=36.0)])
        .y_axis_label("CoC")
        .label_formatter(|hover| {
            let p = match hover {
                HoverPosition::NearDataPoint { position, .. } => position,
                HoverPosition::Elsewhere { position } => position,
            };
            Some(format!("{:.2} m\nCoC {:.2}", p.x, p.y))
        })
        .show(ui, |pui| {
            pui.set_plot_bounds(PlotBounds::from_min_max([0.0, 0.0], [f64::from(range), 1.08]));
            if let Some(bars) = bars {
                pui.bar_chart(bars);
            }
            if let Some(near) = near {
                pui.line(Line::new("near CoC", PlotPoints::from(near)).color(NEAR_CURVE_COLOR).width(2.0));
            }
            pui.line(Line::new("far CoC", PlotPoints::from(far)).color(FAR_CURVE_COLOR).width(2.0));
            for &h in handles {
                let style = if h == DofHandle::Focal { LineStyle::Solid } else { LineStyle::dashed_dense() };
                pui.vline(
                    VLine::new(format!("{h:?}"), f64::from(handle_depth(h, dof)))
                        .color(color(h))
                        .width(if dragging == Some(h) { 3.0 } else { 1.5 })
                        .style(style)
                        .allow_hover(false),
                );
            }
        })
}

/// The lines' colours named under the plot.
fn legend_ui(ui: &mut egui::Ui, state: &EditorState) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        ui.colored_label(FOCAL_COLOR, "focus");
        ui.colored_label(NO_BLUR_COLOR, "sharp to");
        ui.colored_label(MAX_BLUR_COLOR, "full blur");
        ui.weak("(drag the lines)");
    })
    .response
    .on_hover_text(
        "Orange: far CoC, blue: near CoC (when on), against depth; grey: how many of the current frame's pixels lie at each depth",
    );
    if state.dof_plot.histogram.is_none() {
        ui.weak("The depth histogram appears once the viewport has rendered.");
    }
}

fn focus_tools_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    ui.strong("Focus tools");
    let focus = &mut state.focus;
    ui.checkbox(&mut focus.wheel_sets_focus, "Wheel sets target depth (T)")
        .on_hover_text(
            "The talk's \"target depth\": in the viewport the mouse wheel (and [ / ] at any time) moves the focal depth nearer or farther instead of moving the camera",
        );
    let was_live = focus.lock_live;
    ui.checkbox(&mut focus.lock_live, "Lock live (X1 + middle button, Shift+L)")
        .on_hover_text(
            "Keep the focal depth on the surface under the pinned point every rendered frame, while the camera moves. Lock once (X1 or L over the viewport) moves the pin to the cursor",
        );
    if focus.lock_live && !was_live && focus.pin.is_none() {
        // Turned on from the panel: pin the middle of the view.
        focus.pin = Some([0.5, 0.5]);
    }
    ui.weak("Lock once: X1 (mouse button 4) or L over the viewport sets the focal depth to the depth under the cursor; the sky leaves it unchanged.");
    if let Some(last) = &focus.last_lock {
        ui.weak(last);
    }
}

/// Buttons that switch the viewport to the DoF debug views (and back to the final image).
fn views_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    ui.strong("Views");
    ui.horizontal_wrapped(|ui| {
        for (view, text) in VIEWS {
            let help = format!("The {} view: {}", view.name(), view.description());
            let response = ui.selectable_label(state.view == view, text).on_hover_text(help);
            if response.clicked() && state.view != view {
                state.view = view;
                changed = true;
            }
        }
    });
    changed
}

/// The DoF passes' GPU times from the last measured frame ([`pass_costs::cost_ui`]).
fn cost_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let current = state.look().dof.clone();
    let stale = state.profiling.measured.as_ref().is_some_and(|m| m.look.dof != current || m.view != state.view);
    let passes: Vec<(&str, &str)> = PASS_LABELS.into_iter().zip(PASS_HELP).collect();
    let costs = PassCosts {
        effect: "DoF",
        passes: &passes,
        enabled: current.enabled,
        stale,
        did_not_run: "DoF did not run in the measured frame (a view without it).",
    };
    pass_costs::cost_ui(ui, &mut state.profiling, &costs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ceil_rounds_up_to_1_2_5() {
        assert_eq!(nice_ceil(7.3), 10.0);
        assert_eq!(nice_ceil(10.0), 10.0);
        assert_eq!(nice_ceil(12.0), 20.0);
        assert_eq!(nice_ceil(42.0), 50.0);
        assert_eq!(nice_ceil(0.0), 0.1);
    }

    #[test]
    fn dragging_handles_never_makes_an_invalid_look() {
        let mut dof = DofSettings::default();
        // The max-blur line dragged in front of the no-blur line stops just past it.
        drag_handle(&mut dof, DofHandle::MaxBlur, 0.0);
        assert!(dof.max_blur_range_m > dof.no_blur_range_m);
        assert!(LookValid::ok(&dof));
        // The no-blur line dragged past the max-blur line stops just before it.
        let mut dof = DofSettings::default();
        drag_handle(&mut dof, DofHandle::NoBlur, 1e6);
        assert!(dof.max_blur_range_m > dof.no_blur_range_m);
        assert!(LookValid::ok(&dof));
        // In front of the focus: no negative range.
        drag_handle(&mut dof, DofHandle::NoBlur, 0.0);
        assert_eq!(dof.no_blur_range_m, 0.0);
        // The focal line moves the ranges' lines along with it.
        let mut dof = DofSettings::default();
        drag_handle(&mut dof, DofHandle::Focal, 10.0);
        assert_eq!(dof.focal_depth_m, 10.0);
        assert_eq!(handle_depth(DofHandle::NoBlur, &dof), 10.0 + dof.no_blur_range_m);
        // Near pair likewise.
        dof.near_enabled = true;
        drag_handle(&mut dof, DofHandle::NearMaxBlur, 9.99);
        assert!(dof.near_max_blur_range_m > dof.near_no_blur_range_m);
        drag_handle(&mut dof, DofHandle::NearNoBlur, -100.0);
        assert!(dof.near_max_blur_range_m > dof.near_no_blur_range_m);
        assert!(LookValid::ok(&dof));
    }

    #[test]
    fn slider_edits_keep_the_pairs_valid() {
        let before = DofSettings::default();
        let mut dof = before.clone();
        dof.no_blur_range_m = 100.0; // past max-blur (40)
        assert!(keep_valid(&mut dof));
        assert_eq!(dof.no_blur_range_m, 100.0, "the edited value stays");
        assert!(dof.max_blur_range_m > 100.0, "max-blur is pushed along");
        let mut dof = before.clone();
        dof.max_blur_range_m = 1.0; // in front of no-blur (4)
        assert!(keep_valid(&mut dof));
        assert!(dof.max_blur_range_m > dof.no_blur_range_m);
        assert!(LookValid::ok(&dof));
    }

    struct LookValid;
    impl LookValid {
        fn ok(dof: &DofSettings) -> bool {
            let look = lookdev_renderer::LookSettings { dof: dof.clone(), ..Default::default() };
            look.validate().is_empty()
        }
    }
}
