// The static obstacles as every pass that collides with them or feels their boundary binds
// them.

@group(0) @binding(9) var<uniform> obstacles: Obstacles;
