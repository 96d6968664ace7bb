// Bilateral Gaussian depth smoothing: weights fall off with pixel distance and with depth
// difference, so separate surfaces stay apart.

fn weigh(z: f32, zc: f32, spatial: f32) -> vec2<f32> {
    let dz = z - zc;
    return vec2<f32>(z, spatial * exp(-dz * dz / (2.0 * fluid.depth_range * fluid.depth_range)));
}
