#version 300 es
// One particle (or sphere obstacle) as a camera-facing quad around its centre; the fragment
// shader carves the sphere out of it.
layout(location = 0) in vec2 corner;
layout(location = 1) in vec3 centre;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_radius;
out vec2 v_uv;
out vec3 v_centre;

void main() {
    vec4 c = u_view * vec4(centre, 1.0);
    v_centre = c.xyz;
    v_uv = corner;
    gl_Position = u_projection * (c + vec4(corner * u_radius, 0.0, 0.0));
}
