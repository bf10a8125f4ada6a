// light_falloff.wgsl — how much of a local light reaches a surface point, for the light
// volumes (lights.wgsl), the forward path (forward.wgsl) and the transparencies' local
// lights (transparent.wgsl): KHR_lights_punctual's range window and inverse square
// (`distance_attenuation`), times, for a spot light, the smooth edge of its cone, times the
// look's local light intensity.

// A local light as the falloff reads it, in view space.
struct LocalLight {
    position_view: vec3<f32>,
    range_m: f32,
    // A spot light's unit axis and the cosines of its cone's angles (unread for a point light).
    direction_view: vec3<f32>,
    cos_outer: f32,
    cos_inner: f32,
    is_spot: bool,
};

struct LightReach {
    // false: the point lies outside the light's range or cone (the caller skips it), and the
    // members below are not set.
    inside: bool,
    // The distance to the light and the unit vector towards it.
    distance: f32,
    l: vec3<f32>,
    // What multiplies the light's colour.
    falloff: f32,
};

fn light_reach(light: LocalLight, p: vec3<f32>) -> LightReach {
    var r: LightReach;
    let to_light = light.position_view - p;
    r.distance = length(to_light);
    if (r.distance >= light.range_m) {
        r.inside = false;
        return r;
    }
    r.l = to_light / max(r.distance, 1e-6);
    var cone = 1.0;
    if (light.is_spot) {
        let cos_angle = dot(-r.l, light.direction_view);
        if (cos_angle <= light.cos_outer) {
            r.inside = false;
            return r;
        }
        let t = clamp((cos_angle - light.cos_outer) / max(light.cos_inner - light.cos_outer, 1e-4), 0.0, 1.0);
        cone = t * t;
    }
    r.inside = true;
    r.falloff = distance_attenuation(r.distance, light.range_m) * cone * frame.local_light_intensity;
    return r;
}
