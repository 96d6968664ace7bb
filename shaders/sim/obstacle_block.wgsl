// The static obstacles as every pass that collides with them or feels their boundary binds
// them.

@group(0) @binding(9) var<uniform> obstacles: Obstacles;

// How many obstacles a loop at position `x` visits: every one, for any position that is a
// number. The bound is read through `x` so that it is not a uniform alone: Mesa 22's lavapipe
// specialises a pipeline on the uniforms that bound its loops, and where that unrolls a loop
// it compiles the pipeline again each time it is bound (twice a PBF iteration), which made a
// scene with obstacles ten times slower there. The one bit pattern that reads none is a NaN
// that no arithmetic makes.
fn obstacle_count(x: vec3<f32>) -> u32 {
    return select(obstacles.count, 0u, bitcast<u32>(x.y) == 0xffffffffu);
}
