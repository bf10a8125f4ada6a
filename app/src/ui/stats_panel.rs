//! The Stats tab: the viewport's recent frame times as a rolling plot (wall clock from the
//! start of rendering to new pixels, so it includes the GPU), the last measured frame's
//! passes as bars of their share, every render target's GPU memory and their total, and how
//! many editor frames rendered something versus stayed idle (nothing redone when nothing
//! changed).

use egui_plot::{Line, Plot, PlotPoints};

use crate::state::EditorState;

/// The plot's accessible label (tests find it by this).
pub const PLOT_LABEL: &str = "frame times";

pub fn stats_ui(ui: &mut egui::Ui, state: &mut EditorState, target_memory: &[(&'static str, u64)]) -> bool {
    frames_ui(ui, state);
    ui.separator();
    let changed = passes_ui(ui, state);
    ui.separator();
    targets_ui(ui, state, target_memory);
    changed
}

/// How many editor frames rendered and idled, the last one's time and cause, and the recent
/// frame times as a plot with their median.
fn frames_ui(ui: &mut egui::Ui, state: &EditorState) {
    let stats = &state.stats;
    ui.strong("Frames");
    ui.label(format!(
        "{} rendered, {} idle of {} editor frames",
        state.frames_rendered, stats.idle_frames, stats.ui_frames
    ))
    .on_hover_text("The viewport renders only when something it shows changed; idle frames redraw nothing");
    match stats.recent.back() {
        Some(&(frame, ms, stage, scale)) => {
            let scale = if scale < 1.0 { format!(" at {:.0} % scale", scale * 100.0) } else { String::new() };
            ui.label(format!("last: frame {frame}, {ms:.1} ms, from {stage}{scale}"));
        }
        None => {
            ui.weak("Nothing rendered yet.");
        }
    }
    let points: PlotPoints = stats.recent.iter().map(|&(frame, ms, _, _)| [frame as f64, ms]).collect();
    let plot = Plot::new(PLOT_LABEL)
        .height(110.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .include_y(0.0)
        .x_axis_label("rendered frame")
        .y_axis_label("ms");
    let response = plot.show(ui, |plot| plot.line(Line::new("frame time", points))).response;
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, PLOT_LABEL));
    if !stats.recent.is_empty() {
        let mut times: Vec<f64> = stats.recent.iter().map(|r| r.1).collect();
        times.sort_by(f64::total_cmp);
        ui.weak(format!(
            "median {:.1} ms over the last {} rendered frames (wall clock, GPU included)",
            times[times.len() / 2],
            times.len()
        ));
    }
}

/// The last measured frame's passes, each with its share of the GPU frame, and Measure.
/// Returns whether Measure asked for a frame.
fn passes_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    ui.strong("Passes (last measured frame)");
    let profiling = &mut state.profiling;
    if profiling.last.is_empty() {
        ui.weak("Not measured yet.");
    } else {
        let total: f64 = profiling.last.iter().map(|t| t.ms).sum();
        egui::Grid::new("stats pass shares").num_columns(2).striped(true).show(ui, |ui| {
            for pass in &profiling.last {
                ui.label(pass.label);
                let share = (pass.ms / total.max(1e-9)) as f32;
                ui.add(egui::ProgressBar::new(share).desired_width(150.0).text(format!(
                    "{:.1} ms · {:.0} %",
                    pass.ms,
                    share * 100.0
                )));
                ui.end_row();
            }
            ui.strong("GPU frame");
            ui.strong(format!("{total:.1} ms"));
            ui.end_row();
        });
    }
    if profiling.available && ui.button("Measure").on_hover_text("Time the next frame's passes on the GPU").clicked() {
        profiling.measure_now = true;
        changed = true;
    }

    changed
}

/// The render targets' memory, one row each, and the scene's textures.
fn targets_ui(ui: &mut egui::Ui, state: &EditorState, target_memory: &[(&'static str, u64)]) {
    ui.strong("Render targets");
    let total: u64 = target_memory.iter().map(|(_, b)| b).sum();
    let mib = |bytes: u64| bytes as f64 / (1024.0 * 1024.0);
    egui::CollapsingHeader::new(format!("{:.1} MiB in {} targets", mib(total), target_memory.len()))
        .id_salt("stats targets")
        .show(ui, |ui| {
            egui::Grid::new("stats target memory").num_columns(2).striped(true).show(ui, |ui| {
                for (name, bytes) in target_memory {
                    ui.label(*name);
                    ui.monospace(format!("{:>7.2} MiB", mib(*bytes)));
                    ui.end_row();
                }
            });
        });
    ui.label(format!("scene textures {:.1} MiB (with mips)", mib(state.scene_texture_bytes)));
}
