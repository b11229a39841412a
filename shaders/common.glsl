// Shared uniforms and helpers, prepended to every stage by the renderer.
// Camera convention: OpenCV (x right, y down, +z forward); u_camera_from_world maps world
// points to camera space, u_clip_from_camera projects camera space with pinhole intrinsics.
uniform mat4 u_camera_from_world;
uniform mat4 u_clip_from_camera;
uniform float u_ambient;      // ambient term of the head-light shading, [0,1]
uniform int u_shaded;         // 0: flat colour, 1: head-light Lambert shading
uniform int u_cull_back;      // surfels: 1 leaves out those facing away from the camera

vec3 Shade(vec3 color, vec3 normal_camera, vec3 position_camera) {
    if (u_shaded == 0) return color;
    vec3 to_eye = normalize(-position_camera);
    float lambert = abs(dot(normalize(normal_camera), to_eye));
    return color * (u_ambient + (1.0 - u_ambient) * lambert);
}
