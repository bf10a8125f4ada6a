//! The editor's panels: one file per panel, each a plain function over the state,
//! `fn x_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool` that returns whether it
//! changed anything that affects the picture. The panels know nothing of where they are
//! shown: the dock (crate::dock) puts each in a tab; the look's panels are the sections of
//! the Look tab ([`LOOK_SECTIONS`], [`look_tab`]).
//!
//! Every slider takes its range, unit and tooltip from the look settings' descriptors
//! (`lookdev_renderer::settings`), so the UI cannot drift from the file format. Every
//! parameter row also shows, from [`ParamRows`]: a dot when the value differs from the
//! saved file, a reset button when it differs from the default, and it hides while the
//! Look tab's search does not match it.

pub mod bindings;
pub mod compare_panel;
pub mod dof_panel;
pub mod environment_panel;
pub mod file_ui;
pub mod lighting_panel;
pub mod live_reload;
pub mod log_panel;
pub mod pass_costs;
pub mod path_dialog;
pub mod render_ui;
pub mod scene_panel;
pub mod sequence_menu;
pub mod ssao_panel;
pub mod stats_panel;
pub mod timing_panel;
pub mod tonemap_panel;
pub mod view_panel;
pub mod volumes_panel;

use lookdev_renderer::settings::{BoolParam, Choice, ChoiceParam, Float3Param, FloatParam, UIntParam};

use crate::state::{EditorState, KeyState};

/// A panel: its title and the function that draws it.
#[derive(Clone, Copy)]
pub struct Panel {
    pub title: &'static str,
    pub show: fn(&mut egui::Ui, &mut EditorState) -> bool,
    /// Whether it starts expanded.
    pub open: bool,
    /// The look sections (`tonemap`, `ssao`, ...) whose parameters it edits: while the Look
    /// tab is searched, a panel none of whose parameters match is left out.
    pub sections: &'static [&'static str],
}

/// The Look tab's sections, in order.
pub const LOOK_SECTIONS: &[Panel] = &[
    Panel { title: "Compare (A/B)", show: compare_panel::compare_ui, open: true, sections: &[] },
    Panel {
        title: "Tone mapping & grading",
        show: tonemap_panel::tonemap_ui,
        open: true,
        sections: &["tonemap", "grading"],
    },
    Panel {
        title: "Lighting & shadows",
        show: lighting_panel::lighting_ui,
        open: true,
        sections: &["lighting", "environment"],
    },
    Panel { title: "Ambient occlusion (SSAO)", show: ssao_panel::ssao_ui, open: true, sections: &["ssao"] },
    Panel { title: "Depth of field", show: dof_panel::dof_ui, open: true, sections: &["dof"] },
];

/// Width of the sliders' rails, points.
pub const SLIDER_WIDTH: f32 = 130.0;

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
    param_row(ui, param.path, param.label, param.keyable, |ui| {
        ui.add(
            egui::Slider::new(value, param.range())
                .logarithmic(param.logarithmic)
                .text(param.label)
                .suffix(unit_suffix(param.unit)),
        )
        .on_hover_text(param.tooltip())
        .changed()
    })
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
    param_row(ui, param.path, param.label, param.keyable, |ui| {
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
    })
}

/// A slider for an integer descriptor (one with no list of allowed values).
pub fn uint_slider(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    param_row(ui, param.path, param.label, param.keyable, |ui| {
        ui.add(egui::Slider::new(value, param.range()).text(param.label).suffix(unit_suffix(param.unit)))
            .on_hover_text(param.tooltip())
            .changed()
    })
}

/// [`uint_slider`] on a logarithmic rail.
pub fn uint_slider_log(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    param_row(ui, param.path, param.label, param.keyable, |ui| {
        ui.add(
            egui::Slider::new(value, param.range()).logarithmic(true).text(param.label).suffix(unit_suffix(param.unit)),
        )
        .on_hover_text(param.tooltip())
        .changed()
    })
}

