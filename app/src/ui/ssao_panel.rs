//! The SSAO panel: every `SsaoSettings` field live (on/off, the quality tier or custom
//! samples / resolution / blur passes, how the term is applied, the wide and tight sample
//! sets, the falloff and limiter, the edge-preserving blur, the reference view's ray count),
//! buttons that switch the viewport to the AO debug views, and the GPU cost of the SSAO
//! passes from the renderer's timestamp queries. Reset restores the defaults; edits are look
//! changes, so undo covers them like every other panel's.

use lookdev_renderer::passes::ssao::SsaoPass;
use lookdev_renderer::settings::{SsaoQuality, SsaoSettings};
use lookdev_renderer::{DebugView, LookSettings};

use crate::state::EditorState;
use crate::ui::pass_costs::{self, PassCosts};
use crate::ui::{
    checkbox, choice, commit_look, float_slider, float_slider_log, percent_slider, section_header, uint_slider,
    uint_slider_log,
};

/// The renderer's timestamp labels for the SSAO passes, in frame order
/// (`Renderer::last_timings`).
pub const PASS_LABELS: [&str; 3] = SsaoPass::LABELS;

/// What each timed pass does, for its tooltip.
const PASS_HELP: [&str; 3] = [
    "Depth and normals reduced to the AO resolution (skipped work at full resolution)",
    "The occlusion function over the wide and tight sample sets",
    "The edge-preserving (bilateral) blur passes, horizontal then vertical; the edge-aware upsample to full size runs inside the ambient + sun pass",
];

/// The debug views the panel can jump to, with their button text (the tooltip has the
/// full `--view` name).
pub const VIEWS: [(DebugView, &str); 6] = [
    (DebugView::Final, "final"),
    (DebugView::Ssao, "ssao"),
    (DebugView::SsaoRaw, "raw"),
    (DebugView::SsaoWide, "wide"),
    (DebugView::SsaoTight, "tight"),
    (DebugView::SsaoReference, "reference"),
];

/// The text the cost grid shows for a pass that has not been measured.
pub use crate::ui::pass_costs::NOT_MEASURED;

pub fn ssao_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let mut look = state.look().clone();
    let mut step = None;
    if section_header(ui, "Ambient occlusion", "Reset every SSAO setting to its default") {
        look.ssao = SsaoSettings::default();
        step = Some("Reset SSAO");
    }
    let ssao = &mut look.ssao;
    changed |= checkbox(ui, &mut ssao.enabled, &SsaoSettings::ENABLED);
    let enabled = ssao.enabled;
    ui.add_enabled_ui(enabled, |ui| {
        changed |= quality_ui(ui, ssao);
        changed |= choice(ui, &mut ssao.apply, &SsaoSettings::APPLY);
        changed |= float_slider(ui, &mut ssao.strength, &SsaoSettings::STRENGTH);

        ui.separator();
        ui.strong("Sample sets");
        changed |= percent_slider(ui, &mut ssao.wide_fraction, &SsaoSettings::WIDE_FRACTION, false);
        changed |= float_slider_log(ui, &mut ssao.wide_radius_m, &SsaoSettings::WIDE_RADIUS_M);
        changed |= float_slider(ui, &mut ssao.wide_strength, &SsaoSettings::WIDE_STRENGTH);
        changed |= float_slider_log(ui, &mut ssao.tight_radius_m, &SsaoSettings::TIGHT_RADIUS_M);
        changed |= float_slider(ui, &mut ssao.tight_strength, &SsaoSettings::TIGHT_STRENGTH);
        let (samples, _, _) = ssao.effective();
        let wide = ssao.wide_count(samples);
        ui.weak(format!("{wide} wide + {} tight of {samples} samples", samples - wide));

        ui.separator();
        ui.strong("Falloff & limiter");
        changed |= float_slider(ui, &mut ssao.falloff_scale, &SsaoSettings::FALLOFF_SCALE);
        changed |= float_slider(ui, &mut ssao.falloff_exponent, &SsaoSettings::FALLOFF_EXPONENT);
        changed |= float_slider_log(ui, &mut ssao.max_screen_radius_px, &SsaoSettings::MAX_SCREEN_RADIUS_PX);

        ui.separator();
        ui.strong("Blur");
        changed |= percent_slider(ui, &mut ssao.blur_depth_threshold, &SsaoSettings::BLUR_DEPTH_THRESHOLD, true);
        changed |= float_slider(ui, &mut ssao.blur_normal_threshold, &SsaoSettings::BLUR_NORMAL_THRESHOLD);
    });

    ui.separator();
    changed |= views_ui(ui, state, &mut look);
    changed |= commit_look(state, look, step);
    changed |= cost_ui(ui, state);
    changed
}

