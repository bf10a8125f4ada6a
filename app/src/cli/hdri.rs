//! `lookdev hdri studio|uniform --out FILE.hdr [--size WxH] [--radiance R]`: a built-in
//! environment written as a Radiance `.hdr`, to try image-based lighting without a file of
//! one's own (lookdev ships no photographed HDRI): the synthetic studio
//! (`environment::studio_panorama`: a sky gradient over a dim ground, a warm key light up
//! front-right and a cooler fill back-left, radiance up to 8.4) or a uniform radiance (the
//! white furnace's environment).

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use lookdev_renderer::environment::{Panorama, hdri, studio_panorama};

use crate::document::files;

/// Which built-in environment [`write_hdri`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BuiltinHdri {
    /// Two soft lights over a sky gradient and a dim ground.
    Studio,
    /// The same radiance from every direction (`--radiance`).
    Uniform,
}

#[derive(Args, Debug)]
pub struct HdriArgs {
    /// Which environment: studio or uniform.
    #[arg(value_enum)]
    pub kind: BuiltinHdri,
    /// The .hdr file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Its size in texels, WxH (an equirectangular panorama is twice as wide as high).
    #[arg(long, value_parser = super::parse_size, default_value = "1024x512")]
    pub size: (u32, u32),
    /// The uniform environment's radiance (each channel).
    #[arg(long, default_value_t = 1.0)]
    pub radiance: f32,
}

/// The largest side written (the reader scales wider panoramas down to 2048 anyway).
const MAX_WIDTH: u32 = 8192;

/// Write `args`' environment; returns the sentence saying what was written.
pub fn write_hdri(args: &HdriArgs) -> Result<String> {
    let (width, height) = args.size;
    if width != 2 * height || width > MAX_WIDTH {
        bail!("--size {width}x{height} must be twice as wide as high and at most {MAX_WIDTH} wide (equirectangular)");
    }
    if !(args.radiance.is_finite() && args.radiance >= 0.0 && args.radiance <= 65000.0) {
        bail!("--radiance {} must be from 0 to 65000", args.radiance);
    }
    if !args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("hdr")) {
        bail!("--out {} must end in .hdr (a Radiance RGBE file)", args.out.display());
    }
    files::check_writable(&args.out)?;
    let panorama: Panorama = match args.kind {
        BuiltinHdri::Studio => studio_panorama(width, height),
        BuiltinHdri::Uniform => Panorama::uniform(width, height, [args.radiance; 3]),
    };
    files::write_atomic(&args.out, &hdri::encode_hdr(&panorama))?;
    Ok(format!("wrote the {:?} environment, {width}x{height}, to {}\n", args.kind, args.out.display()).to_lowercase())
}