/// A combo box for an integer descriptor with a list of allowed values.
pub fn uint_choice(ui: &mut egui::Ui, value: &mut u32, param: &UIntParam) -> bool {
    param_row(ui, param.path, param.label, param.keyable, |ui| {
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
    })
}

/// A combo box for an enum descriptor: each value's label and help from the descriptor's
/// variants; the closed box's tooltip is the chosen value's help, then the descriptor's.
pub fn choice<T: Choice>(ui: &mut egui::Ui, value: &mut T, param: &ChoiceParam<T>) -> bool {
    param_row(ui, param.path, param.label, param.keyable, |ui| {
        let mut changed = false;
        let chosen = value.variant();
        egui::ComboBox::from_label(param.label)
            .selected_text(chosen.label)
            .show_ui(ui, |ui| {
                for (&option, variant) in T::ALL.iter().zip(T::VARIANTS) {
                    changed |= ui.selectable_value(value, option, variant.label).on_hover_text(variant.help).changed();
                }
            })
            .response
            .on_hover_text(format!("{}: {}.\n\n{}", chosen.label, chosen.help, param.tooltip()));
        changed
    })
}

pub fn checkbox(ui: &mut egui::Ui, value: &mut bool, param: &BoolParam) -> bool {
    param_row(ui, param.path, param.label, false, |ui| {
        ui.checkbox(value, param.label).on_hover_text(param.tooltip()).changed()
    })
}

