// transparent.wgsl — alpha-blended objects, after deferred lighting, sorted back to front,
// forward-lit with the talk's "alternate, simpler set of lights": ambient (or the
// environment's light, environment_read.wgsl), the sun (with its opaque and translucent
// shadow tests) in `transparent_fs`, and at most four local lights
// chosen per object on the CPU (gpu_scene.rs `lights_that_matter`) in
// `transparent_lights_fs`, a second draw added over the first (passes/transparent.rs).
// Output is premultiplied colour over the HDR target. The depth-writing variant also
// writes the surface's linear depth into the G-buffer's depth map (not the z-buffer), so
// depth of field treats it as solid. The vertex stage is scene_data.wgsl's `scene_vs`.

// The object's (at most four) local lights, in order, then zeros, with their positions and
// directions in view space (gpu_scene.rs `write_transparent_lights`, each frame): one
// uniform block per transparent object, bound at a dynamic offset per draw. The light
// loop's index is uniform, so each light is a plain load, where a storage buffer indexed by
// the object would be a gather per pixel.
struct ObjectLights {
    lights: array<LightData, 4>,
};
@group(3) @binding(8) var<uniform> object_lights: ObjectLights;

struct TransparentTargets {
    @location(0) color: vec4<f32>,
    @location(1) depth: f32,
};

// A transparent surface at a fragment: what both of its draws shade.
struct TransparentSurface {
    p: vec3<f32>,
    v: vec3<f32>,
    normal: vec3<f32>,
    albedo: vec3<f32>,
    specular: vec3<f32>,
    gloss: f32,
    occlusion: f32,
    emitted: vec3<f32>,
    alpha: f32,
};

fn transparent_surface(in: SceneVaryings, front_facing: bool) -> TransparentSurface {
    let material = surface_material(in);
    let texels = sample_material_at(in);
    let base = texels.base * in.color;
    let surface = material_surface(material, base, texels.metal_rough);
    var s: TransparentSurface;
    s.p = in.view_position;
    s.v = normalize(-s.p);
    s.normal = shading_normal(material, in.view_normal, in.view_tangent, texels.normal, front_facing);
    s.albedo = select(surface.albedo, vec3<f32>(1.0), frame.lighting_only > 0.5);
    s.specular = surface.specular;
    s.gloss = surface.gloss;
    s.occlusion = material_occlusion(material, texels.occlusion);
    s.emitted = material.emissive.rgb * texels.emissive.rgb;
    s.alpha = clamp(base.a, 0.0, 1.0);
    return s;
}

@fragment
fn transparent_fs(in: SceneVaryings, @builtin(front_facing) front_facing: bool) -> TransparentTargets {
    let s = transparent_surface(in, front_facing);
    var color: vec3<f32>;
    if (environment_on()) {
        color = environment_ambient(s.normal, s.v, s.albedo, s.specular, s.gloss, s.occlusion) + s.emitted;
    } else {
        color = s.albedo * frame.ambient.rgb * s.occlusion + s.emitted
            + ambient_specular(s.normal, s.v, s.specular, s.gloss) * s.occlusion;
    }
    // Facing away from the sun: `shade` is 0, no shadow lookup (as deferred_sun.wgsl).
    if (frame.sun_dir_view.w > 0.5 && dot(s.normal, frame.sun_dir_view.xyz) > 0.0) {
        let sun = sun_shadow(s.p, s.normal);
        color += sun * shade(s.normal, s.v, frame.sun_dir_view.xyz, frame.sun_color.rgb, s.albedo, s.specular, s.gloss);
    }
    var out: TransparentTargets;
    out.color = vec4<f32>(color * s.alpha, s.alpha);
    out.depth = -s.p.z;
    return out;
}

// The second draw: the (at most four) chosen local lights' light times the surface's alpha,
// added over the first draw's result (see passes/transparent.rs).
@fragment
fn transparent_lights_fs(in: SceneVaryings, @builtin(front_facing) front_facing: bool) -> TransparentTargets {
    let s = transparent_surface(in, front_facing);
    let p = s.p;
    var color = vec3<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let light = object_lights.lights[i];
        // An unused slot (range 0) ends the list.
        if (light.range_m <= 0.0) {
            break;
        }
        // The block's positions and directions are in view space already.
        let local =
            LocalLight(light.position, light.range_m, light.direction, light.cos_outer, light.cos_inner, light.is_spot > 0.5);
        let reach = light_reach(local, p);
        if (!reach.inside) {
            continue;
        }
        let illuminance = light.color * reach.falloff;
        color += shade(s.normal, s.v, reach.l, illuminance, s.albedo, s.specular, s.gloss);
    }
    var out: TransparentTargets;
    out.color = vec4<f32>(color * s.alpha, 0.0);
    out.depth = -p.z;
    return out;
}
