//! Physical validation of both solvers' default parameters on the GPU (lavapipe on CI).

mod common;

use common::read;
use tidepool::scene::{preset, Scene, DAM_COLUMN};
use tidepool::sim::{InitialState, Params, Setup, Simulation, Solver};

const FRAME: f32 = 1.0 / 60.0;

/// The scene refilled at `spacing` (smoothing radius 2× the spacing) on the test GPU.
fn solver_for(
    mut scene: Scene,
    spacing: f32,
    solver: Solver,
) -> (Simulation, InitialState, Params) {
    scene.spacing = spacing;
    scene.params.smoothing_radius = 2.0 * spacing;
    scene.params.solver = solver;
    let (state, params) = scene.build().unwrap();
    let sim = Simulation::gpu(&common::gpu(), &Setup::new(state.clone(), params.clone())).unwrap();
    (sim, state, params)
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

/// Martin & Moyce (1952), square column (n² = 1, a = 2¼ in): surge front Z = x/a against
/// T = t·√(2g/a), as tabulated in their paper.
const MARTIN_MOYCE: [(f32, f32); 15] = [
    (0.0, 1.0),
    (0.41, 1.11),
    (0.84, 1.22),
    (1.19, 1.44),
    (1.43, 1.67),
    (1.63, 1.89),
    (1.83, 2.11),
    (1.98, 2.33),
    (2.20, 2.56),
    (2.32, 2.78),
    (2.51, 3.00),
    (2.65, 3.22),
    (2.83, 3.44),
    (2.98, 3.67),
    (3.11, 3.89),
];

/// Linear interpolation in a table of `(t, z)` sorted by `t`.
fn interpolate(table: &[(f32, f32)], t: f32) -> f32 {
    let i = table.iter().position(|s| s.0 >= t).unwrap();
    if i == 0 {
        return table[0].1;
    }
    let ((t0, z0), (t1, z1)) = (table[i - 1], table[i]);
    z0 + (z1 - z0) * (t - t0) / (t1 - t0)
}

/// The surge front of the dam-break column filled at `spacing`, in column lengths, at
/// T = 1, 2, 3. The front is the furthest particle of the body (density above half ρ0, so
/// spray is not the front) plus half a spacing: the water's edge lies half a spacing beyond
/// the last particle's centre, as it does at the start.
fn dam_break_front(which: Solver, spacing: f32) -> ([f32; 3], Vec<(f32, f32)>) {
    let (mut solver, _, params) = solver_for(preset("dam-break").unwrap(), spacing, which);
    let rest = params.rest_density;
    let a = DAM_COLUMN;
    let t_scale = (2.0 * 9.81 / a).sqrt();
    let mut samples = vec![(0.0, 1.0)];
    while solver.time() as f32 * t_scale < 3.1 {
        solver.step(FRAME);
        let s = read(&solver);
        let front = s
            .particles
            .iter()
            .zip(solver.measure_density(&s))
            .filter(|(_, rho)| *rho > 0.5 * rest)
            .map(|(p, _)| p.position.x)
            .fold(0.0f32, f32::max)
            + 0.5 * spacing;
        samples.push((solver.time() as f32 * t_scale, front / a));
    }
    ([1.0, 2.0, 3.0].map(|t| interpolate(&samples, t)), samples)
}

/// An SVG chart of the fronts against the experiment, written under `artifacts/` (the
/// README shows the copies in `docs/`).
fn plot(which: Solver, runs: &[(f32, Vec<(f32, f32)>)]) {
    let (w, h, pad) = (520.0, 340.0, 44.0);
    let x = |t: f32| pad + t / 3.2 * (w - 1.5 * pad);
    let y = |z: f32| h - pad - (z - 1.0) / 3.0 * (h - 1.6 * pad);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for t in 0..=3 {
        svg += &format!(
            "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{t}</text>\n",
            x(t as f32), y(1.0), y(4.0), h - pad + 16.0
        );
    }
    for z in 1..=4 {
        svg += &format!(
            "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{z}</text>\n",
            x(0.0), y(z as f32), x(3.2), x(0.0) - 6.0, y(z as f32) + 4.0
        );
    }
    svg += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">T = t·√(2g/a)</text>\n<text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">front Z = x/a</text>\n",
        x(1.6), h - 6.0, y(2.5), y(2.5)
    );
    for (i, (per_column, samples)) in runs.iter().enumerate() {
        let colour = ["#7aa6d8", "#1f4e9c"][i % 2];
        let points: Vec<String> = samples
            .iter()
            .map(|&(t, z)| format!("{:.1},{:.1}", x(t), y(z)))
            .collect();
        svg += &format!(
            "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>\n<text x=\"{}\" y=\"{}\" fill=\"{colour}\">{}, {per_column:.0} particles per column</text>\n",
            points.join(" "),
            x(0.1),
            y(4.0) + 16.0 * (i as f32 + 1.0),
            which.name().to_uppercase(),
        );
    }
    for &(t, z) in &MARTIN_MOYCE {
        svg += &format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"#d04020\"/>\n",
            x(t),
            y(z)
        );
    }
    svg += &format!(
        "<text x=\"{}\" y=\"{}\" fill=\"#d04020\">● Martin &amp; Moyce (1952)</text>\n</svg>\n",
        x(0.1),
        y(4.0) + 16.0 * (runs.len() as f32 + 1.0)
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("artifacts");
    std::fs::create_dir_all(&dir).unwrap();
    let name = format!("dam-break-front-{}.svg", which.name());
    std::fs::write(dir.join(&name), svg).unwrap();
}

