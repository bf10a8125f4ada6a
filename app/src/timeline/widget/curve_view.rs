//! Below the rows: the curve view of the selected parameter track (keys draggable in time
//! and value, smooth keys' tangents) and the inspector of the selected key.

use egui::Color32;
use egui_plot::{Line, Plot, PlotBounds, PlotPoint, PlotPoints, Points};

use super::{PLAYHEAD_COLOR, ShotEdit, snap_to_frame};
use crate::state::EditorState;
use crate::timeline::curve::{self, Interpolation};
use crate::timeline::edit::{self, TrackRef};
use crate::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::{ParamDesc, ParamValue};

/// Colours of the curve view's tracks, in order.
const CURVE_COLORS: [Color32; 4] = [
    Color32::from_rgb(120, 190, 255),
    Color32::from_rgb(255, 160, 90),
    Color32::from_rgb(140, 230, 140),
    Color32::from_rgb(230, 130, 230),
];

/// The curve view: the selected parameter tracks (those with a selected key; else the first
/// track) over time, their keys (drag them in time and value) and the tangents of smooth
/// keys, one colour per track.
pub(super) fn curve_view_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let shot = state.session.shot().clone();
    let tracks = shown_tracks(state, &shot);
    if tracks.is_empty() {
        ui.weak("Key a parameter (its key button, or auto-key) to see its curve here.");
        return;
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("Curves:");
        for (i, track) in tracks.iter().enumerate() {
            let unit = if track.param.unit.is_empty() { String::new() } else { format!(" ({})", track.param.unit) };
            ui.colored_label(CURVE_COLORS[i], format!("{}{unit}", track.path));
        }
    });
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for k in tracks.iter().flat_map(|t| &t.keys) {
        lo = lo.min(k.value);
        hi = hi.max(k.value);
    }
    let pad = ((hi - lo) * 0.15).max(0.05 * hi.abs().max(1.0));
    let playhead = state.shot_time_s();
    // As tall as the panel has room for, within reason (the panel scrolls below that).
    let height = (ui.available_height() - 8.0).clamp(90.0, 240.0);
    let response = Plot::new("timeline curves")
        .height(height)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label("s")
        .show(ui, |pui| {
            pui.set_plot_bounds(PlotBounds::from_min_max(
                [-0.1, f64::from(lo - pad)],
                [f64::from(shot.duration_s) + 0.1, f64::from(hi + pad)],
            ));
            for (ti, track) in tracks.iter().enumerate() {
                plot_track(pui, track, CURVE_COLORS[ti], shot.duration_s);
            }
            pui.vline(egui_plot::VLine::new("playhead", f64::from(playhead)).color(PLAYHEAD_COLOR));
        });
    drag_curve_key(ui, state, &response, &tracks, &shot);
}

/// A parameter track the curve view shows.
struct CurveTrack {
    /// The look parameter's path.
    path: String,
    keys: Vec<curve::ScalarKey>,
    param: ParamDesc,
}

/// The tracks with a selected key (sorted by path), else the shot's first track; as many as
/// there are curve colours.
fn shown_tracks(state: &EditorState, shot: &Shot) -> Vec<CurveTrack> {
    let mut paths: Vec<String> = state
        .timeline
        .selection
        .iter()
        .filter_map(|k| match &k.track {
            TrackRef::Param(p) => Some(p.clone()),
            TrackRef::Camera => None,
        })
        .collect();
    paths.sort();
    paths.dedup();
    if paths.is_empty()
        && let Some(first) = shot.tracks.first()
    {
        paths.push(first.path.clone());
    }
    paths
        .into_iter()
        .filter_map(|path| {
            let keys = shot.track(&path)?.keys.clone();
            let param = *LookSettings::param(&path)?;
            Some(CurveTrack { path, keys, param })
        })
        .take(CURVE_COLORS.len())
        .collect()
}

/// One track in the plot: its curve sampled at 240 times over the shot, the tangents of its
/// smooth keys, and its keys as points.
fn plot_track(pui: &mut egui_plot::PlotUi, track: &CurveTrack, color: Color32, duration_s: f32) {
    let (path, keys) = (&track.path, &track.keys);
    let line: Vec<[f64; 2]> = (0..=240)
        .map(|i| {
            let t = duration_s * i as f32 / 240.0;
            [f64::from(t), f64::from(curve::sample_scalar(keys, t).unwrap_or_default())]
        })
        .collect();
    pui.line(Line::new(path.clone(), PlotPoints::from(line)).color(color).width(2.0));
    for (i, k) in keys.iter().enumerate().filter(|(_, k)| k.interpolation == Interpolation::Smooth) {
        let (m_in, m_out) = curve::key_tangents(keys, i);
        let h = f64::from(duration_s) * 0.04;
        let (t, v) = (f64::from(k.time_s), f64::from(k.value));
        let tangent = vec![[t - h, v - h * f64::from(m_in)], [t, v], [t + h, v + h * f64::from(m_out)]];
        pui.line(
            Line::new(format!("{path} tangent {i}"), PlotPoints::from(tangent))
                .color(Color32::from_gray(150))
                .width(1.0),
        );
    }
    let pts: Vec<[f64; 2]> = keys.iter().map(|k| [f64::from(k.time_s), f64::from(k.value)]).collect();
    pui.points(Points::new(format!("{path} keys"), PlotPoints::from(pts)).radius(5.0).color(color));
}

