// For the passes that work on each neighbour as a pair with the particle: the `visit(j)`
// that `for_each_neighbour` calls, handing every neighbour still within reach (h) at the
// current positions (`pred`), the particle itself included, to the pass's `visit_pair(j, p)`.
// A listed neighbour that the iterations have moved out of reach contributes nothing.

struct Pair {
    // Unit vector from the neighbour to the particle, squared distance, q = 1 − r/h.
    dir: vec3<f32>,
    r2: f32,
    q: f32,
}

fn visit(j: u32) {
    let r2 = near(j, x_i.xyz);
    if (r2 < 0.0) { return; }
    let xj = pred[j];
    let r = sqrt(r2);
    visit_pair(j, Pair(pair_dir(x_i.xyz - xj.xyz, r, x_i.w, xj.w), r2, 1.0 - r * params.inv_h));
}
