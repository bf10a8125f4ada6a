//! Keyframe interpolation: pure functions of time, shared by the editor, the command line
//! and the game export.
//!
//! A key's interpolation says how the curve leaves it, up to the next key:
//! - `Constant` holds the key's value (a hold key);
//! - `Linear` goes straight to the next value;
//! - `Smooth` is a cubic Hermite segment whose tangents are automatic and clamped
//!   (Fritsch–Carlson): a key that is a local extremum gets a flat tangent, and every other
//!   tangent is limited to three times the slopes on either side, so a segment is monotonic
//!   and the curve never overshoots its keys (a focal depth never goes negative, an FOV never
//!   leaves the range of its keys). Explicit tangents, where a key has them, are used as they
//!   are;
//! - `EaseInOut` starts and ends the segment with zero slope (smoothstep).
//!
//! Before the first key the curve holds the first value, after the last key the last value.
//! Orientations interpolate on the unit sphere: `Linear` and `EaseInOut` slerp along the
//! shorter arc, `Smooth` uses a quaternion spline (squad) through the keys, and `Constant`
//! holds; the result is always a unit quaternion.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// How the curve leaves a key.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Interpolation {
    /// Hold the value until the next key.
    Constant,
    /// A straight line to the next key.
    Linear,
    /// Cubic Hermite with clamped automatic tangents (no overshoot).
    #[default]
    Smooth,
    /// Zero slope at both ends of the segment.
    EaseInOut,
}

impl Interpolation {
    pub const ALL: [Interpolation; 4] =
        [Interpolation::Constant, Interpolation::Linear, Interpolation::Smooth, Interpolation::EaseInOut];

    pub fn label(self) -> &'static str {
        match self {
            Interpolation::Constant => "Constant (hold)",
            Interpolation::Linear => "Linear",
            Interpolation::Smooth => "Smooth (clamped)",
            Interpolation::EaseInOut => "Ease in/out",
        }
    }
}

/// One key of a scalar curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScalarKey {
    pub time_s: f32,
    pub value: f32,
    #[serde(default)]
    pub interpolation: Interpolation,
    /// Explicit (in, out) slopes in value units per second for `Smooth`; None: automatic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangents: Option<(f32, f32)>,
}

impl ScalarKey {
    pub fn new(time_s: f32, value: f32, interpolation: Interpolation) -> ScalarKey {
        ScalarKey { time_s, value, interpolation, tangents: None }
    }
}

/// The automatic clamped tangent (value per second) at key `i` of `(time, value)` points
/// sorted by time.
pub fn auto_tangent(points: &[(f32, f32)], i: usize) -> f32 {
    let n = points.len();
    if n < 2 {
        return 0.0;
    }
    let slope = |a: usize, b: usize| {
        let dt = points[b].0 - points[a].0;
        if dt.abs() < 1e-9 { 0.0 } else { (points[b].1 - points[a].1) / dt }
    };
    if i == 0 || i == n - 1 {
        // Ends: flat, so the first and last keys are never overshot either.
        return 0.0;
    }
    let (d0, d1) = (slope(i - 1, i), slope(i, i + 1));
    if d0 * d1 <= 0.0 {
        // A local extremum (or a flat side): flat tangent.
        return 0.0;
    }
    let (h0, h1) = (points[i].0 - points[i - 1].0, points[i + 1].0 - points[i].0);
    // The slope of the line through both neighbours, then clamped (Fritsch–Carlson).
    let m = (d0 * h1 + d1 * h0) / (h0 + h1).max(1e-9);
    let limit = 3.0 * d0.abs().min(d1.abs());
    m.signum() * m.abs().min(limit)
}

/// The value at `t` of a cubic Hermite segment from `(t0, v0)` with slope `m0` to
/// `(t1, v1)` with slope `m1` (slopes per second).
pub fn hermite(t0: f32, v0: f32, m0: f32, t1: f32, v1: f32, m1: f32, t: f32) -> f32 {
    let h = t1 - t0;
    if h <= 0.0 {
        return v1;
    }
    let u = ((t - t0) / h).clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = u3 - 2.0 * u2 + u;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = u3 - u2;
    h00 * v0 + h10 * h * m0 + h01 * v1 + h11 * h * m1
}

