// deferred_sun.wgsl — the first lighting layer, a fullscreen pass into the HDR target:
// ambient diffuse and specular (times the SSAO term and the material's baked occlusion), the
// sun through its opaque and translucent shadow maps (shadow_read.wgsl), emissive, and the
// background where no geometry was drawn; with an environment on, the ambient light and the
// background are the environment's (environment_read.wgsl). Local lights are added on top by lights.wgsl.
//
// The SSAO term is upsampled here from the AO-size targets (ssao_upsample.wgsl) rather than
// read from a full-size map, one full-size pass fewer. HDR alpha carries the term the local
// lights take (the AO term with "ambient and lights", else 1): the light volumes blend
// with a destination-alpha factor.

// The AO-size texels after the blur (ao_texel.wgsl) and the SSAO uniform block.
// Switch (renderer/src/switches.rs): false compiles the SSAO upsample out.
override SSAO: bool = true;

@group(2) @binding(0) var ao_texels: texture_2d<u32>;
@group(2) @binding(1) var<uniform> ssao: Ssao;

@fragment
fn deferred_sun_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let depth = textureLoad(gbuf_depth, pixel, 0).r;
    if (is_sky(depth)) {
        // With an environment, `environment_background_fs` draws the sky after this pass.
        if (environment_on()) {
            return vec4<f32>(0.0, 0.0, 0.0, 1.0);
        }
        return vec4<f32>(sky_radiance(in.uv), 1.0);
    }
    let s = load_surface(pixel);
    var ao = 1.0;
    if (SSAO && frame.ao.enabled > 0.5) {
        ao = ssao_term(ao_texels, pixel, depth, s.normal);
    }
    let v = normalize(-s.view_position);
    // Ambient diffuse and specular, darkened by SSAO and by the material's baked occlusion:
    // the environment's (environment_read.wgsl), or the talk's flat ambient.
    var color: vec3<f32>;
    if (environment_on()) {
        color = environment_ambient(s.normal, v, s.albedo, s.specular, s.gloss, ao * s.occlusion);
    } else {
        color = (s.albedo * frame.ambient.rgb + ambient_specular(s.normal, v, s.specular, s.gloss)) * (ao * s.occlusion);
    }
    color += s.emissive;
    let light_ao = select(1.0, ao, frame.ao.on_lights > 0.5);
    // Surfaces facing away from the sun get nothing from it (`shade` is 0): no shadow lookup.
    if (frame.sun_dir_view.w > 0.5 && dot(s.normal, frame.sun_dir_view.xyz) > 0.0) {
        let visibility = sun_shadow(s.view_position, s.normal) * light_ao;
        color += visibility * shade(s.normal, v, frame.sun_dir_view.xyz, frame.sun_color.rgb,
                                    s.albedo, s.specular, s.gloss);
    }
    return vec4<f32>(color, light_ao);
}

// The environment's background, drawn after `deferred_sun_fs` over the pixels no geometry
// covers: a triangle at the far plane, depth test equal against the G-buffer's z-buffer, so
// only those pixels pay for its cube lookup (lavapipe would run it for every pixel behind
// the sky branch above).
@vertex
fn environment_background_vs(@builtin(vertex_index) index: u32) -> FullscreenOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: FullscreenOut;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn environment_background_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return vec4<f32>(background_radiance(in.uv), 1.0);
}
