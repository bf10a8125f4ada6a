//! The editor's panels: one file per panel, each a plain function over the state,
//! `fn x_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool` that returns whether it
//! changed anything that affects the picture. The panels know nothing of where they are
//! shown, so a later dockable layout can place them anywhere; [`PANELS`] lists them in
//! their default order.
//!
//! Every slider takes its range, unit and tooltip from the look settings' descriptors
//! (`lookdev_renderer::settings`), so the UI cannot drift from the file format.

pub mod compare_panel;
pub mod dof_panel;
pub mod file_ui;
pub mod lighting_panel;
pub mod scene_panel;
pub mod ssao_panel;
pub mod timing_panel;
pub mod tonemap_panel;
pub mod view_panel;

use lookdev_renderer::settings::{BoolParam, Float3Param, FloatParam, UIntParam};

use crate::state::EditorState;

/// A panel: its title and the function that draws it.
#[derive(Clone, Copy)]
pub struct Panel {
    pub title: &'static str,
    pub show: fn(&mut egui::Ui, &mut EditorState) -> bool,
    /// Whether it starts expanded in the side bar.
    pub open: bool,
}

/// Every panel, in the side bar's order.
pub const PANELS: &[Panel] = &[
    Panel { title: "Scene", show: scene_panel::scene_ui, open: true },
    Panel { title: "View", show: view_panel::view_ui, open: true },
    Panel { title: "Compare (A/B)", show: compare_panel::compare_ui, open: true },
    Panel { title: "Tone mapping & grading", show: tonemap_panel::tonemap_ui, open: true },
    Panel { title: "Lighting & shadows", show: lighting_panel::lighting_ui, open: true },
    Panel { title: "Ambient occlusion (SSAO)", show: ssao_panel::ssao_ui, open: true },
    Panel { title: "Depth of field", show: dof_panel::dof_ui, open: true },
    Panel { title: "GPU timing", show: timing_panel::timing_ui, open: false },
];

/// Width of the sliders' rails, points.
pub const SLIDER_WIDTH: f32 = 150.0;

/// The short suffix shown after a slider's number for a descriptor's unit (the full unit is
/// in the tooltip).
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "linear RGB" | "linear scene value" | "offset" | "exponent" => String::new(),
        "multiplier" | "factor" => "×".to_string(),
        "texels" | "shadow-map texels" | "texels per side" => " texels".to_string(),
        "lights per pixel" => " lights".to_string(),
        "per pixel" => " /px".to_string(),
        "× set radius" => "× radius".to_string(),
        "cosine" => String::new(),
        other => format!(" {other}"),
    }
}

/// A slider for a float descriptor: range, unit suffix, label and tooltip from `param`.
pub fn float_slider(ui: &mut egui::Ui, value: &mut f32, param: &FloatParam) -> bool {
    ui.add(egui::Slider::new(value, param.range()).text(param.label).suffix(unit_suffix(param.unit)))
        .on_hover_text(param.tooltip())
        .changed()
}

/// [`float_slider`] on a logarithmic rail, for ranges spanning orders of magnitude (radii,
/// thresholds, pixel limits).
pub fn float_slider_log(ui: &mut egui::Ui, value: &mut f32, param: &FloatParam) -> bool {
    ui.add(egui::Slider::new(value, param.range()).logarithmic(true).text(param.label).suffix(unit_suffix(param.unit)))
        .on_hover_text(param.tooltip())
        .changed()
}

/// A slider for a float descriptor whose value is a fraction (of a sample count, of a
/// depth), shown as a percentage; `logarithmic` for ranges spanning orders of magnitude (it
/// then shows one decimal).
pub fn percent_slider(ui: &mut egui::Ui, value: &mut f32, param: &FloatParam, logarithmic: bool) -> bool {
    let decimals = usize::from(logarithmic);
    ui.add(
        egui::Slider::new(value, param.range())
            .logarithmic(logarithmic)
            .text(param.label)
            .custom_formatter(move |v, _| format!("{:.*} %", decimals, v * 100.0))
            .custom_parser(|s| {
                let s = s.trim().trim_end_matches('%').trim();
                s.parse::<f64>().ok().map(|v| v / 100.0)
            }),
    )
    .on_hover_text(param.tooltip())
    .changed()
}

