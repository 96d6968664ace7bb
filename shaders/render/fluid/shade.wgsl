// The water: Schlick Fresnel between a reflected procedural sky and the refracted scene
// behind, Beer–Lambert absorption through the thickness, and GGX specular from the sun. Or,
// for the debug views, one intermediate target.

@group(0) @binding(3) var scene_colour: texture_2d<f32>;
@group(0) @binding(4) var smoothed: texture_2d<f32>;
@group(0) @binding(5) var normals: texture_2d<f32>;
@group(0) @binding(6) var thickness: texture_2d<f32>;
@group(0) @binding(7) var raw_depth: texture_2d<f32>;
@group(0) @binding(8) var linear_clamp: sampler;
@group(0) @binding(9) var scene_depth: texture_depth_2d;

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

// Near is bright: view distance over twice the eye's distance to the tank's centre.
fn debug_depth(z: f32) -> vec3<f32> {
    if (z <= 0.0) {
        return BACKGROUND;
    }
    let centre = 0.5 * (view.box_min.xyz + view.box_max.xyz);
    return vec3<f32>(1.0 - clamp(z / (2.0 * length(view.eye.xyz - centre)), 0.0, 1.0));
}

@fragment
fn fs_main(in: FullScreen) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let behind = textureSampleLevel(scene_colour, linear_clamp, in.uv, 0.0).rgb;
    let z = textureLoad(smoothed, px, 0).r;
    let t = textureSampleLevel(thickness, linear_clamp, in.uv, 0.0).r;
    switch (fluid.debug_view) {
        case 1u: { return output(debug_depth(textureLoad(raw_depth, px, 0).r), 1.0); }
        case 2u: { return output(debug_depth(z), 1.0); }
        case 3u: {
            let n = textureLoad(normals, px, 0);
            return output(select(BACKGROUND, n.xyz * 0.5 + 0.5, n.w > 0.0), 1.0);
        }
        case 4u: { return output(vec3<f32>(1.0 - exp(-t * 4.0)), 1.0); }
        default: {}
    }
    if (z <= 0.0) {
        return output(behind, 1.0);
    }
    let p_view = view_position(vec2<f32>(px), z);
    // Something solid in front of the water (an obstacle) hides it.
    let fluid_clip = view.proj * vec4<f32>(p_view, 1.0);
    if (textureLoad(scene_depth, px, 0) < fluid_clip.z / fluid_clip.w) {
        return output(behind, 1.0);
    }
    let n_view = textureLoad(normals, px, 0).xyz;
    let n = normalize((fluid.inv_view * vec4<f32>(n_view, 0.0)).xyz);
    let p = (fluid.inv_view * vec4<f32>(p_view, 1.0)).xyz;
    let v = normalize(view.eye.xyz - p);
    let l = normalize(view.light_dir.xyz);
    let fresnel = F0 + (1.0 - F0) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    let reflected = sky(reflect(-v, n));
    // The scene behind, displaced along the normal as thicker water bends it further.
    let offset = n_view.xy * vec2<f32>(1.0, -1.0) * fluid.refraction * min(t, 0.5);
    let refracted = textureSampleLevel(scene_colour, linear_clamp, in.uv + offset, 0.0).rgb;
    let transmittance = exp(-fluid.absorption.rgb * t);
    let scattered = fluid.water_colour.rgb * (0.25 + 0.75 * max(dot(n, l), 0.0));
    let body = refracted * transmittance + scattered * (1.0 - transmittance);
    let specular = SUN * ggx_specular(n, v, l) * max(dot(n, l), 0.0);
    return output(mix(body, reflected, fresnel) + specular, 1.0);
}
