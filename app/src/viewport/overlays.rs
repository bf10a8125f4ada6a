//! What the viewport paints over the picture: the selected light's volume outline, the
//! camera path gizmo, the LOCK LIVE badge and the heatmap legend's numbers, all through a
//! projector from world space to the picture's rect.

use egui::{Align2, Color32, FontId, Pos2, Rect, Vec2};
use lookdev_renderer::Camera;

use super::Viewport;
use crate::state::EditorState;

/// The heatmap legend's geometry in output pixels (debug_view.wgsl draws it: `budget + 1`
/// cells of this size, this far from the left and bottom edges).
const LEGEND_CELL_PX: f32 = 18.0;
const LEGEND_MARGIN_PX: f32 = 8.0;

/// Where a world point lands in `rect` through `camera` (None behind the camera).
pub(super) fn screen_projector(rect: Rect, camera: &Camera) -> impl Fn(glam::Vec3) -> Option<Pos2> {
    let clip_from_world = camera.clip_from_view(rect.width() / rect.height().max(1.0)) * camera.view_from_world();
    move |p: glam::Vec3| {
        let c = clip_from_world * p.extend(1.0);
        (c.w > 1e-4).then(|| {
            let ndc = c.truncate() / c.w;
            Pos2::new(
                rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
            )
        })
    }
}

/// The selected light's volume (the Scene tab's selection) drawn over the picture: the
/// sphere of a point light as three great circles, the cone of a spot light as its base
/// circle and four edges from the apex, out to its range.
pub(super) fn light_volume_outline(painter: &egui::Painter, rect: Rect, state: &EditorState) {
    let Some(light) = state.selected_light.and_then(|i| state.scene.lights.get(i)) else { return };
    let project = screen_projector(rect, state.camera());
    let stroke = egui::Stroke::new(1.5, Color32::from_rgb(255, 220, 90));
    let polyline = |points: &[glam::Vec3]| {
        for pair in points.windows(2) {
            if let (Some(a), Some(b)) = (project(pair[0]), project(pair[1])) {
                painter.line_segment([a, b], stroke);
            }
        }
    };
    let circle = |center: glam::Vec3, u: glam::Vec3, v: glam::Vec3, radius: f32| -> Vec<glam::Vec3> {
        (0..=48)
            .map(|i| {
                let a = i as f32 / 48.0 * std::f32::consts::TAU;
                center + (u * a.cos() + v * a.sin()) * radius
            })
            .collect()
    };
    let range = light.range_m;
    match light.kind {
        lookdev_renderer::scene::LocalLightKind::Point => {
            for (u, v) in
                [(glam::Vec3::X, glam::Vec3::Y), (glam::Vec3::Y, glam::Vec3::Z), (glam::Vec3::Z, glam::Vec3::X)]
            {
                polyline(&circle(light.position, u, v, range));
            }
        }
        lookdev_renderer::scene::LocalLightKind::Spot { outer_cone_rad, .. } => {
            let dir = light.direction.normalize_or(glam::Vec3::NEG_Y);
            let helper = if dir.y.abs() > 0.9 { glam::Vec3::X } else { glam::Vec3::Y };
            let u = helper.cross(dir).normalize();
            let v = dir.cross(u);
            let base = light.position + dir * range * outer_cone_rad.cos();
            let radius = range * outer_cone_rad.sin();
            let rim = circle(base, u, v, radius);
            polyline(&rim);
            for i in [0, 12, 24, 36] {
                polyline(&[light.position, rim[i]]);
            }
        }
    }
    if let Some(at) = project(light.position) {
        painter.circle_filled(at, 3.0, stroke.color);
        painter.text(
            at + Vec2::new(6.0, -6.0),
            Align2::LEFT_BOTTOM,
            &light.name,
            egui::FontId::proportional(12.0),
            stroke.color,
        );
    }
}

