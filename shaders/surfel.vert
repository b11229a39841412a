layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in uint a_id;
layout(location = 4) in float a_radius;

out vec3 g_normal;
out vec3 g_color;
out float g_radius;
flat out uint g_id;

void main() {
    gl_Position = vec4(a_position, 1.0);  // world space; the geometry stage builds the disc
    g_normal = a_normal;
    g_color = a_color;
    g_radius = a_radius;
    g_id = a_id;
}
