//! Emitters: nozzles that add fluid to a running simulation, layer by layer, up to the
//! solver's capacity. Plain Rust, so the GPU solver and the CPU twin get the same particles.

use crate::settings::Range;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// Most emitters a scene may hold.
pub const MAX_EMITTERS: usize = 8;
/// Most points one layer of a nozzle holds. A disc of (2·radius/spacing)² lattice points
/// runs to tens of millions at the radius and spacing a link may ask for; a wider nozzle
/// shoots a layer of this many from its middle.
pub const MAX_LAYER: usize = 4096;

/// A nozzle: a disc of `radius` at `position` facing `direction`, shooting fluid at `speed`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Emitter {
    pub position: [f32; 3],
    pub direction: [f32; 3],
    /// Particles per second it adds at most.
    pub rate: f32,
    /// m/s.
    pub speed: f32,
    /// m.
    pub radius: f32,
}

impl Emitter {
    /// Particles per second a nozzle may add.
    pub const RATE: Range = Range::new(0.0, 1e6);
    /// Speeds a nozzle may shoot at, m/s.
    pub const SPEED: Range = Range::new(0.01, 50.0);
    /// Nozzle radii, m.
    pub const RADIUS: Range = Range::new(0.005, 5.0);

    /// Whether `d` gives a nozzle a direction: finite and not (nearly) zero.
    pub fn points(d: [f32; 3]) -> bool {
        d.iter().all(|x| x.is_finite()) && Vec3::from(d).length() > 1e-6
    }

    pub fn is_valid(&self) -> bool {
        self.position.iter().all(|x| x.is_finite())
            && Self::points(self.direction)
            && Self::RATE.holds(self.rate)
            && Self::SPEED.holds(self.speed)
            && Self::RADIUS.holds(self.radius)
    }

    /// Points of one layer: the nozzle's disc on a square lattice of `spacing`, at most
    /// `most` of them (and [`MAX_LAYER`]): past that the disc is narrowed, so the lattice
    /// walked is never much larger than what is kept.
    fn layer(&self, spacing: f32, most: usize) -> Vec<Vec3> {
        let most = most.clamp(1, MAX_LAYER);
        let d = Vec3::from(self.direction).normalize_or(Vec3::NEG_Y);
        let u = d.any_orthonormal_vector();
        let w = d.cross(u);
        let radius = self
            .radius
            .min(spacing * (most as f32 / std::f32::consts::PI).sqrt());
        let n = (radius / spacing).floor() as i32;
        let mut out = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                let offset = Vec2::new(i as f32, j as f32) * spacing;
                if offset.length() <= radius {
                    out.push(Vec3::from(self.position) + u * offset.x + w * offset.y);
                }
            }
        }
        if out.is_empty() {
            out.push(Vec3::from(self.position));
        }
        out.truncate(most);
        out
    }
}

/// An emitter while it runs: how many particles it owes and how far its last layer has
/// travelled.
#[derive(Clone, Debug)]
pub struct Nozzle {
    emitter: Emitter,
    layer: Vec<Vec3>,
    owed: f64,
    since_layer: f64,
}

impl Nozzle {
    /// A nozzle of a simulation holding at most `budget` particles: no layer is larger.
    pub fn new(emitter: Emitter, spacing: f32, budget: usize) -> Self {
        Self {
            layer: emitter.layer(spacing, budget),
            emitter,
            owed: 0.0,
            since_layer: f64::INFINITY,
        }
    }

    /// Positions and velocities to add after `dt` simulated seconds: whole layers, each a
    /// particle spacing downstream of the one before (so new fluid never lands on the last
    /// layer), no faster than the emitter's rate, and no more than `room` particles (the
    /// last layer cut short).
    pub fn spawn(&mut self, dt: f64, spacing: f32, room: usize) -> (Vec<Vec3>, Vec<Vec3>) {
        let (mut pos, mut vel) = (Vec::new(), Vec::new());
        if !dt.is_finite() || dt <= 0.0 || room == 0 {
            return (pos, vel);
        }
        let e = &self.emitter;
        let d = Vec3::from(e.direction).normalize_or(Vec3::NEG_Y);
        let per_layer = self.layer.len() as f64;
        let interval = f64::from(spacing) / f64::from(e.speed);
        // Bursts after a stall are capped at what one frame could emit plus a layer.
        let most = (dt / interval).ceil() + 1.0;
        self.owed = (self.owed + f64::from(e.rate) * dt).min(most * per_layer);
        self.since_layer = (self.since_layer + dt).min(dt + interval);
        while self.since_layer >= interval && self.owed >= per_layer && pos.len() < room {
            self.since_layer -= interval;
            self.owed -= per_layer;
            // A layer made `since_layer` ago has travelled that far already.
            let travelled = d * (e.speed * self.since_layer as f32);
            for p in self.layer.iter().take(room - pos.len()) {
                pos.push(*p + travelled);
                vel.push(d * e.speed);
            }
        }
        (pos, vel)
    }
}

