//! The GPU timing panel: per-pass times from the renderer's timestamp queries. Reading the
//! timestamps back blocks until the GPU is done, so frames are measured only when asked
//! ("Measure now"), every N rendered frames, or once after each finished change ("Re-measure
//! after changes", on by default; shared with the SSAO panel's cost readout), never every
//! frame by default.

use crate::state::EditorState;

pub fn timing_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let profiling = &mut state.profiling;
    if !profiling.available {
        ui.weak("This graphics adapter has no GPU timestamp queries, so passes cannot be timed.");
        return false;
    }
    ui.horizontal(|ui| {
        if ui
            .button("Measure now")
            .on_hover_text("Render one frame with GPU timestamps and show its pass times")
            .clicked()
        {
            profiling.measure_now = true;
            changed = true;
        }
        ui.checkbox(&mut profiling.continuous, "Every")
            .on_hover_text("Measure every N-th rendered frame (reading timestamps back stalls the CPU for a moment)");
        ui.add_enabled(
            profiling.continuous,
            egui::DragValue::new(&mut profiling.every_n_frames).range(1..=600).suffix(" frames"),
        )
        .on_hover_text("How many rendered frames between measurements");
    });
    ui.checkbox(&mut profiling.auto, "Re-measure after changes")
        .on_hover_text("Measure one frame after each finished edit of the look, the view or the viewport size");

    if profiling.last.is_empty() {
        ui.weak("No frame measured yet.");
        return changed;
    }
    let total: f64 = profiling.last.iter().map(|t| t.ms).sum();
    let widest = profiling.last.iter().map(|t| t.ms).fold(0.0, f64::max).max(1e-6);
    egui::Grid::new("pass times").num_columns(3).striped(true).show(ui, |ui| {
        for pass in &profiling.last {
            ui.label(pass.label);
            ui.monospace(format!("{:>8.3} ms", pass.ms));
            ui.add(egui::ProgressBar::new((pass.ms / widest) as f32).desired_width(80.0));
            ui.end_row();
        }
        ui.strong("total");
        ui.monospace(format!("{total:>8.3} ms"));
        ui.end_row();
    });
    if let Some(frame) = profiling.last_frame {
        ui.weak(format!("measured on rendered frame {frame} of {}", state.frames_rendered));
    }
    changed
}
