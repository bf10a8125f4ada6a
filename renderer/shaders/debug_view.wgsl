// debug_view.wgsl — the debug views that replace the output: G-buffer channels, the
// position-reconstruction error, the light-overlap heatmap with its legend, the sun's shadow
// term and the shadow map itself, the look volumes' shapes. `debug_display_fs` writes a picture for the sRGB output;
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

// The look volumes' shapes for the `volumes` view (volume_shapes.rs `VolumeShapesUniform`,
// whose module doc says what the view draws; its functions are the CPU reference).
struct VolumeShapeData {
    center: vec3<f32>,
    // 1 for a sphere (its radius in half_extents_m.x), 0 for a box.
    is_sphere: f32,
    half_extents_m: vec3<f32>,
    blend_distance_m: f32,
    // World to the box's local axes, a unit quaternion (xyzw).
    local_from_world: vec4<f32>,
    // The volume's colour, sRGB-encoded (rgb).
    color: vec4<f32>,
};

const MAX_VOLUME_SHAPES: u32 = 16u;

struct VolumeShapes {
    // How many of `shapes` are set; a band pixel's colour strength at falloff 1.
    count: u32,
    band_strength: f32,
    _pad0: u32,
    _pad1: u32,
    shapes: array<VolumeShapeData, MAX_VOLUME_SHAPES>,
};

@group(2) @binding(9) var<uniform> volumes: VolumeShapes;

// VIEW_* ids: generated from `DebugView::ALL` (views.rs `wgsl_view_ids`), prepended by shader.rs.

// The view this pipeline draws. passes/debug_view.rs builds one pipeline per view with its
// id here, so only that view's case of the switches below is compiled (a software
// rasteriser runs every case of a switch on a uniform); the general pipeline leaves it at
// VIEW_FROM_UNIFORM and `frame.debug_view` decides.
const VIEW_FROM_UNIFORM: u32 = 4294967295u;
override DEBUG_VIEW: u32 = VIEW_FROM_UNIFORM;

fn shown_view() -> u32 {
    if (DEBUG_VIEW == VIEW_FROM_UNIFORM) {
        return frame.debug_view;
    }
    return DEBUG_VIEW;
}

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

// World position of the surface at screen `uv` with linear `depth` (the position and
// volumes views).
fn world_from_depth(uv: vec2<f32>, depth: f32) -> vec3<f32> {
    return (frame.world_from_view * vec4<f32>(view_position_from_depth(uv, depth), 1.0)).xyz;
}

// `v` turned by the unit quaternion `q` (xyzw).
fn rotate_by(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// A volume's falloff at world position `p` (volume_shapes.rs `VolumeShape::falloff`): 1
// inside the shape, 1 - d / blend in its blend band, 0 beyond. Both shapes' distances are
// computed and one chosen by `select` (a software rasteriser would run both branches).
fn volume_falloff(shape: VolumeShapeData, p: vec3<f32>) -> f32 {
    let offset = p - shape.center;
    let local = rotate_by(shape.local_from_world, offset);
    let box_d = length(max(abs(local) - shape.half_extents_m, vec3<f32>(0.0)));
    let sphere_d = max(length(offset) - shape.half_extents_m.x, 0.0);
    let d = select(box_d, sphere_d, shape.is_sphere > 0.5);
    let blend = shape.blend_distance_m;
    let band = select(0.0, saturate(1.0 - d / max(blend, 1e-6)), blend > 0.0);
    return select(band, 1.0, d <= 0.0);
}

// The `volumes` view's raw values at world position `p` (volume_shapes.rs `shown_volume`):
// the shown volume's index (-1 none), its falloff, how many volumes reach `p`.
fn volumes_data(p: vec3<f32>) -> vec4<f32> {
    var shown = -1;
    var strength = 0.0;
    var reaching = 0u;
    let count = min(volumes.count, MAX_VOLUME_SHAPES);
    for (var i = 0u; i < count; i++) {
        let f = volume_falloff(volumes.shapes[i], p);
        // The largest falloff; the later volume on a tie.
        let wins = f > 0.0 && f >= strength;
        shown = select(shown, i32(i), wins);
        strength = select(strength, f, wins);
        reaching += select(0u, 1u, f > 0.0);
    }
    // Counted as integers: a float index could come out as -0 from one pipeline, +0 from another.
    return vec4<f32>(f32(shown), strength, f32(reaching), 1.0);
}

// Raw values of the view at a pixel.
fn view_data(pixel: vec2<i32>, uv: vec2<f32>) -> vec4<f32> {
    let id = shown_view();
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
            return vec4<f32>(world_from_depth(uv, depth), 1.0);
        }
        case VIEW_VOLUMES: {
            if (sky) { return vec4<f32>(-1.0, 0.0, 0.0, 1.0); }
            return volumes_data(world_from_depth(uv, depth));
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
    let t = clamp((count - 1.0) / max(budget - 2.0, 1.0), 0.0, 1.0);
    // The stops blue, cyan, green, yellow, orange, interpolated between the two around x.
    // Chosen by `select`, not by indexing a local array (a software rasteriser spills it to
    // memory and gathers from it per pixel) or by branches (it runs both sides).
    let s0 = vec3<f32>(0.05, 0.15, 0.9);
    let s1 = vec3<f32>(0.0, 0.8, 0.9);
    let s2 = vec3<f32>(0.1, 0.85, 0.2);
    let s3 = vec3<f32>(0.95, 0.95, 0.1);
    let s4 = vec3<f32>(1.0, 0.55, 0.0);
    let x = t * 4.0;
    let upper = select(mix(s3, s4, x - 3.0), mix(s2, s3, x - 2.0), x < 3.0);
    let lower = select(mix(s1, s2, x - 1.0), mix(s0, s1, x), x < 1.0);
    let ramp = select(upper, lower, x < 2.0);
    let over_budget = select(ramp, vec3<f32>(1.0, 0.0, 0.0), count >= budget - 0.5);
    return select(over_budget, vec3<f32>(0.0), count < 0.5);
}

// The `volumes` view's picture from its raw values (volume_shapes.rs steps 3 and 4), mixed
// in sRGB-encoded values so that a volume's hue survives the mix exactly: the lit picture
// (tone-mapped) as grey at half its brightness where no volume reaches; the shown volume's
// colour, shaded by that brightness (half to full), over it at full strength inside the
// shape and at `band_strength` x falloff in the band; black on sky.
fn volumes_picture(pixel: vec2<i32>, data: vec4<f32>) -> vec3<f32> {
    let sky = is_sky(textureLoad(gbuf_depth, pixel, 0).r);
    let lit = tonemap_graded(textureLoad(hdr_texture, pixel, 0).rgb);
    let brightness = saturate(linear_to_srgb(vec3<f32>(dot(lit, vec3<f32>(0.2126, 0.7152, 0.0722)))).x);
    let shown = i32(data.r);
    let hue = volumes.shapes[u32(max(shown, 0))].color.rgb * (0.5 + 0.5 * brightness);
    let strength = select(volumes.band_strength * data.g, 1.0, data.g >= 1.0);
    let mixed = mix(vec3<f32>(0.5 * brightness), hue, select(0.0, strength, shown >= 0));
    return select(srgb_to_linear(mixed), vec3<f32>(0.0), sky);
}

@fragment
fn debug_data_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    return view_data(vec2<i32>(in.position.xy), in.uv);
}

