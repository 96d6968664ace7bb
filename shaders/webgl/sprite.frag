#version 300 es
// A lit sphere impostor: its normal from the quad coordinate, its true depth written, so
// spheres intersect each other and the scene as real ones would.
precision highp float;
in vec2 v_uv;
in vec3 v_centre;
in float v_radius;
uniform mat4 u_projection;
uniform vec3 u_colour;
uniform vec3 u_light;
out vec4 colour;

void main() {
    float r2 = dot(v_uv, v_uv);
    if (r2 > 1.0) {
        discard;
    }
    vec3 n = vec3(v_uv, sqrt(1.0 - r2));
    vec4 clip = u_projection * vec4(v_centre + n * v_radius, 1.0);
    gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
    float diffuse = max(dot(n, u_light), 0.0);
    float specular = pow(max(dot(n, normalize(u_light + vec3(0.0, 0.0, 1.0))), 0.0), 48.0);
    float rim = pow(1.0 - n.z, 3.0);
    colour = vec4(u_colour * (0.3 + 0.7 * diffuse) + vec3(0.55 * specular + 0.2 * rim), 1.0);
}
