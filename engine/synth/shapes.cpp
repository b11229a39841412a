#include "engine/synth/shapes.h"

#include <algorithm>
#include <cmath>

namespace sgf::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;

namespace {
constexpr float kTwoPi = 6.283185307179586f;
}  // namespace

// ---------------------------------------------------------------------------------------------
// MeshBuilder

int MeshBuilder::Cells(float length_m) const {
    const int n = static_cast<int>(std::ceil(length_m / cell_m_ - 1e-3f));
    return std::clamp(n, 1, 256);
}

int MeshBuilder::Segments(float radius_m) const {
    const int n = static_cast<int>(std::ceil(kTwoPi * radius_m / cell_m_));
    return std::clamp(n, 8, 40);
}

std::uint32_t MeshBuilder::Vertex(const Vector3f& p, const Vector3f& n, const Material& m) {
    mesh_.positions.push_back(p);
    mesh_.normals.push_back(n);
    mesh_.colors.push_back(AlbedoAt(m, p));
    return static_cast<std::uint32_t>(mesh_.positions.size() - 1);
}

void MeshBuilder::Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const Vector3f& pa = mesh_.positions[a];
    const Vector3f face = (mesh_.positions[b] - pa).cross(mesh_.positions[c] - pa);
    if (face.squaredNorm() < 1e-14f) return;  // collapsed (cone tips)
    // Winding follows the normals, so every primitive is counter-clockwise from outside.
    const Vector3f n = mesh_.normals[a] + mesh_.normals[b] + mesh_.normals[c];
    if (face.dot(n) < 0.0f) std::swap(b, c);
    mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
}

void MeshBuilder::Quad(const Vector3f& origin, const Vector3f& u, const Vector3f& v,
                       const Vector3f& normal, const Material& material, bool subdivide) {
    if (u.squaredNorm() < 1e-12f || v.squaredNorm() < 1e-12f) return;
    const int nu = subdivide ? Cells(u.norm()) : 1;
    const int nv = subdivide ? Cells(v.norm()) : 1;
    const auto first = static_cast<std::uint32_t>(mesh_.positions.size());
    for (int j = 0; j <= nv; ++j) {
        const float fv = static_cast<float>(j) / static_cast<float>(nv);
        for (int i = 0; i <= nu; ++i) {
            const float fu = static_cast<float>(i) / static_cast<float>(nu);
            Vertex(origin + fu * u + fv * v, normal, material);
        }
    }
    const auto row = static_cast<std::uint32_t>(nu + 1);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t k =
                first + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
            Triangle(k, k + 1, k + row + 1);
            Triangle(k, k + row + 1, k + row);
        }
    }
}

void MeshBuilder::Box(const Eigen::AlignedBox3f& box, const Material& m, unsigned coarse,
                      unsigned skip) {
    const Vector3f lo = box.min(), d = box.max() - box.min();
    const Vector3f ux(d.x(), 0, 0), uy(0, d.y(), 0), uz(0, 0, d.z());
    struct Face {
        unsigned flag;
        Vector3f origin, u, v, n;
    };
    const Face faces[6] = {
        {kFaceXNeg, lo, uy, uz, -Vector3f::UnitX()},
        {kFaceXPos, lo + ux, uy, uz, Vector3f::UnitX()},
        {kFaceYNeg, lo, ux, uz, -Vector3f::UnitY()},
        {kFaceYPos, lo + uy, ux, uz, Vector3f::UnitY()},
        {kFaceZNeg, lo, ux, uy, -Vector3f::UnitZ()},
        {kFaceZPos, lo + uz, ux, uy, Vector3f::UnitZ()},
    };
    const std::uint32_t first = TriangleCount();
    for (const Face& f : faces) {
        if ((skip & f.flag) != 0) continue;
        Quad(f.origin, f.u, f.v, f.n, m, (coarse & f.flag) == 0);
    }
    // Skipped faces are covered by something else (a carcass's open top under its counter and
    // sink), so the box still fills its space.
    if ((d.array() > 0.0f).all()) solids_.push_back({box, first, TriangleCount()});
}

