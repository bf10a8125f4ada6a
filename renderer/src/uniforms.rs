//! The per-frame uniform block every pass reads (WGSL `Frame` in shaders/common.wgsl), built
//! on the CPU from the camera, the scene's sun and the [`LookSettings`]: the view, then one
//! named block per effect ([`ShadowUniform`], [`AoUniform`], [`ToneUniform`],
//! [`EnvironmentUniform`]), each built by a pure function of its settings. Field order and layout mirror the WGSL structs exactly
//! (members in groups of four 4-byte scalars, `vec4` or `mat4`, so no padding rules apply);
//! a test in shader.rs checks every member's offset against naga's layout.

use glam::{Mat4, Vec3, Vec4};

use crate::reference::tonemap::white_balance_matrix;
use crate::scene::{Camera, Scene};
use crate::settings::{
    AoApply, EnvironmentBackground, EnvironmentSettings, EnvironmentSource, GradingSettings, LightingSettings,
    LookSettings, SsaoSettings, ToneMapSettings, ToneOperator,
};
use crate::views::DebugView;

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_from_world: Mat4,
    pub world_from_view: Mat4,
    pub clip_from_view: Mat4,
    pub view_from_clip: Mat4,
    pub clip_from_world: Mat4,
    pub viewport: Vec4,
    pub projection: Vec4,
    pub sun_dir_view: Vec4,
    pub sun_color: Vec4,
    pub ambient: Vec4,
    pub local_light_intensity: f32,
    pub ambient_specular: f32,
    pub lighting_only: f32,
    pub dof_enabled: f32,
    pub debug_view: u32,
    pub heatmap_budget_lights: f32,
    /// 1 while the heatmap shows one focused light's reach ([`FrameParams::light_focus`]).
    pub heatmap_focus: f32,
    /// 1 = the G-buffer's emissive target holds some material's emission or baked
    /// occlusion ([`FrameParams::emissive_target`]).
    pub emissive_target: f32,
    pub shadows: ShadowUniform,
    pub ao: AoUniform,
    pub tone: ToneUniform,
    pub environment: EnvironmentUniform,
}

/// WGSL `Shadows`: the shadow maps' projections and filtering.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowUniform {
    /// The sun's and the shadowed spot light's shadow clip space from *view* space (their
    /// clip-from-world times the camera's world-from-view: one matrix per lookup).
    pub sun_clip_from_view: Mat4,
    pub spot_clip_from_view: Mat4,
    pub sun_bias: f32,
    pub sun_pcf_texels: f32,
    pub sun_map_texels: f32,
    pub sun_on: f32,
    pub spot_bias: f32,
    pub spot_pcf_texels: f32,
    pub spot_texel_at_1m: f32,
    pub spot_on: f32,
    pub sun_texel_m: f32,
    pub translucent: f32,
    pub _pad: [f32; 2],
}

/// The shadow maps a frame has, for [`ShadowUniform::new`].
pub struct ShadowMaps {
    /// The sun's projection and its map's side in texels, when the frame has a sun.
    pub sun: Option<(Mat4, u32)>,
    /// The shadowed spot light's projection and its texel size at 1 m, if there is one.
    pub spot: Option<(Mat4, f32)>,
    /// The scene's bounds (the sun's map spans their bounding sphere).
    pub scene_bounds: (Vec3, Vec3),
    /// The camera's world-from-view, folded into the projections above.
    pub world_from_view: Mat4,
    /// Whether the translucent maps are drawn (and so may be read).
    pub translucent: bool,
}

fn flag(on: bool) -> f32 {
    if on { 1.0 } else { 0.0 }
}

