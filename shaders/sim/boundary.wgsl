// The boundary model (`src/sim/boundary.rs`, its CPU twin, says why): every solid's share Γ
// of a particle's kernel, exact for planes and balls, from the octant table for box edges
// and corners, fitted to the fill lattice; its gradient; and the walls' friction and pull.
// Needs `obstacles` (collide.wgsl or obstacles_block.wgsl) and `params`.

// The octant table's (T, ∂T/∂a) at TABLE_NODES³ nodes over [0, 1]³ (in h), then the adhesion
// profile over Γ ∈ [0, ½] in x.
@group(0) @binding(11) var<storage, read> boundary_table: array<vec2<f32>>;

struct Share {
    gamma: f32,
    grad: vec3<f32>,
}

// Γ and dΓ/dt of the half-space beyond a plane at distance t ≥ 0 (in h).
fn half_space(t: f32) -> vec2<f32> {
    if (t >= 1.0) {
        return vec2<f32>(0.0);
    }
    let a2 = t * t;
    let g = (2.0 - 5.0 * t) * 0.25 + a2 * t * (2.5 + t * (-2.5 + 0.75 * t));
    let dg = -1.25 + a2 * (7.5 + t * (-10.0 + 3.75 * t));
    return vec2<f32>(g, dg);
}

// ∫ₐᵇ (1 − s)² s^k ds for k = 1, 2, 3.
fn moments_at(s: f32) -> vec3<f32> {
    let s2 = s * s;
    return vec3<f32>(
        s2 * (0.5 + s * (-2.0 / 3.0 + 0.25 * s)),
        s2 * s * (1.0 / 3.0 + s * (-0.5 + 0.2 * s)),
        s2 * s2 * (0.25 + s * (-0.4 + s / 6.0)),
    );
}

// Γ and dΓ/dD of a ball of radius r whose centre is d away (both in h).
fn ball(d_in: f32, r: f32) -> vec2<f32> {
    let d = max(d_in, 1e-6);
    let u = d - r;
    if (u >= 1.0) {
        return vec2<f32>(0.0);
    }
    let inner = clamp(-u, 0.0, 1.0);
    var g = 30.0 * (moments_at(inner).y - moments_at(0.0).y);
    let lo = abs(u);
    let hi = min(d + r, 1.0);
    var dg = 0.0;
    if (lo < hi) {
        let m = moments_at(hi) - moments_at(lo);
        g += 7.5 * ((r + d) / d * (m.y - u * m.x) - (m.z - u * m.y) / d);
        dg = -7.5 * ((1.0 + (r / d) * (r / d)) * m.x - m.z / (d * d));
    }
    return vec2<f32>(g, dg);
}

// (T, ∂T/∂a) at p ∈ [0, 1]³, trilinear between nodes.
fn octant(p: vec3<f32>) -> vec2<f32> {
    let n = TABLE_NODES;
    let top = f32(n - 1u);
    let s = clamp(p * top, vec3<f32>(0.0), vec3<f32>(top));
    let c = min(floor(s), vec3<f32>(top - 1.0));
    let f = s - c;
    let i = vec3<u32>(c);
    let base = i.x + n * (i.y + n * i.z);
    let dy = n;
    let dz = n * n;
    let x00 = mix(boundary_table[base], boundary_table[base + 1u], f.x);
    let x10 = mix(boundary_table[base + dy], boundary_table[base + dy + 1u], f.x);
    let x01 = mix(boundary_table[base + dz], boundary_table[base + dz + 1u], f.x);
    let x11 = mix(boundary_table[base + dy + dz], boundary_table[base + dy + dz + 1u], f.x);
    return mix(mix(x00, x10, f.y), mix(x01, x11, f.y), f.z);
}

// The adhesion profile at Γ, linear between entries.
fn adhesion_at(gamma: f32) -> f32 {
    let top = f32(ADHESION_NODES - 1u);
    let s = clamp(gamma * 2.0 * top, 0.0, top);
    let i = min(floor(s), top - 1.0);
    let base = TABLE_NODES * TABLE_NODES * TABLE_NODES + u32(i);
    return mix(boundary_table[base].x, boundary_table[base + 1u].x, s - i);
}

// A plane's (or a ball's) Γ and slope less the lattice's offset, never below zero.
fn offset_share(g: vec2<f32>) -> vec2<f32> {
    if (g.x > params.boundary_offset) {
        return vec2<f32>(g.x - params.boundary_offset, g.y);
    }
    return vec2<f32>(0.0);
}