/// The shot's camera path drawn over the viewport while looking through the free camera:
/// the path as a line, each key as a ring, the playhead's position as a dot.
pub(super) fn camera_path_gizmo(painter: &egui::Painter, rect: Rect, state: &EditorState) {
    let shot = state.session.shot();
    if shot.camera.keys.is_empty() {
        return;
    }
    let project = screen_projector(rect, state.camera());
    let path_color = Color32::from_rgb(120, 200, 255);
    let samples = 96;
    let mut previous: Option<Pos2> = None;
    for i in 0..=samples {
        let t = shot.duration_s * i as f32 / samples as f32;
        let point = shot.camera_at(t).and_then(|c| project(c.eye));
        if let (Some(a), Some(b)) = (previous, point) {
            painter.line_segment([a, b], egui::Stroke::new(2.0, path_color));
        }
        previous = point;
    }
    for key in &shot.camera.keys {
        if let Some(p) = project(glam::Vec3::from(key.position)) {
            painter.circle_stroke(p, 5.0, egui::Stroke::new(2.0, Color32::from_rgb(255, 200, 60)));
        }
    }
    if let Some(p) = shot.camera_at(state.shot_time_s()).and_then(|c| project(c.eye)) {
        painter.circle_filled(p, 4.0, Color32::from_rgb(255, 90, 70));
    }
}

impl Viewport {
    /// The LOCK LIVE badge at the top centre and a marker on the pinned point.
    pub(super) fn lock_live_badge(&self, painter: &egui::Painter, rect: Rect, state: &EditorState) {
        let text = format!("LOCK LIVE · focus {:.2} m · X1+MMB or Shift+L to stop", state.look().dof.focal_depth_m);
        let font = FontId::proportional(13.0);
        let galley = painter.layout_no_wrap(text, font, Color32::BLACK);
        let center = Pos2::new(rect.center().x, rect.top() + 46.0);
        let badge = Rect::from_center_size(center, galley.size() + Vec2::new(16.0, 6.0));
        painter.rect_filled(badge, 4.0, Color32::from_rgb(255, 170, 40));
        painter.galley(badge.min + Vec2::new(8.0, 3.0), galley, Color32::BLACK);
        if let Some(pin) = state.focus.pin {
            let p = rect.min + Vec2::new(pin[0], pin[1]) * rect.size();
            let stroke = egui::Stroke::new(1.5, Color32::from_rgb(255, 170, 40));
            painter.circle_stroke(p, 7.0, stroke);
            painter.line_segment([p - Vec2::X * 11.0, p - Vec2::X * 4.0], stroke);
            painter.line_segment([p + Vec2::X * 4.0, p + Vec2::X * 11.0], stroke);
            painter.line_segment([p - Vec2::Y * 11.0, p - Vec2::Y * 4.0], stroke);
            painter.line_segment([p + Vec2::Y * 4.0, p + Vec2::Y * 11.0], stroke);
        }
    }

    /// Numbers under the legend the renderer draws in the heatmap view: one per light count,
    /// the last cell meaning "budget or more". Labels thin out when cells are too narrow.
    pub(super) fn heatmap_legend(&self, painter: &egui::Painter, rect: Rect, budget: u32) {
        let Some(rendered) = self.rendered else {
            return;
        };
        // The picture is stretched over `rect`: output pixels to points.
        let scale = Vec2::new(rect.width() / rendered.size.0 as f32, rect.height() / rendered.size.1 as f32);
        let cell = LEGEND_CELL_PX * scale.x;
        let text_w = 7.0 * (budget.to_string().len() as f32 + 1.0);
        let every = ((text_w / cell.max(1e-3)).ceil() as u32).max(1);
        let top = rect.bottom() - (LEGEND_MARGIN_PX + LEGEND_CELL_PX) * scale.y - 2.0;
        for i in 0..=budget {
            let last = i == budget;
            // Every `every`-th count, and never one crowding the last label.
            if !last && (i % every != 0 || budget - i < every) {
                continue;
            }
            let text = if last { format!("{budget}+") } else { i.to_string() };
            let x = rect.left() + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (i as f32 + 0.5)) * scale.x;
            overlay_text(painter, Pos2::new(x, top), Align2::CENTER_BOTTOM, &text);
        }
        let caption_x = rect.left() + (LEGEND_MARGIN_PX + LEGEND_CELL_PX * (budget as f32 + 1.0)) * scale.x + 8.0;
        overlay_text(
            painter,
            Pos2::new(caption_x, rect.bottom() - (LEGEND_MARGIN_PX + LEGEND_CELL_PX * 0.5) * scale.y),
            Align2::LEFT_CENTER,
            "lights per pixel",
        );
    }
}

/// Text with a dark shadow, readable over any picture.
pub(super) fn overlay_text(painter: &egui::Painter, pos: Pos2, align: Align2, text: &str) {
    let font = FontId::proportional(12.0);
    painter.text(pos + Vec2::new(1.0, 1.0), align, text, font.clone(), Color32::from_black_alpha(200));
    painter.text(pos, align, text, font, Color32::from_gray(235));
}
