use tidepool::gpu::GpuContext;
use tidepool::scene::preset;
use tidepool::sim::Solver;
fn main() {
    let ctx = GpuContext::native().unwrap();
    let args: Vec<String> = std::env::args().collect();
    let mut scene = preset(&args[1]).unwrap();
    scene.spacing = 0.02;
    scene.params.smoothing_radius = 0.04;
    if let Some(k) = args.get(2) {
        scene.params.stiffness = k.parse().unwrap();
    }
    if let Some(k) = args.get(3) {
        scene.params.near_stiffness = k.parse().unwrap();
    }
    if let Some(k) = args.get(4) {
        scene.params.tension = k.parse().unwrap();
    }
    if let Some(k) = args.get(5) {
        scene.params.viscosity = k.parse().unwrap();
    }
    let (state, params) = scene.build().unwrap();
    let mut s = Solver::new(&ctx, &state, &params).unwrap();
    println!(
        "n={} mass={} plan={:?}",
        s.particle_count(),
        s.mass(),
        params.plan(1.0 / 60.0)
    );
    let a = 0.3f32;
    let t0 = std::time::Instant::now();
    for f in 0..60 {
        s.step(1.0 / 60.0);
        if f % 3 == 2 {
            let st = pollster::block_on(s.read_state()).unwrap();
            let front = st
                .particles
                .iter()
                .filter(|p| p.density > 500.0)
                .map(|p| p.position.x)
                .fold(0.0f32, f32::max);
            let tt = s.time() as f32 * (2.0 * 9.81 / a).sqrt();
            let rho: Vec<f32> = st.particles.iter().map(|p| p.density).collect();
            let mean = rho.iter().sum::<f32>() / rho.len() as f32;
            let maxr = rho.iter().cloned().fold(0.0, f32::max);
            println!(
                "t={:.3} T={:.2} Z={:.2} KE={:.4} rho_mean={:.1} rho_max={:.1} rec={}",
                s.time(),
                tt,
                front / a,
                st.kinetic_energy(s.mass()),
                mean,
                maxr,
                st.recovered
            );
        }
    }
    eprintln!("wall {:?}", t0.elapsed());
}
