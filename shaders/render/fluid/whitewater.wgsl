// Whitewater (Ihmsen et al. 2012, "Unified spray, foam and bubbles for particle-based
// fluids"): diffuse particles shed where the water traps air, where a crest breaks and where
// it moves fast, then carried by the water without pushing back. Three entry points over one
// set of bindings, run in order each stepped frame; `render::fluid::whitewater` is the CPU
// twin, pass for pass.

@group(0) @binding(3) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> list: array<u32>;
@group(0) @binding(5) var<storage, read_write> surface: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> diffuse: array<Diffuse>;
@group(0) @binding(7) var<storage, read_write> head: atomic<u32>;
@group(0) @binding(8) var<uniform> ww: WhitewaterParams;

const TAU: f32 = 6.2831855;

// Ihmsen's radially symmetric weight, 1 − r/h.
fn falloff(d: vec3<f32>) -> f32 {
    return max(1.0 - length(d) * params.inv_h, 0.0);
}

// PCG (Jarzynski & Olano 2020): integer hashing gives the twin the same numbers.
fn pcg(v: u32) -> u32 {
    let s = v * 747796405u + 2891336453u;
    let w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}

// A number in [0, 1) for particle i's k-th spawn, channel c, this frame.
fn random(i: u32, k: u32, c: u32) -> f32 {
    return f32(pcg(ww.seed ^ pcg(i ^ pcg(k * 8u + c))) >> 8u) / 16777216.0;
}

// Ihmsen's Φ: 0 below lo, 1 above hi, linear between.
fn ramp(x: f32, lo: f32, hi: f32) -> f32 {
    return (min(x, hi) - min(x, lo)) / (hi - lo);
}

fn fluid_count() -> u32 {
    return min(ww.count, params.particle_count);
}

fn listed(i: u32) -> u32 {
    return min(list[i], MAX_NEIGHBOURS);
}

// Each fluid particle's outward surface normal (w = 1), or zeros inside the water.
@compute @workgroup_size(WORKGROUP_SIZE)
fn surface_normals(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= fluid_count()) { return; }
    let xi = pred[i].xyz;
    var away = vec3<f32>(0.0);
    var total = 0.0;
    let n = listed(i);
    for (var k = 1u; k <= n; k++) {
        let d = xi - pred[list[k * params.list_stride + i]].xyz;
        let w = falloff(d);
        away += w * d;
        total += w;
    }
    // Inside, the neighbours' offsets cancel; at the surface their weighted mean is a fair
    // part of h, pointing out of the water.
    let m = length(away);
    var s = vec4<f32>(0.0);
    if (total > 0.0 && m > WHITEWATER_SURFACE * total * params.h) {
        s = vec4<f32>(away / m, 1.0);
    }
    surface[i] = s;
}

// Sheds diffuse particles from each fluid particle's trapped-air and wave-crest potentials,
// scaled by its kinetic energy, into the ring's next free slots.
@compute @workgroup_size(WORKGROUP_SIZE)
fn spawn(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= fluid_count()) { return; }
    let xi = pred[i].xyz;
    let vi = vel[i].xyz;
    if (!is_finite3(xi) || !is_finite3(vi)) {
        return;
    }
    let energy = ramp(0.5 * dot(vi, vi), ww.energy_min, ww.energy_max);
    if (energy <= 0.0) {
        return;
    }
    let ni = surface[i];
    var trapped = 0.0;
    var crest = 0.0;
    let n = listed(i);
    for (var k = 1u; k <= n; k++) {
        let j = list[k * params.list_stride + i];
        let d = xi - pred[j].xyz;
        let w = falloff(d);
        let r = length(d);
        let vij = vi - vel[j].xyz;
        let s = length(vij);
        // Two bits of water closing on each other trap air between them.
        if (r > 0.0 && s > 0.0) {
            trapped += s * (1.0 - dot(vij / s, d / r)) * w;
        }
        // Normals that fan out behind the surface mark a convex crest.
        let nj = surface[j];
        if (ni.w > 0.0 && nj.w > 0.0 && dot(d, ni.xyz) > 0.0) {
            crest += (1.0 - dot(ni.xyz, nj.xyz)) * w;
        }
    }
    let speed = length(vi);
    let dir = vi / speed;
    // A crest breaks only where the water moves out through its surface.
    if (dot(dir, ni.xyz) < WHITEWATER_FACING) {
        crest = 0.0;
    }
    let rate = ww.trapped_air_rate * ramp(trapped, ww.trapped_air_min, ww.trapped_air_max)
        + ww.wave_crest_rate * ramp(crest, ww.wave_crest_min, ww.wave_crest_max);
    let count = min(u32(energy * rate * ww.dt + random(i, 0u, 0u)), WHITEWATER_MAX_SPAWN);
    if (count == 0u) {
        return;
    }
    let first = atomicAdd(&head, count);
    // Spread over a disc across the particle's motion and along this frame's path.
    let side = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(dir.y) > 0.9);
    let e1 = normalize(cross(dir, side));
    let e2 = cross(dir, e1);
    for (var k = 0u; k < count; k++) {
        let a = TAU * random(i, k, 1u);
        let across = cos(a) * e1 + sin(a) * e2;
        let r = 0.5 * params.h * sqrt(random(i, k, 2u));
        let x = xi + r * across + random(i, k, 3u) * ww.dt * vi;
        let life = ww.lifetime * (0.5 + random(i, k, 4u));
        let v = vi + WHITEWATER_SPREAD * speed * across;
        diffuse[(first + k) % ww.capacity] = Diffuse(vec4<f32>(x, life), vec4<f32>(v, 0.0));
    }
}

// Moves every live diffuse particle by what surrounds it: spray flies, foam rides the
// water, bubbles rise through it.
@compute @workgroup_size(WORKGROUP_SIZE)
fn advect(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if (k >= ww.capacity) { return; }
    let p = diffuse[k];
    if (!(p.pos.w > 0.0)) {
        return;
    }
    let x = p.pos.xyz;
    let c = cell_of(x);
    var around = 0u;
    var total = 0.0;
    var flow = vec3<f32>(0.0);
    for (var row = 0; row < ROWS; row++) {
        let range = row_range(c, row);
        for (var j = range.x; j < range.y; j++) {
            if (near(j, x) >= 0.0) {
                let w = falloff(x - pred[j].xyz);
                around++;
                total += w;
                flow += w * vel[j].xyz;
            }
        }
    }
    var v = p.vel.xyz;
    var kind = 1.0;
    if (around < WHITEWATER_SPRAY_BELOW) {
        kind = 0.0;
        v += ww.dt * params.gravity.xyz;
    } else if (around > WHITEWATER_BUBBLE_ABOVE) {
        kind = 2.0;
        v += -ww.buoyancy * ww.dt * params.gravity.xyz + ww.drag * (flow / total - v);
    } else {
        v = flow / total;
    }
    let moved = x + ww.dt * v;
    // The tank's walls stop whitewater as they stop the water.
    let held = clamp(moved, params.box_min.xyz, params.box_max.xyz);
    v = select(v, vec3<f32>(0.0), held != moved);
    // A tank has no open sea for spray and bubbles to leave to, so every kind ages.
    var life = p.pos.w - ww.dt;
    if (!is_finite3(moved) || !is_finite3(v)) {
        life = 0.0;
    }
    diffuse[k] = Diffuse(vec4<f32>(held, life), vec4<f32>(v, kind));
}
