// gbuffer.wgsl — the talk's "Deferred MRTs": every opaque object writes linear view depth,
// view-space normal, diffuse albedo, specular colour + gloss, and emissive + baked
// occlusion, plus the hardware z-buffer. glTF's material model is evaluated here per pixel;
// the vertex stage is scene_data.wgsl's `scene_vs`, the surface opaque_surface.wgsl's.

struct GbufferTargets {
    @location(0) depth: f32,
    @location(1) normal: vec4<f32>,
    @location(2) albedo: vec4<f32>,
    @location(3) specular: vec4<f32>,
    @location(4) emissive: vec4<f32>,
};

@fragment
fn gbuffer_fs(in: SceneVaryings, @builtin(front_facing) front_facing: bool) -> GbufferTargets {
    let surface_at = opaque_surface(in, front_facing);
    let material = surface_at.material;
    let texels = surface_at.texels;
    let base = surface_at.base;
    let n = surface_at.normal;
    let emitted = material.emissive.rgb * texels.emissive.rgb;
    let intensity = max(max(emitted.r, emitted.g), emitted.b);
    var out: GbufferTargets;
    out.depth = -in.view_position.z;
    out.normal = vec4<f32>(n, intensity);
    let surface = material_surface(material, base, texels.metal_rough);
    // Colours gamma-2 encoded (targets.rs; gbuffer_read.wgsl squares them). Alpha is
    // reserved for the ambient occlusion term (issue 3); 1 = unoccluded.
    out.albedo = vec4<f32>(sqrt(saturate(surface.albedo)), 1.0);
    out.specular = vec4<f32>(surface.specular, surface.gloss);
    out.emissive = vec4<f32>(sqrt(saturate(emitted / max(intensity, 1e-6))), material_occlusion(material, texels.occlusion));
    return out;
}
