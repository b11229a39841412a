in vec3 g_position_camera;
in vec3 g_color;
flat in uint g_id;

uniform float u_point_size_px;

layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;
layout(location = 2) out float o_depth_m;

void main() {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    if (u_point_size_px > 2.0 && dot(c, c) > 1.0) discard;  // round points; 1-2 px stay square
    o_color = vec4(g_color, 1.0);
    o_id = g_id;
    o_depth_m = g_position_camera.z;
}