impl ShadowUniform {
    pub fn new(lighting: &LightingSettings, maps: &ShadowMaps) -> ShadowUniform {
        let size = maps.sun.map_or(lighting.shadow_map_size, |s| s.1) as f32;
        ShadowUniform {
            sun_clip_from_view: maps.sun.map_or(Mat4::IDENTITY, |s| s.0) * maps.world_from_view,
            spot_clip_from_view: maps.spot.map_or(Mat4::IDENTITY, |s| s.0) * maps.world_from_view,
            sun_bias: lighting.shadow_bias_texels / (2.0 * size),
            sun_pcf_texels: lighting.shadow_pcf_radius_texels,
            sun_map_texels: size,
            sun_on: flag(lighting.shadows_enabled && maps.sun.is_some()),
            spot_bias: 0.0005 * lighting.shadow_bias_texels,
            spot_pcf_texels: lighting.shadow_pcf_radius_texels,
            spot_texel_at_1m: maps.spot.map_or(0.0, |s| s.1),
            spot_on: flag(lighting.shadows_enabled && maps.spot.is_some()),
            sun_texel_m: shadow_texel_m(maps.scene_bounds, size),
            translucent: flag(maps.translucent),
            _pad: [0.0; 2],
        }
    }
}

/// WGSL `Ao`: how the SSAO term is applied.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AoUniform {
    pub on_lights: f32,
    pub unblurred: f32,
    pub enabled: f32,
    pub _pad: f32,
}

impl AoUniform {
    pub fn new(ssao: &SsaoSettings) -> AoUniform {
        AoUniform {
            on_lights: flag(ssao.enabled && ssao.apply == AoApply::AmbientAndLights),
            unblurred: flag(ssao.effective().2 == 0),
            enabled: flag(ssao.enabled),
            _pad: 0.0,
        }
    }
}

/// WGSL `Tone`: exposure, tone curve and grade.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ToneUniform {
    pub white_balance_row0: Vec4,
    pub white_balance_row1: Vec4,
    pub white_balance_row2: Vec4,
    pub lift: Vec4,
    pub inv_gamma: Vec4,
    pub gain: Vec4,
    pub exposure_scale: f32,
    pub white_point: f32,
    pub saturation: f32,
    pub contrast: f32,
    pub curve: u32,
    /// How much of the creative LUT is mixed in (`grading.lut_mix`); 0 when the renderer
    /// holds none ([`ToneUniform::set_creative_lut`]).
    pub lut_mix: f32,
    /// The creative LUT's points per axis.
    pub lut_size: f32,
    pub _pad: f32,
    /// The creative LUT's `DOMAIN_MIN` (xyz).
    pub lut_domain_min: Vec4,
    /// `1 / (DOMAIN_MAX - DOMAIN_MIN)` per channel (xyz).
    pub lut_domain_scale: Vec4,
}

impl ToneUniform {
    pub fn new(tonemap: &ToneMapSettings, grading: &GradingSettings) -> ToneUniform {
        let wb = white_balance_matrix(grading.temperature, grading.tint);
        ToneUniform {
            white_balance_row0: Vec3::from(wb[0]).extend(0.0),
            white_balance_row1: Vec3::from(wb[1]).extend(0.0),
            white_balance_row2: Vec3::from(wb[2]).extend(0.0),
            lift: Vec3::from(grading.lift).extend(0.0),
            inv_gamma: Vec3::from(grading.gamma).map(|x| 1.0 / x).extend(1.0),
            gain: Vec3::from(grading.gain).extend(1.0),
            exposure_scale: 2f32.powf(tonemap.exposure_ev),
            white_point: tonemap.filmic_white_point,
            saturation: grading.saturation,
            contrast: grading.contrast,
            curve: tone_operator_id(tonemap.operator),
            lut_mix: 0.0,
            lut_size: 2.0,
            _pad: 0.0,
            lut_domain_min: Vec4::ZERO,
            lut_domain_scale: Vec4::ONE,
        }
    }

