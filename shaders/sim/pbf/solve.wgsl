// The state of one substep's convergent iterations, which the λ passes accumulate, the decide
// pass reads between iterations, and the velocity pass and the frame's statistics read after:
// every iteration is encoded, and those after convergence dispatch no workgroups.

struct SolveState {
    // Σ of this λ pass's error units (64 bits in two words) and their largest.
    sum_lo: atomic<u32>,
    sum_hi: atomic<u32>,
    max_units: atomic<u32>,
    // λ passes judged so far this substep; 1 once it has stopped; corrections applied.
    judged: u32,
    done: u32,
    applied: u32,
    // 1 when it stopped at the cap (its last correction applied).
    capped: u32,
    _pad0: u32,
    // This frame's: substeps, corrections applied, substeps that stopped at the cap, and the
    // mean and largest compression measured last.
    frame_substeps: u32,
    frame_iterations: u32,
    frame_capped: u32,
    _pad1: u32,
    last_mean: f32,
    last_max: f32,
    _pad2: u32,
    _pad3: u32,
}

@group(0) @binding(12) var<storage, read_write> solve: SolveState;
