//! CPU reference of the tone-mapping and colour-grading chain.
//!
//! The tone-map shader implements exactly these steps, in this order, on linear Rec. 709
//! RGB; the GPU tests compare its output with [`tonemap_pixel`] within 1/255.
//!
//! Notation: `c` is an RGB triple, operations are per channel unless stated, and
//! `spow(x, y)` means `x > 0 ? pow(x, y) : 0` (WGSL: `select(0.0, pow(x, y), x > 0.0)`),
//! which keeps `pow(0, 0)` and negative bases defined identically on CPU and GPU.
//!
//! 1. Exposure: `c = max(hdr, 0) * exp2(exposure_ev)` (negative HDR input is treated as 0).
//! 2. White balance: `c = W * c`, where `W = white_balance_matrix(temperature, tint)` is a
//!    row-major 3x3 matrix computed on the CPU and uploaded (`out[i] = Σ_j W[i][j] c[j]`;
//!    WGSL's `mat3x3` is column-major, so upload the transpose, or compute `c * W`).
//!    See [`white_balance_matrix`] for its formula.
//! 3. Tone curve: `c = clamp(curve(max(c, 0)), 0, 1)` with `curve` chosen by the operator:
//!    * `AcesFitted`: [`aces_fitted`] (Stephen Hill's fit, includes its own saturate);
//!    * `Reinhard`: [`reinhard_extended`]`(c, filmic_white_point)`;
//!    * `Filmic`: [`filmic_hable`]`(c, filmic_white_point)`;
//!    * `Linear`: identity (so the step is just the clamp).
//! 4. Saturation: `l = dot(c, (0.2126, 0.7152, 0.0722))`; `c = l + saturation * (c - l)`.
//! 5. Contrast around middle grey: `c = 0.18 * spow(c / 0.18, contrast)`.
//! 6. Lift / gamma / gain: `c = gain * (c + lift * (1 - c))`; `c = spow(c, 1 / gamma)`.
//! 7. `c = clamp(c, 0, 1)`: linear display RGB, which is then sRGB-encoded
//!    ([`srgb_encode`]) by the output format or the shader.
//! 8. The creative LUT, when the look names one (`grading.lut_file`) and `lut_mix > 0`
//!    ([`creative_lut`]): `e = srgb_encode(c)`; `e = clamp(mix(e, lut(e), lut_mix), 0, 1)`
//!    with `lut` the `.cube` table sampled trilinearly over its domain; `c = srgb_decode(e)`.
//!
//! With default grading and the `Linear` operator the chain is exactly the identity on
//! [0, 1] (the white-balance matrix is the identity to f32 precision at 0, 0).

use crate::settings::{GradingSettings, ToneMapSettings, ToneOperator};

/// Rec. 709 / sRGB luma weights (linear light).
pub const REC709_LUMA: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// Middle grey, the pivot of the contrast control.
pub const MIDDLE_GREY: f32 = 0.18;

/// CIE xy chromaticity of the D65 white point (x; y comes from
/// [`standard_illuminant_y`] so that temperature 0, tint 0 is exactly neutral).
pub const D65_X: f32 = 0.31271;

/// Linear Rec. 709 (sRGB primaries, D65) to CIE XYZ.
const RGB709_TO_XYZ: [[f64; 3]; 3] = [
    [0.412_456_4, 0.357_576_1, 0.180_437_5],
    [0.212_672_9, 0.715_152_2, 0.072_175_0],
    [0.019_333_9, 0.119_192_0, 0.950_304_1],
];

/// CIECAM02 chromatic-adaptation matrix (XYZ to LMS).
const CAT02: [[f64; 3]; 3] = [[0.7328, 0.4296, -0.1624], [-0.7036, 1.6975, 0.0061], [0.0030, 0.0136, 0.9834]];

/// Stephen Hill's sRGB => ACES input matrix (includes the RRT saturation step).
pub const ACES_INPUT_MAT: [[f32; 3]; 3] =
    [[0.59719, 0.35458, 0.04823], [0.07600, 0.90834, 0.01566], [0.02840, 0.13383, 0.83777]];

/// Stephen Hill's ODT => sRGB output matrix.
pub const ACES_OUTPUT_MAT: [[f32; 3]; 3] =
    [[1.60475, -0.53108, -0.07367], [-0.10208, 1.10813, -0.00605], [-0.00327, -0.07276, 1.07602]];

