//! Shadow maps (the talk's "Translucent Shadows"), for the sun and for one shadowed spot
//! light. For each light:
//! 1. the opaque shadow map: opaque casters, depth only, as usual (in the sun's, the back
//!    faces of closed meshes culled: `ShadowPass::opaque_caster_variant`);
//! 2. the translucent shadow map: shadow-casting transparencies, z-write on, no alpha test,
//!    less-equal — the depth of the closest transparency;
//! 3. its colour buffer, cleared to white: the transparencies again, sorted front to back
//!    (they are filters), over the OPAQUE map as a read-only z-buffer (less-equal, no
//!    z-write), each multiplying in its filter colour `lerp(1, base colour, alpha)`.
//!
//! The lighting tests both (shaders/shadow_read.wgsl): where the translucent test fails the
//! light is modulated by the colour buffer, then by the opaque test (PCF).
//! The sun's map is an orthographic fit around the scene's bounding sphere; the spot light's
//! a perspective frustum over its cone. Maps are redrawn only when the scene or sizes change.

use glam::{Mat4, Vec3};

use crate::frame::FrameCtx;
use crate::frame::color_attachment;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::{Layouts, depth_texture, uniform_buffer};
use crate::passes::environment::EnvironmentBindings;
use crate::passes::{ScenePipeline, scene_pipeline};
use crate::scene::{LocalLightKind, Scene};
use crate::shader;
use crate::targets::{SHADOW_FORMAT, Target};

/// Colour buffer format: 8-bit filter colours are plenty and blend (multiply) everywhere.
pub const TRANSLUCENT_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Side of the spot light's shadow maps, texels.
pub const SPOT_SHADOW_SIZE: u32 = 1024;

/// The three maps of one light.
pub struct ShadowMaps {
    pub opaque: Target,
    pub translucent_depth: Target,
    pub translucent_color: Target,
}

impl ShadowMaps {
    fn new(device: &wgpu::Device, label: &str, size: u32) -> ShadowMaps {
        use wgpu::TextureUsages as U;
        let usage = U::RENDER_ATTACHMENT | U::TEXTURE_BINDING;
        ShadowMaps {
            opaque: Target::new(device, &format!("{label} opaque shadow map"), size, size, SHADOW_FORMAT, usage),
            translucent_depth: Target::new(
                device,
                &format!("{label} translucent shadow map"),
                size,
                size,
                SHADOW_FORMAT,
                usage,
            ),
            translucent_color: Target::new(
                device,
                &format!("{label} translucent colour"),
                size,
                size,
                TRANSLUCENT_COLOR_FORMAT,
                usage,
            ),
        }
    }

    pub fn size(&self) -> u32 {
        self.opaque.texture.width()
    }
}

/// The shadow view uniform (shadow.wgsl's `ShadowView`): one clip_from_world matrix.
pub(crate) const SHADOW_VIEW_BYTES: usize = std::mem::size_of::<Mat4>();

struct ShadowView {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl ShadowView {
    /// A shadow view uniform and its bind group.
    fn new(device: &wgpu::Device, view_layout: &wgpu::BindGroupLayout, label: &str) -> ShadowView {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: SHADOW_VIEW_BYTES as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: view_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
        });
        ShadowView { buffer, bind_group }
    }
}

pub struct ShadowPass {
    /// Depth only, alpha-tested [untextured, textured], and depth only with back faces
    /// culled ([`ShadowPass::opaque_caster_variant`]).
    depth_pipelines: [wgpu::RenderPipeline; 4],
    /// The translucent filter colour: [untextured, textured].
    color_pipelines: [wgpu::RenderPipeline; 2],
    sun_view: ShadowView,
    spot_view: ShadowView,
    pub sun: ShadowMaps,
    pub spot: ShadowMaps,
    read_layout: wgpu::BindGroupLayout,
    /// Group 3 of every lighting pass (shadow_read.wgsl), with the environment's maps
    /// (environment_read.wgsl) at bindings 9 to 13.
    pub read_bind_group: wgpu::BindGroup,
    compare_sampler: wgpu::Sampler,
    linear_sampler: wgpu::Sampler,
    environment: EnvironmentBindings,
}

/// The shadowed spot light's projection: a square frustum over its outer cone, from 1% of
/// its range to its range.
pub fn spot_shadow_clip_from_world(position: Vec3, direction: Vec3, outer_cone_rad: f32, range_m: f32) -> Mat4 {
    let dir = direction.normalize_or(Vec3::NEG_Y);
    let up = if dir.y.abs() > 0.95 { Vec3::Z } else { Vec3::Y };
    let view = glam::camera::rh::view::look_at_mat4(position, position + dir, up);
    let fov = (outer_cone_rad * 2.0 + 0.1).min(3.0);
    glam::camera::rh::proj::directx::perspective(fov, 1.0, (range_m * 0.01).max(0.02), range_m.max(0.1)) * view
}

