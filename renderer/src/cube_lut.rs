//! 3D LUTs in the Adobe / Resolve `.cube` format: read (3D only, each problem one sentence
//! with file:line) and sampled trilinearly, as a LUT slot does. The look's creative LUT
//! (`grading.lut_file`, applied by the tone-map pass after grading) and the grading-LUT
//! export's tests read them here.

use std::path::Path;

use crate::settings::file::read_text_file;

/// The largest `LUT_3D_SIZE` a `.cube` file may declare when read (Adobe's limit).
pub const MAX_READ_SIZE: usize = 256;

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
    /// Reads a `.cube` file (the text-file size limit applies). Err: one sentence naming
    /// the file (and the line, for a problem inside it).
    pub fn read(path: &Path) -> Result<CubeLut, String> {
        let text = read_text_file(path).map_err(|e| e.to_string())?;
        CubeLut::parse(&text, &path.display().to_string())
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

    /// The identity at `size` points per axis over [0, 1]: each entry its own input.
    pub fn identity(size: usize) -> CubeLut {
        let axis = |i: usize| i as f32 / (size - 1) as f32;
        let table =
            (0..size.pow(3)).map(|i| [axis(i % size), axis(i / size % size), axis(i / (size * size))]).collect();
        CubeLut { size, domain_min: [0.0; 3], domain_max: [1.0; 3], table }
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
}
