//! G-buffer pass (the talk's "Deferred MRTs"): opaque objects write five targets at once —
//! linear view depth (R32Float), view-space normal (+ emissive intensity), diffuse albedo
//! (+ AO slot), specular colour + gloss, and emissive colour + baked occlusion — plus the
//! hardware z-buffer. Materials are glTF's full model, evaluated per pixel: base colour
//! (times vertex colour), metallic-roughness, a tangent-space normal map on MikkTSpace
//! tangents, occlusion and emissive textures, each on its own UV set and UV transform;
//! alpha-masked materials are cut at their cutoff; the back faces of closed meshes are
//! culled ([`crate::gpu_scene::Draw::cull_back`]). Sky pixels keep the clear
//! values: depth = far plane, so later passes can tell them apart. A scene without emission
//! or baked occlusion leaves the emissive target at its clear value (see [`GbufferPass`]).
//!
//! The material's constants reach the fragment shader as flat varyings that the vertex
//! stage reads from the materials buffer (`SurfaceMaterial` in scene_data.wgsl): a
//! storage-buffer read per fragment is a gather with bounds checks on a software rasteriser,
//! and reading the material there cost this pass 122 against 54 ms at 1280x720 on lavapipe.

use crate::frame::FrameCtx;
use crate::frame::color_attachment;
use crate::gpu::{GpuError, capture_errors};
use crate::gpu_scene::Draw;
use crate::layouts::Layouts;
use crate::passes::{ScenePipeline, scene_pipeline};
use crate::shader;
use crate::targets::*;

/// Six pipelines (`VARIANTS`): one per (textured, alpha-tested) pair, and two more that
/// cull back faces for the opaque draws of closed meshes
/// ([`crate::gpu_scene::Draw::cull_back`]). Untextured materials skip the texture samples,
/// and only alpha-masked ones have a discard (which would turn off early depth testing for
/// all). There are two sets: one writes all five targets, the other leaves the emissive
/// target at its clear value (no emission, occlusion 1), which is what every material of a
/// scene without emission or baked occlusion would write anyway; on lavapipe the store
/// costs the pass about a sixth of its time.
pub struct GbufferPass {
    device: wgpu::Device,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    /// [the emissive target left alone, all five written]; each set built when a scene
    /// first needs it ([`GbufferPass::prepare`]).
    pipelines: [Option<[wgpu::RenderPipeline; 6]>; 2],
    /// Which set draws: the uploaded scene writes the emissive target.
    emissive_target: bool,
}

/// What each pipeline of a scene pass draws, by [`variant`]: (textured, alpha-tested,
/// back faces culled). No culled draw is alpha-tested ([`Draw::cull_back`]).
pub(crate) const VARIANTS: [(bool, bool, bool); 6] = [
    (false, false, false),
    (true, false, false),
    (false, true, false),
    (true, true, false),
    (false, false, true),
    (true, false, true),
];

/// The index in [`VARIANTS`] of the pipeline that draws `d`; `cull_back_faces` false
/// draws both sides of every mesh ([`FrameCtx::cull_back_faces`]).
pub(crate) fn variant(d: &Draw, cull_back_faces: bool) -> usize {
    if cull_back_faces && d.cull_back {
        4 + d.textured as usize
    } else {
        d.textured as usize + 2 * d.alpha_test as usize
    }
}

/// A scene pipeline's label: `base` and what its variant does.
pub(crate) fn variant_label(base: &str, (textured, alpha_test, cull_back): (bool, bool, bool)) -> String {
    let parts = [(textured, " textured"), (alpha_test, " alpha-tested"), (cull_back, " back faces culled")];
    parts.iter().filter(|(on, _)| *on).fold(base.to_string(), |label, (_, part)| label + part)
}

impl GbufferPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> Result<GbufferPass, GpuError> {
        let module = shader::module(device, &shader::GBUFFER)?;
        let layout = Layouts::pipeline_layout(device, "gbuffer", &[&layouts.frame, &layouts.scene, &layouts.material]);
        let mut pass =
            GbufferPass { device: device.clone(), module, layout, pipelines: [None, None], emissive_target: true };
        pass.prepare(false)?;
        Ok(pass)
    }

    /// Draw the next frames with the pipelines for a scene that does (or does not) write
    /// the emissive target ([`crate::gpu_scene::GpuScene::emissive_target`]), built now if
    /// this is their first use.
    pub fn prepare(&mut self, emissive_target: bool) -> Result<(), GpuError> {
        let set = usize::from(emissive_target);
        if self.pipelines[set].is_none() {
            let built = capture_errors(&self.device, "creating the G-buffer pipelines", || {
                VARIANTS.map(|v| self.pipeline(v, emissive_target))
            })?;
            self.pipelines[set] = Some(built);
        }
        self.emissive_target = emissive_target;
        Ok(())
    }

    fn pipeline(&self, v: (bool, bool, bool), emissive_target: bool) -> wgpu::RenderPipeline {
        let (textured, alpha_test, cull_back) = v;
        let emissive_writes = if emissive_target { wgpu::ColorWrites::ALL } else { wgpu::ColorWrites::empty() };
        let targets = [
            Some(GBUF_DEPTH_FORMAT.into()),
            Some(GBUF_NORMAL_FORMAT.into()),
            Some(GBUF_ALBEDO_FORMAT.into()),
            Some(GBUF_SPECULAR_FORMAT.into()),
            Some(wgpu::ColorTargetState { format: GBUF_EMISSIVE_FORMAT, blend: None, write_mask: emissive_writes }),
        ];
        scene_pipeline(
            &self.device,
            &ScenePipeline {
                label: &variant_label("gbuffer", v),
                layout: &self.layout,
                module: &self.module,
                vertex_entry: "scene_vs",
                fragment_entry: Some("gbuffer_fs"),
                textured: Some(textured),
                alpha_test: Some(alpha_test),
                depth_format: DEPTH_FORMAT,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Less,
                targets: &targets,
                cull_back,
            },
        )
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
        let set = self.pipelines[usize::from(self.emissive_target)].as_ref();
        let pipelines: Vec<&wgpu::RenderPipeline> = set.expect("prepared for the uploaded scene").iter().collect();
        let list = scene.opaque_front_to_back(ctx.input.camera.eye);
        let cull = ctx.cull_back_faces;
        scene.draw_visible_with(&mut pass, &list, ctx.frustum.as_ref(), &pipelines, |d| variant(d, cull));
    }
}
