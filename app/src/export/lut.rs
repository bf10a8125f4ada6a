//! Grading LUTs (`lookdev export --look FILE --lut OUT.cube [--size 33]`): a look's
//! exposure, white balance, tone curve and grading baked into a 3D LUT in the Adobe /
//! Resolve `.cube` format, for a game engine's or a grading tool's LUT slot.
//!
//! 1. Input: scene-linear Rec. 709 RGB `v`, what the `final` view's EXR holds (before
//!    exposure), through the log2 shaper `x = clamp((log2(v) + 10) / 16, 0, 1)` per channel
//!    ([`shaper`]): 16 stops from `2^-10` to `2^6`, a lattice point every `16 / (N - 1)`
//!    stops. Lattice point `i` of `N` is `v = 2^(16 i / (N - 1) - 10)` ([`shaper_inverse`]);
//!    values below `2^-10` read as `2^-10`, above `2^6` as `2^6`.
//! 2. Output: the renderer's tone-map pass on that `v`, computed by its CPU reference
//!    ([`tonemap_pixel_with_white_balance`]: exposure, white balance, curve, saturation,
//!    contrast, lift / gamma / gain, clamp), then sRGB-encoded ([`srgb_encode`]): the
//!    display values the PNG holds, before its rounding to 8 bits. The pass has nothing that
//!    depends on the pixel's position (no dither, no vignette), so one LUT is the whole pass.
//! 3. File: `#` comments stating the shaper, `TITLE`, `LUT_3D_SIZE N`, `DOMAIN_MIN 0 0 0`,
//!    `DOMAIN_MAX 1 1 1`, then `N³` lines `R G B`, red changing fastest, then green, then
//!    blue (`docs/game-export.md`).
//!
//! [`CubeLut`] reads `.cube` files back (3D only, each problem one sentence with file:line)
//! and samples them trilinearly, as a LUT slot does.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use lookdev_renderer::LookSettings;
use lookdev_renderer::reference::tonemap::{srgb_encode, tonemap_pixel_with_white_balance, white_balance_matrix};
use lookdev_renderer::settings::file::read_text_file;

use crate::document::files;

/// The shaper's lowest input, as a power of two: `2^-10` maps to 0.
pub const SHAPER_LOG2_MIN: f32 = -10.0;

/// The shaper's span in stops: `2^(SHAPER_LOG2_MIN + SHAPER_STOPS)` = `2^6` maps to 1.
pub const SHAPER_STOPS: f32 = 16.0;

/// The LUT size `--size` gives when it is not given.
pub const DEFAULT_SIZE: u32 = 33;

/// The sizes a written LUT may have (65 is the largest Resolve and most engines read).
pub const SIZES: std::ops::RangeInclusive<u32> = 2..=65;

/// The largest `LUT_3D_SIZE` a `.cube` file may declare when read (Adobe's limit).
pub const MAX_READ_SIZE: usize = 256;

/// The shaper: scene-linear `v` to the LUT's input coordinate in [0, 1]. Zero, negative and
/// NaN values read as the bottom of the range.
pub fn shaper(v: f32) -> f32 {
    if v > 0.0 { ((v.log2() - SHAPER_LOG2_MIN) / SHAPER_STOPS).clamp(0.0, 1.0) } else { 0.0 }
}

/// The scene-linear value at shaper coordinate `x` in [0, 1].
pub fn shaper_inverse(x: f32) -> f32 {
    (x * SHAPER_STOPS + SHAPER_LOG2_MIN).exp2()
}

/// The LUT's entries for `look` at `size` points per axis, red fastest: entry
/// `r + size (g + size b)` is the display value of lattice point (r, g, b).
pub fn lut_table(look: &LookSettings, size: u32) -> Vec<[f32; 3]> {
    let white_balance = white_balance_matrix(look.grading.temperature, look.grading.tint);
    let n = size as usize;
    let axis: Vec<f32> = (0..n).map(|i| shaper_inverse(i as f32 / (n - 1) as f32)).collect();
    (0..n * n * n)
        .map(|i| {
            let v = [axis[i % n], axis[i / n % n], axis[i / (n * n)]];
            tonemap_pixel_with_white_balance(v, &look.tonemap, &look.grading, &white_balance).map(srgb_encode)
        })
        .collect()
}

