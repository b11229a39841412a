layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in uint a_id;

out vec3 v_position_camera;
out vec3 v_normal_camera;
out vec3 v_color;
flat out uint v_id;

void main() {
    vec4 p = u_camera_from_world * vec4(a_position, 1.0);
    v_position_camera = p.xyz;
    v_normal_camera = mat3(u_camera_from_world) * a_normal;
    v_color = a_color;
    v_id = a_id;
    gl_Position = u_clip_from_camera * p;
}
