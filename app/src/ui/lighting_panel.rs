//! The lighting panel: ambient colour, strength and specular, sun and local-light
//! multipliers, the sun's shadow map (on/off, bias, softness, resolution), and the default
//! sun that lights a scene with no lights of its own, and the environment (image-based
//! lighting, `environment_panel.rs`). Reset restores the defaults.

use lookdev_renderer::settings::{EnvironmentSettings, LightingSettings};

use crate::state::EditorState;
use crate::ui::{checkbox, commit_look, float_slider, float3, section_header, uint_choice};

pub fn lighting_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Lighting", "Reset ambient, environment, sun, local lights and shadows to their defaults") {
        look.lighting = LightingSettings::default();
        look.environment = EnvironmentSettings::default();
        step = Some("Reset lighting");
    }
    let look_dir =
        super::environment_panel::look_file(state).and_then(std::path::Path::parent).map(std::path::Path::to_path_buf);
    let has_sun = state.scene.sun.is_some();
    let light_count = state.scene.lights.len();
    let lighting = &mut look.lighting;

    changed |= float3(ui, &mut lighting.ambient_color, &LightingSettings::AMBIENT_COLOR, true);
    changed |= float_slider(ui, &mut lighting.ambient_intensity, &LightingSettings::AMBIENT_INTENSITY);
    changed |= float_slider(ui, &mut lighting.ambient_specular, &LightingSettings::AMBIENT_SPECULAR);
    changed |= float_slider(ui, &mut lighting.sun_intensity, &LightingSettings::SUN_INTENSITY);
    changed |= float_slider(ui, &mut lighting.local_light_intensity, &LightingSettings::LOCAL_LIGHT_INTENSITY);
    if !has_sun {
        ui.weak("This scene has no sun.");
    }
    if light_count == 0 {
        ui.weak("This scene has no point or spot lights.");
    }

    ui.separator();
    ui.strong("Environment");
    changed |= super::environment_panel::environment_rows(ui, &mut look.environment, look_dir.as_deref());
    let lighting = &mut look.lighting;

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

    ui.separator();
    ui.strong("Default sun");
    // The renderer's rule (`Renderer::frame_sun`): only a scene with no sun, point or spot
    // light is lit by the look's default sun; elsewhere its rows are disabled, as the white
    // point is under an operator that does not use it.
    let uses_default_sun = !has_sun && light_count == 0;
    ui.add_enabled_ui(uses_default_sun, |ui| {
        changed |=
            float_slider(ui, &mut lighting.default_sun_elevation_deg, &LightingSettings::DEFAULT_SUN_ELEVATION_DEG);
        changed |= float_slider(ui, &mut lighting.default_sun_azimuth_deg, &LightingSettings::DEFAULT_SUN_AZIMUTH_DEG);
        changed |= float3(ui, &mut lighting.default_sun_color, &LightingSettings::DEFAULT_SUN_COLOR, true);
        changed |= float_slider(ui, &mut lighting.default_sun_illuminance, &LightingSettings::DEFAULT_SUN_ILLUMINANCE);
    })
    .response
    .on_disabled_hover_text("This scene has lights of its own; the default sun lights only a scene with none");
    changed | commit_look(state, look, step)
}
