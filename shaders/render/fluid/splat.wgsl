// Fluid splats: every particle as a sphere impostor, once into the depth target (nearest
// surface, view distance) and once, additively, into the thickness target.

@group(0) @binding(2) var<storage, read> pos: array<vec4<f32>>;

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> ImpostorQuad {
    return impostor_quad(pos[i].xyz, v);
}

struct DepthOut {
    @location(0) distance: f32,
    @builtin(frag_depth) depth: f32,
}

// The depth target's entry for the nearest surface at view-space `p`.
fn depth_out(p: vec3<f32>) -> DepthOut {
    let clip = view.proj * vec4<f32>(p, 1.0);
    var out: DepthOut;
    out.distance = -p.z;
    out.depth = clip.z / clip.w;
    return out;
}

@fragment
fn fs_depth(in: ImpostorQuad) -> DepthOut {
    let dir = normalize(in.on_quad);
    let hit = sphere_hit(dir, in.centre, view.particle_radius);
    if (hit.y < 0.0) {
        discard;
    }
    return depth_out(dir * hit.x);
}

@fragment
fn fs_thickness(in: ImpostorQuad) -> @location(0) vec4<f32> {
    let dir = normalize(in.on_quad);
    let hit = sphere_hit(dir, in.centre, view.particle_radius);
    if (hit.y < 0.0) {
        discard;
    }
    return vec4<f32>(hit.y, 0.0, 0.0, 1.0);
}

// Anisotropic splats: the same passes with each particle's ellipsoid
// (`anisotropy.wgsl`'s output) in place of its sphere.

struct Ellipsoid {
    centre: vec4<f32>,
    axis0: vec4<f32>,
    axis1: vec4<f32>,
    axis2: vec4<f32>,
}

@group(0) @binding(3) var<storage, read> shapes: array<Ellipsoid>;

struct EllipsoidSplat {
    @builtin(position) clip: vec4<f32>,
    @location(0) on_quad: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    // View-space principal axes, each as long as its radius, m.
    @location(2) @interpolate(flat) axis0: vec3<f32>,
    @location(3) @interpolate(flat) axis1: vec3<f32>,
    @location(4) @interpolate(flat) axis2: vec3<f32>,
}

@vertex
fn vs_ellipsoid(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> EllipsoidSplat {
    let e = shapes[i];
    let turn = mat3x3<f32>(view.view[0].xyz, view.view[1].xyz, view.view[2].xyz);
    let r = view.particle_radius;
    let a0 = turn * e.axis0.xyz * r;
    let a1 = turn * e.axis1.xyz * r;
    let a2 = turn * e.axis2.xyz * r;
    let bound = max(length(a0), max(length(a1), length(a2)));
    let c = (view.view * vec4<f32>(e.centre.xyz, 1.0)).xyz;
    let q = impostor_point(c, quad_corner(v), bound);
    return EllipsoidSplat(view.proj * vec4<f32>(q, 1.0), q, c, a0, a1, a2);
}

// For the ray from the eye along unit `dir`: the distance to the ellipsoid's near side and
// the chord through it, or a negative chord when the ray misses. In the frame where the
// ellipsoid is the unit sphere (coordinates along each axis over its length).
fn ellipsoid_hit(dir: vec3<f32>, s: EllipsoidSplat) -> vec2<f32> {
    let to_unit = transpose(mat3x3<f32>(
        s.axis0 / dot(s.axis0, s.axis0),
        s.axis1 / dot(s.axis1, s.axis1),
        s.axis2 / dot(s.axis2, s.axis2),
    ));
    let o = to_unit * (-s.centre);
    let d = to_unit * dir;
    let a = dot(d, d);
    let b = dot(o, d);
    let disc = b * b - a * (dot(o, o) - 1.0);
    if (disc < 0.0) {
        return vec2<f32>(0.0, -1.0);
    }
    let root = sqrt(disc);
    return vec2<f32>((-b - root) / a, 2.0 * root / a);
}

@fragment
fn fs_depth_ellipsoid(in: EllipsoidSplat) -> DepthOut {
    let dir = normalize(in.on_quad);
    let hit = ellipsoid_hit(dir, in);
    if (hit.y < 0.0) {
        discard;
    }
    return depth_out(dir * hit.x);
}

@fragment
fn fs_thickness_ellipsoid(in: EllipsoidSplat) -> @location(0) vec4<f32> {
    let hit = ellipsoid_hit(normalize(in.on_quad), in);
    if (hit.y < 0.0) {
        discard;
    }
    return vec4<f32>(hit.y, 0.0, 0.0, 1.0);
}