/// The `.cube` text of `look`'s LUT at `size` points per axis; `title` names it (its look).
pub fn cube_text(look: &LookSettings, size: u32, title: &str) -> String {
    use std::fmt::Write as _;
    // One line, no quote inside the quotes.
    let title: String = title.chars().map(|c| if c == '"' || c.is_control() { '\'' } else { c }).collect();
    let mut text = format!(
        "# lookdev grading LUT of \"{title}\": exposure, white balance, tone curve and grading.\n\
         # Input: scene-linear Rec. 709 RGB v (the final view's EXR values, before exposure), per channel\n\
         # through the log2 shaper x = clamp((log2(v) + 10) / 16, 0, 1): 2^-10 to 2^6, 16 stops.\n\
         # Output: display-encoded sRGB in [0, 1], as lookdev's PNGs hold it. Red changes fastest.\n\
         TITLE \"{title}\"\nLUT_3D_SIZE {size}\nDOMAIN_MIN 0.0 0.0 0.0\nDOMAIN_MAX 1.0 1.0 1.0\n"
    );
    for [r, g, b] in lut_table(look, size) {
        let _ = writeln!(text, "{r:.6} {g:.6} {b:.6}");
    }
    text
}

/// `lookdev export --look FILE --lut OUT.cube [--size N]`: `args`' look as a LUT at `out`.
pub fn lut_export_command(args: &super::ExportArgs, out: &Path) -> Result<()> {
    let Some(look_path) = &args.look else { bail!("--lut bakes a look: give it with --look FILE.look.ron") };
    if args.shot.is_some() || args.sequence.is_some() || args.bake.is_some() || args.out.is_some() {
        bail!(
            "--lut writes a look's LUT, so it goes with --look and --size alone (not --shot, --sequence, --bake or --out)"
        );
    }
    let size = args.lut_size.unwrap_or(DEFAULT_SIZE);
    if !SIZES.contains(&size) {
        bail!("--size {size} is outside {} to {} points per axis", SIZES.start(), SIZES.end());
    }
    if !out.extension().is_some_and(|e| e.eq_ignore_ascii_case("cube")) {
        bail!("--lut {} must end in .cube", out.display());
    }
    files::check_writable(out)?;
    let loaded = LookSettings::read(look_path)?;
    for warning in &loaded.warnings {
        eprintln!("lookdev: warning: {warning}");
    }
    let text = cube_text(&loaded.value, size, &super::look_name(look_path));
    files::write_atomic(out, text.as_bytes()).with_context(|| format!("cannot write the LUT {}", out.display()))
}

/// A 3D LUT read from a `.cube` file.
#[derive(Clone, Debug, PartialEq)]
pub struct CubeLut {
    /// Points per axis.
    pub size: usize,
    /// The input that maps to the first and the last lattice point, per channel.
    pub domain_min: [f32; 3],
    pub domain_max: [f32; 3],
    /// `size³` entries, red fastest.
    pub table: Vec<[f32; 3]>,
}

impl CubeLut {
    /// Reads a `.cube` file (the text-file size limit applies).
    pub fn read(path: &Path) -> Result<CubeLut> {
        let text = read_text_file(path)?;
        CubeLut::parse(&text, &path.display().to_string()).map_err(|e| anyhow!(e))
    }

    /// Parses `.cube` text; `file` names it in messages. Err: one sentence, `file:line: ...`.
    pub fn parse(text: &str, file: &str) -> Result<CubeLut, String> {
        let mut lut = CubeLut { size: 0, domain_min: [0.0; 3], domain_max: [1.0; 3], table: Vec::new() };
        let mut last_line = 0;
        for (i, line) in text.lines().enumerate() {
            last_line = i + 1;
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            lut.parse_line(line).map_err(|e| format!("{file}:{}: {e}", i + 1))?;
        }
        if lut.size == 0 {
            return Err(format!("{file}: no LUT_3D_SIZE line: a 3D .cube file says its size before its entries"));
        }
        let expected = lut.size.pow(3);
        if lut.table.len() != expected {
            return Err(format!(
                "{file}:{last_line}: the file ends after {} entries, and LUT_3D_SIZE {} needs {expected}",
                lut.table.len(),
                lut.size
            ));
        }
        if (0..3).any(|c| lut.domain_max[c] <= lut.domain_min[c]) {
            return Err(format!("{file}: DOMAIN_MAX must be above DOMAIN_MIN in every channel"));
        }
        Ok(lut)
    }