void MeshBuilder::Disc(const Vector3f& centre, const Vector3f& e1, const Vector3f& e2,
                       const Vector2f& r, const Vector3f& normal, const Material& m) {
    if (r.maxCoeff() < 1e-5f) return;
    const int rings = std::clamp(Cells(r.maxCoeff()), 1, 16);
    const int seg = Segments(r.maxCoeff());
    const std::uint32_t c = Vertex(centre, normal, m);
    const auto first = static_cast<std::uint32_t>(mesh_.positions.size());
    for (int i = 1; i <= rings; ++i) {
        const float f = static_cast<float>(i) / static_cast<float>(rings);
        for (int k = 0; k < seg; ++k) {
            const float t = kTwoPi * static_cast<float>(k) / static_cast<float>(seg);
            Vertex(centre + f * (r.x() * std::cos(t) * e1 + r.y() * std::sin(t) * e2), normal, m);
        }
    }
    const auto s = static_cast<std::uint32_t>(seg);
    for (std::uint32_t k = 0; k < s; ++k) {
        const std::uint32_t k1 = (k + 1) % s;
        Triangle(c, first + k, first + k1);
        for (std::uint32_t i = 0; i + 1 < static_cast<std::uint32_t>(rings); ++i) {
            const std::uint32_t a = first + i * s;
            const std::uint32_t b = a + s;
            Triangle(a + k, a + k1, b + k1);
            Triangle(a + k, b + k1, b + k);
        }
    }
}

void MeshBuilder::Frustum(const Vector3f& base, const Vector3f& top, const Vector2f& r_base,
                          const Vector2f& r_top, const Material& m, bool cap_base, bool cap_top,
                          bool inward) {
    const Vector3f axis = top - base;
    const float length = axis.norm();
    if (length < 1e-6f) return;
    const Vector3f a = axis / length;
    Vector3f e1, e2;
    if (std::fabs(a.z()) > 0.9f) {
        e2 = a.cross(Vector3f::UnitX()).normalized();
        e1 = e2.cross(a).normalized();
    } else {
        e1 = Vector3f::UnitZ().cross(a).normalized();
        e2 = a.cross(e1);
    }
    const int seg = Segments(std::max(r_base.maxCoeff(), r_top.maxCoeff()));
    const float slant =
        std::sqrt(length * length + std::pow(r_top.maxCoeff() - r_base.maxCoeff(), 2.0f));
    const int rows = Cells(slant);
    const Vector2f r_mid = 0.5f * (r_base + r_top);
    const auto first = static_cast<std::uint32_t>(mesh_.positions.size());
    const std::uint32_t first_triangle = TriangleCount();
    for (int k = 0; k <= seg; ++k) {
        const float t = kTwoPi * static_cast<float>(k % seg) / static_cast<float>(seg);
        const float c = std::cos(t), s = std::sin(t);
        const Vector3f p0 = base + r_base.x() * c * e1 + r_base.y() * s * e2;
        const Vector3f p1 = top + r_top.x() * c * e1 + r_top.y() * s * e2;
        const Vector3f tangent = -r_mid.x() * s * e1 + r_mid.y() * c * e2;
        Vector3f n = tangent.cross(p1 - p0).normalized();
        if (inward) n = -n;
        for (int j = 0; j <= rows; ++j) {
            const float f = static_cast<float>(j) / static_cast<float>(rows);
            Vertex(p0 + f * (p1 - p0), n, m);
        }
    }
    const auto col = static_cast<std::uint32_t>(rows + 1);
    for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(seg); ++k) {
        for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(rows); ++j) {
            const std::uint32_t p = first + k * col + j;
            Triangle(p, p + col, p + col + 1);
            Triangle(p, p + col + 1, p + 1);
        }
    }
    if (cap_base) Disc(base, e1, e2, r_base, -a, m);
    if (cap_top) Disc(top, e1, e2, r_top, a, m);
    if (cap_base && cap_top && !inward) {
        Eigen::AlignedBox3f box;
        for (std::size_t i = first; i < mesh_.positions.size(); ++i) box.extend(mesh_.positions[i]);
        solids_.push_back({box, first_triangle, TriangleCount()});
    }
}

void MeshBuilder::Cylinder(const Vector3f& base, const Vector3f& top, float r, const Material& m,
                           bool caps) {
    Frustum(base, top, Vector2f(r, r), Vector2f(r, r), m, caps, caps);
}

