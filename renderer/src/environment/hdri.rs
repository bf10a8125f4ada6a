//! Reading an HDRI: an equirectangular `.hdr` (Radiance RGBE) or `.exr` panorama, with the
//! `image` crate's decoders, into a [`Panorama`] the prefilter uploads.
//!
//! Hostile files get one sentence, never a panic or unbounded memory:
//! 1. Only a regular file of at most [`MAX_FILE_BYTES`] is opened.
//! 2. The header alone is read first; its size is checked before anything is decoded: not
//!    0 x 0, about twice as wide as tall (an equirectangular panorama), and at most
//!    [`MAX_DECODED_BYTES`] decoded (a 16k panorama is refused, naming its size).
//! 3. The decoder runs under the same memory limit; a truncated or corrupt file is its
//!    error, in one sentence.
//! 4. Repairs, each reported as a warning: non-finite (NaN, infinite) and negative texels
//!    become 0; components above [`MAX_RADIANCE`] (a half float's largest) are clamped to
//!    it; a panorama wider than [`MAX_WIDTH`] is box-filtered down to it (the source cube's
//!    512² faces hold no more detail than that).

use std::io::{BufReader, Seek};
use std::path::Path;

use image::ImageDecoder;

use super::Panorama;

/// The largest HDRI file read.
pub const MAX_FILE_BYTES: u64 = 1 << 30;
/// The most memory the decoded pixels (32-bit float RGB or RGBA) may take.
pub const MAX_DECODED_BYTES: u64 = 512 << 20;
/// The widest panorama kept; wider ones are scaled down to it.
pub const MAX_WIDTH: u32 = 2048;
/// The brightest radiance kept: the largest half float (the environment's maps are RGBA16F).
pub const MAX_RADIANCE: f32 = 65504.0;

/// A panorama read from a file, with what was repaired on the way.
#[derive(Clone, Debug)]
pub struct LoadedPanorama {
    pub panorama: Panorama,
    /// Sentences that start with the file's name.
    pub warnings: Vec<String>,
}

/// Why an HDRI could not be read: one sentence that starts with the file.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct HdriError {
    pub file: String,
    pub message: String,
}

/// Read the HDRI at `path` (`.hdr` or `.exr`, by extension).
pub fn load(path: &Path) -> Result<LoadedPanorama, HdriError> {
    let file = path.display().to_string();
    let fail = |message: String| HdriError { file: file.clone(), message };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("could not read the environment ({e})")))?;
    if !meta.is_file() {
        return Err(fail("is not a regular file".into()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(fail(format!("is {} bytes, over the {MAX_FILE_BYTES}-byte limit for an HDRI", meta.len())));
    }
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or_default().to_ascii_lowercase();
    let reader = BufReader::new(std::fs::File::open(path).map_err(|e| fail(format!("could not open it ({e})")))?);
    let (width, height, mut rgb) = match extension.as_str() {
        "hdr" => decode_hdr(reader),
        "exr" => decode_exr(reader),
        _ => Err(format!("has extension .{extension}; an environment is a .hdr or .exr panorama")),
    }
    .map_err(fail)?;
    let mut warnings = Vec::new();
    let repaired = repair_texels(&mut rgb);
    if repaired > 0 {
        warnings.push(format!("{file}: {repaired} texels were NaN, infinite or negative; they are read as black"));
    }
    let clamped = clamp_texels(&mut rgb);
    if clamped > 0 {
        warnings.push(format!(
            "{file}: {clamped} texels were brighter than {MAX_RADIANCE}, the most the environment's half floats hold; they are clamped to it"
        ));
    }
    let mut panorama = Panorama { width, height, rgb };
    if width > MAX_WIDTH {
        panorama = downscale(&panorama, width.div_ceil(MAX_WIDTH));
        warnings.push(format!(
            "{file}: the {width}x{height} panorama is scaled down to {}x{}, the detail the environment's cube keeps",
            panorama.width, panorama.height
        ));
    }
    Ok(LoadedPanorama { panorama, warnings })
}

/// Whether a panorama of `width` x `height` with `bytes_per_texel` decoded (`copies` times:
/// the EXR decoder holds a second copy) may be decoded; the sentence says why not.
pub fn check_size(width: u32, height: u32, bytes_per_texel: u64, copies: u64) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("is {width}x{height}: an environment needs pixels"));
    }
    let ratio = width as f64 / height as f64;
    if !(1.9..=2.1).contains(&ratio) {
        return Err(format!(
            "is {width}x{height}; an equirectangular panorama is twice as wide as it is tall (e.g. 2048x1024)"
        ));
    }
    let bytes = width as u64 * height as u64 * bytes_per_texel * copies;
    if bytes > MAX_DECODED_BYTES {
        let mut largest = 1u64 << 16;
        while largest * (largest / 2) * bytes_per_texel * copies > MAX_DECODED_BYTES {
            largest /= 2;
        }
        return Err(format!(
            "is {width}x{height}, which would take {} MiB to decode, over the {} MiB limit; scale it down to {}x{}",
            bytes >> 20,
            MAX_DECODED_BYTES >> 20,
            largest,
            largest / 2
        ));
    }
    Ok(())
}

