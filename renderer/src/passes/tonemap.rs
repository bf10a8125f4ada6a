//! Tone mapping + colour grading pass: reads the HDR target and writes the sRGB output
//! (exposure in EV, white balance, ACES-fitted / Reinhard / filmic / linear curve, saturation,
//! contrast, lift/gamma/gain, then the look's creative LUT). The math is in
//! shaders/tonemap_curves.wgsl and mirrored on the CPU by `reference::tonemap`, which the
//! tests compare against.
//!
//! The creative LUT ([`CreativeLut`], `grading.lut_file`) is a `.cube` table uploaded once,
//! when the renderer is given another one, into a 3D half-float texture (red along x) and
//! read with one trilinear sample at the lattice points' texel centres, as Unity's and
//! Godot's grading-LUT slots do. It takes the graded picture's display-encoded (sRGB)
//! values and `grading.lut_mix` of its answer is blended in. Without one (or at mix 0) a
//! 2x2x2 identity is bound and the `TONE_CREATIVE_LUT` switch compiles the step out. The
//! fused DoF composite tone-maps through the same function, so it binds the same group.

use std::sync::Arc;

use crate::cube_lut::CubeLut;
use crate::frame::FrameCtx;
use crate::gpu::GpuError;
use crate::layouts::Layouts;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};

pub struct TonemapPass {
    /// Specialised by the frame's tone-curve switches.
    pipeline: PipelineVariants,
    /// The creative LUT bound at group 2.
    pub creative_lut: CreativeLut,
}

impl TonemapPass {
    /// `format` is the output's format (sRGB, so the hardware encodes).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        format: wgpu::TextureFormat,
    ) -> Result<TonemapPass, GpuError> {
        let module = shader::module(device, &shader::TONEMAP)?;
        let layout =
            Layouts::pipeline_layout(device, "tonemap", &[&layouts.frame, &layouts.hdr_input, &layouts.creative_lut]);
        let pipeline = super::fullscreen_variants(
            device,
            &shader::TONEMAP,
            super::FullscreenDesc {
                label: "tonemap",
                layout,
                module,
                fragment_entry: "tonemap_fs",
                targets: vec![Some(format.into())],
                constants: Vec::new(),
            },
        )?;
        Ok(TonemapPass { pipeline, creative_lut: CreativeLut::new(device, queue, &layouts.creative_lut) })
    }

    /// Draw the next frames with the pipeline specialised for `switches` (None: the general pipeline).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.pipeline.select(switches);
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "tonemap";

    /// Exposure, the tone curve and the grade from `hdr_input` into the sRGB output.
    pub fn record(&self, ctx: &mut FrameCtx, hdr_input: &wgpu::BindGroup) {
        let timestamps = ctx.scope(Self::LABEL);
        let groups = [(1, hdr_input), (2, self.creative_lut.bind_group())];
        ctx.fullscreen("tonemap", self.pipeline.pipeline(), &groups, &[&ctx.targets.output.view], timestamps);
    }
}

/// The creative LUT on the GPU: the table last given, its texture and bind group.
pub struct CreativeLut {
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// The table uploaded (None: the identity is bound).
    lut: Option<Arc<CubeLut>>,
    bind_group: wgpu::BindGroup,
    /// How many tables were uploaded (a test checks an unchanged LUT is not sent again).
    uploads: u64,
}

impl CreativeLut {
    fn new(device: &wgpu::Device, queue: &wgpu::Queue, layout: &wgpu::BindGroupLayout) -> CreativeLut {
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("creative lut"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let identity = CubeLut::identity(2);
        let bind_group = Self::upload(device, queue, layout, &sampler, &identity);
        CreativeLut { layout: layout.clone(), sampler, lut: None, bind_group, uploads: 0 }
    }

    /// Hold `lut` (None: the identity, and the step off); uploaded only when it is not the
    /// table held already. True when it changed.
    pub fn set(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, lut: Option<Arc<CubeLut>>) -> bool {
        let same = match (&self.lut, &lut) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b) || a == b,
            (a, b) => a.is_none() && b.is_none(),
        };
        if same {
            return false;
        }
        let table = lut.clone().unwrap_or_else(|| Arc::new(CubeLut::identity(2)));
        self.bind_group = Self::upload(device, queue, &self.layout, &self.sampler, &table);
        self.uploads += u64::from(lut.is_some());
        self.lut = lut;
        true
    }

    /// The table held (None: none).
    pub fn lut(&self) -> Option<&Arc<CubeLut>> {
        self.lut.as_ref()
    }

    /// How many tables were uploaded since the renderer was made.
    pub fn uploads(&self) -> u64 {
        self.uploads
    }

    pub fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }

    /// `lut` as an `N³` RGBA16F texture (red along x, then green, then blue: the `.cube`
    /// order) and its bind group.
    fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        lut: &CubeLut,
    ) -> wgpu::BindGroup {
        let n = lut.size as u32;
        let size = wgpu::Extent3d { width: n, height: n, depth_or_array_layers: n };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("creative lut"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D3,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let texels: Vec<u16> =
            lut.table.iter().flat_map(|[r, g, b]| [*r, *g, *b, 1.0]).map(super::environment::f16_bits).collect();
        queue.write_texture(
            texture.as_image_copy(),
            bytemuck::cast_slice(&texels),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(n * 8), rows_per_image: Some(n) },
            size,
        );
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("creative lut"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(sampler) },
            ],
        })
    }
}
