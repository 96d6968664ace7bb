// The static obstacles, as the solver collides with them and the renderer draws them.
// Box: a = min corner (a.w = 0), b = max corner. Sphere: a = centre (a.w = 1), b.x = radius.

struct ObstacleGpu {
    a: vec4<f32>,
    b: vec4<f32>,
}

struct Obstacles {
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    items: array<ObstacleGpu, MAX_OBSTACLES>,
}
