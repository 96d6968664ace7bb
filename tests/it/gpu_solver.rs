//! The GPU solver against brute force and against the CPU twin.

use crate::common;

use crate::common::{on_cpu, on_gpu, read, sized_preset, twins_apart};
use glam::Vec3;
use rand::{Rng, SeedableRng};
use tidepool::scene::preset;
use tidepool::sim::kernels::KernelCoefficients;
use tidepool::sim::{Aabb, InitialState, Params, Solver, SortMethod};

fn random_cloud(n: usize, centre: Vec3, spacing: f32, seed: u64) -> InitialState {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let side = spacing * (n as f32).cbrt();
    let lo = centre - Vec3::splat(side / 2.0);
    let positions = (0..n)
        .map(|_| lo + Vec3::new(rng.random(), rng.random(), rng.random()) * side)
        .collect();
    let container = Aabb::new(lo - Vec3::splat(1.0), lo + Vec3::splat(side + 1.0));
    InitialState::at_rest(positions, container, spacing)
}

/// O(N²) density and near-density in f64 from the same f32 positions.
fn brute_force_density(ps: &[Vec3], mass: f32, h: f32) -> Vec<(f64, f64)> {
    let k = KernelCoefficients::new(h);
    ps.iter()
        .map(|&pi| {
            let (mut rho, mut near) = (0.0f64, 0.0f64);
            for &pj in ps {
                let r = f64::from((pj - pi).length());
                if r < f64::from(h) {
                    let q = 1.0 - r / f64::from(h);
                    rho += q * q;
                    near += q * q * q;
                }
            }
            let m = f64::from(mass);
            (m * f64::from(k.density) * rho, m * f64::from(k.near) * near)
        })
        .collect()
}

fn check_density_against_brute_force(centre: Vec3, seed: u64) {
    let ctx = common::gpu();
    let spacing = 0.02;
    let state = random_cloud(8000, centre, spacing, seed);
    let params = Params {
        gravity: [0.0; 3],
        smoothing_radius: 2.0 * spacing,
        solver: Solver::Wcsph,
        ..Params::default()
    };
    for sort in [SortMethod::Counting, SortMethod::Bitonic] {
        let mut solver = on_gpu(
            &ctx,
            &state,
            &Params {
                sort,
                ..params.clone()
            },
        );
        solver.substep(0.0);
        let got = read(&solver);
        let at: Vec<Vec3> = got.particles.iter().map(|p| p.position).collect();
        let want = brute_force_density(&at, solver.mass(), params.smoothing_radius);
        let mut worst = 0.0f64;
        for (p, (rho, near)) in got.particles.iter().zip(want) {
            let e = ((f64::from(p.density) - rho) / rho).abs();
            let en = ((f64::from(p.near_density) - near) / near).abs();
            worst = worst.max(e).max(en);
        }
        assert!(
            worst < 1e-4,
            "{sort:?} at {centre}: worst relative density error {worst:e}"
        );
    }
}

/// PBF's λ pass measures density before it moves anything: after one iteration of a
/// zero-length step, the density read back is that of the starting positions.
#[test]
fn pbf_density_matches_brute_force() {
    let ctx = common::gpu();
    let spacing = 0.02;
    let state = random_cloud(8000, Vec3::new(0.3, 0.2, 0.1), spacing, 13);
    let params = Params {
        gravity: [0.0; 3],
        smoothing_radius: 2.0 * spacing,
        solver: Solver::Pbf,
        iterations: 1,
        ..Params::default()
    };
    let mut solver = on_gpu(&ctx, &state, &params);
    solver.substep(0.0);
    let want = brute_force_density(&state.positions, solver.mass(), params.smoothing_radius);
    let got = read(&solver);
    let mut worst = 0.0f64;
    for p in &got.particles {
        let rho = want[p.id as usize].0;
        worst = worst.max(((f64::from(p.density) - rho) / rho).abs());
    }
    assert!(worst < 1e-4, "worst relative density error {worst:e}");
}

/// A 2 000-particle `preset_name` as it starts, and on the GPU once with each solver.
fn each_solver(
    ctx: &tidepool::gpu::GpuContext,
    preset_name: &str,
) -> (InitialState, Vec<(Solver, tidepool::sim::Simulation)>) {
    let (state, params) = sized_preset(preset_name, 2000);
    let sims = Solver::ALL
        .iter()
        .copied()
        .map(|solver| {
            let params = Params {
                solver,
                ..params.clone()
            };
            (solver, on_gpu(ctx, &state, &params))
        })
        .collect();
    (state, sims)
}