/// A slider for an integer descriptor (one with no list of allowed values).
pub fn uint_slider(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    ui.add(egui::Slider::new(value, param.range()).text(param.label).suffix(unit_suffix(param.unit)))
        .on_hover_text(param.tooltip())
        .changed()
}

/// [`uint_slider`] on a logarithmic rail.
pub fn uint_slider_log(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    ui.add(egui::Slider::new(value, param.range()).logarithmic(true).text(param.label).suffix(unit_suffix(param.unit)))
        .on_hover_text(param.tooltip())
        .changed()
}

/// A combo box for an integer descriptor with a list of allowed values.
pub fn uint_choice(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    let mut changed = false;
    let suffix = unit_suffix(param.unit);
    egui::ComboBox::from_label(param.label)
        .selected_text(format!("{value}{suffix}"))
        .show_ui(ui, |ui| {
            for &choice in param.allowed {
                changed |= ui.selectable_value(value, choice, format!("{choice}{suffix}")).changed();
            }
        })
        .response
        .on_hover_text(param.tooltip());
    changed
}

pub fn checkbox(ui: &mut egui::Ui, value: &mut bool, param: &BoolParam) -> bool {
    ui.checkbox(value, param.label).on_hover_text(param.tooltip()).changed()
}

/// Three number fields (R, G, B) for a per-channel descriptor, with an optional colour
/// swatch (for colours).
pub fn float3(ui: &mut egui::Ui, value: &mut [f32; 3], param: &Float3Param, swatch: bool) -> bool {
    let mut changed = false;
    let tooltip = param.tooltip();
    let span = param.max - param.min;
    ui.horizontal(|ui| {
        let label = ui.label(param.label).on_hover_text(&tooltip);
        if swatch {
            changed |= ui.color_edit_button_rgb(value).labelled_by(label.id).on_hover_text(&tooltip).changed();
        }
        for (channel, name) in value.iter_mut().zip(["R", "G", "B"]) {
            changed |= ui
                .add(
                    egui::DragValue::new(channel)
                        .range(param.range())
                        .speed(span / 400.0)
                        .max_decimals(3)
                        .prefix(format!("{name} ")),
                )
                .labelled_by(label.id)
                .on_hover_text(&tooltip)
                .changed();
        }
    });
    if swatch {
        // The colour picker may leave the range (it works in 0..1); keep the value valid.
        *value = param.clamp(*value);
    }
    changed
}

/// Hand a panel's edited copy of the look to the document's funnel: one undo step named
/// `step` (a Reset) or after what changed. Returns whether the look changed.
pub fn commit_look(state: &mut EditorState, look: lookdev_renderer::LookSettings, step: Option<&str>) -> bool {
    match step {
        Some(name) => state.session.set_look_named(name, look),
        None => state.set_look(look),
    }
}

/// A section heading with a "Reset" button on the right; returns whether Reset was clicked.
pub fn section_header(ui: &mut egui::Ui, title: &str, reset_hint: &str) -> bool {
    ui.horizontal(|ui| {
        ui.strong(title);
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            ui.small_button("Reset").on_hover_text(reset_hint).clicked()
        })
        .inner
    })
    .inner
}

/// Draw every panel of [`PANELS`] as collapsible sections; returns whether any changed
/// the state.
pub fn side_bar(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    ui.spacing_mut().slider_width = SLIDER_WIDTH;
    for panel in PANELS {
        egui::CollapsingHeader::new(panel.title).default_open(panel.open).show(ui, |ui| {
            changed |= (panel.show)(ui, state);
        });
    }
    changed
}
