//! Every render target, with its format and why (ARCHITECTURE.md repeats this table).
//! Screen-sized targets are rebuilt on resize. SSAO, DoF and shadow passes own their own
//! targets (see ARCHITECTURE.md for the full table).
//!
//! | target        | format        | why |
//! |---------------|---------------|-----|
//! | depth buffer  | Depth32Float  | z-test for the G-buffer; read-only for light volumes |
//! | gbuf depth    | R32Float      | linear view depth in metres: ~0.06 mm steps at 1 km, SSAO-grade |
//! | gbuf normal   | Rgba16Float   | view-space normal xyz; w = emissive intensity (radiance of the brightest channel) |
//! | gbuf albedo   | Rgba8Unorm    | diffuse colour, gamma-2 encoded (sqrt written, squared read: sRGB's precision in the darks at none of its encode cost, which lavapipe pays per pixel); alpha = AO term (1 = unoccluded) |
//! | gbuf specular | Rgba8Unorm    | specular colour; alpha = gloss |
//! | gbuf emissive | Rgba8Unorm    | emissive colour / intensity, gamma-2 encoded like albedo; alpha = the material's baked occlusion |
//! | hdr           | Rgba16Float   | lighting accumulation, additive blending (the talk's FP16) |
//! | light count   | Rg16Float     | light-overlap count, additive (exact integers up to 2048); g = the focused light's reach |
//! | output        | Rgba8UnormSrgb| what the viewport shows and PNGs hold |
//! | view data     | Rgba32Float   | a debug view's raw values for EXR export and tests |
//! | shadow maps   | Depth32Float  | opaque + translucent shadow depth (passes/shadow.rs owns them) |

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
pub const GBUF_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
pub const GBUF_NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const GBUF_ALBEDO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const GBUF_SPECULAR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const GBUF_EMISSIVE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const LIGHT_COUNT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub const VIEW_DATA_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// GPU memory the frame's screen-sized targets take per output pixel, bytes: the screen
/// targets above (62), SSAO's and DoF's targets at their largest (full-size AO: 40; DoF:
/// 24, its 32-bit output included), rounded up.
pub const BYTES_PER_PIXEL: u64 = 128;

/// The GPU memory a renderer may spend on its screen-sized targets, and separately on the
/// scene's geometry, unless `LOOKDEV_GPU_BUDGET_MIB` says otherwise: 4 GiB.
pub const DEFAULT_BUDGET_MIB: u64 = 4096;

/// The budget in MiB: `LOOKDEV_GPU_BUDGET_MIB`, else [`DEFAULT_BUDGET_MIB`].
pub fn budget_mib() -> u64 {
    std::env::var("LOOKDEV_GPU_BUDGET_MIB").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_BUDGET_MIB)
}

/// Whether a `width` x `height` frame fits the device's texture limit and the memory
/// budget; the error is one sentence with the sizes.
pub fn check_frame_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), crate::gpu::GpuError> {
    let max = device.limits().max_texture_dimension_2d;
    if width > max || height > max {
        return Err(crate::gpu::GpuError::TooLarge(format!(
            "a {width}x{height} frame is larger than this GPU's {max}x{max} texture limit"
        )));
    }
    let budget_mib = budget_mib();
    let needed = width as u64 * height as u64 * BYTES_PER_PIXEL;
    if needed > budget_mib << 20 {
        return Err(crate::gpu::GpuError::TooLarge(format!(
            "a {width}x{height} frame needs about {} MiB of GPU memory for its render targets, more than the {budget_mib} MiB budget (set LOOKDEV_GPU_BUDGET_MIB to allow more)",
            needed >> 20
        )));
    }
    Ok(())
}

/// A texture with its default view.
pub struct Target {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl Target {
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> Target {
        Self::with_view_formats(device, label, width, height, format, usage, &[])
    }

    /// A target whose texture may also be viewed in `view_formats` (e.g. the sRGB output
    /// viewed as plain Rgba8Unorm by a UI that samples raw bytes).
    pub fn with_view_formats(
        device: &wgpu::Device,
        label: &str,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
        view_formats: &[wgpu::TextureFormat],
    ) -> Target {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: width.max(1), height: height.max(1), depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats,
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Target { texture, view }
    }
}

/// The screen-sized targets.
pub struct ScreenTargets {
    pub width: u32,
    pub height: u32,
    pub depth: Target,
    pub gbuf_depth: Target,
    pub gbuf_normal: Target,
    pub gbuf_albedo: Target,
    pub gbuf_specular: Target,
    /// Emissive colour (rgb, times `gbuf_normal`'s w) and baked occlusion (a).
    pub gbuf_emissive: Target,
    pub hdr: Target,
    pub light_count: Target,
    pub output: Target,
    pub view_data: Target,
    /// The opaque linear depth, copied before depth-map-writing transparencies overwrite
    /// `gbuf_depth`, so a frame resumed at SSAO or lighting starts from it
    /// (`Renderer::render_from`).
    pub gbuf_depth_opaque: Target,
}

impl Target {
    /// GPU memory of the texture (its one mip level), bytes.
    pub fn bytes(&self) -> u64 {
        let size = self.texture.size();
        let texel = self.texture.format().block_copy_size(Some(wgpu::TextureAspect::All)).unwrap_or(4);
        u64::from(size.width) * u64::from(size.height) * u64::from(size.depth_or_array_layers) * u64::from(texel)
    }
}

impl ScreenTargets {
    /// Every target with its name, for the memory readout.
    pub fn named(&self) -> Vec<(&'static str, &Target)> {
        vec![
            ("depth buffer", &self.depth),
            ("gbuf depth", &self.gbuf_depth),
            ("gbuf depth (opaque copy)", &self.gbuf_depth_opaque),
            ("gbuf normal", &self.gbuf_normal),
            ("gbuf albedo", &self.gbuf_albedo),
            ("gbuf specular", &self.gbuf_specular),
            ("gbuf emissive", &self.gbuf_emissive),
            ("hdr", &self.hdr),
            ("light count", &self.light_count),
            ("output", &self.output),
            ("view data", &self.view_data),
        ]
    }

    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> ScreenTargets {
        use wgpu::TextureUsages as U;
        let rt = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let t = |label, format| Target::new(device, label, width, height, format, rt);
        ScreenTargets {
            width,
            height,
            depth: t("depth buffer", DEPTH_FORMAT),
            gbuf_depth: Target::new(device, "gbuf depth", width, height, GBUF_DEPTH_FORMAT, rt | U::COPY_DST),
            gbuf_depth_opaque: Target::new(
                device,
                "gbuf depth (opaque copy)",
                width,
                height,
                GBUF_DEPTH_FORMAT,
                U::COPY_SRC | U::COPY_DST,
            ),
            gbuf_normal: t("gbuf normal", GBUF_NORMAL_FORMAT),
            gbuf_albedo: t("gbuf albedo", GBUF_ALBEDO_FORMAT),
            gbuf_specular: t("gbuf specular", GBUF_SPECULAR_FORMAT),
            gbuf_emissive: t("gbuf emissive", GBUF_EMISSIVE_FORMAT),
            hdr: t("hdr", HDR_FORMAT),
            light_count: t("light count", LIGHT_COUNT_FORMAT),
            output: Target::with_view_formats(
                device,
                "output",
                width,
                height,
                OUTPUT_FORMAT,
                rt,
                &[wgpu::TextureFormat::Rgba8Unorm],
            ),
            view_data: t("view data", VIEW_DATA_FORMAT),
        }
    }
}