/// Dragging a key in the curve view: grabbed within 10 points of where the button went
/// down, moved in time (snapped to frames) and value (clamped to the parameter's range),
/// one undo step per drag.
fn drag_curve_key(
    ui: &egui::Ui,
    state: &mut EditorState,
    response: &egui_plot::PlotResponse<()>,
    tracks: &[CurveTrack],
    shot: &Shot,
) {
    let plot = &response.response;
    let transform = response.transform;
    if plot.drag_started()
        && let Some(p) = ui.input(|i| i.pointer.press_origin())
    {
        let screen = |time_s: f32, value: f32| {
            transform.position_from_point(&PlotPoint::new(f64::from(time_s), f64::from(value)))
        };
        let nearest = tracks
            .iter()
            .flat_map(|t| t.keys.iter().enumerate().map(move |(ki, k)| (t, ki, screen(k.time_s, k.value).distance(p))))
            .filter(|&(_, _, d)| d <= 10.0)
            .min_by(|a, b| a.2.total_cmp(&b.2));
        state.timeline.curve_drag = nearest.map(|(t, ki, _)| (t.path.clone(), ki));
        state.session.end_gesture();
    }
    if let Some((path, i)) = state.timeline.curve_drag.clone()
        && plot.dragged()
        && let Some(p) = plot.interact_pointer_pos()
        && let Some(track) = tracks.iter().find(|t| t.path == path)
    {
        let v = transform.value_from_position(p);
        let t = snap_to_frame(v.x as f32, shot.frame_rate, shot.duration_s);
        let value = track.param.clamp(&ParamValue::Float(v.y as f32)).as_f32().unwrap_or_default();
        state.session.edit("Move key", |doc| {
            if let Some(track) = doc.shot.tracks.iter_mut().find(|tr| tr.path == path)
                && let Some(k) = track.keys.get_mut(i)
            {
                k.time_s = t;
                k.value = value;
            }
            doc.shot.normalize();
        });
        state.sync_shown();
    }
    if plot.drag_stopped() {
        state.timeline.curve_drag = None;
        state.session.end_gesture();
    }
}

/// The selected key's fields: time, interpolation, and its value and tangents (a parameter
/// key) or position, field of view and roll (a camera key). Each edit is one undo step.
pub(super) fn key_inspector_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    ui.strong("Key");
    let [key] = state.timeline.selection.as_slice() else {
        ui.weak(if state.timeline.selection.is_empty() {
            "Select a key to edit it here."
        } else {
            "Several keys are selected."
        });
        return;
    };
    let key = key.clone();
    let shot = state.session.shot().clone();
    let Some(mut time) = edit::key_time(&shot, &key) else { return };
    ui.label(key.track.label());
    let mut edited: Option<ShotEdit> = None;
    let mut new_time = None;
    egui::Grid::new("timeline key inspector").num_columns(2).show(ui, |ui| {
        ui.label("Time");
        if ui
            .add(egui::DragValue::new(&mut time).range(0.0..=shot.duration_s).speed(1.0 / shot.frame_rate).suffix(" s"))
            .changed()
        {
            new_time = Some(snap_to_frame(time, shot.frame_rate, shot.duration_s));
        }
        ui.end_row();
        edited = match &key.track {
            TrackRef::Param(path) => param_key_rows(ui, &shot, path, key.index),
            TrackRef::Camera => camera_key_rows(ui, &shot, key.index),
        };
        ui.label("");
        let current = edit::key_interpolation(&shot, &key).unwrap_or_default();
        egui::ComboBox::new("inspector interpolation", "Interpolation").selected_text(current.label()).show_ui(
            ui,
            |ui| {
                for interp in Interpolation::ALL {
                    if ui.selectable_label(current == interp, interp.label()).clicked() {
                        let k = key.clone();
                        edited = Some(Box::new(move |s| edit::set_interpolation(s, &[k], interp)));
                    }
                }
            },
        );
        ui.end_row();
    });
    if let Some(t) = new_time {
        let mut moved = Vec::new();
        state.session.edit_shot("Edit key", |s| moved = edit::set_key_times(s, &[(key.clone(), t)]));
        state.timeline.selection = moved;
    }
    if let Some(change) = edited {
        state.session.edit_shot("Edit key", change);
    }
    state.sync_shown();
}