/// Hable (Uncharted 2) curve constants: shoulder strength, linear strength, linear angle,
/// toe strength, toe numerator, toe denominator.
pub const HABLE_A: f32 = 0.15;
pub const HABLE_B: f32 = 0.50;
pub const HABLE_C: f32 = 0.10;
pub const HABLE_D: f32 = 0.20;
pub const HABLE_E: f32 = 0.02;
pub const HABLE_F: f32 = 0.30;

/// Row-major 3x3 matrix times vector: `out[i] = Σ_j m[i][j] v[j]`.
pub fn mul_mat3(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

fn mul_mat3_f64(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn inverse_f64(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let [[a, b, c], [d, e, f], [g, h, i]] = *m;
    let co = [
        [e * i - f * h, c * h - b * i, b * f - c * e],
        [f * g - d * i, a * i - c * g, c * d - a * f],
        [d * h - e * g, b * g - a * h, a * e - b * d],
    ];
    let det = a * co[0][0] + b * co[1][0] + c * co[2][0];
    std::array::from_fn(|r| std::array::from_fn(|k| co[r][k] / det))
}

/// `x > 0 ? x^y : 0` — the `spow` of the module doc.
pub fn spow(x: f32, y: f32) -> f32 {
    if x > 0.0 { x.powf(y) } else { 0.0 }
}

/// Exact piecewise sRGB encoding (IEC 61966-2-1) of one linear value in [0, 1]:
/// `x <= 0.0031308 ? 12.92 x : 1.055 x^(1/2.4) - 0.055`.
pub fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.003_130_8 { 12.92 * linear } else { 1.055 * linear.powf(1.0 / 2.4) - 0.055 }
}

/// The inverse of [`srgb_encode`]: `e <= 0.04045 ? e / 12.92 : ((e + 0.055) / 1.055)^2.4`.
pub fn srgb_decode(encoded: f32) -> f32 {
    if encoded <= 0.040_45 { encoded / 12.92 } else { ((encoded.max(0.0) + 0.055) / 1.055).powf(2.4) }
}

/// Step 8 of the chain: the creative LUT on linear display RGB `c` in [0, 1], `mix` of it,
/// in display-encoded values (the LUT's input and output are sRGB-encoded).
pub fn creative_lut(c: [f32; 3], lut: &crate::cube_lut::CubeLut, mix: f32) -> [f32; 3] {
    creative_lut_encoded(c.map(srgb_encode), lut, mix).map(srgb_decode)
}

/// Step 8 on display-encoded values `encoded` (what the LUT reads and answers).
pub fn creative_lut_encoded(encoded: [f32; 3], lut: &crate::cube_lut::CubeLut, mix: f32) -> [f32; 3] {
    let looked_up = lut.sample(encoded);
    std::array::from_fn(|i| (encoded[i] + (looked_up[i] - encoded[i]) * mix).clamp(0.0, 1.0))
}

/// y of the CIE standard-illuminant (daylight) series at chromaticity x, as Unity's
/// `StandardIlluminantY`: `2.87 x - 3 x² - 0.27509507`.
pub fn standard_illuminant_y(x: f32) -> f32 {
    2.87 * x - 3.0 * x * x - 0.275_095_07
}

/// CIE xy chromaticity (at luminance Y = 1) to CAT02 LMS.
fn xy_to_lms(x: f64, y: f64) -> [f64; 3] {
    let xyz = [x / y, 1.0, (1.0 - x - y) / y];
    std::array::from_fn(|i| (0..3).map(|k| CAT02[i][k] * xyz[k]).sum())
}

/// White-balance matrix for `temperature` and `tint` (each -100..100), row-major,
/// applied to linear Rec. 709 RGB as `out = W * rgb`. Identity at (0, 0).
///
/// The method (Unity's `ColorBalanceToLMSCoeffs`, von Kries adaptation in CAT02 LMS):
///
/// ```text
/// t1 = temperature / 65;  t2 = tint / 65
/// x  = 0.31271 - t1 * (t1 < 0 ? 0.1 : 0.05)
/// y  = standard_illuminant_y(x) + t2 * 0.05        // 2.87x - 3x² - 0.27509507
/// w_src = LMS(x, y)                                // illuminant to neutralise
/// w_d65 = LMS(0.31271, standard_illuminant_y(0.31271))
/// LMS(x, y) = CAT02 * (x / y, 1, (1 - x - y) / y)
/// W = M⁻¹ * diag(w_d65 / w_src) * M,  M = CAT02 * RGB709_TO_XYZ
/// ```
///
/// Positive temperature lowers the illuminant's x (a bluer light), which the adaptation
/// neutralises, so the image gets warmer; positive tint raises y (a greener light), so the
/// image gets more magenta. Computed in f64 and rounded to f32.
pub fn white_balance_matrix(temperature: f32, tint: f32) -> [[f32; 3]; 3] {
    // D65 adapted to D65: the identity, exactly (computed, it is off by rounding),
    // so that the shaders can compile the matrix out (`TONE_WHITE_BALANCE`).
    if temperature == 0.0 && tint == 0.0 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    let t1 = temperature / 65.0;
    let t2 = tint / 65.0;
    let x = D65_X - t1 * if t1 < 0.0 { 0.1 } else { 0.05 };
    let y = standard_illuminant_y(x) + t2 * 0.05;
    let w_src = xy_to_lms(x as f64, y as f64);
    let w_d65 = xy_to_lms(D65_X as f64, standard_illuminant_y(D65_X) as f64);
    let scale: [f64; 3] = std::array::from_fn(|i| w_d65[i] / w_src[i]);

    let m = mul_mat3_f64(&CAT02, &RGB709_TO_XYZ);
    let m_inv = inverse_f64(&m);
    let scaled_m: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| scale[i] * m[i][j]));
    let w = mul_mat3_f64(&m_inv, &scaled_m);
    std::array::from_fn(|i| std::array::from_fn(|j| w[i][j] as f32))
}

