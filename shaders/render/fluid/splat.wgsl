// Fluid splats: every particle as a sphere impostor, once into the depth target (nearest
// surface, view distance) and once, additively, into the thickness target.

@group(0) @binding(2) var<storage, read> pos: array<vec4<f32>>;

struct Splat {
    @builtin(position) clip: vec4<f32>,
    @location(0) on_quad: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> Splat {
    let quad = impostor_quad(pos[i].xyz, v);
    return Splat(quad.clip, quad.on_quad, quad.centre);
}

struct DepthOut {
    @location(0) distance: f32,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_depth(in: Splat) -> DepthOut {
    let dir = normalize(in.on_quad);
    let hit = sphere_hit(dir, in.centre, view.particle_radius);
    if (hit.y < 0.0) {
        discard;
    }
    let p = dir * hit.x;
    let clip = view.proj * vec4<f32>(p, 1.0);
    var out: DepthOut;
    out.distance = -p.z;
    out.depth = clip.z / clip.w;
    return out;
}

@fragment
fn fs_thickness(in: Splat) -> @location(0) vec4<f32> {
    let dir = normalize(in.on_quad);
    let hit = sphere_hit(dir, in.centre, view.particle_radius);
    if (hit.y < 0.0) {
        discard;
    }
    return vec4<f32>(hit.y, 0.0, 0.0, 1.0);
}
