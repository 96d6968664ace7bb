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
    let d = x_i.xyz - position(j);
    let r2 = reach(d);
    if (r2 < 0.0) { return; }
    let r = sqrt(r2);
    visit_pair(j, Pair(pair_dir(d, r, x_i.w, pred[j].w), r2, 1.0 - r * params.inv_h));
}
