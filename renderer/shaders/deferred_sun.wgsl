// deferred_sun.wgsl — the first lighting layer, a fullscreen pass into the HDR target:
// ambient diffuse and specular (times the AO term in albedo alpha and the material's baked
// occlusion), the sun through its opaque and translucent
// shadow maps (shadow_read.wgsl), emissive, and
// the sky where no geometry was drawn. Local lights are added on top by lights.wgsl.

@fragment
fn deferred_sun_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let depth = textureLoad(gbuf_depth, pixel, 0).r;
    if (is_sky(depth)) {
        return vec4<f32>(sky_radiance(in.uv), 1.0);
    }
    let s = load_surface(pixel);
    let v = normalize(-s.view_position);
    // Ambient diffuse and specular, darkened by SSAO and by the material's baked occlusion.
    let ambient_occlusion = s.ao * s.occlusion;
    var color = (s.albedo * frame.ambient.rgb + ambient_specular(s.normal, v, s.specular, s.gloss)) * ambient_occlusion;
    color += s.emissive;
    if (frame.sun_dir_view.w > 0.5) {
        let visibility = sun_shadow(s.view_position, s.normal) * select(1.0, s.ao, frame.ao.on_lights > 0.5);
        color += visibility * shade(s.normal, v, frame.sun_dir_view.xyz, frame.sun_color.rgb,
                                    s.albedo, s.specular, s.gloss);
    }
    return vec4<f32>(color, 1.0);
}