/// Three number fields (R, G, B) for a per-channel descriptor, with an optional colour
/// swatch (for colours).
pub fn float3(ui: &mut egui::Ui, value: &mut [f32; 3], param: &Float3Param, swatch: bool) -> bool {
    let mut changed = false;
    let tooltip = param.tooltip();
    let span = param.max - param.min;
    param_row(ui, param.path, param.label, param.keyable, |ui| {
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
        false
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

/// The label of the Look tab's parameter search field.
pub const SEARCH_LABEL: &str = "Search";

/// The Look tab: the search field over every parameter, then each of [`LOOK_SECTIONS`] as a
/// collapsible section (all open while searching). Returns whether anything changed.
pub fn look_tab(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    ui.spacing_mut().slider_width = SLIDER_WIDTH;
    let mut query = ParamRows::query(ui.ctx());
    ui.horizontal(|ui| {
        let label = ui.label(SEARCH_LABEL);
        ui.add(
            egui::TextEdit::singleline(&mut query)
                .hint_text("radius, exposure, ssao., ...")
                .desired_width(SLIDER_WIDTH + 40.0),
        )
        .labelled_by(label.id)
        .on_hover_text("Show only the parameters whose name or path contains this");
        if !query.is_empty() && ui.small_button("×").on_hover_text("Clear the search").clicked() {
            query.clear();
        }
    });
    ParamRows::set_query(ui.ctx(), &query);
    changed |= volume_header_ui(ui, state);
    let searching = !query.trim().is_empty();
    for panel in LOOK_SECTIONS {
        let matches = || {
            lookdev_renderer::LookSettings::params().iter().any(|p| {
                let section = p.path.split('.').next().unwrap_or_default();
                panel.sections.contains(&section) && row_matches(&query, p.label, p.path)
            })
        };
        if searching && !matches() {
            continue;
        }
        let header = egui::CollapsingHeader::new(panel.title).default_open(panel.open);
        let header = if searching { header.open(Some(true)) } else { header };
        header.show(ui, |ui| {
            changed |= (panel.show)(ui, state);
        });
    }
    changed
}

/// What every parameter row needs to know this frame, kept in egui's memory like
/// [`KeyButtons`]: which parameters differ from the saved file and from the defaults, the
/// search query, and the resets clicked (applied by the editor after the panels ran).
#[derive(Clone, Debug, Default)]
pub struct ParamRows {
    pub changed_since_saved: std::collections::HashSet<&'static str>,
    pub not_default: std::collections::HashSet<&'static str>,
    pub query: String,
    pub reset_clicked: Vec<&'static str>,
    /// With a look volume selected: its name and the parameters it overrides (the rows get
    /// an override switch, and only overridden rows are editable).
    pub volume: Option<(String, std::collections::HashSet<String>)>,
    pub override_toggled: Vec<&'static str>,
}

impl ParamRows {
    fn id() -> egui::Id {
        egui::Id::unique("lookdev parameter rows")
    }

    /// Publish this frame's differences for the rows (keeping the search query).
    pub fn publish(ctx: &egui::Context, state: &EditorState) {
        let look = state.look();
        let saved = &state.session.file.saved;
        let defaults = lookdev_renderer::LookSettings::default();
        let changed_since_saved = look.diff(saved).iter().map(|d| d.param.path).collect();
        let not_default = look.diff(&defaults).iter().map(|d| d.param.path).collect();
        let volume = state.volume().map(|v| (v.name.clone(), v.overrides.keys().cloned().collect()));
        ctx.data_mut(|d| {
            let rows = d.get_temp_mut_or_default::<ParamRows>(Self::id());
            rows.changed_since_saved = changed_since_saved;
            rows.not_default = not_default;
            rows.reset_clicked.clear();
            rows.volume = volume;
            rows.override_toggled.clear();
        });
    }

    pub fn query(ctx: &egui::Context) -> String {
        ctx.data(|d| d.get_temp::<ParamRows>(Self::id()).map(|r| r.query).unwrap_or_default())
    }

    pub fn set_query(ctx: &egui::Context, query: &str) {
        ctx.data_mut(|d| d.get_temp_mut_or_default::<ParamRows>(Self::id()).query = query.to_string());
    }

    /// The parameters whose override switches were clicked this frame.
    pub fn take_override_toggles(ctx: &egui::Context) -> Vec<&'static str> {
        ctx.data_mut(|d| d.get_temp_mut_or_default::<ParamRows>(Self::id()).override_toggled.drain(..).collect())
    }

    /// The parameters whose reset buttons were clicked this frame.
    pub fn take_resets(ctx: &egui::Context) -> Vec<&'static str> {
        ctx.data_mut(|d| d.get_temp_mut_or_default::<ParamRows>(Self::id()).reset_clicked.drain(..).collect())
    }

    fn get(ctx: &egui::Context) -> ParamRows {
        ctx.data(|d| d.get_temp::<ParamRows>(Self::id())).unwrap_or_default()
    }
}

/// With a look volume selected: which volume the rows edit, and the way back to the global
/// look.
fn volume_header_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let Some(volume) = state.volume() else { return false };
    let (name, count) = (volume.name.clone(), volume.overrides.len());
    let mut back = false;
    egui::Frame::group(ui.style()).fill(egui::Color32::from_rgb(40, 58, 78)).show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            ui.strong(format!("Editing the volume \"{name}\""));
            ui.weak(format!("{count} override(s): tick a row to override it"));
            back = ui.button("Edit the global look").on_hover_text("Deselect the volume").clicked();
        });
    });
    if back {
        state.selected_volume = None;
        state.sync_shown();
    }
    back
}

/// Whether a parameter row matches the search query (its label, path or unit), so it is shown.
pub fn row_matches(query: &str, label: &str, path: &str) -> bool {
    let query = query.trim().to_lowercase();
    query.is_empty() || label.to_lowercase().contains(&query) || path.to_lowercase().contains(&query)
}

