//! WGSL modules: each pass's file is appended to the shared code (common.wgsl, plus
//! scene_data.wgsl for geometry passes or gbuffer_read.wgsl for screen-space passes) and
//! compiled inside an error scope, so a WGSL error comes back as a Rust error with naga's
//! message.

use crate::gpu::{GpuError, capture_errors};

const COMMON: &str = include_str!("../shaders/common.wgsl");
pub const SCENE_DATA: &str = include_str!("../shaders/scene_data.wgsl");
pub const GBUFFER_READ: &str = include_str!("../shaders/gbuffer_read.wgsl");
pub const SHADOW_READ: &str = include_str!("../shaders/shadow_read.wgsl");
pub const TONEMAP_CURVES: &str = include_str!("../shaders/tonemap_curves.wgsl");
/// The creative LUT after the grade (`tonemap_color`), bound at group 2.
const TONEMAP_LUT: &str = include_str!("../shaders/tonemap_lut.wgsl");
/// The environment's conventions (cube faces, the equirectangular mapping, the SH basis,
/// the procedural sky), shared by the prefilter and the passes that light with it.
const ENVIRONMENT_SHARED: &str = include_str!("../shaders/environment_shared.wgsl");
/// Image-based lighting and the background, in group 3 of every pass that lights.
const ENVIRONMENT_READ: &str = include_str!("../shaders/environment_read.wgsl");

/// One WGSL module: common.wgsl, then `parts` in order. Every module the renderer compiles is
/// one of the constants below, listed in [`ALL`], so a test can validate each with naga
/// (and check the uniform blocks' layouts) without a GPU.
pub struct Source {
    pub label: &'static str,
    pub parts: &'static [&'static str],
}

impl Source {
    /// The whole text naga and the driver compile: common.wgsl, the generated `VIEW_*` ids,
    /// then the parts.
    pub fn text(&self) -> String {
        let mut source = String::from(COMMON);
        source.push('\n');
        source.push_str(&crate::views::wgsl_view_ids());
        for part in self.parts {
            source.push('\n');
            source.push_str(part);
        }
        source
    }
}

/// DoF's shared WGSL (bilinear reads of reduced targets, the depth-ordering rule), which the
/// debug views include too.
pub const DOF_SHARED: &str = include_str!("../shaders/dof_shared.wgsl");
/// `spot_light_shadow` for the unshadowed light volumes: always lit.
const LIGHT_UNSHADOWED: &str =
    "fn spot_light_shadow(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, d: f32) -> vec3<f32> { return vec3<f32>(1.0); }";
/// `spot_light_shadow` for the shadowed spot light: its opaque and translucent shadow maps.
const LIGHT_SHADOWED: &str = "fn spot_light_shadow(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, d: f32) -> vec3<f32> {
    if (frame.shadows.spot_on < 0.5) { return vec3<f32>(1.0); }
    return spot_shadow(p, n, l, d);
}";

pub const SHADOW: Source = Source { label: "shadow", parts: &[SCENE_DATA, include_str!("../shaders/shadow.wgsl")] };
/// `opaque_surface`: the material fetch, alpha test and shading normal of the G-buffer and
/// the forward path.
const OPAQUE_SURFACE: &str = include_str!("../shaders/opaque_surface.wgsl");
pub const GBUFFER: Source =
    Source { label: "gbuffer", parts: &[SCENE_DATA, OPAQUE_SURFACE, include_str!("../shaders/gbuffer.wgsl")] };
/// The SSAO passes' uniform block, shared by their two modules.
const SSAO_UNIFORM: &str = include_str!("../shaders/ssao_uniform.wgsl");
/// `upsampled_ao`, shared by the SSAO upsample and the ambient + sun pass.
const SSAO_UPSAMPLE: &str = include_str!("../shaders/ssao_upsample.wgsl");
/// The packed AO-size texel (depth, normal, AO terms) of the SSAO targets.
const AO_TEXEL: &str = include_str!("../shaders/ao_texel.wgsl");
pub const SSAO: Source =
    Source { label: "ssao", parts: &[SSAO_UNIFORM, AO_TEXEL, SSAO_UPSAMPLE, include_str!("../shaders/ssao.wgsl")] };
