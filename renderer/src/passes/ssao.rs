//! Screen-space ambient occlusion (the talk's "Screen-Space Ambient Occlusion" through
//! "Screen-Space Global Illumination"): reduced-size depth + normals -> SSAO with a wide and a
//! tight sample set, a tiled random reflection vector, hemisphere flip, the limiter and
//! off-screen samples that never occlude -> edge-preserving bilateral blur, N passes (each
//! horizontal then vertical) -> depth-aware upsample into the albedo target's alpha, where the
//! lighting reads it. Transparencies with `writes_depth_map` are drawn into the reduced-size
//! geometry after the downsample, so they occlude like the solid surfaces they stand for.
//! A brute-force reference (hundreds of samples per pixel at full size)
//! runs only for the `ssao-reference` view. See shaders/ssao.wgsl and reference/ssao.rs.

use glam::Vec4;
use wgpu::util::DeviceExt;

use crate::frame::FrameCtx;
use crate::frame::color_attachment;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::{Layouts, uint_texture, unfiltered_texture, uniform_buffer};
use crate::passes::{ScenePipeline, scene_pipeline};
use crate::reference::ssao as reference;
use crate::settings::SsaoSettings;
use crate::shader;
use crate::switches::{PipelineVariants, ShaderSwitches};
use crate::targets::{GBUF_ALBEDO_FORMAT, ScreenTargets, Target};

/// The AO-size targets (geometry, raw, ping, pong): one packed texel each (ao_texel.wgsl):
/// linear depth as f32, the view normal and the three AO terms (combined, wide, tight; 1 =
/// unoccluded) as half floats, so each occlusion, blur and upsample tap is one fetch.
const AO_TEXEL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
/// The brute-force reference at full size: r combined AO, g wide-set term, b tight-set term.
pub const AO_REFERENCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SsaoUniforms {
    kernel: [[f32; 4]; reference::MAX_SAMPLES],
    sample_count: f32,
    wide_count: f32,
    wide_radius_m: f32,
    tight_radius_m: f32,
    wide_strength: f32,
    tight_strength: f32,
    falloff_scale: f32,
    falloff_exponent: f32,
    limiter_px: f32,
    px_per_m_at_1m: f32,
    blur_depth_threshold: f32,
    blur_normal_cos: f32,
    strength: f32,
    reference_samples: f32,
    ratio: f32,
    _pad: f32,
    ao_viewport: Vec4,
}

/// SsaoUniforms' size (ssao_uniform.wgsl's `Ssao`).
#[cfg(test)]
pub(crate) const SSAO_UNIFORM_BYTES: usize = std::mem::size_of::<SsaoUniforms>();

/// The AO-size and reference targets.
pub struct SsaoTargets {
    /// Full size / AO size (1 or 2).
    pub ratio: u32,
    pub geometry: Target,
    /// AO-size z-buffer for the depth-map-writing transparencies (nearest wins).
    pub transparent_depth: Target,
    pub raw: Target,
    pub ping: Target,
    pub pong: Target,
    pub reference: Target,
}

impl SsaoTargets {
    /// Every target with its name, for the memory readout.
    pub fn named(&self) -> Vec<(&'static str, &Target)> {
        vec![
            ("ssao geometry", &self.geometry),
            ("ssao transparent depth", &self.transparent_depth),
            ("ssao raw", &self.raw),
            ("ssao ping", &self.ping),
            ("ssao pong", &self.pong),
            ("ssao reference", &self.reference),
        ]
    }

    fn new(device: &wgpu::Device, full: (u32, u32), ratio: u32) -> SsaoTargets {
        use wgpu::TextureUsages as U;
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC;
        let (w, h) = (full.0.div_ceil(ratio), full.1.div_ceil(ratio));
        SsaoTargets {
            ratio,
            geometry: Target::new(device, "ao geometry", w, h, AO_TEXEL_FORMAT, usage),
            transparent_depth: Target::new(
                device,
                "ao transparent depth",
                w,
                h,
                crate::targets::DEPTH_FORMAT,
                U::RENDER_ATTACHMENT,
            ),
            raw: Target::new(device, "ao raw", w, h, AO_TEXEL_FORMAT, usage),
            ping: Target::new(device, "ao ping", w, h, AO_TEXEL_FORMAT, usage),
            pong: Target::new(device, "ao pong", w, h, AO_TEXEL_FORMAT, usage),
            reference: Target::new(device, "ao reference", full.0, full.1, AO_REFERENCE_FORMAT, usage),
        }
    }

    pub fn size(&self) -> (u32, u32) {
        (self.raw.texture.width(), self.raw.texture.height())
    }
}