    /// The creative LUT the tone map applies, with `mix` of it (None: none is held, and
    /// the LUT step is off).
    pub fn set_creative_lut(&mut self, lut: Option<&crate::cube_lut::CubeLut>, mix: f32) {
        let Some(lut) = lut else {
            self.lut_mix = 0.0;
            return;
        };
        self.lut_mix = mix.clamp(0.0, 1.0);
        self.lut_size = lut.size as f32;
        self.lut_domain_min = Vec3::from(lut.domain_min).extend(0.0);
        self.lut_domain_scale =
            Vec3::from(std::array::from_fn::<f32, 3, _>(|c| 1.0 / (lut.domain_max[c] - lut.domain_min[c]))).extend(0.0);
    }
}

/// WGSL `Environment`: how the prefiltered environment lights the frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct EnvironmentUniform {
    /// WGSL `mat3x3<f32>`: three columns, each padded to 16 bytes.
    pub maps_from_view: [Vec4; 3],
    pub on: f32,
    pub intensity: f32,
    pub background: u32,
    pub background_roughness: f32,
    pub background_source_lod: f32,
    pub specular_max_lod: f32,
    pub _pad: [f32; 2],
}

impl EnvironmentUniform {
    /// `on`: the environment's maps are ready for this frame (the look asks for one and,
    /// for an HDRI, the renderer has its image). `pixel_angle_rad`: the angle one screen
    /// pixel spans (the sharp background's mip).
    pub fn new(
        environment: &EnvironmentSettings,
        on: bool,
        world_from_view: Mat4,
        pixel_angle_rad: f32,
    ) -> EnvironmentUniform {
        use crate::passes::environment::{SOURCE_SIZE, SPECULAR_LEVELS};
        // The sky follows the sun: the rotation turns only an HDRI.
        let rotation = match environment.source {
            EnvironmentSource::Hdri => environment.rotation_deg.to_radians(),
            _ => 0.0,
        };
        let source_texel_rad = std::f32::consts::FRAC_PI_2 / SOURCE_SIZE as f32;
        let maps_from_view = glam::Mat3::from_rotation_y(-rotation) * glam::Mat3::from_mat4(world_from_view);
        EnvironmentUniform {
            maps_from_view: [maps_from_view.x_axis, maps_from_view.y_axis, maps_from_view.z_axis]
                .map(|c| c.extend(0.0)),
            on: flag(on),
            intensity: 2f32.powf(environment.intensity_ev),
            background: match environment.background {
                EnvironmentBackground::Sharp => 0,
                EnvironmentBackground::Blurred => 1,
                EnvironmentBackground::Flat => 2,
            },
            background_roughness: environment.background_blur,
            background_source_lod: (pixel_angle_rad / source_texel_rad).log2().max(0.0),
            specular_max_lod: (SPECULAR_LEVELS - 1) as f32,
            _pad: [0.0; 2],
        }
    }
}

/// The id tonemap.wgsl switches on.
pub fn tone_operator_id(operator: ToneOperator) -> u32 {
    match operator {
        ToneOperator::AcesFitted => 0,
        ToneOperator::Reinhard => 1,
        ToneOperator::Filmic => 2,
        ToneOperator::Linear => 3,
    }
}

/// The sun's orthographic shadow projection, fitted around the scene's bounding sphere.
pub fn sun_shadow_clip_from_world(bounds: (Vec3, Vec3), direction_to_sun: Vec3) -> Mat4 {
    let center = (bounds.0 + bounds.1) * 0.5;
    let radius = ((bounds.1 - bounds.0).length() * 0.5).max(0.1);
    let dir = direction_to_sun.normalize_or(Vec3::Y);
    let up = if dir.y.abs() > 0.95 { Vec3::Z } else { Vec3::Y };
    let light_view = glam::camera::rh::view::look_at_mat4(center + dir * radius * 2.0, center, up);
    let projection =
        glam::camera::rh::proj::directx::orthographic(-radius, radius, -radius, radius, radius * 0.5, radius * 3.5);
    projection * light_view
}

/// World size of one shadow-map texel (the projection spans the bounding sphere's diameter).
pub fn shadow_texel_m(bounds: (Vec3, Vec3), size: f32) -> f32 {
    ((bounds.1 - bounds.0).length()).max(0.2) / size
}

