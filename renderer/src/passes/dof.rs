//! Depth of field (the talk's "Depth of Field" slides), on the HDR image after the light
//! volumes and before tone mapping:
//!
//! The circle of confusion of a full-size pixel is a few operations on its linear depth
//! (`signed_coc`), so no pass stores it in a full-size map: the passes that need it compute
//! it from the depth they read anyway.
//!
//! 1. `dof downsample`: HDR colour premultiplied by each pixel's CoC weight at half size,
//!    with each 2x2 block's largest |CoC| and mean depth, then the same at quarter size
//!    (the talk's "image a quarter size per side"; the 4x4 CoC maximum and depth mean).
//! 2. `dof blur`: separable Gaussians (horizontal then vertical). Level 1 at half size;
//!    levels 2 and 3 and the blurred CoC / depth maps at quarter size, in one pair of MRT
//!    passes. Widths scale with the output height, and the box downsample and bilinear
//!    upsample are subtracted from each level's kernel, so the look is the same at every size.
//! 3. `dof composite` (full size): the depth-ordering test picks the pixel's own or the
//!    blurred CoC, which selects two neighbouring levels among {sharp, 1, 2, 3} and their
//!    blend; written to [`DofTargets::output`], which the tone-mapping pass then reads.
//!    The colour levels are read through a bilinear sampler (one filtered fetch instead of
//!    four loads and the weights by hand: the pass went from 84 to 62 ms at 1280x720 on
//!    lavapipe); the CoC / depth map, not filterable, is interpolated by hand.
//!
//! The WGSL is shaders/dof.wgsl (+ dof_shared.wgsl, which the debug views share); the CPU
//! reference for every formula is `reference::dof`. Formats: colour levels are Rgba16Float
//! like the HDR target (premultiplied: rgb * w, w); the CoC / depth maps are Rg32Float,
//! because the depth-ordering test compares depths to 0.2 %.

use wgpu::util::DeviceExt;

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::{Layouts, unfiltered_texture, uniform_buffer};
use crate::reference::dof as reference;
use crate::settings::DofSettings;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};
use crate::targets::{ScreenTargets, Target};

/// Premultiplied colour levels: rgb * w, w (w = the CoC weight).
pub const LEVEL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// r: CoC, g: depth in metres (half and quarter size: downsampled, then blurred).
pub const COC_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;

/// WGSL `Dof` (dof_shared.wgsl): the circle of confusion's parameters and the blur levels'
/// widths.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DofUniform {
    pub far_amount: f32,
    pub focal_depth_m: f32,
    pub no_blur_range_m: f32,
    pub max_blur_range_m: f32,
    /// 0 with the near field off.
    pub near_amount: f32,
    pub near_no_blur_range_m: f32,
    pub near_max_blur_range_m: f32,
    pub _pad0: f32,
    /// Gaussian standard deviations in texels of the target each runs on: level 1 at half
    /// size, levels 2 and 3 at quarter size (level 3's also spread the CoC and depth maps,
    /// which span as far as the widest level).
    pub level1_sigma_texels: f32,
    pub level2_sigma_texels: f32,
    pub level3_sigma_texels: f32,
    pub _pad1: f32,
}

impl DofUniform {
    /// The block for `settings` at an output `height` pixels high. Invalid values (which
    /// validation reports) are made safe here, never divided by.
    pub fn new(settings: &DofSettings, height: u32) -> DofUniform {
        let s = settings.clamped();
        let sigmas = reference::level_sigmas_px(&s, height);
        DofUniform {
            far_amount: s.dof_amount,
            focal_depth_m: s.focal_depth_m,
            no_blur_range_m: s.no_blur_range_m,
            max_blur_range_m: s.max_blur_range_m,
            near_amount: if s.near_enabled { s.near_amount } else { 0.0 },
            near_no_blur_range_m: s.near_no_blur_range_m,
            near_max_blur_range_m: s.near_max_blur_range_m,
            _pad0: 0.0,
            level1_sigma_texels: reference::working_sigma(sigmas[0], 2),
            level2_sigma_texels: reference::working_sigma(sigmas[1], 4),
            level3_sigma_texels: reference::working_sigma(sigmas[2], 4),
            _pad1: 0.0,
        }
    }
}