/// A zero-length step (time frozen, `time_scale` 0) moves no particle, whichever solver runs.
#[test]
fn a_zero_length_step_moves_nothing() {
    let ctx = common::gpu();
    let (state, sims) = each_solver(&ctx, "dam-break");
    for (solver, mut sim) in sims {
        sim.substep(0.0);
        sim.substep(0.0);
        for p in read(&sim).particles {
            let was = state.positions[p.id as usize];
            assert!(
                (p.position - was).length() < 1e-6,
                "{solver:?}: particle {} moved from {was} to {}",
                p.id,
                p.position
            );
        }
    }
}

#[test]
fn density_matches_brute_force() {
    check_density_against_brute_force(Vec3::new(0.3, 0.2, 0.1), 10);
}

#[test]
fn density_matches_brute_force_far_from_origin() {
    check_density_against_brute_force(Vec3::new(1e4, -1e4, 5e3), 11);
}

/// With each solver, the GPU solver and its twin from `state`, `substeps` substeps of the
/// largest dt apart: positions agree to 10⁻⁴·h, velocities to 10⁻³ relative. PBF runs a fixed
/// 8 iterations (no tolerance): where the tolerance would stop them, rounding could stop one
/// backend an iteration before the other (`iterations_stop_where_the_twin_stops` holds the
/// decision).
fn each_solver_agrees(
    ctx: &tidepool::gpu::GpuContext,
    state: &InitialState,
    params: &Params,
    substeps: u32,
    what: &str,
) {
    for &solver in Solver::ALL {
        let what = format!("{solver:?} {what}");
        let params = &Params {
            solver,
            iterations: 8,
            density_tolerance: 0.0,
            density_tolerance_max: 0.0,
            ..params.clone()
        };
        let mut gpu = on_gpu(ctx, state, params);
        let mut cpu = on_cpu(state, params);
        let (dx, dv) = twins_apart(&mut gpu, &mut cpu, substeps, params.max_dt());
        println!("{what}: dx {dx:e}·h, dv {dv:e}");
        assert!(dx < 1e-4, "{what}: positions differ by {dx:e}·h");
        assert!(dv < 1e-3, "{what}: velocities differ by {dv:e} relative");
    }
}

#[test]
fn gpu_substep_matches_cpu_twin() {
    let ctx = common::gpu();
    let scene = preset("dam-break").unwrap();
    let (mut state, params) = scene.build().unwrap();
    state.positions.truncate(3000);
    state.velocities.truncate(3000);
    let mut rng = rand::rngs::StdRng::seed_from_u64(12);
    for v in &mut state.velocities {
        *v = Vec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
    }
    for sort in [SortMethod::Counting, SortMethod::Bitonic] {
        let params = Params {
            sort,
            ..params.clone()
        };
        each_solver_agrees(&ctx, &state, &params, 1, &format!("{sort:?}"));
    }
}

/// At 3.5 spacings a particle has about 180 neighbours, far more than its list holds: the
/// GPU walks the grid for it instead and must still agree with the twin. So many neighbours
/// need twice the default relaxation for PBF's iterations to converge, and the bitonic sort:
/// the counting sort's order within a cell follows its atomics' timing, and over 180
/// neighbours at that relaxation the iterations grow the rounding of a different summation
/// order run to run past the tolerance (up to 8·10⁻⁴·h).
#[test]
fn crowded_particles_match_the_cpu_twin() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("dam-break", 3000);
    let spacing = state.spacing;
    let h = 3.5 * spacing;
    let most = state
        .positions
        .iter()
        .map(|p| {
            state
                .positions
                .iter()
                .filter(|q| (**q - *p).length() < h)
                .count()
        })
        .max()
        .unwrap();
    let listed = tidepool::sim::constants::MAX_NEIGHBOURS as usize;
    assert!(most > listed, "only {most} neighbours: no list overflows");
    let params = Params {
        smoothing_radius: h,
        relaxation: 2.0,
        sort: SortMethod::Bitonic,
        ..params
    };
    each_solver_agrees(&ctx, &state, &params, 2, "crowded");
}

