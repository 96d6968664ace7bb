//! Solver parameters as a user sets them (SI units), their validation, and the per-frame
//! substep plan derived from them.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which GPU sort builds the neighbour structure each substep.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SortMethod {
    /// Atomic histogram, multi-level exclusive scan, scatter: O(n) work.
    #[default]
    Counting,
    /// Bitonic merge sort of (key, index) pairs: O(n log² n) work, no atomics.
    Bitonic,
}

impl SortMethod {
    pub fn name(self) -> &'static str {
        match self {
            SortMethod::Counting => "counting",
            SortMethod::Bitonic => "bitonic",
        }
    }
}

impl std::str::FromStr for SortMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "counting" => Ok(SortMethod::Counting),
            "bitonic" => Ok(SortMethod::Bitonic),
            other => Err(format!(
                "unknown sort method \"{other}\": use \"counting\" or \"bitonic\""
            )),
        }
    }
}

/// Everything the solver lets a user tune. Defaults give water at tank scale (particle
/// spacing 2 cm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Gravitational acceleration, m/s².
    pub gravity: [f32; 3],
    /// SPH smoothing radius `h`, m (also the hash-grid cell size).
    pub smoothing_radius: f32,
    /// Rest density ρ0, kg/m³.
    pub rest_density: f32,
    /// Pressure stiffness `k` in `P = k(ρ − ρ0)`, m²/s² (the squared speed of sound).
    pub stiffness: f32,
    /// Fraction of the stiffness that acts below rest density, 0..1: how hard under-dense
    /// fluid pulls together. 1 is the symmetric `P = k(ρ − ρ0)` of Clavet et al.; water at
    /// tank scale has almost no tension, so the default is small.
    pub tension: f32,
    /// Near-pressure stiffness in `P_near = k_near·max(ρ_near − ρ_near,0, 0)`, m²/s², where
    /// `ρ_near,0` is the near-density of the particles' rest lattice.
    pub near_stiffness: f32,
    /// XSPH velocity-smoothing rate, 1/s: each substep blends `rate·dt` of the neighbours'
    /// mean velocity difference into a particle's velocity.
    pub viscosity: f32,
    /// Fraction of the normal velocity kept (and reversed) when a particle hits a wall.
    pub damping: f32,
    /// Fewest substeps per frame; the CFL condition may ask for more.
    pub substeps: u32,
    /// Simulated seconds per wall-clock second.
    pub time_scale: f32,
    /// Speed clamp, m/s.
    pub max_speed: f32,
    /// Courant number for `dt ≤ cfl · h / (√k + max_speed)`.
    pub cfl: f32,
    /// Reach of the push/pull tool around the point under the finger, m.
    pub interaction_radius: f32,
    /// Acceleration the push/pull tool gives fluid at its centre, m/s²; it falls off
    /// linearly to zero at the radius.
    pub interaction_strength: f32,
    pub sort: SortMethod,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            gravity: [0.0, -9.81, 0.0],
            smoothing_radius: 0.04,
            rest_density: 1000.0,
            stiffness: 400.0,
            tension: 0.05,
            near_stiffness: 10.0,
            viscosity: 2.0,
            damping: 0.3,
            substeps: 4,
            time_scale: 1.0,
            max_speed: 6.0,
            cfl: 0.4,
            interaction_radius: 0.12,
            interaction_strength: 60.0,
            sort: SortMethod::Counting,
        }
    }
}

/// Most substeps one frame may run; past it simulated time runs slower than wall time.
pub const MAX_SUBSTEPS: u32 = 64;
/// Longest frame the solver integrates at once, s: a stalled tab must not make one huge step.
pub const MAX_FRAME_SECONDS: f32 = 1.0 / 15.0;

/// A parameter that was refused, with the reason in words.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: &'static str,
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Valid range and unit of one numeric parameter, for validation and for UIs.
#[derive(Clone, Copy, Debug)]
pub struct Range {
    pub name: &'static str,
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
}

pub const GRAVITY_RANGE: Range = range("gravity", -100.0, 100.0, "m/s²");
pub const RANGES: [Range; 13] = [
    range("smoothing_radius", 1e-3, 10.0, "m"),
    range("rest_density", 1.0, 1e5, "kg/m³"),
    range("stiffness", 0.0, 1e6, "m²/s²"),
    range("tension", 0.0, 1.0, ""),
    range("near_stiffness", 0.0, 1e6, "m²/s²"),
    range("viscosity", 0.0, 1e3, "1/s"),
    range("damping", 0.0, 1.0, ""),
    range("substeps", 1.0, MAX_SUBSTEPS as f64, ""),
    range("time_scale", 0.0, 10.0, ""),
    range("max_speed", 0.01, 1e3, "m/s"),
    range("cfl", 0.05, 1.0, ""),
    range("interaction_radius", 0.005, 10.0, "m"),
    range("interaction_strength", 0.0, 1000.0, "m/s²"),
];

const fn range(name: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        name,
        min,
        max,
        unit,
    }
}

/// The range of a named scalar parameter.
pub fn range_of(name: &str) -> Option<Range> {
    RANGES.iter().copied().find(|r| r.name == name)
}

fn check(r: Range, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError {
            name: r.name,
            message: format!("must be a finite number, got {value}"),
        });
    }
    if value < r.min || value > r.max {
        let unit = if r.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", r.unit)
        };
        return Err(ParamError {
            name: r.name,
            message: format!(
                "{value}{unit} is outside the valid range {}..={}{unit}",
                r.min, r.max
            ),
        });
    }
    Ok(())
}

