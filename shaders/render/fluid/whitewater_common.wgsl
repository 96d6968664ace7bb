// What the whitewater passes share: the diffuse particles and their tuning.

struct Diffuse {
    // xyz: position, m; w: seconds left to live (≤ 0: a free slot).
    pos: vec4<f32>,
    // xyz: velocity, m/s; w: kind, 0 spray, 1 foam, 2 bubble.
    vel: vec4<f32>,
}

struct WhitewaterParams {
    // Fluid particles the solver listed.
    count: u32,
    // Slots in the ring of diffuse particles: the budget.
    capacity: u32,
    // Changes every stepped frame, so each frame draws fresh random numbers.
    seed: u32,
    _pad0: u32,
    // Simulated seconds since the previous frame.
    dt: f32,
    // Diffuse particles a fluid particle sheds per second at full potential.
    trapped_air_rate: f32,
    wave_crest_rate: f32,
    // Mean seconds a diffuse particle lives.
    lifetime: f32,
    // Where each potential starts and saturates (Ihmsen's τ_min, τ_max).
    trapped_air_min: f32,
    trapped_air_max: f32,
    wave_crest_min: f32,
    wave_crest_max: f32,
    // Kinetic energy per kilogram, J/kg.
    energy_min: f32,
    energy_max: f32,
    // Bubbles: upward push as a multiple of gravity, and the share of the gap to the
    // water's velocity closed per frame.
    buoyancy: f32,
    drag: f32,
}
