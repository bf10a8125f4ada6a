// ao_texel.wgsl — one texel of the AO-size SSAO targets (geometry, raw, ping, pong), packed
// into RGBA32Uint so that each tap of the occlusion, the blur and the upsample is one fetch
// (on a software rasteriser every fetch is a gather over the SIMD lanes, and the blur and the
// upsample used to take two per tap):
//   x  linear depth in metres (f32 bits)
//   y  the view normal's x and y (two half floats; the G-buffer normal is half floats too)
//   z  the view normal's z and the combined AO term
//   w  the wide-set and tight-set AO terms
// AO terms are 1 where unoccluded. Used by ssao.wgsl, ssao_transparent.wgsl,
// deferred_sun.wgsl and debug_view.wgsl.

struct AoTexel {
    depth: f32,
    normal: vec3<f32>,
    // x: combined (wide * tight), y: wide set, z: tight set.
    terms: vec3<f32>,
};

fn pack_ao_texel(depth: f32, normal: vec3<f32>, terms: vec3<f32>) -> vec4<u32> {
    return vec4<u32>(bitcast<u32>(depth), pack2x16float(normal.xy), pack2x16float(vec2<f32>(normal.z, terms.x)),
                     pack2x16float(terms.yz));
}

fn unpack_ao_texel(t: vec4<u32>) -> AoTexel {
    var out: AoTexel;
    out.depth = bitcast<f32>(t.x);
    let zc = unpack2x16float(t.z);
    out.normal = vec3<f32>(unpack2x16float(t.y), zc.x);
    out.terms = vec3<f32>(zc.y, unpack2x16float(t.w));
    return out;
}

// The AO terms alone (combined, wide, tight).
fn ao_texel_terms(t: vec4<u32>) -> vec3<f32> {
    return vec3<f32>(unpack2x16float(t.z).y, unpack2x16float(t.w));
}

// The same texel with new AO terms (its depth and normal kept).
fn with_ao_terms(t: vec4<u32>, terms: vec3<f32>) -> vec4<u32> {
    let nz = unpack2x16float(t.z).x;
    return vec4<u32>(t.x, t.y, pack2x16float(vec2<f32>(nz, terms.x)), pack2x16float(terms.yz));
}