#[test]
fn live_changes_container_params_sort_and_timings() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("pool", 2000);
    let mut solver = on_gpu(&ctx, &state, &params);
    solver.set_profiling(true);
    solver.step(1.0 / 60.0);
    solver.wait_idle();
    if ctx.timestamps {
        let t = solver.timings().expect("timings after a profiled frame");
        assert_eq!(t.stages.len(), 6);
        assert!(t.total_ms() > 0.0, "{t:?}");
    }

    // Shrink the tank below the water: every particle is pushed back inside at once.
    let mut small = solver.container();
    small.max.x *= 0.5;
    solver.set_container(small).unwrap();
    solver.step(1.0 / 60.0);
    let s = read(&solver);
    assert!(s.particles.iter().all(|p| small.contains(p.position)));
    assert!(solver
        .set_container(Aabb::new(Vec3::ONE, Vec3::ZERO))
        .is_err());
    assert!(solver
        .set_container(Aabb::new(Vec3::ZERO, Vec3::splat(f32::INFINITY)))
        .is_err());

    // A refused parameter set changes nothing; an accepted one applies on the next frame.
    let before = solver.params().clone();
    let bad = Params {
        viscosity: f32::NAN,
        ..before.clone()
    };
    assert!(solver
        .set_params(&bad)
        .unwrap_err()
        .to_string()
        .contains("viscosity"));
    let wide = Params {
        smoothing_radius: 10.0 * before.smoothing_radius,
        ..before.clone()
    };
    assert!(
        solver.set_params(&wide).is_err(),
        "h far beyond the spacing must be refused"
    );
    assert_eq!(solver.params(), &before);
    let mean_y = |s: &tidepool::sim::ParticleState| {
        s.particles.iter().map(|p| p.position.y).sum::<f32>() / s.particles.len() as f32
    };
    let low = mean_y(&read(&solver));
    solver
        .set_params(&Params {
            gravity: [0.0, 9.81, 0.0],
            ..before
        })
        .unwrap();
    let mut bitonic = solver.params().clone();
    bitonic.sort = SortMethod::Bitonic;
    solver.set_params(&bitonic).unwrap();
    for _ in 0..15 {
        solver.step(1.0 / 60.0);
    }
    // A quarter second of falling upwards lifts the water by about 0.3 m.
    let high = mean_y(&read(&solver));
    println!("mean height {low} → {high} m");
    assert!(
        high > low + 0.1,
        "reversed gravity should lift the water: mean height {low} → {high} m"
    );
}

/// A non-finite value planted in the GPU's particle buffers (as a broken pass would leave
/// it) is caught by each solver's guard: counted, reset, and never spread to neighbours.
#[test]
fn an_injected_nan_is_recovered_by_both_solvers() {
    let ctx = common::gpu();
    let (_, sims) = each_solver(&ctx, "pool");
    for (solver, mut sim) in sims {
        sim.step(1.0 / 60.0);
        let b = sim.gpu_buffers().unwrap();
        let nan = [f32::NAN, 0.0, 0.0, 0.0];
        let inf = [f32::INFINITY, 1.0, 1.0, 0.0];
        ctx.queue
            .write_buffer(b.velocities[b.current], 5 * 16, bytemuck::cast_slice(&nan));
        ctx.queue.write_buffer(
            b.positions[b.current],
            9 * 16,
            bytemuck::cast_slice(&inf[..3]),
        );
        for _ in 0..10 {
            sim.step(1.0 / 60.0);
        }
        let s = read(&sim);
        assert!(s.recovered >= 2, "{solver:?}: recovered {}", s.recovered);
        let container = sim.container();
        for p in &s.particles {
            assert!(
                p.position.is_finite() && p.velocity.is_finite() && p.density.is_finite(),
                "{solver:?}: particle {} is not finite: {p:?}",
                p.id
            );
            assert!(
                container.contains(p.position),
                "{solver:?}: {p:?} left the tank"
            );
        }
    }
}

/// PBF's iterations stop where the twin's do: on the dam break as it starts, the GPU applies
/// as many iterations as the twin (or one fewer or more, where rounding puts the compression
/// a hair either side of the tolerance), stops short of the cap, and says so in its
/// statistics, which come back a frame later without stalling it.
#[test]
fn iterations_stop_where_the_twin_stops() {
    let ctx = common::gpu();
    let (state, params) = sized_preset("dam-break", 3000);
    let mut gpu = on_gpu(&ctx, &state, &params);
    let mut cpu = on_cpu(&state, &params);
    for frame in 0..6 {
        gpu.step(1.0 / 60.0);
        cpu.step(1.0 / 60.0);
        gpu.wait_idle();
        read(&gpu);
        let (g, c) = (gpu.solve(), cpu.solve().unwrap());
        println!("frame {frame}: GPU {g:?}, twin {c:?}");
        let g = g.expect("the GPU's statistics came back");
        assert_eq!(g.substeps, c.substeps);
        assert!(
            g.iterations.abs_diff(c.iterations) <= g.substeps,
            "frame {frame}: {} iterations on the GPU, {} on the twin",
            g.iterations,
            c.iterations
        );
        assert_eq!(g.capped, 0, "frame {frame}: the GPU stopped at the cap");
        assert!(g.error[0] <= params.density_tolerance * 0.01);
        assert!((g.error[1] - c.error[1]).abs() < 0.005);
    }
    // WCSPH has no iterations to tell of.
    let wcsph = Params {
        solver: Solver::Wcsph,
        ..params
    };
    let mut w = on_gpu(&ctx, &state, &wcsph);
    w.step(1.0 / 60.0);
    assert_eq!(w.solve(), None);
}
