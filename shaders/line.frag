in vec3 v_position_camera;
in vec3 v_color;
flat in uint v_id;

layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;
layout(location = 2) out float o_depth_m;

void main() {
    o_color = vec4(v_color, 1.0);
    o_id = v_id;
    o_depth_m = v_position_camera.z;
}
