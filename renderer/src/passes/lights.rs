//! Light volume pass (the talk's "Applying Lighting"): every light's shape is drawn over
//! the G-buffer, instanced, depth-tested greater-or-equal against the read-only z-buffer, so
//! a pixel is shaded exactly once per light whose shape's far side lies behind its surface —
//! correct with the camera inside the volume too.
//! - Spot lights are cones, back faces only; depth clamping (when the adapter has it) keeps
//!   volumes that cross the far plane whole.
//! - Point lights are a 12-sided polygon bounding the projection of their sphere, at the
//!   depth of the sphere's farthest point (lights.wgsl `point_light_vs`): every surface within
//!   range lies in front of that point, so it passes the same depth test. Ten triangles per
//!   light instead of an icosphere's 80 (lavapipe sets each up on one thread), over 2 % more
//!   than the silhouette (the circumscribed icosphere's outline: about 8 %).
//!
//! The fragment shader rejects points outside the exact volume (range, cone angle) and
//! blends additively into HDR and, as +1, into the light-overlap count that the heatmap
//! shows. With a focused light (the editor's selection) the count's second channel gets +1
//! from that light's volume alone — the blend constant scales the shader's (1, 1) by (1, 0)
//! for the others and (1, 1) for it — so the heatmap can show where that one light reaches.
//!
//! The drawn shapes circumscribe the true sphere / cone, so they never cut off lit pixels.

use glam::Vec3;
use wgpu::util::DeviceExt;

use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use std::ops::Range;

use crate::gpu_scene::{Frustum, GpuScene, LightInstance, LightVolume, kept_runs};
use crate::layouts::Layouts;
use crate::shader;
use crate::targets::*;

struct UnitMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

pub struct LightsPass {
    /// [point lights, spot lights][lighting only, lighting + light-overlap count (the
    /// heatmap view)]; the point lights' pipelines have the cone test compiled out
    /// (lights.wgsl `SPOT`).
    pipelines: [[wgpu::RenderPipeline; 2]; 2],
    /// The same for the shadowed spot light: its shadow lookups are compiled in only here,
    /// so the other lights don't pay for them.
    shadowed_pipelines: [wgpu::RenderPipeline; 2],
    /// The point lights' polygon ([`point_light_polygon`]).
    point_polygon: UnitMesh,
    cone: UnitMesh,
    /// The unit cone's base ring radius (it circumscribes the unit circle).
    cone_ring_radius: f32,
}

/// Orient every triangle counter-clockwise seen from outside (`inside` is an interior point).
fn orient_outward(positions: &[Vec3], indices: &mut [u32], inside: Vec3) {
    for tri in indices.chunks_mut(3) {
        let (a, b, c) = (positions[tri[0] as usize], positions[tri[1] as usize], positions[tri[2] as usize]);
        let normal = (b - a).cross(c - a);
        if normal.dot((a + b + c) / 3.0 - inside) < 0.0 {
            tri.swap(1, 2);
        }
    }
}

/// A cone from the apex (origin) along +Z to a base at z = 1 whose polygon circumscribes the
/// unit circle.
pub fn unit_cone(segments: u32) -> (Vec<Vec3>, Vec<u32>) {
    let ring_radius = cone_ring_radius(segments);
    let mut positions = vec![Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)];
    for i in 0..segments {
        let a = i as f32 / segments as f32 * std::f32::consts::TAU;
        positions.push(Vec3::new(a.cos() * ring_radius, a.sin() * ring_radius, 1.0));
    }
    let mut indices = Vec::new();
    for i in 0..segments {
        let a = 2 + i;
        let b = 2 + (i + 1) % segments;
        indices.extend_from_slice(&[0, a, b, 1, b, a]);
    }
    orient_outward(&positions, &mut indices, Vec3::new(0.0, 0.0, 0.6));
    (positions, indices)
}

/// The base ring radius of [`unit_cone`]: its polygon's edges touch the unit circle.
fn cone_ring_radius(segments: u32) -> f32 {
    1.0 / (std::f32::consts::PI / segments as f32).cos() * 1.001
}

/// Segments of the spot lights' cone.
const CONE_SEGMENTS: u32 = 24;

fn upload(device: &wgpu::Device, label: &str, (positions, indices): (Vec<Vec3>, Vec<u32>)) -> UnitMesh {
    UnitMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&positions),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: indices.len() as u32,
    }
}

/// Additive, each light's colour scaled by HDR alpha: the SSAO term where it applies to
/// the lights, else 1 (deferred_sun.wgsl writes it; the lights add 0 to alpha).
fn additive_blend() -> wgpu::BlendState {
    wgpu::BlendState {
        color: wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::DstAlpha,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        },
        alpha: wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        },
    }
}

