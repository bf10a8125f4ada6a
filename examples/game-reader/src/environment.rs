//! A look's environment (format version 5): its source, the HDRI's path, rotation,
//! intensity and background, and the diffuse irradiance as nine spherical-harmonic
//! coefficients, evaluated here as docs/game-export.md specifies (`--irradiance X,Y,Z`).

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// `Flat`, `Sky` or `Hdri`.
    pub source: String,
    /// `Hdri`: the panorama, relative to the export file's folder.
    pub file: Option<String>,
    /// Already applied to `irradiance_sh`.
    pub rotation_deg: f32,
    pub intensity_ev: f32,
    /// `2^intensity_ev`, not applied to `irradiance_sh`.
    pub intensity_multiplier: f32,
    pub background: String,
    pub background_blur: f32,
    /// `Sky`: the sun the sky was computed for.
    pub sky_sun_direction: Option<[f32; 3]>,
    /// `Sky` and `Hdri`: the irradiance's coefficients, in the order of [`basis`].
    pub irradiance_sh: Option<[[f32; 3]; 9]>,
}

/// The nine real spherical harmonics of bands 0-2 at unit direction `(x, y, z)`, in the
/// export's order.
pub fn basis([x, y, z]: [f32; 3]) -> [f32; 9] {
    [
        0.282095,
        0.488603 * y,
        0.488603 * z,
        0.488603 * x,
        1.092548 * x * y,
        1.092548 * y * z,
        0.315392 * (3.0 * z * z - 1.0),
        1.092548 * x * z,
        0.546274 * (x * x - y * y),
    ]
}

impl Environment {
    /// The irradiance at world-space unit normal `n`, the intensity applied:
    /// `intensity_multiplier × Σ c_k Y_k(n)`. None for a flat environment.
    pub fn irradiance(&self, n: [f32; 3]) -> Option<[f32; 3]> {
        let c = self.irradiance_sh.as_ref()?;
        let mut e = [0f32; 3];
        for (k, y) in basis(n).iter().enumerate() {
            for (channel, sum) in e.iter_mut().enumerate() {
                *sum += c[k][channel] * y;
            }
        }
        Some(e.map(|v| v * self.intensity_multiplier))
    }

    /// One line for the summary.
    pub fn summary(&self) -> String {
        let mut line = format!("environment: {}", self.source);
        if let Some(file) = &self.file {
            line += &format!(" \"{file}\"");
        }
        if self.source != "Flat" {
            line += &format!(
                ", rotation {} deg, intensity {:+} EV (x{:.4}), background {}",
                self.rotation_deg, self.intensity_ev, self.intensity_multiplier, self.background
            );
            if self.background == "Blurred" {
                line += &format!(" at roughness {}", self.background_blur);
            }
        }
        if let Some(sun) = self.sky_sun_direction {
            line += &format!(", sun towards {}", crate::fmt3(sun));
        }
        if let Some(up) = self.irradiance([0.0, 1.0, 0.0]) {
            let down = self.irradiance([0.0, -1.0, 0.0]).unwrap_or_default();
            line += &format!(", irradiance up {} down {}", crate::fmt3(up), crate::fmt3(down));
        }
        line
    }
}

/// `X,Y,Z` as a unit normal (None: not three numbers, or zero).
pub fn parse_normal(text: &str) -> Option<[f32; 3]> {
    let parts: Vec<f32> = text.split(',').map(|p| p.trim().parse().ok()).collect::<Option<_>>()?;
    let [x, y, z] = parts[..] else { return None };
    let length = (x * x + y * y + z * z).sqrt();
    (length.is_finite() && length > 0.0).then(|| [x / length, y / length, z / length])
}

/// `--irradiance X,Y,Z`: the look's irradiance at that normal and what a white Lambertian
/// surface reflects there (`E / π`).
pub fn irradiance_at(environment: Option<&Environment>, n: [f32; 3]) -> Result<String, String> {
    let env = environment.ok_or("the export's look has no environment (format version 5)")?;
    let e = env.irradiance(n).ok_or_else(|| {
        format!("the environment is {}: no irradiance coefficients (the look's ambient_rgb lights it)", env.source)
    })?;
    Ok(format!(
        "irradiance at {}: {} (linear RGB); a white Lambertian surface reflects {}\n",
        crate::fmt3(n),
        crate::fmt3(e),
        crate::fmt3(e.map(|v| v / std::f32::consts::PI))
    ))
}