/// Every emitter of a scene.
#[derive(Clone, Debug, Default)]
pub struct Nozzles(Vec<Nozzle>);

impl Nozzles {
    /// The nozzles of a simulation holding at most `budget` particles.
    pub fn new(emitters: &[Emitter], spacing: f32, budget: usize) -> Self {
        Self(
            emitters
                .iter()
                .map(|e| Nozzle::new(*e, spacing, budget))
                .collect(),
        )
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// What every nozzle adds after `dt` simulated seconds, `room` particles at most in all.
    pub fn spawn(&mut self, dt: f64, spacing: f32, room: usize) -> (Vec<Vec3>, Vec<Vec3>) {
        let (mut pos, mut vel) = (Vec::new(), Vec::new());
        for n in &mut self.0 {
            let (p, v) = n.spawn(dt, spacing, room - pos.len());
            pos.extend(p);
            vel.extend(v);
        }
        (pos, vel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fountain(rate: f32) -> Emitter {
        Emitter {
            position: [0.5, 0.1, 0.3],
            direction: [0.0, 1.0, 0.0],
            rate,
            speed: 2.0,
            radius: 0.03,
        }
    }

    #[test]
    fn emits_at_its_rate_in_whole_layers_one_spacing_apart() {
        let spacing = 0.01;
        let mut n = Nozzle::new(fountain(1000.0), spacing, usize::MAX);
        let per_layer = n.layer.len();
        assert!(per_layer > 20, "{per_layer}");
        let mut total = 0;
        for _ in 0..120 {
            let (p, v) = n.spawn(1.0 / 60.0, spacing, usize::MAX);
            assert_eq!(p.len() % per_layer, 0);
            assert!(v.iter().all(|v| (v.length() - 2.0).abs() < 1e-5));
            total += p.len();
        }
        // 2 s at 1000 per second, give or take a layer.
        assert!((total as f64 - 2000.0).abs() <= per_layer as f64, "{total}");
    }

    #[test]
    fn the_speed_limits_how_often_layers_come() {
        let spacing = 0.01;
        let mut n = Nozzle::new(fountain(1e6), spacing, usize::MAX);
        let per_layer = n.layer.len();
        let mut total = 0;
        for _ in 0..60 {
            total += n.spawn(1.0 / 60.0, spacing, usize::MAX).0.len();
        }
        // 1 s at 2 m/s: 200 layers of one spacing each.
        let layers = total / per_layer;
        assert!((199..=201).contains(&layers), "{layers} layers");
    }

    #[test]
    fn nonsense_time_steps_add_nothing() {
        let mut n = Nozzle::new(fountain(1000.0), 0.01, usize::MAX);
        assert!(n.spawn(f64::NAN, 0.01, usize::MAX).0.is_empty());
        assert!(n.spawn(-1.0, 0.01, usize::MAX).0.is_empty());
    }

    #[test]
    fn a_nozzle_wider_than_its_budget_builds_only_what_fits_and_spawns_only_into_room() {
        // 5 m at 1 mm: a whole layer would be about 78 million points.
        let wide = Emitter {
            radius: Emitter::RADIUS.max as f32,
            rate: Emitter::RATE.max as f32,
            speed: Emitter::SPEED.max as f32,
            ..fountain(0.0)
        };
        let spacing = 1e-3;
        let n = Nozzle::new(wide, spacing, 12_000);
        assert!(n.layer.len() <= MAX_LAYER, "{} points", n.layer.len());
        assert!(n.layer.len() > MAX_LAYER / 2, "{} points", n.layer.len());
        let small = Nozzle::new(wide, spacing, 300);
        assert!(small.layer.len() <= 300 && small.layer.len() > 200);
        let mut all = Nozzles::new(&[wide; MAX_EMITTERS], spacing, 12_000);
        let mut added = 0;
        for room in [5_000, 1, 0, 7_000] {
            let (p, v) = all.spawn(1.0 / 60.0, spacing, room);
            assert!(
                p.len() <= room && v.len() == p.len(),
                "{} into {room}",
                p.len()
            );
            added += p.len();
        }
        assert!(added > 5_000, "{added}");
    }
}
