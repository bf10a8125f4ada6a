//! Shader switches: pipeline-overridable constants (WGSL `override`) that compile out the
//! work a frame's uniforms switch off.
//!
//! A software rasteriser such as lavapipe runs both sides of every branch, a uniform one
//! too: it shades eight pixels at once and only masks what the branch leaves out. A shader
//! that tests `frame.shadows.translucent < 0.5` therefore still pays for the translucent
//! shadow lookup when translucent shadows are off. Each switch here is such a test lifted to
//! an `override` that is `true` (the uniform decides at run time) by default. A pipeline
//! built with the switch `false` has the work compiled out (the driver folds the constant
//! branch away).
//!
//! [`ShaderSwitches::of`] derives every switch from the uniforms the frame uploads, with the
//! shader's own test, so a specialised pipeline gives exactly the pixels the general one
//! does. Two switches have no run-time test behind them: `TONE_WHITE_BALANCE` and
//! `TONE_LIFT_GAIN` are off where the work leaves every value exactly as it is (the identity
//! matrix; a lift of 0 and a gain of 1), which is the same guarantee. [`PipelineVariants`]
//! keeps one pipeline per combination a pass has seen. It builds each the first time it is
//! needed, and falls back to the general pipeline if that fails.

use std::collections::{HashMap, HashSet};

use crate::gpu::capture_errors;
use crate::settings::SsaoSettings;
use crate::shader::Source;
use crate::uniforms::FrameUniforms;

/// Every switch of the frame's shaders. `true` leaves the work in; `false` compiles it out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderSwitches {
    /// shadow_read.wgsl `SUN_SHADOWS`: the sun's shadow maps are read (`shadows.sun_on`).
    pub sun_shadows: bool,
    /// shadow_read.wgsl `SUN_PCF_KERNEL`: the sun's four-tap PCF kernel, not a single
    /// bilinear comparison (`shadows.sun_pcf_texels` of at least 0.01 texels).
    pub sun_pcf_kernel: bool,
    /// shadow_read.wgsl `SPOT_PCF_KERNEL`: the same for the shadowed spot light.
    pub spot_pcf_kernel: bool,
    /// shadow_read.wgsl `TRANSLUCENT_SHADOWS`: the translucent shadow test
    /// (`shadows.translucent`).
    pub translucent_shadows: bool,
    /// deferred_sun.wgsl `SSAO`: the SSAO term is upsampled and applied (`ao.enabled`).
    pub ssao: bool,
    /// common.wgsl `AMBIENT_SPECULAR`: the ambient reflection (`ambient_specular` above 0).
    pub ambient_specular: bool,
    /// tonemap_curves.wgsl `TONE_CURVE`: the tone curve (`tone.curve`, `OP_*`).
    pub tone_curve: u32,
    /// tonemap_curves.wgsl `TONE_CONTRAST`: the contrast power curve (`tone.contrast` not 1).
    pub tone_contrast: bool,
    /// tonemap_curves.wgsl `TONE_GAMMA`: the gamma power curve (`tone.inv_gamma` not 1).
    pub tone_gamma: bool,
    /// tonemap_curves.wgsl `TONE_WHITE_BALANCE`: the white-balance matrix (not the identity,
    /// which it is exactly at temperature and tint 0).
    pub tone_white_balance: bool,
    /// tonemap_curves.wgsl `TONE_LIFT_GAIN`: the lift and gain grade (`tone.lift` not 0 or
    /// `tone.gain` not 1).
    pub tone_lift_gain: bool,
    /// tonemap_curves.wgsl `TONE_CREATIVE_LUT`: the creative LUT (`tone.lut_mix` above 0,
    /// which it is only while the renderer holds a LUT).
    pub tone_creative_lut: bool,
    /// ssao.wgsl `SSAO_FALLOFF_POWER`: the falloff's `pow` (exponent not 1).
    pub ssao_falloff_power: bool,
    /// gbuffer_read.wgsl `EMISSIVE_TARGET`: the G-buffer's emissive target is fetched
    /// (`emissive_target`: some material writes emission or baked occlusion into it).
    pub emissive_target: bool,
    /// ssao.wgsl `SSAO_SET_TERMS`: the blur also blurs the wide and tight sets' terms
    /// (`debug_view` is `ssao-wide` or `ssao-tight`, the views that show them).
    pub ssao_set_terms: bool,
    /// environment_read.wgsl `ENVIRONMENT`: the environment lights the frame
    /// (`environment.on`), not the flat ambient. Specialised both ways: 1 compiles the flat
    /// ambient out, 0 the environment (the general pipeline's 2 tests the uniform).
    pub environment: bool,
}

impl ShaderSwitches {
    /// The switches a frame with these uniforms needs: each is the shader's own run-time
    /// test of the uniform, so the specialised pipelines draw the same pixels.
    pub fn of(frame: &FrameUniforms, ssao: &SsaoSettings) -> ShaderSwitches {
        let shadows = &frame.shadows;
        let tone = &frame.tone;
        ShaderSwitches {
            sun_shadows: !below(shadows.sun_on, 0.5),
            sun_pcf_kernel: !below(shadows.sun_pcf_texels, 0.01),
            spot_pcf_kernel: !below(shadows.spot_pcf_texels, 0.01),
            translucent_shadows: !below(shadows.translucent, 0.5),
            ssao: frame.ao.enabled > 0.5,
            ambient_specular: !at_most(frame.ambient_specular, 0.0),
            tone_curve: tone.curve,
            tone_contrast: tone.contrast != 1.0,
            tone_gamma: tone.inv_gamma.truncate() != glam::Vec3::ONE,
            tone_white_balance: [tone.white_balance_row0, tone.white_balance_row1, tone.white_balance_row2]
                != [glam::Vec4::X, glam::Vec4::Y, glam::Vec4::Z],
            tone_lift_gain: tone.lift.truncate() != glam::Vec3::ZERO || tone.gain.truncate() != glam::Vec3::ONE,
            tone_creative_lut: tone.lut_mix > 0.0,
            ssao_falloff_power: ssao.falloff_exponent != 1.0,
            emissive_target: !at_most(frame.emissive_target, 0.5),
            ssao_set_terms: [crate::DebugView::SsaoWide, crate::DebugView::SsaoTight]
                .iter()
                .any(|v| v.shader_id() == frame.debug_view),
            environment: frame.environment.on > 0.5,
        }
    }

