//! The scene description: container, fluid bodies and parameters, in SI units. Versioned and
//! serde-backed, with a default for every field, so a scene file only names what it changes.

use crate::sim::{
    check_container, Aabb, InitialState, Params, SimError, MAX_COORDINATE, MAX_PARTICLES,
};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Scene format version this build writes; it reads this and every older one.
pub const SCENE_VERSION: u32 = 1;
/// Finest and coarsest particle spacing a scene may ask for, m.
pub const SPACING_RANGE: (f32, f32) = (1e-3, 1.0);

/// An axis-aligned box as written in scene files: `{"min": [x, y, z], "max": [x, y, z]}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    pub min: [f32; 3],
    pub max: [f32; 3],
}

impl BoxSpec {
    pub fn aabb(&self) -> Aabb {
        Aabb::new(Vec3::from(self.min), Vec3::from(self.max))
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    pub version: u32,
    pub name: String,
    /// The tank; particles never leave it.
    pub container: BoxSpec,
    /// Boxes filled with fluid on a cubic lattice at `spacing`.
    pub fluid: Vec<BoxSpec>,
    /// Particle spacing, m.
    pub spacing: f32,
    /// If set, the spacing is chosen so the fluid holds about this many particles, and the
    /// smoothing radius keeps its ratio to the spacing.
    pub particles: Option<u32>,
    pub params: Params,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            version: SCENE_VERSION,
            name: "untitled".into(),
            container: BoxSpec {
                min: [0.0; 3],
                max: [1.0, 1.0, 1.0],
            },
            fluid: Vec::new(),
            spacing: 0.02,
            particles: None,
            params: Params::default(),
        }
    }
}

fn fail(msg: impl Into<String>) -> SimError {
    SimError::State(msg.into())
}

impl Scene {
    /// Parses a scene from JSON, with the reason in words when it is malformed.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        serde_json::from_str(text).map_err(|e| fail(format!("the scene file is not valid: {e}")))
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// The fluid boxes clipped to the container, refusing non-finite or far-out coordinates.
    fn fluid_boxes(&self) -> Result<Vec<Aabb>, SimError> {
        let container = self.container.aabb();
        let mut out = Vec::new();
        for (i, b) in self.fluid.iter().enumerate() {
            let a = b.aabb();
            if !(a.min.is_finite() && a.max.is_finite())
                || a.min.abs().max_element() > MAX_COORDINATE
                || a.max.abs().max_element() > MAX_COORDINATE
            {
                return Err(fail(format!(
                    "fluid box {} must lie within ±{MAX_COORDINATE} m",
                    i + 1
                )));
            }
            let clipped = Aabb::new(a.min.max(container.min), a.max.min(container.max));
            if clipped.size().min_element() > 0.0 {
                out.push(clipped);
            }
        }
        Ok(out)
    }

    /// The particle spacing and parameters after applying `particles`.
    pub fn resolved(&self) -> Result<(f32, Params), SimError> {
        if self.version > SCENE_VERSION {
            return Err(fail(format!(
                "the scene is format version {}, newer than this build understands ({SCENE_VERSION})",
                self.version
            )));
        }
        let mut params = self.params.clone();
        let mut spacing = self.spacing;
        let (lo, hi) = SPACING_RANGE;
        if !(lo..=hi).contains(&spacing) {
            return Err(fail(format!(
                "particle spacing must be between {lo} m and {hi} m, got {spacing}"
            )));
        }
        if let Some(n) = self.particles {
            if n == 0 || n as usize > MAX_PARTICLES {
                return Err(fail(format!(
                    "particle count must be between 1 and {MAX_PARTICLES}, got {n}"
                )));
            }
            let volume: f32 = self.fluid_boxes()?.iter().map(Aabb::volume).sum();
            if volume <= 0.0 {
                return Err(fail("the scene has no fluid inside its container"));
            }
            let ratio = params.smoothing_radius / spacing;
            spacing = (volume / n as f32).cbrt().clamp(lo, hi);
            params.smoothing_radius = ratio * spacing;
        }
        Ok((spacing, params))
    }

    /// The particles and parameters a solver starts from.
    pub fn build(&self) -> Result<(InitialState, Params), SimError> {
        let (spacing, params) = self.resolved()?;
        let container = self.container.aabb();
        check_container(&container)?;
        let boxes = self.fluid_boxes()?;
        let cells = |b: &Aabb| (b.size() / spacing).floor().max(Vec3::ZERO);
        let estimate: f64 = boxes
            .iter()
            .map(|b| {
                let c = cells(b);
                f64::from(c.x) * f64::from(c.y) * f64::from(c.z)
            })
            .sum();
        if estimate > MAX_PARTICLES as f64 {
            return Err(SimError::TooManyParticles {
                requested: estimate as usize,
                max: MAX_PARTICLES,
            });
        }
        let mut positions = Vec::with_capacity(estimate as usize);
        for (k, b) in boxes.iter().enumerate() {
            let c = cells(b);
            let (nx, ny, nz) = (c.x as u32, c.y as u32, c.z as u32);
            for z in 0..nz {
                for y in 0..ny {
                    for x in 0..nx {
                        let lattice = Vec3::new(x as f32, y as f32, z as f32) + 0.5;
                        let p = b.min + lattice * spacing + jitter(positions.len()) * spacing;
                        if !boxes[..k].iter().any(|earlier| earlier.contains(p)) {
                            positions.push(p);
                        }
                    }
                }
            }
        }
        if positions.is_empty() {
            return Err(fail("the scene has no fluid inside its container"));
        }
        Ok((InitialState::at_rest(positions, container, spacing), params))
    }
}

/// A small deterministic offset that breaks the perfect lattice's symmetry, which would
/// otherwise collapse in unnaturally straight layers.
fn jitter(i: usize) -> Vec3 {
    let h = |seed: u32| {
        let mut x = (i as u32).wrapping_mul(0x9E37_79B9) ^ seed;
        x ^= x >> 16;
        x = x.wrapping_mul(0x85EB_CA6B);
        x ^= x >> 13;
        (x as f32 / u32::MAX as f32 - 0.5) * 0.02
    };
    Vec3::new(h(1), h(2), h(3))
}