/// Stephen Hill's ACES fit: `saturate(OUT * rrt_odt(IN * c))` with
/// `rrt_odt(v) = (v (v + 0.0245786) - 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081)`
/// per channel ([`ACES_INPUT_MAT`], [`ACES_OUTPUT_MAT`]).
pub fn aces_fitted(x: [f32; 3]) -> [f32; 3] {
    let v = mul_mat3(&ACES_INPUT_MAT, x);
    let v = v.map(|v| {
        let a = v * (v + 0.024_578_6) - 0.000_090_537;
        let b = v * (0.983_729 * v + 0.432_951) + 0.238_081;
        a / b
    });
    mul_mat3(&ACES_OUTPUT_MAT, v).map(|c| c.clamp(0.0, 1.0))
}

/// Extended Reinhard per channel: `x (1 + x / w²) / (1 + x)`, which maps `w` to 1.
/// Not clamped (values above `w` exceed 1); expects `x >= 0`.
pub fn reinhard_extended(x: [f32; 3], white: f32) -> [f32; 3] {
    let w2 = white * white;
    x.map(|x| x * (1.0 + x / w2) / (1.0 + x))
}

/// The Hable / Uncharted 2 curve `h(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F`.
pub fn hable(x: f32) -> f32 {
    let (a, b, c, d, e, f) = (HABLE_A, HABLE_B, HABLE_C, HABLE_D, HABLE_E, HABLE_F);
    (x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f) - e / f
}

/// Hable filmic curve per channel, normalised so that `white` maps to 1:
/// `h(x) / h(white)`. Not clamped; expects `x >= 0`.
pub fn filmic_hable(x: [f32; 3], white: f32) -> [f32; 3] {
    let hw = hable(white);
    x.map(|x| hable(x) / hw)
}

/// Step 3 of the chain: the operator's curve on `max(c, 0)`, clamped to [0, 1].
pub fn tone_curve(c: [f32; 3], operator: ToneOperator, white_point: f32) -> [f32; 3] {
    let c = c.map(|v| v.max(0.0));
    let c = match operator {
        ToneOperator::AcesFitted => aces_fitted(c),
        ToneOperator::Reinhard => reinhard_extended(c, white_point),
        ToneOperator::Filmic => filmic_hable(c, white_point),
        ToneOperator::Linear => c,
    };
    c.map(|v| v.clamp(0.0, 1.0))
}

/// Steps 4–7 of the chain (saturation, contrast, lift/gamma/gain, clamp) on a
/// tone-mapped colour.
pub fn grade(c: [f32; 3], grading: &GradingSettings) -> [f32; 3] {
    // 4) saturation around Rec. 709 luma
    let l = c[0] * REC709_LUMA[0] + c[1] * REC709_LUMA[1] + c[2] * REC709_LUMA[2];
    let c = c.map(|v| l + grading.saturation * (v - l));
    // 5) contrast around middle grey
    let c = c.map(|v| MIDDLE_GREY * spow(v / MIDDLE_GREY, grading.contrast));
    // 6) lift / gamma / gain
    let c: [f32; 3] = std::array::from_fn(|i| {
        let v = grading.gain[i] * (c[i] + grading.lift[i] * (1.0 - c[i]));
        spow(v, 1.0 / grading.gamma[i])
    });
    // 7) clamp
    c.map(|v| v.clamp(0.0, 1.0))
}

