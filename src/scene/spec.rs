//! The scene description: container, fluid bodies, obstacles, parameters, camera and render
//! settings, in SI units. Versioned and serde-backed, with a default for every field, so a
//! scene file only names what it changes.

use super::error::SceneError;
use super::limits::SPACING;
use super::version::{upgrade, SCENE_VERSION};
use crate::render::colormap::Colormap;
use crate::render::method::RenderMode;
use crate::render::style::{
    format_colour, parse_colour, Filter, FluidStyle, ThicknessResolution, VolumeStyle,
};
use crate::render::Style;
use crate::settings::Toggle;
use crate::sim::emitter::Emitter;
use crate::sim::{
    check_container, check_obstacles, smoothing_range, Aabb, InitialState, MovingWall, Obstacle,
    Params, Setup, SimError, MAX_COORDINATE, MAX_PARTICLES,
};
use glam::Vec3;
use serde::{Deserialize, Serialize};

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

/// A ball of fluid: `{"centre": [x, y, z], "radius": r}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    pub centre: [f32; 3],
    pub radius: f32,
}

/// Where the camera looks from; see [`crate::render::camera::OrbitCamera`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub target: [f32; 3],
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

/// How the scene is drawn: the render settings (`render::style`) as a file writes them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSpec {
    /// The `render_mode` setting.
    pub mode: RenderMode,
    pub colormap: Colormap,
    pub speed_range: f32,
    pub filter: Filter,
    pub filter_radius: f32,
    pub filter_iterations: u32,
    pub anisotropy: Toggle,
    pub whitewater: Toggle,
    pub whitewater_budget: u32,
    /// The `thickness_resolution` setting as its scale: 0.25, 0.5 or 1.
    pub thickness_scale: f32,
    /// `#rrggbb`.
    pub water_colour: String,
    pub absorption: f32,
    pub volume_resolution: u32,
    pub iso_level: f32,
    pub march_steps: u32,
}

impl RenderSpec {
    /// The render setting each field is, in field order.
    pub const FIELDS: [(&'static str, &'static str); 15] = [
        ("mode", "render_mode"),
        ("colormap", "colormap"),
        ("speed_range", "speed_range"),
        ("filter", "filter"),
        ("filter_radius", "filter_radius"),
        ("filter_iterations", "filter_iterations"),
        ("anisotropy", "anisotropy"),
        ("whitewater", "whitewater"),
        ("whitewater_budget", "whitewater_budget"),
        ("thickness_scale", "thickness_resolution"),
        ("water_colour", "water_colour"),
        ("absorption", "absorption"),
        ("volume_resolution", "volume_resolution"),
        ("iso_level", "iso_level"),
        ("march_steps", "march_steps"),
    ];

    pub fn from_style(s: &Style) -> Self {
        let f = &s.fluid;
        Self {
            mode: s.mode,
            colormap: s.colormap,
            speed_range: s.speed_range,
            filter: f.filter,
            filter_radius: f.filter_radius,
            filter_iterations: f.filter_iterations,
            anisotropy: Toggle::of(f.anisotropic),
            whitewater: Toggle::of(f.whitewater),
            whitewater_budget: f.whitewater_budget,
            thickness_scale: f.thickness.scale(),
            water_colour: format_colour(f.water_colour),
            absorption: f.absorption,
            volume_resolution: s.volume.resolution,
            iso_level: s.volume.iso,
            march_steps: s.volume.max_steps,
        }
    }

    /// The style this describes, the debug view off and shadows as by default (how a
    /// device shows the water, not what the scene is); a colour that does not parse keeps the
    /// default.
    pub fn style(&self) -> Style {
        let default = Style::default();
        Style {
            mode: self.mode,
            colormap: self.colormap,
            speed_range: self.speed_range,
            fluid: FluidStyle {
                filter: self.filter,
                filter_radius: self.filter_radius,
                filter_iterations: self.filter_iterations,
                anisotropic: self.anisotropy.on(),
                whitewater: self.whitewater.on(),
                whitewater_budget: self.whitewater_budget,
                thickness: ThicknessResolution::nearest(f64::from(self.thickness_scale)),
                water_colour: parse_colour("water_colour", &self.water_colour)
                    .unwrap_or(default.fluid.water_colour),
                absorption: self.absorption,
                debug: default.fluid.debug,
            },
            volume: VolumeStyle {
                resolution: self.volume_resolution,
                iso: self.iso_level,
                max_steps: self.march_steps,
            },
            shadows: default.shadows,
        }
    }
}

