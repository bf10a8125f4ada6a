//! An example of how a game runtime reads lookdev's game export (`*.game.ron`, specified in
//! `docs/game-export.md`) with serde + ron alone: the types below are the runtime's own
//! copy of the format, not lookdev's.
//!
//! ```text
//! lookdev-game-reader presets/exports/warm-dusk.game.ron
//! lookdev-game-reader presets/exports/story-sequence.game.ron --at 2.0
//! lookdev-game-reader presets/exports/story-volumes.game.ron --check-blend presets/exports/story-volumes.blend-check.ron
//! lookdev-game-reader presets/exports/warm-dusk.game.ron --irradiance 0,1,0
//! ```
//!
//! It checks the `format` name and refuses a `format_version` newer than it knows (before
//! the strict parse, so the message says why), then prints a summary: the look, each
//! shot's length, keys or samples and camera path, and a sequence's cuts. It reads versions
//! 1 (a look), 2 (a look and, from a shot export, a shot), 3 (from a sequence export, a
//! sequence), 4 (a look's volumes, [`volumes`]: `--check-blend` blends them as lookdev
//! does) and 5 (each look's environment, [`environment`]: `--irradiance X,Y,Z` evaluates its
//! SH at that normal). With `--at SECONDS` it plays the export back at that time instead
//! ([`sample`]): a sequence at sequence time (the cut there, and its shot), else the shot.

use std::collections::BTreeMap;
use std::process::ExitCode;

use serde::Deserialize;

mod environment;
mod sample;
mod volumes;

/// The format name this reader understands.
const FORMAT: &str = "lookdev.game";

/// The newest format version this reader understands.
const FORMAT_VERSION: u32 = 5;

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
    /// Version 2; a version-1 file has none.
    #[serde(default)]
    shots: Vec<Shot>,
    /// Version 3; older files have none.
    #[serde(default)]
    sequences: Vec<Sequence>,
    /// Version 4: the look volumes, in a look export that has them.
    #[serde(default)]
    volumes: Option<volumes::Volumes>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Sequence {
    name: String,
    frame_rate: f32,
    duration_s: f32,
    cuts: Vec<Cut>,
}

