// debug_view.wgsl — the debug views that replace the output: G-buffer channels, the
// position-reconstruction error, the light-overlap heatmap with its legend, the sun's shadow
// term and the shadow map itself. `debug_display_fs` writes a picture for the sRGB output;
// `debug_data_fs` writes the view's raw values (metres, vectors, counts) to an RGBA32F target
// for EXR export and tests.

@group(2) @binding(0) var light_count: texture_2d<f32>;
@group(2) @binding(1) var hdr_texture: texture_2d<f32>;
@group(2) @binding(2) var hardware_depth: texture_depth_2d;
// AO-size texels before and after the blur (ao_texel.wgsl).
@group(2) @binding(3) var ao_raw: texture_2d<u32>;
@group(2) @binding(4) var ao_blurred: texture_2d<u32>;
@group(2) @binding(5) var ao_reference: texture_2d<f32>;
// Depth of field (passes/dof.rs): its uniform block (`signed_coc`, dof_shared.wgsl),
// quarter-size blurred CoC (r) + depth (g), and the image with depth of field.
@group(2) @binding(6) var<uniform> dof: Dof;
@group(2) @binding(7) var dof_blurred: texture_2d<f32>;
@group(2) @binding(8) var dof_hdr: texture_2d<f32>;

// VIEW_* ids: generated from `DebugView::ALL` (views.rs `wgsl_view_ids`), prepended by shader.rs.

fn dof_on() -> bool {
    return frame.dof_enabled > 0.5;
}

// The AO terms (combined, wide, tight) of an AO-size target at this output pixel (nearest
// texel).
fn reduced_ao(t: texture_2d<u32>, uv: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(textureDimensions(t));
    return ao_texel_terms(textureLoad(t, vec2<i32>(min(uv * size, size - 1.0)), 0));
}

fn blurred_ao(uv: vec2<f32>) -> vec3<f32> {
    if (frame.ao.enabled < 0.5) {
        return vec3<f32>(1.0);
    }
    if (frame.ao.unblurred > 0.5) {
        return reduced_ao(ao_raw, uv);
    }
    return reduced_ao(ao_blurred, uv);
}