/// The count target adds the shader's (1, 1) scaled by the blend constant: (1, 0) for every
/// light, (1, 1) for the focused one, so green holds where that light reaches.
fn counted_blend() -> wgpu::BlendState {
    let by_constant = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Constant,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    };
    wgpu::BlendState { color: by_constant, alpha: by_constant }
}

/// One light volume pipeline: point or `spot` volumes from `module`, `counting` also adds 1
/// to the light-overlap count (the heatmap view reads it). In every other view the pass has
/// no count target at all: neither cleared nor blended.
fn light_volume_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    depth_clamp: bool,
    label: &str,
    module: &wgpu::ShaderModule,
    counting: bool,
    spot: bool,
) -> wgpu::RenderPipeline {
    let (additive, counted) = (additive_blend(), counted_blend());
    let target = |format: wgpu::TextureFormat, blend: wgpu::BlendState| {
        Some(wgpu::ColorTargetState { format, blend: Some(blend), write_mask: wgpu::ColorWrites::ALL })
    };
    let constants = [("SPOT", f64::from(u8::from(spot))), ("DEPTH_CLAMP", f64::from(u8::from(depth_clamp)))];
    let compilation_options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(if spot { "spot_light_vs" } else { "point_light_vs" }),
            compilation_options: compilation_options.clone(),
            buffers: &[
                Some(wgpu::VertexBufferLayout {
                    array_stride: 12,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<LightInstance>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &LightInstance::ATTRIBUTES,
                }),
            ],
        },
        primitive: wgpu::PrimitiveState {
            front_face: wgpu::FrontFace::Ccw,
            // Cones: back faces only. The point lights' polygon faces either way.
            cull_mode: if spot { Some(wgpu::Face::Front) } else { None },
            unclipped_depth: depth_clamp,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("light_fs"),
            compilation_options,
            targets: &[target(HDR_FORMAT, additive), counting.then(|| target(LIGHT_COUNT_FORMAT, counted)).flatten()],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl LightsPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow_read: &wgpu::BindGroupLayout,
        depth_clamp: bool,
    ) -> Result<LightsPass, GpuError> {
        // Two modules: only the shadowed spot light's includes the shadow lookups (a branch
        // that is never taken still costs on software rasterisers).
        let module = shader::module(device, &shader::LIGHTS)?;
        let shadowed_module = shader::module(device, &shader::LIGHTS_SHADOWED)?;
        let layout = Layouts::pipeline_layout_with_gaps(
            device,
            "lights",
            &[Some(&layouts.frame), Some(&layouts.gbuffer_read), None, Some(shadow_read)],
        );
        let pipeline = |label: &str, module: &wgpu::ShaderModule, counting: bool, spot: bool| {
            light_volume_pipeline(device, &layout, depth_clamp, label, module, counting, spot)
        };
        let (pipelines, shadowed_pipelines) = capture_errors(device, "creating the light volume pipelines", || {
            (
                [false, true].map(|spot| {
                    let label = if spot { "spot light volumes" } else { "point light volumes" };
                    [false, true].map(|counting| pipeline(label, &module, counting, spot))
                }),
                [false, true].map(|counting| pipeline("shadowed spot light volume", &shadowed_module, counting, true)),
            )
        })?;
        Ok(LightsPass {
            pipelines,
            shadowed_pipelines,
            cone_ring_radius: cone_ring_radius(CONE_SEGMENTS),
            point_polygon: upload(device, "point light polygon", point_light_polygon()),
            cone: upload(device, "unit cone", unit_cone(CONE_SEGMENTS)),
        })
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "light volumes";

    /// How far the drawn shape of a light in instance group `group` (points, unshadowed
    /// spots, the shadowed spot) reaches from the light's position: the sphere the point
    /// light's polygon bounds, a cone from its apex to the base ring.
    fn reach(&self, group: usize, light: &LightInstance) -> f32 {
        let range = light.range_m;
        match group {
            0 => range * POINT_LIGHT_REACH,
            _ => range * (1.0 + (self.cone_ring_radius * light.tan_outer).powi(2)).sqrt() * 1.001,
        }
    }

    /// The runs of consecutive instances of group `group` whose drawn shape `frustum` may
    /// see (all of them without a frustum), into `runs` (cleared first). A light wholly
    /// outside the view frustum cannot touch a visible pixel, but its mesh would still be
    /// transformed and clipped: over the game scene's 100 m ground most lights are off screen.
    fn visible_runs(&self, scene: &GpuScene, group: usize, frustum: Option<&Frustum>, runs: &mut Vec<Range<u32>>) {
        runs.clear();
        let lights = &scene.light_instances[group];
        kept_runs(0..lights.len() as u32, runs, |i| {
            let light = &lights[i as usize];
            frustum.is_none_or(|f| f.may_see(light.position, self.reach(group, light)))
        });
    }

    /// How many of the scene's light volumes `frustum` may see (what the pass draws), and
    /// how many there are.
    pub fn visible_lights(&self, scene: &GpuScene, frustum: &Frustum) -> (usize, usize) {
        let mut runs = Vec::new();
        let mut visible = 0;
        for group in 0..scene.light_instances.len() {
            self.visible_runs(scene, group, Some(frustum), &mut runs);
            visible += runs.iter().map(|r| r.len()).sum::<usize>();
        }
        (visible, scene.light_instances.iter().map(Vec::len).sum())
    }

    /// Each local light's volume (polygon or cone), additively into HDR, depth-tested against
    /// the G-buffer's depth; the overlap count only for the heatmap view.
    pub fn record(&self, ctx: &mut FrameCtx) {
        let (targets, scene) = (ctx.targets, ctx.scene);
        let count_lights = ctx.input.view == crate::DebugView::Heatmap;
        let timestamps = ctx.scope(Self::LABEL);
        let mut pass = crate::frame::over_read_only_depth(
            ctx.encoder,
            "light volumes",
            &[
                crate::frame::color_attachment(&targets.hdr.view, None),
                count_lights
                    .then(|| crate::frame::color_attachment(&targets.light_count.view, Some(wgpu::Color::TRANSPARENT)))
                    .flatten(),
            ],
            &targets.depth.view,
            timestamps,
        );
        pass.set_bind_group(0, ctx.frame, &[]);
        pass.set_bind_group(1, &ctx.screen.gbuffer, &[]);
        pass.set_bind_group(3, ctx.shadow_read, &[]);
        let focus = ctx.light_focus.filter(|_| count_lights);
        let blend_constant = |focused: bool| wgpu::Color { r: 1.0, g: if focused { 1.0 } else { 0.0 }, b: 0.0, a: 0.0 };
        pass.set_blend_constant(blend_constant(false));
        let groups = [
            (&self.pipelines[0][count_lights as usize], &self.point_polygon, &scene.point_lights),
            (&self.pipelines[1][count_lights as usize], &self.cone, &scene.spot_lights),
            (&self.shadowed_pipelines[count_lights as usize], &self.cone, &scene.shadowed_spot),
        ];
        // The focused light's instance in its group, drawn last with its own blend constant.
        let focused_in = |group: usize| match (focus, group) {
            (Some(LightVolume::Point(i)), 0) | (Some(LightVolume::Spot(i)), 1) => Some(i),
            (Some(LightVolume::ShadowedSpot), 2) => Some(0),
            _ => None,
        };
        let mut runs = Vec::new();
        for (group, (pipeline, mesh, instances)) in groups.iter().enumerate() {
            let Some(instances) = instances else { continue };
            self.visible_runs(scene, group, ctx.frustum.as_ref(), &mut runs);
            if runs.is_empty() {
                continue;
            }
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, instances.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            let focused = focused_in(group);
            let mut focused_visible = false;
            for run in &runs {
                match focused.filter(|i| run.contains(i)) {
                    None => pass.draw_indexed(0..mesh.index_count, 0, run.clone()),
                    Some(i) => {
                        focused_visible = true;
                        for part in [run.start..i, i + 1..run.end] {
                            if !part.is_empty() {
                                pass.draw_indexed(0..mesh.index_count, 0, part);
                            }
                        }
                    }
                }
            }
            if let Some(i) = focused.filter(|_| focused_visible) {
                pass.set_blend_constant(blend_constant(true));
                pass.draw_indexed(0..mesh.index_count, 0, i..i + 1);
                pass.set_blend_constant(blend_constant(false));
            }
        }
    }
}

/// Sides of the polygon each point light is drawn as (lights.wgsl `POINT_LIGHT_SIDES`).
const POINT_LIGHT_SIDES: u32 = 12;
/// The sphere a point light's polygon bounds, in ranges (lights.wgsl `point_light_vs`).
const POINT_LIGHT_REACH: f32 = 1.001;

/// The point lights' polygon as a triangle fan: vertex k carries its index in x, and
/// lights.wgsl `point_light_vs` places it around the light's silhouette.
fn point_light_polygon() -> (Vec<Vec3>, Vec<u32>) {
    let vertices = (0..POINT_LIGHT_SIDES).map(|k| Vec3::new(k as f32, 0.0, 0.0)).collect();
    let indices = (1..POINT_LIGHT_SIDES - 1).flat_map(|k| [0, k, k + 1]).collect();
    (vertices, indices)
}
