#include "tests/support/gl_fixture.h"

namespace sgf::testing {

std::unique_ptr<render::GlContext> GlTest::context_;
std::unique_ptr<render::Renderer> GlTest::renderer_;
std::string GlTest::context_error_;

void GlTest::SetUpTestSuite() {
    if (context_) return;
    context_ = render::CreateOsMesaContext({}, &context_error_);
    if (context_) renderer_ = std::make_unique<render::Renderer>(*context_);
}

void GlTest::TearDownTestSuite() {}

void GlTest::SetUp() {
    if (!context_) GTEST_SKIP() << "no OSMesa GL 3.3 context: " << context_error_;
    context_->MakeCurrent();
    render::LoadGlFunctions(*context_);
}

render::RenderView GlTest::SmallView() {
    render::RenderView view;
    view.intrinsics = {160, 120, 120.0, 120.0, 79.5, 59.5};
    view.T_camera_to_world = Pose::Identity();
    view.near_m = 0.1f;
    view.far_m = 20.0f;
    return view;
}

render::Mesh MakeBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::uint32_t id) {
    render::Mesh mesh;
    const Rgb8 face_colors[6] = {{220, 60, 60},  {60, 200, 80},  {70, 90, 230},
                                 {230, 200, 50}, {200, 80, 200}, {60, 200, 210}};
    // Faces: -x, +x, -y, +y, -z, +z; corners in counter-clockwise order seen from outside.
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            Eigen::Vector3f n = Eigen::Vector3f::Zero();
            n[axis] = side ? 1.0f : -1.0f;
            const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
            for (int corner = 0; corner < 4; ++corner) {
                Eigen::Vector3f p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[u] = (corner == 1 || corner == 2) ? hi[u] : lo[u];
                p[v] = (corner >= 2) ? hi[v] : lo[v];
                mesh.positions.push_back(p);
                mesh.normals.push_back(n);
                mesh.colors.push_back(face_colors[axis * 2 + side]);
                mesh.ids.push_back(id);
            }
            for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
        }
    }
    return mesh;
}

}  // namespace sgf::testing