/// A counter-clockwise arrow (the usual "reset" icon), painted: egui's default fonts have
/// no such glyph.
fn paint_reset_icon(ui: &egui::Ui, rect: egui::Rect, hovered: bool) {
    let color = if hovered { ui.visuals().strong_text_color() } else { ui.visuals().weak_text_color() };
    let stroke = egui::Stroke::new(1.4, color);
    let (c, r) = (rect.center(), rect.width() * 0.3);
    // Three quarters of a circle from the top, going counter-clockwise round to the right.
    let points: Vec<egui::Pos2> = (0..=18)
        .map(|i| {
            let a = -std::f32::consts::FRAC_PI_2 - i as f32 / 18.0 * 1.5 * std::f32::consts::PI;
            c + egui::vec2(a.cos(), a.sin()) * r
        })
        .collect();
    let tip = points[0];
    ui.painter().add(egui::Shape::line(points, stroke));
    // The arrow head at the start (top), pointing left.
    ui.painter().add(egui::Shape::convex_polygon(
        vec![tip + egui::vec2(-3.5, 0.0), tip + egui::vec2(1.0, -3.0), tip + egui::vec2(1.0, 3.0)],
        color,
        egui::Stroke::NONE,
    ));
}

/// The accessible label of a parameter's reset button (tests find it by this).
pub fn reset_button_label(path: &str) -> String {
    format!("reset {path}")
}

/// The accessible label of a parameter's changed-since-saved marker.
pub fn changed_marker_label(path: &str) -> String {
    format!("changed since saved {path}")
}

/// A parameter row: hidden while the search does not match it; otherwise the key button
/// of a keyable parameter, the changed-since-saved dot, the widget `add`, and a reset
/// button while the value differs from the default. Returns `add`'s result, or false when
/// hidden.
fn param_row(
    ui: &mut egui::Ui,
    path: &'static str,
    label: &str,
    keyable: bool,
    add: impl FnOnce(&mut egui::Ui) -> bool,
) -> bool {
    let rows = ParamRows::get(ui.ctx());
    if !row_matches(&rows.query, label, path) {
        return false;
    }
    ui.horizontal(|ui| {
        if let Some((volume, overrides)) = &rows.volume {
            let mut overridden = overrides.contains(path);
            let toggle =
                ui.checkbox(&mut overridden, "").on_hover_text(format!("Override {label} in the volume \"{volume}\""));
            toggle.widget_info(|| egui::WidgetInfo::labeled(egui::Role::CheckBox, true, override_label(path)));
            if toggle.clicked() {
                ui.ctx()
                    .data_mut(|d| d.get_temp_mut_or_default::<ParamRows>(ParamRows::id()).override_toggled.push(path));
            }
            return ui.add_enabled_ui(overrides.contains(path), |ui| row_widgets(ui, path, &rows, add)).inner;
        }
        if keyable {
            key_button(ui, path);
        }
        row_widgets(ui, path, &rows, add)
    })
    .inner
}

/// The accessible name of a row's override switch (tests find it by this).
pub fn override_label(path: &str) -> String {
    format!("override {path}")
}

/// A row's changed marker, reset button and widget.
fn row_widgets(
    ui: &mut egui::Ui,
    path: &'static str,
    rows: &ParamRows,
    add: impl FnOnce(&mut egui::Ui) -> bool,
) -> bool {
    {
        let (rect, marker) = ui.allocate_exact_size(egui::Vec2::new(8.0, 14.0), egui::Sense::hover());
        if rows.changed_since_saved.contains(path) {
            marker.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, changed_marker_label(path)));
            ui.painter().circle_filled(rect.center(), 3.0, egui::Color32::from_rgb(240, 190, 80));
            marker.on_hover_text("Changed since the file was saved");
        }
        // The reset button's place is kept when it is hidden, so the widget never moves
        // under the pointer as the value leaves or reaches its default.
        let sense = if rows.not_default.contains(path) { egui::Sense::click() } else { egui::Sense::hover() };
        let (slot, reset) = ui.allocate_exact_size(egui::Vec2::new(16.0, 16.0), sense);
        if rows.not_default.contains(path) {
            reset.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, reset_button_label(path)));
            paint_reset_icon(ui, slot, reset.hovered());
            if reset.on_hover_text("Reset to the default (undoable)").clicked() {
                ui.ctx().data_mut(|d| d.get_temp_mut_or_default::<ParamRows>(ParamRows::id()).reset_clicked.push(path));
            }
        }
        add(ui)
    }
}
