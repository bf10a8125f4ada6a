//! The editor's panels: one file per panel, each a plain function over the state,
//! `fn x_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool` that returns whether it
//! changed anything that affects the picture. The panels know nothing of where they are
//! shown, so a later dockable layout can place them anywhere; [`PANELS`] lists them in
//! their default order.
//!
//! Every slider takes its range, unit and tooltip from the look settings' descriptors
//! (`lookdev_renderer::settings`), so the UI cannot drift from the file format.

pub mod bindings;
pub mod compare_panel;
pub mod dof_panel;
pub mod file_ui;
pub mod lighting_panel;
pub mod pass_costs;
pub mod scene_panel;
pub mod ssao_panel;
pub mod timing_panel;
pub mod tonemap_panel;
pub mod view_panel;

use lookdev_renderer::settings::{BoolParam, Float3Param, FloatParam, UIntParam};

use crate::state::{EditorState, KeyState};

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

/// The key buttons' states this frame and the ones clicked, kept in egui's memory so that
/// every slider of a keyable parameter can draw its key button without the panels passing
/// anything: the editor fills `states` before the panels run and takes `clicked` after.
#[derive(Clone, Debug, Default)]
pub struct KeyButtons {
    pub states: std::collections::HashMap<&'static str, KeyState>,
    pub clicked: Vec<&'static str>,
}

impl KeyButtons {
    fn id() -> egui::Id {
        egui::Id::unique("lookdev key buttons")
    }

    /// Publish the key states of every keyable parameter for this frame's panels.
    pub fn publish(ctx: &egui::Context, state: &EditorState) {
        let states = lookdev_renderer::LookSettings::params()
            .iter()
            .filter(|p| p.keyable)
            .map(|p| (p.path, state.key_state(p.path)))
            .collect();
        ctx.data_mut(|d| d.insert_temp(Self::id(), KeyButtons { states, clicked: Vec::new() }));
    }

    /// The parameters whose key buttons were clicked this frame.
    pub fn take_clicked(ctx: &egui::Context) -> Vec<&'static str> {
        ctx.data_mut(|d| d.get_temp_mut_or_default::<KeyButtons>(Self::id()).clicked.drain(..).collect())
    }
}

/// The accessible label of a parameter's key button (tests find it by this).
pub fn key_button_label(path: &str) -> String {
    format!("key {path}")
}

/// A parameter's key button, drawn as Blender and Unreal do: an empty diamond when the
/// parameter is not animated, a filled one when it has a key at the playhead, a dotted one
/// when it has keys elsewhere. A click toggles the key at the playhead.
pub fn key_button(ui: &mut egui::Ui, path: &'static str) {
    let id = KeyButtons::id();
    let key_state = ui.ctx().data(|d| d.get_temp::<KeyButtons>(id)).and_then(|k| k.states.get(path).copied());
    let Some(key_state) = key_state else { return };
    let (rect, response) = ui.allocate_exact_size(egui::Vec2::splat(14.0), egui::Sense::click());
    response.widget_info(|| {
        egui::WidgetInfo::selected(egui::Role::CheckBox, true, key_state == KeyState::KeyedHere, key_button_label(path))
    });
    let c = rect.center();
    let d = 5.0;
    let points = vec![c + egui::vec2(0.0, -d), c + egui::vec2(d, 0.0), c + egui::vec2(0.0, d), c + egui::vec2(-d, 0.0)];
    let gold = egui::Color32::from_rgb(255, 200, 60);
    let (fill, stroke) = match key_state {
        KeyState::NotAnimated => (egui::Color32::TRANSPARENT, ui.visuals().weak_text_color()),
        KeyState::KeyedHere => (gold, gold),
        KeyState::Animated => (gold.gamma_multiply(0.25), gold),
    };
    ui.painter().add(egui::Shape::convex_polygon(points, fill, egui::Stroke::new(1.2, stroke)));
    let tip = match key_state {
        KeyState::NotAnimated => "Not animated: click to key it at the playhead",
        KeyState::KeyedHere => "Keyed at the playhead: click to delete this key",
        KeyState::Animated => "Animated (keys elsewhere): click to key it at the playhead",
    };
    if response.on_hover_text(tip).clicked() {
        ui.ctx().data_mut(|d| d.get_temp_mut_or_default::<KeyButtons>(id).clicked.push(path));
    }
}

/// A slider for a float descriptor: range, unit suffix, label and tooltip from `param`,
/// with the key button of a keyable parameter before it.
pub fn float_slider(ui: &mut egui::Ui, value: &mut f32, param: &FloatParam) -> bool {
    ui.horizontal(|ui| {
        if param.keyable {
            key_button(ui, param.path);
        }
        ui.add(
            egui::Slider::new(value, param.range())
                .logarithmic(param.logarithmic)
                .text(param.label)
                .suffix(unit_suffix(param.unit)),
        )
        .on_hover_text(param.tooltip())
        .changed()
    })
    .inner
}

/// [`float_slider`] on a logarithmic rail whatever the descriptor says.
pub fn float_slider_log(ui: &mut egui::Ui, value: &mut f32, param: &FloatParam) -> bool {
    float_slider(ui, value, &FloatParam { logarithmic: true, ..*param })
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
            // The picker converts through its own colour type every frame, which moves an
            // untouched value in the last bits: take what it gives only when it was used.
            let mut picked = *value;
            if ui.color_edit_button_rgb(&mut picked).labelled_by(label.id).on_hover_text(&tooltip).changed() {
                *value = picked;
                changed = true;
            }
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