/// The slope (value per second) of segment `i` (from `keys[i]` to `keys[i + 1]`) at the
/// fraction `u` of it.
pub fn segment_slope(keys: &[ScalarKey], i: usize, u: f32) -> f32 {
    let (k0, k1) = (&keys[i], &keys[i + 1]);
    let h = (k1.time_s - k0.time_s).max(1e-9);
    let dv = k1.value - k0.value;
    match k0.interpolation {
        Interpolation::Constant => 0.0,
        Interpolation::Linear => dv / h,
        Interpolation::EaseInOut => dv * 6.0 * u * (1.0 - u) / h,
        Interpolation::Smooth => {
            let (_, m0) = key_tangents(keys, i);
            let (m1, _) = key_tangents(keys, i + 1);
            let (u2, u) = (u * u, u);
            ((6.0 * u2 - 6.0 * u) * k0.value
                + (3.0 * u2 - 4.0 * u + 1.0) * h * m0
                + (-6.0 * u2 + 6.0 * u) * k1.value
                + (3.0 * u2 - 2.0 * u) * h * m1)
                / h
        }
    }
}

/// The segment `t` falls in: Err(value) before the first or after the last key (the
/// curve holds there), Ok(i) for `keys[i].time <= t < keys[i + 1].time`.
fn segment<K>(keys: &[K], time: impl Fn(&K) -> f32, t: f32) -> Result<usize, usize> {
    match keys.len() {
        0 => Err(0),
        1 => Err(0),
        n if t <= time(&keys[0]) => {
            let _ = n;
            Err(0)
        }
        n if t >= time(&keys[n - 1]) => Err(n - 1),
        n => {
            let i = keys.partition_point(|k| time(k) <= t).saturating_sub(1);
            Ok(i.min(n - 2))
        }
    }
}

/// Smoothstep: 0 at 0, 1 at 1, zero slope at both.
fn ease(u: f32) -> f32 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// The value of a scalar curve at `t` (keys sorted by time). None when there are no keys.
pub fn sample_scalar(keys: &[ScalarKey], t: f32) -> Option<f32> {
    let i = match segment(keys, |k| k.time_s, t) {
        Err(i) => return keys.get(i).map(|k| k.value),
        Ok(i) => i,
    };
    let (k0, k1) = (&keys[i], &keys[i + 1]);
    let h = k1.time_s - k0.time_s;
    let u = if h > 0.0 { (t - k0.time_s) / h } else { 1.0 };
    Some(match k0.interpolation {
        Interpolation::Constant => k0.value,
        Interpolation::Linear => k0.value + (k1.value - k0.value) * u,
        Interpolation::EaseInOut => k0.value + (k1.value - k0.value) * ease(u),
        Interpolation::Smooth => {
            let points: Vec<(f32, f32)> = keys.iter().map(|k| (k.time_s, k.value)).collect();
            let m0 = k0.tangents.map(|(_, out)| out).unwrap_or_else(|| auto_tangent(&points, i));
            let m1 = k1.tangents.map(|(inn, _)| inn).unwrap_or_else(|| auto_tangent(&points, i + 1));
            hermite(k0.time_s, k0.value, m0, k1.time_s, k1.value, m1, t)
        }
    })
}

/// The slopes (in, out) a key has on the curve: explicit, or automatic for `Smooth`.
pub fn key_tangents(keys: &[ScalarKey], i: usize) -> (f32, f32) {
    if let Some(t) = keys[i].tangents {
        return t;
    }
    let points: Vec<(f32, f32)> = keys.iter().map(|k| (k.time_s, k.value)).collect();
    let m = auto_tangent(&points, i);
    (m, m)
}

/// A unit quaternion's logarithm (a pure quaternion as a vector: angle/2 times the axis).
fn quat_log(q: Quat) -> Vec3 {
    let v = Vec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-7 {
        return Vec3::ZERO;
    }
    v / s * s.atan2(q.w)
}

/// The exponential of a pure quaternion given as a vector.
fn quat_exp(v: Vec3) -> Quat {
    let a = v.length();
    if a < 1e-7 {
        return Quat::IDENTITY;
    }
    let s = a.sin() / a;
    Quat::from_xyzw(v.x * s, v.y * s, v.z * s, a.cos()).normalize()
}

/// `q` or `-q`, whichever is on the same side as `reference` (the shorter arc).
pub fn same_hemisphere(q: Quat, reference: Quat) -> Quat {
    if q.dot(reference) < 0.0 { -q } else { q }
}

/// Slerp along the shorter arc.
pub fn slerp_short(a: Quat, b: Quat, u: f32) -> Quat {
    a.slerp(same_hemisphere(b, a), u).normalize()
}

/// Squad's inner control point at key `i` of sign-continuous unit quaternions.
fn squad_control(qs: &[Quat], i: usize) -> Quat {
    if i == 0 || i + 1 >= qs.len() {
        return qs[i];
    }
    let qi = qs[i];
    let inv = qi.inverse();
    let a = quat_log((inv * same_hemisphere(qs[i + 1], qi)).normalize());
    let b = quat_log((inv * same_hemisphere(qs[i - 1], qi)).normalize());
    (qi * quat_exp(-(a + b) * 0.25)).normalize()
}