@fragment
fn debug_display_fs(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.position.xy);
    let data = view_data(pixel, in.uv);
    let id = shown_view();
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
            // Legend: budget + 1 cells along the bottom-left, 0 .. budget lights, framed in
            // white with white dividers. One palette lookup per pixel (the legend cell's
            // count inside the legend, else the pixel's) and no branches: a software
            // rasteriser would run both sides of each.
            let cell = 18.0;
            let p = in.position.xy;
            let bottom = frame.viewport.y - 8.0;
            let legend_width = cell * (budget + 1.0);
            let in_cells = p.y > bottom - cell && p.y < bottom && p.x > 8.0 && p.x < 8.0 + legend_width;
            let in_frame = p.y > bottom - cell - 2.0 && p.y < bottom + 2.0 && p.x > 6.0 && p.x < 10.0 + legend_width;
            let index = floor((p.x - 8.0) / cell);
            var heat = heat_color(select(data.r, index, in_cells), budget);
            // A focused light: its reach at full strength, everything else dimmed (a tenth in
            // linear light, about a third once sRGB-encoded).
            let dimmed = frame.heatmap_focus > 0.5 && data.g < 0.5 && !in_cells;
            heat = select(heat, heat * 0.1 + vec3<f32>(0.01), dimmed);
            let divider = in_cells && fract((p.x - 8.0) / cell) < 0.08;
            color = select(heat, vec3<f32>(1.0), divider || (in_frame && !in_cells));
        }
        case VIEW_SHADOW, VIEW_SHADOW_MAP, VIEW_OCCLUSION, VIEW_SSAO, VIEW_SSAO_RAW, VIEW_SSAO_WIDE, VIEW_SSAO_TIGHT, VIEW_SSAO_REFERENCE: {
            color = vec3<f32>(data.r);
        }
        case VIEW_POSITION: {
            color = srgb_to_linear(fract(data.xyz));
        }
        case VIEW_VOLUMES: {
            color = volumes_picture(pixel, data);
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
            // (Chosen by `select`, as in `heat_color`.)
            let s0 = vec3<f32>(0.25);
            let s1 = vec3<f32>(0.1, 0.35, 1.0);
            let s2 = vec3<f32>(0.1, 0.85, 0.2);
            let s3 = vec3<f32>(1.0, 0.15, 0.1);
            let p = clamp(data.r, 0.0, 3.0);
            let blend = select(select(mix(s2, s3, p - 2.0), mix(s1, s2, p - 1.0), p < 2.0), mix(s0, s1, p), p < 1.0);
            color = srgb_to_linear(blend);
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
