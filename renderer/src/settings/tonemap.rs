//! Exposure, the tone curve and colour grading (see `reference::tonemap` for the exact
//! maths the shader and the tests share).

use serde::{Deserialize, Serialize};

use super::param::{Choice, ChoiceVariant, Stage, choice_field, look_section};

/// Tone curve applied after exposure and white balance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ToneOperator {
    /// Stephen Hill's fit of the ACES RRT + sRGB ODT.
    #[default]
    AcesFitted,
    /// Extended Reinhard, with `filmic_white_point` mapped to white.
    Reinhard,
    /// John Hable's Uncharted 2 filmic curve, with `filmic_white_point` mapped to white.
    Filmic,
    /// No curve: values are clamped to [0, 1].
    Linear,
}

impl Choice for ToneOperator {
    const ALL: &'static [ToneOperator] =
        &[ToneOperator::AcesFitted, ToneOperator::Reinhard, ToneOperator::Filmic, ToneOperator::Linear];
    const VARIANTS: &'static [ChoiceVariant] = &[
        ChoiceVariant {
            name: "AcesFitted",
            label: "ACES (fitted)",
            help: "Stephen Hill's fit of the ACES reference rendering and sRGB output transforms: \
                   filmic contrast and a gentle highlight roll-off",
        },
        ChoiceVariant {
            name: "Reinhard",
            label: "Reinhard (extended)",
            help: "Extended Reinhard per channel: soft, low-contrast; the white point maps to 1",
        },
        ChoiceVariant {
            name: "Filmic",
            label: "Filmic (Hable)",
            help: "John Hable's Uncharted 2 curve, normalised so the white point maps to 1",
        },
        ChoiceVariant { name: "Linear", label: "Linear (clamp)", help: "No tone curve: values above 1 clip to white" },
    ];
}
choice_field!(ToneOperator);

impl ToneOperator {
    /// Human-readable name for a UI.
    pub fn label(self) -> &'static str {
        self.variant().label
    }

    /// Tooltip text for a UI.
    pub fn help(self) -> &'static str {
        self.variant().help
    }

    /// Whether `filmic_white_point` affects this operator.
    pub fn uses_white_point(self) -> bool {
        matches!(self, ToneOperator::Reinhard | ToneOperator::Filmic)
    }
}

look_section! {
    /// Exposure and tone-curve settings.
    pub struct ToneMapSettings in "tonemap" {
        operator: ToneOperator = OPERATOR: ChoiceParam<ToneOperator> {
            label: "Operator",
            default: ToneOperator::AcesFitted,
            keyable: false,
            stage: Stage::ToneMap,
            help: "The tone curve that maps scene-linear HDR to the display",
        },
        exposure_ev: f32 = EXPOSURE_EV: FloatParam {
            label: "Exposure",
            unit: "EV",
            min: -10.0,
            max: 10.0,
            default: 0.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "Exposure compensation in stops: each +1 doubles the scene brightness before the tone curve",
        },
        filmic_white_point: f32 = FILMIC_WHITE_POINT: FloatParam {
            label: "White point",
            unit: "linear scene value",
            min: 1.0,
            max: 20.0,
            default: 11.2,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "Linear scene value (after exposure) that maps to white with the Filmic and Reinhard operators",
        },
    }
}

look_section! {
    /// Colour grading applied after the tone curve.
    pub struct GradingSettings in "grading" {
        temperature: f32 = TEMPERATURE: FloatParam {
            label: "Temperature",
            unit: "",
            min: -100.0,
            max: 100.0,
            default: 0.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "White-balance shift: negative is cooler (bluer), positive warmer (more orange)",
        },
        tint: f32 = TINT: FloatParam {
            label: "Tint",
            unit: "",
            min: -100.0,
            max: 100.0,
            default: 0.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "White-balance tint: negative is greener, positive more magenta",
        },
        saturation: f32 = SATURATION: FloatParam {
            label: "Saturation",
            unit: "factor",
            min: 0.0,
            max: 2.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "Colour saturation around Rec. 709 luma: 0 is greyscale, 1 unchanged",
        },
        contrast: f32 = CONTRAST: FloatParam {
            label: "Contrast",
            unit: "factor",
            min: 0.0,
            max: 2.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "Contrast around middle grey (0.18): 1 is unchanged, above 1 more contrast",
        },
        lift: [f32; 3] = LIFT: Float3Param {
            label: "Lift",
            unit: "offset",
            min: -0.5,
            max: 0.5,
            default: [0.0, 0.0, 0.0],
            keyable: false,
            stage: Stage::ToneMap,
            help: "Raises (or lowers) the shadows per channel while leaving white in place",
        },
        gamma: [f32; 3] = GAMMA: Float3Param {
            label: "Gamma",
            unit: "exponent",
            min: 0.2,
            max: 5.0,
            default: [1.0, 1.0, 1.0],
            keyable: false,
            stage: Stage::ToneMap,
            help: "Midtone adjustment per channel: above 1 brightens the midtones",
        },
        gain: [f32; 3] = GAIN: Float3Param {
            label: "Gain",
            unit: "multiplier",
            min: 0.0,
            max: 4.0,
            default: [1.0, 1.0, 1.0],
            keyable: false,
            stage: Stage::ToneMap,
            help: "Scales the highlights per channel",
        },
        lut_mix: f32 = LUT_MIX: FloatParam {
            label: "LUT mix",
            unit: "",
            min: 0.0,
            max: 1.0,
            default: 1.0,
            logarithmic: false,
            keyable: true,
            stage: Stage::ToneMap,
            help: "How much of the creative LUT (grading.lut_file) the picture takes: 0 none, 1 all of it, blended in display (sRGB) values",
        },
    }
    extra {
        /// The creative 3D LUT (`.cube`), applied after grading to the display-encoded
        /// (sRGB) values as Unity's and Godot's colour-grading LUT slots do: relative to the
        /// look file (as saved), or absolute; empty for none.
        lut_file: String = String::new(),
    }
}

impl GradingSettings {
    /// The creative LUT's path: `lut_file` joined to the folder of the look file
    /// `look_path` (when the look came from a file and `lut_file` is relative). None when
    /// no LUT is named.
    pub fn resolved_lut_file(&self, look_path: Option<&std::path::Path>) -> Option<std::path::PathBuf> {
        super::resolve_look_relative(&self.lut_file, look_path)
    }
}
