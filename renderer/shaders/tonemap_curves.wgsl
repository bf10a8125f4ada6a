// tonemap_curves.wgsl — HDR to display: exposure, white balance, tone curve, then colour
// grading (`tonemap_graded`; tonemap_lut.wgsl's `tonemap_color` adds the creative LUT). The order and every formula match the CPU reference in
// renderer/src/reference/tonemap.rs, which the tests compare against. Used by the tone-mapping
// pass and by the depth-of-field composite when it writes the output directly.


const OP_ACES_FITTED: u32 = 0u;
const OP_REINHARD: u32 = 1u;
const OP_FILMIC: u32 = 2u;

fn aces_fitted(color: vec3<f32>) -> vec3<f32> {
    // Stephen Hill's fit: sRGB -> ACES input, RRT + ODT rational fit, back to sRGB.
    let aces_input = mat3x3<f32>(
        vec3<f32>(0.59719, 0.07600, 0.02840),
        vec3<f32>(0.35458, 0.90834, 0.13383),
        vec3<f32>(0.04823, 0.01566, 0.83777));
    let aces_output = mat3x3<f32>(
        vec3<f32>(1.60475, -0.10208, -0.00327),
        vec3<f32>(-0.53108, 1.10813, -0.07276),
        vec3<f32>(-0.07367, -0.00605, 1.07602));
    let v = aces_input * color;
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return clamp(aces_output * (a / b), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn reinhard_extended(x: vec3<f32>, white: f32) -> vec3<f32> {
    return x * (1.0 + x / (white * white)) / (1.0 + x);
}

fn hable_partial(x: vec3<f32>) -> vec3<f32> {
    let a = 0.15; let b = 0.50; let c = 0.10; let d = 0.20; let e = 0.02; let f = 0.30;
    return ((x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f)) - e / f;
}

fn filmic_hable(x: vec3<f32>, white: f32) -> vec3<f32> {
    return hable_partial(x) / hable_partial(vec3<f32>(white));
}

// pow that is 0 for x <= 0 (WGSL leaves pow(0, y) undefined), as the CPU reference's spow.
fn spow(x: vec3<f32>, y: vec3<f32>) -> vec3<f32> {
    return select(vec3<f32>(0.0), pow(max(x, vec3<f32>(1e-30)), y), x > vec3<f32>(0.0));
}

// Switches (renderer/src/switches.rs): TONE_CURVE -1 reads the curve from the uniform, 0..3
// compiles in that curve alone; TONE_CONTRAST and TONE_GAMMA false compile out the power
// curves. lavapipe evaluates every side of a uniform branch, so the general pipeline pays
// for all three curves. TONE_WHITE_BALANCE and TONE_LIFT_GAIN false compile out a white
// balance that is the identity and a neutral lift and gain, which leave every value as it
// is (1 x + 0 y + 0 z is x, and 1 (c + 0 (1 - c)) is c, for finite values); together they
// are about 10 % of the fused composite on lavapipe (uniform reads and arithmetic per pixel).
override TONE_CURVE: i32 = -1;
override TONE_CONTRAST: bool = true;
override TONE_GAMMA: bool = true;
override TONE_WHITE_BALANCE: bool = true;
override TONE_LIFT_GAIN: bool = true;
// Exposure, white balance, the tone curve and the grade: linear display RGB in [0, 1]
// (tonemap_lut.wgsl's `tonemap_color` adds the creative LUT).
fn tonemap_graded(hdr: vec3<f32>) -> vec3<f32> {
    var c = max(hdr, vec3<f32>(0.0)) * frame.tone.exposure_scale;
    if (TONE_WHITE_BALANCE) {
        c = vec3<f32>(dot(frame.tone.white_balance_row0.xyz, c), dot(frame.tone.white_balance_row1.xyz, c), dot(frame.tone.white_balance_row2.xyz, c));
    }
    c = max(c, vec3<f32>(0.0));
    let op = select(frame.tone.curve, u32(max(TONE_CURVE, 0)), TONE_CURVE >= 0);
    if (op == OP_ACES_FITTED) {
        c = aces_fitted(c);
    } else if (op == OP_REINHARD) {
        c = reinhard_extended(c, frame.tone.white_point);
    } else if (op == OP_FILMIC) {
        c = filmic_hable(c, frame.tone.white_point);
    }
    c = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let luma = dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
    c = vec3<f32>(luma) + (c - vec3<f32>(luma)) * frame.tone.saturation;
    // The two power curves only where they change something (the default grading has
    // contrast 1 and gamma 1): each is an exp and a log per channel on a software
    // rasteriser. The branches are uniform across the frame.
    if (TONE_CONTRAST && frame.tone.contrast != 1.0) {
        c = 0.18 * spow(c / 0.18, vec3<f32>(frame.tone.contrast));
    }
    if (TONE_LIFT_GAIN) {
        c = frame.tone.gain.rgb * (c + frame.tone.lift.rgb * (vec3<f32>(1.0) - c));
    }
    if (TONE_GAMMA && any(frame.tone.inv_gamma.rgb != vec3<f32>(1.0))) {
        c = spow(c, frame.tone.inv_gamma.rgb);
    }
    return clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
}
