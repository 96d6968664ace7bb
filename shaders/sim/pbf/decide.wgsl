// Between PBF's λ pass and its correction: whether the iterations may stop. One thread.
// `begin` opens a substep: every iteration's workgroups, nothing to copy. `decide` judges the
// λ pass just run: converged (mean and largest error within the tolerances) stops before its
// correction, the cap after it; either way the later iterations dispatch nothing, and the
// copy that moves the result into place runs when an odd number of corrections left it in
// the scratch buffer.

// Indirect dispatch arguments: the iterations' (x, 1, 1), then the copy's.
@group(0) @binding(13) var<storage, read_write> args: array<u32, 6>;

@compute @workgroup_size(1)
fn begin() {
    atomicStore(&solve.sum_lo, 0u);
    atomicStore(&solve.sum_hi, 0u);
    atomicStore(&solve.max_units, 0u);
    solve.judged = 0u;
    solve.done = 0u;
    solve.applied = 0u;
    solve.capped = 0u;
    args[0] = (params.particle_count + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    args[3] = 0u;
}

@compute @workgroup_size(1)
fn decide() {
    if (solve.done != 0u) {
        return;
    }
    solve.judged += 1u;
    let total = f32(atomicLoad(&solve.sum_hi)) * 4294967296.0 + f32(atomicLoad(&solve.sum_lo));
    let most = atomicLoad(&solve.max_units);
    let n = f32(params.particle_count);
    solve.last_mean = total / (ERROR_SCALE * n);
    solve.last_max = f32(most) / ERROR_SCALE;
    let converged = total <= params.tolerance * ERROR_SCALE * n
        && f32(most) <= params.tolerance_max * ERROR_SCALE;
    if (converged) {
        solve.applied = solve.judged - 1u;
        solve.done = 1u;
        args[0] = 0u;
    } else {
        solve.applied = solve.judged;
        if (solve.judged >= params.max_iterations) {
            solve.done = 1u;
            solve.capped = 1u;
        }
    }
    if (solve.done != 0u) {
        solve.frame_substeps += 1u;
        solve.frame_iterations += solve.applied;
        solve.frame_capped += solve.capped;
    }
    let groups = (params.particle_count + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    args[3] = select(0u, groups, (solve.applied & 1u) == 1u);
    atomicStore(&solve.sum_lo, 0u);
    atomicStore(&solve.sum_hi, 0u);
    atomicStore(&solve.max_units, 0u);
}
