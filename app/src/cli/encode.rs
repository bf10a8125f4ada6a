//! A rendered frame read back and encoded to a file's bytes: the tone-mapped picture as an
//! 8-bit sRGB PNG, or the view's raw values as an EXR of half (16-bit) or float (32-bit)
//! RGBA channels ([`ExrDepth`]). Encoding to bytes in memory lets `render --frames` hash a
//! frame without reading it back from disk, and encode it on another thread while the GPU
//! draws the next one (`frame_writer.rs`).

use std::io::Cursor;

use anyhow::{Context, Result, anyhow};
use exr::prelude::{
    AnyChannel, AnyChannels, Blocks, Compression, Encoding, FlatSamples, Image, LineOrder, SmallVec, WritableImage, f16,
};
use lookdev_renderer::{DebugView, FrameInput, Renderer};
use serde::{Deserialize, Serialize};

use super::gpu_errors;

/// The channel depth of an EXR output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ExrDepth {
    /// 16-bit half floats, what compositing tools commonly take for scene-linear HDR.
    Half,
    /// 32-bit floats.
    Float,
}

impl ExrDepth {
    /// The depth of an EXR of `view` when `--exr-depth` does not say: half for the
    /// scene-linear HDR views (`final`, `lighting`), whose values the renderer already holds
    /// as half floats (its HDR target is RGBA16F), so that half loses nothing; float for
    /// the data views, whose values (depth in metres, positions, exact counts) are 32-bit.
    pub fn default_for(view: DebugView) -> ExrDepth {
        if view.is_tonemapped() { ExrDepth::Half } else { ExrDepth::Float }
    }

    pub fn name(self) -> &'static str {
        match self {
            ExrDepth::Half => "half",
            ExrDepth::Float => "float",
        }
    }
}

/// A frame read back from the GPU.
pub enum Pixels {
    /// The tone-mapped picture, sRGB RGBA8, top row first.
    Rgba8 { width: u32, height: u32, rgba: Vec<u8> },
    /// The view's raw values (see [`DebugView::data_description`]), RGBA, top row first,
    /// for an EXR of `depth`.
    Raw { width: u32, height: u32, samples: Samples, depth: ExrDepth },
}

/// Raw values as read back.
pub enum Samples {
    F32(Vec<f32>),
    /// Half floats' bits, as the renderer holds the HDR image ([`Renderer::render_hdr_half`]).
    F16(Vec<u16>),
}

/// Render `input` and read it back: the picture, or for an EXR of `exr` depth the view's
/// raw values (the HDR views at half depth straight from the renderer's half-float HDR
/// image, which needs no data pass and is half the bytes).
pub fn read_frame(renderer: &mut Renderer, input: &FrameInput, exr: Option<ExrDepth>) -> Result<Pixels> {
    let (width, height) = renderer.size();
    let pixels = match exr {
        None => Pixels::Rgba8 { width, height, rgba: renderer.render_rgba8(input)? },
        Some(depth) => {
            let half = if depth == ExrDepth::Half { renderer.render_hdr_half(input)? } else { None };
            let samples = match half {
                Some(bits) => Samples::F16(bits),
                None => Samples::F32(renderer.render_view_data(input)?.rgba),
            };
            Pixels::Raw { width, height, samples, depth }
        }
    };
    gpu_errors("rendering")?;
    Ok(pixels)
}

impl Pixels {
    /// The file's bytes: a PNG of the picture, or an EXR of the raw values.
    pub fn encode(&self) -> Result<Vec<u8>> {
        match self {
            Pixels::Rgba8 { width, height, rgba } => encode_png(*width, *height, rgba),
            Pixels::Raw { width, height, samples, depth } => encode_exr(*width, *height, samples, *depth),
        }
    }
}

/// An sRGB RGBA8 picture as PNG bytes (the encoder's defaults, as `image` saves a PNG).
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>> {
    use image::ImageEncoder as _;
    check_len(rgba.len() / 4, width, height)?;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .context("cannot encode the frame as PNG")?;
    Ok(bytes)
}

