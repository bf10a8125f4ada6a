// lights.wgsl — the talk's "Applying Lighting": each light's shape is drawn over the
// G-buffer, depth-tested greater-equal against the read-only z-buffer, so a pixel is touched
// when its surface lies in front of the shape's far side; this stays correct with the camera
// inside the volume. Spot lights are cones (back faces only). Point lights are a polygon
// bounding the projection of their sphere, placed at the sphere's farthest depth
// (`point_light_vs`). The fragment rebuilds the surface from the G-buffer, rejects points
// outside the exact volume (range, cone angle), and adds the light's contribution to HDR
// plus 1 to the light-overlap count (both blended additively).

// gpu_scene.rs `LightInstance` (world space), one instance per light. The spot lights' and
// the point lights' are drawn by pipelines of their own (SPOT); `shadowed` and `is_spot`
// are not read here: the shadowed spot light has its own module (LIGHTS_SHADOWED).
struct LightInstance {
    @location(3) position: vec3<f32>,
    @location(4) range_m: f32,
    // Linear colour x intensity (cd).
    @location(5) color: vec3<f32>,
    @location(6) direction: vec3<f32>,
    @location(7) cos_outer: f32,
    @location(8) cos_inner: f32,
    @location(9) tan_outer: f32,
    @location(10) shadowed: f32,
    @location(11) is_spot: f32,
};

struct LightVaryings {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) light_view_position: vec3<f32>,
    @location(1) @interpolate(flat) range: f32,
    @location(2) @interpolate(flat) color: vec3<f32>,
    @location(3) @interpolate(flat) direction_view: vec3<f32>,
    @location(4) @interpolate(flat) cos_outer: f32,
    @location(5) @interpolate(flat) cos_inner: f32,
};

// Whether the pipeline draws spot lights (cones) or only point lights, whose pipeline has
// the cone's code compiled out (lavapipe would run it for every pixel).
override SPOT: bool = true;
// Whether the pipeline clamps depth instead of clipping at the far plane (the adapter's
// DEPTH_CLIP_CONTROL): without it a point light's polygon is held in front of the far plane.
override DEPTH_CLAMP: bool = true;

fn basis_from_direction(d: vec3<f32>) -> mat3x3<f32> {
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(d.y) > 0.9);
    let x = normalize(cross(helper, d));
    let y = cross(d, x);
    return mat3x3<f32>(x, y, d);
}

// The unit cone runs from its apex at the origin along +Z to a base of radius 1
// (circumscribed) at z = 1.
@vertex
fn spot_light_vs(@location(0) unit_position: vec3<f32>, light: LightInstance) -> LightVaryings {
    let range = light.range_m;
    let basis = basis_from_direction(light.direction);
    let radius = range * light.tan_outer;
    let local = vec3<f32>(unit_position.xy * radius, unit_position.z * range);
    let world = light.position + basis * local;
    var out: LightVaryings;
    out.position = frame.clip_from_world * vec4<f32>(world, 1.0);
    out.light_view_position = (frame.view_from_world * vec4<f32>(light.position, 1.0)).xyz;
    out.range = range;
    out.color = light.color;
    out.direction_view = normalize((frame.view_from_world * vec4<f32>(light.direction, 0.0)).xyz);
    out.cos_outer = light.cos_outer;
    out.cos_inner = light.cos_inner;
    return out;
}

// Sides of the polygon a point light is drawn as (lights.rs `POINT_LIGHT_SIDES`).
const POINT_LIGHT_SIDES: f32 = 12.0;

// How far the projection of a sphere (view-space `centre`, radius `r`, wholly in front of
// the eye) reaches in the image plane z = -1 along the unit direction `u`: the plane through
// the eye with normal (u, h) touches the sphere where |u . centre.xy - h d| = r sqrt(1 + h^2)
// (d = -centre.z); the larger root.
fn silhouette_support(centre: vec3<f32>, r: f32, u: vec2<f32>) -> f32 {
    let a = dot(u, centre.xy);
    let d = -centre.z;
    return (a * d + r * sqrt(max(a * a + d * d - r * r, 0.0))) / (d * d - r * r);
}

