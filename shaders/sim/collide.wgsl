// Collision with the container and the static obstacles, shared by WCSPH's integrate pass
// and PBF's constraint iterations.

@group(0) @binding(9) var<uniform> obstacles: Obstacles;

struct Moved {
    x: vec3<f32>,
    u: vec3<f32>,
}

// Pushes a particle that ended inside an obstacle out through the nearest surface that
// keeps it in the tank, and reflects (damped) the velocity component that points inward.
// Where a sphere sits on a wall, a particle between them slides round the sphere along the
// wall instead of being pushed through it.
fn collide(x_in: vec3<f32>, u_in: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>) -> Moved {
    var x = clamp(x_in, lo, hi);
    var u = u_in;
    for (var k = 0u; k < obstacles.count; k++) {
        let o = obstacles.items[k];
        var normal = vec3<f32>(0.0);
        if (o.a.w > 0.5) {
            let c = o.a.xyz;
            let radius = o.b.x;
            let d = x - c;
            let r = length(d);
            if (r >= radius) {
                continue;
            }
            normal = select(vec3<f32>(0.0, 1.0, 0.0), d / r, r > 1e-6);
            var p = c + normal * radius;
            let out = (p < lo) | (p > hi);
            if (any(out)) {
                p = clamp(p, lo, hi);
                let fixed = select(vec3<f32>(0.0), p - c, out);
                var free = select(p - c, vec3<f32>(0.0), out);
                if (dot(free, free) < 1e-12) {
                    free = select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0, 0.0, 0.0), !out.x);
                }
                let left = radius * radius - dot(fixed, fixed);
                if (left > 0.0) {
                    p = c + fixed + free * sqrt(left / dot(free, free));
                }
                normal = normalize(p - c);
            }
            x = p;
        } else {
            if (any(x <= o.a.xyz) || any(x >= o.b.xyz)) {
                continue;
            }
            let to_min = x - o.a.xyz;
            let to_max = o.b.xyz - x;
            // The nearest face whose far side is still in the tank, in the order
            // -x, +x, -y, +y, -z, +z.
            var best = 3.4e38;
            var face = x;
            if (o.a.x >= lo.x && to_min.x < best) { best = to_min.x; normal = vec3<f32>(-1.0, 0.0, 0.0); face = vec3<f32>(o.a.x, x.y, x.z); }
            if (o.b.x <= hi.x && to_max.x < best) { best = to_max.x; normal = vec3<f32>(1.0, 0.0, 0.0); face = vec3<f32>(o.b.x, x.y, x.z); }
            if (o.a.y >= lo.y && to_min.y < best) { best = to_min.y; normal = vec3<f32>(0.0, -1.0, 0.0); face = vec3<f32>(x.x, o.a.y, x.z); }
            if (o.b.y <= hi.y && to_max.y < best) { best = to_max.y; normal = vec3<f32>(0.0, 1.0, 0.0); face = vec3<f32>(x.x, o.b.y, x.z); }
            if (o.a.z >= lo.z && to_min.z < best) { best = to_min.z; normal = vec3<f32>(0.0, 0.0, -1.0); face = vec3<f32>(x.x, x.y, o.a.z); }
            if (o.b.z <= hi.z && to_max.z < best) { best = to_max.z; normal = vec3<f32>(0.0, 0.0, 1.0); face = vec3<f32>(x.x, x.y, o.b.z); }
            x = face;
        }
        let vn = dot(u, normal);
        if (vn < 0.0) {
            u -= (1.0 + params.damping) * vn * normal;
        }
    }
    return Moved(x, u);
}