/// The quality tier and the three settings it picks. Under a tier the custom widgets show
/// the tier's values, disabled; choosing Custom keeps them, so the picture does not jump.
fn quality_ui(ui: &mut egui::Ui, ssao: &mut SsaoSettings) -> bool {
    let before = ssao.quality;
    let mut changed = choice(ui, &mut ssao.quality, &SsaoSettings::QUALITY);
    if ssao.quality != before {
        // A tier writes its values into the fields (Custom keeps them), so the picture
        // does not jump and the file stores what renders.
        let tier = ssao.quality;
        ssao.set_quality(tier);
    }

    let custom = ssao.quality == SsaoQuality::Custom;
    ui.indent("ssao custom quality", |ui| {
        if custom {
            changed |= uint_slider(ui, &mut ssao.sample_count, &SsaoSettings::SAMPLE_COUNT);
            changed |= checkbox(ui, &mut ssao.full_resolution, &SsaoSettings::FULL_RESOLUTION);
            changed |= uint_slider(ui, &mut ssao.blur_passes, &SsaoSettings::BLUR_PASSES);
        } else {
            // The tier's values, read-only.
            let (mut samples, mut full_resolution, mut blur_passes) = ssao.effective();
            ui.add_enabled_ui(false, |ui| {
                uint_slider(ui, &mut samples, &SsaoSettings::SAMPLE_COUNT);
                checkbox(ui, &mut full_resolution, &SsaoSettings::FULL_RESOLUTION);
                uint_slider(ui, &mut blur_passes, &SsaoSettings::BLUR_PASSES);
            });
            ui.weak(format!("Set by the {} tier; choose Custom to edit them.", ssao.quality.label()));
        }
    });
    changed
}

/// Buttons that switch the viewport to the AO debug views (and back to the final image),
/// and the reference view's ray count.
fn views_ui(ui: &mut egui::Ui, state: &mut EditorState, look: &mut LookSettings) -> bool {
    let mut changed = false;
    ui.strong("Views");
    ui.horizontal_wrapped(|ui| {
        for (view, text) in VIEWS {
            let mut help = format!("The {} view: {}", view.name(), view.description());
            if view == DebugView::SsaoReference {
                help.push_str(". Not in the GPU cost below; seconds per frame on a software GPU");
            }
            let response = ui.selectable_label(state.view == view, text).on_hover_text(help);
            if response.clicked() && state.view != view {
                state.view = view;
                changed = true;
            }
        }
    });
    changed |= uint_slider_log(ui, &mut look.ssao.reference_samples, &SsaoSettings::REFERENCE_SAMPLES);
    if state.profiling.software_adapter {
        ui.weak("reference takes seconds per frame on this software GPU.");
    } else if state.view == DebugView::SsaoReference {
        ui.weak("reference is slow (brute force); its pass is not in the cost below.");
    }
    changed
}

/// The SSAO passes' GPU times from the last measured frame ([`pass_costs::cost_ui`]).
fn cost_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let current = state.look().ssao.clone();
    let stale = state.profiling.measured.as_ref().is_some_and(|m| m.look.ssao != current || m.view != state.view);
    let passes: Vec<(&str, &str)> = PASS_LABELS.into_iter().zip(PASS_HELP).collect();
    let costs = PassCosts {
        effect: "SSAO",
        passes: &passes,
        enabled: current.enabled,
        stale,
        did_not_run: "SSAO was off in the measured frame.",
    };
    pass_costs::cost_ui(ui, &mut state.profiling, &costs)
}
