// opaque_surface.wgsl — an opaque surface at a fragment of scene_data.wgsl's `scene_vs`, as
// the G-buffer (gbuffer.wgsl) and the forward path (forward.wgsl) read it: the material's
// constants and texels, the base colour cut at the alpha cutoff, and the shading normal.

// The pipeline for alpha-masked materials cuts at the cutoff; the others have no discard
// at all, which keeps early depth testing.
override ALPHA_TEST: bool = true;

struct OpaqueSurface {
    material: SurfaceMaterial,
    texels: MaterialTexels,
    // The base colour: texel times the vertex colour times the material's factor.
    base: vec4<f32>,
    // The shading normal (view space).
    normal: vec3<f32>,
};

fn opaque_surface(in: SceneVaryings, front_facing: bool) -> OpaqueSurface {
    var s: OpaqueSurface;
    s.material = surface_material(in);
    s.texels = sample_material_at(in);
    s.base = s.texels.base * in.color;
    if (ALPHA_TEST && s.material.alpha_tested > 0.5 && s.base.a < s.material.alpha_cutoff) {
        discard;
    }
    s.normal = shading_normal(s.material, in.view_normal, in.view_tangent, s.texels.normal, front_facing);
    return s;
}
