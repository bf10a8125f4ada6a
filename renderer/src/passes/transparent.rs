//! Transparent pass (the talk's "Transparencies"): alpha-blended objects drawn after the
//! deferred lighting into the HDR target, sorted back to front by the distance of their
//! bounds' centre from the eye, z-tested against the opaque z-buffer without writing it, and
//! forward-lit with a smaller light set — ambient, the sun through its shadow maps, and at
//! most four local lights per object: those whose volume reaches the object, ranked by the
//! illuminance they give at its centre (gpu_scene/lights.rs `lights_that_matter`).
//!
//! Each object is drawn twice, back to front: first ambient, emissive and the sun, blended
//! over what is behind it (premultiplied alpha), then, when local lights reach it, their
//! light times its alpha, added. That is the same sum as one draw — `(A + S + L) a +
//! dst (1 - a)` — and an object in front still dims both parts of one behind it. (One
//! shader doing everything made Mesa 22's lavapipe grow its memory ~1.3 MB a frame; the
//! two halves do not.)
//!
//! Materials with `writes_depth_map` use a second pipeline that also writes their linear
//! depth into the G-buffer's depth map (not the z-buffer): there is still one depth per
//! pixel, but depth of field then blurs a slightly transparent object by its own depth. The
//! same objects are drawn into SSAO's reduced-size geometry before the occlusion pass
//! (passes/ssao.rs), so they take part in SSAO too.

use crate::frame::FrameCtx;
use crate::frame::color_attachment;
use crate::gpu::{GpuError, capture_errors};
use crate::gpu_scene::{GpuScene, TRANSPARENT_LIGHT_BLOCK_BYTES};
use crate::layouts::Layouts;
use crate::passes::shadow::ShadowPass;
use crate::passes::{ScenePipeline, scene_pipeline};
use crate::shader;
use crate::targets::{DEPTH_FORMAT, GBUF_DEPTH_FORMAT, HDR_FORMAT};

pub struct TransparentPass {
    /// Ambient, emissive and sun: [untextured, textured][without depth-map write, with].
    pipelines: [[wgpu::RenderPipeline; 2]; 2],
    /// The local lights, added: [untextured, textured].
    lights: [wgpu::RenderPipeline; 2],
    /// Group 3: the shadow maps plus, at binding 8, the drawn object's light block (a
    /// dynamic offset into `GpuScene::transparent_lights`).
    read_layout: wgpu::BindGroupLayout,
    read_bind_group: wgpu::BindGroup,
}

impl TransparentPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow: &ShadowPass,
        scene: &GpuScene,
    ) -> Result<TransparentPass, GpuError> {
        let module = shader::module(device, &shader::TRANSPARENT)?;
        let light_block = wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: true,
            min_binding_size: wgpu::BufferSize::new(TRANSPARENT_LIGHT_BLOCK_BYTES),
        };
        let read_layout = ShadowPass::read_layout_plus(device, "transparent read", light_block);
        let layout = Layouts::pipeline_layout(
            device,
            "transparent",
            &[&layouts.frame, &layouts.scene, &layouts.material, &read_layout],
        );
        let premultiplied = wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING;
        let added = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let pipeline = |label: &str, writes_depth: bool, lights: bool, textured: bool| {
            let targets = [
                Some(wgpu::ColorTargetState {
                    format: HDR_FORMAT,
                    blend: Some(if lights { added } else { premultiplied }),
                    // The lights leave alpha (coverage) as the first draw set it.
                    write_mask: if lights { wgpu::ColorWrites::COLOR } else { wgpu::ColorWrites::ALL },
                }),
                Some(wgpu::ColorTargetState {
                    format: GBUF_DEPTH_FORMAT,
                    blend: None,
                    write_mask: if writes_depth { wgpu::ColorWrites::RED } else { wgpu::ColorWrites::empty() },
                }),
            ];
            scene_pipeline(
                device,
                &ScenePipeline {
                    label,
                    layout: &layout,
                    module: &module,
                    vertex_entry: "scene_vs",
                    fragment_entry: Some(if lights { "transparent_lights_fs" } else { "transparent_fs" }),
                    textured: Some(textured),
                    alpha_test: None,
                    depth_format: DEPTH_FORMAT,
                    depth_write: false,
                    depth_compare: wgpu::CompareFunction::LessEqual,
                    targets: &targets,
                    cull_back: false,
                },
            )
        };
        // [textured] of each: untextured materials skip the texture samples.
        let (pipelines, lights) = capture_errors(device, "creating the transparent pipelines", || {
            (
                [false, true].map(|t| {
                    [pipeline("transparent", false, false, t), pipeline("transparent + depth map", true, false, t)]
                }),
                [false, true].map(|t| pipeline("transparent local lights", false, true, t)),
            )
        })?;
        let read_bind_group = Self::read_group(device, &read_layout, shadow, scene);
        Ok(TransparentPass { pipelines, lights, read_layout, read_bind_group })
    }

    fn read_group(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        shadow: &ShadowPass,
        scene: &GpuScene,
    ) -> wgpu::BindGroup {
        let light_block = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &scene.transparent_lights,
            offset: 0,
            size: wgpu::BufferSize::new(TRANSPARENT_LIGHT_BLOCK_BYTES),
        });
        shadow.read_group_plus(device, "transparent read", layout, light_block)
    }

    /// Rebuild the group over new shadow maps or a new scene's light blocks.
    pub fn resize(&mut self, device: &wgpu::Device, shadow: &ShadowPass, scene: &GpuScene) {
        self.read_bind_group = Self::read_group(device, &self.read_layout, shadow, scene);
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "transparent";

    /// Draw the scene's transparent objects back to front from the camera.
    pub fn record(&self, ctx: &mut FrameCtx) {
        let (targets, scene) = (ctx.targets, ctx.scene);
        let order = scene.transparent_back_to_front(ctx.input.camera.eye);
        let timestamps = ctx.scope(Self::LABEL);
        let mut pass = crate::frame::over_read_only_depth(
            ctx.encoder,
            "transparent",
            &[color_attachment(&targets.hdr.view, None), color_attachment(&targets.gbuf_depth.view, None)],
            &targets.depth.view,
            timestamps,
        );
        pass.set_bind_group(0, ctx.frame, &[]);
        // Back to front, each object's two draws together (the lights' only where some
        // reach it), with the object's light block.
        for &i in &order {
            let draw = &scene.draws[i];
            pass.set_bind_group(3, &self.read_bind_group, &[draw.light_block * scene.transparent_light_stride]);
            pass.set_pipeline(&self.pipelines[draw.textured as usize][draw.writes_depth_map as usize]);
            scene.draw_list(&mut pass, &[i]);
            if draw.local_lights {
                pass.set_pipeline(&self.lights[draw.textured as usize]);
                scene.draw_list(&mut pass, &[i]);
            }
        }
    }
}