/// The DoF's own targets, rebuilt on resize.
pub struct DofTargets {
    /// Half size: premultiplied colour, its horizontal blur, and level 1; the 2x2 CoC max
    /// and depth mean.
    pub half: Target,
    pub half_coc_depth: Target,
    pub half_ping: Target,
    pub level1: Target,
    /// Quarter size: premultiplied colour and the CoC max / depth mean.
    pub quarter: Target,
    pub quarter_coc_depth: Target,
    /// Quarter size: horizontal blurs of levels 2, 3 and of the CoC / depth maps.
    pub ping2: Target,
    pub ping3: Target,
    pub ping_coc_depth: Target,
    /// Quarter size: levels 2 and 3, and the blurred CoC map (r) + blurred depth map (g).
    pub level2: Target,
    pub level3: Target,
    pub blurred_coc_depth: Target,
    /// Full size: the image with depth of field (HDR, before tone mapping, half floats like
    /// the HDR target; the fused composite tone-maps the value rounded to half precision,
    /// so tone-mapping this target later gives exactly what it wrote).
    pub output: Target,
}

/// The DoF output's format (see [`DofTargets::output`]).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

impl DofTargets {
    /// Every target with its name, for the memory readout.
    pub fn named(&self) -> Vec<(&'static str, &Target)> {
        vec![
            ("dof half", &self.half),
            ("dof half coc/depth", &self.half_coc_depth),
            ("dof half ping", &self.half_ping),
            ("dof level 1", &self.level1),
            ("dof quarter", &self.quarter),
            ("dof quarter coc/depth", &self.quarter_coc_depth),
            ("dof ping 2", &self.ping2),
            ("dof ping 3", &self.ping3),
            ("dof ping coc/depth", &self.ping_coc_depth),
            ("dof level 2", &self.level2),
            ("dof level 3", &self.level3),
            ("dof blurred coc/depth", &self.blurred_coc_depth),
            ("dof output", &self.output),
        ]
    }
}

impl DofTargets {
    fn new(device: &wgpu::Device, (w, h): (u32, u32)) -> DofTargets {
        use wgpu::TextureUsages as U;
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let (hw, hh) = (w.div_ceil(2), h.div_ceil(2));
        let (qw, qh) = (w.div_ceil(4), h.div_ceil(4));
        let half = |label| Target::new(device, label, hw, hh, LEVEL_FORMAT, usage);
        let quarter = |label, format| Target::new(device, label, qw, qh, format, usage);
        DofTargets {
            half: half("dof half"),
            half_coc_depth: Target::new(device, "dof half coc depth", hw, hh, COC_DEPTH_FORMAT, usage),
            half_ping: half("dof half ping"),
            level1: half("dof level 1"),
            quarter: quarter("dof quarter", LEVEL_FORMAT),
            quarter_coc_depth: quarter("dof quarter coc depth", COC_DEPTH_FORMAT),
            ping2: quarter("dof ping 2", LEVEL_FORMAT),
            ping3: quarter("dof ping 3", LEVEL_FORMAT),
            ping_coc_depth: quarter("dof ping coc depth", COC_DEPTH_FORMAT),
            level2: quarter("dof level 2", LEVEL_FORMAT),
            level3: quarter("dof level 3", LEVEL_FORMAT),
            blurred_coc_depth: quarter("dof blurred coc depth", COC_DEPTH_FORMAT),
            output: Target::new(device, "dof output", w, h, OUTPUT_FORMAT, usage),
        }
    }

    fn size(&self) -> (u32, u32) {
        (self.output.texture.width(), self.output.texture.height())
    }
}

