//! Playing an export back, as a runtime would: a shot's camera and keyed values at a shot
//! time (its keys evaluated as `docs/game-export.md` says, or its baked samples interpolated),
//! and a sequence at a sequence time: first the cut whose `start_s <= t < end_s`, then that
//! cut's own shot at `in_s + (t - start_s)`. Each cut has its own keys or samples, so a time
//! just before a cut samples the old cut's curves only and a time on it the new cut's: the
//! camera and the look switch at once, and nothing blends across a cut.

use std::collections::BTreeMap;

use super::{Animation, CameraKey, Cut, GameExport, Sample, Sequence, Shot, fmt3};

/// A quaternion (x, y, z, w).
type Quat = [f32; 4];

/// The camera and keyed values at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub position: [f32; 3],
    pub orientation: Quat,
    pub fov_y_deg: f32,
    pub values: BTreeMap<String, f32>,
}

/// The cut of `sequence` at sequence time `time_s` and the shot time it shows there; None
/// outside the sequence.
pub fn cut_at(sequence: &Sequence, time_s: f32) -> Option<(&Cut, f32)> {
    let cut = sequence.cuts.iter().find(|c| c.start_s <= time_s && time_s < c.end_s)?;
    Some((cut, cut.in_s + (time_s - cut.start_s)))
}

/// `--at SECONDS`: the export played back at that time, one line each for where it is, the
/// camera, the look and the keyed values.
pub fn played_at(e: &GameExport, time_s: f32) -> Result<String, String> {
    let (shot, shot_time_s, look, place) = match (e.sequences.first(), e.shots.first()) {
        (Some(sequence), _) => {
            let (cut, shot_time_s) = cut_at(sequence, time_s).ok_or_else(|| {
                format!("{time_s} s is outside the sequence \"{}\" (0 to {} s)", sequence.name, sequence.duration_s)
            })?;
            let index = sequence.cuts.iter().position(|c| std::ptr::eq(c, cut)).unwrap_or(0);
            let place = format!("cut {index} ({}) at shot time {shot_time_s} s", cut.shot_file);
            (&cut.shot, shot_time_s, &cut.look, place)
        }
        (None, Some(shot)) => (shot, time_s, &e.look, format!("shot time {time_s} s")),
        (None, None) => return Err("--at plays a shot or a sequence, and this export holds a look only".to_string()),
    };
    let pose = shot_at(shot, shot_time_s);
    let q = pose.orientation;
    let values: Vec<String> = pose.values.iter().map(|(path, v)| format!("{path} = {v:.4}")).collect();
    Ok(format!(
        "at {time_s} s: {place}\ncamera: position {}, orientation ({:.4}, {:.4}, {:.4}, {:.4}), fov {:.3} deg\nlook: tone mapping {} at {:+} EV\nvalues: {}\n",
        fmt3(pose.position),
        q[0],
        q[1],
        q[2],
        q[3],
        pose.fov_y_deg,
        look.tonemap.operator,
        look.tonemap.exposure_ev,
        values.join(", ")
    ))
}

/// The shot at shot time `time_s`.
pub fn shot_at(shot: &Shot, time_s: f32) -> Pose {
    match &shot.animation {
        Animation::Keys { camera, tracks } => Pose {
            position: [0, 1, 2].map(|a| {
                scalar(camera, time_s, |k| (k.time_s, k.position[a], k.position_in_slope[a], k.position_out_slope[a]))
            }),
            orientation: orientation(camera, time_s),
            fov_y_deg: scalar(camera, time_s, |k| (k.time_s, k.fov_y_deg, k.fov_in_slope, k.fov_out_slope)),
            values: tracks
                .iter()
                .map(|t| {
                    let keys: Vec<_> = t
                        .keys
                        .iter()
                        .map(|k| (k.time_s, k.value, k.interpolation.as_str(), k.in_slope, k.out_slope))
                        .collect();
                    (t.path.clone(), evaluate(&keys, time_s).clamp(t.min, t.max))
                })
                .collect(),
        },
        Animation::Baked { samples, .. } => baked(samples, time_s),
    }
}

/// A camera key's scalar curve (`field` gives its time, value, in and out slope) at `t`.
fn scalar(keys: &[CameraKey], t: f32, field: impl Fn(&CameraKey) -> (f32, f32, f32, f32)) -> f32 {
    let keys: Vec<_> = keys
        .iter()
        .map(|k| {
            let (time_s, value, in_slope, out_slope) = field(k);
            (time_s, value, k.interpolation.as_str(), in_slope, out_slope)
        })
        .collect();
    evaluate(&keys, t)
}

/// The segment of the sorted `times` holding `t` and where in it `t` is (0 to 1); Err with
/// the key to hold outside them.
fn segment(times: &[f32], t: f32) -> Result<(usize, f32), usize> {
    let last = times.len() - 1;
    if last == 0 || t <= times[0] {
        return Err(0);
    }
    if t >= times[last] {
        return Err(last);
    }
    let i = times.iter().rposition(|&k| k <= t).unwrap_or(0);
    Ok((i, (t - times[i]) / (times[i + 1] - times[i])))
}

fn smoothstep(u: f32) -> f32 {
    u * u * (3.0 - 2.0 * u)
}

