// tonemap.wgsl — the tone-mapping pass: the HDR target through `tonemap_color`
// (tonemap_curves.wgsl, tonemap_lut.wgsl) into the sRGB output (the hardware encodes).

@group(1) @binding(0) var hdr_texture: texture_2d<f32>;

@fragment
fn tonemap_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let hdr = textureLoad(hdr_texture, vec2<i32>(in.position.xy), 0).rgb;
    return vec4<f32>(tonemap_color(hdr), 1.0);
}