    /// One line that is neither empty nor a comment.
    fn parse_line(&mut self, line: &str) -> Result<(), String> {
        let (keyword, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let keyword_line = keyword.starts_with(|c: char| c.is_ascii_alphabetic());
        if keyword_line && !self.table.is_empty() {
            return Err(format!("{keyword} comes after the entries; keywords go before them"));
        }
        match keyword {
            "TITLE" => Ok(()),
            "LUT_3D_SIZE" => {
                let size = rest
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| format!("LUT_3D_SIZE \"{}\" is not a whole number", rest.trim()))?;
                if !(2..=MAX_READ_SIZE).contains(&size) {
                    return Err(format!("LUT_3D_SIZE {size} is outside 2 to {MAX_READ_SIZE}"));
                }
                self.size = size;
                Ok(())
            }
            "LUT_1D_SIZE" => Err("this is a 1D LUT, and a look takes a 3D one (LUT_3D_SIZE)".to_string()),
            "DOMAIN_MIN" => {
                self.domain_min = three_numbers(rest, "DOMAIN_MIN")?;
                Ok(())
            }
            "DOMAIN_MAX" => {
                self.domain_max = three_numbers(rest, "DOMAIN_MAX")?;
                Ok(())
            }
            "LUT_3D_INPUT_RANGE" => {
                let range = numbers(rest, 2, "LUT_3D_INPUT_RANGE")?;
                (self.domain_min, self.domain_max) = ([range[0]; 3], [range[1]; 3]);
                Ok(())
            }
            _ if keyword_line => Err(format!("unknown keyword \"{}\"", keyword.chars().take(40).collect::<String>())),
            _ => {
                if self.size == 0 {
                    return Err("an entry comes before LUT_3D_SIZE".to_string());
                }
                if self.table.len() == self.size.pow(3) {
                    return Err(format!("more entries than LUT_3D_SIZE {} holds ({})", self.size, self.size.pow(3)));
                }
                self.table.push(three_numbers(line, "an entry")?);
                Ok(())
            }
        }
    }

    /// The LUT at input `rgb`, trilinear between the eight lattice points round it (inputs
    /// outside the domain are clamped into it).
    pub fn sample(&self, rgb: [f32; 3]) -> [f32; 3] {
        let n = self.size;
        let scaled: [f32; 3] = std::array::from_fn(|c| {
            let t = (rgb[c] - self.domain_min[c]) / (self.domain_max[c] - self.domain_min[c]);
            if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) * (n - 1) as f32 }
        });
        let base = scaled.map(|s| (s.floor() as usize).min(n - 2));
        let frac: [f32; 3] = std::array::from_fn(|c| scaled[c] - base[c] as f32);
        let mut out = [0.0f32; 3];
        for corner in 0..8usize {
            let bit = |c: usize| (corner >> c) & 1;
            let weight: f32 = (0..3).map(|c| if bit(c) == 1 { frac[c] } else { 1.0 - frac[c] }).product();
            let index = (base[0] + bit(0)) + n * ((base[1] + bit(1)) + n * (base[2] + bit(2)));
            let entry = self.table[index];
            (0..3).for_each(|c| out[c] += weight * entry[c]);
        }
        out
    }
}

/// `count` finite numbers separated by white space, for `what`.
fn numbers(text: &str, count: usize, what: &str) -> Result<Vec<f32>, String> {
    let values: Vec<&str> = text.split_whitespace().collect();
    let parsed: Option<Vec<f32>> =
        values.iter().map(|v| v.parse::<f32>().ok().filter(|v| v.is_finite())).collect::<Option<_>>();
    match parsed {
        Some(parsed) if parsed.len() == count => Ok(parsed),
        _ => Err(format!(
            "{what} needs {count} finite numbers, not \"{}\"",
            text.trim().chars().take(60).collect::<String>()
        )),
    }
}

