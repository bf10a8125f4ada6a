// dof_shared.wgsl — the DoF uniform block, the circle of confusion and the helpers shared
// by the DoF passes (dof.wgsl) and the debug views (debug_view.wgsl), so that the `coc`,
// `dof-levels`, `coc-blurred` and `depth-blurred` views show exactly what the composite uses. The CPU reference is
// renderer/src/reference/dof.rs (`effective_coc`, `BEHIND_TOLERANCE`).

// passes/dof.rs `DofUniform`.
struct Dof {
    // The far field: DofAmount, the focal depth, and the ranges beyond it (m).
    far_amount: f32,
    focal_depth_m: f32,
    no_blur_range_m: f32,
    max_blur_range_m: f32,
    // The near field: its amount (0 with the near field off) and ranges before the focus (m).
    near_amount: f32,
    near_no_blur_range_m: f32,
    near_max_blur_range_m: f32,
    _pad0: f32,
    // Gaussian standard deviations in texels of the target each runs on: level 1 (half
    // size), level 2, level 3 and the CoC and depth maps (quarter size).
    level1_sigma_texels: f32,
    level2_sigma_texels: f32,
    level3_sigma_texels: f32,
    _pad1: f32,
};

// reference/dof.rs `far_coc` / `near_coc` / `coc`, signed: negative in the near field. Each
// module that includes this file declares its `dof: Dof` uniform.
fn signed_coc(depth: f32) -> f32 {
    let far_ramp = max(dof.max_blur_range_m - dof.no_blur_range_m, 1e-4);
    let far = saturate(dof.far_amount * max(0.0, depth - dof.focal_depth_m - dof.no_blur_range_m) / far_ramp);
    let near_ramp = max(dof.near_max_blur_range_m - dof.near_no_blur_range_m, 1e-4);
    let near = saturate(dof.near_amount * max(0.0, dof.focal_depth_m - depth - dof.near_no_blur_range_m) / near_ramp);
    return select(far, -near, near > far);
}

// reference/dof.rs BEHIND_TOLERANCE.
const DOF_BEHIND_TOLERANCE: f32 = 0.002;

// A reduced-size target (`ratio` times smaller per side) read at a full-size pixel with
// bilinear weights (by hand: 32-bit float targets are not filterable). Texel centres of the
// reduced target sit at full-size position (i + 0.5) * ratio; edges clamp.
fn dof_bilinear(t: texture_2d<f32>, pixel: vec2<i32>, ratio: f32) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(t));
    let pos = (vec2<f32>(pixel) + 0.5) / ratio - 0.5;
    let base = vec2<i32>(floor(pos));
    let f = pos - floor(pos);
    let p00 = clamp(base, vec2<i32>(0), size - 1);
    let p11 = clamp(base + vec2<i32>(1), vec2<i32>(0), size - 1);
    let a = textureLoad(t, p00, 0);
    let b = textureLoad(t, vec2<i32>(p11.x, p00.y), 0);
    let c = textureLoad(t, vec2<i32>(p00.x, p11.y), 0);
    let d = textureLoad(t, p11, 0);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

// The talk's depth-ordering test: behind its neighbourhood (their average depth is closer)
// the pixel accepts the blurred CoC map's halo, never becoming sharper than its own CoC;
// otherwise it keeps its own CoC. Returns (effective CoC, 1 when it took the blurred map).
fn dof_effective_coc(own_coc: f32, depth: f32, blurred_coc: f32, blurred_depth: f32) -> vec2<f32> {
    if (blurred_depth < depth * (1.0 - DOF_BEHIND_TOLERANCE)) {
        return vec2<f32>(max(own_coc, blurred_coc), 1.0);
    }
    return vec2<f32>(own_coc, 0.0);
}