fn limits() -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_DECODED_BYTES * 2);
    limits
}

fn decode_hdr(reader: impl std::io::BufRead) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let decoder = image::codecs::hdr::HdrDecoder::new(reader)
        .map_err(|e| format!("is not a Radiance HDR file ({})", one_line(&e.to_string())))?;
    let (width, height) = decoder.dimensions();
    check_size(width, height, 12, 1)?;
    read_rgb_f32(decoder)
}

fn decode_exr(reader: impl std::io::BufRead + Seek) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let decoder = image::codecs::openexr::OpenExrDecoder::with_alpha_preference(reader, Some(false))
        .map_err(|e| format!("is not an OpenEXR file with RGB channels ({})", one_line(&e.to_string())))?;
    let (width, height) = decoder.dimensions();
    // The decoder builds its own RGB copy before it fills ours.
    check_size(width, height, 12, 2)?;
    read_rgb_f32(decoder)
}

/// The image of `decoder` (its size checked already) as RGB texels, with lookdev's limits.
fn read_rgb_f32(mut decoder: impl image::ImageDecoder) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let (width, height) = decoder.dimensions();
    decoder.set_limits(limits()).map_err(|e| one_line(&e.to_string()))?;
    let mut bytes = vec![0u8; width as usize * height as usize * 12];
    decoder
        .read_image(&mut bytes)
        .map_err(|e| format!("could not be decoded, truncated or corrupt ({})", one_line(&e.to_string())))?;
    Ok((
        width,
        height,
        bytemuck::pod_collect_to_vec::<u8, f32>(&bytes).chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
    ))
}

/// A decoder's message on one line, cut short.
fn one_line(text: &str) -> String {
    crate::settings::file::echo(&text.replace(['\n', '\r'], " "))
}

/// Non-finite and negative components set to 0; how many texels had one.
pub fn repair_texels(rgb: &mut [[f32; 3]]) -> usize {
    let mut repaired = 0;
    for texel in rgb {
        if texel.iter().any(|c| !c.is_finite() || *c < 0.0) {
            repaired += 1;
            texel.iter_mut().for_each(|c| *c = if c.is_finite() { c.max(0.0) } else { 0.0 });
        }
    }
    repaired
}

/// Components above [`MAX_RADIANCE`] set to it; how many texels had one.
pub fn clamp_texels(rgb: &mut [[f32; 3]]) -> usize {
    let mut clamped = 0;
    for texel in rgb {
        if texel.iter().any(|c| *c > MAX_RADIANCE) {
            clamped += 1;
            texel.iter_mut().for_each(|c| *c = c.min(MAX_RADIANCE));
        }
    }
    clamped
}