/// A curve of keys (time, value, interpolation, in slope, out slope) at `t`.
fn evaluate(keys: &[(f32, f32, &str, f32, f32)], t: f32) -> f32 {
    let times: Vec<f32> = keys.iter().map(|k| k.0).collect();
    let (i, u) = match segment(&times, t) {
        Err(i) => return keys[i].1,
        Ok(found) => found,
    };
    let ((t0, v0, interpolation, _, m0), (t1, v1, _, m1, _)) = (keys[i], keys[i + 1]);
    let h = t1 - t0;
    match interpolation {
        "Constant" => v0,
        "Linear" => v0 + (v1 - v0) * u,
        "EaseInOut" => v0 + (v1 - v0) * smoothstep(u),
        _ => {
            let (u2, u3) = (u * u, u * u * u);
            (2.0 * u3 - 3.0 * u2 + 1.0) * v0
                + (u3 - 2.0 * u2 + u) * h * m0
                + (-2.0 * u3 + 3.0 * u2) * v1
                + (u3 - u2) * h * m1
        }
    }
}

/// The camera keys' orientation at `t`: slerp, or squad for `Smooth`.
fn orientation(keys: &[CameraKey], t: f32) -> Quat {
    let times: Vec<f32> = keys.iter().map(|k| k.time_s).collect();
    let qs: Vec<Quat> = keys.iter().map(|k| k.orientation).collect();
    let (i, u) = match segment(&times, t) {
        Err(i) => return qs[i],
        Ok(found) => found,
    };
    match keys[i].interpolation.as_str() {
        "Constant" => qs[i],
        "Linear" => slerp(qs[i], qs[i + 1], u),
        "EaseInOut" => slerp(qs[i], qs[i + 1], smoothstep(u)),
        _ => {
            let outer = slerp(qs[i], qs[i + 1], u);
            let inner = slerp(control(&qs, i), control(&qs, i + 1), u);
            slerp(outer, inner, 2.0 * u * (1.0 - u))
        }
    }
}

/// The baked samples at `t`: linear between the two around it, the orientation normalised
/// along the shorter arc; the end samples hold outside them.
fn baked(samples: &[Sample], t: f32) -> Pose {
    let pose = |s: &Sample| Pose {
        position: s.position,
        orientation: s.orientation,
        fov_y_deg: s.fov_y_deg,
        values: s.values.clone(),
    };
    let times: Vec<f32> = samples.iter().map(|s| s.time_s).collect();
    let (i, u) = match segment(&times, t) {
        Err(i) => return pose(&samples[i]),
        Ok(found) => found,
    };
    let (a, b) = (&samples[i], &samples[i + 1]);
    let lerp = |x: f32, y: f32| x + (y - x) * u;
    let b_q = if dot(a.orientation, b.orientation) < 0.0 { b.orientation.map(|c| -c) } else { b.orientation };
    Pose {
        position: [0, 1, 2].map(|k| lerp(a.position[k], b.position[k])),
        orientation: normalise([0, 1, 2, 3].map(|k| lerp(a.orientation[k], b_q[k]))),
        fov_y_deg: lerp(a.fov_y_deg, b.fov_y_deg),
        values: a.values.iter().map(|(path, &v)| (path.clone(), lerp(v, b.values[path]))).collect(),
    }
}

fn dot(a: Quat, b: Quat) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(q: Quat) -> Quat {
    let length = dot(q, q).sqrt();
    q.map(|c| c / length)
}

fn mul([ax, ay, az, aw]: Quat, [bx, by, bz, bw]: Quat) -> Quat {
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// The spherical interpolation from `a` to `b` along the shorter arc, normalised.
fn slerp(a: Quat, b: Quat, u: f32) -> Quat {
    let (b, cos) = if dot(a, b) < 0.0 { (b.map(|c| -c), -dot(a, b)) } else { (b, dot(a, b)) };
    if cos > 0.9995 {
        return normalise([0, 1, 2, 3].map(|k| a[k] + (b[k] - a[k]) * u));
    }
    let angle = cos.clamp(-1.0, 1.0).acos();
    let (wa, wb) = (((1.0 - u) * angle).sin() / angle.sin(), (u * angle).sin() / angle.sin());
    normalise([0, 1, 2, 3].map(|k| a[k] * wa + b[k] * wb))
}

fn log([x, y, z, w]: Quat) -> [f32; 3] {
    let length = (x * x + y * y + z * z).sqrt();
    if length < 1e-7 { [0.0; 3] } else { [x, y, z].map(|c| c / length * length.atan2(w)) }
}

fn exp(v: [f32; 3]) -> Quat {
    let angle = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if angle < 1e-7 {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let s = angle.sin() / angle;
    normalise([v[0] * s, v[1] * s, v[2] * s, angle.cos()])
}

/// Squad's control point at key `j`: the key itself at either end.
fn control(qs: &[Quat], j: usize) -> Quat {
    if j == 0 || j + 1 == qs.len() {
        return qs[j];
    }
    let [x, y, z, w] = qs[j];
    let inverse = [-x, -y, -z, w];
    let (next, previous) = (log(mul(inverse, qs[j + 1])), log(mul(inverse, qs[j - 1])));
    normalise(mul(qs[j], exp([0, 1, 2].map(|k| -(next[k] + previous[k]) / 4.0))))
}