// ∫ over x_k > t_k for the `n` cut axes (t in `t`), fitted to the lattice: its value in w and
// its derivatives in each t in xyz.
fn orthant(n: u32, t: vec3<f32>) -> vec4<f32> {
    if (n == 0u) {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    if (n == 1u) {
        let g = offset_share(half_space(t.x));
        return vec4<f32>(g.y, 0.0, 0.0, g.x);
    }
    if (n == 2u) {
        let p = octant(vec3<f32>(t.x, t.y, 0.0));
        let q = octant(vec3<f32>(t.y, t.x, 0.0));
        let k = 2.0 * params.boundary_edge;
        return vec4<f32>(k * p.y, k * q.y, 0.0, k * p.x);
    }
    let p = octant(t);
    let q = octant(vec3<f32>(t.y, t.x, t.z));
    let r = octant(vec3<f32>(t.z, t.y, t.x));
    let k = params.boundary_corner;
    return vec4<f32>(k * p.y, k * q.y, k * r.y, k * p.x);
}

// A factor of the box's indicator along one axis: coef · 1[s·x > t], or coef alone (s = 0).
struct Term {
    coef: f32,
    t: f32,
    s: f32,
}

// ∫ over the box lo..hi (in h, relative to the particle) of the kernel (w) and its gradient
// with respect to the particle's position, per h (xyz).
fn box_share(lo: vec3<f32>, hi: vec3<f32>) -> vec4<f32> {
    var terms: array<Term, 9>;
    var count = vec3<u32>(0u);
    for (var axis = 0u; axis < 3u; axis++) {
        let l = lo[axis];
        let u = hi[axis];
        var found: array<Term, 3>;
        var k = 0u;
        if (l >= 0.0) {
            found[0] = Term(1.0, l, 1.0);
            found[1] = Term(-1.0, u, 1.0);
            k = 2u;
        } else if (u <= 0.0) {
            found[0] = Term(1.0, -u, -1.0);
            found[1] = Term(-1.0, -l, -1.0);
            k = 2u;
        } else {
            found[0] = Term(1.0, 0.0, 0.0);
            found[1] = Term(-1.0, -l, -1.0);
            found[2] = Term(-1.0, u, 1.0);
            k = 3u;
        }
        var kept = 0u;
        for (var m = 0u; m < k; m++) {
            let f = found[m];
            if (f.s == 0.0 || f.t < 1.0) {
                terms[3u * axis + kept] = f;
                kept++;
            }
        }
        count[axis] = kept;
    }
    var out = vec4<f32>(0.0);
    for (var a = 0u; a < count.x; a++) {
        for (var b = 0u; b < count.y; b++) {
            for (var c = 0u; c < count.z; c++) {
                var f = array<Term, 3>(terms[a], terms[3u + b], terms[6u + c]);
                var cut = vec3<f32>(0.0);
                var axes = vec3<u32>(0u);
                var signs = vec3<f32>(0.0);
                var n = 0u;
                for (var axis = 0u; axis < 3u; axis++) {
                    if (f[axis].s != 0.0) {
                        cut[n] = f[axis].t;
                        axes[n] = axis;
                        signs[n] = f[axis].s;
                        n++;
                    }
                }
                let coef = f[0].coef * f[1].coef * f[2].coef;
                let g = orthant(n, cut);
                out.w += coef * g.w;
                for (var m = 0u; m < n; m++) {
                    out[axes[m]] -= coef * signs[m] * g[m];
                }
            }
        }
    }
    return out;
}

// The tank's and every obstacle's share at x, summed.
fn boundary(x: vec3<f32>) -> Share {
    let inv_h = params.inv_h;
    let lo = params.box_min.xyz;
    let hi = params.box_max.xyz;
    var out = Share(0.0, vec3<f32>(0.0));
    let near = min(x - lo, hi - x);
    if (min(near.x, min(near.y, near.z)) < params.h) {
        let g = box_share((lo - x) * inv_h, (hi - x) * inv_h);
        out.gamma += 1.0 - g.w;
        out.grad -= g.xyz * inv_h;
    }
    for (var k = 0u; k < obstacle_count(x); k++) {
        let o = obstacles.items[k];
        if (o.a.w > 0.5) {
            let d = x - o.a.xyz;
            let dist = length(d);
            let radius = o.b.x;
            if (dist - radius >= params.h || dist <= 1e-6 * params.h) {
                continue;
            }
            let g = offset_share(ball(dist * inv_h, radius * inv_h));
            out.gamma += g.x;
            out.grad += d * (g.y * inv_h / dist);
        } else {
            let bmin = max(o.a.xyz, lo);
            let bmax = min(o.b.xyz, hi);
            let outside = max(max(bmin - x, x - bmax), vec3<f32>(0.0));
            let size = bmax - bmin;
            if (length(outside) >= params.h || min(size.x, min(size.y, size.z)) <= 0.0) {
                continue;
            }
            let g = box_share((bmin - x) * inv_h, (bmax - x) * inv_h);
            out.gamma += g.w;
            out.grad += g.xyz * inv_h;
        }
    }
    return out;
}

// The walls' friction (the velocity along them damped at `wall_friction`, fully at contact)
// and adhesion (a pull along ∇Γ by the adhesion profile).
fn walls(x: vec3<f32>, v_in: vec3<f32>) -> vec3<f32> {
    var v = v_in;
    if (params.wall_friction <= 0.0 && params.adhesion <= 0.0) {
        return v;
    }
    let wall = boundary(x);
    let len = length(wall.grad);
    if (wall.gamma <= 0.0 || len <= 0.0) {
        return v;
    }
    let n = wall.grad / len;
    let along = v - dot(v, n) * n;
    v -= min(params.wall_friction * params.dt * min(2.0 * wall.gamma, 1.0), 1.0) * along;
    return v + (params.adhesion * params.dt * adhesion_at(wall.gamma)) * n;
}
