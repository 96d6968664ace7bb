//! Physical validation of the default parameters on the GPU solver (lavapipe on CI).

mod common;

use common::read;
use tidepool::scene::{preset, Scene, DAM_COLUMN};
use tidepool::sim::{InitialState, Params, Setup, Simulation};

const FRAME: f32 = 1.0 / 60.0;

/// The scene refilled at `spacing` (smoothing radius 2× the spacing) on the test GPU.
fn solver_for(mut scene: Scene, spacing: f32) -> (Simulation, InitialState, Params) {
    scene.spacing = spacing;
    scene.params.smoothing_radius = 2.0 * spacing;
    let (state, params) = scene.build().unwrap();
    let sim = Simulation::gpu(&common::gpu(), &Setup::new(state.clone(), params.clone())).unwrap();
    (sim, state, params)
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

/// Surge front of the collapsing column, in column lengths, against the laboratory data of
/// Martin & Moyce (1952, square column, n² = 1) in their time scale T = t·√(2g/a): the front
/// reaches Z ≈ 2.3 at T = 2 and Z ≈ 3.7 at T = 3. At 15 particles per column height the
/// SPH front trails the experiment by about 10%, so the bands are ±20%.
#[test]
fn dam_break_front_follows_martin_moyce() {
    let (mut solver, _, params) = solver_for(preset("dam-break").unwrap(), 0.02);
    let rest = params.rest_density;
    let a = DAM_COLUMN;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let mut samples = Vec::new();
    while solver.time() as f32 * t_scale < 3.3 {
        solver.step(FRAME);
        let s = read(&solver);
        // Spray (isolated particles) is not the front.
        let front = s
            .particles
            .iter()
            .filter(|p| p.density > 0.5 * rest)
            .map(|p| p.position.x)
            .fold(0.0f32, f32::max);
        samples.push((solver.time() as f32 * t_scale, front / a));
    }
    let at = |t: f32| {
        let i = samples.iter().position(|s| s.0 >= t).unwrap();
        let (t0, z0) = if i == 0 { (0.0, 1.0) } else { samples[i - 1] };
        let (t1, z1) = samples[i];
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    };
    for (t, lab) in [(2.0, 2.33), (3.0, 3.67)] {
        let z = at(t);
        println!("T = {t}: front Z = {z:.2} (Martin & Moyce {lab})");
        assert!(
            (z - lab).abs() < 0.2 * lab,
            "front at T = {t} is Z = {z:.2}, lab {lab}"
        );
    }
}

/// A dam break in a short tank runs to rest: particles conserved, finite and inside, kinetic
/// energy decays, and the settled fluid sits at rest density (median within 3%: the
/// free-surface layer and wall layer, which lack neighbours, are under-dense by construction).
#[test]
fn dam_break_settles_at_rest_density() {
    let mut scene = preset("dam-break").unwrap();
    scene.container.max[0] = 0.6;
    let (mut solver, state, params) = solver_for(scene, 0.025);
    let n = state.len();
    let container = solver.container();
    let mut energy = Vec::new();
    for frame in 0..150 {
        solver.step(FRAME);
        if frame % 10 == 9 {
            energy.push(read(&solver).kinetic_energy(solver.mass()));
        }
    }
    let s = read(&solver);
    assert_eq!(s.particles.len(), n);
    assert_eq!(s.recovered, 0, "no particle should ever need recovering");
    for p in &s.particles {
        assert!(p.position.is_finite() && p.velocity.is_finite());
        assert!(
            container.contains(p.position),
            "{:?} left the tank",
            p.position
        );
    }
    let peak = energy.iter().cloned().fold(0.0, f64::max);
    let last = *energy.last().unwrap();
    println!("kinetic energy: peak {peak:.3} J, after 2.5 s {last:.4} J; {energy:.3?}");
    assert!(
        last < 0.05 * peak,
        "kinetic energy did not decay: {energy:?}"
    );
    let rho = median(s.particles.iter().map(|p| p.density).collect());
    let err = (rho - params.rest_density) / params.rest_density;
    println!(
        "settled median density {rho:.1} kg/m³ ({:+.2}%)",
        100.0 * err
    );
    assert!(err.abs() < 0.03, "settled median density {rho}");
}

/// A tank filled at rest stays at rest: no particle drifts off, and the water keeps its
/// rest density (median within 1%) rather than slowly compressing or boiling.
#[test]
fn settled_pool_stays_at_rest_density() {
    let (mut solver, _, params) = solver_for(preset("pool").unwrap(), 0.025);
    for _ in 0..60 {
        solver.step(FRAME);
    }
    let s = read(&solver);
    let rho = median(s.particles.iter().map(|p| p.density).collect());
    let err = (rho - params.rest_density) / params.rest_density;
    let speed = s
        .particles
        .iter()
        .map(|p| p.velocity.length())
        .fold(0.0f32, f32::max);
    println!(
        "pool after 1 s: median density {rho:.1} kg/m³ ({:+.2}%), max speed {speed:.3} m/s",
        100.0 * err
    );
    assert!(err.abs() < 0.01, "median density {rho}");
    assert!(speed < 0.3, "a resting pool moves at {speed} m/s");
}
