// Normals from the smoothed depth. Each axis takes the difference toward the neighbour whose
// depth is closer, so normals at an edge come from the surface the pixel is on rather than
// smearing across to what lies behind.

@group(0) @binding(3) var depth: texture_2d<f32>;

fn depth_at(px: vec2<i32>) -> f32 {
    let size = vec2<i32>(textureDimensions(depth));
    if (any(px < vec2<i32>(0)) || any(px >= size)) {
        return 0.0;
    }
    return textureLoad(depth, px, 0).r;
}

// The smaller-difference tangent along `dir`, or zero when neither neighbour is fluid.
fn tangent(px: vec2<i32>, dir: vec2<i32>, p: vec3<f32>, zc: f32) -> vec3<f32> {
    let zf = depth_at(px + dir);
    let zb = depth_at(px - dir);
    let forward = view_position(vec2<f32>(px + dir), zf) - p;
    let backward = p - view_position(vec2<f32>(px - dir), zb);
    let use_forward = zf > 0.0 && (zb <= 0.0 || abs(zf - zc) <= abs(zb - zc));
    if (use_forward) {
        return forward;
    }
    if (zb > 0.0) {
        return backward;
    }
    return vec3<f32>(0.0);
}

@fragment
fn fs_main(in: FullScreen) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let zc = depth_at(px);
    if (zc <= 0.0) {
        return vec4<f32>(0.0);
    }
    let p = view_position(vec2<f32>(px), zc);
    let dx = tangent(px, vec2<i32>(1, 0), p, zc);
    let dy = tangent(px, vec2<i32>(0, 1), p, zc);
    var n = cross(dy, dx);
    if (dot(n, n) < 1e-20) {
        // A lone pixel: face the camera.
        n = vec3<f32>(0.0, 0.0, 1.0);
    }
    n = normalize(n);
    // Pixel y grows downward, which flips the cross product: make n face the eye.
    if (dot(n, -p) < 0.0) {
        n = -n;
    }
    return vec4<f32>(n, 1.0);
}
