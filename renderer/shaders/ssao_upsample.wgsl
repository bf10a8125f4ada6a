// ssao_upsample.wgsl — the SSAO term at a full-size pixel from the AO-size targets, shared
// by the SSAO upsample pass (ssao.wgsl, for the forward path and the `ssao` view) and the
// deferred ambient + sun pass, which upsamples in place instead of reading a stored term.
// Needs the module's `ssao: Ssao` uniform (ssao_uniform.wgsl). `ao` holds the AO-size texels
// after the blur (ao_texel.wgsl: depth, normal and AO terms, one fetch per tap); `depth` and
// `normal` are the full-size pixel's.

// Bilinear weights of the four nearest AO texels times depth and normal similarity, so AO
// never bleeds across a depth edge (no halos); falls back to the most similar texel.
fn upsampled_ao(ao: texture_2d<u32>, pixel: vec2<i32>, depth: f32, normal: vec3<f32>) -> vec3<f32> {
    let size = vec2<i32>(ssao.ao_viewport.xy);
    let pos = (vec2<f32>(pixel) + 0.5) / ssao.ratio - 0.5;
    let base = vec2<i32>(floor(pos));
    let f = pos - floor(pos);
    var sum = vec3<f32>(0.0);
    var weight_sum = 0.0;
    var best = vec3<f32>(1.0);
    var best_score = -1.0;
    for (var j = 0; j < 2; j++) {
        for (var i = 0; i < 2; i++) {
            let p = clamp(base + vec2<i32>(i, j), vec2<i32>(0), size - 1);
            let texel = unpack_ao_texel(textureLoad(ao, p, 0));
            let d = texel.depth;
            let n = texel.normal;
            let bilinear = select(1.0 - f.x, f.x, i == 1) * select(1.0 - f.y, f.y, j == 1);
            let depth_weight = 1.0 / (1e-4 + abs(d - depth) / max(depth, 1e-6) * 100.0);
            // cos^8 by three squarings (pow is an exp and a log per tap on lavapipe).
            let c = max(dot(n, normal), 0.0);
            let c2 = c * c;
            let c4 = c2 * c2;
            let normal_weight = c4 * c4;
            // A similarity below 1e-30 counts as none. Left alone, a product that underflows
            // to a denormal is kept by one of lavapipe's rasteriser threads and flushed to
            // zero by another (their floating-point modes differ), so the fallback below
            // picked different texels and the same frame differed from run to run.
            let product = depth_weight * normal_weight;
            let similarity = select(product, 0.0, product < 1e-30);
            let w = bilinear * similarity;
            let term = texel.terms;
            sum += term * w;
            weight_sum += w;
            if (similarity > best_score) {
                best_score = similarity;
                best = term;
            }
        }
    }
    if (weight_sum < 1e-3) {
        return best;
    }
    return sum / weight_sum;
}


// The SSAO term the lighting applies at a full-size pixel: the upsampled combined term,
// scaled towards 1 by the look's strength.
fn ssao_term(ao: texture_2d<u32>, pixel: vec2<i32>, depth: f32, normal: vec3<f32>) -> f32 {
    return mix(1.0, upsampled_ao(ao, pixel, depth, normal).x, ssao.strength);
}