// Raw values of the view at a pixel.
fn view_data(pixel: vec2<i32>, uv: vec2<f32>) -> vec4<f32> {
    let id = frame.debug_view;
    let depth = textureLoad(gbuf_depth, pixel, 0).r;
    let sky = is_sky(depth);
    switch id {
        case VIEW_DEPTH: {
            return vec4<f32>(depth, depth, depth, 1.0);
        }
        case VIEW_NORMALS: {
            if (sky) { return vec4<f32>(0.0, 0.0, 0.0, 0.0); }
            return vec4<f32>(normalize(textureLoad(gbuf_normal, pixel, 0).xyz), 1.0);
        }
        case VIEW_ALBEDO: {
            let encoded = textureLoad(gbuf_albedo, pixel, 0).rgb;
            return vec4<f32>(encoded * encoded, 1.0);
        }
        case VIEW_SPECULAR: {
            return textureLoad(gbuf_specular, pixel, 0);
        }
        case VIEW_POSITION_ERROR: {
            if (sky) { return vec4<f32>(0.0, 0.0, 0.0, 0.0); }
            let fast = view_position_from_depth(uv, depth);
            let z_ndc = textureLoad(hardware_depth, pixel, 0);
            let exact = view_position_from_hardware_depth(uv, z_ndc);
            let error = length(fast - exact);
            return vec4<f32>(error, error / max(depth, 1e-6), 0.0, 1.0);
        }
        case VIEW_HEATMAP: {
            // r: lights reaching the pixel; g: 1 where the focused light reaches it.
            let counts = textureLoad(light_count, pixel, 0).rg;
            return vec4<f32>(counts.r, counts.g, 0.0, 1.0);
        }
        case VIEW_EMISSIVE: {
            if (sky) { return vec4<f32>(0.0, 0.0, 0.0, 1.0); }
            return vec4<f32>(load_surface(pixel).emissive, 1.0);
        }
        case VIEW_OCCLUSION: {
            if (sky) { return vec4<f32>(1.0); }
            let o = load_surface(pixel).occlusion;
            return vec4<f32>(o, o, o, 1.0);
        }
        case VIEW_SHADOW: {
            if (sky) { return vec4<f32>(1.0); }
            let s = load_surface(pixel);
            let v = sun_visibility(s.view_position, s.normal);
            return vec4<f32>(v, v, v, 1.0);
        }
        case VIEW_TRANSLUCENT_SHADOW: {
            if (sky) { return vec4<f32>(1.0); }
            let s = load_surface(pixel);
            return vec4<f32>(sun_translucent(s.view_position, s.normal) * spot_translucent(s.view_position, s.normal), 1.0);
        }
        case VIEW_SHADOW_MAP: {
            let size = vec2<f32>(textureDimensions(sun_shadow_map));
            let d = textureLoad(sun_shadow_map, vec2<i32>(uv * size), 0);
            return vec4<f32>(d, d, d, 1.0);
        }
        case VIEW_POSITION: {
            if (sky) { return vec4<f32>(0.0); }
            let world = frame.world_from_view * vec4<f32>(view_position_from_depth(uv, depth), 1.0);
            return vec4<f32>(world.xyz, 1.0);
        }
        case VIEW_SSAO: {
            let ao = textureLoad(gbuf_albedo, pixel, 0).a;
            return vec4<f32>(ao, ao, ao, 1.0);
        }
        case VIEW_SSAO_RAW: {
            let ao = select(1.0, reduced_ao(ao_raw, uv).x, frame.ao.enabled > 0.5);
            return vec4<f32>(ao, ao, ao, 1.0);
        }
        case VIEW_SSAO_WIDE: {
            let ao = blurred_ao(uv).y;
            return vec4<f32>(ao, ao, ao, 1.0);
        }
        case VIEW_SSAO_TIGHT: {
            let ao = blurred_ao(uv).z;
            return vec4<f32>(ao, ao, ao, 1.0);
        }
        case VIEW_SSAO_REFERENCE: {
            let ao = textureLoad(ao_reference, pixel, 0).r;
            return vec4<f32>(ao, ao, ao, 1.0);
        }
        case VIEW_COC: {
            // Signed in alpha (negative in the near field) for the picture; rgb is |CoC|.
            let c = select(0.0, signed_coc(depth), dof_on());
            return vec4<f32>(abs(c), abs(c), abs(c), select(1.0, -1.0, c < 0.0));
        }
        case VIEW_COC_BLURRED: {
            let c = select(0.0, dof_bilinear(dof_blurred, pixel, 4.0).r, dof_on());
            return vec4<f32>(c, c, c, 1.0);
        }
        case VIEW_DEPTH_BLURRED: {
            let d = select(0.0, dof_bilinear(dof_blurred, pixel, 4.0).g, dof_on());
            return vec4<f32>(d, d, d, 1.0);
        }
        case VIEW_DOF_LEVELS: {
            if (!dof_on()) { return vec4<f32>(0.0, 0.0, 0.0, 1.0); }
            let own = abs(signed_coc(depth));
            let blurred = dof_bilinear(dof_blurred, pixel, 4.0);
            let e = dof_effective_coc(own, depth, blurred.r, blurred.g);
            let c = saturate(e.x);
            return vec4<f32>(c * 3.0, c, e.y, 1.0);
        }
        default: {
            // final, lighting: the scene-linear HDR radiance (after depth of field) before
            // exposure and tone mapping.
            if (dof_on()) {
                return vec4<f32>(textureLoad(dof_hdr, pixel, 0).rgb, 1.0);
            }
            return vec4<f32>(textureLoad(hdr_texture, pixel, 0).rgb, 1.0);
        }
    }
}

// Heatmap colours: 0 lights black, then blue, cyan, green, yellow, orange; red at or above budget.
fn heat_color(count: f32, budget: f32) -> vec3<f32> {
    if (count < 0.5) {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    if (count >= budget - 0.5) {
        return vec3<f32>(1.0, 0.0, 0.0);
    }
    let t = clamp((count - 1.0) / max(budget - 2.0, 1.0), 0.0, 1.0);
    let stops = array<vec3<f32>, 5>(
        vec3<f32>(0.05, 0.15, 0.9), vec3<f32>(0.0, 0.8, 0.9), vec3<f32>(0.1, 0.85, 0.2),
        vec3<f32>(0.95, 0.95, 0.1), vec3<f32>(1.0, 0.55, 0.0));
    let x = t * 4.0;
    let i = min(u32(x), 3u);
    return mix(stops[i], stops[i + 1u], x - f32(i));
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045));
}

@fragment
fn debug_data_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return view_data(vec2<i32>(in.position.xy), in.uv);
}