fn three_numbers(text: &str, what: &str) -> Result<[f32; 3], String> {
    let v = numbers(text, 3, what)?;
    Ok([v[0], v[1], v[2]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use lookdev_renderer::reference::tonemap::tonemap_pixel;

    #[test]
    fn the_shaper_spans_sixteen_stops_and_inverts() {
        assert_eq!(shaper(2f32.powi(-10)), 0.0);
        assert_eq!(shaper(2f32.powi(6)), 1.0);
        assert_eq!(shaper(1.0), 10.0 / 16.0);
        assert_eq!((shaper(0.0), shaper(-1.0), shaper(f32::NAN), shaper(1e9)), (0.0, 0.0, 0.0, 1.0));
        for x in [0.0, 0.25, 0.6, 1.0] {
            assert!((shaper(shaper_inverse(x)) - x).abs() < 1e-6);
        }
    }

    #[test]
    fn a_written_lut_reads_back_and_its_lattice_is_the_tone_map() {
        let mut look = LookSettings::default();
        look.tonemap.exposure_ev = 0.7;
        look.grading.temperature = 30.0;
        look.grading.saturation = 1.2;
        let text = cube_text(&look, 5, "warm \"test\"");
        assert!(text.starts_with("# lookdev grading LUT") && text.contains("x = clamp((log2(v) + 10) / 16, 0, 1)"));
        assert!(text.contains("TITLE \"warm 'test'\"\nLUT_3D_SIZE 5\n"));
        let lut = CubeLut::parse(&text, "t.cube").unwrap();
        assert_eq!((lut.size, lut.table.len()), (5, 125));
        // Entry (r, g, b) = (1, 3, 2) is lattice point r + 5 (g + 5 b).
        let v = [shaper_inverse(0.25), shaper_inverse(0.75), shaper_inverse(0.5)];
        let expected = tonemap_pixel(v, &look.tonemap, &look.grading).map(srgb_encode);
        let entry = lut.table[1 + 5 * (3 + 5 * 2)];
        assert!((0..3).all(|c| (entry[c] - expected[c]).abs() < 1e-6), "{entry:?} {expected:?}");
        // Sampling at a lattice point gives its entry; between two, their mean.
        assert_eq!(lut.sample([0.25, 0.75, 0.5]), entry);
        let (a, b) = (lut.table[0], lut.table[1]);
        let mid = lut.sample([0.125, 0.0, 0.0]);
        assert!((0..3).all(|c| (mid[c] - (a[c] + b[c]) / 2.0).abs() < 1e-6));
    }

    #[test]
    fn bad_cube_files_are_one_sentence_with_their_line() {
        let ok = "LUT_3D_SIZE 2\n".to_string() + &"0 0 0\n".repeat(8);
        assert!(CubeLut::parse(&ok, "a.cube").is_ok());
        let cases = [
            ("0 0 0\n", "a.cube:1: an entry comes before LUT_3D_SIZE"),
            ("LUT_3D_SIZE 2\n0 0 0\n", "a.cube:2: the file ends after 1 entries, and LUT_3D_SIZE 2 needs 8"),
            ("LUT_3D_SIZE 99999999999\n", "a.cube:1: LUT_3D_SIZE 99999999999 is outside 2 to 256"),
            ("LUT_3D_SIZE 1\n", "a.cube:1: LUT_3D_SIZE 1 is outside 2 to 256"),
            ("LUT_3D_SIZE two\n", "a.cube:1: LUT_3D_SIZE \"two\" is not a whole number"),
            ("LUT_1D_SIZE 1024\n", "a.cube:1: this is a 1D LUT, and a look takes a 3D one (LUT_3D_SIZE)"),
            ("# c\nLUT_3D_SIZE 2\n0 0 nan\n", "a.cube:3: an entry needs 3 finite numbers, not \"0 0 nan\""),
            ("LUT_3D_SIZE 2\n0 0\n", "a.cube:2: an entry needs 3 finite numbers, not \"0 0\""),
            ("LUT_3D_SIZE 2\nDOMAIN_MIN 0 0 0 0\n", "a.cube:2: DOMAIN_MIN needs 3 finite numbers, not \"0 0 0 0\""),
            ("GAMMA 2.2\n", "a.cube:1: unknown keyword \"GAMMA\""),
            ("", "a.cube: no LUT_3D_SIZE line: a 3D .cube file says its size before its entries"),
        ];
        for (text, message) in cases {
            assert_eq!(CubeLut::parse(text, "a.cube").unwrap_err(), message, "{text:?}");
        }
        let more = ok.clone() + "1 1 1\n";
        assert_eq!(
            CubeLut::parse(&more, "a.cube").unwrap_err(),
            "a.cube:10: more entries than LUT_3D_SIZE 2 holds (8)"
        );
        let late = ok.clone() + "TITLE \"x\"\n";
        assert_eq!(
            CubeLut::parse(&late, "a.cube").unwrap_err(),
            "a.cube:10: TITLE comes after the entries; keywords go before them"
        );
        let flat = ok.replace("LUT_3D_SIZE 2\n", "LUT_3D_SIZE 2\nDOMAIN_MIN 1 0 0\n");
        assert_eq!(
            CubeLut::parse(&flat, "a.cube").unwrap_err(),
            "a.cube: DOMAIN_MAX must be above DOMAIN_MIN in every channel"
        );
    }

    #[test]
    fn mutated_cube_files_never_panic_and_fail_in_one_line() {
        let text = cube_text(&LookSettings::default(), 3, "m");
        let bytes = text.as_bytes();
        for i in (0..bytes.len()).step_by(7) {
            for byte in [b'\n', b'x', b'-', b'9', b' ', 0xff] {
                let mut mutated = bytes.to_vec();
                mutated[i] = byte;
                let mutated = String::from_utf8_lossy(&mutated);
                if let Err(e) = CubeLut::parse(&mutated, "m.cube") {
                    assert!(e.starts_with("m.cube") && !e.contains('\n'), "{e}");
                }
                let _ = mutated.get(..i).map(|cut| CubeLut::parse(cut, "m.cube"));
            }
        }
    }
}