/// Everything [`FrameUniforms::new`] needs.
pub struct FrameParams<'a> {
    pub camera: &'a Camera,
    pub width: u32,
    pub height: u32,
    pub scene: &'a Scene,
    /// The sun that lights the frame: the scene's, or the look's default sun for a scene
    /// with no lights of its own.
    pub sun: Option<&'a crate::scene::Sun>,
    pub scene_bounds: (Vec3, Vec3),
    pub look: &'a LookSettings,
    pub view: DebugView,
    /// Shadow map side in texels actually allocated.
    pub shadow_map_size: u32,
    /// The shadowed spot light's projection and its texel size at 1 m, if there is one.
    pub spot_shadow: Option<(Mat4, f32)>,
    /// A light is focused: the heatmap marks where it reaches ([`crate::Renderer::set_light_focus`]).
    pub light_focus: bool,
    /// The translucent shadow maps are drawn and read ([`crate::gpu_scene::GpuScene::draws_translucent_shadows`]).
    pub translucent_shadows: bool,
    /// Some opaque material writes the G-buffer's emissive target
    /// ([`crate::gpu_scene::GpuScene::emissive_target`]).
    pub emissive_target: bool,
    /// The environment's maps light this frame ([`EnvironmentUniform::new`]).
    pub environment: bool,
}

impl FrameUniforms {
    pub fn new(p: &FrameParams) -> FrameUniforms {
        let aspect = p.width as f32 / p.height.max(1) as f32;
        let view_from_world = p.camera.view_from_world();
        let clip_from_view = p.camera.clip_from_view(aspect);
        let look = p.look;
        let lighting = &look.lighting;
        let (sun_dir_view, sun_color) = match p.sun {
            Some(sun) => {
                let d = view_from_world.transform_vector3(sun.direction_to_sun.normalize_or(Vec3::Y));
                let color = sun.color * sun.illuminance_lux * lighting.sun_intensity;
                (d.extend(1.0), color.extend(1.0))
            }
            None => (Vec4::ZERO, Vec4::ZERO),
        };
        let maps = ShadowMaps {
            sun: p.sun.map(|sun| (sun_shadow_clip_from_world(p.scene_bounds, sun.direction_to_sun), p.shadow_map_size)),
            spot: p.spot_shadow,
            scene_bounds: p.scene_bounds,
            world_from_view: view_from_world.inverse(),
            translucent: p.translucent_shadows,
        };
        let ambient = Vec3::from(lighting.ambient_color) * lighting.ambient_intensity;
        FrameUniforms {
            view_from_world,
            world_from_view: view_from_world.inverse(),
            clip_from_view,
            view_from_clip: clip_from_view.inverse(),
            clip_from_world: clip_from_view * view_from_world,
            viewport: Vec4::new(p.width as f32, p.height as f32, 1.0 / p.width as f32, 1.0 / p.height as f32),
            projection: Vec4::new(
                1.0 / clip_from_view.x_axis.x,
                1.0 / clip_from_view.y_axis.y,
                p.camera.near_m,
                p.camera.far_m,
            ),
            sun_dir_view,
            sun_color,
            ambient: ambient.extend(lighting.ambient_intensity),
            local_light_intensity: lighting.local_light_intensity,
            ambient_specular: lighting.ambient_specular,
            lighting_only: flag(p.view == DebugView::Lighting),
            dof_enabled: flag(look.dof.enabled),
            debug_view: p.view.shader_id(),
            heatmap_budget_lights: look.heatmap.budget as f32,
            heatmap_focus: flag(p.light_focus),
            emissive_target: flag(p.emissive_target),
            shadows: ShadowUniform::new(lighting, &maps),
            ao: AoUniform::new(&look.ssao),
            tone: ToneUniform::new(&look.tonemap, &look.grading),
            environment: EnvironmentUniform::new(
                &look.environment,
                p.environment,
                view_from_world.inverse(),
                p.camera.fov_y_rad / p.height.max(1) as f32,
            ),
        }
    }
}
