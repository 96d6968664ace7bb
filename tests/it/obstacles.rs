//! Static obstacles in the GPU solver and the CPU twin: the same collision response, and no
//! particle ever ends a step inside one.

use crate::common;

use crate::common::{on_cpu, on_gpu, read, sized_preset, twins_apart};
use glam::Vec3;
use tidepool::sim::{InitialState, Obstacle, Params, Simulation, Solver};

fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Sphere {
            centre: Vec3::new(0.55, 0.05, 0.15),
            radius: 0.07,
        },
        Obstacle::Box {
            min: Vec3::new(0.9, 0.0, 0.05),
            max: Vec3::new(1.0, 0.15, 0.25),
        },
    ]
}

/// Whether `p` lies inside `o` deeper than `margin`, a box's faces on or past a tank wall
/// reaching on beyond it: a particle on the floor under a box standing there is inside it.
fn inside(o: &Obstacle, p: Vec3, tank: tidepool::sim::Aabb, margin: f32) -> bool {
    match *o {
        Obstacle::Box { min, max } => {
            let lo = Vec3::select(min.cmple(tank.min), Vec3::NEG_INFINITY, min);
            let hi = Vec3::select(max.cmpge(tank.max), Vec3::INFINITY, max);
            p.cmpgt(lo + margin).all() && p.cmplt(hi - margin).all()
        }
        sphere => sphere.contains(p, margin),
    }
}

fn assert_outside(sim: &Simulation, obstacles: &[Obstacle], when: &str) {
    for p in &read(sim).particles {
        for o in obstacles {
            assert!(
                !inside(o, p.position, sim.container(), 1e-4),
                "{when}: particle {} at {} is inside {o:?}",
                p.id,
                p.position
            );
        }
    }
}

/// `state` and `params` around `obstacles`, on the GPU solver and the CPU twin.
fn twins_around(
    ctx: &tidepool::gpu::GpuContext,
    state: &InitialState,
    params: &Params,
    obstacles: &[Obstacle],
) -> (Simulation, Simulation) {
    let mut gpu = on_gpu(ctx, state, params);
    let mut cpu = on_cpu(state, params);
    gpu.set_obstacles(obstacles).unwrap();
    cpu.set_obstacles(obstacles).unwrap();
    (gpu, cpu)
}

#[test]
fn collision_response_matches_the_cpu_twin() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("dam-break", 2500);
    // Obstacles cutting through the resting column, so the first substep pushes particles out.
    let inside = vec![
        Obstacle::Sphere {
            centre: Vec3::new(0.15, 0.15, 0.15),
            radius: 0.06,
        },
        Obstacle::Box {
            min: Vec3::new(0.0, 0.2, 0.0),
            max: Vec3::new(0.1, 0.3, 0.1),
        },
    ];
    for &solver in Solver::ALL {
        let params = Params {
            solver,
            ..params.clone()
        };
        let (mut gpu, mut cpu) = twins_around(&ctx, &state, &params, &inside);
        let (dx, _) = twins_apart(&mut gpu, &mut cpu, 3, params.max_dt());
        assert!(dx < 1e-3, "{solver:?}: positions differ by {dx:e}·h");
        assert_outside(&gpu, &inside, "GPU");
        assert_outside(&cpu, &inside, "CPU");
    }
}

#[test]
fn a_dam_break_never_enters_the_obstacles_in_its_path() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("dam-break", 2000);
    let obstacles = obstacles();
    let (mut gpu, mut cpu) = twins_around(&ctx, &state, &params, &obstacles);
    let mut reached = 0.0f32;
    for frame in 0..60 {
        gpu.step(1.0 / 60.0);
        cpu.step(1.0 / 60.0);
        if frame % 10 == 9 {
            assert_outside(&gpu, &obstacles, &format!("GPU frame {frame}"));
            assert_outside(&cpu, &obstacles, &format!("CPU frame {frame}"));
            reached = read(&gpu)
                .particles
                .iter()
                .map(|p| p.position.x)
                .fold(reached, f32::max);
        }
    }
    assert!(
        reached > 0.9,
        "the surge only reached x = {reached} m, short of the box"
    );
}

#[test]
fn bad_obstacle_lists_are_refused_and_change_nothing() {
    let (state, params) = sized_preset("dam-break", 500);
    let mut gpu = on_gpu(&common::gpu(), &state, &params);
    gpu.set_obstacles(&obstacles()).unwrap();
    let many = vec![obstacles()[0]; 17];
    let e = gpu.set_obstacles(&many).unwrap_err().to_string();
    assert!(e.contains("more than the 16"), "{e}");
    let nan = [Obstacle::Sphere {
        centre: Vec3::NAN,
        radius: 1.0,
    }];
    assert!(gpu.set_obstacles(&nan).is_err());
    let inside_out = [Obstacle::Box {
        min: Vec3::ONE,
        max: Vec3::ZERO,
    }];
    assert!(gpu.set_obstacles(&inside_out).is_err());
    assert_eq!(gpu.obstacles(), &obstacles()[..]);
}

/// A block thrown at 5.5 m/s against a wall 1 cm thick: PBF's substep carries it 4.6 cm, far
/// past the wall's middle, where pushing it out through the nearest face would put it behind
/// the wall. Predictions and corrections stop at the face they enter, so neither solver lets
/// a particle through, and both agree with their twins.
#[test]
fn a_fast_block_never_passes_through_a_thin_wall() {
    let ctx = common::gpu();
    let spacing = 0.02;
    let positions = (0..125)
        .map(|i| Vec3::new((i % 5) as f32, ((i / 5) % 5) as f32, (i / 25) as f32) * spacing)
        .map(|p| p + Vec3::new(0.25, 0.2, 0.2))
        .collect();
    let container = tidepool::sim::Aabb::new(Vec3::ZERO, Vec3::new(1.0, 0.5, 0.5));
    let mut state = InitialState::at_rest(positions, container, spacing);
    for v in &mut state.velocities {
        *v = Vec3::new(5.5, 0.0, 0.0);
    }
    let wall = vec![Obstacle::Box {
        min: Vec3::new(0.4, 0.0, 0.0),
        max: Vec3::new(0.41, 0.5, 0.5),
    }];
    for &solver in Solver::ALL {
        let params = Params {
            gravity: [0.0; 3],
            smoothing_radius: 2.0 * spacing,
            solver,
            ..Params::default()
        };
        let (mut gpu, mut cpu) = twins_around(&ctx, &state, &params, &wall);
        let (dx, _) = twins_apart(&mut gpu, &mut cpu, 3, params.max_dt());
        assert!(dx < 1e-3, "{solver:?}: positions differ by {dx:e}·h");
        for _ in 0..20 {
            gpu.step(1.0 / 60.0);
        }
        for p in read(&gpu).particles {
            assert!(
                p.position.x <= 0.4,
                "{solver:?}: particle {} went into or through the wall: {p:?}",
                p.id
            );
        }
    }
}
