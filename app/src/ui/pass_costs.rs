//! One effect's GPU cost readout, shared by the SSAO and DoF panels: each of the effect's
//! timed passes (the renderer's label constants, e.g. `SsaoPass::LABELS`) as a bar of its
//! share of the effect's total with its time written in it ("0.123 ms", or "—" until
//! measured), the total, the effect's share of the frame, whether the figures predate the
//! last change, and the measurement controls over the editor's shared [`Profiling`].

use lookdev_renderer::PassTime;

use crate::state::Profiling;

/// What is shown until a pass has been measured.
pub const NOT_MEASURED: &str = "—";

/// One effect's readout.
pub struct PassCosts<'a> {
    /// "SSAO", "DoF": in the headings and notes.
    pub effect: &'a str,
    /// The timed passes, in frame order, with what each does (its tooltip).
    pub passes: &'a [(&'static str, &'static str)],
    /// Whether the effect is on in the current look.
    pub enabled: bool,
    /// Whether the measured frame's look or view differ from the current ones (for this effect).
    pub stale: bool,
    /// Said when the effect is on but none of its passes ran in the measured frame.
    pub did_not_run: &'a str,
}

/// The summed time of each pass `label` in `timings` (a pass may run more than once).
pub fn pass_times(timings: &[PassTime], labels: impl Iterator<Item = &'static str>) -> Vec<Option<f64>> {
    labels.map(|label| timings.iter().filter(|t| t.label == label).map(|t| t.ms).reduce(|a, b| a + b)).collect()
}

/// Draw the readout; true when the user asked for a measurement.
pub fn cost_ui(ui: &mut egui::Ui, profiling: &mut Profiling, costs: &PassCosts) -> bool {
    let effect = costs.effect;
    ui.separator();
    ui.strong("GPU cost");
    if !profiling.available {
        ui.weak(format!("This graphics adapter has no GPU timestamp queries, so the {effect} passes cannot be timed."));
        return false;
    }
    let times = pass_times(&profiling.last, costs.passes.iter().map(|(label, _)| *label));
    let measured_any = times.iter().any(Option::is_some);
    let total: f64 = times.iter().flatten().sum();
    let frame_total: f64 = profiling.last.iter().map(|t| t.ms).sum();

    let text = |t: Option<f64>| t.map_or_else(|| NOT_MEASURED.to_string(), |t| format!("{t:.3} ms"));
    let bar = |ui: &mut egui::Ui, fraction: f32, t: Option<f64>| {
        ui.add(egui::ProgressBar::new(fraction).desired_width(170.0).text(text(t)).corner_radius(2.0))
    };
    egui::Grid::new(("pass costs", effect)).num_columns(2).striped(true).show(ui, |ui| {
        for (&(label, help), &t) in costs.passes.iter().zip(&times) {
            ui.label(label).on_hover_text(help);
            let share = t.map_or(0.0, |t| (t / total.max(1e-9)) as f32);
            bar(ui, share, t).on_hover_text(format!("{help}; {:.0} % of the {effect} passes", share * 100.0));
            ui.end_row();
        }
        ui.strong(format!("{effect} total"));
        bar(ui, if measured_any { 1.0 } else { 0.0 }, measured_any.then_some(total));
        ui.end_row();
    });

    // One line in every case, so the panel does not jump while a measurement is pending.
    let note = if profiling.measured.is_none() {
        "Not measured yet.".to_string()
    } else if !measured_any {
        if costs.enabled { costs.did_not_run.to_string() } else { format!("{effect} is off: none of its passes run.") }
    } else if costs.stale {
        format!("Measured before the last {effect} or view change.")
    } else {
        let share = if frame_total > 0.0 { 100.0 * total / frame_total } else { 0.0 };
        format!("{share:.0} % of the frame's {frame_total:.2} ms on the GPU")
    };
    ui.weak(note);

    let mut measure = false;
    ui.horizontal(|ui| {
        if ui
            .button(format!("Measure {effect}"))
            .on_hover_text(format!("Render one frame with GPU timestamps and show the {effect} passes' times"))
            .clicked()
        {
            profiling.measure_now = true;
            measure = true;
        }
        ui.checkbox(&mut profiling.auto, "Re-measure after changes").on_hover_text(
            "Measure one frame after each finished edit of the look, the view or the viewport size (reading timestamps back stalls the CPU for a moment)",
        );
    });
    measure
}
