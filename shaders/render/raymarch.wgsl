// Ray marching of the density volume: each pixel's ray enters the lattice's box, skips the
// occupancy blocks whose largest density lies below the iso level, steps by the field's
// distance estimate (long in thin water, short near the surface), refines the first crossing
// by bisection, and shades it in the water's material with the gradient as normal and the
// distance the ray then travels inside the water as thickness.

@group(0) @binding(9) var scene_depth: texture_depth_2d;
@group(0) @binding(11) var volume: texture_3d<f32>;
@group(0) @binding(12) var occupancy: texture_3d<f32>;

const BISECTIONS: u32 = 6u;
// Steps, and their length in samples, of the walk through the water for its thickness.
const THICKNESS_STEPS: u32 = 24u;
const THICKNESS_STEP: f32 = 1.5;

// Density (x) and gradient (yzw) at world position p, filtered.
fn field(p: vec3<f32>) -> vec4<f32> {
    let uvw = (lattice(p) + 0.5) / vec3<f32>(vol.dims.xyz);
    return textureSampleLevel(volume, linear_clamp, uvw, 0.0);
}

fn unproject(ndc: vec2<f32>, depth: f32) -> vec3<f32> {
    let p = vol.inv_view_proj * vec4<f32>(ndc, depth, 1.0);
    return p.xyz / p.w;
}

// Where the ray o + t·d leaves occupancy block b, t in world units.
fn block_exit(o: vec3<f32>, d: vec3<f32>, t: f32, b: vec3<f32>) -> f32 {
    let size = f32(vol.blocks.w) * vol.origin.w;
    let lo = vol.origin.xyz + b * size;
    let far = select(lo, lo + size, d > vec3<f32>(0.0));
    let safe = select(d, vec3<f32>(1e-8), abs(d) < vec3<f32>(1e-8));
    let ts = (far - o) / safe;
    return max(min(ts.x, min(ts.y, ts.z)), t);
}

struct Hit {
    t: f32,
    found: bool,
    steps: u32,
}

fn march(o: vec3<f32>, d: vec3<f32>, t_start: f32, t_end: f32) -> Hit {
    let cell = vol.origin.w;
    let top = vec3<i32>(vol.blocks.xyz) - 1;
    var t = t_start;
    // The last point known to lie outside the water.
    var outside = t_start;
    var hit = Hit(t_end, false, 0u);
    for (var i = 0u; i < vol.max_steps && t <= t_end; i++) {
        hit.steps = i + 1u;
        let p = o + d * t;
        let b = floor(lattice(p) / f32(vol.blocks.w));
        let occupied = textureLoad(occupancy, clamp(vec3<i32>(b), vec3<i32>(0), top), 0).r;
        if (occupied < vol.iso) {
            // Nothing in this block reaches the iso level, its faces included.
            outside = block_exit(o, d, t, b);
            t = outside + 0.01 * cell;
            continue;
        }
        let s = field(p);
        if (s.x >= vol.iso) {
            var lo = outside;
            var hi = t;
            for (var k = 0u; k < BISECTIONS; k++) {
                let mid = 0.5 * (lo + hi);
                if (field(o + d * mid).x >= vol.iso) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hit.t = hi;
            hit.found = true;
            return hit;
        }
        outside = t;
        let slope = max(length(s.yzw), 1e-3);
        t += clamp(0.8 * (vol.iso - s.x) / slope, 0.25 * cell, f32(vol.blocks.w) * cell);
    }
    return hit;
}

// How far the ray runs inside the water after entering it at t.
fn thickness_from(o: vec3<f32>, d: vec3<f32>, t: f32, t_end: f32) -> f32 {
    let step = THICKNESS_STEP * vol.origin.w;
    var inside = 0.0;
    for (var k = 1u; k <= THICKNESS_STEPS; k++) {
        let s = t + f32(k) * step;
        if (s > t_end || field(o + d * s).x < vol.iso) {
            break;
        }
        inside += step;
    }
    return inside + 0.5 * step;
}

@fragment
fn fs_main(in: FullScreen) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let behind = textureLoad(scene_colour, px, 0).rgb;
    let ndc = vec2<f32>(in.uv.x * 2.0 - 1.0, 1.0 - in.uv.y * 2.0);
    let o = view.eye.xyz;
    let d = normalize(unproject(ndc, 0.5) - unproject(ndc, 0.0));
    // The scene's depth along the ray: what is solid hides the water behind it.
    let scene = textureLoad(scene_depth, px, 0);
    let t_scene = select(1e30, dot(unproject(ndc, scene) - o, d), scene < 1.0);
    let lo = vol.origin.xyz;
    let hi = lo + vec3<f32>(vol.dims.xyz - 1u) * vol.origin.w;
    let safe = select(d, vec3<f32>(1e-8), abs(d) < vec3<f32>(1e-8));
    let t0 = (lo - o) / safe;
    let t1 = (hi - o) / safe;
    let near = min(t0, t1);
    let far = max(t0, t1);
    let t_in = max(max(near.x, max(near.y, near.z)), 0.0);
    let t_out = min(min(far.x, min(far.y, far.z)), t_scene);
    var hit = Hit(0.0, false, 0u);
    if (t_in < t_out) {
        hit = march(o, d, t_in, t_out);
    }
    if (!hit.found) {
        let off = debug_surface(0.0, vec3<f32>(0.0), 0.0);
        return output(select(behind, off.rgb, off.a > 0.0), 1.0);
    }
    let p = o + d * hit.t;
    let g = field(p).yzw;
    let n = select(-d, -normalize(g), dot(g, g) > 1e-12);
    let n_view = (view.view * vec4<f32>(n, 0.0)).xyz;
    let thickness = thickness_from(o, d, hit.t, t_out);
    let z = -(view.view * vec4<f32>(p, 1.0)).z;
    let debug = debug_surface(z, n_view, thickness);
    if (debug.a > 0.0) {
        return output(debug.rgb, 1.0);
    }
    return output(water(p, n, n_view, in.uv, thickness), 1.0);
}
