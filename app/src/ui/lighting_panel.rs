//! The lighting panel: ambient colour and strength, sun and local-light multipliers, and
//! the sun's shadow map (on/off, bias, softness, resolution). Reset restores the defaults.

use lookdev_renderer::settings::LightingSettings;

use crate::state::EditorState;
use crate::ui::{checkbox, commit_look, float_slider, float3, section_header, uint_choice};

pub fn lighting_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Lighting", "Reset ambient, sun, local lights and shadows to their defaults") {
        look.lighting = LightingSettings::default();
        step = Some("Reset lighting");
    }
    let has_sun = state.scene.sun.is_some();
    let light_count = state.scene.lights.len();
    let lighting = &mut look.lighting;

    changed |= float3(ui, &mut lighting.ambient_color, &LightingSettings::AMBIENT_COLOR, true);
    changed |= float_slider(ui, &mut lighting.ambient_intensity, &LightingSettings::AMBIENT_INTENSITY);
    changed |= float_slider(ui, &mut lighting.sun_intensity, &LightingSettings::SUN_INTENSITY);
    changed |= float_slider(ui, &mut lighting.local_light_intensity, &LightingSettings::LOCAL_LIGHT_INTENSITY);
    if !has_sun {
        ui.weak("This scene has no sun.");
    }
    if light_count == 0 {
        ui.weak("This scene has no point or spot lights.");
    }

    ui.separator();
    ui.strong("Shadows");
    changed |= checkbox(ui, &mut lighting.shadows_enabled, &LightingSettings::SHADOWS_ENABLED);
    ui.add_enabled_ui(lighting.shadows_enabled, |ui| {
        changed |= checkbox(ui, &mut lighting.translucent_shadows, &LightingSettings::TRANSLUCENT_SHADOWS);
        changed |= float_slider(ui, &mut lighting.shadow_bias_texels, &LightingSettings::SHADOW_BIAS_TEXELS);
        changed |=
            float_slider(ui, &mut lighting.shadow_pcf_radius_texels, &LightingSettings::SHADOW_PCF_RADIUS_TEXELS);
        changed |= uint_choice(ui, &mut lighting.shadow_map_size, &LightingSettings::SHADOW_MAP_SIZE);
    });
    changed | commit_look(state, look, step)
}
