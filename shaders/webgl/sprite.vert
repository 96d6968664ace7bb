#version 300 es
// One particle (or sphere obstacle) as a camera-facing quad around its centre; the fragment
// shader carves the sphere out of it. The particles share one radius (a constant attribute),
// each obstacle has its own.
layout(location = 0) in vec2 corner;
layout(location = 1) in vec3 centre;
layout(location = 2) in float radius;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec2 v_uv;
out vec3 v_centre;
out float v_radius;

void main() {
    vec4 c = u_view * vec4(centre, 1.0);
    v_centre = c.xyz;
    v_uv = corner;
    v_radius = radius;
    gl_Position = u_projection * (c + vec4(corner * radius, 0.0, 0.0));
}
