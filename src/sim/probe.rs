//! Gauges that read a simulation as a laboratory does: the height of the water at a point of
//! the floor and the pressure at a point, from particles read back from either solver.
//!
//! A height gauge reads the free surface of the water connected to the floor: going up from
//! the floor at (x, z), the first height where the water's share of the kernel there, with
//! the solids' (Γ, so a wall or the floor does not count as air), falls below one half.
//! Spray above a gap of air is not water connected to the floor and is not read. The kernel's
//! support, two spacings either way at the presets' h, is the gauge's footprint.
//!
//! A pressure gauge reads the kernel-weighted mean of the particles' pressures around it
//! (Shepard's normalisation, so a gauge on a wall, with water on one side only, reads the
//! water's pressure there); a dry gauge reads 0.

use super::boundary::{Calibration, Solids, Table};
use super::kernels::KernelCoefficients;
use super::state::{Aabb, Obstacle, ParticleState};
use glam::Vec3;
use std::collections::HashMap;

/// One gauge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Probe {
    /// The water's height above the floor at (x, z), m.
    Height { x: f32, z: f32 },
    /// The pressure at a point, Pa.
    Pressure { at: Vec3 },
}

impl Probe {
    /// Reads `height:x,z` or `pressure:x,y,z` (metres), refusing anything else in words.
    pub fn parse(text: &str) -> Result<Probe, String> {
        let bad = || {
            format!(
                "a probe is height:x,z or pressure:x,y,z (metres), not \"{}\"",
                crate::settings::shorten(text)
            )
        };
        let (kind, rest) = text.split_once(':').ok_or_else(bad)?;
        let numbers: Vec<f32> = rest
            .split(',')
            .map(|n| n.trim().parse::<f32>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        if numbers.iter().any(|n| !n.is_finite()) {
            return Err(bad());
        }
        match (kind.trim(), numbers.as_slice()) {
            ("height", &[x, z]) => Ok(Probe::Height { x, z }),
            ("pressure", &[x, y, z]) => Ok(Probe::Pressure {
                at: Vec3::new(x, y, z),
            }),
            _ => Err(bad()),
        }
    }

    /// Refuses a gauge outside the tank, in words.
    pub fn check(&self, tank: &Aabb) -> Result<(), String> {
        let inside = match *self {
            Probe::Height { x, z } => {
                (tank.min.x..=tank.max.x).contains(&x) && (tank.min.z..=tank.max.z).contains(&z)
            }
            Probe::Pressure { at } => tank.contains(at),
        };
        if inside {
            Ok(())
        } else {
            Err(format!(
                "the probe {} lies outside the tank ({:?} to {:?} m)",
                self.name(),
                tank.min.to_array(),
                tank.max.to_array()
            ))
        }
    }

    /// Its CSV column: `height(x,z)` or `pressure(x,y,z)`.
    pub fn name(&self) -> String {
        match *self {
            Probe::Height { x, z } => format!("height({x},{z})"),
            Probe::Pressure { at } => format!("pressure({},{},{})", at.x, at.y, at.z),
        }
    }
}

/// What the gauges need to know of the fluid besides its particles.
#[derive(Clone, Copy, Debug)]
pub struct Water<'a> {
    pub h: f32,
    pub spacing: f32,
    /// The volume of one particle at rest, m³.
    pub particle_volume: f32,
    pub tank: Aabb,
    pub obstacles: &'a [Obstacle],
}

/// The particles of one state in cells of one smoothing radius, for the gauges' sums.
pub struct Gauges<'a> {
    water: Water<'a>,
    kernel: KernelCoefficients,
    cells: HashMap<[i32; 3], Vec<usize>>,
    state: &'a ParticleState,
}

impl<'a> Gauges<'a> {
    pub fn new(water: Water<'a>, state: &'a ParticleState) -> Self {
        let mut cells: HashMap<[i32; 3], Vec<usize>> = HashMap::new();
        for (i, p) in state.particles.iter().enumerate() {
            if p.position.is_finite() {
                cells.entry(cell(p.position, water.h)).or_default().push(i);
            }
        }
        Self {
            kernel: KernelCoefficients::new(water.h),
            water,
            cells,
            state,
        }
    }

    /// Each probe's reading, in order.
    pub fn read(&self, probes: &[Probe]) -> Vec<f32> {
        probes
            .iter()
            .map(|p| match *p {
                Probe::Height { x, z } => self.height(x, z),
                Probe::Pressure { at } => self.pressure(at),
            })
            .collect()
    }

