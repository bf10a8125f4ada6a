//! G-buffer pass (the talk's "Deferred MRTs"): opaque objects write five targets at once —
//! linear view depth (R32Float), view-space normal (+ emissive intensity), diffuse albedo
//! (+ AO slot), specular colour + gloss, and emissive colour + baked occlusion — plus the
//! hardware z-buffer. Materials are glTF's full model, evaluated per pixel: base colour
//! (times vertex colour), metallic-roughness, a tangent-space normal map on MikkTSpace
//! tangents, occlusion and emissive textures, each on its own UV set and UV transform;
//! alpha-masked materials are cut at their cutoff. Sky pixels keep the clear
//! values: depth = far plane, so later passes can tell them apart.

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::gpu_scene::vertex_layout;
use crate::layouts::Layouts;
use crate::passes::color_attachment;
use crate::shader;
use crate::targets::*;

/// Four pipelines, one per (textured, alpha-tested) pair: untextured materials skip the
/// texture samples, and only alpha-masked ones have a discard (which would turn off early
/// depth testing for all).
pub struct GbufferPass {
    pipelines: [wgpu::RenderPipeline; 4],
}

/// The variant index of a draw: textured + 2 x alpha-tested.
fn variant(textured: bool, alpha_test: bool) -> usize {
    textured as usize + 2 * alpha_test as usize
}

impl GbufferPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> Result<GbufferPass, GpuError> {
        let module = shader::module(device, &shader::GBUFFER)?;
        let layout = Layouts::pipeline_layout(device, "gbuffer", &[&layouts.frame, &layouts.scene, &layouts.material]);
        let pipeline = |textured: bool, alpha_test: bool| {
            let constants = [("TEXTURED", f64::from(textured as u8)), ("ALPHA_TEST", f64::from(alpha_test as u8))];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(match (textured, alpha_test) {
                    (false, false) => "gbuffer",
                    (true, false) => "gbuffer textured",
                    (false, true) => "gbuffer alpha-tested",
                    (true, true) => "gbuffer textured alpha-tested",
                }),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("scene_vs"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants[..1],
                        ..Default::default()
                    },
                    buffers: &[Some(vertex_layout())],
                },
                // Double-sided by default: imported files often have open or flipped meshes.
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("gbuffer_fs"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[
                        Some(GBUF_DEPTH_FORMAT.into()),
                        Some(GBUF_NORMAL_FORMAT.into()),
                        Some(GBUF_ALBEDO_FORMAT.into()),
                        Some(GBUF_SPECULAR_FORMAT.into()),
                        Some(GBUF_EMISSIVE_FORMAT.into()),
                    ],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipelines = capture_errors(device, "creating the G-buffer pipelines", || {
            [pipeline(false, false), pipeline(true, false), pipeline(false, true), pipeline(true, true)]
        })?;
        Ok(GbufferPass { pipelines })
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "g-buffer";

    /// The opaque and alpha-tested objects front to back into the G-buffer MRT (linear
    /// depth cleared to the far plane: the sky).
    pub fn record(&self, ctx: &mut FrameCtx) {
        let (targets, scene) = (ctx.targets, ctx.scene);
        let far = ctx.input.camera.far_m as f64;
        let timestamps = ctx.scope(Self::LABEL);
        let mut pass = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gbuffer"),
            color_attachments: &[
                color_attachment(&targets.gbuf_depth.view, Some(wgpu::Color { r: far, g: far, b: far, a: 1.0 })),
                color_attachment(&targets.gbuf_normal.view, Some(wgpu::Color { r: 0.0, g: 0.0, b: 1.0, a: 0.0 })),
                color_attachment(&targets.gbuf_albedo.view, Some(wgpu::Color { r: 0.0, g: 0.0, b: 0.0, a: 1.0 })),
                color_attachment(&targets.gbuf_specular.view, Some(wgpu::Color::TRANSPARENT)),
                color_attachment(&targets.gbuf_emissive.view, Some(wgpu::Color { r: 0.0, g: 0.0, b: 0.0, a: 1.0 })),
            ],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth.view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, ctx.frame, &[]);
        let pipelines: Vec<&wgpu::RenderPipeline> = self.pipelines.iter().collect();
        scene.draw_list_with(&mut pass, &scene.opaque_front_to_back(ctx.input.camera.eye), &pipelines, |d| {
            variant(d.textured, d.alpha_test)
        });
    }
}