struct BindGroups {
    downsample: wgpu::BindGroup,
    ssao: wgpu::BindGroup,
    blur_from_raw: wgpu::BindGroup,
    blur_from_ping: wgpu::BindGroup,
    blur_from_pong: wgpu::BindGroup,
    /// The ambient + sun pass's view of the result ([`SsaoPass::lighting_layout`]): after
    /// no blur pass (the raw terms) and after one or more (the last vertical blur's).
    lighting_from_raw: wgpu::BindGroup,
    lighting_from_pong: wgpu::BindGroup,
}

pub struct SsaoPass {
    layout: wgpu::BindGroupLayout,
    /// What the ambient + sun pass reads to upsample the term in place: the final AO-size
    /// texels and the SSAO uniform block (deferred_sun.wgsl, group 2).
    pub lighting_layout: wgpu::BindGroupLayout,
    downsample: wgpu::RenderPipeline,
    /// The occlusion pass, specialised by the falloff switch.
    ssao: PipelineVariants,
    reference: wgpu::RenderPipeline,
    /// The blur along x and y, specialised by the set-terms switch.
    blur: [PipelineVariants; 2],
    upsample: wgpu::RenderPipeline,
    /// Depth-map-writing transparencies into the AO-size geometry.
    transparent: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    noise: wgpu::TextureView,
    /// Bound where a pass reads no AO-size texels.
    dummy_texel: wgpu::TextureView,
    pub targets: SsaoTargets,
    bind_groups: BindGroups,
}

fn small_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    size: u32,
    data: &[u8],
) -> wgpu::TextureView {
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            data,
        )
        .create_view(&Default::default())
}

