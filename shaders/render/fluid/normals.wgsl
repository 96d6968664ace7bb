// Normals from the smoothed depth. Along each axis a neighbour lies on the same surface when
// its depth is within the filters' depth range (a few particle radii) of this pixel's: with
// both on it the central difference, with one the one-sided difference toward it, so a normal
// never mixes two surfaces and never flips between sides from one pixel to the next. With
// neither (a lone sliver), the smaller step.

@group(0) @binding(3) var depth: texture_2d<f32>;

fn depth_at(px: vec2<i32>) -> f32 {
    let size = vec2<i32>(textureDimensions(depth));
    if (any(px < vec2<i32>(0)) || any(px >= size)) {
        return 0.0;
    }
    return textureLoad(depth, px, 0).r;
}

// The tangent along `dir`, or zero when neither neighbour is fluid.
fn tangent(px: vec2<i32>, dir: vec2<i32>, p: vec3<f32>, zc: f32) -> vec3<f32> {
    let zf = depth_at(px + dir);
    let zb = depth_at(px - dir);
    let forward = view_position(vec2<f32>(px + dir), zf) - p;
    let backward = p - view_position(vec2<f32>(px - dir), zb);
    let on_f = zf > 0.0 && abs(zf - zc) < fluid.depth_range;
    let on_b = zb > 0.0 && abs(zb - zc) < fluid.depth_range;
    if (on_f && on_b) {
        return 0.5 * (forward + backward);
    }
    if (on_f || on_b) {
        return select(backward, forward, on_f);
    }
    if (zf > 0.0 && (zb <= 0.0 || abs(zf - zc) <= abs(zb - zc))) {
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
