#version 300 es
// The floor, box obstacles and tank edges, in world space.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_normal;

void main() {
    v_normal = mat3(u_view) * normal;
    gl_Position = u_projection * u_view * vec4(position, 1.0);
}