@fragment
fn debug_display_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let data = view_data(pixel, in.uv);
    let id = frame.debug_view;
    var color: vec3<f32>;
    switch id {
        case VIEW_DEPTH: {
            // Logarithmic from near (white) to far (black).
            let t = log(max(data.r, frame.projection.z) / frame.projection.z) / log(frame.projection.w / frame.projection.z);
            color = srgb_to_linear(vec3<f32>(1.0 - clamp(t, 0.0, 1.0)));
        }
        case VIEW_NORMALS: {
            color = srgb_to_linear(data.xyz * 0.5 + 0.5);
        }
        case VIEW_ALBEDO, VIEW_SPECULAR, VIEW_TRANSLUCENT_SHADOW: {
            color = data.rgb;
        }
        case VIEW_POSITION_ERROR: {
            // Black = exact; full red at 1 mm, yellow at 1 cm.
            let mm = data.r * 1000.0;
            color = vec3<f32>(clamp(mm, 0.0, 1.0), clamp((mm - 1.0) / 9.0, 0.0, 1.0), 0.0);
        }
        case VIEW_HEATMAP: {
            let budget = frame.heatmap_budget_lights;
            color = heat_color(data.r, budget);
            // A focused light: its reach at full strength, everything else dimmed (a tenth in
            // linear light, about a third once sRGB-encoded).
            if (frame.heatmap_focus > 0.5 && data.g < 0.5) {
                color = color * 0.1 + vec3<f32>(0.01);
            }
            // Legend: budget + 1 cells along the bottom-left, 0 .. budget lights.
            let cell = 18.0;
            let p = in.position.xy;
            let bottom = frame.viewport.y - 8.0;
            if (p.y > bottom - cell && p.y < bottom && p.x > 8.0 && p.x < 8.0 + cell * (budget + 1.0)) {
                let index = floor((p.x - 8.0) / cell);
                color = heat_color(index, budget);
                if (fract((p.x - 8.0) / cell) < 0.08) {
                    color = vec3<f32>(1.0);
                }
            } else if (p.y > bottom - cell - 2.0 && p.y < bottom + 2.0 && p.x > 6.0 && p.x < 10.0 + cell * (budget + 1.0)) {
                color = vec3<f32>(1.0);
            }
        }
        case VIEW_SHADOW, VIEW_SHADOW_MAP, VIEW_OCCLUSION, VIEW_SSAO, VIEW_SSAO_RAW, VIEW_SSAO_WIDE, VIEW_SSAO_TIGHT, VIEW_SSAO_REFERENCE: {
            color = vec3<f32>(data.r);
        }
        case VIEW_POSITION: {
            color = srgb_to_linear(fract(data.xyz));
        }
        case VIEW_COC: {
            // Far field orange, near field blue, brightness = CoC.
            let tint = select(vec3<f32>(1.0, 0.45, 0.08), vec3<f32>(0.15, 0.45, 1.0), data.a < 0.0);
            color = srgb_to_linear(tint * data.r);
        }
        case VIEW_COC_BLURRED: {
            color = srgb_to_linear(vec3<f32>(data.r));
        }
        case VIEW_DEPTH_BLURRED: {
            let t = log(max(data.r, frame.projection.z) / frame.projection.z) / log(frame.projection.w / frame.projection.z);
            color = srgb_to_linear(vec3<f32>(1.0 - clamp(t, 0.0, 1.0)));
        }
        case VIEW_DOF_LEVELS: {
            // Grey sharp -> blue level 1 -> green level 2 -> red level 3.
            let stops = array<vec3<f32>, 4>(vec3<f32>(0.25), vec3<f32>(0.1, 0.35, 1.0),
                                            vec3<f32>(0.1, 0.85, 0.2), vec3<f32>(1.0, 0.15, 0.1));
            let p = clamp(data.r, 0.0, 3.0);
            let i = min(u32(floor(p)), 2u);
            color = srgb_to_linear(mix(stops[i], stops[i + 1u], p - f32(i)));
            // Hatch the pixels that took the blurred CoC (behind their neighbourhood) where
            // it made them blurrier than their own CoC.
            let own = abs(signed_coc(textureLoad(gbuf_depth, pixel, 0).r));
            let hatch = ((pixel.x + pixel.y) & 7) < 2;
            if (data.b > 0.5 && data.g > own + 0.004 && hatch) {
                color = mix(color, vec3<f32>(1.0), 0.6);
            }
        }
        default: {
            color = data.rgb;
        }
    }
    return vec4<f32>(color, 1.0);
}
