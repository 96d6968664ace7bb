// Camera-facing sphere impostors, shared by the particle view and the fluid splats: a quad
// per particle, and the exact ray–sphere intersection per fragment.

// The quad is a little larger than the sphere so that perspective never clips its edge.
const QUAD_SCALE: f32 = 1.5;

// View-space quad corner for a sphere at view-space centre `c`: pulled toward the eye by r,
// so the quad lies in front of the whole sphere.
fn impostor_point(c: vec3<f32>, corner: vec2<f32>, r: f32) -> vec3<f32> {
    return c + vec3<f32>(corner * r * QUAD_SCALE, 0.0) + normalize(-c) * r;
}

// The quad corner `v` of the impostor for a particle at world position `world`, in clip and
// view space, with the sphere's view-space centre: all a vertex stage needs to hand on for a
// pass that draws plain spheres. Needs the view uniforms.
struct ImpostorQuad {
    @builtin(position) clip: vec4<f32>,
    @location(0) on_quad: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
}

fn impostor_quad(world: vec3<f32>, v: u32) -> ImpostorQuad {
    let c = (view.view * vec4<f32>(world, 1.0)).xyz;
    let q = impostor_point(c, quad_corner(v), view.particle_radius);
    return ImpostorQuad(view.proj * vec4<f32>(q, 1.0), q, c);
}

// For the ray from the eye along unit `dir`: the distance to the sphere's near side and the
// chord length through it, or a negative chord when the ray misses.
fn sphere_hit(dir: vec3<f32>, c: vec3<f32>, r: f32) -> vec2<f32> {
    let b = dot(dir, c);
    let disc = b * b - (dot(c, c) - r * r);
    if (disc < 0.0) {
        return vec2<f32>(0.0, -1.0);
    }
    let s = sqrt(disc);
    return vec2<f32>(b - s, 2.0 * s);
}