/// The first spot light asking for shadows: (index, clip_from_world, texel size at 1 m).
pub fn shadowed_spot(scene: &Scene) -> Option<(usize, Mat4, f32)> {
    scene.lights.iter().enumerate().find_map(|(i, l)| match l.kind {
        LocalLightKind::Spot { outer_cone_rad, .. } if l.casts_shadows => {
            let fov = (outer_cone_rad * 2.0 + 0.1).min(3.0);
            let texel_at_1m = 2.0 * (fov * 0.5).tan() / SPOT_SHADOW_SIZE as f32;
            Some((i, spot_shadow_clip_from_world(l.position, l.direction, outer_cone_rad, l.range_m), texel_at_1m))
        }
        _ => None,
    })
}

impl ShadowPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        sun_size: u32,
        environment: EnvironmentBindings,
    ) -> Result<ShadowPass, GpuError> {
        let module = shader::module(device, &shader::SHADOW)?;
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: uniform_buffer(),
                count: None,
            }],
        });
        let (depth_pipelines, color_pipelines) = Self::pipelines(device, layouts, &module, &view_layout)?;
        let read_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow read"),
            entries: &Self::read_layout_entries(),
        });
        let compare_sampler =
            super::linear_clamp_sampler(device, "shadow compare", Some(wgpu::CompareFunction::LessEqual));
        let linear_sampler = super::linear_clamp_sampler(device, "shadow colour", None);
        let sun = ShadowMaps::new(device, "sun", sun_size);
        let spot = ShadowMaps::new(device, "spot", SPOT_SHADOW_SIZE);
        let samplers = (&compare_sampler, &linear_sampler);
        let read_bind_group = Self::read_group(device, &read_layout, &sun, &spot, samplers, &environment);
        Ok(ShadowPass {
            depth_pipelines,
            color_pipelines,
            sun_view: ShadowView::new(device, &view_layout, "sun shadow view"),
            spot_view: ShadowView::new(device, &view_layout, "spot shadow view"),
            sun,
            spot,
            read_layout,
            read_bind_group,
            compare_sampler,
            linear_sampler,
            environment,
        })
    }

    /// The casters' depth pipelines and the translucent filter colour pipelines (the pass's
    /// `depth_pipelines` and `color_pipelines`).
    fn pipelines(
        device: &wgpu::Device,
        layouts: &Layouts,
        module: &wgpu::ShaderModule,
        view_layout: &wgpu::BindGroupLayout,
    ) -> Result<([wgpu::RenderPipeline; 4], [wgpu::RenderPipeline; 2]), GpuError> {
        let layout = Layouts::pipeline_layout(
            device,
            "shadow",
            &[&layouts.frame, &layouts.scene, &layouts.material, view_layout],
        );
        // `fragment`: None for depth only (no fragment shader: the cheapest raster there is).
        let pipeline = |label: &str,
                        fragment: Option<&str>,
                        textured: bool,
                        depth_write: bool,
                        targets: &[Option<wgpu::ColorTargetState>],
                        cull_back: bool| {
            scene_pipeline(
                device,
                &ScenePipeline {
                    label,
                    layout: &layout,
                    module,
                    vertex_entry: "shadow_vs",
                    fragment_entry: fragment,
                    textured: Some(textured),
                    alpha_test: None,
                    depth_format: SHADOW_FORMAT,
                    depth_write,
                    depth_compare: wgpu::CompareFunction::LessEqual,
                    targets,
                    cull_back,
                },
            )
        };
        let multiply = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::Src,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let color_target = [Some(wgpu::ColorTargetState {
            format: TRANSLUCENT_COLOR_FORMAT,
            blend: Some(multiply),
            write_mask: wgpu::ColorWrites::ALL,
        })];
        capture_errors(device, "creating the shadow pipelines", || {
            (
                [
                    pipeline("shadow depth", None, false, true, &[], false),
                    pipeline("shadow depth alpha-tested", Some("shadow_fs"), false, true, &[], false),
                    pipeline("shadow depth alpha-tested textured", Some("shadow_fs"), true, true, &[], false),
                    pipeline("shadow depth back faces culled", None, false, true, &[], true),
                ],
                [false, true].map(|textured| {
                    pipeline(
                        "translucent shadow colour",
                        Some("translucent_color_fs"),
                        textured,
                        false,
                        &color_target,
                        false,
                    )
                }),
            )
        })
    }

    /// A caster's depth pipeline: depth only unless alpha-masked, then [untextured, textured].
    fn depth_variant(draw: &crate::gpu_scene::Draw) -> usize {
        if draw.alpha_test { 1 + draw.textured as usize } else { 0 }
    }

    /// An opaque caster's depth pipeline, the back faces of closed meshes culled where
    /// `cull_back_faces` ([`crate::gpu_scene::Draw::cull_back`]). The sun's map culls
    /// them ([`FrameCtx::cull_back_faces`]): it spans the scene's bounding sphere from
    /// outside it, so it sees every mesh from outside. The spot light's maps draw both
    /// sides: the light may sit inside a closed mesh (a lamp's housing, the story's
    /// projector), which it then sees from inside.
    fn opaque_caster_variant(draw: &crate::gpu_scene::Draw, cull_back_faces: bool) -> usize {
        if cull_back_faces && draw.cull_back { 3 } else { Self::depth_variant(draw) }
    }

    pub fn read_layout(&self) -> &wgpu::BindGroupLayout {
        &self.read_layout
    }

    /// The bindings of the shadow-read group (shadow_read.wgsl), which a pass may extend
    /// with bindings of its own after them (the forward path).
    pub fn read_layout_entries() -> Vec<wgpu::BindGroupLayoutEntry> {
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let color = wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        };
        let mut entries = vec![
            entry(0, depth_texture()),
            entry(1, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)),
            entry(2, depth_texture()),
            entry(3, color),
            entry(4, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
            entry(5, depth_texture()),
            entry(6, depth_texture()),
            entry(7, color),
        ];
        entries.extend(EnvironmentBindings::layout_entries());
        entries
    }

    /// The resources of [`ShadowPass::read_layout_entries`], as bind group entries.
    pub fn read_entries(&self) -> Vec<wgpu::BindGroupEntry<'_>> {
        Self::entries(&self.sun, &self.spot, (&self.compare_sampler, &self.linear_sampler), &self.environment)
    }

    /// A pass's own group 3: the shadow-read bindings plus one of its own at binding 8 (the
    /// forward path's SSAO term, the transparent pass's light block).
    pub fn read_layout_plus(device: &wgpu::Device, label: &str, extra: wgpu::BindingType) -> wgpu::BindGroupLayout {
        let mut entries = Self::read_layout_entries();
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: 8,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: extra,
            count: None,
        });
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
    }

    /// A group over a [`ShadowPass::read_layout_plus`] layout: these shadow maps and `extra`.
    pub fn read_group_plus(
        &self,
        device: &wgpu::Device,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        extra: wgpu::BindingResource,
    ) -> wgpu::BindGroup {
        let mut entries = self.read_entries();
        entries.push(wgpu::BindGroupEntry { binding: 8, resource: extra });
        device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
    }

    fn entries<'a>(
        sun: &'a ShadowMaps,
        spot: &'a ShadowMaps,
        (compare, linear): (&'a wgpu::Sampler, &'a wgpu::Sampler),
        environment: &'a EnvironmentBindings,
    ) -> Vec<wgpu::BindGroupEntry<'a>> {
        fn tv(t: &Target) -> wgpu::BindingResource<'_> {
            wgpu::BindingResource::TextureView(&t.view)
        }
        let resources = [
            tv(&sun.opaque),
            wgpu::BindingResource::Sampler(compare),
            tv(&sun.translucent_depth),
            tv(&sun.translucent_color),
            wgpu::BindingResource::Sampler(linear),
            tv(&spot.opaque),
            tv(&spot.translucent_depth),
            tv(&spot.translucent_color),
        ];
        let mut entries: Vec<_> = resources
            .into_iter()
            .enumerate()
            .map(|(i, resource)| wgpu::BindGroupEntry { binding: i as u32, resource })
            .collect();
        entries.extend(environment.entries());
        entries
    }

    fn read_group(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        sun: &ShadowMaps,
        spot: &ShadowMaps,
        samplers: (&wgpu::Sampler, &wgpu::Sampler),
        environment: &EnvironmentBindings,
    ) -> wgpu::BindGroup {
        let entries = Self::entries(sun, spot, samplers, environment);
        device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("shadow read"), layout, entries: &entries })
    }

    /// Reallocate the sun's maps for a new size (no-op when it is unchanged); true when they
    /// changed (redraw needed, and the passes that read them rebind).
    pub fn resize(&mut self, device: &wgpu::Device, size: u32) -> bool {
        if self.sun.size() == size {
            return false;
        }
        self.sun = ShadowMaps::new(device, "sun", size);
        self.rebind(device);
        true
    }

    /// Bind the environment's maps in group 3 from now on (they were allocated anew); the
    /// passes with a group 3 of their own rebind too.
    pub fn set_environment(&mut self, device: &wgpu::Device, environment: EnvironmentBindings) {
        self.environment = environment;
        self.rebind(device);
    }

    fn rebind(&mut self, device: &wgpu::Device) {
        let samplers = (&self.compare_sampler, &self.linear_sampler);
        self.read_bind_group =
            Self::read_group(device, &self.read_layout, &self.sun, &self.spot, samplers, &self.environment);
    }

    /// Upload the lights' shadow projections.
    pub fn prepare(&self, queue: &wgpu::Queue, sun_clip_from_world: Mat4, spot_clip_from_world: Option<Mat4>) {
        queue.write_buffer(&self.sun_view.buffer, 0, bytemuck::bytes_of(&sun_clip_from_world));
        if let Some(spot) = spot_clip_from_world {
            queue.write_buffer(&self.spot_view.buffer, 0, bytemuck::bytes_of(&spot));
        }
    }

    fn depth_only<'a>(
        encoder: &'a mut wgpu::CommandEncoder,
        label: &str,
        target: &'a wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'a>>,
    ) -> wgpu::RenderPass<'a> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: target,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// The shadow maps with their names, for the memory readout.
    pub fn named_targets(&self) -> Vec<(&'static str, &Target)> {
        vec![
            ("sun shadow map", &self.sun.opaque),
            ("sun translucent depth", &self.sun.translucent_depth),
            ("sun translucent colour", &self.sun.translucent_color),
            ("spot shadow map", &self.spot.opaque),
            ("spot translucent depth", &self.spot.translucent_depth),
            ("spot translucent colour", &self.spot.translucent_color),
        ]
    }

    /// Timestamp labels: each light's opaque map, and its translucent depth + colour maps.
    pub const SUN: &'static str = "shadow map";
    pub const SUN_TRANSLUCENT: &'static str = "translucent shadows";
    pub const SPOT: &'static str = "spot shadow map";
    pub const SPOT_TRANSLUCENT: &'static str = "spot translucent shadows";

    /// Record the maps of the sun and of the shadowed spot light that are asked for, each
    /// given by its unit vector from the scene towards the light (for the front-to-back sort).
    pub fn record(&self, ctx: &mut FrameCtx, towards_sun: Option<Vec3>, towards_spot: Option<Vec3>) {
        if let Some(towards) = towards_sun {
            self.record_light(ctx, false, towards);
        }
        if let Some(towards) = towards_spot {
            self.record_light(ctx, true, towards);
        }
    }

    /// All three maps of the sun (`spot = false`) or of the shadowed spot light.
    fn record_light(&self, ctx: &mut FrameCtx, spot: bool, towards_light: Vec3) {
        let (maps, view) = if spot { (&self.spot, &self.spot_view) } else { (&self.sun, &self.sun_view) };
        let (opaque_label, translucent_label) =
            if spot { (Self::SPOT, Self::SPOT_TRANSLUCENT) } else { (Self::SUN, Self::SUN_TRANSLUCENT) };
        let scene = ctx.scene;
        let depth: Vec<&wgpu::RenderPipeline> = self.depth_pipelines.iter().collect();
        {
            let timestamps = ctx.scope(opaque_label);
            let mut pass = Self::depth_only(ctx.encoder, "opaque shadow map", &maps.opaque.view, timestamps);
            pass.set_bind_group(0, ctx.frame, &[]);
            pass.set_bind_group(3, &view.bind_group, &[]);
            let cull = ctx.cull_back_faces && !spot;
            let casters = scene.opaque_casters();
            scene.draw_list_with(&mut pass, &casters, &depth, |d| Self::opaque_caster_variant(d, cull));
        }
        // Without shadow-casting transparencies (or with translucent shadows off) the
        // lighting never reads the translucent maps (ShadowUniform `translucent` is 0), so
        // they are not drawn: no clears of two untouched maps.
        if !scene.draws_translucent_shadows(&ctx.input.look.lighting) {
            return;
        }
        let casters = scene.translucent_casters_front_to_back(towards_light);
        {
            let timestamps = ctx.span_begin(translucent_label);
            let mut pass =
                Self::depth_only(ctx.encoder, "translucent shadow map", &maps.translucent_depth.view, timestamps);
            pass.set_bind_group(0, ctx.frame, &[]);
            pass.set_bind_group(3, &view.bind_group, &[]);
            scene.draw_list_with(&mut pass, &casters, &depth, Self::depth_variant);
        }
        let timestamps = ctx.span_end(translucent_label);
        let mut pass = crate::frame::over_read_only_depth(
            ctx.encoder,
            "translucent shadow colour",
            &[color_attachment(&maps.translucent_color.view, Some(wgpu::Color::WHITE))],
            &maps.opaque.view,
            timestamps,
        );
        pass.set_bind_group(0, ctx.frame, &[]);
        pass.set_bind_group(3, &view.bind_group, &[]);
        let color: Vec<&wgpu::RenderPipeline> = self.color_pipelines.iter().collect();
        scene.draw_list_with(&mut pass, &casters, &color, |d| d.textured as usize);
    }
}
