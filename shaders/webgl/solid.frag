#version 300 es
// Lambert shading; `u_lit` 0 draws the colour flat (the tank's edges).
precision highp float;
in vec3 v_normal;
uniform vec3 u_colour;
uniform vec3 u_light;
uniform float u_lit;
out vec4 colour;

void main() {
    float diffuse = max(dot(normalize(v_normal), u_light), 0.0);
    colour = vec4(u_colour * mix(1.0, 0.35 + 0.65 * diffuse, u_lit), 1.0);
}
