// Bilateral depth smoothing: a tap counts fully at the centre's depth give or take how far a
// surface may recede over its distance (`slack`), and less the further beyond that it lies,
// on the scale of the depth range (a few particle radii), so separate surfaces do not mix.

fn weigh(z: f32, zc: f32, slack: f32) -> vec2<f32> {
    let dz = max(abs(z - zc) - slack, 0.0);
    let same = exp(-dz * dz / (2.0 * fluid.depth_range * fluid.depth_range));
    return vec2<f32>(z, select(0.0, same, z > 0.0));
}
