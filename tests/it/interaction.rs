//! The push/pull tool and picking: GPU against the CPU twin, and the tool's effect on fluid.

use crate::common;

use crate::common::{on_cpu, on_gpu, read, sized_preset, twins_apart};
use glam::Vec3;
use rand::{Rng, SeedableRng};
use tidepool::sim::pick::nearest_hit;
use tidepool::sim::{Params, ParticleState, Pointer, Ray, Solver};

#[test]
fn gpu_substep_with_tool_matches_cpu_twin() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("pool", 2500);
    let centre = Vec3::new(0.3, 0.18, 0.15);
    for (solver, pull) in Solver::ALL
        .iter()
        .copied()
        .flat_map(|s| [(s, false), (s, true)])
    {
        let params = Params {
            solver,
            ..params.clone()
        };
        let tool = Some(Pointer {
            point: centre,
            pull,
        });
        let mut gpu = on_gpu(&ctx, &state, &params);
        let mut cpu = on_cpu(&state, &params);
        gpu.set_pointer(tool);
        cpu.set_pointer(tool);
        let (dx, _) = twins_apart(&mut gpu, &mut cpu, 3, params.max_dt());
        assert!(
            dx < 1e-3,
            "{solver:?}, pull={pull}: positions differ by {dx:e}·h"
        );
    }
}

/// Mean velocity of the particles within the tool's radius, along the direction away from it.
fn outward_speed(state: &ParticleState, centre: Vec3, radius: f32) -> f32 {
    let near: Vec<f32> = state
        .particles
        .iter()
        .filter(|p| (p.position - centre).length() < radius)
        .map(|p| p.velocity.dot((p.position - centre).normalize_or_zero()))
        .collect();
    assert!(!near.is_empty(), "no fluid under the tool");
    near.iter().sum::<f32>() / near.len() as f32
}

/// Mean outward speed under the tool after four frames, with the tool pushing, pulling or
/// (for `None`) off.
fn outward_after(ctx: &tidepool::gpu::GpuContext, pull: Option<bool>) -> f32 {
    let (state, params) = sized_preset("pool", 3000);
    let centre = Vec3::new(0.3, 0.2, 0.15);
    let mut solver = on_gpu(ctx, &state, &params);
    solver.set_pointer(pull.map(|pull| Pointer {
        point: centre,
        pull,
    }));
    for _ in 0..4 {
        solver.step(1.0 / 60.0);
    }
    let s = read(&solver);
    assert_eq!(s.recovered, 0);
    outward_speed(&s, centre, params.interaction_radius)
}

#[test]
fn push_drives_fluid_away_and_pull_draws_it_in() {
    let ctx = common::gpu();
    // The freshly filled pool settles a little by itself: compare against that.
    let still = outward_after(&ctx, None);
    let push = outward_after(&ctx, Some(false));
    let pull = outward_after(&ctx, Some(true));
    println!("outward speed: still {still}, push {push}, pull {pull} m/s");
    assert!(push > still + 0.2, "push {push} vs untouched {still} m/s");
    assert!(pull < still - 0.2, "pull {pull} vs untouched {still} m/s");
}

#[test]
fn a_non_finite_tool_point_turns_the_tool_off() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("pool", 500);
    let mut solver = on_gpu(&ctx, &state, &params);
    solver.set_pointer(Some(Pointer {
        point: Vec3::new(0.1, f32::NAN, 0.1),
        pull: false,
    }));
    assert_eq!(solver.pointer(), None);
}

#[test]
fn gpu_pick_matches_cpu_twin() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("pool", 2000);
    let solver = on_gpu(&ctx, &state, &params);
    let cpu_twin = on_cpu(&state, &params);
    let radius = state.spacing;
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let mut hits = 0;
    for _ in 0..40 {
        let origin = Vec3::new(0.3, 0.25, 1.5) + Vec3::new(rng.random(), rng.random(), 0.0) * 0.8
            - Vec3::new(0.4, 0.4, 0.0);
        let target = Vec3::new(rng.random::<f32>() * 0.6, rng.random::<f32>() * 0.3, 0.15);
        let ray = Ray {
            origin,
            dir: (target - origin).normalize(),
        };
        let gpu = pollster::block_on(solver.pick(ray, radius).wait());
        let cpu = nearest_hit(state.positions.iter().copied(), ray, radius);
        assert_eq!(pollster::block_on(cpu_twin.pick(ray, radius).wait()), cpu);
        match (gpu, cpu) {
            (Some(g), Some(c)) => {
                hits += 1;
                assert!((g - c).abs() < 1e-4, "gpu {g} vs cpu {c}");
            }
            (None, None) => {}
            other => panic!("gpu and cpu disagree on a hit: {other:?}"),
        }
    }
    assert!(hits > 5, "only {hits} of 40 rays hit the pool");
    let away = Ray {
        origin: Vec3::new(0.3, 0.1, 1.0),
        dir: Vec3::Z,
    };
    assert_eq!(pollster::block_on(solver.pick(away, radius).wait()), None);
}