struct BindGroups {
    downsample_half: wgpu::BindGroup,
    downsample_quarter: wgpu::BindGroup,
    blur_half_x: wgpu::BindGroup,
    blur_half_y: wgpu::BindGroup,
    blur_quarter_x: wgpu::BindGroup,
    blur_quarter_y: wgpu::BindGroup,
    composite: wgpu::BindGroup,
}

struct Pipelines {
    downsample_half: wgpu::RenderPipeline,
    downsample_quarter: wgpu::RenderPipeline,
    blur_half: [wgpu::RenderPipeline; 2],
    blur_quarter: [wgpu::RenderPipeline; 2],
    composite: wgpu::RenderPipeline,
    /// Specialised by the frame's tone-curve switches.
    composite_tonemapped: PipelineVariants,
}

impl Pipelines {
    /// Every DoF step's pipeline over the `layout` inputs.
    fn new(device: &wgpu::Device, layouts: &Layouts, layout: &wgpu::BindGroupLayout) -> Result<Pipelines, GpuError> {
        let module = shader::module(device, &shader::DOF)?;
        let pipeline_layout = Layouts::pipeline_layout(device, "dof", &[&layouts.frame, layout]);
        let tonemapped_layout =
            Layouts::pipeline_layout(device, "dof + tonemap", &[&layouts.frame, layout, &layouts.creative_lut]);
        let composite_tonemapped = super::fullscreen_variants(
            device,
            &shader::DOF,
            super::FullscreenDesc {
                label: "dof composite + tonemap",
                layout: tonemapped_layout,
                module: module.clone(),
                fragment_entry: "dof_composite_tonemapped_fs",
                targets: vec![Some(crate::targets::OUTPUT_FORMAT.into()), Some(OUTPUT_FORMAT.into())],
                constants: Vec::new(),
            },
        )?;
        let pipeline = |label: &str, entry: &str, formats: &[wgpu::TextureFormat], constants: &[(&str, f64)]| {
            let targets: Vec<Option<wgpu::ColorTargetState>> = formats.iter().map(|f| Some((*f).into())).collect();
            super::fullscreen_pipeline_with(device, label, &pipeline_layout, &module, entry, &targets, constants)
        };
        let quarter_formats = [LEVEL_FORMAT, LEVEL_FORMAT, COC_DEPTH_FORMAT];
        capture_errors(device, "creating the depth-of-field pipelines", || Pipelines {
            downsample_half: pipeline(
                "dof downsample half",
                "dof_downsample_half_fs",
                &[LEVEL_FORMAT, COC_DEPTH_FORMAT],
                &[],
            ),
            downsample_quarter: pipeline(
                "dof downsample quarter",
                "dof_downsample_quarter_fs",
                &[LEVEL_FORMAT, COC_DEPTH_FORMAT],
                &[],
            ),
            blur_half: [
                pipeline("dof blur half x", "dof_blur_half_fs", &[LEVEL_FORMAT], &[("BLUR_AXIS", 0.0)]),
                pipeline("dof blur half y", "dof_blur_half_fs", &[LEVEL_FORMAT], &[("BLUR_AXIS", 1.0)]),
            ],
            blur_quarter: [
                pipeline("dof blur quarter x", "dof_blur_quarter_fs", &quarter_formats, &[("BLUR_AXIS", 0.0)]),
                pipeline("dof blur quarter y", "dof_blur_quarter_fs", &quarter_formats, &[("BLUR_AXIS", 1.0)]),
            ],
            composite: pipeline("dof composite", "dof_composite_fs", &[OUTPUT_FORMAT], &[]),
            composite_tonemapped,
        })
    }
}

/// The DoF steps' bind group layout: the G-buffer depth, the HDR image, four
/// pass-dependent inputs, the uniforms, and the composite's three filterable blur levels
/// with their sampler.
fn input_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let entry =
        |binding, ty| wgpu::BindGroupLayoutEntry { binding, visibility: wgpu::ShaderStages::FRAGMENT, ty, count: None };
    // The G-buffer depth, the HDR image, then four pass-dependent inputs (binding 2 is
    // unused since the CoC map went).
    let mut entries: Vec<_> = [0, 1, 3, 4, 5, 6].into_iter().map(|i| entry(i, unfiltered_texture())).collect();
    entries.push(entry(7, uniform_buffer()));
    // The composite's three blur levels again, filterable, with a bilinear sampler.
    for binding in 8..11 {
        entries.push(entry(
            binding,
            wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
        ));
    }
    entries.push(entry(11, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)));
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("dof inputs"), entries: &entries })
}

