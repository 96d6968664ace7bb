// Obstacles drawn as solids: each one's bounding cube is rasterised, and every fragment
// ray-traces the exact box or sphere inside it, so silhouettes and depth are exact.

@group(0) @binding(1) var<uniform> obstacles: Obstacles;

struct Solid {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) index: u32,
}

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> Solid {
    var out: Solid;
    out.index = i;
    if (i >= obstacles.count) {
        // No such obstacle: a degenerate triangle outside the view.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.world = vec3<f32>(0.0);
        return out;
    }
    let o = obstacles.items[i];
    var lo = o.a.xyz;
    var hi = o.b.xyz;
    if (o.a.w > 0.5) {
        lo = o.a.xyz - vec3<f32>(o.b.x);
        hi = o.a.xyz + vec3<f32>(o.b.x);
    }
    // 12 triangles of the cube; corner bits are x, y, z.
    let corners = array<u32, 36>(
        0u, 2u, 1u, 1u, 2u, 3u,  4u, 5u, 6u, 5u, 7u, 6u,
        0u, 1u, 4u, 1u, 5u, 4u,  2u, 6u, 3u, 3u, 6u, 7u,
        0u, 4u, 2u, 2u, 4u, 6u,  1u, 3u, 5u, 3u, 7u, 5u,
    );
    let c = corners[v];
    let p = mix(lo, hi, vec3<f32>(f32(c & 1u), f32((c >> 1u) & 1u), f32((c >> 2u) & 1u)));
    out.clip = view.view_proj * vec4<f32>(p, 1.0);
    out.world = p;
    return out;
}

struct Shaded {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: Solid) -> Shaded {
    let o = obstacles.items[in.index];
    let eye = view.eye.xyz;
    let dir = normalize(in.world - eye);
    var t = -1.0;
    var n = vec3<f32>(0.0, 1.0, 0.0);
    if (o.a.w > 0.5) {
        let to_c = o.a.xyz - eye;
        let b = dot(dir, to_c);
        let disc = b * b - (dot(to_c, to_c) - o.b.x * o.b.x);
        if (disc >= 0.0) {
            t = b - sqrt(disc);
            n = normalize(eye + dir * t - o.a.xyz);
        }
    } else {
        let inv = 1.0 / dir;
        let t0 = (o.a.xyz - eye) * inv;
        let t1 = (o.b.xyz - eye) * inv;
        let near = min(t0, t1);
        let far = max(t0, t1);
        let enter = max(max(near.x, near.y), near.z);
        let leave = min(min(far.x, far.y), far.z);
        if (enter <= leave && leave > 0.0) {
            t = enter;
            n = -sign(dir) * step(near.yzx, near) * step(near.zxy, near);
        }
    }
    if (t <= 0.0) {
        discard;
    }
    let p = eye + dir * t;
    let l = normalize(view.light_dir.xyz);
    let stone = vec3<f32>(0.42, 0.36, 0.3);
    let lit = stone * (0.3 + 0.7 * max(dot(n, l), 0.0));
    let clip = view.view_proj * vec4<f32>(p, 1.0);
    var out: Shaded;
    out.colour = output(lit, 1.0);
    out.depth = clip.z / clip.w;
    return out;
}
