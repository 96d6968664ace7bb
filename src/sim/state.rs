//! What a simulation starts from and what reading it back returns.

use crate::settings::Range;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// An axis-aligned box, metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self { min, max }
    }

    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    pub fn volume(&self) -> f32 {
        let s = self.size().max(Vec3::ZERO);
        s.x * s.y * s.z
    }

    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
}

/// A static solid the fluid flows around.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Obstacle {
    Box { min: Vec3, max: Vec3 },
    Sphere { centre: Vec3, radius: f32 },
}

impl Obstacle {
    /// Whether `p` lies strictly inside, deeper than `margin`.
    pub fn contains(&self, p: Vec3, margin: f32) -> bool {
        match *self {
            Obstacle::Box { min, max } => {
                p.cmpgt(min + margin).all() && p.cmplt(max - margin).all()
            }
            Obstacle::Sphere { centre, radius } => (p - centre).length() < radius - margin,
        }
    }

    pub fn is_finite(&self) -> bool {
        match *self {
            Obstacle::Box { min, max } => min.is_finite() && max.is_finite(),
            Obstacle::Sphere { centre, radius } => centre.is_finite() && radius.is_finite(),
        }
    }
}

/// A tank wall that moves back and forth, making waves: the container's max face on `axis`
/// (0 = x, 2 = z) sits at its rest position plus `amplitude · sin(2π t / period)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingWall {
    pub axis: usize,
    /// m.
    pub amplitude: f32,
    /// s.
    pub period: f32,
}

impl MovingWall {
    /// The container at time `t` for a tank whose rest shape is `rest`.
    pub fn container_at(&self, rest: Aabb, t: f64) -> Aabb {
        // The whole turns are dropped in f64, so the f32 sine keeps its precision however
        // long the scene has run.
        let turn = (t / f64::from(self.period)).fract() as f32;
        let phase = (std::f32::consts::TAU * turn).sin();
        let mut c = rest;
        let axis = self.axis.min(2);
        // Never closer to the opposite wall than a tenth of the tank.
        let lowest = rest.min[axis] + 0.1 * (rest.max[axis] - rest.min[axis]);
        c.max[axis] = (rest.max[axis] + self.amplitude * phase).max(lowest);
        c
    }

    /// How far the wall may swing either way, m.
    pub const AMPLITUDE: Range = Range::new(-10.0, 10.0);
    /// How long one swing may take, s.
    pub const PERIOD: Range = Range::new(0.05, 1000.0);

    pub fn is_valid(&self) -> bool {
        self.axis <= 2 && Self::AMPLITUDE.holds(self.amplitude) && Self::PERIOD.holds(self.period)
    }
}

/// The push/pull tool as it acts this frame: where it is and which way it acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pointer {
    /// Centre of the tool, m.
    pub point: Vec3,
    /// Draws fluid toward the centre (and holds it against gravity) instead of pushing away.
    pub pull: bool,
}

/// Particles, container and spacing a solver is created from.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialState {
    pub positions: Vec<Vec3>,
    pub velocities: Vec<Vec3>,
    pub container: Aabb,
    /// Lattice spacing the fluid was filled at, m; it fixes each particle's volume (and so
    /// its mass at a given rest density).
    pub spacing: f32,
}

impl InitialState {
    /// Particles at rest.
    pub fn at_rest(positions: Vec<Vec3>, container: Aabb, spacing: f32) -> Self {
        let velocities = vec![Vec3::ZERO; positions.len()];
        Self {
            positions,
            velocities,
            container,
            spacing,
        }
    }

    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

/// One particle as read back from a solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// Stable identity: the particle's index in the [`InitialState`].
    pub id: u32,
    pub position: Vec3,
    pub velocity: Vec3,
    /// Density from the last substep, kg/m³ (PBF: before its last correction; see
    /// `Simulation::measure_density`).
    pub density: f32,
    /// WCSPH: near-density, kg/m³. PBF: the constraint's λ from its last iteration, m².
    pub near_density: f32,
    /// Pa: WCSPH's equation of state; PBF's from its multipliers (see `Params::pressure`).
    pub pressure: f32,
}

/// A solver's particles, in its current (sorted) order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleState {
    pub particles: Vec<Particle>,
    /// Particles whose position or velocity went non-finite and were reset, since creation.
    pub recovered: u32,
}

impl ParticleState {
    /// Particles ordered by id.
    pub fn by_id(&self) -> Vec<Particle> {
        let mut v = self.particles.clone();
        v.sort_by_key(|p| p.id);
        v
    }

    pub fn kinetic_energy(&self, mass: f32) -> f64 {
        self.particles
            .iter()
            .map(|p| 0.5 * f64::from(mass) * f64::from(p.velocity.length_squared()))
            .sum()
    }
}