impl Default for RenderSpec {
    fn default() -> Self {
        Self::from_style(&Style::default())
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
    /// Balls filled with fluid on the same lattice.
    pub fluid_spheres: Vec<SphereSpec>,
    /// Static solids (`{"kind": "box", "min", "max"}` or `{"kind": "sphere", "centre",
    /// "radius"}`), never filled with fluid; at most 16.
    pub obstacles: Vec<Obstacle>,
    /// Nozzles that add fluid while the scene runs, up to `particles`; at most 8.
    pub emitters: Vec<Emitter>,
    /// A tank wall that moves back and forth.
    pub moving_wall: Option<MovingWall>,
    /// Particle spacing, m.
    pub spacing: f32,
    /// If set, the spacing is chosen so the fluid holds about this many particles, and the
    /// smoothing radius keeps its ratio to the spacing. With emitters it is the budget
    /// instead: the spacing stays, and the emitters add fluid up to this many particles.
    pub particles: Option<u32>,
    pub params: Params,
    /// The view a shared scene opens with; `None` frames the tank.
    pub camera: Option<CameraSpec>,
    pub render: RenderSpec,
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
            fluid_spheres: Vec::new(),
            obstacles: Vec::new(),
            emitters: Vec::new(),
            moving_wall: None,
            spacing: 0.02,
            particles: None,
            params: Params::default(),
            camera: None,
            render: RenderSpec::default(),
        }
    }
}

impl Scene {
    /// Parses a scene from JSON, with the reason in words when it is malformed.
    pub fn from_json(text: &str) -> Result<Self, SceneError> {
        let failed = |e: serde_json::Error| SceneError::Json(e.to_string());
        let mut value = serde_json::from_str(text).map_err(failed)?;
        upgrade(&mut value);
        // A value has no line numbers: the text, which fails the same way (the upgrade only
        // adds a valid solver), says where.
        serde_json::from_value(value)
            .map_err(|e| failed(serde_json::from_str::<Self>(text).err().unwrap_or(e)))
    }

    pub fn to_json(&self) -> String {
        crate::json::to_value(self)
            .and_then(|v| serde_json::to_string_pretty(&v))
            .expect("a scene always serialises")
    }

    /// The fluid boxes clipped to the container, refusing non-finite or far-out coordinates.
    fn fluid_boxes(&self) -> Result<Vec<Aabb>, SceneError> {
        let container = self.container.aabb();
        let mut out = Vec::new();
        for (i, b) in self.fluid.iter().enumerate() {
            let a = b.aabb();
            if !(a.min.is_finite() && a.max.is_finite())
                || a.min.abs().max_element() > MAX_COORDINATE
                || a.max.abs().max_element() > MAX_COORDINATE
            {
                return Err(SceneError::FluidBox(i + 1));
            }
            let clipped = Aabb::new(a.min.max(container.min), a.max.min(container.max));
            if clipped.size().min_element() > 0.0 {
                out.push(clipped);
            }
        }
        Ok(out)
    }

