// Expands each line segment into a screen-space quad u_line_width_px wide (core profile
// drivers need not draw wide GL_LINES).
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

uniform vec2 u_viewport_px;
uniform float u_line_width_px;

in vec3 g_position_camera[];
in vec3 g_color[];
flat in uint g_id[];

out vec3 v_position_camera;
out vec3 v_color;
flat out uint v_id;

void main() {
    vec4 a = gl_in[0].gl_Position;
    vec4 b = gl_in[1].gl_Position;
    // Segments crossing the near plane are dropped rather than clipped: lines are overlays.
    if (a.w <= 0.0 || b.w <= 0.0) return;
    vec2 a_px = a.xy / a.w * 0.5 * u_viewport_px;
    vec2 b_px = b.xy / b.w * 0.5 * u_viewport_px;
    vec2 dir = b_px - a_px;
    float len = length(dir);
    dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
    vec2 offset_ndc = vec2(-dir.y, dir.x) * u_line_width_px / u_viewport_px;
    vec4 ends[2] = vec4[](a, b);
    for (int i = 0; i < 4; ++i) {
        int end = i / 2;
        float side = (i % 2 == 0) ? -1.0 : 1.0;
        vec4 p = ends[end];
        gl_Position = vec4(p.xy + side * offset_ndc * p.w, p.zw);
        v_position_camera = g_position_camera[end];
        v_color = g_color[end];
        v_id = g_id[end];
        EmitVertex();
    }
    EndPrimitive();
}