impl SsaoPass {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        screen: &ScreenTargets,
    ) -> Result<SsaoPass, GpuError> {
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssao inputs"),
            entries: &[
                entry(0, unfiltered_texture()),
                entry(1, unfiltered_texture()),
                entry(2, uint_texture()),
                entry(4, unfiltered_texture()),
                entry(5, uint_texture()),
                entry(6, uniform_buffer()),
            ],
        });
        let lighting_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ssao term for the lighting"),
            entries: &[entry(0, uint_texture()), entry(1, uniform_buffer())],
        });
        let module = shader::module(device, &shader::SSAO)?;
        let pipeline_layout = Layouts::pipeline_layout(device, "ssao", &[&layouts.frame, &layout]);
        let variants = |label, fragment_entry, constants| {
            let (layout, module) = (pipeline_layout.clone(), module.clone());
            let targets = vec![Some(AO_TEXEL_FORMAT.into())];
            let desc = super::FullscreenDesc { label, layout, module, fragment_entry, targets, constants };
            super::fullscreen_variants(device, &shader::SSAO, desc)
        };
        let ssao = variants("ssao", "ssao_fs", Vec::new())?;
        let blur = [
            variants("ssao blur x", "ssao_blur_fs", vec![("BLUR_AXIS", 0.0)])?,
            variants("ssao blur y", "ssao_blur_fs", vec![("BLUR_AXIS", 1.0)])?,
        ];
        let pipeline =
            |label: &str, entry: &str, targets: &[Option<wgpu::ColorTargetState>], constants: &[(&str, f64)]| {
                super::fullscreen_pipeline_with(device, label, &pipeline_layout, &module, entry, targets, constants)
            };
        let (downsample, reference_pipeline, upsample) = capture_errors(device, "creating the SSAO pipelines", || {
            (
                pipeline("ssao downsample", "ssao_downsample_fs", &[Some(AO_TEXEL_FORMAT.into())], &[]),
                pipeline("ssao reference", "ssao_reference_fs", &[Some(AO_REFERENCE_FORMAT.into())], &[]),
                pipeline(
                    "ssao upsample",
                    "ssao_upsample_fs",
                    &[Some(wgpu::ColorTargetState {
                        format: GBUF_ALBEDO_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALPHA,
                    })],
                    &[],
                ),
            )
        })?;
        let transparent_module = shader::module(device, &shader::SSAO_TRANSPARENT)?;
        let transparent_layout = Layouts::pipeline_layout(
            device,
            "ssao transparent",
            &[&layouts.frame, &layouts.scene, &layouts.material, &layout],
        );
        let transparent = capture_errors(device, "creating the SSAO transparency pipeline", || {
            scene_pipeline(
                device,
                &ScenePipeline {
                    label: "ssao transparent",
                    layout: &transparent_layout,
                    module: &transparent_module,
                    vertex_entry: "ao_transparent_vs",
                    fragment_entry: Some("ao_transparent_fs"),
                    textured: None,
                    alpha_test: None,
                    depth_format: crate::targets::DEPTH_FORMAT,
                    depth_write: true,
                    depth_compare: wgpu::CompareFunction::Less,
                    targets: &[Some(AO_TEXEL_FORMAT.into())],
                    cull_back: false,
                },
            )
        })?;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ssao uniforms"),
            size: std::mem::size_of::<SsaoUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let noise =
            small_texture(device, queue, "ssao noise", wgpu::TextureFormat::Rgba8Unorm, 4, &reference::noise_texture());
        let dummy_texel = small_texture(device, queue, "dummy ao texel", AO_TEXEL_FORMAT, 1, &[0; 16]);
        let targets = SsaoTargets::new(device, (screen.width, screen.height), 2);
        let layouts = (&layout, &lighting_layout);
        let bind_groups = Self::bind_groups(device, layouts, screen, &targets, &uniforms, &noise, &dummy_texel);
        Ok(SsaoPass {
            layout,
            lighting_layout,
            downsample,
            ssao,
            reference: reference_pipeline,
            blur,
            upsample,
            transparent,
            uniforms,
            noise,
            dummy_texel,
            targets,
            bind_groups,
        })
    }

    fn bind_groups(
        device: &wgpu::Device,
        (layout, lighting_layout): (&wgpu::BindGroupLayout, &wgpu::BindGroupLayout),
        screen: &ScreenTargets,
        t: &SsaoTargets,
        uniforms: &wgpu::Buffer,
        noise: &wgpu::TextureView,
        dummy_texel: &wgpu::TextureView,
    ) -> BindGroups {
        let group = |label: &str, ao_geometry: &wgpu::TextureView, input: &wgpu::TextureView| {
            let views =
                [(0, &screen.gbuf_depth.view), (1, &screen.gbuf_normal.view), (2, ao_geometry), (4, noise), (5, input)];
            let mut entries: Vec<wgpu::BindGroupEntry> = views
                .iter()
                .map(|(i, v)| wgpu::BindGroupEntry { binding: *i, resource: wgpu::BindingResource::TextureView(v) })
                .collect();
            entries.push(wgpu::BindGroupEntry { binding: 6, resource: uniforms.as_entire_binding() });
            device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
        };
        let lighting = |label: &str, terms: &wgpu::TextureView| {
            let entries = [
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(terms) },
                wgpu::BindGroupEntry { binding: 1, resource: uniforms.as_entire_binding() },
            ];
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: lighting_layout,
                entries: &entries,
            })
        };
        BindGroups {
            lighting_from_raw: lighting("ssao raw for the lighting", &t.raw.view),
            lighting_from_pong: lighting("ssao blurred for the lighting", &t.pong.view),
            downsample: group("ssao downsample", dummy_texel, dummy_texel),
            ssao: group("ssao", &t.geometry.view, dummy_texel),
            blur_from_raw: group("ssao from raw", dummy_texel, &t.raw.view),
            blur_from_ping: group("ssao from ping", dummy_texel, &t.ping.view),
            blur_from_pong: group("ssao from pong", dummy_texel, &t.pong.view),
        }
    }

    /// Rebuild the AO targets for a new screen size or resolution setting; true when rebuilt.
    pub fn resize(&mut self, device: &wgpu::Device, screen: &ScreenTargets, full_resolution: bool) -> bool {
        let ratio = if full_resolution { 1 } else { 2 };
        let full = (screen.width, screen.height);
        if self.targets.ratio == ratio
            && self.targets.reference.texture.width() == full.0
            && self.targets.reference.texture.height() == full.1
        {
            return false;
        }
        self.targets = SsaoTargets::new(device, full, ratio);
        self.bind_groups = Self::bind_groups(
            device,
            (&self.layout, &self.lighting_layout),
            screen,
            &self.targets,
            &self.uniforms,
            &self.noise,
            &self.dummy_texel,
        );
        true
    }

    /// Draw the next frames' occlusion and blur passes specialised for `switches` (None: the general pipelines).
    pub fn specialise(&mut self, switches: Option<&ShaderSwitches>) {
        self.ssao.select(switches);
        for blur in &mut self.blur {
            blur.select(switches);
        }
    }

    /// Upload this frame's SSAO parameters. `fov_y_rad` is the camera's vertical field of view.
    pub fn prepare(&self, queue: &wgpu::Queue, settings: &SsaoSettings, fov_y_rad: f32) {
        let (samples, _, _) = settings.effective();
        let wide = settings.wide_count(samples);
        let mut kernel = [[0.0; 4]; reference::MAX_SAMPLES];
        // w: the offset's length, which the shader would otherwise take per sample.
        for (slot, k) in kernel.iter_mut().zip(reference::kernel(samples, wide)) {
            *slot = [k[0], k[1], k[2], glam::Vec3::new(k[0], k[1], k[2]).length()];
        }
        let (w, h) = self.targets.size();
        let ratio = self.targets.ratio as f32;
        let pixels_per_m = h as f32 / (2.0 * (fov_y_rad * 0.5).tan());
        let uniforms = SsaoUniforms {
            kernel,
            sample_count: samples as f32,
            wide_count: wide as f32,
            wide_radius_m: settings.wide_radius_m,
            tight_radius_m: settings.tight_radius_m,
            wide_strength: settings.wide_strength,
            tight_strength: settings.tight_strength,
            falloff_scale: settings.falloff_scale,
            falloff_exponent: settings.falloff_exponent,
            // The limiter is given in output pixels; the shader works in AO-target pixels.
            limiter_px: settings.max_screen_radius_px / ratio,
            px_per_m_at_1m: pixels_per_m,
            blur_depth_threshold: settings.blur_depth_threshold,
            blur_normal_cos: settings.blur_normal_threshold,
            strength: settings.strength,
            reference_samples: settings.reference_samples as f32,
            ratio,
            _pad: 0.0,
            ao_viewport: Vec4::new(w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32),
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
    }

    /// Timestamp labels, in frame order (all blur passes are one span). `LABELS` are the
    /// passes of every SSAO frame; `UPSAMPLE` runs only on the forward path and for the
    /// `ssao` view (the deferred ambient + sun pass upsamples in place).
    pub const DOWNSAMPLE: &'static str = "ssao downsample";
    pub const OCCLUSION: &'static str = "ssao";
    pub const BLUR: &'static str = "ssao blur";
    pub const UPSAMPLE: &'static str = "ssao upsample";
    pub const LABELS: [&'static str; 3] = [Self::DOWNSAMPLE, Self::OCCLUSION, Self::BLUR];

    /// Group 2 of the ambient + sun pass: the AO-size geometry and the frame's final AO
    /// terms (after `blur_passes` blur passes).
    pub fn lighting_bind_group(&self, blur_passes: u32) -> &wgpu::BindGroup {
        if blur_passes == 0 { &self.bind_groups.lighting_from_raw } else { &self.bind_groups.lighting_from_pong }
    }

    /// Downsample depth and normals (with the depth-map-writing transparencies), the
    /// occlusion function and the bilateral blur passes; with `upsample`, also the edge-aware
    /// upsample into the G-buffer's albedo alpha (the forward path and the `ssao` view read
    /// it there; the deferred ambient + sun pass upsamples in place).
    pub fn record(&self, ctx: &mut FrameCtx, upsample: bool) {
        let (_, _, blur_passes) = ctx.input.look.ssao.effective();
        let scene = ctx.scene;
        let t = &self.targets;
        let g = &self.bind_groups;
        let timestamps = ctx.scope(Self::DOWNSAMPLE);
        ctx.fullscreen("ssao downsample", &self.downsample, &[(1, &g.downsample)], &[&t.geometry.view], timestamps);
        let depth_writers: Vec<usize> = scene
            .transparent_back_to_front(ctx.input.camera.eye)
            .into_iter()
            .filter(|&i| scene.draws[i].writes_depth_map)
            .collect();
        if !depth_writers.is_empty() {
            let mut pass = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("ssao transparent geometry"),
                color_attachments: &[color_attachment(&t.geometry.view, None)],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.transparent_depth.view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.transparent);
            pass.set_bind_group(0, ctx.frame, &[]);
            pass.set_bind_group(3, &g.downsample, &[]);
            scene.draw_list(&mut pass, &depth_writers);
        }
        let timestamps = ctx.scope(Self::OCCLUSION);
        ctx.fullscreen("ssao", self.ssao.pipeline(), &[(1, &g.ssao)], &[&t.raw.view], timestamps);
        let mut from = &g.blur_from_raw;
        for pass in 0..blur_passes {
            let begin = if pass == 0 { ctx.span_begin(Self::BLUR) } else { None };
            ctx.fullscreen("ssao blur x", self.blur[0].pipeline(), &[(1, from)], &[&t.ping.view], begin);
            let end = if pass + 1 == blur_passes { ctx.span_end(Self::BLUR) } else { None };
            ctx.fullscreen("ssao blur y", self.blur[1].pipeline(), &[(1, &g.blur_from_ping)], &[&t.pong.view], end);
            from = &g.blur_from_pong;
        }
        if !upsample {
            return;
        }
        let timestamps = ctx.scope(Self::UPSAMPLE);
        let albedo = &ctx.targets.gbuf_albedo.view;
        ctx.fullscreen("ssao upsample", &self.upsample, &[(1, from)], &[albedo], timestamps);
    }

    /// The brute-force reference into `targets.reference` (slow; only for its debug view).
    pub fn record_reference(&self, ctx: &mut FrameCtx) {
        let target = &self.targets.reference.view;
        ctx.fullscreen("ssao reference", &self.reference, &[(1, &self.bind_groups.ssao)], &[target], None);
    }
}
