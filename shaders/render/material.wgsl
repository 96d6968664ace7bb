// The water's material, the same for every method that draws a surface: Schlick Fresnel
// between a reflected procedural sky and the refracted scene behind, Beer–Lambert absorption
// by the distance travelled inside the water, and GGX specular from the sun. Also the debug
// views every surface method shares.

@group(0) @binding(3) var scene_colour: texture_2d<f32>;
@group(0) @binding(8) var linear_clamp: sampler;

const PI: f32 = 3.14159265;
// Water's reflectance at normal incidence.
const F0: f32 = 0.02;
const ROUGHNESS: f32 = 0.06;
const SUN: vec3<f32> = vec3<f32>(6.0, 5.6, 5.0);

fn sky(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.y, -1.0, 1.0);
    let horizon = vec3<f32>(0.55, 0.65, 0.78);
    let zenith = vec3<f32>(0.08, 0.22, 0.5);
    let ground = vec3<f32>(0.05, 0.05, 0.06);
    var c = mix(horizon, zenith, pow(max(up, 0.0), 0.6));
    c = mix(c, ground, smoothstep(0.0, -0.25, up));
    let sun = pow(max(dot(dir, normalize(view.light_dir.xyz)), 0.0), 600.0);
    return c + SUN * sun;
}

fn ggx_specular(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>) -> f32 {
    let h = normalize(v + l);
    let nl = max(dot(n, l), 0.0);
    let nv = max(dot(n, v), 1e-4);
    let nh = max(dot(n, h), 0.0);
    let a2 = ROUGHNESS * ROUGHNESS * ROUGHNESS * ROUGHNESS;
    let d = a2 / (PI * pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
    let k = ROUGHNESS * ROUGHNESS * 0.5;
    let g = (nl / (nl * (1.0 - k) + k)) * (nv / (nv * (1.0 - k) + k));
    let f = F0 + (1.0 - F0) * pow(1.0 - max(dot(h, v), 0.0), 5.0);
    return d * g * f / (4.0 * nv);
}

// The lit water at world position p with unit normal n (n_view in view space), over the
// scene at uv, seen through `thickness` metres of water.
fn water(p: vec3<f32>, n: vec3<f32>, n_view: vec3<f32>, uv: vec2<f32>, thickness: f32) -> vec3<f32> {
    let v = normalize(view.eye.xyz - p);
    let l = normalize(view.light_dir.xyz);
    let fresnel = F0 + (1.0 - F0) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    let reflected = sky(reflect(-v, n));
    // The scene behind, displaced along the normal as thicker water bends it further.
    let offset = n_view.xy * vec2<f32>(1.0, -1.0) * fluid.refraction * min(thickness, 0.5);
    let refracted = textureSampleLevel(scene_colour, linear_clamp, uv + offset, 0.0).rgb;
    let transmittance = exp(-fluid.absorption.rgb * thickness);
    let scattered = fluid.water_colour.rgb * (0.25 + 0.75 * max(dot(n, l), 0.0));
    let body = refracted * transmittance + scattered * (1.0 - transmittance);
    let specular = SUN * ggx_specular(n, v, l) * max(dot(n, l), 0.0);
    return mix(body, reflected, fresnel) + specular;
}

// Near is bright: view distance over twice the eye's distance to the tank's centre.
fn debug_depth(z: f32) -> vec3<f32> {
    if (z <= 0.0) {
        return BACKGROUND;
    }
    let centre = 0.5 * (view.box_min.xyz + view.box_max.xyz);
    return vec3<f32>(1.0 - clamp(z / (2.0 * length(view.eye.xyz - centre)), 0.0, 1.0));
}

fn debug_normals(n_view: vec3<f32>, hit: bool) -> vec3<f32> {
    return select(BACKGROUND, n_view * 0.5 + 0.5, hit);
}

fn debug_thickness(t: f32) -> vec3<f32> {
    return vec3<f32>(1.0 - exp(-t * 4.0));
}

// A surface method's debug view of one pixel (view distance z, 0 where nothing was hit), or
// alpha 0 when the debug view is off. The smoothed depth of the screen-space chain is the
// depth itself for a surface taken from the field.
fn debug_surface(z: f32, n_view: vec3<f32>, thickness: f32) -> vec4<f32> {
    switch (fluid.debug_view) {
        case 1u, 2u: { return vec4<f32>(debug_depth(z), 1.0); }
        case 3u: { return vec4<f32>(debug_normals(n_view, z > 0.0), 1.0); }
        case 4u: { return vec4<f32>(debug_thickness(thickness), 1.0); }
        default: { return vec4<f32>(0.0); }
    }
}