/// A 1x1 zero texture bound where a step reads no input.
fn dummy_texture(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("dof dummy"),
                size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba16Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &[0; 8],
        )
        .create_view(&Default::default())
}

pub struct DofPass {
    layout: wgpu::BindGroupLayout,
    pipelines: Pipelines,
    /// The `Dof` uniform block (dof_shared.wgsl), which the debug views bind too.
    pub uniforms: wgpu::Buffer,
    dummy: wgpu::TextureView,
    /// Bilinear, clamped: the composite's reads of the blur levels.
    level_sampler: wgpu::Sampler,
    pub targets: DofTargets,
    bind_groups: BindGroups,
}

impl DofPass {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        screen: &ScreenTargets,
    ) -> Result<DofPass, GpuError> {
        let layout = input_layout(device);
        let pipelines = Pipelines::new(device, layouts, &layout)?;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("dof uniforms"),
            size: std::mem::size_of::<DofUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let dummy = dummy_texture(device, queue);
        let level_sampler = super::linear_clamp_sampler(device, "dof levels", None);
        let targets = DofTargets::new(device, (screen.width, screen.height));
        let bind_groups = Self::bind_groups(device, &layout, screen, &targets, &uniforms, &dummy, &level_sampler);
        Ok(DofPass { layout, pipelines, uniforms, dummy, level_sampler, targets, bind_groups })
    }

    fn bind_groups(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        screen: &ScreenTargets,
        t: &DofTargets,
        uniforms: &wgpu::Buffer,
        dummy: &wgpu::TextureView,
        level_sampler: &wgpu::Sampler,
    ) -> BindGroups {
        // (a, b, c, d, filtered levels 1..3); the G-buffer depth and the HDR image are always
        // bound.
        const BINDINGS: [u32; 9] = [0, 1, 3, 4, 5, 6, 8, 9, 10];
        let group = |label: &str, inputs: [&wgpu::TextureView; 7]| {
            let views = [&screen.gbuf_depth.view, &screen.hdr.view].into_iter().chain(inputs);
            let mut entries: Vec<wgpu::BindGroupEntry> = BINDINGS
                .iter()
                .zip(views)
                .map(|(&binding, v)| wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(v) })
                .collect();
            entries.push(wgpu::BindGroupEntry { binding: 7, resource: uniforms.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 11, resource: wgpu::BindingResource::Sampler(level_sampler) });
            device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
        };
        let d = dummy;
        BindGroups {
            downsample_half: group("dof downsample half", [d, d, d, d, d, d, d]),
            downsample_quarter: group("dof downsample quarter", [&t.half.view, &t.half_coc_depth.view, d, d, d, d, d]),
            blur_half_x: group("dof blur half x", [&t.half.view, d, d, d, d, d, d]),
            blur_half_y: group("dof blur half y", [&t.half_ping.view, d, d, d, d, d, d]),
            blur_quarter_x: group(
                "dof blur quarter x",
                [&t.quarter.view, &t.quarter_coc_depth.view, &t.quarter.view, d, d, d, d],
            ),
            blur_quarter_y: group(
                "dof blur quarter y",
                [&t.ping2.view, &t.ping_coc_depth.view, &t.ping3.view, d, d, d, d],
            ),
            composite: group(
                "dof composite",
                [d, d, d, &t.blurred_coc_depth.view, &t.level1.view, &t.level2.view, &t.level3.view],
            ),
        }
    }

    /// Rebuild the targets for the screen's size and the bind groups over the (new) screen
    /// targets; call whenever the screen targets were rebuilt.
    pub fn resize(&mut self, device: &wgpu::Device, screen: &ScreenTargets) {
        if self.targets.size() != (screen.width, screen.height) {
            self.targets = DofTargets::new(device, (screen.width, screen.height));
        }
        self.bind_groups = Self::bind_groups(
            device,
            &self.layout,
            screen,
            &self.targets,
            &self.uniforms,
            &self.dummy,
            &self.level_sampler,
        );
    }

    /// Draw the next frames' tone-mapped composite specialised for `switches` (None: the general pipeline).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.pipelines.composite_tonemapped.select(switches);
    }

    /// Upload this frame's parameters ([`DofUniform::new`]). `height` is the output height
    /// in pixels.
    pub fn prepare(&self, queue: &wgpu::Queue, settings: &DofSettings, height: u32) {
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&DofUniform::new(settings, height)));
    }
}

