//! The depth-of-field focus tools' read-backs: the picture fraction under the pointer, the
//! depth there for "lock once" and "lock live", and the depth histogram for the DoF panel's
//! plot (read only when the depth map can have changed).

use egui::Pos2;

use super::{Viewport, pixel_of_uv};
use crate::state::{DEPTH_HISTOGRAM_BINS, DepthHistogram, EditorState};

impl Viewport {
    /// Where `pos` (points) is on the picture, as a fraction of it; None off the picture or
    /// before the first frame.
    fn uv_at(&self, pos: Option<Pos2>) -> Option<[f32; 2]> {
        let rect = self.rect?;
        let pos = pos.filter(|p| rect.contains(*p))?;
        let uv = (pos - rect.min) / rect.size();
        Some([uv.x, uv.y])
    }

    /// Focal depth := the depth under `uv` of the last rendered frame (sky: unchanged).
    /// Returns the depth read.
    fn lock_at(&self, state: &mut EditorState, uv: [f32; 2]) -> Option<f32> {
        let rendered = self.rendered?;
        let (x, y) = pixel_of_uv(uv, rendered.size);
        match self.renderer.depth_at_pixel(x, y) {
            Ok(Some(depth)) => {
                state.set_focal_depth(depth);
                state.focus.last_lock = Some(format!("Locked focus at {depth:.2} m (pixel {x}, {y})."));
                Some(depth)
            }
            Ok(None) => {
                state.focus.last_lock = Some("Sky under the cursor: focus unchanged.".to_string());
                None
            }
            Err(e) => {
                log::warn!("cannot read the depth under the cursor: {e}");
                None
            }
        }
    }

    /// Lock once at `pos` (the cursor; the view's centre when it is off the picture). While
    /// lock live is on this also moves its pin there.
    pub(super) fn lock_once(&self, state: &mut EditorState, pos: Option<Pos2>) {
        let uv = self.uv_at(pos).unwrap_or([0.5, 0.5]);
        if state.focus.lock_live {
            state.focus.pin = Some(uv);
        }
        self.lock_at(state, uv);
    }

    /// Lock live on (pinned at `pos`, or the view's centre) or off.
    pub(super) fn toggle_lock_live(&mut self, state: &mut EditorState, pos: Option<Pos2>) {
        let focus = &mut state.focus;
        focus.lock_live = !focus.lock_live;
        if focus.lock_live {
            focus.pin = Some(self.uv_at(pos).unwrap_or([0.5, 0.5]));
            self.live_read = None;
        }
    }

    /// Lock live: once per rendered frame (or when the pin moved), focus on the depth under
    /// the pin. One texel is read back; the look changes only when the depth differs.
    pub(super) fn lock_live(&mut self, ui: &egui::Ui, state: &mut EditorState) {
        if !state.focus.lock_live {
            self.live_read = None;
            return;
        }
        let (Some(rendered), Some(pin)) = (self.rendered, state.focus.pin) else {
            return;
        };
        let pixel = pixel_of_uv(pin, rendered.size);
        let key = (state.frames_rendered, pixel);
        if self.live_read == Some(key) {
            return;
        }
        self.live_read = Some(key);
        let before = state.look().dof.focal_depth_m;
        self.lock_at(state, pin);
        if state.look().dof.focal_depth_m != before {
            // Render the new focus.
            ui.ctx().request_repaint();
        }
    }

    /// Read the depth histogram the DoF panel asked for, when the depth map or the range
    /// changed since the last one (a full read-back: never on frames that render nothing
    /// new, and at most four a second while a mouse button is held).
    pub(super) fn update_histogram(&mut self, ui: &egui::Ui, state: &mut EditorState) {
        let Some(range_m) = state.dof_plot.wanted_range_m.take() else {
            return;
        };
        let Some(rendered) = self.rendered else {
            return;
        };
        let current = state.dof_plot.histogram.as_ref().is_some_and(|h| {
            h.range_m == range_m
                && h.camera == *state.camera()
                && h.scene_revision == self.scene_revision
                && h.size == rendered.size
        });
        if current {
            return;
        }
        let (now, held) = ui.input(|i| (i.time, i.pointer.any_down()));
        if held && now - self.histogram_time < 0.25 {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(250));
            return;
        }
        self.histogram_time = now;
        match self.renderer.depth_histogram(DEPTH_HISTOGRAM_BINS, range_m) {
            Ok(counts) => {
                state.dof_plot.histogram = Some(DepthHistogram {
                    range_m,
                    counts,
                    camera: *state.camera(),
                    scene_revision: self.scene_revision,
                    size: rendered.size,
                });
                // The panel was drawn before this frame's histogram: show it.
                ui.ctx().request_repaint();
            }
            Err(e) => log::warn!("cannot read the depth histogram: {e}"),
        }
    }
}
