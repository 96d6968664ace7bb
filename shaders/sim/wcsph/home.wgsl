// WCSPH's passes read the positions they were sorted at: the sorted position is the current one.
fn home(j: u32) -> vec3<f32> {
    return pred[j].xyz;
}
