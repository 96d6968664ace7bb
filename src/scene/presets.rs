//! Built-in scenes, each sized to look right on a phone out of the box.

use super::spec::{BoxSpec, Scene, SphereSpec};
use crate::sim::emitter::Emitter;
use crate::sim::{MovingWall, Obstacle, Params};
use glam::Vec3;

pub const PRESETS: [&str; 9] = [
    "dam-break",
    "double-dam-break",
    "drop",
    "wave-tank",
    "fountain",
    "obstacle-course",
    "pool",
    "deep-tank",
    "spheric-2",
];

/// Height (and length) of the dam-break water column, m.
pub const DAM_COLUMN: f32 = 0.3;
/// The SPHERIC test 2 tank (x along it from the wall behind the box, y up) and the height of
/// its water column, m.
pub const SPHERIC_TANK: [f32; 3] = [3.22, 1.0, 1.0];
pub const SPHERIC_COLUMN: f32 = 0.55;

fn tank(max: [f32; 3]) -> BoxSpec {
    BoxSpec { min: [0.0; 3], max }
}

fn water(min: [f32; 3], max: [f32; 3]) -> BoxSpec {
    BoxSpec { min, max }
}

fn water_ball(centre: [f32; 3], radius: f32) -> SphereSpec {
    SphereSpec { centre, radius }
}

fn rock(centre: [f32; 3], radius: f32) -> Obstacle {
    Obstacle::Sphere {
        centre: Vec3::from(centre),
        radius,
    }
}

fn block(min: [f32; 3], max: [f32; 3]) -> Obstacle {
    Obstacle::Box {
        min: Vec3::from(min),
        max: Vec3::from(max),
    }
}

/// The named preset, or `None`.
pub fn preset(name: &str) -> Option<Scene> {
    let spacing = 0.015;
    let params = Params {
        smoothing_radius: 2.0 * spacing,
        ..Params::default()
    };
    let base = Scene {
        name: name.into(),
        spacing,
        params,
        ..Scene::default()
    };
    Some(match name {
        // A square 0.3 m column against the left wall of a 1.6 m tank, the whole tank's
        // width: the laboratory dam break of Martin & Moyce (1952).
        "dam-break" => Scene {
            container: tank([1.6, 0.6, 0.3]),
            fluid: vec![water([0.0; 3], [DAM_COLUMN, DAM_COLUMN, 0.3])],
            ..base
        },
        // Two columns released from both ends; the surges meet and leap in the middle.
        "double-dam-break" => Scene {
            container: tank([1.6, 0.6, 0.4]),
            fluid: vec![
                water([0.0; 3], [0.3, 0.4, 0.4]),
                water([1.3, 0.0, 0.0], [1.6, 0.4, 0.4]),
            ],
            ..base
        },
        // A ball of water falling into a shallow pool.
        "drop" => Scene {
            container: tank([0.9, 0.8, 0.6]),
            fluid: vec![water([0.0; 3], [0.9, 0.12, 0.6])],
            fluid_spheres: vec![water_ball([0.45, 0.5, 0.3], 0.13)],
            ..base
        },
        // A dam break that runs into a rock, a weir, a half-wall and a boulder.
        "obstacle-course" => Scene {
            container: tank([2.0, 0.6, 0.4]),
            fluid: vec![water([0.0; 3], [0.35, 0.45, 0.4])],
            obstacles: vec![
                rock([0.7, 0.05, 0.2], 0.09),
                block([1.0, 0.0, 0.0], [1.08, 0.12, 0.25]),
                block([1.35, 0.0, 0.15], [1.43, 0.2, 0.4]),
                rock([1.72, 0.03, 0.2], 0.08),
            ],
            ..base
        },
        // The far wall swings back and forth and raises waves that run up the tank.
        "wave-tank" => Scene {
            container: tank([1.6, 0.7, 0.3]),
            fluid: vec![water([0.0; 3], [1.6, 0.2, 0.3])],
            moving_wall: Some(MovingWall {
                axis: 0,
                amplitude: 0.12,
                period: 1.4,
            }),
            ..base
        },
        // A jet from the floor of a shallow basin, filling it up to the particle budget.
        "fountain" => Scene {
            container: tank([0.6, 1.0, 0.4]),
            fluid: vec![water([0.0; 3], [0.6, 0.03, 0.4])],
            emitters: vec![Emitter {
                position: [0.3, 0.06, 0.2],
                direction: [0.0, 1.0, 0.05],
                rate: 3000.0,
                speed: 3.0,
                radius: 0.035,
            }],
            particles: Some(24_000),
            ..base
        },
        "pool" => Scene {
            container: tank([0.6, 0.5, 0.3]),
            fluid: vec![water([0.0; 3], [0.6, 0.2, 0.3])],
            ..base
        },
        // A metre of still water, forty-odd particles deep, with a ball of water dropped in:
        // the converged solver holds it still, then rings with the splash.
        "deep-tank" => Scene {
            container: tank([0.5, 1.5, 0.3]),
            fluid: vec![water([0.0; 3], [0.5, 1.0, 0.3])],
            fluid_spheres: vec![water_ball([0.25, 1.3, 0.15], 0.1)],
            particles: Some(12_000),
            ..base
        },
        // SPHERIC benchmark test 2 (Kleefsman et al. 2005): a 0.55 m column released
        // against a box, in MARIN's 3.22 m tank; `tests/it/physics.rs` holds its water heights to
        // the measured ones.
        "spheric-2" => Scene {
            container: tank(SPHERIC_TANK),
            fluid: vec![water([1.992, 0.0, 0.0], [3.22, SPHERIC_COLUMN, 1.0])],
            obstacles: vec![block([0.6635, 0.0, 0.2985], [0.8245, 0.161, 0.7015])],
            particles: Some(20_000),
            ..base
        },
        _ => return None,
    })
}