/// The whole chain (see the module doc) for one pixel: HDR linear Rec. 709 in, linear
/// display RGB in [0, 1] out (before sRGB encoding).
pub fn tonemap_pixel(hdr_linear_rgb: [f32; 3], tonemap: &ToneMapSettings, grading: &GradingSettings) -> [f32; 3] {
    let wb = white_balance_matrix(grading.temperature, grading.tint);
    tonemap_pixel_with_white_balance(hdr_linear_rgb, tonemap, grading, &wb)
}

/// [`tonemap_pixel`] with a precomputed white-balance matrix (what the GPU receives), for
/// evaluating many pixels.
pub fn tonemap_pixel_with_white_balance(
    hdr_linear_rgb: [f32; 3],
    tonemap: &ToneMapSettings,
    grading: &GradingSettings,
    white_balance: &[[f32; 3]; 3],
) -> [f32; 3] {
    // 1) exposure
    let k = tonemap.exposure_ev.exp2();
    let c = hdr_linear_rgb.map(|v| v.max(0.0) * k);
    // 2) white balance
    let c = mul_mat3(white_balance, c);
    // 3) tone curve
    let c = tone_curve(c, tonemap.operator, tonemap.filmic_white_point);
    // 4–7) grading
    grade(c, grading)
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default, clippy::type_complexity)]
mod tests {
    use super::*;
    use crate::settings::Choice;

    fn linear_settings() -> ToneMapSettings {
        ToneMapSettings { operator: ToneOperator::Linear, ..ToneMapSettings::default() }
    }

    fn grid() -> impl Iterator<Item = f32> {
        (0..=10_000).map(|i| i as f32 * 0.01) // 0..=100
    }

    #[test]
    fn identity_settings_map_mid_grey_sensibly() {
        let g = GradingSettings::default();
        // Linear operator + neutral grading is the identity on [0, 1].
        for v in [0.0, 0.18, 0.5, 1.0] {
            let out = tonemap_pixel([v; 3], &linear_settings(), &g);
            for c in out {
                assert!((c - v).abs() < 1e-5, "{v} -> {out:?}");
            }
        }
        let out = tonemap_pixel([0.2, 0.5, 0.8], &linear_settings(), &g);
        for (o, e) in out.iter().zip([0.2, 0.5, 0.8]) {
            assert!((o - e).abs() < 1e-5, "{out:?}");
        }
        // Every operator keeps grey neutral and maps mid-grey to a mid-dark grey.
        for op in ToneOperator::ALL.iter().copied() {
            let t = ToneMapSettings { operator: op, ..ToneMapSettings::default() };
            let out = tonemap_pixel([0.18; 3], &t, &g);
            assert!((out[0] - out[1]).abs() < 1e-3 && (out[1] - out[2]).abs() < 1e-3, "{op:?} {out:?}");
            assert!(out[1] > 0.05 && out[1] < 0.3, "{op:?} {out:?}");
            // Display brightness of mid-grey is a sensible ~0.3..0.6 in sRGB.
            let s = srgb_encode(out[1]);
            assert!(s > 0.25 && s < 0.6, "{op:?} sRGB {s}");
        }
    }

    #[test]
    fn curves_are_monotonic() {
        let w = ToneMapSettings::FILMIC_WHITE_POINT.default;
        let curves: [(&str, Box<dyn Fn(f32) -> f32>); 4] = [
            ("aces", Box::new(|x| aces_fitted([x; 3])[1])),
            ("reinhard", Box::new(move |x| reinhard_extended([x; 3], w)[1])),
            ("filmic", Box::new(move |x| filmic_hable([x; 3], w)[1])),
            ("linear", Box::new(|x| tone_curve([x; 3], ToneOperator::Linear, w)[1])),
        ];
        for (name, f) in &curves {
            let mut prev = f(0.0);
            for x in grid() {
                let y = f(x);
                assert!(y >= prev, "{name} not monotonic at {x}: {y} < {prev}");
                prev = y;
            }
        }
        // Per channel for coloured input too (Reinhard / Hable are per channel).
        for x in grid() {
            let a = reinhard_extended([x, 0.5 * x, 2.0 * x], 4.0);
            let b = reinhard_extended([x + 0.01, 0.5 * (x + 0.01), 2.0 * (x + 0.01)], 4.0);
            assert!((0..3).all(|i| b[i] >= a[i]));
        }
    }