    /// Σ V W and Σ V p W over the particles within h of `at`.
    fn sums(&self, at: Vec3) -> (f32, f32) {
        let c = cell(at, self.water.h);
        let (mut share, mut pressure) = (0.0f32, 0.0f32);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &i in list {
                        let p = &self.state.particles[i];
                        let w = self.kernel.density_kernel((p.position - at).length());
                        share += w;
                        pressure += w * p.pressure;
                    }
                }
            }
        }
        let v = self.water.particle_volume;
        (share * v, pressure * v)
    }

    /// The free surface over (x, z) of the water connected to the floor, m above the floor.
    pub fn height(&self, x: f32, z: f32) -> f32 {
        let solids = Solids {
            tank: (self.water.tank.min, self.water.tank.max),
            obstacles: self.water.obstacles,
            h: self.water.h,
            fit: Calibration::EXACT,
        };
        let table = Table::get();
        let filled = |y: f32| {
            let at = Vec3::new(x, y, z);
            self.sums(at).0 + solids.share(table, at).gamma
        };
        let floor = self.water.tank.min.y;
        let step = 0.25 * self.water.spacing;
        // From the first layer's height: at the floor itself the floor is half the kernel.
        let mut y = floor + 0.5 * self.water.spacing;
        let mut below = (y, filled(y));
        if below.1 < 0.5 {
            return 0.0;
        }
        while y < self.water.tank.max.y {
            y = (y + step).min(self.water.tank.max.y);
            let f = filled(y);
            if f < 0.5 {
                // Where the share crosses one half, between the last two samples.
                let t = (below.1 - 0.5) / (below.1 - f);
                return below.0 + t * (y - below.0) - floor;
            }
            below = (y, f);
        }
        self.water.tank.max.y - floor
    }

    /// The pressure at `at`, Pa; 0 where no water is within h.
    pub fn pressure(&self, at: Vec3) -> f32 {
        let (share, pressure) = self.sums(at);
        if share > 1e-6 {
            pressure / share
        } else {
            0.0
        }
    }
}

fn cell(p: Vec3, h: f32) -> [i32; 3] {
    (p / h).floor().as_ivec3().to_array()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::state::Particle;

    /// A lattice of water `depth` deep in a tank, every particle at pressure ρ0 g d.
    fn still(depth: f32, spacing: f32) -> (ParticleState, Aabb) {
        let tank = Aabb::new(Vec3::ZERO, Vec3::new(0.4, 1.0, 0.4));
        let n = (0.4 / spacing) as i32;
        let layers = (depth / spacing).round() as i32;
        let mut particles = Vec::new();
        for k in 0..n {
            for j in 0..layers {
                for i in 0..n {
                    let position = (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * spacing;
                    particles.push(Particle {
                        id: particles.len() as u32,
                        position,
                        velocity: Vec3::ZERO,
                        density: 1000.0,
                        near_density: 0.0,
                        pressure: 1000.0 * 9.81 * (depth - position.y),
                    });
                }
            }
        }
        (
            ParticleState {
                particles,
                recovered: 0,
            },
            tank,
        )
    }

    #[test]
    fn gauges_read_still_water_and_ignore_spray() {
        let spacing = 0.02;
        let (mut state, tank) = still(0.2, spacing);
        let water = Water {
            h: 2.0 * spacing,
            spacing,
            particle_volume: spacing.powi(3),
            tank,
            obstacles: &[],
        };
        // A droplet well above the surface is not water connected to the floor.
        let mut drop = state.particles[0];
        drop.position = Vec3::new(0.2, 0.6, 0.2);
        state.particles.push(drop);
        let gauges = Gauges::new(water, &state);
        let probes = [
            Probe::Height { x: 0.2, z: 0.2 },
            Probe::Height { x: 0.01, z: 0.2 },
            Probe::Pressure {
                at: Vec3::new(0.2, 0.05, 0.2),
            },
            Probe::Pressure {
                at: Vec3::new(0.2, 0.9, 0.2),
            },
        ];
        let r = gauges.read(&probes);
        assert!((r[0] - 0.2).abs() < 0.5 * spacing, "height {}", r[0]);
        assert!(
            (r[1] - 0.2).abs() < 0.5 * spacing,
            "beside the wall {}",
            r[1]
        );
        let want = 1000.0 * 9.81 * 0.15;
        assert!(
            (r[2] - want).abs() < 0.03 * want,
            "pressure {} vs {want}",
            r[2]
        );
        assert_eq!(r[3], 0.0, "a dry gauge reads nothing");
    }

    #[test]
    fn probes_parse_or_say_why_not() {
        assert_eq!(
            Probe::parse("height:1.488,0.5"),
            Ok(Probe::Height { x: 1.488, z: 0.5 })
        );
        assert_eq!(
            Probe::parse("pressure:0.8245, 0.021, 0.5"),
            Ok(Probe::Pressure {
                at: Vec3::new(0.8245, 0.021, 0.5)
            })
        );
        for bad in [
            "height:1",
            "pressure:1,2",
            "depth:1,2",
            "height:nan,1",
            "height:1,x",
            "",
        ] {
            assert!(Probe::parse(bad).is_err(), "{bad}");
        }
        let tank = Aabb::new(Vec3::ZERO, Vec3::ONE);
        assert!(Probe::Height { x: 2.0, z: 0.5 }.check(&tank).is_err());
        assert!(Probe::Height { x: 0.5, z: 0.5 }.check(&tank).is_ok());
    }
}
