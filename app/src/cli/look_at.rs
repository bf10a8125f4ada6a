//! `lookdev look-at --scene S --volumes FILE --eye X,Y,Z [--look FILE] [--json]`: what the
//! look volumes do at a camera position: each volume's influence there (with its priority,
//! weight and shape) and the blended look's parameters that differ from the global look;
//! with `--json`, one object `{"volumes": [...], "look": {path: value, ...}}` holding every
//! parameter, for scripts and for checking a game runtime's blend against lookdev's.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use glam::Vec3;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::ParamValue;
use serde_json::{Value, json};

use crate::volumes::{self, LookVolume, Shape, VolumeSet};

#[derive(Args, Debug)]
pub struct LookAtArgs {
    /// The scene the volumes are placed in (game, story or a glTF path): it must be the
    /// volumes file's own.
    #[arg(long)]
    pub scene: String,
    /// The look volumes (.volumes.ron).
    #[arg(long)]
    pub volumes: PathBuf,
    /// The camera position X,Y,Z in metres.
    #[arg(long, value_parser = super::parse_vec3, allow_hyphen_values = true)]
    pub eye: Vec3,
    /// The global look (.look.ron; default: the defaults).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// A parameter's value as JSON.
fn value_json(value: &ParamValue) -> Value {
    match value {
        ParamValue::Float(v) => json!(v),
        ParamValue::Float3(v) => json!(v),
        ParamValue::UInt(v) => json!(v),
        ParamValue::Bool(v) => json!(v),
        ParamValue::Choice(name) => json!(name),
    }
}

fn shape_json(shape: &Shape) -> Value {
    match shape {
        Shape::Box { center, half_extents_m, rotation } => {
            json!({"kind": "box", "center": center, "half_extents_m": half_extents_m, "rotation": rotation})
        }
        Shape::Sphere { center, radius_m } => json!({"kind": "sphere", "center": center, "radius_m": radius_m}),
    }
}

fn volume_json(volume: &LookVolume, eye: Vec3) -> Value {
    json!({
        "name": volume.name,
        "influence": volume.influence(eye),
        "priority": volume.priority,
        "weight": volume.weight,
        "blend_distance_m": volume.blend_distance_m,
        "shape": shape_json(&volume.shape),
    })
}

/// The report as one JSON object: every volume, and every parameter of the blended look.
pub fn report_json(set: &VolumeSet, global: &LookSettings, eye: Vec3) -> Value {
    let blended = volumes::blend(global, &set.volumes, eye);
    let look: serde_json::Map<String, Value> = LookSettings::params()
        .iter()
        .filter_map(|p| Some((p.path.to_string(), value_json(&blended.get(p.path)?))))
        .collect();
    json!({
        "eye": eye.to_array(),
        "volumes": set.volumes.iter().map(|v| volume_json(v, eye)).collect::<Vec<_>>(),
        "look": look,
    })
}

/// The report as text: a line per volume, then the parameters the blend changed.
pub fn report_text(set: &VolumeSet, global: &LookSettings, eye: Vec3) -> String {
    let mut out = format!("at {:.3}, {:.3}, {:.3} m:\n", eye.x, eye.y, eye.z);
    for v in volumes::apply_order(&set.volumes) {
        let kind = match v.shape {
            Shape::Box { .. } => "box",
            Shape::Sphere { .. } => "sphere",
        };
        out.push_str(&format!(
            "  {:<20} influence {:.3}  (priority {}, weight {:.2}, {kind}, blend {} m, {} override(s))\n",
            v.name,
            v.influence(eye),
            v.priority,
            v.weight,
            v.blend_distance_m,
            v.overrides.len()
        ));
    }
    let blended = volumes::blend(global, &set.volumes, eye);
    let diffs = global.diff(&blended);
    if diffs.is_empty() {
        out.push_str("the look here is the global look\n");
    } else {
        out.push_str("the look here differs from the global look in:\n");
        for d in diffs {
            out.push_str(&format!("  {} = {} (global {})\n", d.param.path, d.theirs, d.mine));
        }
    }
    out
}

pub fn look_at(args: &LookAtArgs) -> Result<()> {
    let loaded = VolumeSet::read(&args.volumes)?;
    for w in &loaded.warnings {
        eprintln!("lookdev: warning: {w}");
    }
    let set = loaded.value;
    if !set.scene.is_empty() && set.scene != args.scene {
        bail!(
            "{} places its volumes in the scene \"{}\", not \"{}\": volumes belong to one scene's space",
            args.volumes.display(),
            set.scene,
            args.scene
        );
    }
    let global = super::load_look(args.look.as_deref())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report_json(&set, &global, args.eye))?);
    } else {
        print!("{}", report_text(&set, &global, args.eye));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_holds_every_volume_and_every_parameter_blended() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../presets/story.volumes.ron");
        let set = VolumeSet::read(&path).unwrap().value;
        let eye = Vec3::new(2.8, 2.3, 2.8);
        let report = report_json(&set, &LookSettings::default(), eye);
        let volumes = report["volumes"].as_array().unwrap();
        assert_eq!(volumes.len(), 2);
        assert_eq!(volumes[1]["name"], "cold doorway");
        assert!((volumes[1]["influence"].as_f64().unwrap() - 0.9).abs() < 1e-6, "inside, at its weight");
        assert_eq!(volumes[0]["shape"]["kind"], "box");
        let look = report["look"].as_object().unwrap();
        assert_eq!(look.len(), LookSettings::params().len(), "every parameter");
        let temperature = look["grading.temperature"].as_f64().unwrap();
        assert!((temperature - (-35.0 * 0.9)).abs() < 1e-4, "{temperature}");
        let text = report_text(&set, &LookSettings::default(), eye);
        assert!(text.contains("cold doorway") && text.contains("grading.temperature = -31.5"), "{text}");
    }
}
