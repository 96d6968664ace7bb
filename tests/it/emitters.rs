//! Emitters add particles at their rate until the budget and then stop, the same in the GPU
//! solver and the CPU twin; a moving wall makes waves and keeps the fluid inside; both with
//! each solver.

use crate::common;
use crate::common::per_solver;

use tidepool::scene::preset;
use tidepool::sim::emitter::MAX_EMITTERS;
use tidepool::sim::{Simulation, Solver};

per_solver!(emitter_fills =>
    an_emitter_fills_to_the_budget_and_stops_pbf, an_emitter_fills_to_the_budget_and_stops_wcsph);

fn emitter_fills(solver: Solver) {
    let ctx = common::gpu();
    // The fountain preset shrunk to a small basin, so both solvers run it quickly.
    let mut scene = preset("fountain").unwrap();
    scene.container.max = [0.3, 0.8, 0.3];
    scene.fluid[0].max = [0.3, 0.03, 0.3];
    scene.emitters[0].position = [0.15, 0.06, 0.15];
    scene.emitters[0].rate = 1000.0;
    scene.params.solver = solver;
    let rate = scene.emitters[0].rate;
    let start = scene.build().unwrap().0.len();
    // Room for 0.8 s of emission.
    scene.particles = Some((start as f32 + 0.8 * rate) as u32);
    let setup = scene.setup().unwrap();
    let capacity = setup.capacity;
    let mut gpu = Simulation::gpu(&ctx, &setup).unwrap();
    let mut cpu = Simulation::cpu(&setup).unwrap();
    let mut t = 0.0f64;
    let mut full_at = None;
    let mut top = 0.0f32;
    for frame in 0..70 {
        let plan = gpu.step(1.0 / 60.0);
        cpu.step(1.0 / 60.0);
        t += f64::from(plan.dt) * f64::from(plan.substeps);
        assert_eq!(gpu.particle_count(), cpu.particle_count());
        let emitted = gpu.particle_count() as usize - start;
        if frame == 40 {
            let s = pollster::block_on(gpu.read_state()).unwrap();
            top = s.particles.iter().map(|p| p.position.y).fold(0.0, f32::max);
        }
        if full_at.is_none() {
            if gpu.particle_count() as usize == capacity {
                full_at = Some(t);
            } else {
                // At its rate, give or take a layer of the nozzle (about 40 particles).
                let expected = f64::from(rate) * t;
                assert!(
                    (emitted as f64 - expected).abs() < 60.0,
                    "{solver:?}, frame {frame}: {emitted} emitted after {t:.3} s, expected {expected:.0}"
                );
            }
        }
    }
    let full_at = full_at.expect("the budget was never reached");
    assert!(
        (full_at - 0.8).abs() < 0.1,
        "{solver:?}: full after {full_at:.2} s"
    );
    assert_eq!(gpu.particle_count() as usize, capacity);
    assert!(gpu.emit(&[glam::Vec3::ONE], &[glam::Vec3::ZERO]) == 0);
    // While it ran, the jet rose well above the basin's 3 cm.
    assert!(top > 0.2, "{solver:?}: the fountain reached only {top} m");
    let s = pollster::block_on(gpu.read_state()).unwrap();
    assert_eq!(s.particles.len(), capacity);
    assert!(s.particles.iter().all(|p| p.position.is_finite()));
    let mut ids: Vec<u32> = s.particles.iter().map(|p| p.id).collect();
    ids.sort_unstable();
    assert!(
        ids.iter().enumerate().all(|(i, id)| *id as usize == i),
        "ids are not 0..n"
    );
}

per_solver!(moving_wall =>
    a_moving_wall_makes_waves_and_keeps_the_water_in_pbf,
    a_moving_wall_makes_waves_and_keeps_the_water_in_wcsph);

fn moving_wall(solver: Solver) {
    let ctx = common::gpu();
    let mut scene = preset("wave-tank").unwrap();
    scene.particles = Some(2500);
    scene.params.solver = solver;
    let setup = scene.setup().unwrap();
    let rest = setup.state.container;
    let mut gpu = Simulation::gpu(&ctx, &setup).unwrap();
    let mut widths = Vec::new();
    for _ in 0..60 {
        gpu.step(1.0 / 60.0);
        widths.push(gpu.container().max.x);
    }
    let (lo, hi) = widths
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), w| (a.min(*w), b.max(*w)));
    assert!(hi - lo > 0.15, "the wall moved only between {lo} and {hi}");
    let s = pollster::block_on(gpu.read_state()).unwrap();
    let c = gpu.container();
    assert!(s.particles.iter().all(|p| c.contains(p.position)));
    let fastest = s
        .particles
        .iter()
        .map(|p| p.velocity.length())
        .fold(0.0, f32::max);
    assert!(
        fastest > 0.1,
        "{solver:?}: the wall stirred the water only to {fastest} m/s"
    );
    gpu.set_moving_wall(None).unwrap();
    assert_eq!(gpu.container(), rest);
    assert!(gpu
        .set_moving_wall(Some(tidepool::sim::MovingWall {
            axis: 7,
            amplitude: 1.0,
            period: 1.0
        }))
        .is_err());
}

/// Eight nozzles of 5 m at 1 mm (a layer of about 78 million points each) in a scene whose
/// budget is small: the layers are bounded, the fill fits the budget, and the emitters stop
/// at the budget even in buffers kept larger (the builder's room).
#[test]
fn wide_fine_nozzles_fill_only_to_the_budget_never_the_buffers() {
    let mut scene = preset("fountain").unwrap();
    common::wide_fine_nozzles(&mut scene, [0.3, 0.3, 0.15], MAX_EMITTERS);
    scene.fluid[0].max = [0.02, 0.01, 0.02];
    scene.particles = Some(3_000);
    let mut setup = scene.setup().unwrap();
    assert_eq!(setup.capacity, 3_000);
    assert!(setup.state.len() <= 3_000);
    setup.room = 6_000;
    let mut sim = Simulation::cpu(&setup).unwrap();
    assert_eq!(sim.capacity(), 6_000);
    for _ in 0..3 {
        sim.step(1.0 / 60.0);
        assert!(sim.particle_count() <= 3_000, "{}", sim.particle_count());
    }
    assert_eq!(sim.particle_count(), 3_000, "the nozzles fill the budget");
    // A fill far past the budget at this spacing is made coarser until it fits.
    scene.fluid[0].max = [1.0, 0.2, 0.3];
    let (state, params) = scene.build().unwrap();
    assert!(
        state.len() <= 3_000 && state.len() > 2_000,
        "{}",
        state.len()
    );
    assert!(state.spacing > 0.001);
    assert_eq!(
        params.smoothing_radius / state.spacing,
        scene.params.smoothing_radius / scene.spacing
    );
}
