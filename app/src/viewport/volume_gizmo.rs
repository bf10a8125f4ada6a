//! The selected look volume in the viewport: its shape as a wireframe (a box's twelve edges,
//! a sphere's three great circles), its blend band fainter around it, and handles to move
//! it along each of its axes (the arrows) and to size it along each (the squares on its
//! faces; a sphere has one, its radius).
//!
//! A primary drag that starts on a handle moves or sizes the volume instead of the camera:
//! the pointer's travel is measured along the handle's axis as drawn on screen (pixels per
//! metre from projecting one metre of the axis at the handle), so the handle follows the
//! pointer. The whole drag is one undo step.

use egui::{Color32, Pos2, Rect, Stroke, Vec2};
use glam::Vec3;

use super::Viewport;
use super::overlays::screen_projector;
use crate::state::EditorState;
use crate::ui::volumes_panel::axes;
use crate::volumes::{LookVolume, Shape};

/// How near (points) to a handle a press grabs it.
pub const GRAB_POINTS: f32 = 9.0;

/// How far beyond the shape the move arrows reach, metres.
const ARROW_M: f32 = 0.45;

const AXIS_COLORS: [Color32; 3] =
    [Color32::from_rgb(235, 80, 80), Color32::from_rgb(110, 210, 90), Color32::from_rgb(90, 140, 255)];

/// What a handle does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandleKind {
    /// Move the volume along axis N.
    Move(usize),
    /// Size it along axis N (a sphere: its radius).
    Size(usize),
}

/// A handle: what it does, where it is and the world axis it drags along.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handle {
    pub kind: HandleKind,
    pub world: Vec3,
    pub axis: Vec3,
}

/// A handle drag in progress: the volume when it began, and the handle's axis on screen.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeDrag {
    pub index: usize,
    pub kind: HandleKind,
    pub origin: LookVolume,
    pub start: Pos2,
    /// The axis's direction on screen, and points per metre along it.
    pub screen_axis: Vec2,
    pub px_per_m: f32,
}

/// The shape's handles.
pub fn handles(shape: &Shape) -> Vec<Handle> {
    let (center, axes) = axes(shape);
    let mut list = Vec::new();
    for (i, (axis, size)) in axes.into_iter().enumerate() {
        list.push(Handle { kind: HandleKind::Move(i), world: center + axis * (size + ARROW_M), axis });
        if matches!(shape, Shape::Box { .. }) || i == 0 {
            list.push(Handle { kind: HandleKind::Size(i), world: center + axis * size, axis });
        }
    }
    list
}

/// The volume moved or sized by `metres` along the handle's axis.
pub fn dragged(origin: &LookVolume, kind: HandleKind, axis: Vec3, metres: f32) -> LookVolume {
    let mut volume = origin.clone();
    match (&mut volume.shape, kind) {
        (Shape::Box { center, .. } | Shape::Sphere { center, .. }, HandleKind::Move(_)) => {
            *center = (Vec3::from(*center) + axis * metres).to_array();
        }
        (Shape::Box { half_extents_m, .. }, HandleKind::Size(i)) => {
            half_extents_m[i] = (half_extents_m[i] + metres).max(0.05);
        }
        (Shape::Sphere { radius_m, .. }, HandleKind::Size(_)) => *radius_m = (*radius_m + metres).max(0.05),
    }
    volume
}

/// The shape's outline points, as line segments in world space, `grow_m` out from it.
fn outline(shape: &Shape, grow_m: f32) -> Vec<[Vec3; 2]> {
    let (c, axes) = axes(shape);
    match shape {
        Shape::Box { .. } => {
            let corner = |s: [f32; 3]| c + (0..3).map(|i| axes[i].0 * (axes[i].1 + grow_m) * s[i]).sum::<Vec3>();
            let mut edges = Vec::new();
            for a in 0..3 {
                let (b, d) = ((a + 1) % 3, (a + 2) % 3);
                for (sb, sd) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
                    let mut p = [0.0; 3];
                    let mut q = [0.0; 3];
                    (p[a], q[a], p[b], q[b], p[d], q[d]) = (-1.0, 1.0, sb, sb, sd, sd);
                    edges.push([corner(p), corner(q)]);
                }
            }
            edges
        }
        Shape::Sphere { .. } => {
            let r = axes[0].1 + grow_m;
            let mut edges = Vec::new();
            for (u, v) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
                let at = |i: usize| {
                    let a = i as f32 / 48.0 * std::f32::consts::TAU;
                    c + (u * a.cos() + v * a.sin()) * r
                };
                edges.extend((0..48).map(|i| [at(i), at(i + 1)]));
            }
            edges
        }
    }
}

