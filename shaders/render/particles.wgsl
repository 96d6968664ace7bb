// Particles as camera-facing sphere impostors, pulled from the solver's buffers by instance:
// each fragment intersects its sphere exactly, so silhouettes and depth are those of a ball.

@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;

struct Impostor {
    @builtin(position) clip: vec4<f32>,
    // View-space point on the quad, and the sphere's view-space centre.
    @location(0) on_quad: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    @location(2) @interpolate(flat) colour: vec3<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> Impostor {
    let quad = impostor_quad(pos[i].xyz, v);
    let colour = colormap(length(vel[i].xyz) / view.speed_range);
    return Impostor(quad.clip, quad.on_quad, quad.centre, colour);
}

struct Shaded {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: Impostor) -> Shaded {
    let r = view.particle_radius;
    let dir = normalize(in.on_quad);
    let hit_t = sphere_hit(dir, in.centre, r);
    if (hit_t.y < 0.0) {
        discard;
    }
    let hit = dir * hit_t.x;
    let n = (hit - in.centre) / r;
    let l = normalize((view.view * vec4<f32>(view.light_dir.xyz, 0.0)).xyz);
    let diffuse = max(dot(n, l), 0.0);
    let half_vec = normalize(l - dir);
    let specular = pow(max(dot(n, half_vec), 0.0), 48.0) * 0.35;
    let lit = in.colour * (0.35 + 0.65 * diffuse) + vec3<f32>(specular);
    let clip = view.proj * vec4<f32>(hit, 1.0);
    var out: Shaded;
    out.colour = output(lit, 1.0);
    out.depth = clip.z / clip.w;
    return out;
}