    /// The fluid spheres, refusing non-finite or far-out ones.
    fn fluid_balls(&self) -> Result<Vec<(Vec3, f32)>, SceneError> {
        self.fluid_spheres
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let c = Vec3::from(s.centre);
                if !c.is_finite()
                    || !s.radius.is_finite()
                    || s.radius <= 0.0
                    || c.abs().max_element() + s.radius > MAX_COORDINATE
                {
                    return Err(SceneError::FluidSphere(i + 1));
                }
                Ok((c, s.radius))
            })
            .collect()
    }

    /// Most particles the scene may hold: the count it asks for, with emitters the budget
    /// they fill up to (a default one where it names none).
    pub fn budget(&self) -> Option<u32> {
        match self.particles {
            None if !self.emitters.is_empty() => Some(DEFAULT_BUDGET),
            n => n,
        }
    }

    /// The volume of the fluid bodies, m³ (overlaps counted twice).
    fn fluid_volume(&self) -> Result<f32, SceneError> {
        Ok(self.fluid_boxes()?.iter().map(Aabb::volume).sum::<f32>()
            + self
                .fluid_balls()?
                .iter()
                .map(|(_, r)| 4.0 / 3.0 * std::f32::consts::PI * r * r * r)
                .sum::<f32>())
    }

    /// The particle spacing and parameters after applying the budget: without emitters the
    /// fluid is filled with about `particles`; with them the spacing stays unless the fill
    /// alone would take more than the budget.
    pub fn resolved(&self) -> Result<(f32, Params), SceneError> {
        if self.version > SCENE_VERSION {
            return Err(SceneError::Version(self.version));
        }
        let mut params = self.params.clone();
        let mut spacing = self.spacing;
        if !SPACING.holds(spacing) {
            return Err(SceneError::Spacing(spacing));
        }
        if let Some(n) = self.budget() {
            if n == 0 || n as usize > MAX_PARTICLES {
                return Err(SceneError::Count(n));
            }
            let volume = self.fluid_volume()?;
            if volume <= 0.0 {
                return Err(SceneError::NoFluid);
            }
            if self.emitters.is_empty() || volume / spacing.powi(3) > n as f32 {
                let fitted = SPACING.clamp(f64::from((volume / n as f32).cbrt()));
                params.smoothing_radius = keep_ratio(&params, spacing, fitted);
                spacing = fitted;
            }
        }
        Ok((spacing, params))
    }

    /// How many particles the solver must hold: the budget with emitters, else what the
    /// scene starts with.
    pub fn capacity(&self, initial: usize) -> usize {
        match self.budget() {
            Some(n) if !self.emitters.is_empty() => (n as usize).clamp(initial, MAX_PARTICLES),
            _ => initial,
        }
    }

    /// The particles and parameters a solver starts from, never more than the budget (the
    /// spacing grows until the lattice fits). Lattice points inside an obstacle or outside
    /// the container are left empty.
    pub fn build(&self) -> Result<(InitialState, Params), SceneError> {
        let (mut spacing, mut params) = self.resolved()?;
        let container = self.container.aabb();
        check_container(&container)?;
        check_obstacles(&self.obstacles)?;
        let boxes = self.fluid_boxes()?;
        let balls = self.fluid_balls()?;
        // Every body as the box its lattice spans and a test for membership.
        let mut bodies: Vec<(Aabb, Membership)> = Vec::new();
        for b in boxes {
            bodies.push((b, Box::new(move |p| b.contains(p))));
        }
        for (c, r) in balls {
            let bound = Aabb::new(
                (c - Vec3::splat(r)).max(container.min),
                (c + Vec3::splat(r)).min(container.max),
            );
            if bound.size().min_element() > 0.0 {
                bodies.push((bound, Box::new(move |p| (p - c).length() <= r)));
            }
        }
        let budget = self.budget().map(|n| n as usize);
        let mut positions = self.fill(&bodies, spacing, budget)?;
        for _ in 0..FIT_TRIES {
            let Some(n) = budget.filter(|n| positions.len() > *n) else {
                break;
            };
            // The lattice's count goes as the cube of its spacing; a hair more for rounding.
            let grown = spacing * (positions.len() as f32 / n as f32).cbrt() * 1.001;
            let fitted = SPACING.clamp(f64::from(grown));
            params.smoothing_radius = keep_ratio(&params, spacing, fitted);
            spacing = fitted;
            positions = self.fill(&bodies, spacing, budget)?;
        }
        if let Some(n) = budget {
            // Only a lattice that rounds against every try gets here; the budget still holds.
            positions.truncate(n);
        }
        if positions.is_empty() {
            return Err(SceneError::NoFluid);
        }
        Ok((InitialState::at_rest(positions, container, spacing), params))
    }

    /// The lattice points of `bodies` at `spacing`, refused before any is made when their
    /// boxes span more points than the solver holds, or more than a few times the budget.
    fn fill(
        &self,
        bodies: &[(Aabb, Membership)],
        spacing: f32,
        budget: Option<usize>,
    ) -> Result<Vec<Vec3>, SceneError> {
        let container = self.container.aabb();
        let cells = |b: &Aabb| (b.size() / spacing).floor().max(Vec3::ZERO);
        let estimate: f64 = bodies
            .iter()
            .map(|(b, _)| {
                let c = cells(b);
                f64::from(c.x) * f64::from(c.y) * f64::from(c.z)
            })
            .sum();
        let most = budget.map_or(MAX_PARTICLES, |n| {
            (n * VISITS_PER_PARTICLE + MIN_VISITS).min(MAX_PARTICLES)
        });
        if estimate > most as f64 {
            return Err(SimError::TooManyParticles {
                requested: estimate as usize,
                max: most,
            }
            .into());
        }
        let mut positions = Vec::with_capacity(estimate as usize);
        for (k, (b, inside)) in bodies.iter().enumerate() {
            let c = cells(b);
            let (nx, ny, nz) = (c.x as u32, c.y as u32, c.z as u32);
            for z in 0..nz {
                for y in 0..ny {
                    for x in 0..nx {
                        let lattice = Vec3::new(x as f32, y as f32, z as f32) + 0.5;
                        let p = b.min + lattice * spacing + jitter(positions.len()) * spacing;
                        let taken = bodies[..k].iter().any(|(_, earlier)| earlier(p));
                        let blocked = self.obstacles.iter().any(|o| o.contains(p, -0.5 * spacing));
                        if inside(p) && !taken && !blocked && container.contains(p) {
                            positions.push(p);
                        }
                    }
                }
            }
        }
        Ok(positions)
    }

    /// What a simulation of this scene starts from: its particles and parameters, room for
    /// what its emitters add, its obstacles and its moving wall.
    pub fn setup(&self) -> Result<Setup, SceneError> {
        let (state, params) = self.build()?;
        Ok(Setup {
            capacity: self.capacity(state.len()),
            room: 0,
            state,
            params,
            obstacles: self.obstacles.clone(),
            wall: self.moving_wall,
            emitters: self.emitters.clone(),
        })
    }
}