/// RGBA values as EXR bytes with `depth` channels: one layer, the channels planar,
/// run-length encoded scan line by scan line in increasing order (lossless; a rendered
/// frame's flat areas and constant alpha shrink to about a third, for less time than the
/// `exr` crate's tiled default). Floats written as half are rounded to the nearest half
/// (beyond its range, to infinity); halves written as float are exact.
pub fn encode_exr(width: u32, height: u32, samples: &Samples, depth: ExrDepth) -> Result<Vec<u8>> {
    let values = match samples {
        Samples::F32(v) => v.len(),
        Samples::F16(v) => v.len(),
    };
    check_len(values / 4, width, height)?;
    let [r, g, b, a] = match (samples, depth) {
        (Samples::F32(v), ExrDepth::Float) => planes(v, |x| x).map(FlatSamples::F32),
        (Samples::F32(v), ExrDepth::Half) => planes(v, f16::from_f32).map(FlatSamples::F16),
        (Samples::F16(v), ExrDepth::Half) => planes(v, f16::from_bits).map(FlatSamples::F16),
        (Samples::F16(v), ExrDepth::Float) => planes(v, |b| f16::from_bits(b).to_f32()).map(FlatSamples::F32),
    };
    let channels = [("R", r), ("G", g), ("B", b), ("A", a)].map(|(name, plane)| AnyChannel::new(name, plane));
    let encoding =
        Encoding { compression: Compression::RLE, blocks: Blocks::ScanLines, line_order: LineOrder::Increasing };
    let image = Image::from_encoded_channels(
        (width as usize, height as usize),
        encoding,
        AnyChannels::sort(SmallVec::from_vec(channels.into())),
    );
    let mut bytes = Cursor::new(Vec::new());
    image.write().to_buffered(&mut bytes).map_err(|e| anyhow!("cannot encode the frame as EXR: {e}"))?;
    Ok(bytes.into_inner())
}

/// Interleaved RGBA `values` as four planes, each value converted.
fn planes<S: Copy, T>(values: &[S], convert: impl Fn(S) -> T) -> [Vec<T>; 4] {
    let mut planes: [Vec<T>; 4] = std::array::from_fn(|_| Vec::with_capacity(values.len() / 4));
    for texel in values.chunks_exact(4) {
        for (plane, &value) in planes.iter_mut().zip(texel) {
            plane.push(convert(value));
        }
    }
    planes
}

fn check_len(pixels: usize, width: u32, height: u32) -> Result<()> {
    if pixels != width as usize * height as usize {
        anyhow::bail!("the GPU returned {pixels} pixels for a {width}x{height} frame");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values over the range a frame holds: dark, mid, bright HDR, negative, zero.
    fn values(width: u32, height: u32) -> Vec<f32> {
        (0..width * height * 4)
            .map(|i| ((i as f32 * 0.37).sin() * 3.0).powi(3) * if i % 7 == 0 { 1e-3 } else { 1.0 })
            .collect()
    }

    #[test]
    fn half_decodes_within_half_precision_of_float() {
        let (width, height) = (67, 35);
        let rgba = values(width, height);
        let decode = |bytes: &[u8]| {
            image::load_from_memory_with_format(bytes, image::ImageFormat::OpenExr).unwrap().to_rgba32f().into_raw()
        };
        let float = decode(&encode_exr(width, height, &Samples::F32(rgba.clone()), ExrDepth::Float).unwrap());
        let half_bytes = encode_exr(width, height, &Samples::F32(rgba.clone()), ExrDepth::Half).unwrap();
        let half = decode(&half_bytes);
        assert_eq!(float, rgba, "float is lossless");
        for (i, (h, f)) in half.iter().zip(&float).enumerate() {
            // Half has 11 significant bits: relative error at most 2^-11 in its normal range.
            assert!((h - f).abs() <= 1e-3 * f.abs().max(6.1e-5), "value {i}: half {h} vs float {f}");
        }
        assert!(
            half_bytes.len() < encode_exr(width, height, &Samples::F32(rgba.clone()), ExrDepth::Float).unwrap().len()
        );
    }

    #[test]
    fn halves_read_back_write_as_the_same_file_as_their_floats() {
        let (width, height) = (33, 17);
        let bits: Vec<u16> = values(width, height).into_iter().map(|v| f16::from_f32(v).to_bits()).collect();
        let floats: Vec<f32> = bits.iter().map(|&b| f16::from_bits(b).to_f32()).collect();
        for depth in [ExrDepth::Half, ExrDepth::Float] {
            assert_eq!(
                encode_exr(width, height, &Samples::F16(bits.clone()), depth).unwrap(),
                encode_exr(width, height, &Samples::F32(floats.clone()), depth).unwrap(),
                "{depth:?}"
            );
        }
    }

    #[test]
    fn float_exr_holds_the_values_and_png_is_the_bytes_image_writes() {
        let (width, height) = (40, 24);
        let rgba = values(width, height);
        let exr = encode_exr(width, height, &Samples::F32(rgba.clone()), ExrDepth::Float).unwrap();
        let decoded = image::load_from_memory_with_format(&exr, image::ImageFormat::OpenExr).unwrap();
        assert_eq!(decoded.to_rgba32f().into_raw(), rgba);
        let bytes: Vec<u8> = (0..width * height * 4).map(|i| (i * 7 % 256) as u8).collect();
        let mut png = Cursor::new(Vec::new());
        image::RgbaImage::from_raw(width, height, bytes.clone())
            .unwrap()
            .write_to(&mut png, image::ImageFormat::Png)
            .unwrap();
        assert_eq!(encode_png(width, height, &bytes).unwrap(), png.into_inner());
        assert!(encode_png(width, height + 1, &bytes).unwrap_err().to_string().contains("for a 40x25 frame"));
    }
}
