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

/// Compile `parts` (after common.wgsl) as one module labelled `label`.
pub fn module(device: &wgpu::Device, label: &str, parts: &[&str]) -> Result<wgpu::ShaderModule, GpuError> {
    let mut source = String::from(COMMON);
    for part in parts {
        source.push('\n');
        source.push_str(part);
    }
    capture_errors(device, &format!("compiling shader {label}"), || {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        })
    })
}
