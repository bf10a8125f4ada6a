//! The tone-mapping panel: tone curve, exposure and white point, then colour grading
//! (white balance, saturation, contrast, lift / gamma / gain). Each section has a Reset.

use lookdev_renderer::settings::{GradingSettings, ToneMapSettings};

use crate::state::EditorState;
use crate::ui::{choice, commit_look, float_slider, float3, section_header};

pub fn tonemap_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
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
    commit_look(state, look, step)
}