/// The inspector's rows for a key of a look parameter's track: its value (in the
/// parameter's unit and range) and its tangents. Returns the edit, if one was made.
fn param_key_rows(ui: &mut egui::Ui, shot: &Shot, path: &str, index: usize) -> Option<ShotEdit> {
    let mut edited: Option<ShotEdit> = None;
    let k = shot.track(path).and_then(|t| t.keys.get(index)).copied()?;
    let param = LookSettings::param(path);
    ui.label("Value");
    let mut v = k.value;
    let (lo, hi) = match param.map(|p| p.kind) {
        Some(lookdev_renderer::settings::ParamKind::Float { min, max, .. }) => (min, max),
        _ => (f32::MIN, f32::MAX),
    };
    let unit = param.map(|p| p.unit).unwrap_or("");
    if ui
        .add(
            egui::DragValue::new(&mut v)
                .range(lo..=hi)
                .speed(((hi - lo) / 1000.0).min(0.05))
                .suffix(format!(" {unit}")),
        )
        .changed()
    {
        let (path, index) = (path.to_owned(), index);
        edited = Some(Box::new(move |s| {
            if let Some(k) = s.tracks.iter_mut().find(|t| t.path == path).and_then(|t| t.keys.get_mut(index)) {
                k.value = v;
            }
        }));
    }
    ui.end_row();
    ui.label("Tangents");
    let mut explicit = k.tangents.is_some();
    let (mut m_in, mut m_out) = k
        .tangents
        .unwrap_or_else(|| curve::key_tangents(&shot.track(path).map(|t| t.keys.clone()).unwrap_or_default(), index));
    ui.horizontal(|ui| {
        let c = ui
            .checkbox(&mut explicit, "explicit")
            .on_hover_text("Off: automatic, clamped so the curve never overshoots its keys");
        let a = ui.add_enabled(explicit, egui::DragValue::new(&mut m_in).speed(0.01).prefix("in "));
        let b = ui.add_enabled(explicit, egui::DragValue::new(&mut m_out).speed(0.01).prefix("out "));
        if c.changed() || a.changed() || b.changed() {
            let (path, index) = (path.to_owned(), index);
            let tangents = explicit.then_some((m_in, m_out));
            edited = Some(Box::new(move |s| {
                if let Some(k) = s.tracks.iter_mut().find(|t| t.path == path).and_then(|t| t.keys.get_mut(index)) {
                    k.tangents = tangents;
                }
            }));
        }
    });
    ui.end_row();
    edited
}

/// The inspector's rows for a camera key: position, vertical field of view and roll.
/// Returns the edit, if one was made.
fn camera_key_rows(ui: &mut egui::Ui, shot: &Shot, index: usize) -> Option<ShotEdit> {
    let mut edited: Option<ShotEdit> = None;
    let k = shot.camera.keys.get(index).copied()?;
    ui.label("Position (m)");
    let mut p = k.position;
    ui.horizontal(|ui| {
        let mut changed = false;
        for (c, name) in p.iter_mut().zip(["x ", "y ", "z "]) {
            changed |= ui.add(egui::DragValue::new(c).speed(0.01).prefix(name)).changed();
        }
        if changed {
            edited = Some(Box::new(move |s| {
                if let Some(k) = s.camera.keys.get_mut(index) {
                    k.position = p;
                }
            }));
        }
    });
    ui.end_row();
    ui.label("Field of view");
    let mut fov = k.fov_y_deg;
    if ui.add(egui::DragValue::new(&mut fov).range(1.0..=170.0).speed(0.1).suffix("°")).changed() {
        edited = Some(Box::new(move |s| {
            if let Some(k) = s.camera.keys.get_mut(index) {
                k.fov_y_deg = fov;
            }
        }));
    }
    ui.end_row();
    ui.label("Roll");
    let mut roll = crate::timeline::shot::roll_deg(k.quat());
    if ui
        .add(egui::DragValue::new(&mut roll).range(-180.0..=180.0).speed(0.2).suffix("°"))
        .on_hover_text("Rotation around the view axis; 0 keeps the horizon level")
        .changed()
    {
        edited = Some(Box::new(move |s| {
            if let Some(k) = s.camera.keys.get_mut(index) {
                k.orientation = crate::timeline::shot::with_roll(k.quat(), roll).to_array();
            }
        }));
    }
    ui.end_row();
    edited
}
