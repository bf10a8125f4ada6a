//! The view panel: which debug view the viewport shows (final image, G-buffer channels,
//! light-overlap heatmap, shadows, ...) with a line on what it shows, the render scale and
//! the interactive scale, and the heatmap's light budget.

use lookdev_renderer::DebugView;
use lookdev_renderer::settings::HeatmapSettings;

use crate::state::{EditorState, RenderScale};
use crate::ui::{commit_look, section_header, uint_slider};

pub fn view_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    egui::ComboBox::from_label("Debug view")
        .selected_text(state.view.name())
        .show_ui(ui, |ui| {
            for view in DebugView::ALL {
                changed |=
                    ui.selectable_value(&mut state.view, view, view.name()).on_hover_text(view.description()).changed();
            }
        })
        .response
        .on_hover_text("What the viewport shows; the names are the command line's --view names");
    ui.weak(state.view.description());

    ui.separator();
    let before = state.scale;
    let scale = &mut state.scale;
    ui.add(
        egui::Slider::new(&mut scale.scale, RenderScale::MIN..=RenderScale::MAX)
            .text("Render scale")
            .custom_formatter(|v, _| format!("{:.0} %", v * 100.0)),
    )
    .on_hover_text("The viewport renders at this fraction of its size in pixels (25 to 100 %), then scales up; not saved in the look");
    ui.horizontal(|ui| {
        ui.checkbox(&mut scale.interactive_on, "While dragging")
            .on_hover_text("Render at a lower scale while a slider or the camera is dragged, and at the render scale when the gesture ends");
        ui.add_enabled(
            scale.interactive_on,
            egui::Slider::new(&mut scale.interactive, RenderScale::MIN..=RenderScale::MAX)
                .custom_formatter(|v, _| format!("{:.0} %", v * 100.0)),
        )
        .on_hover_text("The scale used while dragging (25 to 100 %)");
    });
    changed |= state.scale != before;

    ui.separator();
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Heatmap", "Reset the heatmap settings to their defaults") {
        look.heatmap = HeatmapSettings::default();
        step = Some("Reset heatmap");
    }
    uint_slider(ui, &mut look.heatmap.budget, &HeatmapSettings::BUDGET);
    changed |= commit_look(state, look, step);
    if state.view != DebugView::Heatmap {
        ui.weak("Shown in the heatmap view.");
    }
    changed
}