pub const SSAO_TRANSPARENT: Source = Source {
    label: "ssao transparent",
    parts: &[SCENE_DATA, SSAO_UNIFORM, AO_TEXEL, include_str!("../shaders/ssao_transparent.wgsl")],
};
pub const DEFERRED_SUN: Source = Source {
    label: "deferred sun",
    parts: &[
        GBUFFER_READ,
        SHADOW_READ,
        ENVIRONMENT_SHARED,
        ENVIRONMENT_READ,
        SSAO_UNIFORM,
        AO_TEXEL,
        SSAO_UPSAMPLE,
        include_str!("../shaders/deferred_sun.wgsl"),
    ],
};
/// `light_reach`: a local light's range and cone falloff, shared by the light volumes, the
/// forward path and the transparencies.
const LIGHT_FALLOFF: &str = include_str!("../shaders/light_falloff.wgsl");
pub const LIGHTS: Source = Source {
    label: "lights",
    parts: &[GBUFFER_READ, LIGHT_FALLOFF, include_str!("../shaders/lights.wgsl"), LIGHT_UNSHADOWED],
};
pub const LIGHTS_SHADOWED: Source = Source {
    label: "shadowed spot light",
    parts: &[GBUFFER_READ, SHADOW_READ, LIGHT_FALLOFF, include_str!("../shaders/lights.wgsl"), LIGHT_SHADOWED],
};
pub const FORWARD: Source = Source {
    label: "forward",
    parts: &[
        SCENE_DATA,
        SHADOW_READ,
        ENVIRONMENT_SHARED,
        ENVIRONMENT_READ,
        LIGHT_FALLOFF,
        OPAQUE_SURFACE,
        include_str!("../shaders/forward.wgsl"),
    ],
};
pub const TRANSPARENT: Source = Source {
    label: "transparent",
    parts: &[
        SCENE_DATA,
        SHADOW_READ,
        ENVIRONMENT_SHARED,
        ENVIRONMENT_READ,
        LIGHT_FALLOFF,
        include_str!("../shaders/transparent.wgsl"),
    ],
};
/// The environment prefilter's compute entry points.
pub const ENVIRONMENT: Source =
    Source { label: "environment", parts: &[ENVIRONMENT_SHARED, include_str!("../shaders/environment.wgsl")] };
pub const DOF: Source =
    Source { label: "dof", parts: &[DOF_SHARED, TONEMAP_CURVES, TONEMAP_LUT, include_str!("../shaders/dof.wgsl")] };
pub const TONEMAP: Source =
    Source { label: "tonemap", parts: &[TONEMAP_CURVES, TONEMAP_LUT, include_str!("../shaders/tonemap.wgsl")] };
pub const DEBUG_VIEW: Source = Source {
    label: "debug view",
    parts: &[
        GBUFFER_READ,
        SHADOW_READ,
        DOF_SHARED,
        AO_TEXEL,
        TONEMAP_CURVES,
        include_str!("../shaders/debug_view.wgsl"),
    ],
};

/// Every module, in frame order.
pub const ALL: &[&Source] = &[
    &ENVIRONMENT,
    &SHADOW,
    &GBUFFER,
    &SSAO,
    &SSAO_TRANSPARENT,
    &DEFERRED_SUN,
    &LIGHTS,
    &LIGHTS_SHADOWED,
    &FORWARD,
    &TRANSPARENT,
    &DOF,
    &TONEMAP,
    &DEBUG_VIEW,
];