/// The smoothing radius at spacing `to` that keeps its ratio to the spacing `from`, within
/// the ratio the solver accepts after rounding.
fn keep_ratio(params: &Params, from: f32, to: f32) -> f32 {
    let (min, max) = smoothing_range(to);
    (params.smoothing_radius / from * to).clamp(min, max)
}

/// Refills at a coarser spacing a build tries before it cuts the lattice to the budget.
const FIT_TRIES: usize = 4;
/// Lattice points a build may visit per particle of its budget: a ball's bounding box holds
/// 6/π times its points, and obstacles may empty more; beyond this the spacing cannot fit
/// (it is at its largest) and the scene is refused before any point is made.
const VISITS_PER_PARTICLE: usize = 8;
/// Lattice points any budget may visit, however small.
const MIN_VISITS: usize = 100_000;

/// Particle budget of a scene with emitters that names none, and of a link whose lattice
/// would need more than a scene may ask for.
pub const DEFAULT_BUDGET: u32 = 20_000;

/// Whether a point belongs to a fluid body.
type Membership = Box<dyn Fn(Vec3) -> bool>;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_render_field_is_a_render_setting_and_round_trips() {
        for (_, name) in RenderSpec::FIELDS {
            assert!(
                crate::render::style::setting(name).is_some(),
                "{name} is not a render setting"
            );
        }
        let spec = RenderSpec::default();
        assert_eq!(RenderSpec::from_style(&spec.style()), spec);
        let json = serde_json::to_value(&spec).unwrap();
        let fields: Vec<&str> = RenderSpec::FIELDS.iter().map(|(f, _)| *f).collect();
        let mut keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        keys.sort_unstable();
        let mut sorted = fields.clone();
        sorted.sort_unstable();
        assert_eq!(keys, sorted);
    }
}
