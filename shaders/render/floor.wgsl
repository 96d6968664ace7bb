// A checkered floor under the container that fades into the background, so depth and
// scale read at a glance.

struct FloorPoint {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

// Floor extent around the container, in container sizes.
const FLOOR_REACH: f32 = 4.0;

@vertex
fn vs_main(@builtin(vertex_index) v: u32) -> FloorPoint {
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let centre = 0.5 * (view.box_min.xyz + view.box_max.xyz);
    let reach = FLOOR_REACH * max(view.box_max.x - view.box_min.x, view.box_max.z - view.box_min.z);
    // Just under the container's floor, so the particles resting on it are never hidden.
    let y = view.box_min.y - 0.002 * reach;
    let p = vec3<f32>(centre.x + corners[v].x * reach, y, centre.z + corners[v].y * reach);
    var out: FloorPoint;
    out.clip = view.view_proj * vec4<f32>(p, 1.0);
    out.world = p;
    return out;
}

@fragment
fn fs_main(in: FloorPoint) -> @location(0) vec4<f32> {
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
    return output(mix(BACKGROUND, tint, fade), 1.0);
}
