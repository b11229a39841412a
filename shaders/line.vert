layout(location = 0) in vec3 a_position;
layout(location = 2) in vec3 a_color;
layout(location = 3) in uint a_id;

uniform float u_point_size_px;

out vec3 g_position_camera;
out vec3 g_color;
flat out uint g_id;

void main() {
    vec4 p = u_camera_from_world * vec4(a_position, 1.0);
    g_position_camera = p.xyz;
    g_color = a_color;
    g_id = a_id;
    gl_Position = u_clip_from_camera * p;
    gl_PointSize = u_point_size_px;
}