/// At 20 particles per column height the front is within ±10% of the experiment at T = 1, 2
/// and 3; at 15 it trails further (the leading tongue is only a particle or two thick), and
/// the worst error falls as the resolution rises.
fn front_follows_martin_moyce(which: Solver) {
    let mut worst = Vec::new();
    let mut runs = Vec::new();
    for spacing in [0.02, 0.015] {
        let (z, samples) = dam_break_front(which, spacing);
        runs.push((DAM_COLUMN / spacing, samples));
        let mut err = 0.0f32;
        for (t, z) in [1.0, 2.0, 3.0].into_iter().zip(z) {
            let lab = interpolate(&MARTIN_MOYCE, t);
            let e = (z - lab) / lab;
            println!(
                "{which:?}, {:.0} particles per column: T = {t}: Z = {z:.2}, Martin & Moyce {lab:.2} ({:+.1}%)",
                DAM_COLUMN / spacing,
                100.0 * e
            );
            err = err.max(e.abs());
        }
        worst.push(err);
    }
    plot(which, &runs);
    println!(
        "{which:?}: worst front error {:.1}% → {:.1}%",
        100.0 * worst[0],
        100.0 * worst[1]
    );
    assert!(
        worst[1] < 0.10,
        "{which:?}: front off by {:.1}%",
        100.0 * worst[1]
    );
    assert!(
        worst[1] < worst[0],
        "{which:?}: the error did not fall with resolution: {worst:?}"
    );
}

#[test]
fn dam_break_front_follows_martin_moyce_pbf() {
    front_follows_martin_moyce(Solver::Pbf);
}

#[test]
fn dam_break_front_follows_martin_moyce_wcsph() {
    front_follows_martin_moyce(Solver::Wcsph);
}

/// A dam break in a short tank runs to rest: particles conserved, finite and inside, kinetic
/// energy after 2.5 s under 2% of its peak, and the settled fluid at rest density (median
/// within 1%; the free-surface and wall layers, which lack neighbours, are under-dense by
/// construction and pull the mean down, not the median).
#[test]
fn dam_break_settles_at_rest_density_pbf() {
    dam_break_settles(Solver::Pbf);
}

#[test]
fn dam_break_settles_at_rest_density_wcsph() {
    dam_break_settles(Solver::Wcsph);
}

fn dam_break_settles(which: Solver) {
    let mut scene = preset("dam-break").unwrap();
    scene.container.max[0] = 0.6;
    let (mut solver, state, params) = solver_for(scene, 0.025, which);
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
    println!("{which:?} kinetic energy: peak {peak:.3} J, after 2.5 s {last:.4} J; {energy:.3?}");
    assert!(
        last < 0.02 * peak,
        "{which:?}: kinetic energy did not decay below 2% of its peak: {energy:?}"
    );
    let rho = median(solver.measure_density(&s));
    let err = (rho - params.rest_density) / params.rest_density;
    println!(
        "{which:?} settled median density {rho:.1} kg/m³ ({:+.2}%)",
        100.0 * err
    );
    assert!(err.abs() < 0.01, "{which:?}: settled median density {rho}");
}

/// A tank filled at rest stays at rest: no particle drifts off, and the water keeps its
/// rest density (median within 1%) rather than slowly compressing or boiling.
#[test]
fn settled_pool_stays_at_rest_density_pbf() {
    settled_pool(Solver::Pbf);
}

#[test]
fn settled_pool_stays_at_rest_density_wcsph() {
    settled_pool(Solver::Wcsph);
}

fn settled_pool(which: Solver) {
    let (mut solver, _, params) = solver_for(preset("pool").unwrap(), 0.025, which);
    for _ in 0..60 {
        solver.step(FRAME);
    }
    let s = read(&solver);
    let rho = median(solver.measure_density(&s));
    let err = (rho - params.rest_density) / params.rest_density;
    let speed = s
        .particles
        .iter()
        .map(|p| p.velocity.length())
        .fold(0.0f32, f32::max);
    println!(
        "{which:?} pool after 1 s: median density {rho:.1} kg/m³ ({:+.2}%), max speed {speed:.3} m/s",
        100.0 * err
    );
    assert!(err.abs() < 0.01, "{which:?}: median density {rho}");
    assert!(
        speed < 0.3,
        "{which:?}: a resting pool moves at {speed} m/s"
    );
}
