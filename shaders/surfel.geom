// Expands each surfel (a point with normal and radius) into a world-space quad that the
// fragment stage cuts to a disc: an oriented splat with correct depth.
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

in vec3 g_normal[];
in vec3 g_color[];
in float g_radius[];
flat in uint g_id[];

out vec3 v_position_camera;
out vec3 v_normal_camera;
out vec3 v_color;
out vec2 v_disc;
flat out uint v_id;

void main() {
    vec3 n = normalize(g_normal[0]);
    vec3 helper = abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    vec3 t = normalize(cross(n, helper));
    vec3 b = cross(n, t);
    vec3 center = gl_in[0].gl_Position.xyz;
    if (u_cull_back == 1) {
        vec3 center_camera = (u_camera_from_world * vec4(center, 1.0)).xyz;
        if (dot(mat3(u_camera_from_world) * n, -center_camera) < 0.0) return;
    }
    float r = g_radius[0];
    vec2 corners[4] = vec2[](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
    for (int i = 0; i < 4; ++i) {
        vec3 world = center + r * (corners[i].x * t + corners[i].y * b);
        vec4 p = u_camera_from_world * vec4(world, 1.0);
        v_position_camera = p.xyz;
        v_normal_camera = mat3(u_camera_from_world) * n;
        v_color = g_color[0];
        v_disc = corners[i];
        v_id = g_id[0];
        gl_Position = u_clip_from_camera * p;
        EmitVertex();
    }
    EndPrimitive();
}
