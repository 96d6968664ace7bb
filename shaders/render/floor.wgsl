// A checkered floor under the container that fades into the background, so depth and
// scale read at a glance; under the water, in the water's shadow and its caustics.

// Metres of water between the sun and each point (`shadow.wgsl`, then blurred).
@group(0) @binding(1) var shadow_map: texture_2d<f32>;
@group(0) @binding(2) var shadow_sampler: sampler;

// The share of the floor's light that comes from the sun (the rest is the sky's).
const SUN_SHARE: f32 = 0.6;
// How far a sunbeam turns inside the water per unit of surface slope: 1 − 1/n for water.
const BEND: f32 = 0.25;

struct FloorPoint {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

// Floor extent around the container, in container sizes.
const FLOOR_REACH: f32 = 4.0;

@vertex
fn vs_main(@builtin(vertex_index) v: u32) -> FloorPoint {
    let corner = quad_corner(v);
    let centre = 0.5 * (view.box_min.xyz + view.box_max.xyz);
    let reach = FLOOR_REACH * max(view.box_max.x - view.box_min.x, view.box_max.z - view.box_min.z);
    // Just under the container's floor, so the particles resting on it are never hidden.
    let y = view.box_min.y - 0.002 * reach;
    let p = vec3<f32>(centre.x + corner.x * reach, y, centre.z + corner.y * reach);
    var out: FloorPoint;
    out.clip = view.view_proj * vec4<f32>(p, 1.0);
    out.world = p;
    return out;
}

// The water's metres along the sun's ray at shadow-map position uv.
fn water_at(uv: vec2<f32>) -> f32 {
    return textureSampleLevel(shadow_map, shadow_sampler, uv, 0.0).r;
}

// Sunlight reaching floor point p through the water, relative to open floor: absorbed by
// Beer–Lambert over the water it crossed, and focused or spread by the curvature of the
// surface above (the water's height is its thickness): a beam falling a depth t turns by
// BEND × the slope, so neighbouring beams converge under a crest and part under a trough,
// and the light per area scales by 1 / |1 + BEND · t · ∇²t|, at most 4×.
fn sunlight(p: vec3<f32>) -> vec3<f32> {
    let c = view.light_view_proj * vec4<f32>(p, 1.0);
    let uv = vec2<f32>(c.x * 0.5 + 0.5, 0.5 - c.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0))) {
        return vec3<f32>(1.0);
    }
    let t = water_at(uv);
    if (t <= 0.0) {
        return vec3<f32>(1.0);
    }
    // The curvature over four texels (about two particle spacings at the page's software
    // budget), so it follows the surface's waves rather than its particles; in uv and in
    // metres (uv spans 2 clip units).
    let step = 4.0 / f32(textureDimensions(shadow_map).x);
    let metres = step * 2.0 / view.shadow.w;
    let around = water_at(uv + vec2<f32>(step, 0.0)) + water_at(uv - vec2<f32>(step, 0.0))
        + water_at(uv + vec2<f32>(0.0, step)) + water_at(uv - vec2<f32>(0.0, step));
    let laplacian = (around - 4.0 * t) / (metres * metres);
    // Past a focus the beams cross and spread again: the area scales by the magnitude.
    let focus = 1.0 / max(abs(1.0 + BEND * t * laplacian), 0.25);
    return exp(-view.shadow.rgb * t) * focus;
}

// The floor at `in` in `sunlight` (1 in the open).
fn floor_colour(in: FloorPoint, sunlight: vec3<f32>) -> vec4<f32> {
    let size = view.box_max.xyz - view.box_min.xyz;
    let cell = max(size.x, size.z) / 16.0;
    let c = floor(in.world.xz / cell);
    let checker = f32((i32(c.x) + i32(c.y)) & 1);
    let centre = 0.5 * (view.box_min.xz + view.box_max.xz);
    let reach = FLOOR_REACH * max(size.x, size.z);
    let fade = 1.0 - smoothstep(0.2 * reach, reach, length(in.world.xz - centre));
    let inside = all(in.world.xz >= view.box_min.xz) && all(in.world.xz <= view.box_max.xz);
    let base = mix(vec3<f32>(0.045, 0.05, 0.06), vec3<f32>(0.075, 0.08, 0.09), checker);
    let tint = select(base, base * vec3<f32>(0.8, 0.95, 1.15), inside);
    let lit = tint * (1.0 - SUN_SHARE + SUN_SHARE * sunlight);
    return output(mix(BACKGROUND, lit, fade), 1.0);
}

// Two entry points rather than a branch on a uniform: a software rasteriser runs both sides
// of a branch, so with shadows off the floor would still pay for reading the map.
@fragment
fn fs_main(in: FloorPoint) -> @location(0) vec4<f32> {
    return floor_colour(in, vec3<f32>(1.0));
}

@fragment
fn fs_shadowed(in: FloorPoint) -> @location(0) vec4<f32> {
    return floor_colour(in, sunlight(in.world));
}