    /// The WGSL override names, in [`ShaderSwitches::constants`] order.
    pub const NAMES: [&'static str; 16] = [
        "SUN_SHADOWS",
        "SUN_PCF_KERNEL",
        "SPOT_PCF_KERNEL",
        "TRANSLUCENT_SHADOWS",
        "SSAO",
        "AMBIENT_SPECULAR",
        "TONE_CURVE",
        "TONE_CONTRAST",
        "TONE_GAMMA",
        "TONE_WHITE_BALANCE",
        "TONE_LIFT_GAIN",
        "TONE_CREATIVE_LUT",
        "SSAO_FALLOFF_POWER",
        "EMISSIVE_TARGET",
        "SSAO_SET_TERMS",
        "ENVIRONMENT",
    ];

    /// Every switch as (WGSL override name, value).
    pub fn constants(&self) -> [(&'static str, i32); 16] {
        let b = i32::from;
        let values = [
            b(self.sun_shadows),
            b(self.sun_pcf_kernel),
            b(self.spot_pcf_kernel),
            b(self.translucent_shadows),
            b(self.ssao),
            b(self.ambient_specular),
            self.tone_curve as i32,
            b(self.tone_contrast),
            b(self.tone_gamma),
            b(self.tone_white_balance),
            b(self.tone_lift_gain),
            b(self.tone_creative_lut),
            b(self.ssao_falloff_power),
            b(self.emissive_target),
            b(self.ssao_set_terms),
            b(self.environment),
        ];
        std::array::from_fn(|i| (Self::NAMES[i], values[i]))
    }
}

/// The shaders' tests `x < limit` and `x <= limit`, whose negation is not `x >= limit` for a
/// NaN: a switch is on exactly where the shader's test does not skip the work.
fn below(x: f32, limit: f32) -> bool {
    x < limit
}

fn at_most(x: f32, limit: f32) -> bool {
    x <= limit
}

/// The switches a module declares, as (name, value), in [`ShaderSwitches::constants`] order.
type Key = Vec<(&'static str, i32)>;

type Build = Box<dyn Fn(&[(&str, f64)]) -> wgpu::RenderPipeline + Send + Sync>;

/// One pipeline of a pass in every switch combination it has drawn with: the general one
/// (every switch left to the uniforms), built with the pass, and the specialised ones, built
/// on first use by [`PipelineVariants::select`].
pub struct PipelineVariants {
    device: wgpu::Device,
    label: String,
    /// The switches the module declares (passing one it does not is an error).
    declared: Vec<&'static str>,
    /// Builds the pipeline with these override constants (on top of the pass's own).
    build: Build,
    general: wgpu::RenderPipeline,
    specialised: HashMap<Key, wgpu::RenderPipeline>,
    /// Combinations whose pipeline failed to build (logged once; the general one draws).
    failed: HashSet<Key>,
    /// What [`PipelineVariants::pipeline`] gives: None for the general pipeline.
    current: Option<Key>,
}

impl PipelineVariants {
    /// `build` makes the pipeline from `source`'s module with the constants it is given.
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        source: &Source,
        build: impl Fn(&[(&str, f64)]) -> wgpu::RenderPipeline + Send + Sync + 'static,
    ) -> Result<PipelineVariants, crate::gpu::GpuError> {
        let text = source.text();
        let declared =
            ShaderSwitches::NAMES.into_iter().filter(|name| text.contains(&format!("override {name}:"))).collect();
        let general = capture_errors(device, &format!("creating the {label} pipeline"), || build(&[]))?;
        Ok(PipelineVariants {
            device: device.clone(),
            label: label.to_owned(),
            declared,
            build: Box::new(build),
            general,
            specialised: HashMap::new(),
            failed: HashSet::new(),
            current: None,
        })
    }

    /// Draw with the pipeline specialised for `switches` from now on (built now if this is
    /// its first use), or with the general one for None. If building it fails, the error is
    /// logged and the general pipeline, which gives the same pixels, is used instead.
    pub fn select(&mut self, switches: Option<&ShaderSwitches>) {
        let Some(switches) = switches else {
            self.current = None;
            return;
        };
        let key: Key = switches.constants().into_iter().filter(|(name, _)| self.declared.contains(name)).collect();
        if key.is_empty() || self.failed.contains(&key) {
            self.current = None;
            return;
        }
        if !self.specialised.contains_key(&key) {
            let constants: Vec<(&str, f64)> = key.iter().map(|&(name, value)| (name, f64::from(value))).collect();
            let what = format!("specialising the {} pipeline", self.label);
            match capture_errors(&self.device, &what, || (self.build)(&constants)) {
                Ok(pipeline) => {
                    self.specialised.insert(key.clone(), pipeline);
                }
                Err(_) => {
                    // capture_errors has logged it; the general pipeline draws the same.
                    self.failed.insert(key);
                    self.current = None;
                    return;
                }
            }
        }
        self.current = Some(key);
    }

    /// The pipeline to draw with.
    pub fn pipeline(&self) -> &wgpu::RenderPipeline {
        self.current.as_ref().and_then(|key| self.specialised.get(key)).unwrap_or(&self.general)
    }
}
