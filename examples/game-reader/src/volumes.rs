//! The look volumes of a version-4 export, blended at a camera position exactly as lookdev
//! does (docs/game-export.md, "Look volumes"): a volume's influence is `weight × f`, `f` = 1
//! inside its shape and `1 - d / blend_distance_m` at a distance `d` outside it (0 beyond);
//! in the file's order, each volume moves every parameter it overrides to
//! `v × (1 - i) + v_volume × i` (colours per channel), or switches it to the volume's value
//! at `i ≥ 0.5` (switches, whole numbers, choices).
//!
//! `--check-blend FILE` compares this blend with lookdev's own at the positions a check file
//! lists (`presets/exports/story-volumes.blend-check.ron`).

use std::collections::BTreeMap;

use serde::Deserialize;

/// A parameter's value: a number, a whole number, a colour, a switch or a choice's name.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum Value {
    Number(f32),
    Whole(u32),
    Color([f32; 3]),
    Switch(bool),
    Choice(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    Box { center: [f32; 3], half_extents_m: [f32; 3], rotation: [f32; 4] },
    Sphere { center: [f32; 3], radius_m: f32 },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Volume {
    pub name: String,
    pub shape: Shape,
    pub blend_distance_m: f32,
    pub weight: f32,
    #[allow(dead_code)]
    pub priority: i32,
    pub overrides: BTreeMap<String, Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Volumes {
    pub scene: String,
    pub global: BTreeMap<String, Value>,
    pub volumes: Vec<Volume>,
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn length(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `v` turned by the inverse of the unit quaternion `q` (x, y, z, w): a world vector in the
/// box's own axes.
fn inverse_rotate(q: [f32; 4], v: [f32; 3]) -> [f32; 3] {
    let (x, y, z, w) = (-q[0], -q[1], -q[2], q[3]);
    // t = 2 (q.xyz × v); v' = v + w t + q.xyz × t
    let t = [2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])];
    [
        v[0] + w * t[0] + (y * t[2] - z * t[1]),
        v[1] + w * t[1] + (z * t[0] - x * t[2]),
        v[2] + w * t[2] + (x * t[1] - y * t[0]),
    ]
}

impl Shape {
    /// The distance from `p` to the shape, metres (0 inside).
    pub fn distance_m(&self, p: [f32; 3]) -> f32 {
        match self {
            Shape::Box { center, half_extents_m, rotation } => {
                let local = inverse_rotate(*rotation, sub(p, *center));
                let outside = [0, 1, 2].map(|i| (local[i].abs() - half_extents_m[i]).max(0.0));
                length(outside)
            }
            Shape::Sphere { center, radius_m } => (length(sub(p, *center)) - radius_m).max(0.0),
        }
    }
}

impl Volume {
    pub fn influence(&self, p: [f32; 3]) -> f32 {
        let d = self.shape.distance_m(p);
        let f = if d <= 0.0 {
            1.0
        } else if self.blend_distance_m > 0.0 {
            (1.0 - d / self.blend_distance_m).max(0.0)
        } else {
            0.0
        };
        self.weight.clamp(0.0, 1.0) * f
    }
}

fn lerp(c: f32, t: f32, f: f32) -> f32 {
    c * (1.0 - f) + t * f
}

fn mix(current: &Value, target: &Value, i: f32) -> Value {
    match (current, target) {
        (Value::Number(c), Value::Number(t)) => Value::Number(lerp(*c, *t, i)),
        (Value::Color(c), Value::Color(t)) => Value::Color([0, 1, 2].map(|k| lerp(c[k], t[k], i))),
        _ if i >= 0.5 => target.clone(),
        _ => current.clone(),
    }
}

impl Volumes {
    /// Every parameter of the look at camera position `p`.
    pub fn blend(&self, p: [f32; 3]) -> BTreeMap<String, Value> {
        let mut look = self.global.clone();
        for volume in &self.volumes {
            let i = volume.influence(p);
            if i <= 0.0 {
                continue;
            }
            for (path, target) in &volume.overrides {
                if let Some(current) = look.get_mut(path) {
                    *current = mix(current, target, i);
                }
            }
        }
        look
    }
}

/// A check file: lookdev's blended look at camera positions.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlendCheck {
    pub samples: Vec<BlendSample>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlendSample {
    pub eye: [f32; 3],
    pub look: BTreeMap<String, Value>,
}

/// How far apart two values are (a number's or a colour channel's difference; 0 or infinity
/// for the others).
fn difference(a: &Value, b: &Value) -> f32 {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => (x - y).abs(),
        (Value::Color(x), Value::Color(y)) => (0..3).map(|k| (x[k] - y[k]).abs()).fold(0.0, f32::max),
        _ if a == b => 0.0,
        _ => f32::INFINITY,
    }
}

/// This reader's blend against lookdev's at every position of `check`: the largest
/// difference of any field, or the first position where they differ by more than `tolerance`.
pub fn check_blend(volumes: &Volumes, check: &BlendCheck, tolerance: f32) -> Result<String, String> {
    let mut worst = 0.0f32;
    for sample in &check.samples {
        let ours = volumes.blend(sample.eye);
        for (path, theirs) in &sample.look {
            let mine = ours.get(path).ok_or_else(|| format!("the export has no parameter {path}"))?;
            let d = difference(mine, theirs);
            if d > tolerance {
                return Err(format!("at {:?}, {path} is {mine:?} here and {theirs:?} in lookdev", sample.eye));
            }
            worst = worst.max(d);
        }
    }
    Ok(format!("{} positions agree with lookdev's blend (largest difference {worst:e})\n", check.samples.len()))
}