/// Draw the selected volume: its shape, its blend band and its handles.
pub(super) fn draw_selected_volume(painter: &egui::Painter, rect: Rect, state: &EditorState) {
    let Some(volume) = state.volume() else { return };
    let project = screen_projector(rect, state.camera());
    let segments = |edges: Vec<[Vec3; 2]>, stroke: Stroke| {
        for [a, b] in edges {
            if let (Some(a), Some(b)) = (project(a), project(b)) {
                painter.line_segment([a, b], stroke);
            }
        }
    };
    let color = Color32::from_rgb(120, 220, 255);
    if volume.blend_distance_m > 0.0 {
        segments(outline(&volume.shape, volume.blend_distance_m), Stroke::new(1.0, color.gamma_multiply(0.35)));
    }
    segments(outline(&volume.shape, 0.0), Stroke::new(1.8, color));
    let center = project(volume.shape.center());
    for handle in handles(&volume.shape) {
        let Some(p) = project(handle.world) else { continue };
        match handle.kind {
            HandleKind::Move(i) => {
                if let Some(c) = center {
                    painter.line_segment([c, p], Stroke::new(2.0, AXIS_COLORS[i]));
                }
                painter.circle_filled(p, 6.0, AXIS_COLORS[i]);
            }
            HandleKind::Size(i) => {
                painter.rect_filled(Rect::from_center_size(p, Vec2::splat(10.0)), 1.0, AXIS_COLORS[i]);
                painter.rect_stroke(
                    Rect::from_center_size(p, Vec2::splat(10.0)),
                    1.0,
                    Stroke::new(1.0, Color32::BLACK),
                    egui::StrokeKind::Outside,
                );
            }
        }
    }
    if let Some(c) = center {
        painter.text(
            c + Vec2::new(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            &volume.name,
            egui::FontId::proportional(13.0),
            color,
        );
    }
}

impl Viewport {
    /// A primary drag on one of the selected volume's handles moves or sizes it. Returns
    /// whether the pointer belongs to the volume (so the camera does not move).
    pub(super) fn volume_gizmo_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        state: &mut EditorState,
    ) -> bool {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(press) = ui.input(|i| i.pointer.press_origin())
        {
            self.volume_drag = grab(response.rect, state, press);
            if self.volume_drag.is_some() {
                state.session.end_gesture();
            }
        }
        let Some(drag) = self.volume_drag.clone() else { return false };
        if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = ui.input(|i| i.pointer.interact_pos())
        {
            let travel = p - drag.start;
            let metres = travel.dot(drag.screen_axis) / drag.px_per_m;
            let axis = handles(&drag.origin.shape).iter().find(|h| h.kind == drag.kind).map_or(Vec3::X, |h| h.axis);
            let volume = dragged(&drag.origin, drag.kind, axis, metres);
            let verb = if matches!(drag.kind, HandleKind::Move(_)) { "Move" } else { "Size" };
            let name = format!("{verb} volume {}", drag.origin.name);
            state.session.edit_volumes(&name, |set| {
                if let Some(v) = set.volumes.get_mut(drag.index) {
                    *v = volume;
                }
            });
            state.sync_shown();
            ui.ctx().set_cursor_icon(egui::CursorIcon::Grabbing);
        }
        if response.drag_stopped() {
            self.volume_drag = None;
            state.session.end_gesture();
        }
        true
    }
}

/// The selected volume's handles and where they are drawn in the viewport's `rect`.
pub fn screen_handles(rect: Rect, state: &EditorState) -> Vec<(Handle, Pos2)> {
    let Some(volume) = state.volume() else { return Vec::new() };
    let project = screen_projector(rect, state.camera());
    handles(&volume.shape).into_iter().filter_map(|h| Some((h, project(h.world)?))).collect()
}

/// The handle of the selected volume under `press`, as a drag starting there.
fn grab(rect: Rect, state: &EditorState, press: Pos2) -> Option<VolumeDrag> {
    let index = state.selected_volume?;
    let volume = state.volume()?.clone();
    let project = screen_projector(rect, state.camera());
    let (handle, at) = screen_handles(rect, state)
        .into_iter()
        .filter(|(_, at)| at.distance(press) <= GRAB_POINTS)
        .min_by(|a, b| a.1.distance(press).total_cmp(&b.1.distance(press)))?;
    let one_metre = project(handle.world + handle.axis)?;
    let along = one_metre - at;
    let px_per_m = along.length();
    (px_per_m > 1.0).then(|| VolumeDrag {
        index,
        kind: handle.kind,
        origin: volume,
        start: press,
        screen_axis: along / px_per_m,
        px_per_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> LookVolume {
        LookVolume {
            name: "c".into(),
            shape: Shape::Box { center: [0.0; 3], half_extents_m: [1.0, 2.0, 3.0], rotation: [0.0, 0.0, 0.0, 1.0] },
            blend_distance_m: 0.5,
            weight: 1.0,
            priority: 0,
            overrides: Default::default(),
        }
    }

    #[test]
    fn a_box_has_three_arrows_and_three_size_handles_a_sphere_three_and_one() {
        let box_handles = handles(&cube().shape);
        assert_eq!(box_handles.len(), 6);
        let size_z = box_handles.iter().find(|h| h.kind == HandleKind::Size(2)).unwrap();
        assert_eq!(size_z.world, Vec3::new(0.0, 0.0, 3.0), "on the +z face");
        let sphere = Shape::Sphere { center: [1.0, 0.0, 0.0], radius_m: 2.0 };
        assert_eq!(handles(&sphere).len(), 4);
        assert_eq!(outline(&cube().shape, 0.0).len(), 12);
    }

    #[test]
    fn dragging_moves_along_the_axis_and_sizes_never_below_five_centimetres() {
        let moved = dragged(&cube(), HandleKind::Move(1), Vec3::Y, 0.75);
        assert_eq!(moved.shape.center(), Vec3::new(0.0, 0.75, 0.0));
        let Shape::Box { half_extents_m, .. } = dragged(&cube(), HandleKind::Size(0), Vec3::X, -5.0).shape else {
            unreachable!()
        };
        assert_eq!(half_extents_m, [0.05, 2.0, 3.0]);
    }
}