void MeshBuilder::Ring(const Vector3f& centre, const Vector2f& r_in, const Vector2f& r_out,
                       const Material& m, bool up) {
    const int seg = Segments(r_out.maxCoeff());
    const Vector3f n(0.0f, 0.0f, up ? 1.0f : -1.0f);
    const auto first = static_cast<std::uint32_t>(mesh_.positions.size());
    for (int k = 0; k < seg; ++k) {
        const float t = kTwoPi * static_cast<float>(k) / static_cast<float>(seg);
        const Vector3f dir(std::cos(t), std::sin(t), 0.0f);
        Vertex(centre + dir.cwiseProduct(Vector3f(r_in.x(), r_in.y(), 0)), n, m);
        Vertex(centre + dir.cwiseProduct(Vector3f(r_out.x(), r_out.y(), 0)), n, m);
    }
    const auto s = static_cast<std::uint32_t>(seg);
    for (std::uint32_t k = 0; k < s; ++k) {
        const std::uint32_t a = first + 2 * k, b = first + 2 * ((k + 1) % s);
        Triangle(a, b, b + 1);
        Triangle(a, b + 1, a + 1);
    }
}

void MeshBuilder::Basin(const Vector3f& top_centre, const Vector2f& r_top, float depth_m,
                        float wall_m, const Material& outer, const Material& inner) {
    const Vector3f down(0, 0, depth_m + wall_m);
    const Vector2f r_in = r_top - Vector2f(wall_m, wall_m);
    Frustum(top_centre - down, top_centre, 0.85f * r_top, r_top, outer, true, false);
    Ring(top_centre, r_in, r_top, outer, true);
    const Vector3f bottom = top_centre - Vector3f(0, 0, depth_m);
    Frustum(bottom, top_centre, 0.82f * r_in, r_in, inner, false, false, true);
    Disc(bottom, Vector3f::UnitX(), Vector3f::UnitY(), 0.82f * r_in, Vector3f::UnitZ(), inner);
}

void MeshBuilder::ZigZag(float x0, float x1, float z0, float z1, float y_m, float depth_m,
                         float fold_m, const Material& m, bool double_sided) {
    const int strips = std::max(2, static_cast<int>(std::lround((x1 - x0) / fold_m)));
    const float w = (x1 - x0) / static_cast<float>(strips);
    const Vector3f up(0, 0, z1 - z0);
    for (int i = 0; i < strips; ++i) {
        const float xa = x0 + w * static_cast<float>(i);
        const float ya = y_m + ((i % 2) != 0 ? depth_m : 0.0f);
        const float yb = y_m + ((i % 2) != 0 ? 0.0f : depth_m);
        const Vector3f origin(xa, ya, z0);
        const Vector3f along(w, yb - ya, 0.0f);
        const Vector3f n = up.cross(along).normalized();  // +y side
        Quad(origin, up, along, n, m);
        if (double_sided) Quad(origin - Vector3f(0, 0.005f, 0), up, along, -n, m);
    }
}

render::Mesh MeshBuilder::Take() {
    render::Mesh out = std::move(mesh_);
    mesh_ = render::Mesh{};
    solids_.clear();
    return out;
}

// ---------------------------------------------------------------------------------------------
// Placements

Vector3f RotateQuarter(const Vector3f& v, int quarter_turns) {
    switch (((quarter_turns % 4) + 4) % 4) {
        case 1:
            return Vector3f(-v.y(), v.x(), v.z());
        case 2:
            return Vector3f(-v.x(), -v.y(), v.z());
        case 3:
            return Vector3f(v.y(), -v.x(), v.z());
        default:
            return v;
    }
}

Vector3f Apply(const Placement& placement, const Vector3f& p) {
    return RotateQuarter(p, placement.quarter_turns) + placement.offset_m;
}

Eigen::AlignedBox3f Apply(const Placement& placement, const Eigen::AlignedBox3f& box) {
    Eigen::AlignedBox3f out(Apply(placement, box.min()));
    out.extend(Apply(placement, box.max()));
    return out;
}

Placement Compose(const Placement& outer, const Placement& inner) {
    Placement out;
    out.quarter_turns = (outer.quarter_turns + inner.quarter_turns) % 4;
    out.offset_m = Apply(outer, inner.offset_m);
    return out;
}

void Transform(const Placement& placement, render::Mesh* mesh) {
    for (Vector3f& p : mesh->positions) p = Apply(placement, p);
    for (Vector3f& n : mesh->normals) n = RotateQuarter(n, placement.quarter_turns);
}

int QuarterTurnsOf(const Vector2f& dir) {
    if (dir.x() > 0.5f) return 0;
    if (dir.y() > 0.5f) return 1;
    if (dir.x() < -0.5f) return 2;
    return 3;
}

}  // namespace sgf::synth