impl Params {
    /// The named scalar parameters with their current values, in [`RANGES`] order.
    pub fn scalars(&self) -> [(Range, f64); 13] {
        let v = [
            self.smoothing_radius as f64,
            self.rest_density as f64,
            self.stiffness as f64,
            self.tension as f64,
            self.near_stiffness as f64,
            self.viscosity as f64,
            self.damping as f64,
            self.substeps as f64,
            self.time_scale as f64,
            self.max_speed as f64,
            self.cfl as f64,
            self.interaction_radius as f64,
            self.interaction_strength as f64,
        ];
        std::array::from_fn(|i| (RANGES[i], v[i]))
    }

    /// Refuses NaN, infinities and values outside each parameter's range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for g in self.gravity {
            check(GRAVITY_RANGE, g as f64)?;
        }
        for (r, v) in self.scalars() {
            check(r, v)?;
        }
        Ok(())
    }

    /// Sets one scalar parameter by name after checking it; the others stay as they were.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let r = match name {
            "gravity_x" | "gravity_y" | "gravity_z" => GRAVITY_RANGE,
            _ => range_of(name).ok_or_else(|| ParamError {
                name: "parameter",
                message: format!("unknown parameter \"{name}\""),
            })?,
        };
        check(r, value)?;
        let f = value as f32;
        match name {
            "gravity_x" => self.gravity[0] = f,
            "gravity_y" => self.gravity[1] = f,
            "gravity_z" => self.gravity[2] = f,
            "smoothing_radius" => self.smoothing_radius = f,
            "rest_density" => self.rest_density = f,
            "stiffness" => self.stiffness = f,
            "tension" => self.tension = f,
            "near_stiffness" => self.near_stiffness = f,
            "viscosity" => self.viscosity = f,
            "damping" => self.damping = f,
            "substeps" => self.substeps = value.round() as u32,
            "time_scale" => self.time_scale = f,
            "max_speed" => self.max_speed = f,
            "cfl" => self.cfl = f,
            "interaction_radius" => self.interaction_radius = f,
            "interaction_strength" => self.interaction_strength = f,
            _ => unreachable!("every ranged name is matched above"),
        }
        Ok(())
    }

    /// Largest stable substep: acoustic CFL with the speed clamp as the flow-speed bound, and
    /// the force criterion `0.25·√(h/a)` for the larger of gravity and the push/pull tool.
    pub fn max_dt(&self) -> f32 {
        let h = self.smoothing_radius;
        let acoustic = self.cfl * h / (self.stiffness.sqrt() + self.max_speed);
        let g = glam::Vec3::from(self.gravity)
            .length()
            .max(self.interaction_strength);
        let force = if g > 0.0 {
            0.25 * (h / g).sqrt()
        } else {
            f32::INFINITY
        };
        acoustic.min(force)
    }

    /// How one frame of `frame_seconds` wall time is split into substeps.
    pub fn plan(&self, frame_seconds: f32) -> StepPlan {
        let wall = if frame_seconds.is_finite() {
            frame_seconds.clamp(0.0, MAX_FRAME_SECONDS)
        } else {
            0.0
        };
        let sim = wall * self.time_scale;
        let max_dt = self.max_dt();
        let wanted = (sim / max_dt).ceil().max(1.0);
        let substeps = (wanted as u32).clamp(self.substeps.max(1), MAX_SUBSTEPS);
        let dt = (sim / substeps as f32).min(max_dt);
        StepPlan {
            substeps,
            dt,
            slowed: dt * (substeps as f32) < sim * 0.999,
        }
    }
}

/// The substeps one frame runs and the dt of each.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepPlan {
    pub substeps: u32,
    /// Seconds of simulated time per substep.
    pub dt: f32,
    /// True when [`MAX_SUBSTEPS`] was not enough and simulated time runs slower than asked.
    pub slowed: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        Params::default().validate().unwrap();
    }

    #[test]
    fn set_refuses_unknown_and_out_of_range() {
        let mut p = Params::default();
        let e = p.set("viscosityy", 1.0).unwrap_err();
        assert!(e.message.contains("unknown parameter"));
        let e = p.set("damping", 2.0).unwrap_err();
        assert!(e.to_string().contains("damping"), "{e}");
        assert!(p.set("stiffness", f64::NAN).is_err());
        p.set("stiffness", 900.0).unwrap();
        assert_eq!(p.stiffness, 900.0);
        assert_eq!(
            p,
            Params {
                stiffness: 900.0,
                ..Params::default()
            }
        );
    }

    #[test]
    fn plan_respects_cfl_and_caps() {
        let p = Params::default();
        let plan = p.plan(1.0 / 60.0);
        assert!(plan.dt <= p.max_dt());
        assert!((plan.dt * plan.substeps as f32 - 1.0 / 60.0).abs() < 1e-6);
        assert!(!plan.slowed);
        let stiff = Params {
            stiffness: 1e6,
            ..Params::default()
        };
        let plan = stiff.plan(1.0 / 60.0);
        assert_eq!(plan.substeps, MAX_SUBSTEPS);
        assert!(plan.slowed);
        assert_eq!(p.plan(f32::NAN).dt, 0.0);
        assert!(p.plan(10.0).dt * p.plan(10.0).substeps as f32 <= MAX_FRAME_SECONDS + 1e-6);
    }
}