    #[test]
    fn aces_endpoints() {
        assert_eq!(aces_fitted([0.0; 3]), [0.0; 3]);
        let hi = aces_fitted([100.0; 3]);
        assert!(hi.iter().all(|&c| c > 0.99), "{hi:?}");
        let very_hi = aces_fitted([1.0e4; 3]);
        assert!(very_hi.iter().all(|&c| c > 0.999 && c <= 1.0), "{very_hi:?}");
    }

    #[test]
    fn white_point_maps_to_one() {
        for w in [1.0, 4.0, 11.2, 20.0] {
            let f = filmic_hable([w; 3], w);
            assert!(f.iter().all(|&c| (c - 1.0).abs() < 1e-5), "{w}: {f:?}");
            let r = reinhard_extended([w; 3], w);
            assert!(r.iter().all(|&c| (c - 1.0).abs() < 1e-5), "{w}: {r:?}");
        }
        assert!(hable(0.0).abs() < 1e-7);
    }

    #[test]
    fn white_balance_identity_at_zero() {
        let m = white_balance_matrix(0.0, 0.0);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert_eq!(m[i][j], e, "{m:?}");
            }
        }
    }

    #[test]
    fn positive_temperature_is_warmer() {
        let ratio = |t: f32| {
            let c = mul_mat3(&white_balance_matrix(t, 0.0), [1.0; 3]);
            c[0] / c[2]
        };
        assert!(ratio(50.0) > ratio(0.0) + 0.05);
        assert!(ratio(-50.0) < ratio(0.0) - 0.05);
        assert!(ratio(100.0) > ratio(50.0));
        // Positive tint is more magenta: green drops relative to red and blue.
        let c = mul_mat3(&white_balance_matrix(0.0, 50.0), [1.0; 3]);
        assert!(c[1] < c[0] && c[1] < c[2], "{c:?}");
    }

    #[test]
    fn srgb_encode_known_values() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_encode(0.18) - 0.461_356).abs() < 1e-4);
        // Continuous at the knee.
        let k = 0.003_130_8;
        assert!((srgb_encode(k) - srgb_encode(k + 1e-7)).abs() < 1e-5);
    }

    #[test]
    fn grading_controls_behave() {
        let t = linear_settings();
        let mut g = GradingSettings::default();
        g.saturation = 0.0;
        let out = tonemap_pixel([0.8, 0.2, 0.1], &t, &g);
        assert!((out[0] - out[1]).abs() < 1e-6 && (out[1] - out[2]).abs() < 1e-6);
        let mut g = GradingSettings::default();
        g.contrast = 2.0;
        assert!((tonemap_pixel([0.18; 3], &t, &g)[0] - 0.18).abs() < 1e-6);
        assert!(tonemap_pixel([0.09; 3], &t, &g)[0] < 0.09);
        let mut g = GradingSettings::default();
        g.lift = [0.1; 3];
        assert!((tonemap_pixel([0.0; 3], &t, &g)[0] - 0.1).abs() < 1e-6);
        assert!((tonemap_pixel([1.0; 3], &t, &g)[0] - 1.0).abs() < 1e-6);
        let mut g = GradingSettings::default();
        g.gamma = [2.0; 3];
        assert!((tonemap_pixel([0.25; 3], &t, &g)[0] - 0.5).abs() < 1e-6);
        // Exposure: +1 EV doubles.
        let t1 = ToneMapSettings { exposure_ev: 1.0, ..linear_settings() };
        assert!((tonemap_pixel([0.2; 3], &t1, &GradingSettings::default())[0] - 0.4).abs() < 1e-6);
        // Output is always in [0, 1], even for extreme input and settings.
        let mut g = GradingSettings::default();
        g.saturation = 2.0;
        g.gain = [4.0; 3];
        g.lift = [-0.5; 3];
        g.temperature = 100.0;
        for op in ToneOperator::ALL.iter().copied() {
            let t = ToneMapSettings { operator: op, exposure_ev: 10.0, filmic_white_point: 1.0 };
            for hdr in [[0.0, 0.0, 0.0], [1e4, 0.0, 0.0], [-1.0, 5.0, 0.1]] {
                let out = tonemap_pixel(hdr, &t, &g);
                assert!(out.iter().all(|c| (0.0..=1.0).contains(c)), "{op:?} {out:?}");
            }
        }
    }
}
