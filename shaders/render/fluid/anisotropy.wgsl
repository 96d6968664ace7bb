// Anisotropic splats (Yu & Turk 2013): each listed particle's ellipsoid from the weighted
// covariance of the neighbours the solver listed for it, its centre pulled toward their
// weighted mean. `render::fluid::anisotropy::ellipsoids` is the CPU twin, step for step.

struct Ellipsoid {
    // xyz: the smoothed centre, m.
    centre: vec4<f32>,
    // The principal axes (xyz), each as long as its radius in splat radii.
    axis0: vec4<f32>,
    axis1: vec4<f32>,
    axis2: vec4<f32>,
}

struct AnisotropyParams {
    // Particles drawn; those past the solver's `particle_count` were never listed.
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> list: array<u32>;
@group(0) @binding(3) var<storage, read_write> shapes: array<Ellipsoid>;
@group(0) @binding(4) var<uniform> shape: AnisotropyParams;

fn weight(d: vec3<f32>) -> f32 {
    let q = length(d) * params.inv_h;
    return max(1.0 - q * q * q, 0.0);
}

// Cyclic Jacobi rotation in the (p, q) plane, zeroing a[q][p]; v gathers the rotations, so
// its columns end as the eigenvectors.
fn rotate(a: ptr<function, mat3x3<f32>>, v: ptr<function, mat3x3<f32>>, p: u32, q: u32) {
    let apq = (*a)[q][p];
    if (abs(apq) < 1e-30) {
        return;
    }
    let theta = ((*a)[q][q] - (*a)[p][p]) / (2.0 * apq);
    let t = select(-1.0, 1.0, theta >= 0.0) / (abs(theta) + sqrt(theta * theta + 1.0));
    let c = 1.0 / sqrt(t * t + 1.0);
    let s = t * c;
    var j = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    j[p][p] = c;
    j[q][q] = c;
    j[q][p] = s;
    j[p][q] = -s;
    *a = transpose(j) * (*a) * j;
    *v = (*v) * j;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= shape.count) { return; }
    let xi = pos[i].xyz;
    var e = Ellipsoid(
        vec4<f32>(xi, 1.0),
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
    );
    let n = select(0u, list[i], i < params.particle_count);
    if (n < ANISOTROPY_MIN_NEIGHBOURS || n > MAX_NEIGHBOURS || !is_finite3(xi)) {
        shapes[i] = e;
        return;
    }
    // Offsets from x_i, so the sums keep their precision far from the origin.
    var total = 0.0;
    var mean = vec3<f32>(0.0);
    for (var k = 1u; k <= n; k++) {
        let d = pos[list[k * params.list_stride + i]].xyz - xi;
        let w = weight(d);
        total += w;
        mean += w * d;
    }
    mean /= total;
    var c = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var k = 1u; k <= n; k++) {
        let d = pos[list[k * params.list_stride + i]].xyz - xi;
        let w = weight(d) / total;
        let o = d - mean;
        c += mat3x3<f32>(o * (w * o.x), o * (w * o.y), o * (w * o.z));
    }
    var v = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    for (var sweep = 0u; sweep < ANISOTROPY_SWEEPS; sweep++) {
        rotate(&c, &v, 0u, 1u);
        rotate(&c, &v, 0u, 2u);
        rotate(&c, &v, 1u, 2u);
    }
    // Each radius follows the variance along its axis (Yu & Turk's Σ), the thinnest held
    // to a fraction of the widest; together they keep the sphere's volume.
    var spread = max(vec3<f32>(c[0][0], c[1][1], c[2][2]), vec3<f32>(0.0));
    let widest = max(spread.x, max(spread.y, spread.z));
    if (!(widest > 0.0)) {
        shapes[i] = e;
        return;
    }
    spread = max(spread, vec3<f32>(widest / ANISOTROPY_MAX_STRETCH));
    let radii = spread / pow(spread.x * spread.y * spread.z, 1.0 / 3.0);
    e.centre = vec4<f32>(xi + ANISOTROPY_SMOOTHING * mean, 1.0);
    e.axis0 = vec4<f32>(v[0] * radii.x, 0.0);
    e.axis1 = vec4<f32>(v[1] * radii.y, 0.0);
    e.axis2 = vec4<f32>(v[2] * radii.z, 0.0);
    shapes[i] = e;
}