/// The mean of each `factor` x `factor` block (a panorama's width and height divided by it,
/// rounded down; the last partial blocks dropped).
pub fn downscale(p: &Panorama, factor: u32) -> Panorama {
    let factor = factor.max(1);
    let (width, height) = ((p.width / factor).max(1), (p.height / factor).max(1));
    let mut rgb = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let mut sum = glam::Vec3::ZERO;
            for dy in 0..factor {
                for dx in 0..factor {
                    sum += p.at((x * factor + dx).min(p.width - 1), (y * factor + dy).min(p.height - 1));
                }
            }
            rgb.push((sum / (factor * factor) as f32).to_array());
        }
    }
    Panorama { width, height, rgb }
}

/// A panorama as a Radiance RGBE `.hdr` file's bytes (flat scanlines, no run-length
/// encoding): what tests and examples write their environments with.
pub fn encode_hdr(p: &Panorama) -> Vec<u8> {
    let mut out = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {} +X {}\n", p.height, p.width).into_bytes();
    for texel in &p.rgb {
        out.extend(rgbe(*texel));
    }
    out
}

/// One texel as RGBE (a shared exponent, 8-bit mantissas).
fn rgbe([r, g, b]: [f32; 3]) -> [u8; 4] {
    let max = r.max(g).max(b);
    if max <= 1e-32 || !max.is_finite() {
        return [0; 4];
    }
    let exponent = max.log2().floor() as i32 + 1;
    let scale = 256.0 / 2f32.powi(exponent);
    let m = |c: f32| (c * scale).clamp(0.0, 255.0) as u8;
    [m(r), m(g), m(b), (exponent + 128).clamp(0, 255) as u8]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_checked_before_decoding() {
        assert!(check_size(2048, 1024, 12, 1).is_ok());
        assert!(check_size(0, 0, 12, 1).unwrap_err().contains("needs pixels"));
        assert!(check_size(100_000, 1, 12, 1).unwrap_err().contains("twice as wide"));
        let huge = check_size(16384, 8192, 12, 1).unwrap_err();
        assert!(huge.contains("16384x8192") && huge.contains("scale it down to 8192x4096"), "{huge}");
    }

    #[test]
    fn repairs_and_downscaling() {
        let mut rgb = vec![[1.0, f32::NAN, 2.0], [-1.0, 0.5, 0.5], [0.25; 3], [f32::INFINITY, 0.0, 0.0]];
        assert_eq!(repair_texels(&mut rgb), 3);
        assert_eq!(rgb[0], [1.0, 0.0, 2.0]);
        assert_eq!(rgb[1], [0.0, 0.5, 0.5]);
        assert_eq!(rgb[3], [0.0; 3]);
        let p = Panorama::from_fn(8, 4, |d| [d.y.max(0.0), 1.0, 0.0]);
        let small = downscale(&p, 2);
        assert_eq!((small.width, small.height), (4, 2));
        assert!((small.at(0, 0).y - 1.0).abs() < 1e-6);
    }

    #[test]
    fn written_hdr_files_read_back() {
        let dir = std::env::temp_dir().join(format!("lookdev-hdri-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = Panorama::from_fn(16, 8, |d| [1.0 + d.x, 0.5, 4.0 * d.y.max(0.0)]);
        let path = dir.join("t.hdr");
        std::fs::write(&path, encode_hdr(&p)).unwrap();
        let loaded = load(&path).unwrap();
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        assert_eq!((loaded.panorama.width, loaded.panorama.height), (16, 8));
        // RGBE shares one exponent: each channel is within a 64th of the brightest one.
        for (a, b) in loaded.panorama.rgb.iter().zip(&p.rgb) {
            let quantum = b[0].max(b[1]).max(b[2]) / 64.0;
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() <= quantum, "{a:?} vs {b:?}");
            }
        }
        let msg = load(&dir.join("missing.hdr")).unwrap_err().to_string();
        assert!(msg.contains("missing.hdr: could not read"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