impl DofPass {
    /// Timestamp labels, in frame order (the two downsamples are one span, the four blur
    /// passes another).
    pub const DOWNSAMPLE: &'static str = "dof downsample";
    pub const BLUR: &'static str = "dof blur";
    pub const COMPOSITE: &'static str = "dof composite";
    pub const LABELS: [&'static str; 3] = [Self::DOWNSAMPLE, Self::BLUR, Self::COMPOSITE];

    /// Record every DoF pass; the result is in `targets.output`, or, with `tonemapped_output`,
    /// tone-mapped straight into that sRGB view and kept in `targets.output` too (then no
    /// tone-mapping pass is needed, and an exposure or grading edit re-runs only the tone
    /// map, over the kept composite).
    /// `tonemapped_output` comes with the tone map's creative-LUT group (passes/tonemap.rs).
    pub fn record(&self, ctx: &mut FrameCtx, tonemapped_output: Option<(&wgpu::TextureView, &wgpu::BindGroup)>) {
        let (t, g, p) = (&self.targets, &self.bind_groups, &self.pipelines);
        let timestamps = ctx.span_begin(Self::DOWNSAMPLE);
        let half = [&t.half.view, &t.half_coc_depth.view];
        ctx.fullscreen("dof downsample half", &p.downsample_half, &[(1, &g.downsample_half)], &half, timestamps);
        let timestamps = ctx.span_end(Self::DOWNSAMPLE);
        let quarter = [&t.quarter.view, &t.quarter_coc_depth.view];
        ctx.fullscreen(
            "dof downsample quarter",
            &p.downsample_quarter,
            &[(1, &g.downsample_quarter)],
            &quarter,
            timestamps,
        );
        let timestamps = ctx.span_begin(Self::BLUR);
        ctx.fullscreen("dof blur half x", &p.blur_half[0], &[(1, &g.blur_half_x)], &[&t.half_ping.view], timestamps);
        ctx.fullscreen("dof blur half y", &p.blur_half[1], &[(1, &g.blur_half_y)], &[&t.level1.view], None);
        let pings = [&t.ping2.view, &t.ping3.view, &t.ping_coc_depth.view];
        ctx.fullscreen("dof blur quarter x", &p.blur_quarter[0], &[(1, &g.blur_quarter_x)], &pings, None);
        let timestamps = ctx.span_end(Self::BLUR);
        let levels = [&t.level2.view, &t.level3.view, &t.blurred_coc_depth.view];
        ctx.fullscreen("dof blur quarter y", &p.blur_quarter[1], &[(1, &g.blur_quarter_y)], &levels, timestamps);
        let timestamps = ctx.scope(Self::COMPOSITE);
        match tonemapped_output {
            Some((output, creative_lut)) => {
                let targets = [output, &t.output.view];
                ctx.fullscreen(
                    "dof composite",
                    p.composite_tonemapped.pipeline(),
                    &[(1, &g.composite), (2, creative_lut)],
                    &targets,
                    timestamps,
                )
            }
            None => ctx.fullscreen("dof composite", &p.composite, &[(1, &g.composite)], &[&t.output.view], timestamps),
        }
    }
}
