// forward.wgsl — the forward reference path (`--path forward`), the renderer the talk's
// deferred design is measured against. After the G-buffer (here only the depth pre-pass,
// whose depth, normals and SSAO term the screen-space effects still need), every opaque
// object is drawn again with a depth test against it and lit in one pass by the ambient
// light, the sun and every local light whose volume reaches the object's bounding sphere
// (gpu_scene.rs `forward_lights`): as a forward renderer must, a pixel of an object pays for
// all of its object's lights, whether or not they reach that pixel. The material and the
// lighting are the deferred path's functions, evaluated at full precision, so the image
// matches the deferred one within the G-buffer's quantisation. The sky is drawn first by
// `forward_sky_fs`; objects cover it.

// The SSAO term per pixel: the G-buffer albedo's alpha (1 when SSAO is off).
@group(3) @binding(8) var screen_ao: texture_2d<f32>;

@fragment
fn forward_sky_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return vec4<f32>(background_radiance(in.uv), 1.0);
}

@fragment
fn forward_fs(in: SceneVaryings, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let surface_at = opaque_surface(in, front_facing);
    let material = surface_at.material;
    let texels = surface_at.texels;
    let base = surface_at.base;
    let n = surface_at.normal;
    let surface = material_surface(material, base, texels.metal_rough);
    let albedo = select(surface.albedo, vec3<f32>(1.0), frame.lighting_only > 0.5);
    let occlusion = material_occlusion(material, texels.occlusion);
    let p = in.view_position;
    let v = normalize(-p);
    let ao = textureLoad(screen_ao, vec2<i32>(in.position.xy), 0).a;
    // What the deferred sun pass adds: ambient (times both occlusion terms), emissive, sun.
    var color: vec3<f32>;
    if (environment_on()) {
        color = environment_ambient(n, v, albedo, surface.specular, surface.gloss, ao * occlusion);
    } else {
        color = (albedo * frame.ambient.rgb + ambient_specular(n, v, surface.specular, surface.gloss)) * ao * occlusion;
    }
    color += material.emissive.rgb * texels.emissive.rgb;
    let light_ao = select(1.0, ao, frame.ao.on_lights > 0.5);
    // Facing away from the sun: `shade` is 0, no shadow lookup (as deferred_sun.wgsl).
    if (frame.sun_dir_view.w > 0.5 && dot(n, frame.sun_dir_view.xyz) > 0.0) {
        let visibility = sun_shadow(p, n) * light_ao;
        color += visibility * shade(n, v, frame.sun_dir_view.xyz, frame.sun_color.rgb, albedo, surface.specular, surface.gloss);
    }
    // What the light volumes add, for each light of this object's list.
    let list = objects[in.object].material;
    for (var i = 0u; i < list.w; i++) {
        let light = scene_lights[forward_light_indices[list.z + i]];
        let local = LocalLight(
            (frame.view_from_world * vec4<f32>(light.position, 1.0)).xyz,
            light.range_m,
            normalize((frame.view_from_world * vec4<f32>(light.direction, 0.0)).xyz),
            light.cos_outer,
            light.cos_inner,
            light.is_spot > 0.5,
        );
        let reach = light_reach(local, p);
        if (!reach.inside) {
            continue;
        }
        var illuminance = light.color * (reach.falloff * light_ao);
        if (light.shadowed > 0.5 && frame.shadows.spot_on > 0.5) {
            illuminance *= spot_shadow(p, n, reach.l, reach.distance);
        }
        color += shade(n, v, reach.l, illuminance, albedo, surface.specular, surface.gloss);
    }
    return vec4<f32>(color, 1.0);
}