/// One cut: `shot` from `in_s` to `out_s`, shown from `start_s` to `end_s` of sequence time.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cut {
    shot_file: String,
    start_s: f32,
    end_s: f32,
    in_s: f32,
    out_s: f32,
    look: Look,
    shot: Shot,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Shot {
    name: String,
    duration_s: f32,
    frame_rate: f32,
    scene: String,
    near_m: f32,
    far_m: f32,
    base_values: BTreeMap<String, f32>,
    animation: Animation,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
enum Animation {
    Keys { camera: Vec<CameraKey>, tracks: Vec<Track> },
    Baked { fps: f32, paths: Vec<String>, samples: Vec<Sample> },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct CameraKey {
    time_s: f32,
    position: [f32; 3],
    orientation: [f32; 4],
    fov_y_deg: f32,
    interpolation: String,
    position_in_slope: [f32; 3],
    position_out_slope: [f32; 3],
    fov_in_slope: f32,
    fov_out_slope: f32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Track {
    path: String,
    unit: String,
    min: f32,
    max: f32,
    keys: Vec<ScalarKey>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct ScalarKey {
    time_s: f32,
    value: f32,
    interpolation: String,
    in_slope: f32,
    out_slope: f32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Sample {
    time_s: f32,
    position: [f32; 3],
    orientation: [f32; 4],
    fov_y_deg: f32,
    values: BTreeMap<String, f32>,
}

/// The interpolations a key may name.
const INTERPOLATIONS: [&str; 4] = ["Constant", "Linear", "Smooth", "EaseInOut"];

impl Shot {
    /// The camera's first and last position (keys or samples).
    fn camera_path(&self) -> Option<([f32; 3], [f32; 3])> {
        match &self.animation {
            Animation::Keys { camera, .. } => Some((camera.first()?.position, camera.last()?.position)),
            Animation::Baked { samples, .. } => Some((samples.first()?.position, samples.last()?.position)),
        }
    }

    /// A one-line description of what the shot holds.
    fn contents(&self) -> String {
        match &self.animation {
            Animation::Keys { camera, tracks } => {
                let keys: usize = tracks.iter().map(|t| t.keys.len()).sum();
                let names: Vec<&str> = tracks.iter().map(|t| t.path.as_str()).collect();
                format!(
                    "keys: {} camera keys, {} tracks with {keys} keys ({})",
                    camera.len(),
                    tracks.len(),
                    names.join(", ")
                )
            }
            Animation::Baked { fps, paths, samples } => {
                format!(
                    "baked at {fps} samples/s: {} samples of the camera and {} values ({})",
                    samples.len(),
                    paths.len(),
                    paths.join(", ")
                )
            }
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Look {
    lighting: Lighting,
    tonemap: ToneMap,
    grading: Grading,
    ssao: Ssao,
    dof: Dof,
    /// Version 5: the look's environment; older files have none.
    #[serde(default)]
    environment: Option<environment::Environment>,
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
    /// The creative LUT (version 5): a display-encoded `.cube` and how much of it.
    #[serde(default)]
    creative_lut: Option<CreativeLut>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CreativeLut {
    file: String,
    mix: f32,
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

/// RON as this reader parses it: ron's recursion limit refuses a file nested deeper than
/// any export (8 levels) long before it could exhaust the stack. 128 is ron's default,
/// held here whatever a later ron's.
fn ron_options() -> ron::Options {
    ron::Options::default().with_recursion_limit(128)
}

/// The sentence for a file ron refused as nested too deep, if that is why.
fn too_deep(path: &str, e: &ron::error::SpannedError) -> Option<String> {
    matches!(e.code, ron::Error::ExceededRecursionLimit).then(|| {
        format!(
            "{path}:{}:{}: nested too deep for a game export, which nests 11 levels (ron's recursion limit)",
            e.span.start.line, e.span.start.col
        )
    })
}

/// Reads and checks one export; the error is one sentence.
fn read(path: &str) -> Result<GameExport, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let header: Header = ron_options()
        .from_str(&text)
        .map_err(|e| too_deep(path, &e).unwrap_or_else(|| format!("{path} is not a lookdev game export: {e}")))?;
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
    ron_options().from_str(&text).map_err(|e| too_deep(path, &e).unwrap_or_else(|| format!("{path}: {e}")))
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
    if let Some(sequence) = e.sequences.first() {
        line(format!(
            "{FORMAT} version {}: sequence export \"{}\" ({} cuts, and the look the first starts from)",
            e.format_version,
            e.source,
            sequence.cuts.len()
        ));
    } else if e.shots.is_empty() {
        line(format!("{FORMAT} version {}: look \"{}\"", e.format_version, e.source));
    } else {
        line(format!(
            "{FORMAT} version {}: shot export \"{}\" ({} shot{}, and the look it starts from)",
            e.format_version,
            e.source,
            e.shots.len(),
            if e.shots.len() == 1 { "" } else { "s" }
        ));
    }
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
    if let Some(lut) = &g.creative_lut {
        line(format!("creative LUT: {} at mix {}", lut.file, lut.mix));
    }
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
    if let Some(env) = &l.environment {
        line(env.summary());
    }
    for timed in timed_lines(e) {
        line(timed);
    }
    if let Some(v) = &e.volumes {
        line(format!("look volumes: {} in the scene \"{}\", applied in this order:", v.volumes.len(), v.scene));
        for volume in &v.volumes {
            line(format!(
                "  {}: weight {:.2}, blend {} m, {} override(s)",
                volume.name,
                volume.weight,
                volume.blend_distance_m,
                volume.overrides.len()
            ));
        }
    }
    out
}

/// The summary's lines for the export's shots and sequence cuts.
fn timed_lines(e: &GameExport) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = |s: String| lines.push(s);
    for shot in &e.shots {
        line(format!(
            "shot \"{}\": {} s at {} fps on scene {}, clip {} to {} m",
            shot.name, shot.duration_s, shot.frame_rate, shot.scene, shot.near_m, shot.far_m
        ));
        line(format!("  {}", shot.contents()));
        if let Some((start, end)) = shot.camera_path() {
            line(format!("  camera path: {} -> {}", fmt3(start), fmt3(end)));
        }
    }
    for sequence in &e.sequences {
        line(format!("sequence \"{}\": {} s at {} fps", sequence.name, sequence.duration_s, sequence.frame_rate));
        for (i, cut) in sequence.cuts.iter().enumerate() {
            line(format!(
                "  cut {i}: {} to {} s, {} from {} to {} s, tone mapping {} at {:+} EV",
                cut.start_s,
                cut.end_s,
                cut.shot_file,
                cut.in_s,
                cut.out_s,
                cut.look.tonemap.operator,
                cut.look.tonemap.exposure_ev
            ));
            line(format!("    {}", cut.shot.contents()));
        }
    }
    lines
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
    for shot in &e.shots {
        check_shot(shot, (0.0, shot.duration_s)).map_err(|m| format!("shot \"{}\": {m}", shot.name))?;
    }
    for sequence in &e.sequences {
        check_sequence(sequence).map_err(|m| format!("sequence \"{}\": {m}", sequence.name))?;
    }
    Ok(())
}

/// Checks a sequence's cuts follow one another from 0 to its end, each with a checked shot
/// whose samples (when baked) run from the cut's `in_s` to its `out_s`.
fn check_sequence(sequence: &Sequence) -> Result<(), String> {
    let mut start_s = 0.0;
    for (i, cut) in sequence.cuts.iter().enumerate() {
        if cut.start_s != start_s || cut.end_s < cut.start_s || cut.out_s < cut.in_s {
            return Err(format!(
                "cut {i} spans {} to {} s where {start_s} s was expected first",
                cut.start_s, cut.end_s
            ));
        }
        check_shot(&cut.shot, (cut.in_s, cut.out_s)).map_err(|m| format!("cut {i}: {m}"))?;
        start_s = cut.end_s;
    }
    if sequence.cuts.is_empty() || start_s != sequence.duration_s {
        return Err(format!("its cuts end at {start_s} s, not at its duration {} s", sequence.duration_s));
    }
    Ok(())
}

/// Checks a shot's keys or samples are what the format promises: sorted, known
/// interpolations, unit orientations, every baked value present, the samples running over
/// `span_s` (the whole shot, or a cut's part of it).
fn check_shot(shot: &Shot, span_s: (f32, f32)) -> Result<(), String> {
    let sorted = |times: &[f32]| times.windows(2).all(|w| w[0] <= w[1]);
    let unit = |q: [f32; 4]| ((q.iter().map(|c| c * c).sum::<f32>()).sqrt() - 1.0).abs() < 1e-4;
    let known = |i: &str| {
        if INTERPOLATIONS.contains(&i) { Ok(()) } else { Err(format!("a key has the unknown interpolation \"{i}\"")) }
    };
    match &shot.animation {
        Animation::Keys { camera, tracks } => {
            if camera.is_empty() {
                return Err("the camera has no keys".to_string());
            }
            let times: Vec<f32> = camera.iter().map(|k| k.time_s).collect();
            if !sorted(&times) {
                return Err("the camera keys are not sorted by time".to_string());
            }
            for k in camera {
                known(&k.interpolation)?;
                if !unit(k.orientation) {
                    return Err(format!("the camera key at {} s has no unit orientation", k.time_s));
                }
            }
            for t in tracks {
                let times: Vec<f32> = t.keys.iter().map(|k| k.time_s).collect();
                if t.keys.is_empty() || !sorted(&times) {
                    return Err(format!("the track {} has no keys, or unsorted ones", t.path));
                }
                for k in &t.keys {
                    known(&k.interpolation)?;
                }
            }
        }
        Animation::Baked { fps, paths, samples } => {
            if fps.is_nan() || *fps <= 0.0 || samples.is_empty() {
                return Err(format!("it is baked at {fps} samples/s into {} samples", samples.len()));
            }
            let times: Vec<f32> = samples.iter().map(|s| s.time_s).collect();
            if !sorted(&times) || times.first() != Some(&span_s.0) || times.last() != Some(&span_s.1) {
                return Err(format!("its samples are not sorted, or do not run from {} to {} s", span_s.0, span_s.1));
            }
            for s in samples {
                if !unit(s.orientation)
                    || paths.iter().any(|p| !s.values.contains_key(p))
                    || s.values.len() != paths.len()
                {
                    return Err(format!(
                        "the sample at {} s has no unit orientation, or not the listed values",
                        s.time_s
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What to do with the file.
enum Mode<'a> {
    Summary,
    /// `--at SECONDS`: play it back then.
    At(f32),
    /// `--check-blend FILE`: blend its volumes at a check file's positions.
    CheckBlend(&'a str),
    /// `--irradiance X,Y,Z`: the look's irradiance at that normal.
    Irradiance([f32; 3]),
}

/// The file and what to do with it.
fn parse_args(args: &[String]) -> Option<(&str, Mode<'_>)> {
    match args {
        [path] => Some((path, Mode::Summary)),
        [path, flag, at] if flag == "--at" => Some((path, Mode::At(at.parse().ok().filter(|t: &f32| t.is_finite())?))),
        [path, flag, check] if flag == "--check-blend" => Some((path, Mode::CheckBlend(check))),
        [path, flag, n] if flag == "--irradiance" => Some((path, Mode::Irradiance(environment::parse_normal(n)?))),
        _ => None,
    }
}

/// `--check-blend`: the export's volumes blended at the check file's positions, against
/// lookdev's values there (within 1e-5).
fn check_blend(export: &GameExport, check_path: &str) -> Result<String, String> {
    let volumes = export.volumes.as_ref().ok_or("the export has no look volumes (version 4, --volumes)")?;
    let text = std::fs::read_to_string(check_path).map_err(|e| format!("{check_path}: {e}"))?;
    let check: volumes::BlendCheck = ron_options().from_str(&text).map_err(|e| format!("{check_path}: {e}"))?;
    volumes::check_blend(volumes, &check, 1e-5)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((path, mode)) = parse_args(&args) else {
        eprintln!(
            "usage: lookdev-game-reader FILE.game.ron [--at SECONDS | --check-blend FILE.blend-check.ron | --irradiance X,Y,Z]"
        );
        return ExitCode::from(2);
    };
    let shown = read(path).and_then(|e| check(&e).map(|()| e)).and_then(|export| match mode {
        Mode::Summary => Ok(summary(&export)),
        Mode::At(time_s) => sample::played_at(&export, time_s),
        Mode::CheckBlend(check_path) => check_blend(&export, check_path),
        Mode::Irradiance(n) => environment::irradiance_at(export.look.environment.as_ref(), n),
    });
    match shown {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("lookdev-game-reader: {message}");
            ExitCode::FAILURE
        }
    }
}