// Point lights as a polygon bounding the projection of the sphere of their range (vertex
// `corner.x` of POINT_LIGHT_SIDES; each vertex is where the polygon's sides along the
// silhouette's support lines at angles (k -+ 1/2) 2 pi / sides meet), at the depth of the
// sphere's farthest point. The greater-equal depth test then passes every surface in front
// of that point, so every surface within range gets its fragment, as with the back faces of
// a sphere mesh, and the fragment shader's range test keeps exactly those. Ten triangles per
// light where an icosphere takes 80, over 2 % more than the silhouette's area (a 12-gon
// around a circle) where the circumscribed icosphere's outline covers about 8 % more. A
// sphere that reaches the near plane (or the eye) gets a polygon over the whole screen.
// (frame.projection: the symmetric perspective every pass assumes.)
@vertex
fn point_light_vs(@location(0) corner: vec3<f32>, light: LightInstance) -> LightVaryings {
    let range = light.range_m;
    let centre = (frame.view_from_world * vec4<f32>(light.position, 1.0)).xyz;
    let r = range * 1.001;
    let d = -centre.z;
    let step = 6.2831853 / POINT_LIGHT_SIDES;
    let angle = corner.x * step;
    var ndc = 2.0 * vec2<f32>(cos(angle), sin(angle));
    if (d - r > frame.projection.z) {
        let u0 = vec2<f32>(cos(angle - 0.5 * step), sin(angle - 0.5 * step));
        let u1 = vec2<f32>(cos(angle + 0.5 * step), sin(angle + 0.5 * step));
        let h0 = silhouette_support(centre, r, u0);
        let h1 = silhouette_support(centre, r, u1);
        let image = vec2<f32>(h0 * u1.y - h1 * u0.y, u0.x * h1 - u1.x * h0) / sin(step);
        ndc = image / frame.projection.xy;
    }
    var far_depth = d + r;
    if (!DEPTH_CLAMP) {
        far_depth = min(far_depth, frame.projection.w * 0.99999);
    }
    let far_point = frame.clip_from_view * vec4<f32>(0.0, 0.0, -far_depth, 1.0);
    var out: LightVaryings;
    out.position = vec4<f32>(ndc * far_point.w, far_point.z, far_point.w);
    out.light_view_position = centre;
    out.range = range;
    out.color = light.color;
    // No cone: the point pipeline's fragment stage does not read these.
    out.direction_view = vec3<f32>(0.0, 0.0, -1.0);
    out.cos_outer = light.cos_outer;
    out.cos_inner = light.cos_inner;
    return out;
}

struct LightTargets {
    @location(0) color: vec4<f32>,
    // (1, 1), scaled by the blend constant: (overlap count, the focused light's reach).
    @location(1) count: vec2<f32>,
};

@fragment
fn light_fs(in: LightVaryings) -> LightTargets {
    let pixel = vec2<i32>(in.position.xy);
    let depth = textureLoad(gbuf_depth, pixel, 0).r;
    if (is_sky(depth)) {
        discard;
    }
    // Reject pixels outside the exact volume before reading the rest of the G-buffer.
    let view_position = view_position_from_depth(pixel_uv(pixel), depth);
    let light = LocalLight(in.light_view_position, in.range, in.direction_view, in.cos_outer, in.cos_inner, SPOT);
    let reach = light_reach(light, view_position);
    if (!reach.inside) {
        discard;
    }
    let l = reach.l;
    let distance = reach.distance;
    let s = load_surface(pixel);
    // The SSAO term with "ambient and lights" comes from the blend: HDR alpha (deferred_sun.wgsl)
    // scales this colour.
    var illuminance = in.color * reach.falloff;
    // Facing away from the light: `shade` is 0, no shadow lookup.
    if (dot(s.normal, l) > 0.0) {
        illuminance *= spot_light_shadow(s.view_position, s.normal, l, distance);
    }
    let v = normalize(-s.view_position);
    var out: LightTargets;
    out.color = vec4<f32>(shade(s.normal, v, l, illuminance, s.albedo, s.specular, s.gloss), 0.0);
    out.count = vec2<f32>(1.0, 1.0);
    return out;
}
