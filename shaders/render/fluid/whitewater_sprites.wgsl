// Whitewater drawn over the shaded water: each live diffuse particle a soft, camera-facing
// sprite, hidden by solids in front of it and dimmed by the water in front of it.

@group(0) @binding(1) var<storage, read> diffuse: array<Diffuse>;
// The smoothed view distance of the water's surface, 0 where there is none.
@group(0) @binding(2) var surface_distance: texture_2d<f32>;
@group(0) @binding(3) var scene_depth: texture_depth_2d;

// How fast water in front dims whitewater, 1/m: bubbles a few centimetres down still show.
const UNDERWATER_FADE: f32 = 12.0;
// What whitewater seen through the water tints toward.
const UNDERWATER_TINT: vec3<f32> = vec3<f32>(0.55, 0.8, 0.95);
const WHITE: vec3<f32> = vec3<f32>(0.92, 0.95, 1.0);

struct Sprite {
    @builtin(position) clip: vec4<f32>,
    @location(0) corner: vec2<f32>,
    // x: view distance, m; y: opacity.
    @location(1) @interpolate(flat) look: vec2<f32>,
}

@vertex
fn vs_sprite(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> Sprite {
    let p = diffuse[i];
    let corner = quad_corner(v);
    if (!(p.pos.w > 0.0)) {
        // Every corner at one point: a free slot draws nothing.
        return Sprite(vec4<f32>(0.0, 0.0, 0.0, 1.0), corner, vec2<f32>(0.0));
    }
    let kind = u32(clamp(p.vel.w, 0.0, 2.0));
    // Spray is fine droplets, foam larger flecks, bubbles in between.
    let sizes = array<f32, 3>(0.35, 0.6, 0.45);
    let opacities = array<f32, 3>(0.55, 0.8, 0.5);
    let c = (view.view * vec4<f32>(p.pos.xyz, 1.0)).xyz;
    let q = c + vec3<f32>(corner * sizes[kind] * view.particle_radius, 0.0);
    // Fades out over its last half second rather than vanishing.
    let opacity = opacities[kind] * min(p.pos.w * 2.0, 1.0);
    return Sprite(view.proj * vec4<f32>(q, 1.0), corner, vec2<f32>(-c.z, opacity));
}

@fragment
fn fs_sprite(in: Sprite) -> @location(0) vec4<f32> {
    let r2 = dot(in.corner, in.corner);
    if (r2 >= 1.0) {
        discard;
    }
    let px = vec2<i32>(in.clip.xy);
    if (textureLoad(scene_depth, px, 0) < in.clip.z) {
        discard;
    }
    let soft = (1.0 - r2) * (1.0 - r2);
    var alpha = in.look.y * soft;
    var colour = WHITE;
    let water = textureLoad(surface_distance, px, 0).r;
    let under = in.look.x - water;
    // Seen through water, whitewater takes its colour and fades with depth.
    if (water > 0.0 && under > view.particle_radius) {
        alpha *= exp(-under * UNDERWATER_FADE);
        colour *= mix(vec3<f32>(1.0), UNDERWATER_TINT, min(under * UNDERWATER_FADE, 1.0));
    }
    let out = output(colour, 1.0);
    return vec4<f32>(out.rgb * alpha, alpha);
}