/// Makes each quaternion lie on the same side as the one before it (so that interpolating
/// between stored keys takes the shorter arc), normalising each.
pub fn make_sign_continuous(qs: &mut [Quat]) {
    for i in 0..qs.len() {
        qs[i] = qs[i].normalize();
        if i > 0 {
            qs[i] = same_hemisphere(qs[i], qs[i - 1]);
        }
    }
}

/// The orientation at `t` of keys `(time, orientation, interpolation)` sorted by time.
pub fn sample_orientation(keys: &[(f32, Quat, Interpolation)], t: f32) -> Option<Quat> {
    let i = match segment(keys, |k| k.0, t) {
        Err(i) => return keys.get(i).map(|k| k.1.normalize()),
        Ok(i) => i,
    };
    let (t0, q0, interp) = keys[i];
    let (t1, q1, _) = keys[i + 1];
    let h = t1 - t0;
    let u = if h > 0.0 { ((t - t0) / h).clamp(0.0, 1.0) } else { 1.0 };
    Some(match interp {
        Interpolation::Constant => q0.normalize(),
        Interpolation::Linear => slerp_short(q0, q1, u),
        Interpolation::EaseInOut => slerp_short(q0, q1, ease(u)),
        Interpolation::Smooth => {
            let mut qs: Vec<Quat> = keys.iter().map(|k| k.1).collect();
            make_sign_continuous(&mut qs);
            let (a, b) = (qs[i], qs[i + 1]);
            let (sa, sb) = (squad_control(&qs, i), squad_control(&qs, i + 1));
            let outer = slerp_short(a, b, u);
            let inner = slerp_short(sa, same_hemisphere(sb, sa), u);
            slerp_short(outer, same_hemisphere(inner, outer), 2.0 * u * (1.0 - u))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn keys_strategy() -> impl Strategy<Value = Vec<ScalarKey>> {
        prop::collection::vec((0.05f32..3.0, -100.0f32..100.0, 0usize..4), 2..8).prop_map(|raw| {
            let mut t = 0.0;
            raw.into_iter()
                .map(|(dt, v, i)| {
                    t += dt;
                    ScalarKey::new(t, v, Interpolation::ALL[i])
                })
                .collect()
        })
    }

    proptest! {
        #[test]
        fn passes_through_every_key(keys in keys_strategy()) {
            for k in &keys {
                let v = sample_scalar(&keys, k.time_s).unwrap();
                prop_assert!((v - k.value).abs() <= 1e-3 * (1.0 + k.value.abs()), "{} vs {}", v, k.value);
            }
        }

        #[test]
        fn segments_behave_as_their_interpolation_says(keys in keys_strategy(), u in 0.0f32..1.0) {
            for w in keys.windows(2) {
                let (k0, k1) = (w[0], w[1]);
                let t = k0.time_s + (k1.time_s - k0.time_s) * u;
                let v = sample_scalar(&keys, t).unwrap();
                let (lo, hi) = (k0.value.min(k1.value), k0.value.max(k1.value));
                let tol = 1e-3 * (1.0 + lo.abs().max(hi.abs()));
                match k0.interpolation {
                    Interpolation::Constant => prop_assert_eq!(v, k0.value),
                    Interpolation::Linear => {
                        let expected = k0.value + (k1.value - k0.value) * u;
                        prop_assert!((v - expected).abs() <= tol, "linear is affine: {} vs {}", v, expected);
                    }
                    // Smooth and ease never leave the range of the two keys around them.
                    _ => prop_assert!(v >= lo - tol && v <= hi + tol, "{} outside [{}, {}]", v, lo, hi),
                }
            }
        }

        #[test]
        fn smooth_is_c1_at_keys(raw in prop::collection::vec((0.1f32..3.0, -50.0f32..50.0), 3..8), u in 0.0f32..1.0) {
            let mut t = 0.0;
            let keys: Vec<ScalarKey> = raw.into_iter().map(|(dt, v)| { t += dt; ScalarKey::new(t, v, Interpolation::Smooth) }).collect();
            for i in 1..keys.len() - 1 {
                // The slope arriving at key i equals the slope leaving it.
                let left = segment_slope(&keys, i - 1, 1.0);
                let right = segment_slope(&keys, i, 0.0);
                prop_assert!((left - right).abs() <= 1e-3 * (1.0 + left.abs()), "slopes {} and {} at key {}", left, right, i);
            }
            // And the analytic slope is the curve's: a finite difference inside a segment agrees.
            let (k0, k1) = (keys[0], keys[1]);
            let h = k1.time_s - k0.time_s;
            let tm = k0.time_s + h * (0.1 + 0.8 * u);
            let e = h * 1e-3;
            let fd = (sample_scalar(&keys, tm + e).unwrap() - sample_scalar(&keys, tm - e).unwrap()) / (2.0 * e);
            let an = segment_slope(&keys, 0, (tm - k0.time_s) / h);
            prop_assert!((fd - an).abs() <= 0.02 * (1.0 + an.abs()) + 0.05, "finite difference {} vs slope {}", fd, an);
        }

        #[test]
        fn outside_the_keys_the_ends_hold(keys in keys_strategy(), dt in 0.01f32..100.0) {
            let first = keys.first().unwrap();
            let last = keys.last().unwrap();
            prop_assert_eq!(sample_scalar(&keys, first.time_s - dt).unwrap(), first.value);
            prop_assert_eq!(sample_scalar(&keys, last.time_s + dt).unwrap(), last.value);
        }

        #[test]
        fn quaternions_stay_unit_take_the_short_arc_and_ignore_sign(
            raw in prop::collection::vec((0.1f32..2.0, -1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0, any::<bool>(), 0usize..4), 2..6),
            u in 0.0f32..1.0,
        ) {
            let mut t = 0.0;
            let mut keys = Vec::new();
            for (dt, x, y, z, w, flip, i) in raw {
                t += dt;
                let q = Quat::from_xyzw(x, y, z, w + 1.5).normalize();
                keys.push((t, if flip { -q } else { q }, Interpolation::ALL[i]));
            }
            let flipped: Vec<_> = keys.iter().map(|&(t, q, i)| (t, -q, i)).collect();
            for w in 0..keys.len() - 1 {
                let (t0, q0, _) = keys[w];
                let (t1, q1, _) = keys[w + 1];
                let t = t0 + (t1 - t0) * u;
                let q = sample_orientation(&keys, t).unwrap();
                prop_assert!((q.length() - 1.0).abs() < 1e-4);
                // Same camera for q and -q keys.
                let qf = sample_orientation(&flipped, t).unwrap();
                prop_assert!(q.dot(qf).abs() > 0.9999, "q and -q keys differ: {:?} {:?}", q, qf);
                // Short arc: never farther from both ends than the arc between them. A smooth
                // (squad) segment is C1 through its neighbours, so it may bulge out by up to
                // half the larger neighbouring arc; the slerp segments must stay on the arc.
                let arc = q0.angle_between(q1);
                let neighbour_arc = |a: usize, b: usize| match (keys.get(a), keys.get(b)) {
                    (Some(ka), Some(kb)) => ka.1.angle_between(kb.1),
                    _ => 0.0,
                };
                let bulge = if keys[w].2 == Interpolation::Smooth {
                    0.5 * neighbour_arc(w.wrapping_sub(1), w).max(neighbour_arc(w + 1, w + 2))
                } else {
                    0.0
                };
                let from_ends = q.angle_between(q0).min(q.angle_between(q1));
                prop_assert!(from_ends <= arc + bulge + 1e-3, "left the short arc: {} > {} + {}", from_ends, arc, bulge);
            }
        }
    }

    #[test]
    fn a_focal_depth_pull_never_goes_negative() {
        // A rack focus from 0.5 m to 12 m and back to a near 0.2 m: the automatic tangents
        // must not dip below the nearest key.
        let keys = [
            ScalarKey::new(0.0, 0.5, Interpolation::Smooth),
            ScalarKey::new(1.0, 12.0, Interpolation::Smooth),
            ScalarKey::new(1.2, 0.2, Interpolation::Smooth),
            ScalarKey::new(4.0, 0.3, Interpolation::Smooth),
        ];
        for i in 0..=400 {
            let v = sample_scalar(&keys, i as f32 * 0.01).unwrap();
            assert!(v >= 0.2 - 1e-4, "{v} at {}", i as f32 * 0.01);
        }
    }

    #[test]
    fn a_half_turn_and_a_bit_goes_the_short_way() {
        let a = Quat::from_rotation_y(0.0);
        let b = Quat::from_rotation_y(200f32.to_radians());
        let keys = [(0.0, a, Interpolation::Linear), (1.0, b, Interpolation::Linear)];
        let mid = sample_orientation(&keys, 0.5).unwrap();
        // The short way from 0° to 200° is backwards through -80°.
        let (axis, angle) = mid.to_axis_angle();
        let signed = angle * axis.y.signum();
        assert!(
            (signed.to_degrees() + 80.0).abs() < 0.5 || (signed.to_degrees() - 280.0).abs() < 0.5,
            "{}",
            signed.to_degrees()
        );
    }
}
