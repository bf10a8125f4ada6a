//! Material textures on the GPU: each image is uploaded once with a full mip chain built on
//! the CPU, viewable as colour (sRGB decoded) or as data (linear), and the glTF samplers
//! are created once per distinct wrap/filter combination.
//!
//! Mip levels are 2x2 box filters of the level above (odd sizes take the edge texel once
//! more), averaged in linear light for colour images (an sRGB checker averages to the
//! right grey, not a dark one) and as stored values for data images. Alpha is averaged
//! linearly. This is what keeps a textured floor from shimmering at a distance.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use crate::scene::{MipFilter, Sampler, Wrap};

/// One uploaded image, viewed as a colour (sRGB decoded) or as data (linear).
pub struct TextureViews {
    pub srgb: wgpu::TextureView,
    pub linear: wgpu::TextureView,
    /// Bytes of GPU memory the texture and its mips take.
    pub bytes: u64,
}

/// The material samplers' anisotropy (where every filter is linear). scene_data.wgsl's
/// `bounded_uv` shortens a pixel's footprint to this many times the texture, so the two must
/// agree (a test checks).
pub const MATERIAL_ANISOTROPY: u16 = 4;

/// Number of mip levels of a full chain down to 1x1.
pub fn mip_level_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

fn linear_to_srgb(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let c = if x <= 0.0031308 { x * 12.92 } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (c * 255.0 + 0.5) as u8
}

/// The next mip level of an RGBA8 image (half size, at least 1 per side).
pub fn downsample(rgba8: &[u8], width: u32, height: u32, srgb: bool, decode: &[f32; 256]) -> (Vec<u8>, u32, u32) {
    let (w2, h2) = ((width / 2).max(1), (height / 2).max(1));
    let mut out = vec![0u8; (w2 * h2 * 4) as usize];
    let texel = |x: u32, y: u32| ((y.min(height - 1) * width + x.min(width - 1)) * 4) as usize;
    for y in 0..h2 {
        for x in 0..w2 {
            let (x0, y0) = (x * 2, y * 2);
            let (x1, y1) = (if width > 1 { x0 + 1 } else { x0 }, if height > 1 { y0 + 1 } else { y0 });
            let corners = [texel(x0, y0), texel(x1, y0), texel(x0, y1), texel(x1, y1)];
            let o = ((y * w2 + x) * 4) as usize;
            for c in 0..4 {
                if srgb && c < 3 {
                    let sum: f32 = corners.iter().map(|&i| decode[rgba8[i + c] as usize]).sum();
                    out[o + c] = linear_to_srgb(sum * 0.25);
                } else {
                    let sum: u32 = corners.iter().map(|&i| rgba8[i + c] as u32).sum();
                    out[o + c] = ((sum + 2) / 4) as u8;
                }
            }
        }
    }
    (out, w2, h2)
}

/// Every mip level of an image, largest first, concatenated (wgpu's mip-major order).
pub fn mip_chain(rgba8: &[u8], width: u32, height: u32, srgb: bool) -> Vec<u8> {
    let decode: [f32; 256] = std::array::from_fn(|i| srgb_to_linear(i as u8));
    let mut data = rgba8.to_vec();
    let (mut level, mut w, mut h) = (rgba8.to_vec(), width, height);
    while w > 1 || h > 1 {
        let (next, w2, h2) = downsample(&level, w, h, srgb, &decode);
        data.extend_from_slice(&next);
        (level, w, h) = (next, w2, h2);
    }
    data
}

/// Uploads an RGBA8 image with its mip chain (built here, `srgb`: averaged in linear light).
pub fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    width: u32,
    height: u32,
    rgba8: &[u8],
    srgb: bool,
) -> TextureViews {
    let data = mip_chain(rgba8, width, height, srgb);
    upload_levels(device, queue, label, width, height, &data)
}

