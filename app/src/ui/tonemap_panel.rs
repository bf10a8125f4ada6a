//! The tone-mapping panel: tone curve, exposure and white point, then colour grading
//! (white balance, saturation, contrast, lift / gamma / gain) and the creative LUT (a
//! `.cube` file and how much of it). Each section has a Reset.

use lookdev_renderer::settings::{GradingSettings, ToneMapSettings};

use crate::state::EditorState;
use crate::ui::{choice, commit_look, float_slider, float3, section_header};

/// The accessible label of the creative LUT's file field (tests find it by this).
pub const LUT_FIELD_LABEL: &str = "LUT file";

/// The creative LUT's file field.
const LUT_FIELD: super::environment_panel::FileField = super::environment_panel::FileField {
    label: LUT_FIELD_LABEL,
    hint: "film.cube",
    help: "A 3D LUT (.cube, Adobe / Resolve) applied after grading to the display (sRGB) values, relative to the look file (Enter applies)",
    dialog_title: "Open a creative LUT",
    filter_name: "3D LUT",
    extensions: &["cube"],
};

pub fn tonemap_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let look_dir =
        super::environment_panel::look_file(state).and_then(std::path::Path::parent).map(std::path::Path::to_path_buf);
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Tone mapping", "Reset exposure and tone curve to their defaults") {
        look.tonemap = ToneMapSettings::default();
        step = Some("Reset tone mapping");
    }
    let tonemap = &mut look.tonemap;
    choice(ui, &mut tonemap.operator, &ToneMapSettings::OPERATOR);
    float_slider(ui, &mut tonemap.exposure_ev, &ToneMapSettings::EXPOSURE_EV);
    let uses_white = tonemap.operator.uses_white_point();
    ui.add_enabled_ui(uses_white, |ui| {
        float_slider(ui, &mut tonemap.filmic_white_point, &ToneMapSettings::FILMIC_WHITE_POINT);
    })
    .response
    .on_disabled_hover_text("Only the Reinhard and Filmic operators use a white point");

    ui.separator();
    if section_header(ui, "Colour grading", "Reset all grading to neutral") {
        look.grading = GradingSettings::default();
        step = Some("Reset grading");
    }
    let grading = &mut look.grading;
    float_slider(ui, &mut grading.temperature, &GradingSettings::TEMPERATURE);
    float_slider(ui, &mut grading.tint, &GradingSettings::TINT);
    float_slider(ui, &mut grading.saturation, &GradingSettings::SATURATION);
    float_slider(ui, &mut grading.contrast, &GradingSettings::CONTRAST);
    float3(ui, &mut grading.lift, &GradingSettings::LIFT, false);
    float3(ui, &mut grading.gamma, &GradingSettings::GAMMA, false);
    float3(ui, &mut grading.gain, &GradingSettings::GAIN, false);
    ui.separator();
    ui.strong("Creative LUT");
    super::environment_panel::file_row(ui, &LUT_FIELD, &mut grading.lut_file, look_dir.as_deref());
    ui.add_enabled_ui(!grading.lut_file.trim().is_empty(), |ui| {
        float_slider(ui, &mut grading.lut_mix, &GradingSettings::LUT_MIX);
    })
    .response
    .on_disabled_hover_text("Name a .cube file first");
    commit_look(state, look, step)
}
