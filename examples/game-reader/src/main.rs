//! An example of how a game runtime reads lookdev's game export (`*.game.ron`, specified in
//! `docs/game-export.md`) with serde + ron alone: the types below are the runtime's own
//! copy of the format, not lookdev's.
//!
//! ```text
//! lookdev-game-reader presets/exports/warm-dusk.game.ron
//! ```
//!
//! It checks the `format` name and refuses a `format_version` newer than it knows (before
//! the strict parse, so the message says why), then prints a summary.

use std::process::ExitCode;

use serde::Deserialize;

/// The format name this reader understands.
const FORMAT: &str = "lookdev.game";

/// The newest format version this reader understands.
const FORMAT_VERSION: u32 = 1;

/// Just enough to check the format and version: every other field is ignored here.
#[derive(Deserialize)]
struct Header {
    format: String,
    format_version: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct GameExport {
    format: String,
    format_version: u32,
    source: String,
    look: Look,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Look {
    lighting: Lighting,
    tonemap: ToneMap,
    grading: Grading,
    ssao: Ssao,
    dof: Dof,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Lighting {
    ambient_rgb: [f32; 3],
    sun_multiplier: f32,
    local_light_multiplier: f32,
    shadows_enabled: bool,
    translucent_shadows: bool,
    shadow_bias_texels: f32,
    shadow_pcf_radius_texels: f32,
    shadow_map_size: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ToneMap {
    operator: String,
    exposure_ev: f32,
    exposure_multiplier: f32,
    white_point: f32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Grading {
    white_balance_matrix: [[f32; 3]; 3],
    saturation: f32,
    luma_weights: [f32; 3],
    contrast: f32,
    contrast_pivot: f32,
    lift: [f32; 3],
    gamma: [f32; 3],
    inv_gamma: [f32; 3],
    gain: [f32; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Ssao {
    enabled: bool,
    resolution_scale: f32,
    sample_count: u32,
    wide_count: u32,
    tight_count: u32,
    wide_kernel: Vec<[f32; 3]>,
    tight_kernel: Vec<[f32; 3]>,
    reflection_vectors: Vec<[f32; 3]>,
    wide_radius_m: f32,
    tight_radius_m: f32,
    wide_strength: f32,
    tight_strength: f32,
    strength: f32,
    falloff_scale: f32,
    wide_falloff_m: f32,
    tight_falloff_m: f32,
    falloff_exponent: f32,
    max_screen_radius_px: f32,
    blur_passes: u32,
    blur_radius_taps: u32,
    blur_sigma_texels: f32,
    blur_depth_threshold: f32,
    blur_normal_threshold: f32,
    apply: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Dof {
    enabled: bool,
    far: CocCurve,
    near: Option<CocCurve>,
    max_blur_radius_px_at_720: f32,
    level_sigmas_px_at_720: [f32; 3],
    depth_order_tolerance: f32,
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CocCurve {
    scale: f32,
    bias: f32,
}

impl CocCurve {
    fn coc(self, depth_m: f32) -> f32 {
        (depth_m * self.scale + self.bias).clamp(0.0, 1.0)
    }

    /// The depth where the curve crosses `coc` (None when it is flat).
    fn depth_at(self, coc: f32) -> Option<f32> {
        (self.scale != 0.0).then(|| (coc - self.bias) / self.scale)
    }
}

impl Dof {
    fn coc(&self, depth_m: f32) -> f32 {
        if !self.enabled {
            return 0.0;
        }
        let far = self.far.coc(depth_m);
        self.near.map_or(far, |near| far.max(near.coc(depth_m)))
    }
}

/// Reads and checks one export; the error is one sentence.
fn read(path: &str) -> Result<GameExport, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let header: Header = ron::from_str(&text).map_err(|e| format!("{path} is not a lookdev game export: {e}"))?;
    if header.format != FORMAT {
        return Err(format!("{path} has format \"{}\", and this reader reads \"{FORMAT}\"", header.format));
    }
    if header.format_version > FORMAT_VERSION {
        return Err(format!(
            "{path} is {FORMAT} version {}, newer than the version {FORMAT_VERSION} this reader knows; update the reader",
            header.format_version
        ));
    }
    if header.format_version == 0 {
        return Err(format!("{path} has format_version 0, which no lookdev writes"));
    }
    ron::from_str(&text).map_err(|e| format!("{path}: {e}"))
}

fn fmt3(v: [f32; 3]) -> String {
    format!("({:.3}, {:.3}, {:.3})", v[0], v[1], v[2])
}

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

fn summary(e: &GameExport) -> String {
    let l = &e.look;
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!("{FORMAT} version {}: look \"{}\"", e.format_version, e.source));
    let li = &l.lighting;
    line(format!(
        "lighting: ambient {} (linear RGB), sun x{}, local lights x{}",
        fmt3(li.ambient_rgb),
        li.sun_multiplier,
        li.local_light_multiplier
    ));
    line(format!(
        "shadows: {}, translucent {}, {}² map, bias {} texels, PCF radius {} texels",
        on_off(li.shadows_enabled),
        on_off(li.translucent_shadows),
        li.shadow_map_size,
        li.shadow_bias_texels,
        li.shadow_pcf_radius_texels
    ));
    let t = &l.tonemap;
    line(format!(
        "tone mapping: {} at {:+} EV (x{:.4}), white point {}",
        t.operator, t.exposure_ev, t.exposure_multiplier, t.white_point
    ));
    let g = &l.grading;
    let wb = g.white_balance_matrix;
    line(format!(
        "grading: white balance diagonal {}, saturation {}, contrast {}, lift {}, gamma {}, gain {}",
        fmt3([wb[0][0], wb[1][1], wb[2][2]]),
        g.saturation,
        g.contrast,
        fmt3(g.lift),
        fmt3(g.gamma),
        fmt3(g.gain)
    ));
    let s = &l.ssao;
    if s.enabled {
        line(format!(
            "ssao: on at {}x size, {} samples ({} wide of {} m, {} tight of {} m), {} blur passes, applied to {}",
            s.resolution_scale,
            s.sample_count,
            s.wide_count,
            s.wide_radius_m,
            s.tight_count,
            s.tight_radius_m,
            s.blur_passes,
            s.apply
        ));
    } else {
        line("ssao: off".to_string());
    }
    let d = &l.dof;
    if d.enabled {
        let sharp_to = d.far.depth_at(0.0).map_or("never".to_string(), |z| format!("{z:.2} m"));
        let full_at = d.far.depth_at(1.0).map_or("never".to_string(), |z| format!("{z:.2} m"));
        line(format!(
            "dof: on, far blur from {sharp_to} (full at {full_at}), near blur {}, widest blur {} px at 720 lines",
            if d.near.is_some() { "on" } else { "off" },
            d.max_blur_radius_px_at_720
        ));
        let samples: Vec<String> = [1.0, 5.0, 20.0, 100.0].iter().map(|z| format!("{z} m: {:.3}", d.coc(*z))).collect();
        line(format!("dof coc: {}", samples.join(", ")));
    } else {
        line("dof: off".to_string());
    }
    out
}

/// Checks the counts agree with the lists (what a runtime would assert before uploading).
fn check(e: &GameExport) -> Result<(), String> {
    let s = &e.look.ssao;
    if s.wide_kernel.len() != s.wide_count as usize
        || s.tight_kernel.len() != s.tight_count as usize
        || s.wide_count + s.tight_count != s.sample_count
    {
        return Err(format!(
            "the SSAO kernel has {} wide and {} tight offsets, but the counts say {} + {} = {}",
            s.wide_kernel.len(),
            s.tight_kernel.len(),
            s.wide_count,
            s.tight_count,
            s.sample_count
        ));
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path] = args.as_slice() else {
        eprintln!("usage: lookdev-game-reader FILE.game.ron");
        return ExitCode::from(2);
    };
    match read(path).and_then(|e| check(&e).map(|()| e)) {
        Ok(export) => {
            print!("{}", summary(&export));
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("lookdev-game-reader: {message}");
            ExitCode::FAILURE
        }
    }
}