/// Uploads an image whose mip chain is already built ([`mip_chain`]).
pub fn upload_levels(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    width: u32,
    height: u32,
    levels: &[u8],
) -> TextureViews {
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: mip_level_count(width, height),
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[wgpu::TextureFormat::Rgba8UnormSrgb],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        levels,
    );
    TextureViews {
        srgb: texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(wgpu::TextureFormat::Rgba8UnormSrgb),
            ..Default::default()
        }),
        linear: texture.create_view(&wgpu::TextureViewDescriptor::default()),
        bytes: levels.len() as u64,
    }
}

fn address_mode(wrap: Wrap) -> wgpu::AddressMode {
    match wrap {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
        Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
    }
}

fn filter(linear: bool) -> wgpu::FilterMode {
    if linear { wgpu::FilterMode::Linear } else { wgpu::FilterMode::Nearest }
}

/// One wgpu sampler per distinct glTF sampler.
#[derive(Default)]
pub struct Samplers {
    made: HashMap<Sampler, wgpu::Sampler>,
}

impl Samplers {
    pub fn get(&mut self, device: &wgpu::Device, sampler: Sampler) -> wgpu::Sampler {
        self.made
            .entry(sampler)
            .or_insert_with(|| {
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some("material"),
                    address_mode_u: address_mode(sampler.wrap_u),
                    address_mode_v: address_mode(sampler.wrap_v),
                    mag_filter: filter(sampler.mag_linear),
                    min_filter: filter(sampler.min_linear),
                    mipmap_filter: if sampler.mip == MipFilter::Linear {
                        wgpu::MipmapFilterMode::Linear
                    } else {
                        wgpu::MipmapFilterMode::Nearest
                    },
                    // No mip mode: level 0 only.
                    lod_max_clamp: if sampler.mip == MipFilter::None { 0.0 } else { 32.0 },
                    // Anisotropic filtering needs every filter linear (WebGPU's rule).
                    anisotropy_clamp: if sampler.mag_linear && sampler.min_linear && sampler.mip == MipFilter::Linear {
                        MATERIAL_ANISOTROPY
                    } else {
                        1
                    },
                    ..Default::default()
                })
            })
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_counts() {
        assert_eq!(mip_level_count(1, 1), 1);
        let wgsl = format!("const MATERIAL_ANISOTROPY: f32 = {MATERIAL_ANISOTROPY}.0;");
        assert!(crate::shader::SCENE_DATA.contains(&wgsl), "scene_data.wgsl lacks {wgsl}");
        assert_eq!(mip_level_count(2, 2), 2);
        assert_eq!(mip_level_count(1024, 1024), 11);
        assert_eq!(mip_level_count(1024, 1), 11);
        assert_eq!(mip_level_count(3, 5), 3);
    }

    #[test]
    fn chain_sizes_add_up() {
        for (w, h) in [(1, 1), (4, 4), (5, 3), (1, 8), (64, 16)] {
            let data = mip_chain(&vec![128; (w * h * 4) as usize], w, h, true);
            let mut expected = 0;
            let (mut x, mut y) = (w, h);
            for _ in 0..mip_level_count(w, h) {
                expected += x * y * 4;
                (x, y) = ((x / 2).max(1), (y / 2).max(1));
            }
            assert_eq!(data.len(), expected as usize, "{w}x{h}");
        }
    }

    #[test]
    fn srgb_checker_averages_in_linear_light() {
        // Black and white 1x1 checks: the 1x1 level is linear 0.5, i.e. sRGB 188, not 128.
        let mut rgba8 = Vec::new();
        for y in 0..4 {
            for x in 0..4 {
                let v = if (x + y) % 2 == 0 { 255 } else { 0 };
                rgba8.extend_from_slice(&[v, v, v, 255]);
            }
        }
        let colour = mip_chain(&rgba8, 4, 4, true);
        let last = &colour[colour.len() - 4..];
        assert!((last[0] as i32 - 188).abs() <= 1, "{last:?}");
        assert_eq!(last[3], 255);
        let data = mip_chain(&rgba8, 4, 4, false);
        let last = &data[data.len() - 4..];
        assert!((last[0] as i32 - 128).abs() <= 1, "{last:?}");
    }
}