/// Compile `source` inside an error scope.
pub fn module(device: &wgpu::Device, source: &Source) -> Result<wgpu::ShaderModule, GpuError> {
    let text = source.text();
    capture_errors(device, &format!("compiling shader {}", source.label), || {
        // Bounds checks stay; loop bounding (a counter and a test that wgpu adds to every
        // loop iteration, so that an endless loop cannot hang the device) is left out: every
        // loop in these modules counts up to a bound that a constant, a switch or a uniform
        // caps (e.g. dof.wgsl's DOF_MAX_TAPS), and lavapipe pays for each added instruction
        // in every pixel.
        let checks = wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };
        // SAFETY: the modules are this crate's own WGSL (shader::ALL), whose loops all
        // terminate (see above); nothing else reaches this function.
        unsafe {
            device.create_shader_module_trusted(
                wgpu::ShaderModuleDescriptor {
                    label: Some(source.label),
                    source: wgpu::ShaderSource::Wgsl(text.into()),
                },
                checks,
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parse and validate `source` as naga does inside wgpu (no GPU needed).
    fn validated(source: &Source) -> (naga::Module, naga::valid::ModuleInfo) {
        let module = naga::front::wgsl::parse_str(&source.text())
            .unwrap_or_else(|e| panic!("{}: {}", source.label, e.emit_to_string(&source.text())));
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {e:?}", source.label));
        (module, info)
    }

    /// The size and alignment of the WGSL struct `name` in `module`.
    fn struct_layout(module: &naga::Module, name: &str) -> (u32, u32) {
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let (handle, _) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no struct {name}"));
        let layout = layouter[handle];
        (layout.size, layout.alignment.round_up(1))
    }

    #[test]
    fn every_module_validates_with_naga() {
        for source in ALL {
            validated(source);
        }
    }

    #[test]
    fn every_uniform_and_storage_struct_matches_its_rust_twin() {
        let size = |s: &Source, name: &str| struct_layout(&validated(s).0, name).0 as usize;
        let twins: [(&Source, &str, usize); 10] = [
            (&GBUFFER, "Frame", std::mem::size_of::<crate::uniforms::FrameUniforms>()),
            (&ENVIRONMENT, "Prefilter", std::mem::size_of::<crate::passes::environment::PrefilterUniform>()),
            (&GBUFFER, "ObjectData", crate::gpu_scene::OBJECT_DATA_BYTES),
            (&GBUFFER, "MaterialData", crate::gpu_scene::MATERIAL_DATA_BYTES),
            (&TRANSPARENT, "LightData", std::mem::size_of::<crate::gpu_scene::LightInstance>()),
            (&SHADOW, "ShadowView", crate::passes::shadow::SHADOW_VIEW_BYTES),
            (&SSAO, "Ssao", crate::passes::ssao::SSAO_UNIFORM_BYTES),
            (&DOF, "Dof", std::mem::size_of::<crate::passes::dof::DofUniform>()),
            (&DEBUG_VIEW, "VolumeShapeData", std::mem::size_of::<crate::volume_shapes::VolumeShapeData>()),
            (&DEBUG_VIEW, "VolumeShapes", std::mem::size_of::<crate::volume_shapes::VolumeShapesUniform>()),
        ];
        for (source, name, rust) in twins {
            assert_eq!(size(source, name), rust, "{}: WGSL struct {name} vs its Rust twin", source.label);
            assert_eq!(rust % 16, 0, "{name}: a multiple of 16 bytes");
        }
    }

    /// The byte offset of every member of the WGSL struct `name`, in order.
    fn member_offsets(module: &naga::Module, name: &str) -> Vec<(String, u32)> {
        let ty = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).map(|(_, t)| t);
        match ty.map(|t| &t.inner) {
            Some(naga::TypeInner::Struct { members, .. }) => {
                members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect()
            }
            _ => panic!("no struct {name}"),
        }
    }

    #[test]
    fn every_named_blocks_members_sit_where_rust_puts_them() {
        use crate::gpu_scene::{LightInstance, MaterialData};
        use crate::passes::dof::DofUniform;
        use crate::uniforms::{AoUniform, EnvironmentUniform, FrameUniforms, ShadowUniform, ToneUniform};
        use crate::volume_shapes::{VolumeShapeData, VolumeShapesUniform};
        use std::mem::offset_of;
        let frame = [
            ("view_from_world", offset_of!(FrameUniforms, view_from_world)),
            ("world_from_view", offset_of!(FrameUniforms, world_from_view)),
            ("clip_from_view", offset_of!(FrameUniforms, clip_from_view)),
            ("view_from_clip", offset_of!(FrameUniforms, view_from_clip)),
            ("clip_from_world", offset_of!(FrameUniforms, clip_from_world)),
            ("viewport", offset_of!(FrameUniforms, viewport)),
            ("projection", offset_of!(FrameUniforms, projection)),
            ("sun_dir_view", offset_of!(FrameUniforms, sun_dir_view)),
            ("sun_color", offset_of!(FrameUniforms, sun_color)),
            ("ambient", offset_of!(FrameUniforms, ambient)),
            ("local_light_intensity", offset_of!(FrameUniforms, local_light_intensity)),
            ("ambient_specular", offset_of!(FrameUniforms, ambient_specular)),
            ("lighting_only", offset_of!(FrameUniforms, lighting_only)),
            ("dof_enabled", offset_of!(FrameUniforms, dof_enabled)),
            ("debug_view", offset_of!(FrameUniforms, debug_view)),
            ("heatmap_budget_lights", offset_of!(FrameUniforms, heatmap_budget_lights)),
            ("heatmap_focus", offset_of!(FrameUniforms, heatmap_focus)),
            ("emissive_target", offset_of!(FrameUniforms, emissive_target)),
            ("shadows", offset_of!(FrameUniforms, shadows)),
            ("ao", offset_of!(FrameUniforms, ao)),
            ("tone", offset_of!(FrameUniforms, tone)),
            ("environment", offset_of!(FrameUniforms, environment)),
        ];
        let environment = [
            ("maps_from_view", offset_of!(EnvironmentUniform, maps_from_view)),
            ("on", offset_of!(EnvironmentUniform, on)),
            ("intensity", offset_of!(EnvironmentUniform, intensity)),
            ("background", offset_of!(EnvironmentUniform, background)),
            ("background_roughness", offset_of!(EnvironmentUniform, background_roughness)),
            ("background_source_lod", offset_of!(EnvironmentUniform, background_source_lod)),
            ("specular_max_lod", offset_of!(EnvironmentUniform, specular_max_lod)),
        ];
        let shadows = [
            ("sun_clip_from_view", offset_of!(ShadowUniform, sun_clip_from_view)),
            ("spot_clip_from_view", offset_of!(ShadowUniform, spot_clip_from_view)),
            ("sun_bias", offset_of!(ShadowUniform, sun_bias)),
            ("sun_pcf_texels", offset_of!(ShadowUniform, sun_pcf_texels)),
            ("sun_map_texels", offset_of!(ShadowUniform, sun_map_texels)),
            ("sun_on", offset_of!(ShadowUniform, sun_on)),
            ("spot_bias", offset_of!(ShadowUniform, spot_bias)),
            ("spot_pcf_texels", offset_of!(ShadowUniform, spot_pcf_texels)),
            ("spot_texel_at_1m", offset_of!(ShadowUniform, spot_texel_at_1m)),
            ("spot_on", offset_of!(ShadowUniform, spot_on)),
            ("sun_texel_m", offset_of!(ShadowUniform, sun_texel_m)),
            ("translucent", offset_of!(ShadowUniform, translucent)),
        ];
        let ao = [
            ("on_lights", offset_of!(AoUniform, on_lights)),
            ("unblurred", offset_of!(AoUniform, unblurred)),
            ("enabled", offset_of!(AoUniform, enabled)),
        ];
        let tone = [
            ("white_balance_row0", offset_of!(ToneUniform, white_balance_row0)),
            ("white_balance_row1", offset_of!(ToneUniform, white_balance_row1)),
            ("white_balance_row2", offset_of!(ToneUniform, white_balance_row2)),
            ("lift", offset_of!(ToneUniform, lift)),
            ("inv_gamma", offset_of!(ToneUniform, inv_gamma)),
            ("gain", offset_of!(ToneUniform, gain)),
            ("exposure_scale", offset_of!(ToneUniform, exposure_scale)),
            ("white_point", offset_of!(ToneUniform, white_point)),
            ("saturation", offset_of!(ToneUniform, saturation)),
            ("lut_mix", offset_of!(ToneUniform, lut_mix)),
            ("lut_size", offset_of!(ToneUniform, lut_size)),
            ("lut_domain_min", offset_of!(ToneUniform, lut_domain_min)),
            ("lut_domain_scale", offset_of!(ToneUniform, lut_domain_scale)),
            ("contrast", offset_of!(ToneUniform, contrast)),
            ("curve", offset_of!(ToneUniform, curve)),
        ];
        let dof = [
            ("far_amount", offset_of!(DofUniform, far_amount)),
            ("focal_depth_m", offset_of!(DofUniform, focal_depth_m)),
            ("no_blur_range_m", offset_of!(DofUniform, no_blur_range_m)),
            ("max_blur_range_m", offset_of!(DofUniform, max_blur_range_m)),
            ("near_amount", offset_of!(DofUniform, near_amount)),
            ("near_no_blur_range_m", offset_of!(DofUniform, near_no_blur_range_m)),
            ("near_max_blur_range_m", offset_of!(DofUniform, near_max_blur_range_m)),
            ("level1_sigma_texels", offset_of!(DofUniform, level1_sigma_texels)),
            ("level2_sigma_texels", offset_of!(DofUniform, level2_sigma_texels)),
            ("level3_sigma_texels", offset_of!(DofUniform, level3_sigma_texels)),
        ];
        let material = [
            ("base_color", offset_of!(MaterialData, base_color)),
            ("specular_gloss", offset_of!(MaterialData, specular_gloss)),
            ("normal_scale", offset_of!(MaterialData, normal_scale)),
            ("alpha_cutoff", offset_of!(MaterialData, alpha_cutoff)),
            ("alpha_tested", offset_of!(MaterialData, alpha_tested)),
            ("occlusion_strength", offset_of!(MaterialData, occlusion_strength)),
            ("filter_color", offset_of!(MaterialData, filter_color)),
            ("double_sided", offset_of!(MaterialData, double_sided)),
            ("metallic", offset_of!(MaterialData, metallic)),
            ("roughness", offset_of!(MaterialData, roughness)),
            ("metallic_roughness", offset_of!(MaterialData, metallic_roughness)),
            ("has_normal_map", offset_of!(MaterialData, has_normal_map)),
            ("emissive", offset_of!(MaterialData, emissive)),
            ("uv_rows", offset_of!(MaterialData, uv_rows)),
        ];
        let light = [
            ("position", offset_of!(LightInstance, position)),
            ("range_m", offset_of!(LightInstance, range_m)),
            ("color", offset_of!(LightInstance, color)),
            ("direction", offset_of!(LightInstance, direction)),
            ("cos_outer", offset_of!(LightInstance, cos_outer)),
            ("cos_inner", offset_of!(LightInstance, cos_inner)),
            ("tan_outer", offset_of!(LightInstance, tan_outer)),
            ("shadowed", offset_of!(LightInstance, shadowed)),
            ("is_spot", offset_of!(LightInstance, is_spot)),
        ];
        let volume_shape = [
            ("center", offset_of!(VolumeShapeData, center)),
            ("is_sphere", offset_of!(VolumeShapeData, is_sphere)),
            ("half_extents_m", offset_of!(VolumeShapeData, half_extents_m)),
            ("blend_distance_m", offset_of!(VolumeShapeData, blend_distance_m)),
            ("local_from_world", offset_of!(VolumeShapeData, local_from_world)),
            ("color", offset_of!(VolumeShapeData, color)),
        ];
        let volume_shapes = [
            ("count", offset_of!(VolumeShapesUniform, count)),
            ("band_strength", offset_of!(VolumeShapesUniform, band_strength)),
            ("shapes", offset_of!(VolumeShapesUniform, shapes)),
        ];
        type Block<'a> = (&'a Source, &'a str, &'a [(&'a str, usize)], usize);
        let blocks: [Block; 10] = [
            (&GBUFFER, "Frame", &frame, std::mem::size_of::<FrameUniforms>()),
            (&GBUFFER, "Environment", &environment, std::mem::size_of::<EnvironmentUniform>()),
            (&GBUFFER, "Shadows", &shadows, std::mem::size_of::<ShadowUniform>()),
            (&GBUFFER, "Ao", &ao, std::mem::size_of::<AoUniform>()),
            (&GBUFFER, "Tone", &tone, std::mem::size_of::<ToneUniform>()),
            (&DOF, "Dof", &dof, std::mem::size_of::<DofUniform>()),
            (&GBUFFER, "MaterialData", &material, std::mem::size_of::<MaterialData>()),
            (&TRANSPARENT, "LightData", &light, std::mem::size_of::<LightInstance>()),
            (&DEBUG_VIEW, "VolumeShapeData", &volume_shape, std::mem::size_of::<VolumeShapeData>()),
            (&DEBUG_VIEW, "VolumeShapes", &volume_shapes, std::mem::size_of::<VolumeShapesUniform>()),
        ];
        for (source, name, rust, rust_size) in blocks {
            let module = validated(source).0;
            let wgsl = member_offsets(&module, name);
            for (member, offset) in rust {
                let found =
                    wgsl.iter().find(|(m, _)| m == member).unwrap_or_else(|| panic!("{name}.{member} not in WGSL"));
                assert_eq!(found.1 as usize, *offset, "{name}.{member}: WGSL offset vs Rust");
            }
            let named = wgsl.iter().filter(|(m, _)| !m.starts_with('_')).count();
            assert_eq!(named, rust.len(), "{name}: every named WGSL member has a Rust twin in this test");
            assert_eq!(struct_layout(&module, name).0 as usize, rust_size, "{name}: size");
        }
    }
}
